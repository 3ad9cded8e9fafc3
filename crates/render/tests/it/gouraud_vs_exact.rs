//! Gouraud against exact on the shipped scenes (Fig 7.6; the furnished room
//! with a tube, two spots and a ceiling panel) and on the bench room (tube,
//! three point sources, ceiling panel, blocks): the measured relative
//! illuminance error, away from silhouette edges, is at most the requested
//! tolerance (relative to max(E, floor), the floor reported by the render).
//! The shipped room is checked at 320×240: at that size a thin lit gap under
//! its furniture, between the sample points of a coarse triangle, showed as
//! an 18 % error before shadow boundaries were found by the visibility plans.
//! Also: the same bytes for one and two threads.

use scanlux_render::frame::Frame;
use scanlux_render::pipeline::{RenderStats, render};
use scanlux_render::report::relative_error;
use scanlux_render::settings::Shading;

const SCENE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fig7_6/scene.toml"
);
const ROOM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/room/scene.toml");
const W: u32 = 320;
const H: u32 = 240;

fn frame(shading: Shading, tolerance: f64, threads: usize) -> (Frame, RenderStats) {
    scene_frame(SCENE, (W, H), shading, tolerance, threads)
}

fn scene_frame(
    path: &str,
    (w, h): (u32, u32),
    shading: Shading,
    tolerance: f64,
    threads: usize,
) -> (Frame, RenderStats) {
    let scene = crate::common::scene_at(path, (w, h));
    let job = crate::common::scene_job(&scene, shading, tolerance, 0.0);
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| render(&job, &scanlux_render::progress::Quiet))
}

fn room_frame(shading: Shading, tolerance: f64) -> (Frame, RenderStats) {
    crate::common::room::render_room(shading, tolerance, W, H)
}

#[test]
fn gouraud_error_is_within_tolerance_at_three_tolerances() {
    check_tolerances(|s, t| frame(s, t, 2));
}

#[test]
fn gouraud_error_is_within_tolerance_in_the_room() {
    check_tolerances(room_frame);
}

#[test]
fn gouraud_error_is_within_tolerance_in_the_shipped_room() {
    check_tolerances(|s, t| scene_frame(ROOM, (320, 240), s, t, 2));
}

fn check_tolerances(frame: impl Fn(Shading, f64) -> (Frame, RenderStats)) {
    let (exact, _) = frame(Shading::Exact, 0.01);
    for tol in [0.05, 0.01, 0.002] {
        let (g, stats) = frame(Shading::Gouraud, tol);
        let floor = stats.error_floor_lux;
        assert!(floor > 0.0);
        let err = relative_error(&exact, &g, floor);
        let (worst, n) = (err.max_rel, err.pixels);
        let exact_pixels = stats.exact_fallback_pixels as usize;
        eprintln!(
            "tolerance {tol}: worst relative error {worst:.3e} over {n} pixels, {exact_pixels} of {} shaded exactly",
            stats.covered_pixels
        );
        let all = exact.face.len();
        assert!(n > all / 2, "{n} interior pixels of {all}");
        // The comparison is about interpolation: a tenth of the pixels at
        // least must have it (triangles under `SMALL_ON_SCREEN_PIXELS` are
        // shaded exactly, most of the frame at the tightest tolerance).
        assert!(
            10 * exact_pixels < 9 * stats.covered_pixels,
            "tolerance {tol}: {exact_pixels} of {} pixels shaded exactly",
            stats.covered_pixels
        );
        assert!(
            worst <= tol,
            "tolerance {tol}: worst relative error {worst} over {n} pixels"
        );
    }
}

/// The faces a frame's pixels show, surfaces only (ids below `faces`).
fn faces_shown(frame: &Frame, faces: usize) -> std::collections::BTreeSet<u32> {
    frame
        .face
        .iter()
        .flatten()
        .copied()
        .filter(|&f| (f as usize) < faces)
        .collect()
}

/// Gouraud subdivides only the faces some sample shows: exactly the faces
/// the exact frame (no subdivision, every face rasterised) shows, and its
/// own frame shows no other face. (The shipped room has faces behind the
/// camera and under its furniture; Fig 7.6 shows all five.)
#[test]
fn gouraud_subdivides_only_the_faces_on_screen() {
    for (path, culled) in [(SCENE, false), (ROOM, true)] {
        let (exact, es) = scene_frame(path, (160, 120), Shading::Exact, 0.01, 2);
        let (g, gs) = scene_frame(path, (160, 120), Shading::Gouraud, 0.01, 2);
        assert_eq!(es.faces_on_screen, None);
        let want = faces_shown(&exact, es.faces);
        assert_eq!(want.len() < es.faces, culled, "{path}: {} faces", es.faces);
        assert_eq!(gs.faces_on_screen, Some(want.len()), "{path}");
        assert!(faces_shown(&g, gs.faces).is_subset(&want), "{path}");
    }
}

#[test]
fn one_and_two_threads_give_the_same_frame() {
    for shading in [Shading::Gouraud, Shading::Exact] {
        let (a, _) = frame(shading, 0.01, 1);
        let (b, _) = frame(shading, 0.01, 2);
        assert!(a == b, "{shading:?} differs between 1 and 2 threads");
    }
}

/// The Fig 7.6 room lit by one source with `distribution` (TOML), as a
/// scene file in `dir`.
fn room_with(dir: &std::path::Path, name: &str, distribution: &str) -> String {
    let room = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/fig7_6/room.obj");
    let path = dir.join(name);
    std::fs::write(
        &path,
        format!(
            "[scene]\ngeometry = {room:?}\n[camera]\neye = [3.0, 1.5, 4.8]\nlook_at = [3.0, 1.4, 0.0]\n\
             [[light]]\nkind = \"point\"\nposition = [3.0, 2.6, 0.5]\naxis = [0.0, -1.0, 0.0]\n\
             intensity = 200.0\ndistribution = {distribution}\n"
        ),
    )
    .unwrap();
    path.to_str().unwrap().to_owned()
}

/// Issue 16: a smooth curve tabulated every 0.01° (18,001 keys) refines like
/// the same curve given analytically: its key angles bend by about 1e-6 cd,
/// far below what the refinement can flag, so they are left to the sample
/// points instead of being probed where each crosses a triangle (10.6 M
/// evaluations against 80 k at 32 × 24 before), and the error stays within
/// the tolerance.
#[test]
fn a_densely_tabulated_smooth_curve_refines_like_the_analytic_one() {
    let d = tempfile::tempdir().unwrap();
    let values: Vec<String> = (0..=18_000)
        .map(|k| {
            format!(
                "{:?}",
                0.5 * (1.0 + (f64::from(k) * 0.01).to_radians().cos())
            )
        })
        .collect();
    let table = room_with(
        d.path(),
        "table.toml",
        &format!("{{ step_deg = 0.01, relative = [{}] }}", values.join(", ")),
    );
    let analytic = room_with(d.path(), "nishita.toml", "\"nishita\"");
    let (_, a) = scene_frame(&analytic, (320, 240), Shading::Gouraud, 0.01, 2);
    let (_, t) = scene_frame(&table, (320, 240), Shading::Gouraud, 0.01, 2);
    let (ea, et) = (a.evaluations as f64, t.evaluations as f64);
    assert!(
        et <= 1.2 * ea,
        "the table took {et} evaluations, the analytic curve {ea}"
    );
    check_tolerances(|s, tol| scene_frame(&table, (320, 240), s, tol, 2));
}
