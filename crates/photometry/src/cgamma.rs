//! Non-symmetric C–γ intensity tables (IES LM-63 type C, EULUMDAT), bilinear
//! in (C, γ).
//!
//! γ is the angle from the source's axis (`+z` local), C the azimuth about
//! it, measured from `+x` (C0) toward `+y` (C90), right-handed about `+z`.
//! The loader of a photometric file unfolds the file's symmetry into C
//! planes covering the full circle; here the table is periodic in C (the
//! interval from the last plane back to the first, plus 360°, is
//! interpolated too). Outside [γ_first, γ_last] the intensity is zero.

use std::f64::consts::{PI, TAU};

use scanlux_geom::DVec3;

use crate::error::{PhotometryError, check_non_negative};
use crate::tabulated::{check_angles, linear_piece_sin_moments};

/// A C–γ table of luminous intensities in cd.
#[derive(Debug, Clone, PartialEq)]
pub struct CGammaTable {
    /// C angles in radians, strictly increasing within [0, 2π].
    c: Vec<f64>,
    /// γ angles in radians, strictly increasing within [0, π].
    gamma: Vec<f64>,
    /// Intensities, row-major: `values[i * gamma.len() + k]` at (C_i, γ_k).
    values: Vec<f64>,
    peak: f64,
    flux: f64,
}

impl CGammaTable {
    /// A table from C angles (degrees, strictly increasing in [0°, 360°]),
    /// γ angles (degrees, strictly increasing in [0°, 180°], at least two)
    /// and `candela[c][g]`, one row of `gamma_deg.len()` values per C plane.
    /// One C plane gives a rotationally symmetric distribution.
    pub fn new(
        c_deg: Vec<f64>,
        gamma_deg: Vec<f64>,
        candela: Vec<Vec<f64>>,
    ) -> Result<Self, PhotometryError> {
        if c_deg.is_empty() {
            return Err(PhotometryError::TableTooShort {
                what: "C–γ table C planes".to_owned(),
                len: 0,
                min: 1,
            });
        }
        if gamma_deg.len() < 2 {
            return Err(PhotometryError::TableTooShort {
                what: "C–γ table γ angles".to_owned(),
                len: gamma_deg.len(),
                min: 2,
            });
        }
        let c = check_angles("C–γ table C angles", &c_deg, 360.0)?;
        let gamma = check_angles("C–γ table γ angles", &gamma_deg, 180.0)?;
        if candela.len() != c.len() {
            return Err(PhotometryError::LengthMismatch {
                what: "C–γ table (rows = C planes)".to_owned(),
                expected: c.len(),
                found: candela.len(),
            });
        }
        let mut values = Vec::with_capacity(c.len() * gamma.len());
        for (i, row) in candela.iter().enumerate() {
            if row.len() != gamma.len() {
                return Err(PhotometryError::LengthMismatch {
                    what: format!("C–γ table plane {i} (C = {}°)", c_deg[i]),
                    expected: gamma.len(),
                    found: row.len(),
                });
            }
            for (k, &v) in row.iter().enumerate() {
                check_non_negative(
                    &format!(
                        "C–γ table value at C = {}°, γ = {}° (cd)",
                        c_deg[i], gamma_deg[k]
                    ),
                    v,
                )?;
                values.push(v);
            }
        }
        let peak = values.iter().copied().fold(0.0, f64::max);
        let mut table = Self {
            c,
            gamma,
            values,
            peak,
            flux: 0.0,
        };
        table.flux = table.closed_form_flux();
        Ok(table)
    }

    /// C angles in radians.
    pub fn c_angles(&self) -> &[f64] {
        &self.c
    }

    /// γ angles in radians.
    pub fn gamma_angles(&self) -> &[f64] {
        &self.gamma
    }

    /// Intensity in cd at C plane `i`, γ index `k`.
    pub fn value(&self, i: usize, k: usize) -> f64 {
        self.values[i * self.gamma.len() + k]
    }

    /// The largest value, cd.
    pub fn peak(&self) -> f64 {
        self.peak
    }

    /// Flux in lm, exact for the bilinear surface: in C the linear weights
    /// integrate to ΔC/2 per end; in γ each piece has the closed-form
    /// moments of a linear function times sin γ.
    pub fn flux(&self) -> f64 {
        self.flux
    }

    fn closed_form_flux(&self) -> f64 {
        let ng = self.gamma.len();
        let moments: Vec<(f64, f64)> = (0..ng - 1)
            .map(|k| linear_piece_sin_moments(self.gamma[k], self.gamma[k + 1]))
            .collect();
        // ∫ I_i(γ) sin γ dγ for each plane i.
        let plane: Vec<f64> = (0..self.c.len())
            .map(|i| {
                moments
                    .iter()
                    .enumerate()
                    .map(|(k, &(j0, j1))| self.value(i, k) * j0 + self.value(i, k + 1) * j1)
                    .sum()
            })
            .collect();
        let nc = self.c.len();
        (0..nc)
            .map(|i| {
                let j = (i + 1) % nc;
                let width = if j == 0 {
                    self.c[0] + TAU - self.c[nc - 1]
                } else {
                    self.c[j] - self.c[i]
                };
                0.5 * width * (plane[i] + plane[j])
            })
            .sum()
    }

    /// Intensity in cd at (C, γ) in radians, bilinear; C any real (taken
    /// modulo 2π), γ outside the table's range gives 0.
    pub fn intensity_at(&self, c_angle: f64, gamma: f64) -> f64 {
        let ng = self.gamma.len();
        if !(gamma >= self.gamma[0] && gamma <= self.gamma[ng - 1]) {
            return 0.0;
        }
        let k = self.gamma.partition_point(|&g| g <= gamma).clamp(1, ng - 1) - 1;
        let wg = ((gamma - self.gamma[k]) / (self.gamma[k + 1] - self.gamma[k])).clamp(0.0, 1.0);
        let nc = self.c.len();
        let mut c = c_angle.rem_euclid(TAU);
        if !c.is_finite() {
            c = 0.0;
        }
        // The plane at or below c, periodically: before the first plane
        // means the wrap interval from the last one.
        let p = self.c.partition_point(|&x| x <= c);
        let (i, j, wc) = if p == 0 || p == nc {
            let (i, j) = (nc - 1, 0);
            let start = self.c[i];
            let end = self.c[0] + TAU;
            let cc = if p == 0 { c + TAU } else { c };
            let width = end - start;
            let w = if width > 0.0 {
                (cc - start) / width
            } else {
                0.0
            };
            (i, j, w.clamp(0.0, 1.0))
        } else {
            let (i, j) = (p - 1, p);
            (
                i,
                j,
                ((c - self.c[i]) / (self.c[j] - self.c[i])).clamp(0.0, 1.0),
            )
        };
        let at = |i: usize| self.value(i, k) + wg * (self.value(i, k + 1) - self.value(i, k));
        let (a, b) = (at(i), at(j));
        a + wc * (b - a)
    }

    /// Intensity toward a unit local direction (`+z` axis, `+x` C0).
    #[inline]
    pub fn intensity_dir(&self, local_dir: DVec3) -> f64 {
        let s = (local_dir.x * local_dir.x + local_dir.y * local_dir.y).sqrt();
        let gamma = s.atan2(local_dir.z);
        let c = local_dir.y.atan2(local_dir.x);
        self.intensity_at(if c < 0.0 { c + TAU } else { c }, gamma.clamp(0.0, PI))
    }
}
