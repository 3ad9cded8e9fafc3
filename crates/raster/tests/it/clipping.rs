//! Clipping against the near and far planes and the image sides.

use scanlux_geom::DVec3;
use scanlux_raster::{CountSink, Polygon, Rasterizer};

use crate::common::{Camera, robust_inside};

/// Compares the rasterized coverage of an eye-space polygon with the ray
/// oracle at every pixel; returns the number of ambiguous pixels skipped.
fn assert_matches_oracle(cam: &Camera, eye: &[DVec3]) -> u32 {
    let verts = cam.vertices(eye, |_| []);
    let mut sink = CountSink::new(cam.width, cam.height);
    let stats =
        Rasterizer::new(cam.width, cam.height).rasterize(&[Polygon::new(&verts, 0)], &mut sink);
    assert!(stats.accounted(), "{stats:?}");
    let mut skipped = 0;
    for j in 0..cam.height {
        for i in 0..cam.width {
            match robust_inside(|x, y| cam.hit(eye, x, y).is_some(), i, j) {
                Some(e) => assert_eq!(sink.hits(i, j), u32::from(e), "pixel ({i}, {j}), {stats:?}"),
                None => skipped += 1,
            }
        }
    }
    skipped
}

#[test]
fn floor_crossing_near_and_eye_plane_matches_ray_oracle() {
    let cam = Camera::new(64, 48);
    // A floor 1 m below the eye from 5 m behind it to 30 m ahead.
    let floor = [
        DVec3::new(-4.0, -1.0, 5.0),
        DVec3::new(4.0, -1.0, 5.0),
        DVec3::new(4.0, -1.0, -30.0),
        DVec3::new(-4.0, -1.0, -30.0),
    ];
    let skipped = assert_matches_oracle(&cam, &floor);
    assert!(skipped <= 8, "{skipped} ambiguous pixels");
}

#[test]
fn wall_crossing_the_far_plane_matches_ray_oracle() {
    let mut cam = Camera::new(64, 48);
    cam.far = 10.0;
    let wall = [
        DVec3::new(-1.0, -1.0, -5.0),
        DVec3::new(1.0, -1.0, -15.0),
        DVec3::new(1.0, 1.0, -15.0),
        DVec3::new(-1.0, 1.0, -5.0),
    ];
    let skipped = assert_matches_oracle(&cam, &wall);
    assert!(skipped <= 8, "{skipped} ambiguous pixels");
}

#[test]
fn polygon_spanning_far_beyond_the_image_matches_ray_oracle() {
    let cam = Camera::new(64, 48);
    // A huge triangle that also crosses the eye plane: side planes and near
    // plane all cut it.
    let tri = [
        DVec3::new(-1.0e4, -2.0e3, -5.0),
        DVec3::new(1.0e4, -2.0e3, -5.0),
        DVec3::new(0.3, 3.0e3, 20.0),
    ];
    let skipped = assert_matches_oracle(&cam, &tri);
    assert!(skipped <= 8, "{skipped} ambiguous pixels");
}

#[test]
fn polygon_behind_the_eye_draws_nothing() {
    let cam = Camera::new(32, 32);
    let tri = [
        DVec3::new(-1.0, -1.0, 2.0),
        DVec3::new(1.0, -1.0, 2.0),
        DVec3::new(0.0, 1.0, 3.0),
    ];
    let verts = cam.vertices(&tri, |_| []);
    let mut sink = CountSink::new(32, 32);
    let stats = Rasterizer::new(32, 32).rasterize(&[Polygon::new(&verts, 0)], &mut sink);
    assert_eq!(sink.covered(), 0);
    assert_eq!(stats.culled, 1);
}
