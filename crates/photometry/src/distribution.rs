//! Luminous intensity distributions I(direction) in candela.
//!
//! All distributions are given in the source's local frame: `+z` is the axis
//! (θ = 0), `+x` the C0 direction, `+y` = `z × x` the C90 direction. The
//! rotationally symmetric ones depend on θ only.

use scanlux_geom::DVec3;
use std::f64::consts::PI;

use crate::cgamma::CGammaTable;
use crate::error::{PhotometryError, check_non_negative};
use crate::tabulated::Tabulated;

/// A luminous intensity distribution (cd) about a source's local frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// The same intensity in every direction.
    Isotropic(Isotropic),
    /// The textbook curve I₀(1 + cos θ)/2.
    Nishita(Nishita),
    /// I₀ cosⁿθ on the front hemisphere, 0 behind.
    CosinePower(CosinePower),
    /// Key values in θ, linear in θ between them.
    Tabulated(Tabulated),
    /// The glTF `KHR_lights_punctual` spot falloff.
    Spot(Spot),
    /// A non-symmetric C–γ table, bilinear in (C, γ).
    CGamma(CGammaTable),
}

impl Distribution {
    /// Luminous intensity in cd toward `local_dir`, a unit vector in the
    /// source's local frame (`+z` = axis, `+x` = C0).
    ///
    /// Never NaN for finite input; a non-unit `local_dir` gives a finite but
    /// meaningless value.
    #[inline]
    pub fn intensity(&self, local_dir: DVec3) -> f64 {
        match self {
            Self::Isotropic(d) => d.intensity,
            Self::Nishita(d) => d.intensity_cos(local_dir.z),
            Self::CosinePower(d) => d.intensity_cos(local_dir.z),
            Self::Tabulated(d) => d.intensity_dir(local_dir),
            Self::Spot(d) => d.intensity_cos(local_dir.z),
            Self::CGamma(d) => d.intensity_dir(local_dir),
        }
    }

    /// Total luminous flux in lm, Φ = ∫ I dω over the sphere, in closed form.
    pub fn flux(&self) -> f64 {
        match self {
            Self::Isotropic(d) => d.flux(),
            Self::Nishita(d) => d.flux(),
            Self::CosinePower(d) => d.flux(),
            Self::Tabulated(d) => d.flux(),
            Self::Spot(d) => d.flux(),
            Self::CGamma(d) => d.flux(),
        }
    }

    /// Largest intensity of the distribution in cd (the local scale used
    /// by tolerances, and an upper bound for culling).
    pub fn peak(&self) -> f64 {
        match self {
            Self::Isotropic(d) => d.intensity,
            Self::Nishita(d) => d.i0,
            Self::CosinePower(d) => d.i0,
            Self::Tabulated(d) => d.peak(),
            Self::Spot(d) => d.i0,
            Self::CGamma(d) => d.peak(),
        }
    }

    /// The corners of I(θ), in increasing θ strictly inside (0, π): the
    /// cones θ = const across which the intensity is not smooth, a spot's
    /// inner and outer cone and a table's key angles (linear in θ between
    /// keys, zero beyond its last). Adaptive refinement tests where these
    /// cones cross a surface, unless a corner's [`Corner::bend_cd`] is too
    /// small to matter there.
    ///
    /// Empty for the smooth analytic curves (isotropic, Nishita), for
    /// cosⁿ (whose cut-off at θ = π/2 is left to sample tests) and for C–γ
    /// tables, which vary about the axis too and are left to sampling.
    pub fn corners(&self) -> Vec<Corner> {
        let inside = |c: &Corner| c.theta > 0.0 && c.theta < PI;
        match self {
            Self::Spot(s) => [s.inner(), s.outer()]
                .into_iter()
                .map(|theta| Corner {
                    theta,
                    bend_cd: f64::INFINITY,
                })
                .filter(inside)
                .collect(),
            Self::Tabulated(t) => {
                let (a, v) = (t.angles(), t.values());
                (0..a.len())
                    .map(|k| Corner {
                        theta: a[k],
                        bend_cd: if k == 0 || k + 1 == a.len() {
                            f64::INFINITY
                        } else {
                            let (h0, h1) = (a[k] - a[k - 1], a[k + 1] - a[k]);
                            (v[k] - (v[k - 1] * h1 + v[k + 1] * h0) / (h0 + h1)).abs()
                        },
                    })
                    .filter(inside)
                    .collect()
            }
            Self::Isotropic(_) | Self::Nishita(_) | Self::CosinePower(_) | Self::CGamma(_) => {
                Vec::new()
            }
        }
    }

    /// The angle θ from the axis (radians) beyond which the intensity is
    /// zero in every direction, or `None` when no such angle below π exists
    /// (isotropic; Nishita, which reaches 0 only at θ = π). cosⁿ: π/2; a
    /// spot: its outer cone; a table (θ or C–γ): the key angle after the
    /// last non-zero value (0 when every value is zero).
    pub fn cutoff_angle(&self) -> Option<f64> {
        let cutoff = match self {
            Self::Isotropic(_) | Self::Nishita(_) => return None,
            Self::CosinePower(_) => std::f64::consts::FRAC_PI_2,
            Self::Spot(s) => s.outer(),
            Self::Tabulated(t) => zero_beyond(t.angles(), |k| t.values()[k] > 0.0),
            Self::CGamma(c) => {
                let planes = c.c_angles().len();
                zero_beyond(c.gamma_angles(), |k| {
                    (0..planes).any(|i| c.value(i, k) > 0.0)
                })
            }
        };
        (cutoff < PI).then_some(cutoff)
    }
}

/// A corner of a rotationally symmetric intensity curve
/// ([`Distribution::corners`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// Angle from the axis, radians.
    pub theta: f64,
    /// How far the intensity at `theta` lies off the straight line (in θ)
    /// through the neighbouring keys, cd: the most the corner alone moves
    /// the curve from a smooth one through its neighbours. Infinite for a
    /// spot's cone edges and for a table's first and last keys (a step to
    /// zero, or no neighbour to compare with).
    pub bend_cd: f64,
}

/// For key angles `angles` (radians, increasing) with linear interpolation
/// and zero outside the table, the angle beyond which the intensity is 0.
fn zero_beyond(angles: &[f64], lit: impl Fn(usize) -> bool) -> f64 {
    match (0..angles.len()).rev().find(|&k| lit(k)) {
        None => 0.0,
        Some(k) if k + 1 < angles.len() => angles[k + 1],
        Some(k) => angles[k],
    }
}

/// I(θ) = I for every direction. Flux 4π·I.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Isotropic {
    intensity: f64,
}

impl Isotropic {
    /// An isotropic distribution of `intensity_cd` candela.
    pub fn new(intensity_cd: f64) -> Result<Self, PhotometryError> {
        Ok(Self {
            intensity: check_non_negative("isotropic intensity (cd)", intensity_cd)?,
        })
    }

    /// Luminous intensity in cd.
    pub fn intensity(&self) -> f64 {
        self.intensity
    }

    /// Flux in lm: 4π·I.
    pub fn flux(&self) -> f64 {
        4.0 * PI * self.intensity
    }
}

/// The textbook curve I(θ) = I₀(1 + cos θ)/2 (Nishita et al.; the
/// excerpt's Eq. 7.6): I₀ on the axis, I₀/2 at 90°, 0 straight back.
/// Flux 2π·I₀.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nishita {
    i0: f64,
}

impl Nishita {
    /// The curve with on-axis intensity `i0_cd` candela.
    pub fn new(i0_cd: f64) -> Result<Self, PhotometryError> {
        Ok(Self {
            i0: check_non_negative("Nishita on-axis intensity (cd)", i0_cd)?,
        })
    }

    /// On-axis intensity in cd.
    pub fn i0(&self) -> f64 {
        self.i0
    }

    /// Intensity in cd at `cos_theta` = cos θ.
    #[inline]
    pub fn intensity_cos(&self, cos_theta: f64) -> f64 {
        // Clamped so a slightly non-unit direction can never go negative.
        0.5 * self.i0 * (1.0 + cos_theta).max(0.0)
    }

    /// Flux in lm: 2π∫₀^π I₀(1 + cos θ)/2 · sin θ dθ = 2π·I₀.
    pub fn flux(&self) -> f64 {
        2.0 * PI * self.i0
    }
}

/// I(θ) = I₀·cosⁿθ for θ < 90°, 0 behind. Flux 2π·I₀/(n + 1).
///
/// n = 1 is a Lambertian emitter (I₀ cos θ, as in CIE 171 case 5.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CosinePower {
    i0: f64,
    n: f64,
}

impl CosinePower {
    /// The lobe I₀·cosⁿθ with `i0_cd` candela on the axis and exponent
    /// `n` ≥ 0 (n = 0 gives I₀ over the front hemisphere).
    pub fn new(i0_cd: f64, n: f64) -> Result<Self, PhotometryError> {
        Ok(Self {
            i0: check_non_negative("cosine-power on-axis intensity (cd)", i0_cd)?,
            n: check_non_negative("cosine-power exponent", n)?,
        })
    }

    /// On-axis intensity in cd.
    pub fn i0(&self) -> f64 {
        self.i0
    }

    /// The exponent n.
    pub fn exponent(&self) -> f64 {
        self.n
    }

    /// Intensity in cd at `cos_theta` = cos θ.
    #[inline]
    pub fn intensity_cos(&self, cos_theta: f64) -> f64 {
        if cos_theta > 0.0 {
            self.i0 * cos_theta.min(1.0).powf(self.n)
        } else {
            0.0
        }
    }

    /// Flux in lm: 2π∫₀^{π/2} I₀ cosⁿθ sin θ dθ = 2π·I₀/(n + 1).
    pub fn flux(&self) -> f64 {
        2.0 * PI * self.i0 / (self.n + 1.0)
    }
}

/// The glTF `KHR_lights_punctual` spot: with the reference code's guard
/// g = max(0.001, cos θᵢ − cos θₒ),
/// I(θ) = I₀·clamp((cos θ − cos θₒ)/g, 0, 1)².
///
/// Flux (closed form, exact also when the guard is active):
/// Φ = 2π·I₀·∫_{cos θₒ}^{1} min(1, (c − cos θₒ)/g)² dc, which is
/// 2π·I₀·[(1 − cos θᵢ) + (cos θᵢ − cos θₒ)/3] while the guard is inactive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spot {
    i0: f64,
    inner: f64,
    outer: f64,
    cos_outer: f64,
    /// 1/g of the glTF falloff.
    scale: f64,
}

/// The glTF reference implementation's lower bound on cos θᵢ − cos θₒ
/// (KHR_lights_punctual README), which keeps the falloff's slope finite.
pub const SPOT_MIN_COS_GAP: f64 = 0.001;

impl Spot {
    /// A spot of `i0_cd` candela inside the inner cone, falling to zero at
    /// the outer cone; angles from the axis in radians,
    /// 0 ≤ `inner_rad` ≤ `outer_rad` ≤ π/2 (glTF's range).
    pub fn new(i0_cd: f64, inner_rad: f64, outer_rad: f64) -> Result<Self, PhotometryError> {
        let i0 = check_non_negative("spot intensity (cd)", i0_cd)?;
        let ordered = inner_rad.is_finite()
            && outer_rad.is_finite()
            && 0.0 <= inner_rad
            && inner_rad <= outer_rad
            && outer_rad <= PI / 2.0;
        if !ordered {
            return Err(PhotometryError::ConeAngles {
                inner_rad,
                outer_rad,
            });
        }
        let cos_outer = outer_rad.cos();
        // cos θᵢ − cos θₒ = 2 sin((θₒ−θᵢ)/2) sin((θₒ+θᵢ)/2): no cancellation
        // for narrow cones.
        let gap =
            (2.0 * (0.5 * (outer_rad - inner_rad)).sin() * (0.5 * (outer_rad + inner_rad)).sin())
                .max(SPOT_MIN_COS_GAP);
        Ok(Self {
            i0,
            inner: inner_rad,
            outer: outer_rad,
            cos_outer,
            scale: 1.0 / gap,
        })
    }

    /// Intensity inside the inner cone, cd.
    pub fn i0(&self) -> f64 {
        self.i0
    }

    /// Inner cone angle, radians.
    pub fn inner(&self) -> f64 {
        self.inner
    }

    /// Outer cone angle, radians.
    pub fn outer(&self) -> f64 {
        self.outer
    }

    /// Intensity in cd at `cos_theta` = cos θ.
    #[inline]
    pub fn intensity_cos(&self, cos_theta: f64) -> f64 {
        let a = ((cos_theta - self.cos_outer) * self.scale).clamp(0.0, 1.0);
        self.i0 * a * a
    }

    /// Flux in lm, closed form (see the type's docs).
    pub fn flux(&self) -> f64 {
        let g = 1.0 / self.scale;
        // The lit range of cos θ, 1 − cos θₒ = 2 sin²(θₒ/2) without cancellation.
        let x1 = 2.0 * (0.5 * self.outer).sin().powi(2);
        let lit = if x1 <= g {
            // The ramp never reaches 1: ∫₀^{x1} (x/g)² dx.
            x1 * x1 * x1 / (3.0 * g * g)
        } else {
            g / 3.0 + (x1 - g)
        };
        2.0 * PI * self.i0 * lit
    }
}
