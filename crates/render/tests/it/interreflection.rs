//! Gouraud with interreflection against exact mode with interreflection:
//! Gouraud interpolates the direct light from its vertices and both add
//! the indirect per pixel (gathered, or interpolated between gathers); the
//! measured relative error of the total illuminance stays within the
//! tolerance, the interpolated indirect within its own of the gathered, and
//! the frame is the same bytes for one and two threads.

use scanlux_render::frame::Frame;
use scanlux_render::pipeline::{Job, RenderStats, render};
use scanlux_render::report::relative_error;
use scanlux_render::settings::{DEFAULT_INDIRECT_INTERPOLATION, Settings, Shading};
use scanlux_render::shading::Indirect;

/// A closed 4 × 3 × 5 m grey box (ρ = 0.5) with a table top floating at
/// 1 m, lit by a point source: the floor under the table gets indirect
/// light only.
const OBJ: &str = "mtllib box.mtl\nusemtl grey\n\
    v 0 0 0\nv 4 0 0\nv 4 3 0\nv 0 3 0\nv 0 0 5\nv 4 0 5\nv 4 3 5\nv 0 3 5\n\
    v 1 1 1.5\nv 1 1 3.5\nv 2.5 1 3.5\nv 2.5 1 1.5\n\
    f 1 2 6 5\nf 4 8 7 3\nf 1 4 3 2\nf 5 6 7 8\nf 1 5 8 4\nf 2 3 7 6\nf 9 10 11 12\n";
const TOML: &str = "[scene]\ngeometry = \"box.obj\"\n\
    [camera]\neye = [2, 2.2, 4.9]\nlook_at = [2, 0.6, 1.5]\nfov_y_deg = 70\nwidth = 128\nheight = 96\n\
    [[light]]\nkind = \"point\"\nposition = [1.8, 2.6, 2.5]\nintensity = 150\ndistribution = \"isotropic\"\n";

/// The solve's tolerance: coarser than the default to keep the test quick
/// (the comparison is Gouraud against exact on the same solution, so the
/// solve's own accuracy does not enter it).
const INDIRECT_TOLERANCE: f64 = 0.02;

/// Exact mode's frame, then Gouraud's at each of `tolerances`, all with
/// the indirect interpolated within `interpolation`.
fn frames(tolerances: &[f64], threads: usize, interpolation: f64) -> Vec<(Frame, RenderStats)> {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("box.obj"), OBJ).unwrap();
    std::fs::write(d.path().join("box.mtl"), "newmtl grey\nKd 0.5 0.5 0.5\n").unwrap();
    std::fs::write(d.path().join("box.toml"), TOML).unwrap();
    let scene = scanlux_render::load_scene(&d.path().join("box.toml")).unwrap();
    let occluders = scanlux_render::occluders(&scene);
    let quiet = &scanlux_render::progress::Quiet;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| {
            let solution = crate::common::solve_indirect(&scene, &occluders, INDIRECT_TOLERANCE);
            let lights = crate::common::camera_lights(&scene, &occluders);
            let render_with = |shading, tolerance| {
                let job = Job {
                    surfaces: &scene.surfaces,
                    emitters: &scene.emitters,
                    lights: &lights,
                    indirect: Some(&solution as &dyn Indirect),
                    camera: scene.camera,
                    settings: Settings {
                        shading,
                        tolerance,
                        ambient: 0.0,
                        samples: 1,
                        light_skip: true,
                        indirect_interpolation: interpolation,
                    },
                };
                render(&job, quiet)
            };
            let mut out = vec![render_with(Shading::Exact, 0.01)];
            for &t in tolerances {
                out.push(render_with(Shading::Gouraud, t));
            }
            out
        })
}

#[test]
fn gouraud_with_interreflection_is_within_tolerance_of_exact() {
    // 128 × 96, so that most of the frame is interpolated (at 32 × 24
    // every triangle is under `SMALL_ON_SCREEN_PIXELS` and shaded exactly).
    // Before triangles that small stopped splitting, 0.01 was left out: the
    // subdivision followed the indirect's steps at the radiosity elements'
    // edges to the depth limit and Gouraud took 36 times the exact frame.
    let tolerances = [0.05, 0.01];
    let f = frames(&tolerances, 2, 0.0);
    let exact = &f[0].0;
    // Light bounces: under the table (no direct light) pixels are lit.
    assert!(exact.illuminance.iter().all(|e| e.is_finite() && *e > 0.0));
    for (k, tol) in tolerances.iter().enumerate() {
        let (g, stats) = &f[k + 1];
        let err = relative_error(exact, g, stats.error_floor_lux);
        eprintln!(
            "tolerance {tol}: worst relative error {:.3e} over {} pixels",
            err.max_rel, err.pixels
        );
        assert!(err.pixels > exact.face.len() / 2);
        let exact_pixels = stats.exact_fallback_pixels as usize;
        // At 0.01 the indirect's steps leave about a fifth interpolated.
        assert!(
            10 * exact_pixels < 9 * stats.covered_pixels,
            "tolerance {tol}: {exact_pixels} of {} pixels shaded exactly; the comparison needs interpolated ones",
            stats.covered_pixels
        );
        assert!(err.max_rel <= *tol, "tolerance {tol}: {}", err.max_rel);
    }
}

#[test]
fn interreflection_frames_are_the_same_for_one_and_two_threads() {
    // With the indirect interpolated (exact and Gouraud's exact pixels).
    let a = frames(&[0.05], 1, DEFAULT_INDIRECT_INTERPOLATION);
    let b = frames(&[0.05], 2, DEFAULT_INDIRECT_INTERPOLATION);
    for ((fa, _), (fb, _)) in a.iter().zip(&b) {
        assert!(fa == fb, "frames differ between 1 and 2 threads");
    }
}

/// How far past its tolerance an interpolated pixel may be. The test
/// gathers hold the interpolation's error to the tolerance at the quarter
/// centres of each accepted block, not between them (the fill's module
/// docs); measured on this box at the default 0.005: worst pixel 8.2e-3
/// (1.65 × the tolerance), rms 8.8e-4; with blocks at polygon edges
/// extrapolated from their nodes on the polygons (2026-12-22), 7.0e-3 and
/// 9.9e-4 (2 925 gathers for 12 288 pixels).
const INTERPOLATION_MAX_FACTOR: f64 = 2.0;

#[test]
fn interpolated_indirect_stays_within_its_tolerance_of_the_gathered() {
    let t = DEFAULT_INDIRECT_INTERPOLATION;
    let gathered = frames(&[], 2, 0.0);
    let interpolated = frames(&[], 2, t);
    let (g, gs) = &gathered[0];
    let (i, is) = &interpolated[0];
    assert_eq!(gs.indirect_interpolated_pixels, 0);
    assert_eq!(gs.indirect_gathers as usize, gs.covered_pixels);
    // Most of the box is smooth: most pixels interpolate.
    assert!(
        2 * is.indirect_gathers < is.covered_pixels as u64,
        "{} gathers for {} pixels",
        is.indirect_gathers,
        is.covered_pixels
    );
    // Every pixel, edges and contacts included (the box's floor meets its
    // walls in view).
    let rel: Vec<f64> = g
        .illuminance
        .iter()
        .zip(&i.illuminance)
        .filter(|(g, _)| **g > 0.0)
        .map(|(g, i)| (i - g).abs() / g)
        .collect();
    let rms = (rel.iter().map(|r| r * r).sum::<f64>() / rel.len() as f64).sqrt();
    let worst = rel.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "interpolation {t}: {} gathers, {} interpolated of {} pixels; rms {rms:.3e}, worst {worst:.3e}",
        is.indirect_gathers, is.indirect_interpolated_pixels, is.covered_pixels
    );
    assert!(rel.len() == gs.covered_pixels);
    assert!(rms <= t, "rms {rms}");
    assert!(worst <= INTERPOLATION_MAX_FACTOR * t, "worst {worst}");
}
