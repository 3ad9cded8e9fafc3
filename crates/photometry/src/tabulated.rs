//! Tabulated rotationally symmetric distributions and the cosine look-up
//! table that evaluates them without `acos`.
//!
//! A table holds key intensities I_k at angles θ_k (uniform steps Δ that
//! divide 180°, or an explicit increasing list), linear in θ between keys.
//! Outside [θ_first, θ_last] the intensity is **zero** (a table that stops at
//! 90° describes a downlight that sends nothing upward).
//!
//! # The cosine look-up path
//! The point kernel has cos θ (a dot product) and sin θ (the length of the
//! perpendicular component) but not θ. Following the textbook, a table
//! indexed by cos θ finds the angle without `acos`: [`CosLut`] splits
//! [−1, 1] into [`LUT_BINS`] equal bins, each storing the first of the fine
//! nodes φ_j = j·π/[`LUT_NODES`] that can be nearest; a short forward scan
//! finds the nearest node j, and the small remainder δ = θ − φ_j follows from
//! sin δ = sin θ·cos φ_j − cos θ·sin φ_j by the series
//! asin x ≈ x + x³/6 + 3x⁵/40 (|δ| ≤ π/720, truncation below 1e-17 rad). The
//! interval of the key table then follows from θ. The test
//! `cosine_lut_matches_interpolation_in_theta` measures the deviation from
//! exact interpolation in θ and holds it to [`LUT_DEVIATION_BOUND`].

use std::f64::consts::PI;

use scanlux_geom::DVec3;

use crate::error::{PhotometryError, check_non_negative};

/// Number of fine angle nodes of the cosine look-up table over [0, π]
/// (a node every 0.5°, so the series remainder stays below π/720 rad).
pub const LUT_NODES: usize = 360;

/// Number of equal bins over cos θ ∈ [−1, 1]; at 512 a bin (width 1/256) is
/// narrower than the closest node spacing in cos θ (π/360 near 90°), so the
/// forward scan takes at most two steps.
pub const LUT_BINS: usize = 512;

/// Documented bound on |I_lut − I_θ| / I_peak, the deviation of the cosine
/// look-up path from exact linear interpolation in θ (the issue's "1e-6 of
/// the peak"). The measured deviation is far smaller (see the crate README).
pub const LUT_DEVIATION_BOUND: f64 = 1e-6;

/// Relative slack when checking that a step divides 180° (the step is
/// usually given as a decimal like 2.5 or 0.1 that is not exact in binary).
const STEP_DIVIDES_TOLERANCE: f64 = 1e-9;

/// A cosine-indexed look-up table mapping (cos θ, sin θ) to θ without
/// inverse trigonometric functions (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct CosLut {
    /// cos φ_j, sin φ_j for j = 0..=LUT_NODES.
    node_cos_sin: Vec<(f64, f64)>,
    /// cos((j + ½)·π/LUT_NODES) for j = 0..LUT_NODES: the cell boundaries,
    /// decreasing.
    boundary_cos: Vec<f64>,
    /// For each bin of cos θ, the first node that can be nearest.
    bin_start: Vec<u16>,
}

impl Default for CosLut {
    fn default() -> Self {
        Self::new()
    }
}

impl CosLut {
    /// Builds the table (a few kB; built once per distribution).
    pub fn new() -> Self {
        let step = PI / LUT_NODES as f64;
        let node_cos_sin = (0..=LUT_NODES)
            .map(|j| {
                let (s, c) = (j as f64 * step).sin_cos();
                (c, s)
            })
            .collect();
        let boundary_cos: Vec<f64> = (0..LUT_NODES)
            .map(|j| ((j as f64 + 0.5) * step).cos())
            .collect();
        let bin_start = (0..LUT_BINS)
            .map(|b| {
                let c_top = 1.0 - 2.0 * b as f64 / LUT_BINS as f64;
                boundary_cos.iter().take_while(|&&cb| cb > c_top).count() as u16
            })
            .collect();
        Self {
            node_cos_sin,
            boundary_cos,
            bin_start,
        }
    }

    /// θ in [0, π] from cos θ and sin θ ≥ 0 (a unit direction's axial and
    /// perpendicular components).
    #[inline]
    pub fn angle(&self, cos_theta: f64, sin_theta: f64) -> f64 {
        // Float-to-int casts saturate (NaN → 0), so any input indexes safely.
        let bin = (((1.0 - cos_theta) * (0.5 * LUT_BINS as f64)) as usize).min(LUT_BINS - 1);
        let mut j = self.bin_start[bin] as usize;
        while j < LUT_NODES && self.boundary_cos[j] > cos_theta {
            j += 1;
        }
        let (cj, sj) = self.node_cos_sin[j];
        let x = sin_theta * cj - cos_theta * sj;
        let x2 = x * x;
        let delta = x * (1.0 + x2 * (1.0 / 6.0 + x2 * (3.0 / 40.0)));
        (j as f64 * (PI / LUT_NODES as f64) + delta).clamp(0.0, PI)
    }
}

/// A rotationally symmetric distribution given by key values, linear in θ
/// between them and zero outside the table's angle range.
#[derive(Debug, Clone, PartialEq)]
pub struct Tabulated {
    /// Key angles in radians, strictly increasing, within [0, π].
    angles: Vec<f64>,
    /// Key intensities in cd.
    values: Vec<f64>,
    /// 1/Δ (rad⁻¹) for uniform tables starting at 0, else `None`.
    inv_step: Option<f64>,
    /// For each fine LUT node, the key interval containing it (non-uniform
    /// tables; empty for uniform ones).
    node_interval: Vec<u32>,
    lut: CosLut,
    peak: f64,
    flux: f64,
}

impl Tabulated {
    /// Key values every `step_deg` degrees from θ = 0 (the scene file's
    /// `{ step_deg, relative }` form). The step must divide 180°; fewer
    /// than 180/Δ + 1 values leave the rest of the sphere dark.
    pub fn uniform(step_deg: f64, values_cd: Vec<f64>) -> Result<Self, PhotometryError> {
        let step_deg = check_non_negative("table step (degrees)", step_deg)?;
        let count = 180.0 / step_deg;
        let steps = count.round();
        if step_deg == 0.0 || (count - steps).abs() > STEP_DIVIDES_TOLERANCE * steps {
            return Err(PhotometryError::StepDoesNotDivide180 { step_deg });
        }
        let max = steps as usize + 1;
        if values_cd.len() > max {
            return Err(PhotometryError::TableTooLong {
                step_deg,
                len: values_cd.len(),
                max,
            });
        }
        let angles = (0..values_cd.len())
            .map(|k| PI * k as f64 / steps)
            .collect();
        Self::build(angles, values_cd, Some(steps / PI))
    }

    /// Key values at explicit angles in degrees, strictly increasing within
    /// [0°, 180°] (an IES or LDT file's own grid). Zero outside the range.
    pub fn from_angles(angles_deg: Vec<f64>, values_cd: Vec<f64>) -> Result<Self, PhotometryError> {
        let angles = check_angles("intensity table angles", &angles_deg, 180.0)?;
        if values_cd.len() != angles.len() {
            return Err(PhotometryError::LengthMismatch {
                what: "intensity table".to_owned(),
                expected: angles.len(),
                found: values_cd.len(),
            });
        }
        Self::build(angles, values_cd, None)
    }

    fn build(
        angles: Vec<f64>,
        values: Vec<f64>,
        inv_step: Option<f64>,
    ) -> Result<Self, PhotometryError> {
        if values.len() < 2 {
            return Err(PhotometryError::TableTooShort {
                what: "intensity table".to_owned(),
                len: values.len(),
                min: 2,
            });
        }
        for (k, &v) in values.iter().enumerate() {
            check_non_negative(&format!("intensity table value {k} (cd)"), v)?;
        }
        let n = angles.len();
        let node_interval = if inv_step.is_some() {
            Vec::new()
        } else {
            (0..=LUT_NODES)
                .map(|j| {
                    let phi = j as f64 * PI / LUT_NODES as f64;
                    let k = angles.partition_point(|&a| a <= phi);
                    k.saturating_sub(1).min(n - 2) as u32
                })
                .collect()
        };
        let peak = values.iter().copied().fold(0.0, f64::max);
        let flux = 2.0
            * PI
            * (0..n - 1)
                .map(|k| {
                    let (j0, j1) = linear_piece_sin_moments(angles[k], angles[k + 1]);
                    values[k] * j0 + values[k + 1] * j1
                })
                .sum::<f64>();
        Ok(Self {
            angles,
            values,
            inv_step,
            node_interval,
            lut: CosLut::new(),
            peak,
            flux,
        })
    }

    /// Key angles in radians.
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// Key values in cd.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The largest key value, cd.
    pub fn peak(&self) -> f64 {
        self.peak
    }

    /// Flux in lm, exact for the piecewise-linear curve:
    /// Φ = 2π Σ_k ∫_{θ_k}^{θ_{k+1}} I(θ) sin θ dθ, each piece in closed form.
    pub fn flux(&self) -> f64 {
        self.flux
    }

    /// Exact linear interpolation in θ (radians); the definition the cosine
    /// look-up path is measured against. Zero outside the table's range.
    pub fn intensity_at_angle(&self, theta: f64) -> f64 {
        let last = self.angles.len() - 1;
        if !(theta >= self.angles[0] && theta <= self.angles[last]) {
            return 0.0;
        }
        let k = self.angles.partition_point(|&a| a <= theta).clamp(1, last) - 1;
        self.lerp(k, theta)
    }

    #[inline]
    fn lerp(&self, k: usize, theta: f64) -> f64 {
        let (a, b) = (self.angles[k], self.angles[k + 1]);
        let w = ((theta - a) / (b - a)).clamp(0.0, 1.0);
        self.values[k] + w * (self.values[k + 1] - self.values[k])
    }

    /// Intensity toward a unit local direction by the cosine look-up path.
    #[inline]
    pub fn intensity_dir(&self, local_dir: DVec3) -> f64 {
        let sin_theta = (local_dir.x * local_dir.x + local_dir.y * local_dir.y).sqrt();
        self.intensity_cos_sin(local_dir.z, sin_theta)
    }

    /// Intensity from cos θ and sin θ by the cosine look-up path (no
    /// inverse trigonometric function).
    #[inline]
    pub fn intensity_cos_sin(&self, cos_theta: f64, sin_theta: f64) -> f64 {
        let theta = self.lut.angle(cos_theta, sin_theta);
        let last = self.angles.len() - 1;
        if !(theta >= self.angles[0] && theta <= self.angles[last]) {
            return 0.0;
        }
        let k = match self.inv_step {
            Some(inv) => ((theta * inv) as usize).min(last - 1),
            None => {
                let j = ((theta * (LUT_NODES as f64 / PI)).round() as usize).min(LUT_NODES);
                let mut k = self.node_interval[j] as usize;
                while k + 1 < last && theta >= self.angles[k + 1] {
                    k += 1;
                }
                while k > 0 && theta < self.angles[k] {
                    k -= 1;
                }
                k
            }
        };
        self.lerp(k, theta)
    }
}

/// Validates an angle list in degrees (strictly increasing, within
/// [0, max_deg]) and converts it to radians.
pub(crate) fn check_angles(
    what: &str,
    angles_deg: &[f64],
    max_deg: f64,
) -> Result<Vec<f64>, PhotometryError> {
    for (i, &a) in angles_deg.iter().enumerate() {
        if !a.is_finite() {
            return Err(PhotometryError::NonFinite {
                what: format!("{what}, angle {i}"),
                value: a,
            });
        }
        if !(0.0..=max_deg).contains(&a) {
            return Err(PhotometryError::AngleOutOfRange {
                what: what.to_owned(),
                index: i,
                value: a,
                min: 0.0,
                max: max_deg,
            });
        }
        if i > 0 && a <= angles_deg[i - 1] {
            return Err(PhotometryError::AnglesNotIncreasing {
                what: what.to_owned(),
                index: i,
                previous: angles_deg[i - 1],
                value: a,
            });
        }
    }
    Ok(angles_deg.iter().map(|a| a.to_radians()).collect())
}

/// The two moments (J0, J1) of a linear piece on [a, b] (radians):
/// ∫_a^b I(θ) sin θ dθ = I(a)·J0 + I(b)·J1 for I linear in θ, i.e.
/// J1 = ∫ w sin θ dθ and J0 = ∫ (1 − w) sin θ dθ with w = (θ − a)/(b − a).
///
/// Written with the half-width x = (b − a)/2 and midpoint m so that nothing
/// cancels for narrow pieces: ∫ sin θ = 2 sin m sin x and
/// ∫ (θ − a) sin θ = 2 cos m (sin x − x cos x) + 2x sin m sin x.
pub(crate) fn linear_piece_sin_moments(a: f64, b: f64) -> (f64, f64) {
    let x = 0.5 * (b - a);
    let m = 0.5 * (a + b);
    let (sin_m, cos_m) = m.sin_cos();
    let (sin_x, cos_x) = x.sin_cos();
    let total = 2.0 * sin_m * sin_x;
    let moment = 2.0 * cos_m * sin_minus_x_cos(x, sin_x, cos_x) + 2.0 * x * sin_m * sin_x;
    let j1 = moment / (2.0 * x);
    (total - j1, j1)
}

/// sin x − x cos x without cancellation: its Taylor series below 0.1
/// (terms to x¹¹, truncation < 1e-22 relative), the direct form above.
fn sin_minus_x_cos(x: f64, sin_x: f64, cos_x: f64) -> f64 {
    if x < 0.1 {
        let x2 = x * x;
        x * x2
            * (1.0 / 3.0
                + x2 * (-1.0 / 30.0
                    + x2 * (1.0 / 840.0 + x2 * (-1.0 / 45360.0 + x2 * (1.0 / 3991680.0)))))
    } else {
        sin_x - x * cos_x
    }
}
