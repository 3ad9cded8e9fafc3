//! Small exact golden images.
//!
//! References live in `tests/golden/<case>.png`. A mismatch writes
//! `actual.png`, `expected.png` and `diff.png` to
//! `target/tmp/golden-failures/<case>/` and prints where. Regenerating is a
//! deliberate switch: `BLESS=1 cargo test -p scanlux-raster --test it golden`
//! rewrites the references (review them before committing). A missing
//! reference is a failure unless blessing.
//!
//! The comparison is exact: coverage is integer arithmetic after snapping,
//! and colours come from +, −, ×, ÷ only (no transcendental functions in the
//! rasterizer or in these scenes), which IEEE 754 makes bit-reproducible.

use std::path::PathBuf;

use image::{Rgb, RgbImage};
use scanlux_geom::DVec3;
use scanlux_raster::{AttributeBuffer, Polygon, Rasterizer, Vertex};

use crate::common::{Camera, px_vertex};

fn to_image(buf: &AttributeBuffer<3>) -> RgbImage {
    let q = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    RgbImage::from_fn(buf.width(), buf.height(), |x, y| {
        let [r, g, b] = buf.get(x, y).expect("inside");
        Rgb([q(r), q(g), q(b)])
    })
}

fn assert_golden(case: &str, actual: &RgbImage) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let reference = root.join(format!("{case}.png"));
    if std::env::var_os("BLESS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(&root).expect("create tests/golden");
        actual.save(&reference).expect("write golden");
        eprintln!("blessed {}", reference.display());
        return;
    }
    let expected = match image::open(&reference) {
        Ok(img) => img.to_rgb8(),
        Err(e) => panic!(
            "missing or unreadable golden {} ({e}); run with BLESS=1 to create it",
            reference.display()
        ),
    };
    if expected == *actual {
        return;
    }
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("golden-failures")
        .join(case);
    std::fs::create_dir_all(&out).expect("create failure dir");
    let (w, h) = (
        actual.width().max(expected.width()),
        actual.height().max(expected.height()),
    );
    let mut differing = 0;
    let diff = RgbImage::from_fn(w, h, |x, y| {
        let a = actual.get_pixel_checked(x, y);
        let e = expected.get_pixel_checked(x, y);
        if a == e {
            let v = a.map_or(0, |p| p.0[0] / 4);
            Rgb([v, v, v])
        } else {
            differing += 1;
            Rgb([255, 0, 0])
        }
    });
    actual.save(out.join("actual.png")).expect("write actual");
    expected
        .save(out.join("expected.png"))
        .expect("write expected");
    diff.save(out.join("diff.png")).expect("write diff");
    panic!(
        "golden {case}: {differing} pixels differ (sizes {}×{} vs {}×{}); see {}/{{actual,expected,diff}}.png",
        actual.width(),
        actual.height(),
        expected.width(),
        expected.height(),
        out.display()
    );
}

fn render(cam: &Camera, lists: &[Vec<Vertex<3>>]) -> RgbImage {
    let polys: Vec<_> = lists
        .iter()
        .enumerate()
        .map(|(k, v)| Polygon::new(v, k as u32))
        .collect();
    let mut buf = AttributeBuffer::new(cam.width, cam.height, [0.0; 3]);
    let stats = Rasterizer::new(cam.width, cam.height).rasterize(&polys, &mut buf);
    assert!(stats.accounted());
    to_image(&buf)
}

#[test]
fn golden_cube_in_perspective() {
    let cam = Camera::new(96, 72);
    // A unit cube rotated by exact rational rotations (cos 0.8, sin 0.6
    // about y, then the same about x), 3.6 m in front of the eye.
    let rot = |p: DVec3| {
        let (c1, s1) = (0.8, 0.6);
        let q = DVec3::new(c1 * p.x + s1 * p.z, p.y, -s1 * p.x + c1 * p.z);
        let (c2, s2) = (0.8, 0.6);
        DVec3::new(q.x, c2 * q.y - s2 * q.z, s2 * q.y + c2 * q.z) + DVec3::new(0.1, -0.2, -3.6)
    };
    let c = |x: f64, y: f64, z: f64| rot(DVec3::new(x, y, z) * 0.9);
    let faces = [
        [
            c(-1., -1., 1.),
            c(1., -1., 1.),
            c(1., 1., 1.),
            c(-1., 1., 1.),
        ],
        [
            c(1., -1., -1.),
            c(-1., -1., -1.),
            c(-1., 1., -1.),
            c(1., 1., -1.),
        ],
        [
            c(1., -1., 1.),
            c(1., -1., -1.),
            c(1., 1., -1.),
            c(1., 1., 1.),
        ],
        [
            c(-1., -1., -1.),
            c(-1., -1., 1.),
            c(-1., 1., 1.),
            c(-1., 1., -1.),
        ],
        [
            c(-1., 1., 1.),
            c(1., 1., 1.),
            c(1., 1., -1.),
            c(-1., 1., -1.),
        ],
        [
            c(-1., -1., -1.),
            c(1., -1., -1.),
            c(1., -1., 1.),
            c(-1., -1., 1.),
        ],
    ];
    let base = [
        [0.9, 0.2, 0.2],
        [0.2, 0.9, 0.2],
        [0.2, 0.3, 0.9],
        [0.9, 0.9, 0.2],
        [0.2, 0.9, 0.9],
        [0.9, 0.3, 0.9],
    ];
    // Colour varies linearly with world position, so perspective-correct
    // interpolation shows in the picture.
    let lists: Vec<_> = faces
        .iter()
        .zip(base)
        .map(|(f, b)| {
            cam.vertices(f, |p| {
                let t = 0.75 + 0.25 * (p.x + p.y);
                [b[0] * t, b[1] * t, b[2] * t]
            })
        })
        .collect();
    assert_golden("cube_in_perspective", &render(&cam, &lists));
}

#[test]
fn golden_concave_star() {
    let (w, h) = (64, 64);
    let pts = [
        (32.0, 3.5),
        (39.25, 23.0),
        (60.5, 23.5),
        (43.5, 36.0),
        (50.0, 58.5),
        (32.0, 45.0),
        (14.0, 58.5),
        (20.5, 36.0),
        (3.5, 23.5),
        (24.75, 23.0),
    ];
    let verts: Vec<_> = pts
        .iter()
        .map(|&(x, y)| px_vertex(x, y, w, h, [x / 64.0, 0.8, y / 64.0]))
        .collect();
    let cam = Camera::new(w, h);
    assert_golden("concave_star", &render(&cam, &[verts]));
}

#[test]
fn golden_overlapping_and_interpenetrating() {
    let cam = Camera::new(96, 72);
    let quad = |c: DVec3, hx: f64, hy: f64, gx: f64, gy: f64| -> Vec<DVec3> {
        [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
            .iter()
            .map(|&(x, y)| DVec3::new(c.x + x, c.y + y, c.z + gx * x + gy * y))
            .collect()
    };
    let colour = |rgb: [f64; 3]| {
        move |p: DVec3| {
            [
                rgb[0] * (1.2 + 0.1 * p.z),
                rgb[1],
                rgb[2] * (0.6 - 0.2 * p.y),
            ]
        }
    };
    // Back plane; two planes crossing each other through its middle; a
    // triangle in front overlapping all three.
    let back = quad(DVec3::new(0.0, 0.0, -6.0), 2.0, 1.4, 0.0, 0.0);
    let cross_a = quad(DVec3::new(-0.2, 0.1, -4.0), 1.2, 0.7, 1.0, 0.0);
    let cross_b = quad(DVec3::new(0.2, -0.1, -4.0), 1.2, 0.8, -1.0, 0.5);
    let front = [
        DVec3::new(-1.5, -1.2, -3.0),
        DVec3::new(0.2, -1.0, -3.2),
        DVec3::new(-0.9, 0.4, -2.8),
    ];
    let lists = vec![
        cam.vertices(&back, colour([0.3, 0.3, 0.8])),
        cam.vertices(&cross_a, colour([0.9, 0.4, 0.1])),
        cam.vertices(&cross_b, colour([0.2, 0.8, 0.3])),
        // Gouraud colours on a triangle: each vertex's value reproduced.
        vec![
            Vertex::new(cam.clip_from_eye() * front[0].extend(1.0), [1.0, 0.0, 0.0]),
            Vertex::new(cam.clip_from_eye() * front[1].extend(1.0), [0.0, 1.0, 0.0]),
            Vertex::new(cam.clip_from_eye() * front[2].extend(1.0), [0.0, 0.0, 1.0]),
        ],
    ];
    assert_golden("overlapping_and_interpenetrating", &render(&cam, &lists));
}
