//! Deciding whether a face is a planar convex polygon, and splitting it into
//! triangles by ear clipping when it is not.
//!
//! scanlux draws faces (scene) and casts shadows from them (visibility); both
//! must agree on which faces are kept whole and how the others are split, so
//! that a shadow comes from exactly the triangles that are drawn. The
//! tolerances and the ear clipper therefore live here, once.
//!
//! Every tolerance is relative to the polygon's *diameter* (the diagonal of
//! its axis-aligned bounding box, metres) or is a sine, so the decisions do
//! not change when a scene is scaled.

use glam::{DVec2, DVec3};

/// Relative planarity tolerance: a polygon is planar when every vertex lies
/// within `PLANARITY_TOLERANCE × diameter` of the plane through its vertex
/// average with the given unit normal (see [`is_planar`]).
///
/// Reason: 1e-6 is far above the rounding of coordinates read from files
/// (f32 coordinates round at ≈6e-8 relative; f64 at ≈1e-16) and far below
/// anything visible in an image (1 µm on a 1 m face).
pub const PLANARITY_TOLERANCE: f64 = 1e-6;

/// Relative area tolerance: a polygon or triangle whose area is at most
/// `AREA_TOLERANCE × d²` (d its diameter, or a triangle's longest edge) is
/// degenerate (a sliver or a line).
///
/// Reason: 1e-12 keeps any face a modeller can make on purpose and drops
/// only those whose area is rounding noise.
pub const AREA_TOLERANCE: f64 = 1e-12;

/// Relative convexity tolerance: a turn at a vertex counts as clockwise
/// (concave) only when `(e1 × e2)·n < −CONVEXITY_TOLERANCE·|e1||e2|`, i.e. the
/// sine of the turning angle is below −1e-9.
///
/// Reason: collinear vertices (sine ≈ 0, from modelling tools or round-off of
/// a few ulps) must not make a convex face concave.
pub const CONVEXITY_TOLERANCE: f64 = 1e-9;

/// Tolerance on the total turning of a convex outline, in radians: a simple
/// convex polygon turns by exactly 2π; a star-shaped self-intersecting one by
/// a multiple of it. Reason: 1e-6 rad absorbs round-off of the atan2 sum.
pub const TURNING_TOLERANCE: f64 = 1e-6;

/// Diagonal of the axis-aligned bounding box of `points` (metres); zero for
/// no points.
pub fn diameter(points: &[DVec3]) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let lo = points
        .iter()
        .fold(DVec3::splat(f64::INFINITY), |a, &p| a.min(p));
    let hi = points
        .iter()
        .fold(DVec3::splat(f64::NEG_INFINITY), |a, &p| a.max(p));
    (hi - lo).length()
}

/// True when every vertex lies within [`PLANARITY_TOLERANCE`] × [`diameter`]
/// of the plane through the vertex average with unit normal `n`.
pub fn is_planar(points: &[DVec3], n: DVec3) -> bool {
    if points.is_empty() {
        return true;
    }
    let centroid = points.iter().copied().sum::<DVec3>() / points.len() as f64;
    let tol = PLANARITY_TOLERANCE * diameter(points);
    points.iter().all(|&p| (p - centroid).dot(n).abs() <= tol)
}

/// True when the outline is convex and simple about the unit normal `n`: no
/// clockwise turn beyond [`CONVEXITY_TOLERANCE`] (collinear vertices allowed)
/// and a total turning of 2π (so a pentagram, whose turns are all
/// counter-clockwise, is not convex). False for fewer than three vertices.
pub fn is_convex(points: &[DVec3], n: DVec3) -> bool {
    let k = points.len();
    if k < 3 {
        return false;
    }
    let mut turning = 0.0;
    for i in 0..k {
        let e1 = points[(i + 1) % k] - points[i];
        let e2 = points[(i + 2) % k] - points[(i + 1) % k];
        let s = e1.cross(e2).dot(n);
        if s < -CONVEXITY_TOLERANCE * e1.length() * e2.length() {
            return false;
        }
        turning += s.atan2(e1.dot(e2));
    }
    (turning - std::f64::consts::TAU).abs() <= TURNING_TOLERANCE
}

/// Ear clipping of a simple (possibly concave) polygon, projected onto the
/// plane with unit normal `n`; vertices counter-clockwise about `n`.
///
/// Returns triangles as indices into `points`, each counter-clockwise about
/// `n` (the polygon's winding), tiling the polygon. Triangles whose area is
/// at most [`AREA_TOLERANCE`] × (longest edge)² are left out, so collinear
/// or repeated vertices yield no slivers and a degenerate polygon (a line, a
/// point, fewer than three vertices) yields no triangles.
///
/// A corner is an ear when it turns counter-clockwise and no other vertex
/// lies in or on its triangle. When no clean ear exists (self-intersecting
/// outlines, repeated vertices touching a candidate), the vertex with the
/// largest signed turn is cut instead, so the loop always terminates after
/// `points.len() − 3` cuts and never panics. O(n³) per face — fine for the
/// face sizes scenes have.
pub fn ear_clip(points: &[DVec3], n: DVec3) -> Vec<[usize; 3]> {
    if points.len() < 3 {
        return Vec::new();
    }
    // 2-D frame in the plane, relative to the first vertex so that faces far
    // from the origin keep their accuracy; CCW about `n` stays CCW.
    let u = n.any_orthonormal_vector();
    let v = n.cross(u);
    let origin = points[0];
    let p2: Vec<DVec2> = points
        .iter()
        .map(|&p| DVec2::new((p - origin).dot(u), (p - origin).dot(v)))
        .collect();
    let cross = |a: DVec2, b: DVec2, c: DVec2| (b - a).perp_dot(c - a);
    let mut ring: Vec<usize> = (0..points.len()).collect();
    let mut out = Vec::with_capacity(points.len() - 2);
    while ring.len() > 3 {
        let m = ring.len();
        let corner = |k: usize| (ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]);
        let ear = (0..m).find(|&k| {
            let (a, b, c) = corner(k);
            if cross(p2[a], p2[b], p2[c]) <= 0.0 {
                return false; // reflex or flat corner: not an ear
            }
            !ring.iter().any(|&q| {
                q != a
                    && q != b
                    && q != c
                    && cross(p2[a], p2[b], p2[q]) >= 0.0
                    && cross(p2[b], p2[c], p2[q]) >= 0.0
                    && cross(p2[c], p2[a], p2[q]) >= 0.0
            })
        });
        let k = ear.unwrap_or_else(|| {
            // No clean ear: cut the vertex with the largest signed turn.
            let turn = |k: usize| {
                let (a, b, c) = corner(k);
                cross(p2[a], p2[b], p2[c])
            };
            (0..m)
                .max_by(|&i, &j| turn(i).total_cmp(&turn(j)))
                .unwrap_or(0)
        });
        let (a, b, c) = corner(k);
        out.push([a, b, c]);
        ring.remove(k);
    }
    out.push([ring[0], ring[1], ring[2]]);
    out.retain(|t| {
        let [a, b, c] = t.map(|i| points[i]);
        let d = (b - a).length().max((c - a).length()).max((c - b).length());
        0.5 * (b - a).cross(c - a).length() > AREA_TOLERANCE * d * d
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec3 {
        DVec3::new(x, y, 0.0)
    }

    /// Signed areas about +z of the triangles; checks each keeps the winding.
    fn signed_areas(points: &[DVec3], tris: &[[usize; 3]]) -> Vec<f64> {
        tris.iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| points[i]);
                0.5 * (b - a).cross(c - a).z
            })
            .collect()
    }

    /// Shoelace area of an outline in the xy plane (independent of Newell).
    fn shoelace(points: &[DVec3]) -> f64 {
        let k = points.len();
        0.5 * (0..k)
            .map(|i| {
                let (p, q) = (points[i], points[(i + 1) % k]);
                p.x * q.y - q.x * p.y
            })
            .sum::<f64>()
    }

    #[test]
    fn concave_l_is_tiled_by_four_ccw_triangles() {
        let l = [
            v(0., 0.),
            v(2., 0.),
            v(2., 1.),
            v(1., 1.),
            v(1., 2.),
            v(0., 2.),
        ];
        let tris = ear_clip(&l, DVec3::Z);
        assert_eq!(tris.len(), 4);
        let areas = signed_areas(&l, &tris);
        assert!(areas.iter().all(|&a| a > 0.0), "{areas:?}");
        assert!((areas.iter().sum::<f64>() - 3.0).abs() < 1e-12);
        // No triangle may cover the notch (1.5, 1.5) outside the L.
        let notch = DVec3::new(1.5, 1.5, 0.0);
        for t in &tris {
            let [a, b, c] = t.map(|i| l[i]);
            let inside = [(a, b), (b, c), (c, a)]
                .iter()
                .all(|&(p, q)| (q - p).cross(notch - p).z > 0.0);
            assert!(!inside, "triangle {t:?} covers the notch");
        }
    }

    #[test]
    fn simple_star_areas_sum_to_the_outline_area() {
        // Ten-point star (alternating radii 1 and 0.4): simple, very concave.
        let star: Vec<DVec3> = (0..10)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 10.0;
                let r = if k % 2 == 0 { 1.0 } else { 0.4 };
                v(r * a.cos(), r * a.sin())
            })
            .collect();
        let tris = ear_clip(&star, DVec3::Z);
        assert_eq!(tris.len(), 8);
        let areas = signed_areas(&star, &tris);
        assert!(areas.iter().all(|&a| a > 0.0), "{areas:?}");
        // Ten triangles (centre, outer point, next inner point) with sides 1
        // and 0.4 at an angle of 36°.
        let exact = 10.0 * 0.5 * 1.0 * 0.4 * (std::f64::consts::TAU / 10.0).sin();
        assert!((shoelace(&star) - exact).abs() < 1e-12);
        assert!((areas.iter().sum::<f64>() - exact).abs() < 1e-12);
        assert!(!is_convex(&star, DVec3::Z));
    }

    #[test]
    fn collinear_and_repeated_vertices_leave_no_slivers() {
        // Square with a collinear midpoint on the bottom edge and a repeated
        // corner.
        let p = [
            v(0., 0.),
            v(0.5, 0.),
            v(1., 0.),
            v(1., 1.),
            v(1., 1.),
            v(0., 1.),
        ];
        let tris = ear_clip(&p, DVec3::Z);
        let areas = signed_areas(&p, &tris);
        assert!(areas.iter().all(|&a| a > 0.0), "{areas:?}");
        assert!((areas.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(tris.len() <= 3);
    }

    #[test]
    fn degenerate_polygons_give_no_triangles() {
        let line = [v(0., 0.), v(1., 0.), v(2., 0.), v(3., 0.)];
        assert!(ear_clip(&line, DVec3::Z).is_empty());
        let point = [v(1., 1.), v(1., 1.), v(1., 1.)];
        assert!(ear_clip(&point, DVec3::Z).is_empty());
        assert!(ear_clip(&line[..2], DVec3::Z).is_empty());
        assert!(ear_clip(&[], DVec3::Z).is_empty());
    }

    #[test]
    fn far_from_origin_l_keeps_its_area() {
        let o = DVec3::new(1e5, -1e5, 3e4);
        let l: Vec<DVec3> = [
            v(0., 0.),
            v(2., 0.),
            v(2., 1.),
            v(1., 1.),
            v(1., 2.),
            v(0., 2.),
        ]
        .iter()
        .map(|&p| p + o)
        .collect();
        let tris = ear_clip(&l, DVec3::Z);
        assert_eq!(tris.len(), 4);
        let total: f64 = signed_areas(&l, &tris).iter().sum();
        assert!((total - 3.0).abs() < 1e-9, "area {total}");
    }

    #[test]
    fn planarity_is_relative_to_the_diameter() {
        let sq = |s: f64, warp: f64| {
            [
                DVec3::new(0., 0., 0.),
                DVec3::new(s, 0., 0.),
                DVec3::new(s, s, warp),
                DVec3::new(0., s, 0.),
            ]
        };
        // Vertex-average plane z = warp/4: deviations ±warp/4 (and 3·warp/4).
        let d = 2f64.sqrt();
        let limit = PLANARITY_TOLERANCE * d;
        assert!(is_planar(&sq(1.0, 0.5 * limit), DVec3::Z));
        assert!(!is_planar(&sq(1.0, 2.0 * limit), DVec3::Z));
        assert!(is_planar(&sq(1e3, 0.5 * limit * 1e3), DVec3::Z));
        assert!(!is_planar(&sq(1e3, 2.0 * limit * 1e3), DVec3::Z));
    }

    #[test]
    fn convexity_allows_collinear_vertices_but_not_stars_or_notches() {
        let sq = [v(0., 0.), v(0.5, 0.), v(1., 0.), v(1., 1.), v(0., 1.)];
        assert!(is_convex(&sq, DVec3::Z));
        assert!(!is_convex(&sq, -DVec3::Z));
        let pentagram: Vec<DVec3> = (0..5)
            .map(|k| {
                let a = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                v(a.cos(), a.sin())
            })
            .collect();
        assert!(!is_convex(&pentagram, DVec3::Z));
        let l = [
            v(0., 0.),
            v(2., 0.),
            v(2., 1.),
            v(1., 1.),
            v(1., 2.),
            v(0., 2.),
        ];
        assert!(!is_convex(&l, DVec3::Z));
        assert!(!is_convex(&l[..2], DVec3::Z));
    }
}
