//! Adaptive subdivision for Gouraud shading (design §7).
//!
//! Every face (a planar convex polygon) is fanned into triangles, which are
//! split 1→4 at their edge midpoints until
//! 1. the longest edge is at most `min_edge` (a floor on sampling density, so
//!    a light feature smaller than a whole face is not missed),
//! 2. no shadow boundary can cross the triangle: the caller's [`Shadows`]
//!    test (the visibility plans' region test: some occluder meets the hull
//!    of the triangle and a light) says no, and
//! 3. at the three edge midpoints and the centroid, the exact value differs
//!    from the linearly interpolated one by at most
//!    `REFINE_SAFETY × tolerance × max(|exact|, floor)` in every channel,
//!
//! or until `max_depth` splits. A triangle that covers at most
//! [`SMALL_ON_SCREEN_PIXELS`] pixels is not classified, sampled or split:
//! it is marked [`Tri::exact`] as it is (shading its few pixels exactly
//! costs less than interpolating them). A triangle that may hold a shadow boundary is
//! split without sampling (samples can step over a sliver of light or shadow
//! between them) until it is smaller than [`PARTIAL_STOP_PIXELS`] on screen
//! or at the depth limit, and is then marked [`Tri::exact`]: the caller
//! shades it exactly per pixel. A leaf whose samples still miss at the depth
//! limit is marked the same way. So interpolation is only ever trusted where
//! the field is an unshadowed closed form (smooth, up to the kinks below).
//! Where a [`Kink`] surface crosses a triangle (an area source's plane,
//! where the source sets below the receiver's horizon; a spot's cone edges
//! and a table's key angles, where I(θ) has a corner), which four sample
//! points can straddle unseen, the points where it crosses the edges and the
//! midpoint between them are test points too. The values are exact
//! at every vertex of an interpolated triangle; the rasteriser interpolates
//! them.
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
use scanlux_geom::DVec3;
use scanlux_visibility::RegionShadow;

use crate::kink::{Kink, KinkIndex};

/// The refinement test asks for this fraction of the tolerance at its sample
/// points, because linear interpolation's error peaks between them (for a
/// locally quadratic field, up to 4/3 of the largest midpoint error; kinks
/// such as penumbra boundaries can peak higher). 0.5 let the measured error
/// reach 1.06 × tolerance on the bench room at 640×480; 0.4 keeps it below.
pub const REFINE_SAFETY: f64 = 0.4;

/// A key angle of a table whose bend moves the illuminance by at most this
/// share of the refinement allowance anywhere on a triangle (bend / r²,
/// [`Kink::Cone`]) is left to the sample points, as the smooth curves and
/// C–γ tables are, instead of being tested where it crosses the triangle.
///
/// Reason: the kink probes exist for corners the four samples can step
/// over (a downlight's 10° keys bend by hundreds of cd). A densely tabulated
/// smooth curve (issue 16: 18,001 keys every 0.01°) has corners of 1e-6 cd
/// whose sum is its curvature, which the samples see; probing each made
/// refinement cost linear in the key count. A tenth keeps a lone corner's
/// own error an order below what the test flags.
pub const SMOOTH_BEND_SHARE: f64 = 0.1;

/// A triangle straddles a plane when its vertices lie farther than this
/// (relative to the triangle's longest edge) on both sides.
pub const STRADDLE_REL: f64 = 1e-9;

/// A triangle that may hold a shadow boundary is split until its longest
/// edge spans at most this many pixels on screen, then shaded exactly per
/// pixel. Splitting further costs classification, vertices and raster set-up
/// and only pays where the pieces come out unshadowed (hard edges of point
/// sources); in a penumbra every piece stays shadowed. Measured on the
/// shipped room at 640×480, tolerance 0.01 (`scanlux bench`, one thread):
/// 8 px gave 67.8k vertices and 1.27M evaluations, 32 px 36.5k and 1.17M,
/// 64 px no fewer evaluations; the error is the same (exact either way).
pub const PARTIAL_STOP_PIXELS: f64 = 32.0;

/// A triangle covering at most this many pixels on screen (estimated at
/// its vertex nearest to the eye) is shaded exactly per pixel as it is: no
/// shadow classification per light, no samples, no further splits.
///
/// Reason: interpolating needs its three vertices, three edge midpoints and
/// the centroid evaluated plus one shadow classification per light, more
/// than exact shading of a few pixels costs; and refinement that follows a
/// field's jumps (the indirect light at the radiosity elements' edges)
/// would otherwise split to the depth limit. Measured (release, this
/// machine): Fig 7.6 with interreflection at 160×120, 20,059 → 5,333
/// vertices and 23.7 → 6.5 s (exact mode 5.2 s).
pub const SMALL_ON_SCREEN_PIXELS: f64 = 8.0;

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
    /// Where the camera is, to stop splitting shadowed triangles at
    /// [`PARTIAL_STOP_PIXELS`]; `None` splits them to `max_depth`.
    pub footprint: Option<Footprint>,
}

/// The camera as the subdivision needs it: screen size of a triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    /// Eye position, metres.
    pub eye: DVec3,
    /// Size of one pixel at unit distance in front of the eye (metres per
    /// metre: 2·tan(fov_y/2) / height).
    pub pixel_at_unit_distance: f64,
}

impl Footprint {
    /// The size of one pixel (metres) at the distance of `t`'s vertex
    /// nearest to the eye: an upper estimate of the triangle's sizes on
    /// screen divides by it. Zero when a vertex is at the eye.
    fn pixel_size(&self, t: &[DVec3; 3]) -> f64 {
        let d = t
            .iter()
            .map(|p| (*p - self.eye).length())
            .fold(f64::INFINITY, f64::min);
        d * self.pixel_at_unit_distance
    }

    /// An upper estimate of triangle `t`'s area in pixels (`area` in m²).
    fn area_pixels(&self, t: &[DVec3; 3], area: f64) -> f64 {
        let pixel = self.pixel_size(t);
        if pixel > 0.0 {
            area / (pixel * pixel)
        } else {
            f64::INFINITY
        }
    }

    /// An upper estimate of triangle `t`'s longest edge in pixels.
    fn pixels(&self, t: &[DVec3; 3], longest: f64) -> f64 {
        let pixel = self.pixel_size(t);
        if pixel > 0.0 {
            longest / pixel
        } else {
            f64::INFINITY
        }
    }
}

/// One output triangle of face `face`, with exact values at its vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct Tri<const N: usize> {
    /// Index of the face it belongs to.
    pub face: u32,
    /// World positions (metres), in the winding of the face.
    pub p: [DVec3; 3],
    /// Exact values at the vertices (zero for [`Tri::exact`] triangles, whose
    /// vertex values are never used).
    pub v: [[f64; N]; 3],
    /// Shade exactly per pixel: a shadow boundary may cross the triangle, or
    /// refinement reached the depth limit with the error still above the
    /// tolerance.
    pub exact: bool,
    /// What is certain about each light over the triangle (`Partial`: not
    /// known), so exact shading can skip shadow queries for the others.
    pub known: Box<[RegionShadow]>,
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
    /// (Triangle, light) pairs the shadow-boundary test was asked about.
    pub shadow_tests: usize,
    /// Leaves marked exact because a shadow boundary may cross them.
    pub shadowed_leaves: usize,
    /// Leaves marked exact because they cover at most
    /// [`SMALL_ON_SCREEN_PIXELS`] pixels.
    pub small_leaves: usize,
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

/// A leaf: its corners, whether it is shaded exactly (see [`Tri::exact`])
/// and what is known of each light over it.
type Leaf = ([DVec3; 3], bool, Box<[RegionShadow]>);

struct FaceWork<const N: usize> {
    leaves: Vec<Leaf>,
    cache: HashMap<Key, [f64; N]>,
    evaluations: usize,
    shadow_tests: usize,
    shadowed_leaves: usize,
    small_leaves: usize,
}

impl<const N: usize> FaceWork<N> {
    /// The exact value at `p`, evaluated once per distinct point; `known`
    /// holds for a region containing `p`.
    fn value_with<F>(&mut self, face: usize, eval: &F, p: DVec3, known: &[RegionShadow]) -> [f64; N]
    where
        F: Fn(usize, DVec3, &[RegionShadow]) -> [f64; N],
    {
        if let Some(v) = self.cache.get(&key(p)) {
            return *v;
        }
        let v = eval(face, p, known);
        self.evaluations += 1;
        self.cache.insert(key(p), v);
        v
    }
}

struct Refiner<'a, const N: usize, F, S> {
    face: usize,
    params: &'a SubdivParams,
    kinks: &'a KinkIndex<'a>,
    eval: &'a F,
    shadows: &'a Shadows<'a, S>,
    work: FaceWork<N>,
}

impl<const N: usize, F, S> Refiner<'_, N, F, S>
where
    F: Fn(usize, DVec3, &[RegionShadow]) -> [f64; N],
    S: Fn(usize, u32, &[DVec3; 3]) -> RegionShadow,
{
    fn value(&mut self, p: DVec3, known: &[RegionShadow]) -> [f64; N] {
        self.work.value_with(self.face, self.eval, p, known)
    }

    fn error_exceeds(&self, exact: &[f64; N], interp: &[f64; N]) -> bool {
        let limit = REFINE_SAFETY * self.params.tolerance;
        (0..N).any(|c| {
            let scale = exact[c].abs().max(self.params.floor);
            (exact[c] - interp[c]).abs() > limit * scale
        })
    }

    /// An uncached evaluation at a test point.
    fn probe(&mut self, p: DVec3, known: &[RegionShadow]) -> [f64; N] {
        self.work.evaluations += 1;
        (self.eval)(self.face, p, known)
    }

    /// Whether interpolation misses the exact value where a kink surface
    /// crosses the triangle: at the two edge crossings and between them.
    fn kink_error(
        &mut self,
        t: [DVec3; 3],
        v: [[f64; N]; 3],
        eps: f64,
        known: &[RegionShadow],
    ) -> bool {
        let mut candidates = Vec::new();
        // The smallest error the test can flag anywhere on the triangle.
        let allowance = REFINE_SAFETY * self.params.tolerance * self.params.floor;
        self.kinks
            .candidates(&t, SMOOTH_BEND_SHARE * allowance, &mut candidates);
        for k in candidates {
            let kink = self.kinks.kinks[k];
            let d = t.map(|p| kink.side(p));
            if !(d.iter().any(|&x| x > eps) && d.iter().any(|&x| x < -eps)) {
                continue;
            }
            let mut crossings: Vec<(DVec3, [f64; N])> = Vec::with_capacity(2);
            for (i, j) in [(0, 1), (1, 2), (2, 0)] {
                if (d[i] > eps && d[j] < -eps) || (d[i] < -eps && d[j] > eps) {
                    let s = kink.crossing(t[i], t[j], d[i], d[j]);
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
                let exact = self.probe(x, known);
                if self.error_exceeds(&exact, &vx) {
                    return true;
                }
            }
        }
        false
    }

    /// Splits 1→4; `known` holds for `t` and so for its parts (which can
    /// only learn more).
    fn split(&mut self, t: [DVec3; 3], depth: u32, known: &[RegionShadow]) {
        let [a, b, c] = t;
        let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
        self.refine([a, ab, ca], depth + 1, known);
        self.refine([ab, b, bc], depth + 1, known);
        self.refine([ca, bc, c], depth + 1, known);
        self.refine([ab, bc, ca], depth + 1, known);
    }

    fn refine(&mut self, t: [DVec3; 3], depth: u32, known: &[RegionShadow]) {
        let [a, b, c] = t;
        let longest = (b - a).length().max((c - b).length()).max((a - c).length());
        let can_split = depth < self.params.max_depth;
        if let Some(f) = self.params.footprint {
            let area = 0.5 * (b - a).cross(c - a).length();
            if f.area_pixels(&t, area) <= SMALL_ON_SCREEN_PIXELS {
                self.work.small_leaves += 1;
                self.work.leaves.push((t, true, known.into()));
                return;
            }
        }
        if longest > self.params.min_edge && can_split {
            self.split(t, depth, known);
            return;
        }
        let face = self.face;
        let classify = self.shadows.classify;
        let mut shadowed = false;
        let known: Box<[RegionShadow]> = known
            .iter()
            .enumerate()
            .map(|(l, &k)| {
                if k != RegionShadow::Partial {
                    return k;
                }
                self.work.shadow_tests += 1;
                let now = classify(face, l as u32, &t);
                shadowed |= now == RegionShadow::Partial;
                now
            })
            .collect();
        if shadowed {
            let on_screen = self
                .params
                .footprint
                .map_or(f64::INFINITY, |f| f.pixels(&t, longest));
            if can_split && on_screen > PARTIAL_STOP_PIXELS {
                self.split(t, depth, &known);
            } else {
                self.work.shadowed_leaves += 1;
                self.work.leaves.push((t, true, known));
            }
            return;
        }
        let needs = {
            let (va, vb, vc) = (
                self.value(a, &known),
                self.value(b, &known),
                self.value(c, &known),
            );
            let mut bad = false;
            for (p, q, vp, vq) in [(a, b, va, vb), (b, c, vb, vc), (c, a, vc, va)] {
                let exact = self.value(mid(p, q), &known);
                let interp = std::array::from_fn(|k| 0.5 * (vp[k] + vq[k]));
                bad |= self.error_exceeds(&exact, &interp);
            }
            if !bad {
                // The centroid is only a test point: evaluate without caching.
                let g = (a + b + c) / 3.0;
                let exact = self.probe(g, &known);
                let interp = std::array::from_fn(|k| (va[k] + vb[k] + vc[k]) / 3.0);
                bad = self.error_exceeds(&exact, &interp);
            }
            if !bad {
                bad = self.kink_error(t, [va, vb, vc], STRADDLE_REL * longest, &known);
            }
            bad
        };
        if needs && can_split {
            self.split(t, depth, &known);
        } else {
            // `needs` here: at the depth limit and still off, too steep to
            // follow.
            self.work.leaves.push((t, needs, known));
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

/// Where shadows may fall.
pub struct Shadows<'a, S> {
    /// Lights are `0..lights`.
    pub lights: u32,
    /// `classify(face index, light, triangle)`: what is certain about that
    /// light's shadows over the triangle of that face (see
    /// [`RegionShadow`]; `Partial` when nothing is).
    pub classify: &'a S,
}

/// Subdivides `faces` (planar convex polygons, metres) adaptively, with
/// `eval(face index, point, known)` giving the exact values at a point of a
/// region over which `known[l]` holds for light `l` (so the evaluation can
/// skip shadow queries for lights known dark or unoccluded there), and
/// `shadows` classifying regions; `kinks` add test points where they cross
/// a triangle.
pub fn subdivide<const N: usize, F, S>(
    faces: &[Vec<DVec3>],
    params: &SubdivParams,
    kinks: &[Kink],
    eval: &F,
    shadows: &Shadows<'_, S>,
) -> (Vec<Tri<N>>, SubdivStats)
where
    F: Fn(usize, DVec3, &[RegionShadow]) -> [f64; N] + Sync,
    S: Fn(usize, u32, &[DVec3; 3]) -> RegionShadow + Sync,
{
    let unknown = vec![RegionShadow::Partial; shadows.lights as usize];
    let kinks = &KinkIndex::new(kinks);
    let works: Vec<FaceWork<N>> = faces
        .par_iter()
        .enumerate()
        .map(|(face, poly)| {
            let mut r = Refiner {
                face,
                params,
                kinks,
                eval,
                shadows,
                work: FaceWork {
                    leaves: Vec::new(),
                    cache: HashMap::new(),
                    evaluations: 0,
                    shadow_tests: 0,
                    shadowed_leaves: 0,
                    small_leaves: 0,
                },
            };
            for t in fan(poly) {
                r.refine(t, 0, &unknown);
            }
            r.work
        })
        .collect();

    let all: HashSet<Key> = works
        .iter()
        .flat_map(|w| w.leaves.iter().flat_map(|(t, _, _)| t).map(|p| key(*p)))
        .collect();
    let budget = params.max_depth + EDGE_WALK_SLACK;

    let per_face: Vec<(Vec<Tri<N>>, FaceWork<N>, usize)> = works
        .into_par_iter()
        .enumerate()
        .map(|(face, mut w)| {
            let mut tris = Vec::with_capacity(w.leaves.len());
            let mut conformed = 0;
            let leaves = std::mem::take(&mut w.leaves);
            for ([a, b, c], exact, known) in leaves {
                let mut ring = Vec::with_capacity(6);
                for (p, q) in [(a, b), (b, c), (c, a)] {
                    ring.push(p);
                    edge_vertices(p, q, &all, budget, &mut ring);
                }
                let shapes: Vec<[DVec3; 3]> = if ring.len() == 3 {
                    vec![[a, b, c]]
                } else {
                    conformed += 1;
                    let g = (a + b + c) / 3.0;
                    (0..ring.len())
                        .map(|i| [g, ring[i], ring[(i + 1) % ring.len()]])
                        .collect()
                };
                for p in shapes {
                    // Exact triangles are shaded per pixel: their vertex
                    // values would never be used.
                    let v = if exact {
                        [[0.0; N]; 3]
                    } else {
                        p.map(|q| w.value_with(face, eval, q, &known))
                    };
                    tris.push(Tri {
                        face: face as u32,
                        p,
                        v,
                        exact,
                        known: known.clone(),
                    });
                }
            }
            (tris, w, conformed)
        })
        .collect();

    let mut stats = SubdivStats {
        faces: faces.len(),
        ..SubdivStats::default()
    };
    let mut out = Vec::new();
    let mut positions = HashSet::new();
    for (tris, w, conformed) in per_face {
        stats.evaluations += w.evaluations;
        stats.shadow_tests += w.shadow_tests;
        stats.shadowed_leaves += w.shadowed_leaves;
        stats.small_leaves += w.small_leaves;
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
    use scanlux_geom::Plane;

    fn params(tolerance: f64) -> SubdivParams {
        SubdivParams {
            tolerance,
            floor: 1e-3,
            min_edge: 10.0,
            max_depth: 10,
            footprint: None,
        }
    }

    type Classify = fn(usize, u32, &[DVec3; 3]) -> RegionShadow;

    fn no_shadow(_: usize, _: u32, _: &[DVec3; 3]) -> RegionShadow {
        RegionShadow::Unoccluded
    }

    /// No shadow boundary anywhere.
    const NEVER: Shadows<'static, Classify> = Shadows {
        lights: 1,
        classify: &(no_shadow as Classify),
    };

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
        let f = |_: usize, p: DVec3, _: &[RegionShadow]| [if p.y < 0.37 { 1.0 } else { 2.0 }];
        let mut p = params(0.01);
        p.max_depth = 6;
        let (tris, stats) = subdivide(&[square(0.0, 1.0)], &p, &[], &f, &NEVER);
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
    fn steps_stop_at_triangles_small_on_screen() {
        // The same step seen from 10 m with 1 cm pixels at unit distance
        // (10 cm at the square): the unit square covers 100 pixels, so
        // splits stop at triangles of 100 / 2 / 4ᵏ ≤ 8 pixels, before the
        // depth limit, and nothing that small is sampled or classified.
        let f = |_: usize, p: DVec3, _: &[RegionShadow]| [if p.y < 0.37 { 1.0 } else { 2.0 }];
        let mut p = params(0.01);
        p.max_depth = 6;
        p.footprint = Some(Footprint {
            eye: DVec3::new(0.5, 0.5, 10.0),
            pixel_at_unit_distance: 0.01,
        });
        let counted = std::sync::atomic::AtomicUsize::new(0);
        let classify = |_: usize, _: u32, _: &[DVec3; 3]| {
            counted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            RegionShadow::Unoccluded
        };
        let shadows = Shadows {
            lights: 1,
            classify: &classify,
        };
        let (tris, stats) = subdivide(&[square(0.0, 1.0)], &p, &[], &f, &shadows);
        assert!(stats.small_leaves > 0 && stats.small_leaves == stats.unresolved);
        for t in tris.iter().filter(|t| t.exact) {
            let area = 0.5 * (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]).length();
            // 8 pixels of (0.1 m)² at most, seen from about 10 m.
            assert!(area <= 8.0 * 0.1 * 0.1 && area > 8.0 * 0.1 * 0.1 / 4.0 * 0.9);
        }
        // Classified: the triangles bigger than that, none of the small ones.
        assert_eq!(
            counted.into_inner(),
            stats.shadow_tests,
            "every classification is counted"
        );
        assert!(stats.shadow_tests < stats.triangles);
    }

    #[test]
    fn linear_fields_need_no_refinement() {
        let f = |_: usize, p: DVec3, _: &[RegionShadow]| [1.0 + 2.0 * p.x + 3.0 * p.y];
        let (tris, stats) = subdivide(&[square(0.0, 1.0)], &params(1e-6), &[], &f, &NEVER);
        assert_eq!(tris.len(), 2);
        assert_eq!(stats.vertices, 4);
    }

    #[test]
    fn interpolation_error_meets_the_tolerance_on_a_smooth_peak() {
        // A point-source-like field: E = 1 / (d² + r²)^(3/2) with d = 0.3.
        let f = |_: usize, p: DVec3, _: &[RegionShadow]| {
            let r2 = (p.x - 0.4).powi(2) + (p.y - 0.6).powi(2);
            [0.3 / (0.09 + r2).powf(1.5)]
        };
        for tol in [0.05, 0.01, 0.002] {
            let (tris, _) = subdivide(&[square(0.0, 1.0)], &params(tol), &[], &f, &NEVER);
            let mut worst: f64 = 0.0;
            for i in 0..=100 {
                for j in 0..=100 {
                    let p = DVec3::new(f64::from(i) / 100.0, f64::from(j) / 100.0, 0.0);
                    let exact = f(0, p, &[])[0];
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
        let f = |_: usize, p: DVec3, _: &[RegionShadow]| [1.0 + 10.0 * (p.x - 0.3).max(0.0)];
        let plane = Plane::from_point_normal(DVec3::new(0.3, 0.0, 0.0), DVec3::X).unwrap();
        let tol = 0.01;
        let (tris, _) = subdivide(
            &[square(0.0, 1.0)],
            &params(tol),
            &[Kink::Plane(plane)],
            &f,
            &NEVER,
        );
        let mut worst: f64 = 0.0;
        for i in 0..=200 {
            for j in 0..=20 {
                let p = DVec3::new(f64::from(i) / 200.0, f64::from(j) / 20.0, 0.0);
                let g = tris.iter().find_map(|t| interp(t, p)).expect("covered");
                worst = worst.max((g - f(0, p, &[])[0]).abs() / f(0, p, &[])[0]);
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
        let f = |face: usize, p: DVec3, _: &[RegionShadow]| {
            if face == 0 {
                [1.0 / (0.01 + (p.x - 0.9).powi(2) + (p.y - 0.5).powi(2))]
            } else {
                [1.0]
            }
        };
        let faces = [square(0.0, 1.0), square(1.0, 2.0)];
        let (tris, stats) = subdivide(&faces, &params(0.01), &[], &f, &NEVER);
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
        let f = |face: usize, p: DVec3, _: &[RegionShadow]| {
            [(face as f64 + 1.0) / (0.05 + p.length_squared())]
        };
        let faces = [square(0.0, 1.0), square(1.0, 2.0), square(-1.0, 0.0)];
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| subdivide(&faces, &params(0.01), &[], &f, &NEVER))
        };
        assert_eq!(run(1), run(2));
    }

    /// A sliver of light 0.4 < y < 0.41 on a dark square: too thin for any
    /// sample point of a coarse mesh to land in.
    fn sliver(_: usize, p: DVec3, _: &[RegionShadow]) -> [f64; 1] {
        [if p.y > 0.4 && p.y < 0.41 { 1.0 } else { 0.0 }]
    }

    /// The classifier a visibility plan would give for the sliver: dark or
    /// lit for certain away from its edges, unknown across them.
    fn sliver_classes(_: usize, _: u32, t: &[DVec3; 3]) -> RegionShadow {
        let lo = t.iter().map(|q| q.y).fold(f64::INFINITY, f64::min);
        let hi = t.iter().map(|q| q.y).fold(f64::NEG_INFINITY, f64::max);
        if hi <= 0.4 || lo >= 0.41 {
            RegionShadow::Dark
        } else if lo >= 0.4 && hi <= 0.41 {
            RegionShadow::Unoccluded
        } else {
            RegionShadow::Partial
        }
    }

    #[test]
    fn shadow_boundaries_are_shaded_exactly_where_samples_cannot_see_them() {
        let mut p = params(0.01);
        p.min_edge = 0.5;
        // Without the classifier the samples miss the sliver: all zeros.
        let (blind, _) = subdivide(&[square(0.0, 1.0)], &p, &[], &sliver, &NEVER);
        assert!(
            blind
                .iter()
                .all(|t| !t.exact && t.v.iter().all(|v| v[0] == 0.0))
        );
        // With it, every point is either in an exact triangle or
        // interpolated right, and the sliver's edges are shaded exactly.
        let shadows = Shadows {
            lights: 1,
            classify: &(sliver_classes as Classify),
        };
        let (tris, stats) = subdivide(&[square(0.0, 1.0)], &p, &[], &sliver, &shadows);
        assert!(stats.shadowed_leaves > 0 && stats.shadowed_leaves == stats.unresolved);
        for i in 0..=100 {
            for y in [0.1, 0.3999, 0.4001, 0.405, 0.4099, 0.4101, 0.7] {
                let q = DVec3::new(f64::from(i) / 100.0, y, 0.0);
                for t in tris.iter().filter(|t| !t.exact) {
                    if let Some(g) = interp(t, q) {
                        // Barycentric rounding only.
                        assert!((g - sliver(0, q, &[])[0]).abs() < 1e-12, "{q:?}: {g}");
                    }
                }
            }
        }
        assert!(
            tris.iter()
                .any(|t| !t.exact && t.p.iter().all(|q| q.y < 0.3))
        );
        // Exact triangles carry no vertex values (never used).
        assert!(tris.iter().filter(|t| t.exact).all(|t| t.v == [[0.0]; 3]));
    }

    #[test]
    fn evaluations_are_told_what_is_known_about_each_light() {
        // Interpolated triangles are only ever evaluated with every light
        // known (dark or unoccluded); unknown lights would need shadow tests.
        let seen = std::sync::Mutex::new(Vec::new());
        let f = |face: usize, p: DVec3, known: &[RegionShadow]| {
            seen.lock().unwrap().extend_from_slice(known);
            sliver(face, p, known)
        };
        let mut p = params(0.01);
        p.min_edge = 0.5;
        let shadows = Shadows {
            lights: 1,
            classify: &(sliver_classes as Classify),
        };
        subdivide(&[square(0.0, 1.0)], &p, &[], &f, &shadows);
        let seen = seen.into_inner().unwrap();
        assert!(!seen.is_empty());
        assert!(seen.iter().all(|&k| k != RegionShadow::Partial));
        assert!(seen.contains(&RegionShadow::Dark));
    }

    #[test]
    fn kink_lookup_keeps_every_straddling_key_of_a_long_table() {
        // 18,001 keys every 0.01° from a source above the unit square, in
        // two runs (two sources), and a plane between them.
        let mut kinks = Vec::new();
        let apex = DVec3::new(0.5, 0.5, 0.6);
        for (axis, _) in [(-DVec3::Z, 0), (DVec3::new(0.6, 0.0, -0.8), 1)] {
            for k in 1..18_000 {
                let (sin, cos) = (f64::from(k) * 0.01).to_radians().sin_cos();
                kinks.push(Kink::Cone {
                    bend: f64::INFINITY,
                    apex,
                    axis,
                    cos,
                    sin,
                });
            }
            kinks.push(Kink::Plane(
                Plane::from_point_normal(DVec3::new(0.3, 0.0, 0.0), DVec3::X).unwrap(),
            ));
        }
        let index = KinkIndex::new(&kinks);
        assert_eq!(index.runs.len(), 4);
        let mut seed = 0x2545_F491_4F6C_DD1Du64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut out = Vec::new();
        for _ in 0..300 {
            let c = DVec3::new(rnd(), rnd(), 0.0);
            let r = 10f64.powf(-4.0 * rnd());
            let t = [0, 1, 2].map(|_| c + DVec3::new(rnd() - 0.5, rnd() - 0.5, 0.0) * r);
            let longest = (t[0] - t[1])
                .length()
                .max((t[1] - t[2]).length())
                .max((t[2] - t[0]).length());
            let eps = STRADDLE_REL * longest;
            index.candidates(&t, 0.0, &mut out);
            assert!(out.windows(2).all(|w| w[0] < w[1]));
            for (k, kink) in kinks.iter().enumerate() {
                let d = t.map(|p| kink.side(p));
                if d.iter().any(|&x| x > eps) && d.iter().any(|&x| x < -eps) {
                    assert!(out.binary_search(&k).is_ok(), "kink {k} straddles {t:?}");
                }
            }
            // Small triangles see a few keys, not the whole table.
            if r < 1e-3 {
                assert!(out.len() < 200, "{} candidates for r = {r}", out.len());
            }
        }
    }

    #[test]
    fn kink_cones_are_found_and_refined() {
        // A spot-like corner: E = 1 + 20·max(cos θ − cos 30°, 0) for θ from
        // the axis −z of a point 0.6 above (0.5, 0.5, 0): a kink on a circle
        // of radius 0.6·tan 30° ≈ 0.35.
        let apex = DVec3::new(0.5, 0.5, 0.6);
        let cos30 = 30f64.to_radians().cos();
        let f = |_: usize, p: DVec3, _: &[RegionShadow]| {
            let c = (p - apex).normalize().dot(DVec3::NEG_Z);
            [1.0 + 20.0 * (c - cos30).max(0.0)]
        };
        let kink = Kink::Cone {
            apex,
            axis: DVec3::NEG_Z,
            cos: cos30,
            sin: 0.5,
            bend: f64::INFINITY,
        };
        // The crossing lies on the cone.
        let (a, b) = (DVec3::new(0.5, 0.5, 0.0), DVec3::new(1.0, 0.5, 0.0));
        let x = kink.crossing(a, b, kink.side(a), kink.side(b));
        let r = 0.6 * 30f64.to_radians().tan();
        assert!((0.5 + 0.5 * x - (0.5 + r)).abs() < 1e-12, "{x}");
        let tol = 0.01;
        let mut p = params(tol);
        p.min_edge = 0.5;
        let (tris, stats) = subdivide(&[square(0.0, 1.0)], &p, &[kink], &f, &NEVER);
        let mut worst: f64 = 0.0;
        for i in 0..=80 {
            for j in 0..=80 {
                let q = DVec3::new(f64::from(i) / 80.0, f64::from(j) / 80.0, 0.0);
                let exact = f(0, q, &[])[0];
                // Unresolved triangles are shaded exactly by the caller.
                let g = tris
                    .iter()
                    .find_map(|t| interp(t, q).map(|g| if t.exact { exact } else { g }))
                    .expect("covered");
                worst = worst.max((g - exact).abs() / exact);
            }
        }
        assert!(worst <= tol, "worst {worst}");
        // Refinement follows the circle; only a few triangles on it are left
        // to exact shading.
        assert!(stats.unresolved * 20 < stats.triangles, "{stats:?}");
    }
}
