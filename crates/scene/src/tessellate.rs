//! Face preparation: keep planar convex polygons as they are, split the rest.
//!
//! The downstream renderer (design §8) and the area-light kernels want planar
//! convex polygons. A face from a file is checked once, at load:
//! 1. repeated consecutive vertices (same index or same position) are removed;
//! 2. a face with (near) zero area is dropped;
//! 3. a planar convex face is kept as it is (collinear vertices allowed);
//! 4. anything else — non-planar, or planar but not convex (including
//!    self-intersecting outlines) — is split into triangles by ear clipping
//!    in the plane of Newell's normal. Triangles keep the face's winding.

use scanlux_geom::{DVec2, DVec3, newell_normal};

/// Relative planarity tolerance: a face is planar when every vertex lies
/// within `PLANARITY_TOLERANCE × diameter` of the plane through its centroid
/// with Newell's normal. 1e-6 is far above f64 round-off of coordinates up to
/// 1e5 m (≈1e-11 relative) and far below anything visible in an image.
pub const PLANARITY_TOLERANCE: f64 = 1e-6;

/// Relative area tolerance: a face whose area is below
/// `AREA_TOLERANCE × diameter²` is degenerate (a sliver or a line) and
/// dropped. 1e-12 keeps any face a modeller can make on purpose.
pub const AREA_TOLERANCE: f64 = 1e-12;

/// Relative convexity tolerance: a turn at a vertex counts as clockwise
/// (concave) only when `(e1 × e2)·n < −CONVEXITY_TOLERANCE·|e1||e2|`, i.e. the
/// sine of the turning angle is below −1e-9. Collinear vertices (sine ≈ 0,
/// from modelling tools or round-off) are kept.
pub const CONVEXITY_TOLERANCE: f64 = 1e-9;

/// Tolerance on the total turning of a convex outline, in radians: a simple
/// convex polygon turns by exactly 2π; a star-shaped self-intersecting one by
/// a multiple of it. 1e-6 rad absorbs round-off of the atan2 sum.
const TURNING_TOLERANCE: f64 = 1e-6;

/// Why a face was split.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SplitReason {
    /// The vertices do not lie in one plane.
    NonPlanar,
    /// The face is planar but not convex (or its outline crosses itself).
    NonConvex,
}

/// The outcome of preparing one face.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Prepared {
    /// Kept as one planar convex polygon (indices after removing repeats).
    Kept(Vec<u32>),
    /// Split into triangles.
    Split(SplitReason, Vec<[u32; 3]>),
    /// Dropped: (near) zero area.
    Degenerate,
}

/// The prepared face and whether repeated vertices were removed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PreparedFace {
    pub(crate) outcome: Prepared,
    pub(crate) removed_repeats: bool,
}

/// Prepares one face whose indices are all valid for `positions`.
pub(crate) fn prepare_face(positions: &[DVec3], indices: &[u32]) -> PreparedFace {
    let mut clean: Vec<u32> = Vec::with_capacity(indices.len());
    for &i in indices {
        let p = positions[i as usize];
        if clean.last().is_some_and(|&l| positions[l as usize] == p) {
            continue;
        }
        clean.push(i);
    }
    while clean.len() > 1
        && positions[clean[0] as usize] == positions[*clean.last().unwrap_or(&0) as usize]
    {
        clean.pop();
    }
    let removed_repeats = clean.len() != indices.len();
    let outcome = classify(positions, clean);
    PreparedFace {
        outcome,
        removed_repeats,
    }
}

fn classify(positions: &[DVec3], clean: Vec<u32>) -> Prepared {
    if clean.len() < 3 {
        return Prepared::Degenerate;
    }
    let pts: Vec<DVec3> = clean.iter().map(|&i| positions[i as usize]).collect();
    let lo = pts
        .iter()
        .fold(DVec3::splat(f64::INFINITY), |a, &p| a.min(p));
    let hi = pts
        .iter()
        .fold(DVec3::splat(f64::NEG_INFINITY), |a, &p| a.max(p));
    let diameter = (hi - lo).length();
    let newell = newell_normal(&pts);
    let area = 0.5 * newell.length();
    if !(area > AREA_TOLERANCE * diameter * diameter) {
        return Prepared::Degenerate;
    }
    let n = newell / newell.length();
    let centroid = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
    let planar = pts
        .iter()
        .all(|&p| (p - centroid).dot(n).abs() <= PLANARITY_TOLERANCE * diameter);
    if planar && is_convex(&pts, n) {
        return Prepared::Kept(clean);
    }
    let reason = if planar {
        SplitReason::NonConvex
    } else {
        SplitReason::NonPlanar
    };
    let triangles = ear_clip(&pts, n)
        .into_iter()
        .map(|[a, b, c]| [clean[a], clean[b], clean[c]])
        .filter(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize]);
            let d = (b - a).length().max((c - a).length()).max((c - b).length());
            0.5 * (b - a).cross(c - a).length() > AREA_TOLERANCE * d * d
        })
        .collect::<Vec<_>>();
    if triangles.is_empty() {
        Prepared::Degenerate
    } else {
        Prepared::Split(reason, triangles)
    }
}

/// Convex and simple: no clockwise turn, total turning 2π.
fn is_convex(pts: &[DVec3], n: DVec3) -> bool {
    let k = pts.len();
    let mut turning = 0.0;
    for i in 0..k {
        let e1 = pts[(i + 1) % k] - pts[i];
        let e2 = pts[(i + 2) % k] - pts[(i + 1) % k];
        let s = e1.cross(e2).dot(n);
        if s < -CONVEXITY_TOLERANCE * e1.length() * e2.length() {
            return false;
        }
        turning += s.atan2(e1.dot(e2));
    }
    (turning - std::f64::consts::TAU).abs() <= TURNING_TOLERANCE
}

/// Ear clipping of the outline projected onto the plane with normal `n`;
/// returns triangles as positions in `pts`, counter-clockwise about `n`.
/// Falls back to cutting the sharpest remaining vertex when no clean ear
/// exists (self-intersecting outlines), so it always terminates with
/// `pts.len() − 2` triangles.
fn ear_clip(pts: &[DVec3], n: DVec3) -> Vec<[usize; 3]> {
    let u = n.any_orthonormal_vector();
    let v = n.cross(u);
    let p2: Vec<DVec2> = pts
        .iter()
        .map(|&p| DVec2::new(p.dot(u), p.dot(v)))
        .collect();
    let mut ring: Vec<usize> = (0..pts.len()).collect();
    let mut out = Vec::with_capacity(pts.len().saturating_sub(2));
    let cross = |a: DVec2, b: DVec2, c: DVec2| (b - a).perp_dot(c - a);
    while ring.len() > 3 {
        let m = ring.len();
        let mut best: Option<usize> = None;
        for k in 0..m {
            let (a, b, c) = (ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]);
            if cross(p2[a], p2[b], p2[c]) <= 0.0 {
                continue;
            }
            let blocked = ring.iter().any(|&q| {
                q != a
                    && q != b
                    && q != c
                    && cross(p2[a], p2[b], p2[q]) >= 0.0
                    && cross(p2[b], p2[c], p2[q]) >= 0.0
                    && cross(p2[c], p2[a], p2[q]) >= 0.0
            });
            if !blocked {
                best = Some(k);
                break;
            }
        }
        let k = best.unwrap_or_else(|| {
            // No clean ear: cut the vertex with the largest signed turn.
            (0..m)
                .max_by(|&i, &j| {
                    let t = |k: usize| {
                        cross(
                            p2[ring[(k + m - 1) % m]],
                            p2[ring[k]],
                            p2[ring[(k + 1) % m]],
                        )
                    };
                    t(i).total_cmp(&t(j))
                })
                .unwrap_or(0)
        });
        out.push([ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]]);
        ring.remove(k);
    }
    out.push([ring[0], ring[1], ring[2]]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    #[test]
    fn convex_quad_is_kept() {
        let p = [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)];
        let f = prepare_face(&p, &[0, 1, 2, 3]);
        assert_eq!(f.outcome, Prepared::Kept(vec![0, 1, 2, 3]));
        assert!(!f.removed_repeats);
    }

    #[test]
    fn collinear_vertex_is_kept_in_convex_face() {
        let p = [
            v(0., 0., 0.),
            v(0.5, 0., 0.),
            v(1., 0., 0.),
            v(1., 1., 0.),
            v(0., 1., 0.),
        ];
        assert_eq!(
            prepare_face(&p, &[0, 1, 2, 3, 4]).outcome,
            Prepared::Kept(vec![0, 1, 2, 3, 4])
        );
    }

    #[test]
    fn l_shape_is_split_into_four_ccw_triangles_of_same_area() {
        let p = [
            v(0., 0., 0.),
            v(2., 0., 0.),
            v(2., 1., 0.),
            v(1., 1., 0.),
            v(1., 2., 0.),
            v(0., 2., 0.),
        ];
        let PreparedFace {
            outcome: Prepared::Split(SplitReason::NonConvex, tris),
            ..
        } = prepare_face(&p, &[0, 1, 2, 3, 4, 5])
        else {
            panic!("L shape must be split as non-convex")
        };
        assert_eq!(tris.len(), 4);
        let mut total = 0.0;
        for t in &tris {
            let [a, b, c] = t.map(|i| p[i as usize]);
            let z = (b - a).cross(c - a).z;
            assert!(z > 0.0, "triangle {t:?} lost the face's winding");
            total += 0.5 * z;
        }
        assert!((total - 3.0).abs() < 1e-12, "area {total} != 3");
    }

    #[test]
    fn twisted_quad_is_split_as_non_planar() {
        let p = [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.3), v(0., 1., 0.)];
        let f = prepare_face(&p, &[0, 1, 2, 3]);
        assert!(
            matches!(f.outcome, Prepared::Split(SplitReason::NonPlanar, ref t) if t.len() == 2)
        );
    }

    #[test]
    fn bow_tie_is_not_kept_as_convex() {
        // Self-intersecting outline: its Newell area is zero, so it is dropped.
        let p = [v(0., 0., 0.), v(1., 1., 0.), v(1., 0., 0.), v(0., 1., 0.)];
        assert_eq!(
            prepare_face(&p, &[0, 1, 2, 3]).outcome,
            Prepared::Degenerate
        );
    }

    #[test]
    fn pentagram_is_split_not_kept() {
        let star: Vec<DVec3> = (0..5)
            .map(|k| {
                let a = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                v(a.cos(), a.sin(), 0.0)
            })
            .collect();
        let f = prepare_face(&star, &[0, 1, 2, 3, 4]);
        assert!(
            matches!(f.outcome, Prepared::Split(SplitReason::NonConvex, _)),
            "{f:?}"
        );
    }

    #[test]
    fn repeats_removed_and_zero_area_dropped() {
        let p = [v(0., 0., 0.), v(1., 0., 0.), v(1., 0., 0.), v(0., 1., 0.)];
        let f = prepare_face(&p, &[0, 1, 2, 3, 0]);
        assert_eq!(f.outcome, Prepared::Kept(vec![0, 1, 3]));
        assert!(f.removed_repeats);
        let line = [v(0., 0., 0.), v(1., 0., 0.), v(2., 0., 0.)];
        assert_eq!(
            prepare_face(&line, &[0, 1, 2]).outcome,
            Prepared::Degenerate
        );
    }
}
