//! The reference integrator: adaptive Gauss–Kronrod (G7/K15) quadrature of
//! the *defining* integrals, written independently of the closed forms in
//! `src/` (it shares no code with them; it only uses glam's vector type).
//!
//! - segment: E = I ∫ sin θ · max(0, cos β) / r² dl over the source;
//! - polygon: E = Ls ∬ cos θₛ · max(0, cos β) / r² dA over the source;
//! - distributions: Φ = ∫∫ I(C, γ) sin γ dγ dC.
//!
//! Integrals are split at every kink the caller knows (the receiver-plane
//! crossing, the foot of the perpendicular, table nodes) and refined
//! globally (QUADPACK QAG style) until the summed |K15 − G7| estimate is
//! below the tolerance; `converged` says whether it got there.

// QUADPACK's nodes and weights are kept with their published digits, so
// they can be checked against the source; f64 rounds them on parsing.
#![allow(clippy::excessive_precision)]

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use scanlux_geom::DVec3;

/// Kronrod abscissae on [−1, 1] (non-negative half, QUADPACK `qk15`).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.0,
];
/// Kronrod weights.
const WGK: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];
/// Gauss weights of the embedded 7-point rule (at XGK[1], XGK[3], XGK[5], XGK[7]).
const WG: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// Most subintervals one integral may use before giving up.
const MAX_INTERVALS: usize = 200_000;

/// A quadrature result.
#[derive(Clone, Copy, Debug)]
pub struct Quad {
    /// The integral.
    pub value: f64,
    /// The summed error estimate.
    pub error: f64,
    /// Whether the estimate met the tolerance.
    pub converged: bool,
    /// Integrand evaluations used.
    pub evaluations: usize,
}

struct Piece {
    k: usize,
    a: f64,
    b: f64,
    value: f64,
    error: f64,
}

impl PartialEq for Piece {
    fn eq(&self, other: &Self) -> bool {
        self.error == other.error
    }
}
impl Eq for Piece {}
impl PartialOrd for Piece {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Piece {
    fn cmp(&self, other: &Self) -> Ordering {
        self.error.total_cmp(&other.error)
    }
}

/// One K15 step with QUADPACK's `qk15` error estimate: |K − G| scaled by
/// (200|K − G|/resasc)^1.5 (the K15 error is far below the G7 error for
/// smooth integrands) and bounded below by 50 ε·∫|f| (rounding).
fn kronrod<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut fv = [0.0; 15];
    fv[7] = f(c);
    for j in 0..7 {
        let x = h * XGK[j];
        fv[j] = f(c - x);
        fv[14 - j] = f(c + x);
    }
    let mut k = fv[7] * WGK[7];
    let mut g = fv[7] * WG[3];
    let mut abs_k = fv[7].abs() * WGK[7];
    for j in 0..7 {
        let s = fv[j] + fv[14 - j];
        k += WGK[j] * s;
        abs_k += WGK[j] * (fv[j].abs() + fv[14 - j].abs());
        if j % 2 == 1 {
            g += WG[j / 2] * s;
        }
    }
    let mean = 0.5 * k;
    let mut asc = WGK[7] * (fv[7] - mean).abs();
    for j in 0..7 {
        asc += WGK[j] * ((fv[j] - mean).abs() + (fv[14 - j] - mean).abs());
    }
    let (value, res_abs, res_asc) = (k * h, abs_k * h.abs(), asc * h.abs());
    let mut err = ((k - g) * h).abs();
    if res_asc != 0.0 && err != 0.0 {
        err = res_asc * (200.0 * err / res_asc).powf(1.5).min(1.0);
    }
    if res_abs > f64::MIN_POSITIVE / (50.0 * f64::EPSILON) {
        err = err.max(50.0 * f64::EPSILON * res_abs);
    }
    (value, err)
}

/// ∫ f over [breaks[0], breaks[last]], split at every break (sorted here;
/// duplicates and NaNs dropped), to |error| ≤ max(abs, rel·|value|).
pub fn integrate<F: FnMut(f64) -> f64>(mut f: F, breaks: &[f64], rel: f64, abs: f64) -> Quad {
    let mut pts: Vec<f64> = breaks.iter().copied().filter(|x| x.is_finite()).collect();
    pts.sort_by(f64::total_cmp);
    pts.dedup();
    let widths: Vec<f64> = pts.windows(2).map(|w| w[1] - w[0]).collect();
    integrate_pieces(|k, tau| f(pts[k] + tau), &widths, rel, abs)
}

/// ∑ₖ ∫₀^{widths[k]} f(k, τ) dτ with one global error budget: piece k is
/// integrated in its own local coordinate τ (callers use this to keep
/// nodes accurate on pieces much shorter than their distance from 0).
pub fn integrate_pieces<F: FnMut(usize, f64) -> f64>(
    mut f: F,
    widths: &[f64],
    rel: f64,
    abs: f64,
) -> Quad {
    let mut heap = BinaryHeap::new();
    let mut evaluations = 0;
    for (k, &w) in widths.iter().enumerate() {
        let (value, error) = kronrod(&mut |x| f(k, x), 0.0, w);
        evaluations += 15;
        heap.push(Piece {
            k,
            a: 0.0,
            b: w,
            value,
            error,
        });
    }
    loop {
        let value: f64 = heap.iter().map(|p| p.value).sum();
        let error: f64 = heap.iter().map(|p| p.error).sum();
        let converged = error <= abs.max(rel * value.abs());
        if converged || heap.len() >= MAX_INTERVALS {
            return Quad {
                value,
                error,
                converged,
                evaluations,
            };
        }
        // Bisect the worst pieces; several per round keeps the sums cheap.
        let rounds = (heap.len() / 8).max(1);
        for _ in 0..rounds {
            let Some(worst) = heap.pop() else { break };
            let m = 0.5 * (worst.a + worst.b);
            if !(m > worst.a && m < worst.b) {
                // No room left to split: keep the piece as it is.
                heap.push(Piece {
                    error: 0.0,
                    ..worst
                });
                continue;
            }
            for (a, b) in [(worst.a, m), (m, worst.b)] {
                let (value, error) = kronrod(&mut |x| f(worst.k, x), a, b);
                evaluations += 15;
                heap.push(Piece {
                    k: worst.k,
                    a,
                    b,
                    value,
                    error,
                });
            }
        }
    }
}

/// Tolerance of the inner integral of a nested (2-D) quadrature relative to
/// the outer one: the inner error must not show in the outer estimate, and
/// must stay above the 50 ε rounding floor of each K15 step.
const INNER_TOLERANCE_FACTOR: f64 = 0.1;

/// ∬ f(x, y) over [x0, x1] × [y0, y1] with breaks in x and y (given as
/// lists including the ends), nested 1-D quadratures.
pub fn integrate_rect<F: Fn(f64, f64) -> f64>(
    f: F,
    x_breaks: &[f64],
    y_breaks: &[f64],
    rel: f64,
) -> Quad {
    let mut all_converged = true;
    let mut inner_evals = 0;
    let outer = integrate(
        |x| {
            let q = integrate(|y| f(x, y), y_breaks, rel * INNER_TOLERANCE_FACTOR, 0.0);
            all_converged &= q.converged;
            inner_evals += q.evaluations;
            q.value
        },
        x_breaks,
        rel,
        0.0,
    );
    Quad {
        converged: outer.converged && all_converged,
        evaluations: inner_evals,
        ..outer
    }
}

/// The defining integral of a Lambertian segment A→B (intensity `i` cd/m)
/// over t ∈ [t0, t1] at receiver `p` with unit normal `n`:
/// E = I ∫ sin θ · max(0, n·(Q − P)/r) / r² · L dt, Q = A + t(B − A).
pub fn segment_illuminance(
    (a, b, i): (DVec3, DVec3, f64),
    p: DVec3,
    n: DVec3,
    (t0, t1): (f64, f64),
    rel: f64,
) -> Quad {
    let d = b - a;
    let len = d.length();
    let u = d / len;
    // Each piece [ta, tb] is integrated in τ = t − ta from the vector
    // Q(ta) − P computed once, so that a piece far shorter than the segment
    // (a sliver cut off near an end) keeps its nodes' relative accuracy.
    let integrand = |base: DVec3, tau: f64| {
        let q = base + d * tau;
        let r2 = q.length_squared();
        let r = r2.sqrt();
        let sin_theta = q.cross(u).length() / r;
        let cos_beta = n.dot(q) / r;
        if cos_beta > 0.0 {
            i * sin_theta * cos_beta / r2 * len
        } else {
            0.0
        }
    };
    // Kinks and peaks: the receiver-plane crossing, the foot of the
    // perpendicular and points a few distances h around it.
    let mut breaks = vec![t0, t1];
    let fa = n.dot(a - p);
    let fd = n.dot(d);
    if fd != 0.0 {
        breaks.push(-fa / fd);
    }
    let t_foot = (p - a).dot(u) / len;
    let h = (p - a).cross(u).length();
    breaks.push(t_foot);
    for k in [1.0, 10.0, 100.0] {
        breaks.push(t_foot - k * h / len);
        breaks.push(t_foot + k * h / len);
    }
    let mut breaks: Vec<f64> = breaks.into_iter().filter(|&t| t >= t0 && t <= t1).collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let bases: Vec<DVec3> = breaks.iter().map(|&t| a + d * t - p).collect();
    let widths: Vec<f64> = breaks.windows(2).map(|w| w[1] - w[0]).collect();
    integrate_pieces(|k, tau| integrand(bases[k], tau), &widths, rel, 0.0)
}

/// The defining double integral of a Lambertian polygon (luminance `ls`,
/// emitting on the side its counter-clockwise winding faces) at receiver
/// `p` with unit normal `n`: E = Ls ∬ cos θₛ · max(0, cos β) / r² dA.
/// Triangle fan from vertex 0; each triangle Q = V0 + u·e1 + v·e2,
/// v ∈ [0, 1 − u], split where the receiver's horizon crosses it.
pub fn polygon_illuminance(
    vertices: &[DVec3],
    ls: f64,
    p: DVec3,
    n: DVec3,
    rel: f64,
    abs: f64,
) -> Quad {
    // One error budget for the whole polygon: a rough pass sizes it, so that
    // a triangle contributing little is not refined to its own relative
    // tolerance.
    let rough = polygon_fan(vertices, ls, p, n, 1e-6, abs);
    let budget = abs.max(rel * rough.value.abs());
    let q = polygon_fan(vertices, ls, p, n, rel, budget);
    Quad {
        converged: q.error <= budget,
        ..q
    }
}

/// The fan quadrature behind [`polygon_illuminance`]: each triangle to
/// max(abs/triangles, rel·|its value|).
fn polygon_fan(vertices: &[DVec3], ls: f64, p: DVec3, n: DVec3, rel: f64, abs: f64) -> Quad {
    // The emitting side: the right-hand normal of the winding.
    let mut normal = DVec3::ZERO;
    for k in 1..vertices.len() - 1 {
        normal += (vertices[k] - vertices[0]).cross(vertices[k + 1] - vertices[0]);
    }
    let ns = normal.normalize();
    let v0 = vertices[0];
    let mut total = Quad {
        value: 0.0,
        error: 0.0,
        converged: true,
        evaluations: 0,
    };
    for k in 1..vertices.len() - 1 {
        let e1 = vertices[k] - v0;
        let e2 = vertices[k + 1] - v0;
        let jac = e1.cross(e2).length();
        // g(u, v) = n·(Q − P) = g0 + u g1 + v g2.
        let g0 = n.dot(v0 - p);
        let (g1, g2) = (n.dot(e1), n.dot(e2));
        let f = |u: f64, v: f64| {
            let q = v0 + e1 * u + e2 * v - p;
            let r2 = q.length_squared();
            let r = r2.sqrt();
            let cos_s = -ns.dot(q) / r;
            let cos_b = n.dot(q) / r;
            if cos_s > 0.0 && cos_b > 0.0 {
                ls * cos_s * cos_b / r2 * jac
            } else {
                0.0
            }
        };
        let mut u_breaks = vec![0.0, 1.0];
        if g1 != 0.0 {
            u_breaks.push(-g0 / g1); // horizon meets the edge v = 0
        }
        if g1 != g2 {
            u_breaks.push(-(g0 + g2) / (g1 - g2)); // horizon meets v = 1 − u
        }
        let u_breaks: Vec<f64> = u_breaks
            .into_iter()
            .filter(|&u| (0.0..=1.0).contains(&u))
            .collect();
        let mut all = true;
        let mut evals = 0;
        let q = integrate(
            |u| {
                let top = 1.0 - u;
                let mut vb = vec![0.0, top];
                if g2 != 0.0 {
                    let vc = -(g0 + u * g1) / g2;
                    if vc > 0.0 && vc < top {
                        vb.push(vc);
                    }
                }
                let inner = integrate(
                    |v| f(u, v),
                    &vb,
                    rel * INNER_TOLERANCE_FACTOR,
                    abs * INNER_TOLERANCE_FACTOR,
                );
                all &= inner.converged;
                evals += inner.evaluations;
                inner.value
            },
            &u_breaks,
            rel,
            abs / (vertices.len() - 2) as f64,
        );
        total.value += q.value;
        total.error += q.error;
        total.converged &= all;
        total.evaluations += evals;
    }
    total
}
