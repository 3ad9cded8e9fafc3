//! Adaptive subdivision for Gouraud shading (design §7).
//!
//! Every face (a planar convex polygon) is fanned into triangles, which are
//! split 1→4 at their edge midpoints until
//! 1. the longest edge is at most `min_edge` (a floor on sampling density, so
//!    a light feature smaller than a whole face is not missed), and
//! 2. at the three edge midpoints and the centroid, the exact value differs
//!    from the linearly interpolated one by at most
//!    `REFINE_SAFETY × tolerance × max(|exact|, floor)` in every channel,
//!
//! or until `max_depth` splits. A leaf still off at the depth limit is
//! marked [`Tri::exact`] (unresolved) so the caller can shade it exactly. Where a kink plane crosses a triangle (an
//! area source's plane: E has a kink there, where the source sets below the
//! receiver's horizon, which four sample points can straddle unseen), the
//! points where it crosses the edges and the midpoint between them are test
//! points too. The values are exact at every vertex; the rasteriser
//! interpolates them.
//!
//! **No T-junctions.** Split points are midpoints `(a + b) / 2`, which are
//! bit-for-bit the same whichever face or direction computes them. After
//! refinement, every leaf triangle edge looks up whether its midpoint is a
//! vertex anywhere in the mesh (recursively, for deeper splits); a triangle
//! whose edges carry such vertices is re-triangulated as a fan about its
//! centroid through all of them. Every edge is then matched vertex for vertex
//! on both sides, for neighbouring triangles of one face and for faces that
//! share an edge alike (given an input mesh that is itself conforming).
//!
//! Determinism: faces are refined in parallel but each face's work is
//! sequential and results are collected in face order, so the output does not
//! depend on the thread count.

use std::collections::{HashMap, HashSet};

use rayon::prelude::*;
use scanlux_geom::{DVec3, Plane};

/// The refinement test asks for this fraction of the tolerance at its sample
/// points, because linear interpolation's error peaks between them (for a
/// locally quadratic field, up to 4/3 of the largest midpoint error; kinks
/// such as penumbra boundaries can peak higher). 0.5 let the measured error
/// reach 1.06 × tolerance on the bench room at 640×480; 0.4 keeps it below.
pub const REFINE_SAFETY: f64 = 0.4;

/// A triangle straddles a plane when its vertices lie farther than this
/// (relative to the triangle's longest edge) on both sides.
pub const STRADDLE_REL: f64 = 1e-9;

/// Extra levels allowed when walking an edge for the vertices of a finer
/// neighbour; a neighbour is at most `max_depth` levels finer, so this only
/// guards against malformed input.
const EDGE_WALK_SLACK: u32 = 4;

/// What the subdivision aims for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubdivParams {
    /// Relative error aimed for (e.g. 0.01).
    pub tolerance: f64,
    /// Absolute floor of the relative measure, in the values' units (lux):
    /// errors are relative to `max(|exact|, floor)`.
    pub floor: f64,
    /// Triangles are split until their longest edge is at most this (metres).
    pub min_edge: f64,
    /// Most 1→4 splits of a fan triangle.
    pub max_depth: u32,
}

/// One output triangle of face `face`, with exact values at its vertices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tri<const N: usize> {
    /// Index of the face it belongs to.
    pub face: u32,
    /// World positions (metres), in the winding of the face.
    pub p: [DVec3; 3],
    /// Exact values at the vertices.
    pub v: [[f64; N]; 3],
    /// Unresolved: refinement reached the depth limit with the error still
    /// above the tolerance (a discontinuity such as a point source's shadow
    /// edge). The caller should evaluate exactly inside it.
    pub exact: bool,
}

/// Counters of a subdivision.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct SubdivStats {
    /// Faces in.
    pub faces: usize,
    /// Triangles out.
    pub triangles: usize,
    /// Distinct vertex positions out.
    pub vertices: usize,
    /// Calls of the evaluation function.
    pub evaluations: usize,
    /// Triangles re-fanned to close T-junctions.
    pub conformed: usize,
    /// Output triangles marked [`Tri::exact`].
    pub unresolved: usize,
}

type Key = [u64; 3];

fn key(p: DVec3) -> Key {
    // +0.0 and -0.0 are one point.
    let k = |x: f64| (x + 0.0).to_bits();
    [k(p.x), k(p.y), k(p.z)]
}

fn mid(a: DVec3, b: DVec3) -> DVec3 {
    (a + b) * 0.5
}

struct FaceWork<const N: usize> {
    /// Leaf triangles and whether they are unresolved (see [`Tri::exact`]).
    leaves: Vec<([DVec3; 3], bool)>,
    cache: HashMap<Key, [f64; N]>,
    evaluations: usize,
}

struct Refiner<'a, const N: usize, F> {
    face: usize,
    params: &'a SubdivParams,
    planes: &'a [Plane],
    eval: &'a F,
    work: FaceWork<N>,
}

impl<const N: usize, F: Fn(usize, DVec3) -> [f64; N]> Refiner<'_, N, F> {
    fn value(&mut self, p: DVec3) -> [f64; N] {
        if let Some(v) = self.work.cache.get(&key(p)) {
            return *v;
        }
        let v = (self.eval)(self.face, p);
        self.work.evaluations += 1;
        self.work.cache.insert(key(p), v);
        v
    }

    fn error_exceeds(&self, exact: &[f64; N], interp: &[f64; N]) -> bool {
        let limit = REFINE_SAFETY * self.params.tolerance;
        (0..N).any(|c| {
            let scale = exact[c].abs().max(self.params.floor);
            (exact[c] - interp[c]).abs() > limit * scale
        })
    }

    /// An uncached evaluation at a test point.
    fn probe(&mut self, p: DVec3) -> [f64; N] {
        self.work.evaluations += 1;
        (self.eval)(self.face, p)
    }

    /// Whether interpolation misses the exact value where a kink plane
    /// crosses the triangle: at the two edge crossings and between them.
    fn kink_error(&mut self, t: [DVec3; 3], v: [[f64; N]; 3], eps: f64) -> bool {
        for k in 0..self.planes.len() {
            let pl = self.planes[k];
            let d = t.map(|p| pl.signed_distance(p));
            if !(d.iter().any(|&x| x > eps) && d.iter().any(|&x| x < -eps)) {
                continue;
            }
            let mut crossings: Vec<(DVec3, [f64; N])> = Vec::with_capacity(2);
            for (i, j) in [(0, 1), (1, 2), (2, 0)] {
                if (d[i] > eps && d[j] < -eps) || (d[i] < -eps && d[j] > eps) {
                    let s = d[i] / (d[i] - d[j]);
                    let x = t[i] + s * (t[j] - t[i]);
                    let vx = std::array::from_fn(|c| v[i][c] + s * (v[j][c] - v[i][c]));
                    crossings.push((x, vx));
                }
            }
            if crossings.len() == 2 {
                let (x0, v0) = crossings[0];
                let (x1, v1) = crossings[1];
                crossings.push((mid(x0, x1), std::array::from_fn(|c| 0.5 * (v0[c] + v1[c]))));
            }
            for (x, vx) in crossings {
                let exact = self.probe(x);
                if self.error_exceeds(&exact, &vx) {
                    return true;
                }
            }
        }
        false
    }

    fn refine(&mut self, t: [DVec3; 3], depth: u32) {
        let [a, b, c] = t;
        let longest = (b - a).length().max((c - b).length()).max((a - c).length());
        let needs = longest > self.params.min_edge || {
            let (va, vb, vc) = (self.value(a), self.value(b), self.value(c));
            let mut bad = false;
            for (p, q, vp, vq) in [(a, b, va, vb), (b, c, vb, vc), (c, a, vc, va)] {
                let exact = self.value(mid(p, q));
                let interp = std::array::from_fn(|k| 0.5 * (vp[k] + vq[k]));
                bad |= self.error_exceeds(&exact, &interp);
            }
            if !bad {
                // The centroid is only a test point: evaluate without caching.
                let g = (a + b + c) / 3.0;
                let exact = self.probe(g);
                let interp = std::array::from_fn(|k| (va[k] + vb[k] + vc[k]) / 3.0);
                bad = self.error_exceeds(&exact, &interp);
            }
            if !bad {
                bad = self.kink_error(t, [va, vb, vc], STRADDLE_REL * longest);
            }
            bad
        };
        if needs && depth < self.params.max_depth {
            let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
            self.refine([a, ab, ca], depth + 1);
            self.refine([ab, b, bc], depth + 1);
            self.refine([ca, bc, c], depth + 1);
            self.refine([ab, bc, ca], depth + 1);
        } else {
            // At the depth limit and still off: the field is discontinuous
            // here (a hard shadow edge) or too steep to follow.
            self.work.leaves.push((t, needs));
        }
    }
}

/// Fans a convex polygon from its first vertex, dropping zero-area triangles.
fn fan(poly: &[DVec3]) -> Vec<[DVec3; 3]> {
    (1..poly.len().saturating_sub(1))
        .map(|i| [poly[0], poly[i], poly[i + 1]])
        .filter(|t| (t[1] - t[0]).cross(t[2] - t[0]).length_squared() > 0.0)
        .collect()
}

/// Points strictly between `a` and `b` that are vertices of the mesh (found
/// by recursive midpoints), in order from `a` to `b`.
fn edge_vertices(a: DVec3, b: DVec3, all: &HashSet<Key>, budget: u32, out: &mut Vec<DVec3>) {
    if budget == 0 {
        return;
    }
    let m = mid(a, b);
    if m != a && m != b && all.contains(&key(m)) {
        edge_vertices(a, m, all, budget - 1, out);
        out.push(m);
        edge_vertices(m, b, all, budget - 1, out);
    }
}

/// Subdivides `faces` (planar convex polygons, metres) adaptively, with
/// `eval(face index, point)` giving the exact values there; triangles that
/// `planes` cross are refined to the depth limit.
pub fn subdivide<const N: usize, F>(
    faces: &[Vec<DVec3>],
    params: &SubdivParams,
    planes: &[Plane],
    eval: &F,
) -> (Vec<Tri<N>>, SubdivStats)
where
    F: Fn(usize, DVec3) -> [f64; N] + Sync,
{
    let works: Vec<FaceWork<N>> = faces
        .par_iter()
        .enumerate()
        .map(|(face, poly)| {
            let mut r = Refiner {
                face,
                params,
                planes,
                eval,
                work: FaceWork {
                    leaves: Vec::new(),
                    cache: HashMap::new(),
                    evaluations: 0,
                },
            };
            for t in fan(poly) {
                r.refine(t, 0);
            }
            r.work
        })
        .collect();

    let all: HashSet<Key> = works
        .iter()
        .flat_map(|w| w.leaves.iter().flat_map(|(t, _)| t).map(|p| key(*p)))
        .collect();
    let budget = params.max_depth + EDGE_WALK_SLACK;

    let per_face: Vec<(Vec<Tri<N>>, usize, usize)> = works
        .into_par_iter()
        .enumerate()
        .map(|(face, mut w)| {
            let mut tris = Vec::with_capacity(w.leaves.len());
            let mut conformed = 0;
            let value = |w: &mut FaceWork<N>, p: DVec3| -> [f64; N] {
                if let Some(v) = w.cache.get(&key(p)) {
                    return *v;
                }
                w.evaluations += 1;
                let v = eval(face, p);
                w.cache.insert(key(p), v);
                v
            };
            let leaves = std::mem::take(&mut w.leaves);
            for ([a, b, c], exact) in leaves {
                let mut ring = Vec::with_capacity(6);
                for (p, q) in [(a, b), (b, c), (c, a)] {
                    ring.push(p);
                    edge_vertices(p, q, &all, budget, &mut ring);
                }
                if ring.len() == 3 {
                    let v = [value(&mut w, a), value(&mut w, b), value(&mut w, c)];
                    tris.push(Tri {
                        face: face as u32,
                        p: [a, b, c],
                        v,
                        exact,
                    });
                } else {
                    conformed += 1;
                    let g = (a + b + c) / 3.0;
                    let vg = value(&mut w, g);
                    for i in 0..ring.len() {
                        let (p, q) = (ring[i], ring[(i + 1) % ring.len()]);
                        tris.push(Tri {
                            face: face as u32,
                            p: [g, p, q],
                            v: [vg, value(&mut w, p), value(&mut w, q)],
                            exact,
                        });
                    }
                }
            }
            (tris, w.evaluations, conformed)
        })
        .collect();

    let mut stats = SubdivStats {
        faces: faces.len(),
        ..SubdivStats::default()
    };
    let mut out = Vec::new();
    let mut positions = HashSet::new();
    for (tris, evals, conformed) in per_face {
        stats.evaluations += evals;
        stats.conformed += conformed;
        for t in &tris {
            for p in t.p {
                positions.insert(key(p));
            }
        }
        out.extend(tris);
    }
    stats.triangles = out.len();
    stats.unresolved = out.iter().filter(|t| t.exact).count();
    stats.vertices = positions.len();
    (out, stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(tolerance: f64) -> SubdivParams {
        SubdivParams {
            tolerance,
            floor: 1e-3,
            min_edge: 10.0,
            max_depth: 10,
        }
    }

    fn square(x0: f64, x1: f64) -> Vec<DVec3> {
        vec![
            DVec3::new(x0, 0.0, 0.0),
            DVec3::new(x1, 0.0, 0.0),
            DVec3::new(x1, 1.0, 0.0),
            DVec3::new(x0, 1.0, 0.0),
        ]
    }

    /// Barycentric interpolation of a triangle's values at `p` (in its plane).
    fn interp(t: &Tri<1>, p: DVec3) -> Option<f64> {
        let [a, b, c] = t.p;
        let n = (b - a).cross(c - a);
        let area = n.length_squared();
        let l0 = (b - p).cross(c - p).dot(n) / area;
        let l1 = (c - p).cross(a - p).dot(n) / area;
        let l2 = 1.0 - l0 - l1;
        let eps = -1e-12;
        (l0 >= eps && l1 >= eps && l2 >= eps)
            .then(|| l0 * t.v[0][0] + l1 * t.v[1][0] + l2 * t.v[2][0])
    }

    #[test]
    fn steps_are_refined_to_the_limit_and_marked_unresolved() {
        // A hard step (like a point source's shadow edge) at y = 0.37.
        let f = |_: usize, p: DVec3| [if p.y < 0.37 { 1.0 } else { 2.0 }];
        let mut p = params(0.01);
        p.max_depth = 6;
        let (tris, stats) = subdivide(&[square(0.0, 1.0)], &p, &[], &f);
        assert!(stats.unresolved > 0);
        for t in &tris {
            let lo = t.p.iter().map(|q| q.y).fold(f64::INFINITY, f64::min);
            let hi = t.p.iter().map(|q| q.y).fold(f64::NEG_INFINITY, f64::max);
            if t.exact {
                // Only triangles at the step are unresolved, and they are small.
                assert!(hi - lo <= 1.0 / 64.0 + 1e-12 && lo <= 0.37 && hi >= 0.37 - 1.0 / 64.0);
            }
            if lo > 0.37 + 1.0 / 32.0 || hi < 0.37 - 1.0 / 32.0 {
                assert!(!t.exact);
            }
        }
    }

    #[test]
    fn linear_fields_need_no_refinement() {
        let f = |_: usize, p: DVec3| [1.0 + 2.0 * p.x + 3.0 * p.y];
        let (tris, stats) = subdivide(&[square(0.0, 1.0)], &params(1e-6), &[], &f);
        assert_eq!(tris.len(), 2);
        assert_eq!(stats.vertices, 4);
    }

    #[test]
    fn interpolation_error_meets_the_tolerance_on_a_smooth_peak() {
        // A point-source-like field: E = 1 / (d² + r²)^(3/2) with d = 0.3.
        let f = |_: usize, p: DVec3| {
            let r2 = (p.x - 0.4).powi(2) + (p.y - 0.6).powi(2);
            [0.3 / (0.09 + r2).powf(1.5)]
        };
        for tol in [0.05, 0.01, 0.002] {
            let (tris, _) = subdivide(&[square(0.0, 1.0)], &params(tol), &[], &f);
            let mut worst: f64 = 0.0;
            for i in 0..=100 {
                for j in 0..=100 {
                    let p = DVec3::new(f64::from(i) / 100.0, f64::from(j) / 100.0, 0.0);
                    let exact = f(0, p)[0];
                    let g = tris.iter().find_map(|t| interp(t, p)).expect("covered");
                    worst = worst.max((g - exact).abs() / exact.max(1e-3));
                }
            }
            assert!(
                worst <= tol,
                "tolerance {tol}: worst relative error {worst}"
            );
        }
    }

    #[test]
    fn kinks_on_a_given_plane_are_found_and_refined() {
        // E = 1 + 10·max(x − 0.3, 0): linear on both sides of the plane
        // x = 0.3, with a kink on it. Refinement concentrates on the kink and
        // the error meets the tolerance.
        let f = |_: usize, p: DVec3| [1.0 + 10.0 * (p.x - 0.3).max(0.0)];
        let plane = Plane::from_point_normal(DVec3::new(0.3, 0.0, 0.0), DVec3::X).unwrap();
        let tol = 0.01;
        let (tris, _) = subdivide(&[square(0.0, 1.0)], &params(tol), &[plane], &f);
        let mut worst: f64 = 0.0;
        for i in 0..=200 {
            for j in 0..=20 {
                let p = DVec3::new(f64::from(i) / 200.0, f64::from(j) / 20.0, 0.0);
                let g = tris.iter().find_map(|t| interp(t, p)).expect("covered");
                worst = worst.max((g - f(0, p)[0]).abs() / f(0, p)[0]);
            }
        }
        assert!(worst <= tol, "worst {worst}");
        // Away from the kink nothing is refined: the field is linear there.
        let far = tris
            .iter()
            .filter(|t| t.p.iter().all(|q| q.x > 0.6))
            .count();
        assert!(far < 40, "{far} triangles right of x = 0.6");
    }

    #[test]
    fn shared_edges_match_vertex_for_vertex() {
        // Two faces sharing the edge x = 1; only the left one has a sharp feature.
        let f = |face: usize, p: DVec3| {
            if face == 0 {
                [1.0 / (0.01 + (p.x - 0.9).powi(2) + (p.y - 0.5).powi(2))]
            } else {
                [1.0]
            }
        };
        let faces = [square(0.0, 1.0), square(1.0, 2.0)];
        let (tris, stats) = subdivide(&faces, &params(0.01), &[], &f);
        assert!(stats.conformed > 0);
        // Every triangle edge on x = 1, collected per side, gives the same set of
        // segments: no vertex of one side lies inside an edge of the other.
        let mut sides: [Vec<(u64, u64)>; 2] = [Vec::new(), Vec::new()];
        for t in &tris {
            for k in 0..3 {
                let (p, q) = (t.p[k], t.p[(k + 1) % 3]);
                if p.x == 1.0 && q.x == 1.0 {
                    let (lo, hi) = if p.y < q.y { (p.y, q.y) } else { (q.y, p.y) };
                    sides[t.face as usize].push((lo.to_bits(), hi.to_bits()));
                }
            }
        }
        for s in &mut sides {
            s.sort_unstable();
        }
        assert!(sides[0].len() > 2);
        assert_eq!(sides[0], sides[1]);
        // And inside one face: every interior edge is used by exactly two triangles.
        let mut count: HashMap<(Key, Key), usize> = HashMap::new();
        for t in tris.iter().filter(|t| t.face == 0) {
            for k in 0..3 {
                let (p, q) = (key(t.p[k]), key(t.p[(k + 1) % 3]));
                *count
                    .entry(if p < q { (p, q) } else { (q, p) })
                    .or_default() += 1;
            }
        }
        for ((p, q), n) in count {
            let on_boundary = |k: Key| {
                let x = f64::from_bits(k[0]);
                let y = f64::from_bits(k[1]);
                (x, y)
            };
            let (p, q) = (on_boundary(p), on_boundary(q));
            let boundary = (p.0 == q.0 && (p.0 == 0.0 || p.0 == 1.0))
                || (p.1 == q.1 && (p.1 == 0.0 || p.1 == 1.0));
            assert_eq!(n, if boundary { 1 } else { 2 }, "edge {p:?}–{q:?}");
        }
    }

    #[test]
    fn same_output_for_one_and_two_threads() {
        let f = |face: usize, p: DVec3| [(face as f64 + 1.0) / (0.05 + p.length_squared())];
        let faces = [square(0.0, 1.0), square(1.0, 2.0), square(-1.0, 0.0)];
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| subdivide(&faces, &params(0.01), &[], &f))
        };
        assert_eq!(run(1), run(2));
    }
}
