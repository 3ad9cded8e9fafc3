//! Perspective-correct interpolation against a ray-cast oracle.

use proptest::prelude::*;
use scanlux_geom::{DVec3, DVec4};
use scanlux_raster::{AttributeBuffer, FaceDepthBuffer, Polygon, Rasterizer, Vertex};

use crate::common::Camera;

const W: u32 = 40;
const H: u32 = 32;

/// Required agreement of interpolated linear functions with the exact value
/// at the ray hit (the 1e-6). Attributes here are O(10), so this is
/// a relative 1e-7 — far above f64 rounding through the 3×3 plane solve, far
/// below any interpolation error (affine instead of perspective interpolation
/// errs by O(0.1) on these tilted polygons).
const LINEAR_TOLERANCE: f64 = 1e-6;

/// Eye-space planar polygons (triangles and convex or concave pentagons)
/// tilted in depth, possibly reaching behind the near plane.
fn eye_polygon() -> impl Strategy<Value = Vec<DVec3>> {
    (
        -0.5f64..0.5,
        -0.5f64..0.5,
        -6.0f64..-1.5,
        -2.0f64..2.0,
        -2.0f64..2.0,
        prop::collection::vec((0.3f64..1.0, 0.3f64..1.6), 3..6),
    )
        .prop_map(|(cx, cy, cz, gx, gy, spokes)| {
            let total: f64 = spokes.iter().map(|s| s.0).sum();
            let mut a = 0.0;
            spokes
                .iter()
                .map(|&(da, r)| {
                    a += da / total * std::f64::consts::TAU;
                    let (x, y) = (r * a.cos(), r * a.sin());
                    DVec3::new(cx + x, cy + y, cz + gx * x + gy * y)
                })
                .collect()
        })
}

/// A linear function of position: g·p + h.
fn linear() -> impl Strategy<Value = (DVec3, f64)> {
    ((-3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0), -5.0f64..5.0)
        .prop_map(|((x, y, z), h)| (DVec3::new(x, y, z), h))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn interpolation_reproduces_linear_functions_at_every_pixel(
        eye in eye_polygon(), (g, h) in linear(),
    ) {
        let cam = Camera::new(W, H);
        let verts = cam.vertices(&eye, |p| [p.x, p.y, p.z, g.dot(p) + h]);
        let mut buf = FaceDepthBuffer::<4>::new(W, H);
        let stats = Rasterizer::new(W, H).rasterize(&[Polygon::new(&verts, 3)], &mut buf);
        prop_assert!(stats.accounted());
        let m = cam.clip_from_eye();
        for j in 0..H {
            for i in 0..W {
                let Some(s) = buf.get(i, j) else { continue };
                // The exact surface point under the pixel centre, on the polygon's plane
                // (the pixel may lie a snap's width outside the outline: extend the plane).
                let d = cam.ray(f64::from(i) + 0.5, f64::from(j) + 0.5);
                let n = scanlux_geom::newell_normal(&eye);
                let p = d * (n.dot(eye[0]) / n.dot(d));
                let expected = [p.x, p.y, p.z, g.dot(p) + h];
                for k in 0..4 {
                    prop_assert!((s.attributes[k] - expected[k]).abs() < LINEAR_TOLERANCE,
                        "pixel ({}, {}) attribute {}: {} vs {}", i, j, k, s.attributes[k], expected[k]);
                }
                let clip = m * DVec4::new(p.x, p.y, p.z, 1.0);
                prop_assert!((s.depth - clip.z / clip.w).abs() < 1e-9);
                prop_assert!((s.inv_w - 1.0 / clip.w).abs() < 1e-9);
                prop_assert_eq!(s.face_id, 3);
            }
        }
    }

    #[test]
    fn interpolated_values_do_not_depend_on_the_starting_vertex(
        eye in eye_polygon(), (g, h) in linear(), shift in 1usize..5,
    ) {
        let cam = Camera::new(W, H);
        let verts = cam.vertices(&eye, |p| [g.dot(p) + h]);
        let mut rotated = verts.clone();
        let shift = shift % verts.len();
        rotated.rotate_left(shift);
        let mut a = AttributeBuffer::<1>::new(W, H, [f64::NAN]);
        let mut b = AttributeBuffer::<1>::new(W, H, [f64::NAN]);
        let mut r = Rasterizer::new(W, H);
        r.rasterize(&[Polygon::new(&verts, 0)], &mut a);
        r.rasterize(&[Polygon::new(&rotated, 0)], &mut b);
        for (k, (va, vb)) in a.pixels().iter().zip(b.pixels()).enumerate() {
            prop_assert_eq!(va[0].is_nan(), vb[0].is_nan(), "coverage differs at {}", k);
            if !va[0].is_nan() {
                prop_assert!((va[0] - vb[0]).abs() < 1e-9, "pixel {}: {} vs {}", k, va[0], vb[0]);
            }
        }
    }
}

#[test]
fn long_span_does_not_drift() {
    // A floor plane seen at grazing angle over a wide image: the attribute
    // (world x) at the far right of each row must match the ray hit exactly.
    let cam = Camera::new(2000, 8);
    let floor = [
        DVec3::new(-1.0e3, -1.0, -0.5),
        DVec3::new(1.0e3, -1.0, -0.5),
        DVec3::new(1.0e3, -1.0, -90.0),
        DVec3::new(-1.0e3, -1.0, -90.0),
    ];
    let verts: Vec<Vertex<1>> = cam.vertices(&floor, |p| [p.x]);
    let mut buf = FaceDepthBuffer::<1>::new(cam.width, cam.height);
    Rasterizer::new(cam.width, cam.height).rasterize(&[Polygon::new(&verts, 0)], &mut buf);
    let mut checked = 0;
    for j in 0..cam.height {
        for i in [0, 1, 999, 1998, 1999] {
            let Some(s) = buf.get(i, j) else { continue };
            let d = cam.ray(f64::from(i) + 0.5, f64::from(j) + 0.5);
            let x = d.x * (-1.0 / d.y);
            assert!(
                (s.attributes[0] - x).abs() < LINEAR_TOLERANCE,
                "({i}, {j}): {} vs {x}",
                s.attributes[0]
            );
            checked += 1;
        }
    }
    assert!(checked >= 10, "{checked}");
}
