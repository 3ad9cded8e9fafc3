//! Golden images of the Fig 7.6 scene and the room (160×120, both shading modes),
//! and of the room with interreflection (Gouraud, no ambient), compared with
//! `scanlux diff`'s metrics, so any change to what users see is deliberate.
//!
//! Regenerate deliberately with `BLESS=1 cargo test -p scanlux --test golden`.
//! On failure the new image and FLIP heat map are written next to the test
//! binary's scratch directory (the path is printed).

use std::path::PathBuf;

use scanlux_render::diff::{LoadedImage, diff_images, load_image};
use scanlux_render::pipeline::render;
use scanlux_render::settings::Shading;
use scanlux_render::shading::Indirect;
use scanlux_render::tonemap::{to_srgb8, white_level};

const FIG7_6: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fig7_6/scene.toml"
);
const ROOM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/room/scene.toml");
const W: u32 = 160;
const H: u32 = 120;

/// Largest RMSE (in [0, 1] sRGB code units) a golden may drift by: about one
/// 8-bit code value, which covers libm differences between platforms in
/// powf/atan2 moving a few pixels across a rounding boundary, and nothing
/// a person could see.
const GOLDEN_MAX_RMSE: f64 = 1.0 / 255.0;

/// Largest mean FLIP error: 0.005 is far below a visible change (a changed
/// exposure or a moved lamp scores above 0.05 here).
const GOLDEN_MAX_FLIP: f64 = 0.005;

/// The interreflection tolerance of the room's golden with it.
///
/// Reason: coarse enough for a test (a few seconds' solve), and measured on
/// this room's exact frame within 0.87 % rms of a solve at 0.025
/// (`crates/radiosity/README.md`, third round), so the golden shows what a
/// converged solve shows.
const ROOM_INDIRECT_TOLERANCE: f64 = 0.4;

/// The frame as sRGB bytes; with `indirect_tolerance`, interreflection
/// solved to it replaces the scene's ambient term.
fn render_png(scene_path: &str, shading: Shading, indirect_tolerance: Option<f64>) -> Vec<u8> {
    let scene = crate::common::scene_at(scene_path, (W, H));
    let quiet = &scanlux_render::progress::Quiet;
    let Some(tolerance) = indirect_tolerance else {
        let job = crate::common::scene_job(&scene, shading, scene.tolerance, scene.ambient);
        let (frame, _) = render(&job, quiet);
        return to_srgb8(&frame.luminance, white_level(&frame, scene.exposure));
    };
    let occluders = scanlux_render::occluders(&scene);
    let solution = crate::common::solve_indirect(&scene, &occluders, tolerance);
    let mut job = crate::common::scene_job(&scene, shading, scene.tolerance, 0.0);
    job.indirect = Some(&solution as &dyn Indirect);
    let (frame, _) = render(&job, quiet);
    to_srgb8(&frame.luminance, white_level(&frame, scene.exposure))
}

fn check(scene: &str, name: &str, shading: Shading) {
    check_with(scene, name, shading, None);
}

fn check_with(scene: &str, name: &str, shading: Shading, indirect_tolerance: Option<f64>) {
    let golden = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("tests/golden/{name}.png"));
    let rgb = render_png(scene, shading, indirect_tolerance);
    if std::env::var_os("BLESS").is_some() {
        scanlux_render::output::write_png(&golden, W, H, &rgb).unwrap();
        return;
    }
    let want = load_image(&golden).unwrap_or_else(|e| panic!("{e}; run with BLESS=1 to create it"));
    let got = LoadedImage {
        width: W,
        height: H,
        linear: false,
        rgb: rgb.iter().map(|&b| f64::from(b) / 255.0).collect(),
    };
    let (report, heat) = diff_images(&want, &got, 2.0 / 255.0).unwrap();
    if report.rmse > GOLDEN_MAX_RMSE || report.flip_mean > GOLDEN_MAX_FLIP {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("golden");
        std::fs::create_dir_all(&dir).unwrap();
        let (actual, diff) = (
            dir.join(format!("{name}.png")),
            dir.join(format!("{name}.diff.png")),
        );
        scanlux_render::output::write_png(&actual, W, H, &rgb).unwrap();
        scanlux_render::output::write_png(&diff, W, H, &heat).unwrap();
        panic!(
            "{name}: rmse {} (max {GOLDEN_MAX_RMSE}), flip {} (max {GOLDEN_MAX_FLIP}); \
             new image {}, heat map {}; BLESS=1 regenerates if the change is intended",
            report.rmse,
            report.flip_mean,
            actual.display(),
            diff.display()
        );
    }
}

#[test]
fn fig7_6_gouraud_matches_its_golden() {
    check(FIG7_6, "fig7_6_gouraud_160x120", Shading::Gouraud);
}

#[test]
fn fig7_6_exact_matches_its_golden() {
    check(FIG7_6, "fig7_6_exact_160x120", Shading::Exact);
}

#[test]
fn room_gouraud_matches_its_golden() {
    check(ROOM, "room_gouraud_160x120", Shading::Gouraud);
}

#[test]
fn room_exact_matches_its_golden() {
    check(ROOM, "room_exact_160x120", Shading::Exact);
}

#[test]
fn room_with_interreflection_matches_its_golden() {
    check_with(
        ROOM,
        "room_interreflection_gouraud_160x120",
        Shading::Gouraud,
        Some(ROOM_INDIRECT_TOLERANCE),
    );
}
