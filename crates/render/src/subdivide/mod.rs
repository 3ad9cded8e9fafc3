//! Adaptive subdivision for Gouraud shading (design §7).
//!
//! Every face (a planar convex polygon) is fanned into triangles, which are
//! split 1→4 at their edge midpoints until
//! 1. the longest edge is at most `min_edge` (a floor on sampling density, so
//!    a light feature smaller than a whole face is not missed),
//! 2. no shadow boundary can cross the triangle: the caller's `Shadows`
//!    test (the visibility plans' region test: some occluder meets the hull
//!    of the triangle and a light) says no, and
//! 3. at the three edge midpoints and the centroid, the exact value differs
//!    from the linearly interpolated one by at most
//!    `REFINE_SAFETY × tolerance × max(|exact|, floor)` in every channel,
//!
//! or until `max_depth` splits. A triangle that covers at most
//! [`SMALL_ON_SCREEN_PIXELS`] pixels is not classified, sampled or split:
//! it is marked `Tri::exact` as it is (shading its few pixels exactly
//! costs less than interpolating them). A triangle that may hold a shadow boundary is
//! split without sampling (samples can step over a sliver of light or shadow
//! between them) until it is smaller than [`PARTIAL_STOP_PIXELS`] on screen
//! or at the depth limit, and is then marked `Tri::exact`: the caller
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

mod conform;
mod footprint;
mod refine;
#[cfg(test)]
mod tests;

use rayon::prelude::*;
use rustc_hash::{FxHashMap, FxHashSet};
use scanlux_geom::DVec3;
use scanlux_visibility::{RegionShadow, RegionTest};

use crate::kink::{Kink, KinkIndex};

pub(crate) use footprint::Footprint;
pub use refine::{
    PARTIAL_STOP_PIXELS, REFINE_SAFETY, SMALL_ON_SCREEN_PIXELS, SMOOTH_BEND_SHARE, STRADDLE_REL,
};

/// What the subdivision aims for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SubdivParams {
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

/// One output triangle of face `face`, with exact values at its vertices.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tri<const N: usize> {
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
    /// Output triangles marked `Tri::exact`.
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
    cache: FxHashMap<Key, [f64; N]>,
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

/// Where shadows may fall.
pub(crate) struct Shadows<'a, S> {
    /// Lights are `0..lights`.
    pub lights: u32,
    /// `classify(face index, light, triangle, within)`: what is certain
    /// about that light's shadows over the triangle of that face (see
    /// [`RegionShadow`]; `Partial` when nothing is), `within` being the
    /// [`RegionTest::near`] list of the enclosing triangle's test, if any.
    pub classify: &'a S,
}

/// Subdivides `faces` (planar convex polygons, metres) adaptively, with
/// `eval(face index, point, known)` giving the exact values at a point of a
/// region over which `known[l]` holds for light `l` (so the evaluation can
/// skip shadow queries for lights known dark or unoccluded there), and
/// `shadows` classifying regions; `kinks` add test points where they cross
/// a triangle.
pub(crate) fn subdivide<const N: usize, F, S>(
    faces: &[Vec<DVec3>],
    params: &SubdivParams,
    kinks: &[Kink],
    eval: &F,
    shadows: &Shadows<'_, S>,
) -> (Vec<Tri<N>>, SubdivStats)
where
    F: Fn(usize, DVec3, &[RegionShadow]) -> [f64; N] + Sync,
    S: Fn(usize, u32, &[DVec3; 3], Option<&[u32]>) -> RegionTest + Sync,
{
    let unknown = vec![RegionShadow::Partial; shadows.lights as usize];
    let kinks = &KinkIndex::new(kinks);
    let works: Vec<FaceWork<N>> = faces
        .par_iter()
        .enumerate()
        .map(|(face, poly)| refine::refine_face(face, poly, params, kinks, eval, shadows, &unknown))
        .collect();

    let all: FxHashSet<Key> = works
        .iter()
        .flat_map(|w| w.leaves.iter().flat_map(|(t, _, _)| t).map(|p| key(*p)))
        .collect();
    let budget = params.max_depth + conform::EDGE_WALK_SLACK;

    let per_face: Vec<(Vec<Tri<N>>, FaceWork<N>, usize)> = works
        .into_par_iter()
        .enumerate()
        .map(|(face, w)| conform::conform(face, w, eval, &all, budget))
        .collect();

    let mut stats = SubdivStats {
        faces: faces.len(),
        ..SubdivStats::default()
    };
    let mut out = Vec::new();
    let mut positions = FxHashSet::default();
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
