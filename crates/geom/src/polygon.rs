//! Planar polygons given as vertex lists.
//!
//! A polygon is a slice of vertices in order; the edge from the last vertex
//! back to the first is implied. Normals follow the right-hand rule:
//! counter-clockwise seen from the front.
//!
//! All sums are taken relative to the first vertex, so that polygons far from
//! the origin (coordinates of 1e5 m) keep their accuracy: Newell's sum of
//! products of absolute coordinates would cancel catastrophically there.

use glam::DVec3;

/// Newell's normal: a vector perpendicular to the polygon's plane whose
/// length is twice its area (m²), pointing to the counter-clockwise side.
///
/// Robust for non-convex and slightly non-planar polygons; zero for fewer
/// than three vertices or collinear ones.
pub fn newell_normal(vertices: &[DVec3]) -> DVec3 {
    let Some(&origin) = vertices.first() else {
        return DVec3::ZERO;
    };
    let mut sum = DVec3::ZERO;
    for w in vertices.windows(2).skip(1) {
        sum += (w[0] - origin).cross(w[1] - origin);
    }
    sum
}

/// The unit normal of the polygon, or `None` when its area is zero.
pub fn unit_normal(vertices: &[DVec3]) -> Option<DVec3> {
    newell_normal(vertices).try_normalize()
}

/// The area of a planar polygon in m².
pub fn area(vertices: &[DVec3]) -> f64 {
    0.5 * newell_normal(vertices).length()
}

/// The vertex average (not the area centroid) in metres: a point inside any
/// convex polygon, used as a plane anchor. Zero for no vertices.
pub fn centroid(vertices: &[DVec3]) -> DVec3 {
    let Some(&origin) = vertices.first() else {
        return DVec3::ZERO;
    };
    let sum: DVec3 = vertices.iter().map(|&v| v - origin).sum();
    origin + sum / vertices.len() as f64
}

/// Is `p`, a point of the plane of the convex polygon `vertices`
/// (counter-clockwise about `normal`, which need not be unit), inside it or
/// on an edge: left of or on every edge, exactly (no tolerance).
pub fn in_convex(vertices: &[DVec3], normal: DVec3, p: DVec3) -> bool {
    let k = vertices.len();
    (0..k).all(|i| {
        let (a, b) = (vertices[i], vertices[(i + 1) % k]);
        (b - a).cross(p - a).dot(normal) >= 0.0
    })
}

/// The point of the convex polygon `vertices` (counter-clockwise about
/// `normal`, which need not be unit) nearest to `p`, a point of its plane
/// (metres): `p` itself when inside or on an edge, else the nearest point of
/// the nearest edge. For a shading point that rounding or a rasteriser's
/// coverage rule put a hair outside the face it shows. `p` for fewer than
/// three vertices.
pub fn nearest_in_convex(vertices: &[DVec3], normal: DVec3, p: DVec3) -> DVec3 {
    let k = vertices.len();
    if k < 3 || in_convex(vertices, normal, p) {
        return p;
    }
    let mut best = (f64::INFINITY, p);
    for i in 0..k {
        let (a, b) = (vertices[i], vertices[(i + 1) % k]);
        let ab = b - a;
        let len2 = ab.length_squared();
        let t = if len2 > 0.0 {
            ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = a + t * ab;
        let d = q.distance_squared(p);
        if d < best.0 {
            best = (d, q);
        }
    }
    best.1
}

/// Sutherland–Hodgman: the part of a convex polygon where
/// `normal·(x − origin) ≥ 0` (the front half-space of the plane through
/// `origin`; `normal` need not be unit).
///
/// Vertices exactly on the plane are kept; new vertices are placed where an
/// edge crosses the plane, interpolated from the signed distances (exact at
/// both ends, so a polygon touching the plane gains no sliver). The result
/// may have fewer than three vertices, which means nothing is in front.
pub fn clip_to_front(vertices: &[DVec3], origin: DVec3, normal: DVec3) -> Vec<DVec3> {
    let distances: Vec<f64> = vertices.iter().map(|&v| normal.dot(v - origin)).collect();
    clip_by_distances(vertices, &distances)
}

/// Sutherland–Hodgman with precomputed signed distances: keeps the part of
/// the convex polygon where the (affine) distance is ≥ 0.
///
/// `distances[i]` belongs to `vertices[i]`; the two slices must have equal
/// length (extra entries of the longer one are ignored).
pub fn clip_by_distances(vertices: &[DVec3], distances: &[f64]) -> Vec<DVec3> {
    let mut out = Vec::new();
    clip_by_distances_into(vertices, distances, &mut out);
    out
}

/// A half-space `m·(y − q) ≥ 0` (`m` need not be a unit vector).
pub type HalfSpace = (DVec3, DVec3);

/// Where [`subtract_convex`] puts the pieces it makes.
pub trait PieceSink {
    /// Takes one convex piece (vertices in order, metres).
    fn add(&mut self, piece: &[DVec3]);
}

/// One vector per piece.
impl PieceSink for Vec<Vec<DVec3>> {
    fn add(&mut self, piece: &[DVec3]) {
        self.push(piece.to_vec());
    }
}

/// Buffers [`subtract_convex`] reuses between calls: the signed distances,
/// their negations, the remainder and a clip's output, so that subtracting
/// allocates nothing once they have grown (only the sink may).
#[derive(Clone, Debug, Default)]
pub struct SubtractScratch {
    distances: Vec<f64>,
    negated: Vec<f64>,
    rest: Vec<DVec3>,
    clipped: Vec<DVec3>,
    /// The pieces made so far, one after another, and where each ends:
    /// handed to the sink only once the region is known to cut the piece.
    made: Vec<DVec3>,
    ends: Vec<usize>,
}

/// Adds convex `piece` minus the convex region `∩ spaces` to `out` as convex
/// pieces (at most one per half-space), dropping pieces of `min_area` m² or
/// less. A piece the region does not cut is added whole: one that lies
/// outside one of the half-spaces, and also one the region meets in no more
/// than `min_area` (a shadow beside the piece, or touching it along an edge
/// or at a corner, without any one of its half-spaces separating them),
/// instead of the pieces its half-spaces would have cut it into.
pub fn subtract_convex(
    piece: &[DVec3],
    spaces: &[HalfSpace],
    min_area: f64,
    out: &mut impl PieceSink,
    scratch: &mut SubtractScratch,
) {
    let SubtractScratch {
        distances: d,
        negated: neg,
        rest,
        clipped,
        made,
        ends,
    } = scratch;
    rest.clear();
    rest.extend_from_slice(piece);
    made.clear();
    ends.clear();
    for &(m, q) in spaces {
        d.clear();
        d.extend(rest.iter().map(|&v| m.dot(v - q)));
        if d.iter().all(|&x| x >= 0.0) {
            continue; // wholly inside this half-space
        }
        if d.iter().all(|&x| x <= 0.0) {
            out.add(piece); // the remainder is outside: the region misses the piece
            return;
        }
        neg.clear();
        neg.extend(d.iter().map(|&x| -x));
        clip_by_distances_into(rest, neg, clipped);
        if clipped.len() >= 3 && area(clipped) > min_area {
            made.extend_from_slice(clipped);
            ends.push(made.len());
        }
        clip_by_distances_into(rest, d, clipped);
        std::mem::swap(rest, clipped);
        if rest.len() < 3 {
            out.add(piece);
            return;
        }
    }
    if area(rest) <= min_area {
        out.add(piece);
        return;
    }
    let mut start = 0;
    for &end in ends.iter() {
        out.add(&made[start..end]);
        start = end;
    }
}

/// [`clip_by_distances`] into `out` (cleared first), so a caller clipping
/// in a loop reuses one buffer instead of allocating per clip.
pub fn clip_by_distances_into(vertices: &[DVec3], distances: &[f64], out: &mut Vec<DVec3>) {
    out.clear();
    let n = vertices.len().min(distances.len());
    if distances[..n].iter().all(|&d| d >= 0.0) {
        out.extend_from_slice(&vertices[..n]);
        return;
    }
    out.reserve(n + 1);
    for i in 0..n {
        let j = (i + 1) % n;
        let (a, b) = (vertices[i], vertices[j]);
        let (da, db) = (distances[i], distances[j]);
        if da >= 0.0 {
            out.push(a);
        }
        // A strict sign change: the edge crosses the plane between a and b.
        if (da > 0.0 && db < 0.0) || (da < 0.0 && db > 0.0) {
            let t = da / (da - db);
            out.push(a + (b - a) * t);
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn nearest_in_convex_keeps_inner_points_and_moves_outer_ones_to_the_boundary() {
        use super::nearest_in_convex;
        let sq = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(2.0, 2.0, 0.0),
            DVec3::new(0.0, 2.0, 0.0),
        ];
        let n = DVec3::Z;
        for p in [DVec3::new(1.0, 1.0, 0.0), DVec3::new(2.0, 0.5, 0.0)] {
            assert_eq!(nearest_in_convex(&sq, n, p), p);
        }
        // Beside an edge: straight onto it; past a corner: the corner.
        assert_eq!(
            nearest_in_convex(&sq, n, DVec3::new(1.5, -1e-12, 0.0)),
            DVec3::new(1.5, 0.0, 0.0)
        );
        assert_eq!(
            nearest_in_convex(&sq, n, DVec3::new(3.0, 3.0, 0.0)),
            DVec3::new(2.0, 2.0, 0.0)
        );
    }

    use super::*;
    use proptest::prelude::*;

    fn square_from(lo: f64, hi: f64) -> Vec<DVec3> {
        vec![
            DVec3::new(lo, lo, 0.0),
            DVec3::new(hi, lo, 0.0),
            DVec3::new(hi, hi, 0.0),
            DVec3::new(lo, hi, 0.0),
        ]
    }

    /// The half-spaces (inward normals) whose intersection is the square.
    fn square_spaces(lo: f64, hi: f64) -> Vec<HalfSpace> {
        vec![
            (DVec3::X, DVec3::splat(lo)),
            (DVec3::Y, DVec3::splat(lo)),
            (-DVec3::X, DVec3::splat(hi)),
            (-DVec3::Y, DVec3::splat(hi)),
        ]
    }

    #[test]
    fn subtracting_a_hole_leaves_the_ring_and_an_uncut_piece_whole() {
        /// Four pieces' areas summed, each to a few ulps of 1 m².
        const AREA_ROUNDING: f64 = 1e-15;
        let mut scratch = SubtractScratch::default();
        let mut cut = |piece: Vec<DVec3>, region: Vec<HalfSpace>| {
            let mut out: Vec<Vec<DVec3>> = Vec::new();
            subtract_convex(&piece, &region, 0.0, &mut out, &mut scratch);
            out
        };
        // Unit square minus the middle quarter: pieces tiling the ring.
        let ring = cut(square_from(0.0, 1.0), square_spaces(0.25, 0.75));
        assert_eq!(ring.len(), 4);
        let total: f64 = ring.iter().map(|p| area(p)).sum();
        assert!((total - 0.75).abs() < AREA_ROUNDING, "{total}");
        for p in &ring {
            // Every piece's vertex average lies outside the hole.
            let c = centroid(p);
            assert!(
                !(c.x > 0.25 && c.x < 0.75 && c.y > 0.25 && c.y < 0.75),
                "{p:?}"
            );
        }
        // A region that misses the piece leaves it as it was (the scratch
        // reused); a region covering it leaves nothing.
        let missed = cut(square_from(0.0, 1.0), square_spaces(2.0, 3.0));
        assert_eq!(missed, vec![square_from(0.0, 1.0)]);
        assert!(cut(square_from(0.25, 0.5), square_spaces(0.0, 1.0)).is_empty());
    }

    #[test]
    fn a_region_beside_the_piece_leaves_it_whole_though_no_side_separates_them() {
        // A triangle pointing at the unit square's corner (1, 1) from
        // beyond it: each of the two sides through its tip has square
        // corners on both sides, so no one half-space separates them, yet
        // they do not meet. Cutting along those sides would leave two
        // pieces; the square must come back whole.
        let tri = [
            DVec3::new(1.1, 1.1, 0.0),
            DVec3::new(3.0, 1.4, 0.0),
            DVec3::new(1.4, 3.0, 0.0),
        ];
        let spaces: Vec<HalfSpace> = (0..3)
            .map(|i| {
                let (a, b) = (tri[i], tri[(i + 1) % 3]);
                (DVec3::Z.cross(b - a), a)
            })
            .collect();
        let q = square_from(0.0, 1.0);
        let straddled = spaces
            .iter()
            .filter(|&&(m, o)| {
                q.iter().any(|&v| m.dot(v - o) > 0.0) && q.iter().any(|&v| m.dot(v - o) < 0.0)
            })
            .count();
        assert_eq!(
            straddled, 2,
            "the set-up must straddle both sides at the tip"
        );
        let mut out: Vec<Vec<DVec3>> = Vec::new();
        subtract_convex(&q, &spaces, 0.0, &mut out, &mut SubtractScratch::default());
        assert_eq!(out, vec![q]);
    }

    fn square() -> Vec<DVec3> {
        vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ]
    }

    #[test]
    fn polygon_normal_is_ccw_and_area_is_exact() {
        let s = square();
        assert_eq!(unit_normal(&s), Some(DVec3::Z));
        assert_eq!(area(&s), 1.0);
        assert_eq!(centroid(&s), DVec3::new(0.5, 0.5, 0.0));
        assert_eq!(unit_normal(&s[..2]), None);
        assert_eq!(area(&[]), 0.0);
    }

    #[test]
    fn polygon_area_survives_large_offsets() {
        let offset = DVec3::splat(1e5);
        let s: Vec<DVec3> = square().into_iter().map(|v| v + offset).collect();
        assert!((area(&s) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn clip_keeps_front_half() {
        let s = square();
        let c = clip_to_front(&s, DVec3::new(0.25, 0.0, 0.0), DVec3::X);
        assert_eq!(c.len(), 4);
        assert!((area(&c) - 0.75).abs() < 1e-15);
        // Wholly behind: nothing left.
        assert!(clip_to_front(&s, DVec3::new(2.0, 0.0, 0.0), DVec3::X).len() < 3);
        // Touching the plane along an edge: the polygon is kept unchanged.
        assert_eq!(clip_to_front(&s, DVec3::ZERO, DVec3::X), s);
    }

    proptest! {
        #[test]
        fn clip_front_and_back_areas_sum_to_whole(
            ox in -1.0f64..2.0, oy in -1.0f64..2.0, angle in 0.0f64..std::f64::consts::TAU,
        ) {
            let s = square();
            let origin = DVec3::new(ox, oy, 0.0);
            let normal = DVec3::new(angle.cos(), angle.sin(), 0.0);
            let front = clip_to_front(&s, origin, normal);
            let back = clip_to_front(&s, origin, -normal);
            prop_assert!((area(&front) + area(&back) - 1.0).abs() < 1e-12);
        }
    }
}
