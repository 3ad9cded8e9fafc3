//! Refinement of the link hierarchy: each link's two error bounds against
//! its allowance decide whether it is kept or replaced by links to the
//! halves of its receiver or its emitter, one level per round.

use std::collections::BTreeSet;

use rayon::prelude::*;
use scanlux_visibility::Occluders;

use crate::element::{self, Element};
use crate::link::Link;
use crate::settings::{LINK_FLOOR_REL, MAX_DEPTH, Settings};
use crate::solve::Hierarchy;
use crate::surface::DirectField;
use crate::{LUX_WEIGHTS, lux};

/// What refinement does with a link.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Decision {
    Keep,
    SplitReceiver,
    SplitEmitter,
}

impl Hierarchy {
    /// Can element `e` be split further?
    fn splittable(&self, e: u32) -> bool {
        let el = &self.elems[e as usize];
        el.children.is_some()
            || (!el.unsplittable && el.depth < MAX_DEPTH && el.area > 2.0 * self.min_area)
    }

    /// Variation of an emitter's luminance over its area (cd/m², lux-weighted):
    /// the larger of ρ times the spread of its direct samples plus, on a
    /// textured surface, the spread of ρ over them times its illuminance
    /// (over π) and, once split, the difference between its children.
    fn emitter_variation(&self, s: u32) -> f64 {
        let el = &self.elems[s as usize];
        let (rho, e_ind) = (el.rho, self.e_ind[s as usize]);
        let direct: f64 = (0..3)
            .map(|c| {
                LUX_WEIGHTS[c] * rho[c] * el.direct_spread[c]
                    + LUX_WEIGHTS[c] * el.rho_spread[c] * (el.direct[c] + e_ind[c])
            })
            .sum();
        let children = el.children.map_or(0.0, |[a, b]| {
            (lux(self.lum[a as usize]) - lux(self.lum[b as usize])).abs()
        });
        (direct / std::f64::consts::PI).max(children)
    }

    /// The receiver-side (quadrature) and emitter-side (non-uniform
    /// emitter) error bounds of a link (lux).
    pub fn link_errors(&self, l: &Link) -> (f64, f64) {
        let ls = lux(self.lum[l.emitter as usize]);
        let quadrature = l.quadrature;
        (
            ls * quadrature,
            l.g * self.emitter_variation(l.emitter) * l.kernel_variation,
        )
    }

    /// The error allowance for receiver `r` (lux): the tolerance times its
    /// total illuminance, at least the dark floor.
    pub fn allowance(&self, r: u32, tolerance: f64) -> f64 {
        let el = &self.elems[r as usize];
        let total = lux(el.direct) + lux(self.e_ind[r as usize]);
        tolerance * total.max(self.floor)
    }

    /// Both bounds are held to the tolerance relative to the link's own
    /// illuminance L_s·ḡ (at least [`LINK_FLOOR_REL`] of the receiver's
    /// allowance), times 1 − ρ_max. Relative, because the errors of a
    /// receiver's links need not cancel: quadrature errors are systematic, and an emitter whose luminance varies over it
    /// delivers its flux to the wrong receivers in a way correlated with
    /// the geometry (a bright part near a corner sends more to the
    /// neighbouring wall than the element's average does). Times 1 − ρ_max,
    /// because such an error in the flux a link carries returns with every
    /// bounce. Measured on the closed box: with an absolute emitter-side
    /// allowance the energy balance drifted by 2 % as the tolerance
    /// tightened; held this way it stays within 0.02 %.
    fn decide(&self, r: u32, l: &Link, tolerance: f64) -> Decision {
        let (err_r, err_s) = self.link_errors(l);
        let allow = self.allowance(r, tolerance);
        let own = tolerance * lux(self.lum[l.emitter as usize]) * l.g;
        let allow_r = own.max(LINK_FLOOR_REL * allow) * (1.0 - self.rho_max);
        let (over_r, over_s) = (err_r > allow_r, err_s > allow_r);
        if !over_r && !over_s {
            return Decision::Keep;
        }
        let (can_r, can_s) = (self.splittable(r), self.splittable(l.emitter));
        // Split the side whose bound is exceeded more.
        let r_first =
            err_r / allow_r.max(f64::MIN_POSITIVE) >= err_s / allow_r.max(f64::MIN_POSITIVE);
        // Splitting the emitter lowers the quadrature estimate only if the
        // rule then samples it (the smaller element, module `link`): while
        // the samples stay on the receiver, the halves' errors add up to the
        // parent's and would only pass the link floor one by one.
        let (r_area, s_area) = (
            self.elems[r as usize].area,
            self.elems[l.emitter as usize].area,
        );
        let s_helps = over_s || s_area < 2.0 * r_area;
        match (r_first, can_r, can_s) {
            (true, true, _) | (false, true, false) => Decision::SplitReceiver,
            (_, _, true) if s_helps => Decision::SplitEmitter,
            _ => Decision::Keep,
        }
    }

    /// One refinement round; returns the number of links replaced.
    pub(crate) fn refine_round(
        &mut self,
        occluders: &Occluders,
        direct: &dyn DirectField,
        settings: &Settings,
    ) -> usize {
        let decisions = self.decide_all(settings.tolerance);
        let to_split = self.elements_to_split(&decisions);
        let new_ids = self.split_elements(&to_split);
        self.sample_direct(&new_ids, direct);
        let (jobs, refined) = self.replace_split_links(decisions);
        self.add_links(occluders, &jobs);
        refined
    }

    /// The decision for every link, by receiver element then link (in
    /// parallel, collected in that order).
    fn decide_all(&self, tolerance: f64) -> Vec<Vec<Decision>> {
        (0..self.elems.len() as u32)
            .into_par_iter()
            .map(|r| {
                self.in_links[r as usize]
                    .iter()
                    .map(|l| self.decide(r, l, tolerance))
                    .collect()
            })
            .collect()
    }

    /// The elements some decision splits (receivers or emitters), ascending.
    fn elements_to_split(&self, decisions: &[Vec<Decision>]) -> BTreeSet<u32> {
        let mut to_split = BTreeSet::new();
        for (r, ds) in decisions.iter().enumerate() {
            for (l, d) in self.in_links[r].iter().zip(ds) {
                match d {
                    Decision::SplitReceiver => {
                        to_split.insert(r as u32);
                    }
                    Decision::SplitEmitter => {
                        to_split.insert(l.emitter);
                    }
                    Decision::Keep => {}
                }
            }
        }
        to_split
    }

    /// Splits each element of `to_split` not split yet into two children
    /// (which start with their parent's indirect light and luminance), or
    /// marks it unsplittable; returns the new elements' ids.
    fn split_elements(&mut self, to_split: &BTreeSet<u32>) -> Vec<u32> {
        let mut new_ids = Vec::new();
        for &e in to_split {
            if self.elems[e as usize].children.is_some() {
                continue;
            }
            let el = &self.elems[e as usize];
            match element::split(&el.poly, 0.0) {
                Some((a, b, normal, origin)) => {
                    let (side, depth) = (el.side, el.depth + 1);
                    let first = self.elems.len() as u32;
                    for poly in [a, b] {
                        let mut child = Element::new(side, poly, depth);
                        let s = &self.sides[side as usize];
                        child.set_reflectance(s.rho, s.texture.as_deref());
                        self.rho_max = child.rho.iter().copied().fold(self.rho_max, f64::max);
                        self.elems.push(child);
                    }
                    let el = &mut self.elems[e as usize];
                    el.children = Some([first, first + 1]);
                    el.split = (normal, origin);
                    new_ids.extend([first, first + 1]);
                    for _ in 0..2 {
                        self.in_links.push(Vec::new());
                        self.gathered.push([0.0; 3]);
                        self.e_ind.push(self.e_ind[e as usize]);
                        self.lum.push(self.lum[e as usize]);
                    }
                }
                None => self.elems[e as usize].unsplittable = true,
            }
        }
        new_ids
    }

    /// Removes the links whose split side now has children and returns the
    /// jobs for their replacements (receiver, emitter, the parent link's
    /// occluder list), two per link, with the number of links replaced.
    fn replace_split_links(
        &mut self,
        decisions: Vec<Vec<Decision>>,
    ) -> (Vec<(u32, u32, Option<u32>)>, usize) {
        let mut jobs = Vec::new();
        let mut refined = 0;
        for (r, ds) in decisions.into_iter().enumerate() {
            let old = std::mem::take(&mut self.in_links[r]);
            let mut kept = Vec::with_capacity(old.len());
            for (l, d) in old.into_iter().zip(ds) {
                let target = match d {
                    Decision::SplitReceiver => r as u32,
                    Decision::SplitEmitter => l.emitter,
                    Decision::Keep => u32::MAX,
                };
                match self.elems.get(target as usize).and_then(|el| el.children) {
                    Some([a, b]) => {
                        refined += 1;
                        let parent = Some(l.occluders);
                        if d == Decision::SplitReceiver {
                            jobs.extend([(a, l.emitter, parent), (b, l.emitter, parent)]);
                        } else {
                            jobs.extend([(r as u32, a, parent), (r as u32, b, parent)]);
                        }
                    }
                    None => kept.push(l),
                }
            }
            self.in_links[r] = kept;
        }
        (jobs, refined)
    }
}
