//! The indirect illuminance at free points: probes anywhere in the scene
//! (a work plane in mid-air, a meter held at a desk), not only on surfaces.
//!
//! [`Solution::indirect`] gathers through the links of the surface element
//! holding the point; a free point has no element and no links. Here every
//! lit side's element tree is walked from its root: an element s is used
//! as one uniform emitter, its average luminance L̄_s times the exact
//! visible kernel G(x, s), once the spread ΔL_s of the luminance over its
//! leaves is small enough; otherwise its two halves are tried. Leaves are
//! always used.
//!
//! # Emitter luminances: a second final gather
//! The solve's leaf luminances carry its receiver-side error (a leaf keeps
//! the average its links give, e.g. a shadowed floor patch under a table
//! linked at a coarse level gets the whole floor's indirect average), which
//! the final gather removes for points on surfaces but a free point would
//! see directly. So [`Solution::point_gather`] first re-gathers every lit
//! leaf: L_l = ρ(E_d + E_i(c_l))/π with E_i(c_l) the final gather
//! ([`Solution::indirect`]) at the leaf's centroid c_l (the weighted mean
//! of its quadrature points), in parallel; inner elements take the area
//! average of their children. This costs one final gather per lit leaf,
//! once per solution. (Averaging the gather over the leaf's 4–6 quadrature
//! points instead cost five times as much and was no closer to the
//! Monte-Carlo oracle: +5 % against +2.7 % under the table.)
//!
//! # Error
//! Using L̄_s instead of the leaves' own luminances changes the result by
//! |Σ_l (L_l − L̄_s)·G(x, l)| ≤ ΔL_s·G(x, s) (the kernel is additive over
//! the leaves and G ≤ the unoccluded kernel G_u). An element is used when
//! ΔL_s ≤ [`POINT_SHARE`]·tolerance·L̄_s (relative: the sum of these is at
//! most that share of the tolerance times the gathered E_i) or when
//! ΔL_s·G_u(x, s) ≤ [`LINK_FLOOR_REL`]·tolerance·floor (a hundred of those
//! add at most the tolerance times the dark floor). Visibility is exact
//! (visible convex pieces). So at a free point the gather adds at most
//! about half the tolerance (relative to E_i, at least the dark floor) to
//! the solve's own error.

use std::f64::consts::PI;

use rayon::prelude::*;
use scanlux_geom::DVec3;

use crate::settings::LINK_FLOOR_REL;
use crate::solution::Solution;
use crate::{kernel, lux};

/// Share of the tolerance the luminance-spread error of a free-point
/// gather may take, relative to the gathered indirect illuminance.
///
/// Reason: half of the budget stays with the solve's own error.
pub const POINT_SHARE: f64 = 0.5;

/// The indirect illuminance of a [`Solution`] at any point
/// ([module docs](self)); built once per solution by
/// [`Solution::point_gather`].
pub struct PointGather<'s, 'o> {
    solution: &'s Solution<'o>,
    /// Per element: the re-gathered luminance (cd/m², RGB), area averages
    /// above the leaves.
    lum: Vec<[f64; 3]>,
    /// Per element: max − min of the leaves' luminance below it (cd/m²,
    /// lux-weighted).
    spread: Vec<f64>,
}

impl<'o> Solution<'o> {
    /// A gatherer for free points (probes not on any surface); re-gathers
    /// the emitters' luminances first ([module docs](self)).
    pub fn point_gather(&self) -> PointGather<'_, 'o> {
        let h = &self.h;
        let n = h.elems.len();
        // Lit leaves (a leaf of a dark side, or of ρ = 0, emits nothing).
        let leaves: Vec<usize> = (0..n)
            .filter(|&e| {
                let el = &h.elems[e];
                let side = &h.sides[el.side as usize];
                el.children.is_none() && lux(el.rho) > 0.0 && lux(h.lum[side.root as usize]) > 0.0
            })
            .collect();
        let regathered: Vec<[f64; 3]> = leaves
            .par_iter()
            .map(|&e| {
                let el = &h.elems[e];
                let side = &h.sides[el.side as usize];
                let x = el.samples.iter().fold(DVec3::ZERO, |a, &(x, w)| a + x * w);
                let ei = self.indirect(side.info.face, x, side.info.normal);
                std::array::from_fn(|c| el.rho[c] * (el.direct[c] + ei[c]) / PI)
            })
            .collect();
        let mut lum = vec![[0.0; 3]; n];
        for (&e, l) in leaves.iter().zip(regathered) {
            lum[e] = l;
        }
        let mut lo = vec![f64::INFINITY; n];
        let mut hi = vec![f64::NEG_INFINITY; n];
        // Children are created after their parents: a reverse pass sees
        // every child before its parent.
        for e in (0..n).rev() {
            match h.elems[e].children {
                None => {
                    let l = lux(lum[e]);
                    lo[e] = l;
                    hi[e] = l;
                }
                Some([a, b]) => {
                    let (a, b) = (a as usize, b as usize);
                    let (wa, wb) = (h.elems[a].area, h.elems[b].area);
                    let total = wa + wb;
                    if total > 0.0 {
                        lum[e] = std::array::from_fn(|c| (wa * lum[a][c] + wb * lum[b][c]) / total);
                    }
                    lo[e] = lo[a].min(lo[b]);
                    hi[e] = hi[a].max(hi[b]);
                }
            }
        }
        let spread = lo.iter().zip(&hi).map(|(l, h)| (h - l).max(0.0)).collect();
        PointGather {
            solution: self,
            lum,
            spread,
        }
    }
}

impl PointGather<'_, '_> {
    /// E_indirect (RGB lux) at `p` on the side of unit normal `n`, seeing
    /// past every occluder face except `ignore` (the face a probe lies on,
    /// if any). Zero for a non-finite point or normal.
    pub fn indirect(&self, p: DVec3, n: DVec3, ignore: Option<u32>) -> [f64; 3] {
        let sol = self.solution;
        let h = &sol.h;
        let mut e = [0.0; 3];
        if !p.is_finite() || !n.is_finite() {
            return e;
        }
        let floor_allowance = LINK_FLOOR_REL * sol.tolerance * h.floor;
        let mut stack = Vec::with_capacity(64);
        for side in &h.sides {
            if Some(side.info.face) == ignore {
                continue;
            }
            let ns = side.info.normal;
            stack.push(side.root);
            while let Some(s) = stack.pop() {
                let ls = self.lum[s as usize];
                let mean = lux(ls);
                if mean <= 0.0 {
                    // An average of non-negative luminances: all zero below.
                    continue;
                }
                let el = &h.elems[s as usize];
                let gu = kernel::unoccluded(p, n, &el.poly, ns);
                if gu == 0.0 {
                    // Children are parts of s: their kernels are 0 as well.
                    continue;
                }
                let spread = self.spread[s as usize];
                let uniform_enough =
                    spread <= POINT_SHARE * sol.tolerance * mean || spread * gu <= floor_allowance;
                match el.children {
                    Some([a, b]) if !uniform_enough => {
                        stack.push(b);
                        stack.push(a);
                    }
                    _ => {
                        let g = kernel::visible(sol.occluders, p, n, &el.poly, ignore).min(gu);
                        for c in 0..3 {
                            e[c] += ls[c] * g;
                        }
                    }
                }
            }
        }
        e
    }
}
