//! Lambertian linear (tube) sources: the closed form for every orientation.
//!
//! A segment A→B (length L, unit u) of uniform intensity I cd/m: an element
//! dl sends I·sin θ·dl toward a direction at angle θ from the axis. At a
//! receiver P with unit normal n, after clipping the segment to the
//! receiver's front half-space, with q₁, q₂ the clipped end points relative
//! to P, sᵢ = qᵢ·u, w the perpendicular from P to the line, h = |w|,
//! rᵢ = |qᵢ|, Ls = s₂ − s₁ and γ the angle the visible part subtends:
//!
//! ```text
//! E = I/(2h) · [ (n·ŵ)·D∥ + (n·u)·D⊥ ]
//! D∥ = γ + sin γ·cos S,   D⊥ = sin γ·sin S
//! sin γ = h·Ls/(r₁r₂),  cos S = (h² − s₁s₂)/(r₁r₂),  sin S = h(s₁ + s₂)/(r₁r₂)
//! γ = atan2(h·Ls, h² + s₁s₂)
//! ```
//!
//! Stable forms: when both end points lie on one side of the foot of the
//! perpendicular (s₁s₂ > 0, P near the line's extension) D∥ is written as
//! (γ − sin γ) + sin γ·(1 + cos S) with γ − sin γ by its series below 0.5 and
//! 1 + cos S = h²·[1 + (s₁² + s₂² + h²)/(r₁r₂ + s₁s₂)]/(r₁r₂), an identity with
//! no cancellation (it follows from r₁²r₂² − s₁²s₂² = h²(h² + s₁² + s₂²)).
//! D⊥ is always the product form. All lengths are divided by the largest of
//! |s₁|, |s₂|, h before squaring, so no intermediate overflows.

use scanlux_geom::DVec3;

use crate::error::{PhotometryError, check_finite_vec, check_non_negative};

/// The radius of the tube (m): a receiver closer than this to the source's
/// axis, with its foot of the perpendicular on the integrated part, is
/// evaluated on the tube's surface instead — moved radially out to this
/// distance, on the side its normal faces (the line model's E grows like
/// 1/h). Small enough that receivers 1e-6 m from the line get the exact
/// line-model value.
pub const TUBE_RADIUS: f64 = 1e-9;

/// Below this γ the series of γ − sin γ (terms to γ¹⁷, truncation < 1e-21
/// relative) replaces the direct difference, which would lose
/// about log₁₀(6/γ²) digits.
const GAMMA_SERIES_BELOW: f64 = 0.5;

/// A uniform Lambertian segment source.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSource {
    a: DVec3,
    b: DVec3,
    /// B − A.
    d: DVec3,
    /// Unit direction A→B.
    u: DVec3,
    length: f64,
    inv_length: f64,
    intensity: f64,
}

impl LinearSource {
    /// The segment from `a` to `b` (m, distinct) with intensity
    /// `intensity_cd_per_m` (cd per metre, perpendicular to the axis).
    pub fn new(a: DVec3, b: DVec3, intensity_cd_per_m: f64) -> Result<Self, PhotometryError> {
        let a = check_finite_vec("linear source end A", a)?;
        let b = check_finite_vec("linear source end B", b)?;
        let intensity = check_non_negative("linear source intensity (cd/m)", intensity_cd_per_m)?;
        let d = b - a;
        let length = d.length();
        if !(length > 0.0 && length.is_finite()) {
            return Err(PhotometryError::ZeroLength {
                x: a.x,
                y: a.y,
                z: a.z,
            });
        }
        Ok(Self {
            a,
            b,
            d,
            u: d / length,
            length,
            inv_length: 1.0 / length,
            intensity,
        })
    }

    /// End A (m).
    pub fn a(&self) -> DVec3 {
        self.a
    }

    /// End B (m).
    pub fn b(&self) -> DVec3 {
        self.b
    }

    /// Length (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Intensity per metre, cd/m.
    pub fn intensity(&self) -> f64 {
        self.intensity
    }

    /// Flux in lm: π²·I·L.
    pub fn flux(&self) -> f64 {
        std::f64::consts::PI.powi(2) * self.intensity * self.length
    }

    /// Illuminance in lux at `p` (unit normal `n`) from the whole segment,
    /// the part behind the receiver plane excluded. Unoccluded.
    #[inline]
    pub fn illuminance(&self, p: DVec3, n: DVec3) -> f64 {
        self.illuminance_interval(p, n, 0.0, 1.0)
    }

    /// Illuminance in lux from the part A + t(B − A), t ∈ [t0, t1] (clamped
    /// to [0, 1]; empty when t1 ≤ t0), in front of the receiver plane.
    /// Additive: the sum over a partition of [0, 1] is the whole.
    pub fn illuminance_interval(&self, p: DVec3, n: DVec3, t0: f64, t1: f64) -> f64 {
        // f64::max/min drop a NaN operand, so t0, t1 are numbers here.
        let (t0, t1) = (t0.max(0.0), t1.min(1.0));
        if t1 <= t0 {
            return 0.0;
        }
        let qa = self.a - p;
        // The tube: a receiver closer than TUBE_RADIUS to the axis, with its
        // foot of the perpendicular on [t0, t1], is moved out radially to
        // the tube's surface, on the side its normal faces.
        let t_foot = -qa.dot(self.u) * self.inv_length;
        if t_foot >= t0 && t_foot <= t1 {
            let to_foot = qa + self.d * t_foot;
            if to_foot.length_squared() < TUBE_RADIUS * TUBE_RADIUS {
                let h = to_foot.length();
                let w_hat = if h > 0.0 {
                    to_foot / h
                } else {
                    (n - self.u * n.dot(self.u))
                        .try_normalize()
                        .unwrap_or_else(|| self.u.any_orthonormal_vector())
                };
                let on_surface = p + to_foot - w_hat * TUBE_RADIUS;
                return self.unclamped(self.a - on_surface, n, t0, t1);
            }
        }
        self.unclamped(qa, n, t0, t1)
    }

    /// The kernel for qa = A − P, with no tube clamp (P is not on the
    /// visible part of the axis, or has been moved off it).
    #[inline]
    fn unclamped(&self, qa: DVec3, n: DVec3, t0: f64, t1: f64) -> f64 {
        // n·(Q(t) − P) is linear in t: the front part is one interval.
        let fa = n.dot(qa);
        let fd = n.dot(self.d);
        let f0 = fa + t0 * fd;
        let f1 = fa + t1 * fd;
        if !(f0 > 0.0 || f1 > 0.0) {
            // Invisible from both ends (or NaN input): nothing to integrate.
            return 0.0;
        }
        let q1 = qa + self.d * t0;
        let q2 = qa + self.d * t1;
        let whole = (t1 - t0) * self.length;
        // The visible length and the end points' axial coordinates sᵢ = qᵢ·u,
        // measured from the end that stays, so that a sliver cut off near
        // an end keeps its relative accuracy.
        let (s1, ls) = if f0 < 0.0 {
            let ls = whole * (f1 / (f1 - f0));
            (q2.dot(self.u) - ls, ls)
        } else if f1 < 0.0 {
            (q1.dot(self.u), whole * (f0 / (f0 - f1)))
        } else {
            (q1.dot(self.u), whole)
        };
        if ls.is_nan() || s1.is_nan() || ls <= 0.0 {
            return 0.0;
        }
        // The distance to the line from the nearer end point: c = q × u has
        // |c| = h, and w = u × c = q − (q·u)u.
        let q = if q1.length_squared() <= q2.length_squared() {
            q1
        } else {
            q2
        };
        let c = q.cross(self.u);
        let h = c.length();
        if h == 0.0 {
            // On the axis beyond the visible part: sin θ = 0 along it.
            return 0.0;
        }
        let n_w = n.dot(self.u.cross(c)) / h;
        let n_u = n.dot(self.u);
        (self.intensity * segment_factor(h, s1, ls, n_w, n_u)).max(0.0)
    }
}

/// (1/(2h))·[(n·ŵ)·D∥ + (n·u)·D⊥] for the visible part s ∈ [s1, s1 + ls] at
/// distance h > 0 from the line (m⁻¹); see the module docs for the forms.
#[inline]
fn segment_factor(h: f64, s1: f64, ls: f64, n_w: f64, n_u: f64) -> f64 {
    // The visible length comes in separately: s₂ − s₁ would lose it for a
    // short piece far from the foot of the perpendicular.
    let s2 = s1 + ls;
    // Scale lengths to at most 1 so no square overflows; the factor scales
    // as 1/length.
    let k = h.max(s1.abs()).max(s2.abs());
    let inv_k = 1.0 / k;
    let (h, s1, s2, ls) = (h * inv_k, s1 * inv_k, s2 * inv_k, ls * inv_k);
    if h == 0.0 {
        // h/k underflowed: P is on the axis as far as f64 can tell.
        return 0.0;
    }
    let h2 = h * h;
    let s12 = s1 * s2;
    let r1r2 = ((h2 + s1 * s1) * (h2 + s2 * s2)).sqrt();
    let inv_r1r2 = 1.0 / r1r2;
    let gamma = (h * ls).atan2(h2 + s12);
    // sin γ / h and sin S / h, kept as ratios so that h cancels exactly.
    let sin_g_over_h = ls * inv_r1r2;
    let sin_s_over_h = (s1 + s2) * inv_r1r2;
    // D∥ / h and D⊥ / h.
    let d_par_over_h = if s12 > 0.0 {
        let one_plus_cos_s = h2 * (1.0 + (s1 * s1 + s2 * s2 + h2) / (r1r2 + s12)) * inv_r1r2;
        gamma_minus_sin(gamma) / h + sin_g_over_h * one_plus_cos_s
    } else {
        let cos_s = (h2 - s12) * inv_r1r2;
        gamma / h + sin_g_over_h * cos_s
    };
    let d_perp_over_h = sin_g_over_h * sin_s_over_h * h;
    0.5 * (n_w * d_par_over_h + n_u * d_perp_over_h) * inv_k
}

/// γ − sin γ for γ ∈ [0, π], without cancellation for small γ.
#[inline]
fn gamma_minus_sin(g: f64) -> f64 {
    if g < GAMMA_SERIES_BELOW {
        // Σ (−1)^k γ^(2k+3)/(2k+3)!, k = 0..=7, in x = γ², by Estrin's
        // scheme (four dependent steps instead of Horner's eight).
        const C: [f64; 8] = [
            1.0 / 6.0,
            -1.0 / 120.0,
            1.0 / 5040.0,
            -1.0 / 362880.0,
            1.0 / 39916800.0,
            -1.0 / 6227020800.0,
            1.0 / 1307674368000.0,
            -1.0 / 355687428096000.0,
        ];
        let x = g * g;
        let x2 = x * x;
        let x4 = x2 * x2;
        let low = (C[0] + C[1] * x) + x2 * (C[2] + C[3] * x);
        let high = (C[4] + C[5] * x) + x2 * (C[6] + C[7] * x);
        g * x * (low + x4 * high)
    } else {
        g - g.sin()
    }
}
