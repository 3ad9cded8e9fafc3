//! Convex query volumes: the light triangle, the pyramid from a receiver to an
//! area source, the convex hull of a face and a source.
//!
//! A volume is kept as its bounding box plus a set of *supporting planes*
//! (planes with every point of the set on their inner side). Any set of
//! supporting planes bounds a convex region containing the hull, so the
//! rejection tests below are conservative: they never drop a polygon that
//! meets the hull, and may keep a few that do not (the exact visibility code
//! then finds they hide nothing).
//!
//! The planes are found by brute force: every plane through three of the
//! points, plus, when those three span a plane holding the whole set (a flat
//! set), the planes through two of them perpendicular to it, kept when they
//! support the set. That is cubic in the
//! point count, which is why sets above [`MAX_HULL_POINTS`] keep only
//! their box.

use crate::tolerance::{MAX_BRIDGE_HULL_POINTS, MAX_HULL_POINTS};
use scanlux_geom::{Bounds3, DVec3};

/// A convex region given by its box and outward supporting planes.
#[derive(Clone, Debug)]
pub(crate) struct ConvexVolume {
    /// Bounding box, grown by `tol`.
    pub bounds: Bounds3,
    /// The supporting planes as (outward unit normal n, offset n·a + tol for
    /// a point a on the plane): a point x is outside by more than `tol`
    /// when n·x > offset. One dot product per test instead of a difference
    /// and a dot product; the two forms differ by rounding of the offset
    /// (about 10⁻¹⁴ m at room coordinates), far inside `tol`, so the tests
    /// stay conservative.
    planes: Vec<(DVec3, f64)>,
    /// Coincidence tolerance in metres.
    tol: f64,
}

impl ConvexVolume {
    /// The convex hull of `points` (conservatively), with coincidence
    /// tolerance `tol` metres.
    pub fn from_points(points: &[DVec3], tol: f64) -> Self {
        let b = Bounds3::from_points(points.iter().copied());
        let bounds = Bounds3 {
            min: b.min - DVec3::splat(tol),
            max: b.max + DVec3::splat(tol),
        };
        let mut planes = Vec::new();
        let n = points.len();
        if n <= MAX_HULL_POINTS {
            // Adds the plane (and its flip) where it supports the set;
            // returns whether every point lies on it (a flat set).
            let mut consider =
                |normal: DVec3, at: DVec3| support(points, normal, at, tol, &mut planes);
            for i in 0..n {
                for j in i + 1..n {
                    for k in j + 1..n {
                        let (a, b, c) = (points[i], points[j], points[k]);
                        let normal = (b - a).cross(c - a);
                        if normal.length_squared() == 0.0 {
                            continue;
                        }
                        // Side planes (through an edge, perpendicular to the
                        // three-point plane) bound a flat set; a solid set's
                        // hull faces are all three-point planes.
                        if consider(normal, a) {
                            consider((b - a).cross(normal), a);
                            consider((c - b).cross(normal), b);
                            consider((a - c).cross(normal), c);
                        }
                    }
                }
            }
            dedup_planes(&mut planes);
        }
        Self::new(bounds, planes, tol)
    }

    /// The convex hull of two convex polygons `a` and `b` (metres; each in
    /// boundary order, or one or two points: a point or a segment source),
    /// with coincidence tolerance `tol` metres: the same region as
    /// [`ConvexVolume::from_points`] of all their points, found faster.
    ///
    /// A facet of the hull of two convex polygons in different planes is
    /// one of their planes or holds an edge of one and a vertex of the
    /// other (a facet meets each polygon in a face of it: a vertex or an
    /// edge, or the whole polygon), so those planes are the only ones tried:
    /// 2·|a|·|b| + 2 instead of every triple of points. Each is kept only
    /// where it supports every point, as in `from_points`, so input that is
    /// not convex or not in order still gives a conservative volume (a
    /// looser one). Coplanar polygons (a flat set) and sets of more than
    /// [`MAX_BRIDGE_HULL_POINTS`] points take `from_points`.
    pub fn from_polygons(a: &[DVec3], b: &[DVec3], tol: f64) -> Self {
        let points: Vec<DVec3> = a.iter().chain(b).copied().collect();
        let n = points.len();
        if n <= 3 || n > MAX_BRIDGE_HULL_POINTS {
            return Self::from_points(&points, tol);
        }
        let bb = Bounds3::from_points(points.iter().copied());
        let bounds = Bounds3 {
            min: bb.min - DVec3::splat(tol),
            max: bb.max + DVec3::splat(tol),
        };
        let mut planes = Vec::new();
        let mut flat = false;
        let mut consider = |normal: DVec3, at: DVec3| {
            flat |= support(&points, normal, at, tol, &mut planes);
        };
        for poly in [a, b] {
            if poly.len() >= 3 {
                consider(scanlux_geom::polygon::newell_normal(poly), poly[0]);
            }
        }
        for (p, q) in [(a, b), (b, a)] {
            let edges = match p.len() {
                0 | 1 => 0,
                2 => 1,
                k => k,
            };
            for i in 0..edges {
                let (e0, e1) = (p[i], p[(i + 1) % p.len()]);
                for &v in q {
                    consider((e1 - e0).cross(v - e0), e0);
                }
            }
        }
        if flat {
            return Self::from_points(&points, tol);
        }
        dedup_planes(&mut planes);
        Self::new(bounds, planes, tol)
    }

    /// The volume of box `bounds` and supporting `planes` (outward unit
    /// normal, point on the plane), coincidence tolerance `tol` metres.
    fn new(bounds: Bounds3, planes: Vec<(DVec3, DVec3)>, tol: f64) -> Self {
        Self {
            bounds,
            planes: planes
                .into_iter()
                .map(|(n, at)| (n, n.dot(at) + tol))
                .collect(),
            tol,
        }
    }

    /// False when the box `b` certainly does not meet the volume.
    pub fn may_overlap_box(&self, b: &Bounds3) -> bool {
        if !self.bounds.overlaps(b) {
            return false;
        }
        self.planes.iter().all(|&(n, offset)| {
            // The box corner furthest inside (against the outward normal).
            let corner = DVec3::new(
                if n.x > 0.0 { b.min.x } else { b.max.x },
                if n.y > 0.0 { b.min.y } else { b.max.y },
                if n.z > 0.0 { b.min.z } else { b.max.z },
            );
            n.dot(corner) <= offset
        })
    }

    /// False when the convex polygon (with unit `normal`) certainly does not
    /// meet the volume; `points` are the volume's own defining points, used
    /// for the polygon-plane separating test.
    pub fn may_overlap_polygon(&self, vertices: &[DVec3], normal: DVec3, points: &[DVec3]) -> bool {
        let b = Bounds3::from_points(vertices.iter().copied());
        if !self.bounds.overlaps(&b) {
            return false;
        }
        for &(n, offset) in &self.planes {
            if vertices.iter().all(|&v| n.dot(v) > offset) {
                return false;
            }
        }
        // The polygon's own plane separates when every point of the set is
        // strictly on one side of it.
        let o = vertices[0];
        let above = points.iter().all(|&q| normal.dot(q - o) > self.tol);
        let below = points.iter().all(|&q| normal.dot(q - o) < -self.tol);
        !(above || below)
    }
}

/// Adds the plane through `at` with normal `normal` (any length), and its
/// flip, to `planes` where it supports `points` (every point on its inner
/// side within `tol`); returns whether every point lies on it (a flat set).
/// A zero normal adds nothing.
fn support(
    points: &[DVec3],
    normal: DVec3,
    at: DVec3,
    tol: f64,
    planes: &mut Vec<(DVec3, DVec3)>,
) -> bool {
    let Some(normal) = normal.try_normalize() else {
        return false;
    };
    let mut max = f64::NEG_INFINITY;
    let mut min = f64::INFINITY;
    for &q in points {
        let d = normal.dot(q - at);
        max = max.max(d);
        min = min.min(d);
    }
    if max <= tol {
        planes.push((normal, at));
    }
    if min >= -tol {
        planes.push((-normal, at));
    }
    max <= tol && min >= -tol
}

/// Removes planes that repeat an earlier one (same normal, same offset).
fn dedup_planes(planes: &mut Vec<(DVec3, DVec3)>) {
    let mut kept: Vec<(DVec3, DVec3)> = Vec::with_capacity(planes.len());
    for &(n, at) in planes.iter() {
        let dup = kept.iter().any(|&(m, bt)| {
            n.dot(m) > 1.0 - 1e-15 && m.dot(at - bt).abs() <= f64::EPSILON * at.abs().max_element()
        });
        if !dup {
            kept.push((n, at));
        }
    }
    *planes = kept;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Vec<DVec3> {
        vec![DVec3::from(a), DVec3::from(b), DVec3::from(c)]
    }

    #[test]
    fn flat_triangle_volume_rejects_polygons_beside_it() {
        let t = tri([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        let v = ConvexVolume::from_points(&t, 1e-12);
        // A vertical square crossing the triangle.
        let crossing = vec![
            DVec3::new(0.2, -1.0, -1.0),
            DVec3::new(0.2, 2.0, -1.0),
            DVec3::new(0.2, 2.0, 1.0),
            DVec3::new(0.2, -1.0, 1.0),
        ];
        assert!(v.may_overlap_polygon(&crossing, DVec3::X, &t));
        // Same square moved beyond the hypotenuse (x + y > 1 everywhere
        // inside the box of the triangle's region is not enough: shift it).
        let beside: Vec<DVec3> = crossing
            .iter()
            .map(|&p| p + DVec3::new(0.0, 3.0, 0.0))
            .collect();
        assert!(!v.may_overlap_polygon(&beside, DVec3::X, &t));
        // A polygon above the plane.
        let above: Vec<DVec3> = t.iter().map(|&p| p + DVec3::new(0.0, 0.0, 0.5)).collect();
        assert!(!v.may_overlap_polygon(&above, DVec3::Z, &t));
        // A small triangle just past the hypotenuse, inside the bounding box.
        let past = tri([0.9, 0.9, -0.1], [0.95, 0.9, 0.1], [0.9, 0.95, 0.1]);
        let n = scanlux_geom::polygon::unit_normal(&past).unwrap();
        assert!(!v.may_overlap_polygon(&past, n, &t));
    }

    #[test]
    fn box_test_rejects_boxes_outside_a_tetrahedron_face() {
        let pts = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
        let v = ConvexVolume::from_points(&pts, 1e-12);
        let inside = Bounds3::from_points([DVec3::splat(0.1), DVec3::splat(0.2)]);
        let outside = Bounds3::from_points([DVec3::splat(0.8), DVec3::splat(0.9)]);
        assert!(v.may_overlap_box(&inside));
        assert!(!v.may_overlap_box(&outside));
    }

    /// A small deterministic generator (xorshift) for the comparison below.
    fn next(state: &mut u64) -> f64 {
        *state ^= *state << 13;
        *state ^= *state >> 7;
        *state ^= *state << 17;
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn two_polygons_give_the_hull_the_point_search_finds() {
        // A receiver region (a quadrilateral tile hull on a floor) under a
        // point, a segment and an area source: the bridge planes must give
        // the same accept/reject answers as every triple of points, for
        // random boxes and triangles around the hull.
        let region = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.4, 0.0, 0.05),
            DVec3::new(0.45, 0.0, 0.5),
            DVec3::new(-0.05, 0.0, 0.4),
        ];
        let sources = [
            vec![DVec3::new(0.3, 2.5, 0.2)],
            vec![DVec3::new(-0.5, 2.7, 0.1), DVec3::new(0.7, 2.7, 0.3)],
            vec![
                DVec3::new(-0.3, 2.8, -0.3),
                DVec3::new(-0.3, 2.8, 0.3),
                DVec3::new(0.3, 2.8, 0.3),
                DVec3::new(0.3, 2.8, -0.3),
            ],
        ];
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut rejected = 0;
        for source in &sources {
            let mut all = region.clone();
            all.extend_from_slice(source);
            let brute = ConvexVolume::from_points(&all, 1e-12);
            let fast = ConvexVolume::from_polygons(&region, source, 1e-12);
            for _ in 0..2000 {
                let mut r = || DVec3::new(next(&mut state), next(&mut state), next(&mut state));
                let c = DVec3::new(-1.0, -0.5, -1.0) + r() * DVec3::new(2.5, 3.5, 2.5);
                let b = Bounds3::from_points([c, c + r() * 0.3]);
                assert_eq!(fast.may_overlap_box(&b), brute.may_overlap_box(&b), "{b:?}");
                let t = vec![c, c + r() * 0.4, c + r() * 0.4];
                let Some(n) = scanlux_geom::polygon::unit_normal(&t) else {
                    continue;
                };
                let (f, g) = (
                    fast.may_overlap_polygon(&t, n, &all),
                    brute.may_overlap_polygon(&t, n, &all),
                );
                assert_eq!(f, g, "{t:?}");
                rejected += usize::from(!f);
            }
        }
        // The comparison is not trivial: most probes are rejected, some kept.
        assert!(rejected > 3000 && rejected < 5900, "{rejected}");
    }
}
