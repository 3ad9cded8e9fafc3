//! The solved hierarchy, the final gather and the solve's statistics.

use scanlux_geom::DVec3;
use scanlux_visibility::Occluders;
use scanlux_visibility::listed::{ConeSide, ShadowCone};

use crate::link::Link;
use crate::solve::{Hierarchy, Side, leaf_path};
use crate::surface::Surface;
use crate::{kernel, lux};

/// Move gather points this fraction of the way toward their surface's
/// vertex average before evaluating.
///
/// Reason: a point exactly on the edge where two surfaces meet lies in the
/// neighbour's plane, where the kernel is 0 by convention, while its limit
/// from inside the receiver is finite (up to π·L). The kernel is continuous
/// up to the edge from inside, so a 1e-9 relative move takes that limit
/// with an error of order 1e-9·log(1e-9) ≈ 2e-8 relative, and changes
/// nothing visible elsewhere.
pub const GATHER_NUDGE_REL: f64 = 1e-9;

/// What the solve did and how good it is.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolveStats {
    /// Leaf elements (patches) over all sides.
    pub patches: usize,
    /// All elements (leaves and inner ones).
    pub elements: usize,
    /// Sides (two per surface).
    pub sides: usize,
    /// Sides with any light (direct or indirect).
    pub lit_sides: usize,
    /// Links.
    pub links: usize,
    /// Links with no occluder between their elements (unoccluded kernel exact).
    pub clear_links: usize,
    /// Refinement rounds done.
    pub rounds: u32,
    /// Jacobi sweeps over all solves.
    pub iterations: u32,
    /// Remaining iteration error after the last solve (geometric-series
    /// bound ρ_max/(1 − ρ_max)·last change), relative to the dark floor.
    pub residual_bound: f64,
    /// Estimated gather error: over leaves, the largest sum of the
    /// emitter-side link bounds on the leaf's path, relative to the leaf's
    /// total illuminance (at least the dark floor). An estimate, not a
    /// proof: the bounds come from the samples.
    pub estimated_error: f64,
    /// The same, area-weighted mean over the lit leaves.
    pub estimated_error_mean: f64,
    /// Σ over leaves of area × mean direct illuminance (lm, lux-weighted):
    /// the direct flux the solve sees (the lights' flux onto surfaces,
    /// up to the sampling of the direct light).
    pub direct_lumens: f64,
    /// Σ over leaves of area × mean indirect illuminance (lm, lux-weighted).
    pub indirect_lumens: f64,
    /// Refinement stopped because the link budget was reached.
    pub link_budget_hit: bool,
    /// Seconds: elements and direct sampling.
    pub seconds_setup: f64,
    /// Seconds: root links.
    pub seconds_link: f64,
    /// Seconds: refinement (splits, direct sampling, new links).
    pub seconds_refine: f64,
    /// Seconds: Jacobi sweeps.
    pub seconds_iterate: f64,
}

/// One leaf element of the solution (for inspection and drawing the mesh).
#[derive(Clone, Debug, PartialEq)]
pub struct Patch {
    /// Occluder face id.
    pub face: u32,
    /// Unit normal of the side it belongs to (± the face normal).
    pub normal: DVec3,
    /// Vertices (m), counter-clockwise about `normal`.
    pub vertices: Vec<DVec3>,
    /// Mean direct illuminance over its samples, RGB lux.
    pub direct: [f64; 3],
    /// The solve's indirect illuminance (element average), RGB lux.
    pub indirect: [f64; 3],
    /// Luminance ρ(E_d + E_i)/π, RGB cd/m².
    pub luminance: [f64; 3],
}

/// The solved interreflection: answers the indirect illuminance anywhere on
/// a surface, with the exact kernel.
pub struct Solution<'o> {
    pub(crate) h: Hierarchy,
    pub(crate) occluders: &'o Occluders,
    /// For each occluder face, its surfaces (index, vertex average).
    by_face: Vec<Vec<(u32, DVec3, Vec<DVec3>)>>,
    pub(crate) tolerance: f64,
    stats: SolveStats,
}

impl<'o> Solution<'o> {
    pub(crate) fn new(
        h: Hierarchy,
        surfaces: &[Surface],
        occluders: &'o Occluders,
        tolerance: f64,
        mut stats: SolveStats,
    ) -> Self {
        let mut by_face = vec![Vec::new(); occluders.face_count()];
        for (i, s) in surfaces.iter().enumerate() {
            by_face[s.face as usize].push((
                i as u32,
                scanlux_geom::centroid(&s.vertices),
                s.vertices.clone(),
            ));
        }
        stats.sides = h.sides.len();
        stats.elements = h.elems.len();
        stats.patches = h.elems.iter().filter(|e| e.children.is_none()).count();
        stats.links = h.link_count();
        stats.clear_links = h.in_links.iter().flatten().filter(|l| l.clear()).count();
        stats.lit_sides = h
            .sides
            .iter()
            .filter(|s| {
                lux(h.lum[s.root as usize]) > 0.0 || !h.in_links[s.root as usize].is_empty()
            })
            .count();
        for (e, el) in h.elems.iter().enumerate() {
            if el.children.is_none() {
                stats.direct_lumens += el.area * lux(el.direct);
                stats.indirect_lumens += el.area * lux(h.e_ind[e]);
            }
        }
        let (max, mean) = estimated_error(&h);
        stats.estimated_error = max;
        stats.estimated_error_mean = mean;
        Self {
            h,
            occluders,
            by_face,
            tolerance,
            stats,
        }
    }

    /// What the solve did.
    pub fn stats(&self) -> &SolveStats {
        &self.stats
    }

    /// The leaf elements (patches) of every side that has light, in a
    /// fixed order.
    pub fn patches(&self) -> Vec<Patch> {
        self.h
            .elems
            .iter()
            .enumerate()
            .filter(|(i, e)| e.children.is_none() && lux(self.h.lum[*i]) > 0.0)
            .map(|(i, e)| {
                let side = &self.h.sides[e.side as usize];
                Patch {
                    face: side.info.face,
                    normal: side.info.normal,
                    vertices: e.poly.clone(),
                    direct: e.direct,
                    indirect: self.h.e_ind[i],
                    luminance: self.h.lum[i],
                }
            })
            .collect()
    }

    /// E_indirect (RGB lux) at `p` on occluder face `face`, on the side of
    /// unit normal `n` (± the face normal): the sum over the links of the
    /// leaf holding `p` and its ancestors of L_s·G(p, s), with the exact
    /// kernel at `p`. A clear link uses the unoccluded kernel (exact); a
    /// partly occluded one tests s against the shadow cone from `p` of each
    /// occluder on its list (seen whole or hidden whole by one: exact with
    /// no clipping), and where that does not decide, the exact visible
    /// pieces among the occluders whose cones cut s. Zero for an unknown
    /// face.
    pub fn indirect(&self, face: u32, p: DVec3, n: DVec3) -> [f64; 3] {
        let Some((side, x)) = self.gather_point(face, p, n) else {
            return [0.0; 3];
        };
        let mut path = Vec::with_capacity(16);
        leaf_path(&self.h.elems, side.root, x, |e| path.push(e));
        let mut gather = Gather {
            x,
            normal: side.info.normal,
            cones: PointCones::new(self.occluders),
            partial: Vec::new(),
        };
        let mut e = [0.0; 3];
        for &r in &path {
            for l in &self.h.in_links[r as usize] {
                let ls = self.h.lum[l.emitter as usize];
                if ls == [0.0; 3] {
                    continue;
                }
                let Some(g) = self.link_kernel(&mut gather, l) else {
                    continue;
                };
                for c in 0..3 {
                    e[c] += ls[c] * g;
                }
            }
        }
        e
    }

    /// The side of occluder face `face` that unit normal `n` is on, and the
    /// gather point: `p` moved [`GATHER_NUDGE_REL`] of the way toward the
    /// vertex average of the face's surface holding it (or, when none does,
    /// the surface whose average is nearest). None for an unknown face or a
    /// non-finite `p` or `n`.
    fn gather_point(&self, face: u32, p: DVec3, n: DVec3) -> Option<(&Side, DVec3)> {
        let list = self.by_face.get(face as usize)?;
        let &(surface, centre, _) = (if list.len() == 1 {
            list.first()
        } else {
            list.iter()
                .find(|(_, _, poly)| contains(poly, p))
                .or_else(|| {
                    list.iter()
                        .min_by(|a, b| a.1.distance_squared(p).total_cmp(&b.1.distance_squared(p)))
                })
        })?;
        if !p.is_finite() || !n.is_finite() {
            return None;
        }
        let front = &self.h.sides[2 * surface as usize];
        let side = if n.dot(front.info.normal) >= 0.0 {
            front
        } else {
            &self.h.sides[2 * surface as usize + 1]
        };
        Some((side, p + (centre - p) * GATHER_NUDGE_REL))
    }

    /// The kernel G(x, s) of link `l` at the gather point (lux per cd/m²),
    /// or None when s is hidden from it or the kernel is 0: the unoccluded
    /// kernel when clear or when every listed occluder's shadow cone leaves
    /// s whole, else the exact visible pieces among the occluders whose
    /// cones cut s.
    ///
    /// (An earlier cheap form, the unoccluded kernel times the link's mean
    /// visible fraction within a summed bound, was removed: the points it
    /// served are the undecided ones, whose visibility is not the link's
    /// mean, so its errors did not cancel; it biased whole rooms by up to
    /// the bound, 5 % of the total at tolerance 0.2 on the shipped room.)
    fn link_kernel(&self, gather: &mut Gather, l: &Link) -> Option<f64> {
        let s = &self.h.elems[l.emitter as usize];
        // Each listed occluder's shadow cone from x (built once per point)
        // decides most links with a few dot products: all of s outside
        // every cone (seen whole), or inside one (hidden).
        gather.partial.clear();
        if !l.clear() {
            let list = &self.h.lists[l.occluders as usize];
            let x = gather.x;
            if gather
                .cones
                .sort_out(self.occluders, list, x, &s.poly, &mut gather.partial)
            {
                return None;
            }
        }
        let ns = self.h.sides[s.side as usize].info.normal;
        let gu = kernel::unoccluded(gather.x, gather.normal, &s.poly, ns);
        if gu == 0.0 {
            return None;
        }
        if gather.partial.is_empty() {
            return Some(gu);
        }
        Some(kernel::visible_among(
            self.occluders,
            gather.x,
            gather.normal,
            &s.poly,
            &gather.partial,
            gu,
        ))
    }
}

/// The state of one gather ([`Solution::indirect`]) shared by its links.
struct Gather {
    /// The gather point (m).
    x: DVec3,
    /// Unit normal of the receiving side.
    normal: DVec3,
    /// The occluders' shadow cones from `x`.
    cones: PointCones,
    /// The current link's occluders that its shadow cones do not decide.
    partial: Vec<u32>,
}

/// The shadow cones of occluder primitives from one gather point, built
/// when first asked for: `slot[prim]` is 1 + the cone's index in `cones`,
/// 0 when not built yet. (A sorted list searched per classification cost
/// a tenth of the gather in lookups and insertions; the index is one `u32`
/// per primitive per gather, a few kilobytes for the scenes the solve
/// takes.)
struct PointCones {
    slot: Vec<u32>,
    cones: Vec<Option<ShadowCone>>,
}

impl PointCones {
    /// No cone built yet, for `occ`'s primitives.
    fn new(occ: &Occluders) -> Self {
        Self {
            slot: vec![0; occ.primitive_count()],
            cones: Vec::new(),
        }
    }

    /// Classifies `source` against the shadow cones from `x` of the
    /// primitives `list`: true when one hides it whole, else the
    /// primitives whose cones cut it are appended to `partial`.
    fn sort_out(
        &mut self,
        occ: &Occluders,
        list: &[u32],
        x: DVec3,
        source: &[DVec3],
        partial: &mut Vec<u32>,
    ) -> bool {
        for &i in list.iter() {
            match self.classify(occ, i, x, source) {
                ConeSide::Outside => {}
                ConeSide::Inside => return true,
                ConeSide::Partial => partial.push(i),
            }
        }
        false
    }

    /// Where `source` lies against primitive `prim`'s shadow cone from `x`.
    fn classify(&mut self, occ: &Occluders, prim: u32, x: DVec3, source: &[DVec3]) -> ConeSide {
        let at = match self.slot[prim as usize] {
            0 => {
                self.cones.push(occ.shadow_cone(prim, x));
                self.slot[prim as usize] = self.cones.len() as u32;
                self.cones.len() - 1
            }
            k => k as usize - 1,
        };
        self.cones[at]
            .as_ref()
            .map_or(ConeSide::Outside, |c| c.classify(source))
    }
}

/// Is `p` inside the convex polygon (or on its edge), judged in its plane?
fn contains(poly: &[DVec3], p: DVec3) -> bool {
    let n = scanlux_geom::newell_normal(poly);
    let k = poly.len();
    (0..k).all(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % k]);
        (b - a).cross(p - a).dot(n)
            >= -1e-9 * (b - a).length_squared().max(f64::MIN_POSITIVE) * n.length()
    })
}

/// (max, area-weighted mean) over lit leaves of the summed emitter-side
/// bounds on the leaf's path relative to its allowance basis.
fn estimated_error(h: &Hierarchy) -> (f64, f64) {
    let mut sums = vec![0.0; h.elems.len()];
    // Parents are created before children, so one pass in index order
    // accumulates each path.
    let mut parent_sum = vec![0.0; h.elems.len()];
    for e in 0..h.elems.len() {
        let own: f64 = h.in_links[e].iter().map(|l| h.link_errors(l).1).sum();
        sums[e] = parent_sum[e] + own;
        if let Some([a, b]) = h.elems[e].children {
            parent_sum[a as usize] = sums[e];
            parent_sum[b as usize] = sums[e];
        }
    }
    let (mut max, mut acc, mut area) = (0.0f64, 0.0, 0.0);
    for (e, el) in h.elems.iter().enumerate() {
        if el.children.is_some() {
            continue;
        }
        let total = lux(el.direct) + lux(h.e_ind[e]);
        if total <= 0.0 {
            continue;
        }
        let rel = sums[e] / total.max(h.floor);
        max = max.max(rel);
        acc += rel * el.area;
        area += el.area;
    }
    (max, if area > 0.0 { acc / area } else { 0.0 })
}
