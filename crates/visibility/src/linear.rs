//! Exact hidden intervals of a linear source seen from a point.
//!
//! Light triangle T = (P, A, B), a = A − P, b = B − P, N = a × b. A point X of
//! T's plane has coordinates X − P = α·a + β·b; it is inside T when α, β ≥ 0
//! and α + β ≤ 1, and the ray from P through it meets the source at
//! t = β / (α + β). Each convex occluder meets T's plane in one chord (the
//! two points where its edges cross the plane); the part of the chord inside
//! T is clipped in (α, β) (Liang–Barsky), and since t is monotonic along any
//! line not through P, it hides exactly `[min t, max t]` of its two ends.
//! Concave faces were split into convex pieces when the occluders were
//! built, so every crossing is handled. The hidden intervals are merged and
//! the complement within the receiver's front interval is what P sees.

use scanlux_geom::DVec3;

use crate::primitive::{Primitive, Primitives};

/// The visible intervals and how they were found.
#[derive(Clone, Debug, Default)]
pub(crate) struct LinearVisibility {
    /// Sorted disjoint visible parameter intervals.
    pub intervals: Vec<(f64, f64)>,
    /// True when one occluder alone hid the whole front interval (umbra).
    pub umbra: bool,
}

/// The parameter interval of `a + t(b − a)` strictly in front of the plane
/// through `p` with normal `n`, or None when no part is.
pub(crate) fn front_interval(p: DVec3, n: DVec3, a: DVec3, b: DVec3) -> Option<(f64, f64)> {
    let fa = n.dot(a - p);
    let fb = n.dot(b - p);
    match (fa > 0.0, fb > 0.0) {
        (true, true) => Some((0.0, 1.0)),
        (false, false) => None,
        (true, false) => Some((0.0, fa / (fa - fb))),
        (false, true) => Some((fa / (fa - fb), 1.0)),
    }
}

/// The visible sub-intervals of `front` given the candidate primitives
/// `candidates` (indices into `prims`).
pub(crate) fn visible_intervals(
    prims: &Primitives,
    candidates: &[u32],
    p: DVec3,
    a: DVec3,
    b: DVec3,
    front: (f64, f64),
    tol: f64,
) -> LinearVisibility {
    let Some(tri) = LightTriangle::new(p, a, b, tol) else {
        // P on the source's line: the light triangle is degenerate and the
        // kernel gives E = 0 there; report the front interval as seen when
        // the ray to its middle is free.
        let mid = a + (b - a) * (0.5 * (front.0 + front.1));
        let blocked = candidates
            .iter()
            .any(|&i| crate::segment::blocks(&prims.get(i), p, mid, tol));
        return LinearVisibility {
            intervals: if blocked { Vec::new() } else { vec![front] },
            umbra: blocked,
        };
    };
    let sides = Sides::new(&tri);
    let mut hidden: Vec<(f64, f64)> = Vec::new();
    for &i in candidates {
        let prim = &prims.get(i);
        // A plane through the receiver only holds rays, never crosses them
        // (the receiver-on-a-surface rule).
        if prim.distance(p).abs() <= tol || sides.beyond(prim.vertices, p) {
            continue;
        }
        let Some((t0, t1)) = tri.hides(prim) else {
            continue;
        };
        let (lo, hi) = (t0.max(front.0), t1.min(front.1));
        if lo < hi {
            if lo <= front.0 && hi >= front.1 {
                return LinearVisibility {
                    intervals: Vec::new(),
                    umbra: true,
                };
            }
            hidden.push((lo, hi));
        }
    }
    LinearVisibility {
        intervals: complement(hidden, front),
        umbra: false,
    }
}

/// The light triangle P–A–B of one receiver, in the (α, β) coordinates of
/// the module docs.
struct LightTriangle {
    p: DVec3,
    a: DVec3,
    b: DVec3,
    va: DVec3,
    vb: DVec3,
    /// N = a × b and |N|².
    normal: DVec3,
    nn: f64,
    unit: DVec3,
    /// Chord points within this depth (α + β) of P belong to surfaces
    /// through the receiver, whose rays are along the chord (zero measure
    /// in t).
    s_min: f64,
    tol: f64,
}

impl LightTriangle {
    /// None when P is within `tol` of the source's line (the triangle is
    /// degenerate).
    fn new(p: DVec3, a: DVec3, b: DVec3, tol: f64) -> Option<Self> {
        let (va, vb) = (a - p, b - p);
        let normal = va.cross(vb);
        let nn = normal.length_squared();
        let h = normal.length() / (b - a).length().max(f64::MIN_POSITIVE);
        (!(h <= tol || nn == 0.0)).then(|| Self {
            p,
            a,
            b,
            va,
            vb,
            normal,
            nn,
            unit: normal / nn.sqrt(),
            s_min: tol / h,
            tol,
        })
    }

    /// (α, β) of a point of the triangle's plane.
    fn coords(&self, x: DVec3) -> (f64, f64) {
        let x = x - self.p;
        (
            x.cross(self.vb).dot(self.normal) / self.nn,
            self.va.cross(x).dot(self.normal) / self.nn,
        )
    }

    /// The source parameters `prim` hides from P (before the receiver's
    /// front interval is applied), for a primitive whose plane does not
    /// pass through P.
    fn hides(&self, prim: &Primitive<'_>) -> Option<(f64, f64)> {
        let tol = self.tol;
        // A plane holding the whole source only holds the rays' ends.
        if prim.distance(self.a).abs() <= tol && prim.distance(self.b).abs() <= tol {
            return None;
        }
        let (x1, x2) = chord(prim, self.p, self.unit, tol)?;
        clip_chord(self.coords(x1), self.coords(x2), self.s_min)
    }
}

/// The three sides of the light triangle as planes perpendicular to it: a
/// primitive with every vertex more than `tol` beyond one of them cannot
/// cross the triangle, so its chord would be clipped away whole. Tested
/// before the chord is made because most candidates of a shared list are of
/// this kind (they meet the light triangle's plane beside or behind the
/// triangle), and the test is two dot products per vertex against the
/// chord's three per vertex and edge plus the clip.
///
/// For X − P = x, `x·to_alpha = α·|N|²` and `x·to_beta = β·|N|²` (the triple
/// products `coords` computes, rearranged), so side PB is α = 0, side PA is
/// β = 0 and side AB is α + β = 1. The margins are `tol` metres times each
/// plane normal's length: far above the rounding of either computation
/// (≈ 1e-16 of the coordinates against `tol`'s 1e-9), so a primitive left
/// out here is one the clip rejects, and the result is the same to the bit.
struct Sides {
    to_alpha: DVec3,
    to_beta: DVec3,
    margin_alpha: f64,
    margin_beta: f64,
    /// `|N|² + tol·|to_alpha + to_beta|`: beyond side AB above this.
    limit_sum: f64,
}

impl Sides {
    fn new(tri: &LightTriangle) -> Self {
        let to_alpha = tri.vb.cross(tri.normal);
        let to_beta = tri.normal.cross(tri.va);
        Self {
            to_alpha,
            to_beta,
            margin_alpha: tri.tol * to_alpha.length(),
            margin_beta: tri.tol * to_beta.length(),
            limit_sum: tri.nn + tri.tol * (to_alpha + to_beta).length(),
        }
    }

    /// True when every vertex lies more than the margin beyond one side.
    fn beyond(&self, vertices: &[DVec3], p: DVec3) -> bool {
        let (mut max_alpha, mut max_beta, mut min_sum) =
            (f64::NEG_INFINITY, f64::NEG_INFINITY, f64::INFINITY);
        for &v in vertices {
            let x = v - p;
            let (alpha, beta) = (x.dot(self.to_alpha), x.dot(self.to_beta));
            max_alpha = max_alpha.max(alpha);
            max_beta = max_beta.max(beta);
            min_sum = min_sum.min(alpha + beta);
        }
        max_alpha < -self.margin_alpha || max_beta < -self.margin_beta || min_sum > self.limit_sum
    }
}

/// Vertex distances [`chord`] keeps for its second pass: triangles and
/// quads are nearly every primitive of a triangulated export, and the odd
/// cylinder cap recomputes its own.
const CHORD_STORED: usize = 8;

/// The chord where the convex primitive crosses the plane through `p` with
/// unit normal `unit`, or None when it does not cross (or lies in it).
fn chord(prim: &Primitive<'_>, p: DVec3, unit: DVec3, tol: f64) -> Option<(DVec3, DVec3)> {
    // Called per primitive per shaded point: no allocation. The distances of
    // up to `CHORD_STORED` vertices are kept on the stack for the second
    // pass; a larger polygon's are recomputed there (the same expression, so
    // the same values).
    let v = prim.vertices;
    let k = v.len();
    let dist = |x: DVec3| unit.dot(x - p);
    let mut stored = [0.0; CHORD_STORED];
    let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, &x) in v.iter().enumerate() {
        let d = dist(x);
        if let Some(slot) = stored.get_mut(i) {
            *slot = d;
        }
        // Plain comparisons (a NaN is skipped, as `min`/`max` skip it).
        if d < min {
            min = d;
        }
        if d > max {
            max = d;
        }
    }
    let dist_of = |i: usize| {
        if k <= CHORD_STORED {
            stored[i]
        } else {
            dist(v[i])
        }
    };
    if max <= tol && min >= -tol {
        return None; // coplanar with the light triangle: seen edge-on
    }
    if min > 0.0 || max < 0.0 {
        return None;
    }
    // Sign rule d ≥ 0 ⇒ "above" (d > 0 when nothing is strictly below): a
    // convex polygon changes sign exactly twice. Vertices exactly in the
    // plane count on the side the polygon is not, so a polygon touching the
    // plane along an edge from either side yields that edge as its chord,
    // as the point query counts a ray through an edge as blocked. A polygon
    // convex only within the tolerance may change sign more often; then the
    // crossings, sorted along the line where the two planes meet, pair up
    // into chords and the outermost pair bounds them all (the polygon is
    // convex within tol, so the gaps between pairs are slivers).
    let above = |x: f64| if min < 0.0 { x >= 0.0 } else { x > 0.0 };
    let along = unit.cross(prim.normal);
    let key = |x: DVec3| along.dot(x - p);
    // The first two crossings, how many there are, and the outermost along
    // the planes' line (the first least and the last greatest key).
    let (mut first, mut second, mut count) = (DVec3::ZERO, DVec3::ZERO, 0usize);
    let (mut lo, mut hi) = (DVec3::ZERO, DVec3::ZERO);
    for i in 0..k {
        let j = (i + 1) % k;
        let (di, dj) = (dist_of(i), dist_of(j));
        if above(di) != above(dj) {
            let lambda = di / (di - dj);
            let end = v[i] + (v[j] - v[i]) * lambda;
            match count {
                0 => (first, lo, hi) = (end, end, end),
                _ => {
                    if count == 1 {
                        second = end;
                    }
                    if key(end).total_cmp(&key(lo)).is_lt() {
                        lo = end;
                    }
                    if !key(end).total_cmp(&key(hi)).is_lt() {
                        hi = end;
                    }
                }
            }
            count += 1;
        }
    }
    match count {
        2 => Some((first, second)),
        0 | 1 => None,
        _ => Some((lo, hi)),
    }
}

/// Clips the chord (α, β)₁ → (α, β)₂ to the light triangle (α ≥ 0, β ≥ 0,
/// α + β ≤ 1, α + β ≥ `s_min`) and returns the source parameters it hides.
fn clip_chord(c1: (f64, f64), c2: (f64, f64), s_min: f64) -> Option<(f64, f64)> {
    let (da, db) = (c2.0 - c1.0, c2.1 - c1.1);
    // Constraints g(μ) = g0 + μ·g1 ≥ 0 along the chord, μ ∈ [0, 1].
    let constraints = [
        (c1.0, da),
        (c1.1, db),
        (1.0 - c1.0 - c1.1, -(da + db)),
        (c1.0 + c1.1 - s_min, da + db),
    ];
    // The chord's ends, and which constraint cut each (None: the chord's own
    // end). An end cut by β = 0 lies on the ray to A (t = 0 exactly), one
    // cut by α = 0 on the ray to B (t = 1 exactly): computed as β / (α + β)
    // from the interpolated end they would come out an ulp off, and an
    // occluder covering a source end would leave a sliver of it lit.
    let (mut lo, mut hi) = ((0.0f64, None), (1.0f64, None));
    for (k, (g0, g1)) in constraints.into_iter().enumerate() {
        if g1 == 0.0 {
            if g0 < 0.0 {
                return None;
            }
        } else {
            let mu = -g0 / g1;
            if g1 > 0.0 {
                if mu > lo.0 {
                    lo = (mu, Some(k));
                }
            } else if mu < hi.0 {
                hi = (mu, Some(k));
            }
        }
    }
    if lo.0 > hi.0 {
        return None;
    }
    let t_at = |(mu, cut): (f64, Option<usize>)| match cut {
        Some(1) => 0.0,
        Some(0) => 1.0,
        _ => {
            let (al, be) = (c1.0 + mu * da, c1.1 + mu * db);
            (be / (al + be)).clamp(0.0, 1.0)
        }
    };
    let (t0, t1) = (t_at(lo), t_at(hi));
    Some((t0.min(t1), t0.max(t1)))
}

/// The parts of `front` not covered by the union of `hidden`.
pub(crate) fn complement(mut hidden: Vec<(f64, f64)>, front: (f64, f64)) -> Vec<(f64, f64)> {
    hidden.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
    let mut out = Vec::new();
    let mut cursor = front.0;
    for (lo, hi) in hidden {
        if lo > cursor {
            out.push((cursor, lo));
        }
        cursor = cursor.max(hi);
    }
    if cursor < front.1 {
        out.push((cursor, front.1));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use scanlux_geom::polygon;

    fn v3() -> impl Strategy<Value = DVec3> {
        (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
    }

    /// The coincidence tolerance of a query in the ±2 m box (scale 2 m).
    const TOL: f64 = crate::tolerance::COINCIDENCE_REL * 2.0;

    /// What the loop in `visible_intervals` asks of one primitive: when the
    /// side test leaves it out, the chord and clip it skips must find that
    /// it hides nothing.
    fn check_left_out_hides_nothing(p: DVec3, a: DVec3, b: DVec3, vertices: &[DVec3]) {
        let (Some(tri), Some(normal)) = (
            LightTriangle::new(p, a, b, TOL),
            polygon::unit_normal(vertices),
        ) else {
            return;
        };
        let prim = Primitive {
            vertices,
            normal,
            faces: &[0],
        };
        if prim.distance(p).abs() > TOL && Sides::new(&tri).beyond(vertices, p) {
            assert_eq!(tri.hides(&prim), None, "left out but hides {vertices:?}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4000))]

        /// Random triangles anywhere near a random light triangle.
        #[test]
        fn side_test_leaves_out_only_primitives_that_hide_nothing(
            p in v3(), a in v3(), b in v3(), t in [v3(), v3(), v3()],
        ) {
            check_left_out_hides_nothing(p, a, b, &t);
        }

        /// Triangles whose vertices are within 4 tolerances of one side,
        /// on either side of it (where the margin decides), reaching across
        /// the triangle's plane and along the side past its ends: those
        /// wholly more than a tolerance beyond are always left out, and
        /// whatever is left out hides nothing.
        #[test]
        fn side_test_is_exact_at_its_margin(
            p in v3(), a in v3(), b in v3(),
            side in 0usize..3,
            along in [-0.5..1.5f64, -0.5..1.5f64, -0.5..1.5f64],
            across in [-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64],
            beyond in [-4.0..4.0f64, -4.0..4.0f64, -4.0..4.0f64],
        ) {
            let Some(tri) = LightTriangle::new(p, a, b, TOL) else {
                return Ok(());
            };
            let sides = Sides::new(&tri);
            // Each side: a point on it, its direction, its outward unit normal.
            let (from, dir, out) = match side {
                0 => (p, tri.va, -sides.to_beta.normalize()),
                1 => (p, tri.vb, -sides.to_alpha.normalize()),
                _ => (a, b - a, (sides.to_alpha + sides.to_beta).normalize()),
            };
            let t: Vec<DVec3> = (0..3)
                .map(|k| from + dir * along[k] + tri.unit * across[k] + out * (beyond[k] * TOL))
                .collect();
            // Built beyond the side, so always left out (unless degenerate
            // or in a plane through P, which the loop leaves out first).
            let degenerate = polygon::unit_normal(&t)
                .is_none_or(|normal| (normal.dot(p - t[0])).abs() <= TOL);
            if !degenerate && beyond.iter().all(|&x| x >= 1.01) {
                prop_assert!(sides.beyond(&t, p));
            }
            check_left_out_hides_nothing(p, a, b, &t);
        }
    }

    #[test]
    fn complement_merges_overlaps_and_keeps_gaps() {
        let v = complement(vec![(0.5, 0.6), (0.1, 0.2), (0.15, 0.3)], (0.0, 1.0));
        assert_eq!(v, vec![(0.0, 0.1), (0.3, 0.5), (0.6, 1.0)]);
        assert!(complement(vec![(0.0, 1.0)], (0.2, 0.8)).is_empty());
    }

    #[test]
    fn a_chord_cut_by_a_ray_to_an_end_hides_from_that_end_exactly() {
        // A chord from β < 0 to β > 0: interpolated at its cut, β comes out
        // 1.7e-18 here, and β / (α + β) = 1.4e-17 would leave a sliver of
        // the source's end A lit behind an occluder that covers it.
        let (c1, c2) = (
            (0.11806170355753104, -0.011929039570391098),
            (0.16257146438058, 0.06834869649323333),
        );
        let (t0, t1) = clip_chord(c1, c2, 0.0).unwrap();
        assert_eq!(t0, 0.0);
        assert!(t1 > 0.2 && t1 < 0.4, "{t1}");
        // The same with the roles of α and β swapped: cut by the ray to B.
        let swap = |(a, b): (f64, f64)| (b, a);
        let (t0, t1) = clip_chord(swap(c1), swap(c2), 0.0).unwrap();
        assert_eq!(t1, 1.0);
        assert!(t0 > 0.6 && t0 < 0.8, "{t0}");
    }

    #[test]
    fn front_interval_splits_at_the_receiver_plane() {
        let p = DVec3::ZERO;
        let n = DVec3::Y;
        let a = DVec3::new(0.0, -1.0, 1.0);
        let b = DVec3::new(0.0, 3.0, 1.0);
        assert_eq!(front_interval(p, n, a, b), Some((0.25, 1.0)));
        assert_eq!(front_interval(p, -n, a, b), Some((0.0, 0.25)));
        assert_eq!(front_interval(p, n, a, a), None);
    }
}
