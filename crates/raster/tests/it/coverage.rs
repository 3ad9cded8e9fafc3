//! Coverage: fill rule, concave polygons, analytic pixel counts.

use scanlux_geom::{DVec2, DVec3};
use scanlux_raster::{CountSink, HiddenSurface, Polygon, Rasterizer};

use crate::common::{Camera, polygons, px_vertex, robust_inside, winding_number};

/// A 5-pointed star (10 vertices, concave) centred at `(cx, cy)` px.
fn star(cx: f64, cy: f64, r_out: f64, r_in: f64) -> Vec<DVec2> {
    (0..10)
        .map(|k| {
            let r = if k % 2 == 0 { r_out } else { r_in };
            let a = std::f64::consts::PI * (0.5 + 0.2 * f64::from(k));
            DVec2::new(cx + r * a.cos(), cy - r * a.sin())
        })
        .collect()
}

#[test]
fn concave_star_covers_exactly_the_pixel_centres_inside() {
    let (w, h) = (64, 48);
    let outline = star(31.3, 24.7, 22.0, 9.0);
    let verts: Vec<_> = outline
        .iter()
        .map(|p| px_vertex(p.x, p.y, w, h, []))
        .collect();
    let mut sink = CountSink::new(w, h);
    let stats = Rasterizer::new(w, h).rasterize(&[Polygon::new(&verts, 0)], &mut sink);
    assert_eq!(stats.rasterized, 1);
    let mut skipped = 0;
    for j in 0..h {
        for i in 0..w {
            let inside = |x: f64, y: f64| winding_number(&outline, DVec2::new(x, y)) != 0;
            match robust_inside(inside, i, j) {
                Some(expected) => {
                    assert_eq!(sink.hits(i, j), u32::from(expected), "pixel ({i}, {j})")
                }
                None => skipped += 1,
            }
        }
    }
    assert!(
        skipped <= 4,
        "{skipped} pixel centres too close to the outline to judge"
    );
}

#[test]
fn square_covers_its_pixel_centres_once() {
    let (w, h) = (16, 16);
    let v = |x, y| px_vertex(x, y, w, h, []);
    // Corners exactly on pixel centres: left/top edges included, right/bottom not.
    let square = vec![v(2.5, 3.5), v(10.5, 3.5), v(10.5, 9.5), v(2.5, 9.5)];
    let lists = [square];
    let mut sink = CountSink::new(w, h);
    Rasterizer::new(w, h).rasterize(&polygons(&lists), &mut sink);
    for j in 0..h {
        for i in 0..w {
            let inside = (2..10).contains(&i) && (3..9).contains(&j);
            assert_eq!(sink.hits(i, j), u32::from(inside), "pixel ({i}, {j})");
        }
    }
}

#[test]
fn two_triangles_sharing_a_diagonal_cover_the_quad_once() {
    let (w, h) = (32, 32);
    let v = |x, y| px_vertex(x, y, w, h, []);
    // The diagonal passes exactly through pixel centres (x = y).
    let lists = [
        vec![v(0.5, 0.5), v(20.5, 0.5), v(20.5, 20.5)],
        vec![v(0.5, 0.5), v(20.5, 20.5), v(0.5, 20.5)],
    ];
    let mut sink = CountSink::new(w, h);
    Rasterizer::new(w, h)
        .with_hidden_surface(HiddenSurface::Disabled)
        .rasterize(&polygons(&lists), &mut sink);
    assert_eq!(sink.max_hits(), 1, "double hit at {:?}", sink.first_over(1));
    assert_eq!(sink.covered(), 20 * 20);
}

#[test]
fn perspective_concave_polygon_matches_ray_oracle() {
    let cam = Camera::new(80, 60);
    // An L-shaped (concave) polygon tilted in depth.
    let eye: Vec<DVec3> = [
        (-1.0, -1.0),
        (1.2, -1.0),
        (1.2, -0.2),
        (-0.3, -0.2),
        (-0.3, 1.0),
        (-1.0, 1.0),
    ]
    .iter()
    .map(|&(x, y)| DVec3::new(x, y, -3.0 - 0.8 * x + 0.3 * y))
    .collect();
    let verts = cam.vertices(&eye, |_| []);
    let mut sink = CountSink::new(cam.width, cam.height);
    Rasterizer::new(cam.width, cam.height).rasterize(&[Polygon::new(&verts, 0)], &mut sink);
    let mut skipped = 0;
    for j in 0..cam.height {
        for i in 0..cam.width {
            match robust_inside(|x, y| cam.hit(&eye, x, y).is_some(), i, j) {
                Some(e) => assert_eq!(sink.hits(i, j), u32::from(e), "pixel ({i}, {j})"),
                None => skipped += 1,
            }
        }
    }
    assert!(skipped <= 6, "{skipped} ambiguous pixels");
}
