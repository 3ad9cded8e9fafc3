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
const W: u32 = 160;
const H: u32 = 120;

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
        eprintln!("tolerance {tol}: worst relative error {worst:.3e} over {n} pixels");
        let all = exact.face.len();
        assert!(n > all / 2, "{n} interior pixels of {all}");
        assert!(
            worst <= tol,
            "tolerance {tol}: worst relative error {worst} over {n} pixels"
        );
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
