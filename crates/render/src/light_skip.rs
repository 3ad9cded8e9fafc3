//! Provably safe light selection: at each shaded point, the lights whose
//! contribution cannot matter are left out, and what they could have added
//! is bounded and counted.
//!
//! # The bound
//! Occlusion only removes parts of a source, so a light's shadowed
//! illuminance at a point is at most its unshadowed one, u_l (the
//! closed-form kernel alone, [`LightField::unshadowed`]; the two routes'
//! rounding differs by about 1e-13 relative). The lights of a point are taken
//! in decreasing order of u (per group of points: of the group's largest u,
//! ties in light order), each computed exactly with its shadows, and a point
//! stops as soon as the lights left would add at most
//!
//! ```text
//! Σ_rest colour_l,c · u_l  ≤  relative · max(S_c, floor)   in every channel c
//! ```
//!
//! where S_c is what the computed lights gave (a lower bound of the point's
//! direct illuminance, since every term is ≥ 0). The lights left out add
//! nothing, so the point's value is low by at most that bound: relative to
//! the local total, or to `floor` where the total is below it.
//!
//! # Budgets
//! - Exact mode: `relative` = [`EXACT_SKIP_RELATIVE`] (1e-10, a tenth of the
//!   1e-9 exact mode states), no floor.
//! - Gouraud: [`GOURAUD_SKIP_SHARE`] of the tolerance with Gouraud's own
//!   error floor; the subdivision is held to the rest of the tolerance, so
//!   the two errors together stay within it.
//! - Probes (`scanlux illuminance`) and Gouraud's error-floor scale skip
//!   nothing.
//!
//! The values a point keeps are summed in light order, so a point that
//! skips nothing gets the same bits as without a budget.

use std::sync::atomic::{AtomicU64, Ordering};

use scanlux_geom::DVec3;

use crate::shading::{Irradiance, LightField, RegionShadow};

/// The share of the local total illuminance exact mode may leave out by
/// skipping lights.
///
/// Reason: exact mode states 1e-9 relative; a tenth of it goes to skipped
/// lights, and the kernels (which agree with quadrature to about 1e-12) keep
/// the rest. Most lights exact mode skips have a bound of exactly 0 at the
/// point (behind it, outside a beam's cone); on the medium office the largest
/// skipped bound was 5e-11 of the local total.
pub const EXACT_SKIP_RELATIVE: f64 = 1e-10;

/// The share of Gouraud's tolerance given to skipped lights; the
/// subdivision's interpolation is held to the remaining (1 − share).
///
/// Reason: a tenth leaves the interpolation 90 % of the budget (its test
/// already asks for 40 % of it at the sample points, `REFINE_SAFETY`), while
/// letting a point in an open-plan office leave out the far luminaires whose
/// bounds together are under a thousandth of what the near ones give.
pub const GOURAUD_SKIP_SHARE: f64 = 0.1;

/// How much of a point's direct illuminance shading may leave out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkipBudget {
    /// The bound of the lights left out, relative to the point's computed
    /// illuminance (per channel), in [0, 1).
    pub relative: f64,
    /// The illuminance (lux) below which `relative` applies to `floor`
    /// instead: Gouraud's error floor, 0 in exact mode.
    pub floor: f64,
}

impl SkipBudget {
    /// Exact mode's budget: [`EXACT_SKIP_RELATIVE`], no floor.
    pub const EXACT: Self = Self {
        relative: EXACT_SKIP_RELATIVE,
        floor: 0.0,
    };

    /// Gouraud's budget for tolerance `tolerance` and error floor `floor`
    /// (lux): [`GOURAUD_SKIP_SHARE`] of the tolerance.
    pub fn gouraud(tolerance: f64, floor: f64) -> Self {
        Self {
            relative: GOURAUD_SKIP_SHARE * tolerance,
            floor,
        }
    }

    /// Whether lights adding at most `rest` (per channel, lux) may be left
    /// out of a point whose computed lights gave `sum`.
    fn allows(&self, rest: &Irradiance, sum: &Irradiance) -> bool {
        (0..4).all(|c| rest[c] <= self.relative * sum[c].max(self.floor))
    }

    /// The bound `rest` as a share of what it is measured against (0 when
    /// nothing is left out).
    fn share(&self, rest: &Irradiance, sum: &Irradiance) -> f64 {
        (0..4)
            .map(|c| {
                let scale = sum[c].max(self.floor);
                if rest[c] > 0.0 { rest[c] / scale } else { 0.0 }
            })
            .fold(0.0, f64::max)
    }
}

/// What the budget left out over a render: (point, light) evaluations
/// skipped and the largest bound of a point's skipped lights relative to
/// what it was measured against. Thread-safe; both are independent of the
/// order points are shaded in.
#[derive(Debug, Default)]
pub struct SkipCounter {
    skipped: AtomicU64,
    worst_bits: AtomicU64,
}

impl SkipCounter {
    fn record(&self, lights: u64, share: f64) {
        if lights == 0 {
            return;
        }
        self.skipped.fetch_add(lights, Ordering::Relaxed);
        // Non-negative finite f64s order as their bit patterns do.
        self.worst_bits
            .fetch_max(share.to_bits(), Ordering::Relaxed);
    }

    /// (point, light) evaluations left out so far.
    pub fn skipped(&self) -> u64 {
        self.skipped.load(Ordering::Relaxed)
    }

    /// The largest relative bound of one point's left-out lights so far.
    pub fn worst_share(&self) -> f64 {
        f64::from_bits(self.worst_bits.load(Ordering::Relaxed))
    }
}

/// `compute(l, points, out)`: light `l`'s shadowed illuminance (lux) at
/// each of `points`, appended to `out` in order.
pub(crate) type ComputeLight<'a> = dyn FnMut(usize, &[DVec3], &mut Vec<f64>) + 'a;

/// The irradiance at each of `points` (normal `n`) with the lights the
/// budget allows left out; `known[l]` is what is known of light `l` over
/// the points (lights beyond `known` are not known), and `compute(l, pts,
/// out)` appends light `l`'s shadowed illuminance at `pts` to `out`.
pub(crate) fn irradiance_skipping(
    lights: &dyn LightField,
    points: &[DVec3],
    n: DVec3,
    known: &[RegionShadow],
    budget: &SkipBudget,
    skips: &SkipCounter,
    compute: &mut ComputeLight,
) -> Vec<Irradiance> {
    let (nl, np) = (lights.len(), points.len());
    let dark = |l: usize| matches!(known.get(l), Some(RegionShadow::Dark));
    // Unshadowed bounds, light-major; lights known dark need none.
    let mut bound = vec![0.0; nl * np];
    for l in (0..nl).filter(|&l| !dark(l)) {
        for (b, &p) in bound[l * np..(l + 1) * np].iter_mut().zip(points) {
            *b = lights.unshadowed(l, p, n);
        }
    }
    let group_max = |l: usize| {
        bound[l * np..(l + 1) * np]
            .iter()
            .fold(0.0, |m: f64, &b| m.max(b))
    };
    let mut order: Vec<usize> = (0..nl).filter(|&l| !dark(l)).collect();
    order.sort_by(|&a, &b| group_max(b).total_cmp(&group_max(a)).then(a.cmp(&b)));
    // rest[k·np + p]: what lights order[k..] could add at point p.
    let mut rest = vec![[0.0; 4]; (order.len() + 1) * np];
    for (k, &l) in order.iter().enumerate().rev() {
        let c = lights.color(l);
        for p in 0..np {
            let (u, r) = (bound[l * np + p], rest[(k + 1) * np + p]);
            rest[k * np + p] = [r[0] + c[0] * u, r[1] + c[1] * u, r[2] + c[2] * u, r[3] + u];
        }
    }
    // value[l·np + p]: light l's exact contribution where kept[l·np + p]
    // (lights known dark are kept at 0).
    let mut value = vec![0.0; nl * np];
    let mut kept = vec![false; nl * np];
    for l in (0..nl).filter(|&l| dark(l)) {
        kept[l * np..(l + 1) * np].fill(true);
    }
    let mut sum = vec![[0.0; 4]; np];
    let mut open: Vec<usize> = (0..np).collect();
    let (mut subset, mut got) = (Vec::with_capacity(np), Vec::with_capacity(np));
    for (k, &l) in order.iter().enumerate() {
        open.retain(|&p| {
            let r = &rest[k * np + p];
            let stop = budget.allows(r, &sum[p]);
            if stop {
                skips.record((order.len() - k) as u64, budget.share(r, &sum[p]));
            }
            !stop
        });
        if open.is_empty() {
            break;
        }
        got.clear();
        if matches!(known.get(l), Some(RegionShadow::Unoccluded)) {
            got.extend(open.iter().map(|&p| bound[l * np + p]));
        } else {
            subset.clear();
            subset.extend(open.iter().map(|&p| points[p]));
            compute(l, &subset, &mut got);
        }
        let c = lights.color(l);
        for (&p, &e) in open.iter().zip(&got) {
            value[l * np + p] = e;
            kept[l * np + p] = true;
            let s = &mut sum[p];
            s[0] += c[0] * e;
            s[1] += c[1] * e;
            s[2] += c[2] * e;
            s[3] += e;
        }
    }
    // Sums in light order, as without a budget.
    let mut out = vec![[0.0; 4]; np];
    for l in 0..nl {
        let c = lights.color(l);
        let row = l * np..(l + 1) * np;
        for ((o, &e), &keep) in out.iter_mut().zip(&value[row.clone()]).zip(&kept[row]) {
            if keep {
                o[0] += c[0] * e;
                o[1] += c[1] * e;
                o[2] += c[2] * e;
                o[3] += e;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests;
