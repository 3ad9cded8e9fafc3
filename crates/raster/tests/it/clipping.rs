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

mod shared_edges {
    use proptest::prelude::*;
    use scanlux_geom::DVec3;
    use scanlux_raster::{CountSink, HiddenSurface, Polygon, Rasterizer};

    use crate::common::{Camera, robust_inside};

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

        /// A tilted rectangle cut into a grid of triangles and quads that
        /// reaches behind the eye: clipping cuts many of the pieces, and still
        /// every pixel is drawn at most once and the union matches the
        /// ray-cast oracle for the whole rectangle.
        #[test]
        fn tessellation_crossing_near_plane_has_no_cracks_or_double_hits(
            nx in 1usize..6, ny in 1usize..6, y0 in -1.5f64..-0.2, z_far in -12.0f64..-3.0,
            z_near in 0.5f64..4.0, half_width in 0.5f64..6.0, split in any::<u64>(),
        ) {
            let cam = Camera::new(48, 36);
            let corner = |u: f64, v: f64| {
                DVec3::new(-half_width + 2.0 * half_width * u, y0 + 0.3 * u, z_near + (z_far - z_near) * v)
            };
            let mut outlines = Vec::new();
            for j in 0..ny {
                for i in 0..nx {
                    let (u0, u1) = (i as f64 / nx as f64, (i + 1) as f64 / nx as f64);
                    let (v0, v1) = (j as f64 / ny as f64, (j + 1) as f64 / ny as f64);
                    let c = [corner(u0, v0), corner(u1, v0), corner(u1, v1), corner(u0, v1)];
                    match (split >> (2 * (i + nx * j) % 62)) & 3 {
                        0 | 3 => outlines.push(c.to_vec()),
                        1 => { outlines.push(vec![c[0], c[1], c[2]]); outlines.push(vec![c[0], c[2], c[3]]); }
                        _ => { outlines.push(vec![c[0], c[1], c[3]]); outlines.push(vec![c[1], c[2], c[3]]); }
                    }
                }
            }
            let verts: Vec<_> = outlines.iter().map(|o| cam.vertices(o, |_| [])).collect();
            let polys: Vec<_> = verts.iter().enumerate().map(|(k, v)| Polygon::new(v, k as u32)).collect();
            let mut sink = CountSink::new(cam.width, cam.height);
            let stats = Rasterizer::new(cam.width, cam.height)
                .with_hidden_surface(HiddenSurface::Disabled)
                .rasterize(&polys, &mut sink);
            prop_assert!(stats.accounted());
            prop_assert!(stats.clipped > 0, "the near plane must cut some pieces");
            prop_assert!(sink.max_hits() <= 1, "double hit at {:?}", sink.first_over(1));
            let whole = [corner(0.0, 0.0), corner(1.0, 0.0), corner(1.0, 1.0), corner(0.0, 1.0)];
            for j in 0..cam.height {
                for i in 0..cam.width {
                    if let Some(e) = robust_inside(|x, y| cam.hit(&whole, x, y).is_some(), i, j) {
                        prop_assert_eq!(sink.hits(i, j), u32::from(e), "pixel ({}, {}) {:?}", i, j, stats);
                    }
                }
            }
        }
    }
}
