//! Hidden-surface removal.

use scanlux_geom::DVec3;
use scanlux_raster::{FaceDepthBuffer, Rasterizer};

use crate::common::{Camera, polygons};

fn quad(x0: f64, y0: f64, x1: f64, y1: f64, z: impl Fn(f64, f64) -> f64) -> Vec<DVec3> {
    [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
        .iter()
        .map(|&(x, y)| DVec3::new(x, y, z(x, y)))
        .collect()
}

#[test]
fn interpenetrating_quads_resolve_per_pixel() {
    let cam = Camera::new(64, 48);
    // Two quads crossing along the line x = 0: A nearer for x < 0.
    let a = quad(-1.0, -1.0, 1.0, 1.0, |x, _| -4.0 + x);
    let b = quad(-1.0, -0.8, 1.0, 0.8, |x, _| -4.0 - x);
    let lists = [
        cam.vertices(&a, |p| [p.x, p.y, p.z]),
        cam.vertices(&b, |p| [p.x, p.y, p.z]),
    ];
    let mut buf = FaceDepthBuffer::<3>::new(cam.width, cam.height);
    Rasterizer::new(cam.width, cam.height).rasterize(&polygons(&lists), &mut buf);
    let mut checked = 0;
    for j in 0..cam.height {
        for i in 0..cam.width {
            let (x, y) = (f64::from(i) + 0.5, f64::from(j) + 0.5);
            let ha = cam.hit(&a, x, y);
            let hb = cam.hit(&b, x, y);
            let expected = match (ha, hb) {
                (None, None) => None,
                (Some(_), None) => Some(0),
                (None, Some(_)) => Some(1),
                (Some(p), Some(q)) => {
                    if (p.z - q.z).abs() < 1e-3 {
                        continue; // on the intersection line: either is right
                    }
                    Some(if p.z > q.z { 0 } else { 1 })
                }
            };
            let got = buf.get(i, j).map(|s| s.face_id);
            if got != expected {
                // Only pixels within the snap margin of an outline may differ.
                let near_edge =
                    crate::common::robust_inside(|x, y| cam.hit(&a, x, y).is_some(), i, j)
                        .is_none()
                        || crate::common::robust_inside(|x, y| cam.hit(&b, x, y).is_some(), i, j)
                            .is_none();
                assert!(
                    near_edge,
                    "pixel ({i}, {j}): got {got:?}, expected {expected:?}"
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 2000);
}

#[test]
fn exact_depth_ties_go_to_the_earlier_polygon() {
    use crate::common::px_vertex;
    use scanlux_raster::Polygon;
    let (w, h) = (40, 40);
    // Coplanar at z = 0 (depth exactly 0 for both); the second polygon starts
    // on an earlier row, so it is scanned first.
    let first = [
        px_vertex(5.0, 10.0, w, h, []),
        px_vertex(30.0, 10.0, w, h, []),
        px_vertex(30.0, 30.0, w, h, []),
        px_vertex(5.0, 30.0, w, h, []),
    ];
    let second = [
        px_vertex(10.0, 5.0, w, h, []),
        px_vertex(35.0, 5.0, w, h, []),
        px_vertex(35.0, 25.0, w, h, []),
        px_vertex(10.0, 25.0, w, h, []),
    ];
    let mut buf = FaceDepthBuffer::<0>::new(w, h);
    Rasterizer::new(w, h).rasterize(
        &[Polygon::new(&first, 7), Polygon::new(&second, 9)],
        &mut buf,
    );
    for (x, y, face) in [
        (15, 15, 7),
        (25, 20, 7),
        (12, 7, 9),
        (32, 27, 0),
        (7, 27, 7),
        (33, 7, 9),
    ] {
        let got = buf.get(x, y).map(|s| s.face_id).unwrap_or(0);
        assert_eq!(got, face, "pixel ({x}, {y})");
    }
}
