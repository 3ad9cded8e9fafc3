//! Provably safe light selection: at each shaded point, the lights whose
//! contribution cannot matter are left out, and what they could have added
//! is bounded and counted.
//!
//! # The bound
//! Occlusion only removes parts of a source, so a light's shadowed
//! illuminance at a point is at most its unshadowed one, u_l (the
//! closed-form kernel alone, [`LightField::unshadowed`]; the two routes'
//! rounding differs by about 1e-13 relative). Lights known dark over the
//! points add 0 and lights known unoccluded their kernel, always (neither
//! runs a shadow query, so leaving them out would save nothing). The others
//! are taken in decreasing order of u (per group of points: of the group's
//! largest u, ties in light order), each computed exactly with its shadows
//! (a source seen whole and unoccluded, with none of it behind the
//! receiver's plane, takes u itself, the same bits), and a point stops as soon as the lights left would add at most
//!
//! ```text
//! Σ_rest colour_l,c · u_l  ≤  relative · max(S_c, floor)   in every channel c
//! ```
//!
//! where S_c is what the kept lights gave (a lower bound of the point's
//! direct illuminance, since every term is ≥ 0). The lights left out add
//! nothing, so the point's value is low by at most that bound: relative to
//! the local total, or to `floor` where the total is below it.
//!
//! # Budgets
//! - Exact mode: `relative` = [`EXACT_SKIP_RELATIVE`] (1e-10, a tenth of the
//!   1e-9 exact mode states), no floor.
//! - Gouraud: the pixels it shades exactly (triangles a shadow boundary may
//!   cross, small or unresolved ones) take [`GOURAUD_SKIP_SHARE`] of the
//!   tolerance with Gouraud's own error floor. Interpolated values leave
//!   nothing out: a triangle is interpolated only when every light is known
//!   dark or unoccluded over it, so its vertices run no shadow query (the
//!   plain sum), and the subdivision keeps the whole tolerance. Each pixel is
//!   thus within the tolerance by one of the two routes, never both.
//! - Probes (`scanlux illuminance`) and Gouraud's error-floor scale skip
//!   nothing.
//!
//! The values a point keeps are summed in light order, so a point that
//! skips nothing gets the same bits as without a budget; points where every
//! light is known take the plain sum without any of this.

use std::cell::RefCell;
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

/// The share of Gouraud's tolerance (relative to max(E, floor), as the
/// subdivision measures it) that a pixel Gouraud shades exactly may leave
/// out by skipping lights.
///
/// Reason: those pixels carry no interpolation error, so any share up to 1
/// keeps them within the tolerance; a tenth keeps them ten times closer to
/// exact mode than the interpolated pixels next to them are allowed to be,
/// while letting a point in an open-plan office leave out the far
/// luminaires (their bounds together under a thousandth of what the near
/// ones give). Measured on the medium office (Gouraud 0.01; callgrind at
/// 160×120, one thread; `scanlux bench` at 640×480): 0.1 cost 3.8 % fewer
/// instructions than no selection and raised the RMS error against exact
/// from 2.67e-4 to 3.42e-4; 0.5 cost 11.6 % fewer but raised it to 1.28e-3
/// (max 3.99e-3 → 4.97e-3).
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

/// `compute(l, points, u, out)`: light `l`'s shadowed illuminance (lux) at
/// each of `points`, appended to `out` in order; `u[i]` is its unshadowed
/// value at `points[i]` ([`LightField::illuminance_region_bounded`]).
pub(crate) type ComputeLight<'a> = dyn FnMut(usize, &[DVec3], &[f64], &mut Vec<f64>) + 'a;

/// The buffers of one [`irradiance_skipping`] call, kept per thread so that
/// a group of a few pixels does not pay for a dozen allocations (the first
/// version's did: fig7_6's Gouraud frame cost 40 % more instructions);
/// every buffer is overwritten before it is read.
#[derive(Default)]
struct Scratch {
    /// u of light `l` at point `p`, light-major (`l·np + p`).
    bound: Vec<f64>,
    /// (largest u over the points, light), in the order lights are taken.
    order: Vec<(f64, usize)>,
    /// What lights `order[k..]` could add at point `p` (`k·np + p`).
    rest: Vec<Irradiance>,
    /// Light `l`'s exact value at point `p` where `kept`.
    value: Vec<f64>,
    kept: Vec<bool>,
    /// What the computed lights gave at each point.
    sum: Vec<Irradiance>,
    /// Points still taking lights.
    open: Vec<usize>,
    subset: Vec<DVec3>,
    subset_bound: Vec<f64>,
    got: Vec<f64>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

/// Points of one face to shade: their unit normal `n` and what is known of
/// each light over them (`known[l]`; lights beyond `known` are not known).
pub(crate) struct Points<'a> {
    pub(crate) points: &'a [DVec3],
    pub(crate) n: DVec3,
    pub(crate) known: &'a [RegionShadow],
}

impl Points<'_> {
    /// Whether every light is known dark or unoccluded: then nothing can be
    /// saved (each value is its bound), and the plain sum is the answer.
    pub(crate) fn all_known(&self, lights: usize) -> bool {
        self.known.len() >= lights
            && self.known[..lights]
                .iter()
                .all(|k| *k != RegionShadow::Partial)
    }
}

/// The irradiance at each of `at.points` with the lights the budget allows
/// left out; `compute` gives a light's shadowed illuminance at some of the
/// points. Lights known dark add 0 and lights known unoccluded their kernel,
/// both always (they cost no shadow query); only the others are ordered by
/// their bounds and may be left out.
pub(crate) fn irradiance_skipping(
    lights: &dyn LightField,
    at: &Points<'_>,
    budget: &SkipBudget,
    skips: &SkipCounter,
    compute: &mut ComputeLight,
) -> Vec<Irradiance> {
    SCRATCH.with(|cell| match cell.try_borrow_mut() {
        Ok(mut scratch) => scratch.shade(lights, at, (budget, skips), compute),
        // Re-entered on this thread (a light's computation waiting on
        // parallel work that ran another point here): fresh buffers.
        Err(_) => Scratch::default().shade(lights, at, (budget, skips), compute),
    })
}

impl Scratch {
    fn shade(
        &mut self,
        lights: &dyn LightField,
        at: &Points<'_>,
        (budget, skips): (&SkipBudget, &SkipCounter),
        compute: &mut ComputeLight,
    ) -> Vec<Irradiance> {
        let w = self;
        let (points, n) = (at.points, at.n);
        let (nl, np) = (lights.len(), points.len());
        w.bound.clear();
        w.bound.resize(nl * np, 0.0);
        w.value.clear();
        w.value.resize(nl * np, 0.0);
        w.kept.clear();
        w.kept.resize(nl * np, false);
        w.sum.clear();
        w.sum.resize(np, [0.0; 4]);
        w.order.clear();
        for l in 0..nl {
            let row = l * np..(l + 1) * np;
            match at.known.get(l) {
                Some(RegionShadow::Dark) => w.kept[row].fill(true),
                Some(RegionShadow::Unoccluded) => {
                    let c = lights.color(l);
                    for (k, &p) in row.zip(points) {
                        let e = lights.unshadowed(l, p, n);
                        w.value[k] = e;
                        w.kept[k] = true;
                        add(&mut w.sum[k - l * np], c, e);
                    }
                }
                _ => {
                    let mut top = 0.0f64;
                    for (b, &p) in w.bound[row].iter_mut().zip(points) {
                        *b = lights.unshadowed(l, p, n);
                        top = top.max(*b);
                    }
                    w.order.push((top, l));
                }
            }
        }
        // Decreasing largest bound, ties in light order.
        w.order
            .sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        let nk = w.order.len();
        w.rest.clear();
        w.rest.resize((nk + 1) * np, [0.0; 4]);
        for k in (0..nk).rev() {
            let l = w.order[k].1;
            let c = lights.color(l);
            for p in 0..np {
                let mut r = w.rest[(k + 1) * np + p];
                add(&mut r, c, w.bound[l * np + p]);
                w.rest[k * np + p] = r;
            }
        }
        w.open.clear();
        w.open.extend(0..np);
        for k in 0..nk {
            let l = w.order[k].1;
            let (rest, sum) = (&w.rest, &w.sum);
            w.open.retain(|&p| {
                let r = &rest[k * np + p];
                let stop = budget.allows(r, &sum[p]);
                if stop {
                    skips.record((nk - k) as u64, budget.share(r, &sum[p]));
                }
                !stop
            });
            if w.open.is_empty() {
                break;
            }
            w.subset.clear();
            w.subset.extend(w.open.iter().map(|&p| points[p]));
            w.subset_bound.clear();
            let bound = &w.bound;
            w.subset_bound
                .extend(w.open.iter().map(|&p| bound[l * np + p]));
            w.got.clear();
            compute(l, &w.subset, &w.subset_bound, &mut w.got);
            let c = lights.color(l);
            for (&p, &e) in w.open.iter().zip(&w.got) {
                w.value[l * np + p] = e;
                w.kept[l * np + p] = true;
                add(&mut w.sum[p], c, e);
            }
        }
        // Sums in light order, as without a budget.
        let mut out = vec![[0.0; 4]; np];
        for l in 0..nl {
            let c = lights.color(l);
            let row = l * np..(l + 1) * np;
            for ((o, &e), &keep) in out.iter_mut().zip(&w.value[row.clone()]).zip(&w.kept[row]) {
                if keep {
                    add(o, c, e);
                }
            }
        }
        out
    }
}

/// `acc += (colour × e, e)`, channel by channel.
fn add(acc: &mut Irradiance, c: [f64; 3], e: f64) {
    acc[0] += c[0] * e;
    acc[1] += c[1] * e;
    acc[2] += c[2] * e;
    acc[3] += e;
}

#[cfg(test)]
mod tests;
