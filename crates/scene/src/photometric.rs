//! The parsed form of a photometric file (IES LM-63 or EULUMDAT): a plain
//! C–γ grid of absolute candela, with its symmetry already unfolded.
//!
//! Conventions of the grid (the files' own, CIE C-plane system):
//! - γ is the polar angle from the luminaire's photometric axis (nadir for a
//!   downlight), degrees, increasing; intensity is zero outside the listed
//!   range.
//! - C is the azimuth about that axis, degrees in [0, 360), **counter-clockwise
//!   seen from above a downward-pointing luminaire** (IES type C, EULUMDAT),
//!   C = 0 along the luminaire's length (the scene's `up`, the "C0 direction").
//!   Seen along the axis (from the luminaire toward the lit floor) that turn is
//!   clockwise; the light loader converts to photometry's frame accordingly.
//! - A rotationally symmetric file has one plane, `c_deg == [0.0]`.
//! - Type B files (IES) are relabelled so that the polar axis is the
//!   luminaire's lateral axis: C = V (vertical angle) and γ = 90° − H; see
//!   [`PhotometricType::B`].

use std::path::Path;

use serde::Serialize;

/// The file format a grid came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum PhotometricFormat {
    /// IES LM-63.
    Ies,
    /// EULUMDAT.
    Eulumdat,
}

impl PhotometricFormat {
    /// The format a file name says: `.ies` or `.ldt` (any case), else None.
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "ies" => Some(Self::Ies),
            "ldt" => Some(Self::Eulumdat),
            _ => None,
        }
    }
}

/// How the grid's polar axis relates to the luminaire.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum PhotometricType {
    /// Type C: polar axis = the luminaire's axis (the scene's `axis`), C0 =
    /// the scene's `up`.
    C,
    /// Type B (floodlights): polar axis = the luminaire's lateral axis
    /// `axis × up`; C0 = the aiming direction `axis`; C = V grows toward `up`,
    /// γ = 90° − H with H growing toward the lateral axis.
    B,
}

/// An IES TILT=INCLUDE table: intensity multipliers against lamp tilt.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TiltTable {
    /// Lamp-to-luminaire geometry code (1, 2 or 3).
    pub geometry: u32,
    /// Tilt angles, degrees, increasing.
    pub angles_deg: Vec<f64>,
    /// Multiplying factors, one per angle.
    pub factors: Vec<f64>,
}

impl TiltTable {
    /// The factor at `tilt_deg`, linear between entries and held constant
    /// beyond the ends.
    pub fn factor(&self, tilt_deg: f64) -> f64 {
        let a = &self.angles_deg;
        let f = &self.factors;
        if tilt_deg <= a[0] {
            return f[0];
        }
        for k in 1..a.len() {
            if tilt_deg <= a[k] {
                let t = (tilt_deg - a[k - 1]) / (a[k] - a[k - 1]);
                return f[k - 1] + t * (f[k] - f[k - 1]);
            }
        }
        f[f.len() - 1]
    }
}

/// A parsed photometric file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhotometricFile {
    /// The format.
    pub format: PhotometricFormat,
    /// The version tag (IES first line, e.g. `IESNA:LM-63-2002`, or `LM-63-1986`
    /// when untagged; EULUMDAT: `EULUMDAT`).
    pub version: String,
    /// The frame of the grid.
    pub photometric_type: PhotometricType,
    /// C angles, degrees, increasing in [0, 360); `[0.0]` when symmetric.
    pub c_deg: Vec<f64>,
    /// γ angles, degrees, increasing.
    pub gamma_deg: Vec<f64>,
    /// Absolute candela, `candela[c][g]`, all file multipliers applied.
    pub candela: Vec<Vec<f64>>,
    /// Lamp lumens from the header (IES: lamps × lumens per lamp; EULUMDAT:
    /// the sum of the lamp sets' flux), or None for IES absolute photometry.
    pub header_lumens: Option<f64>,
    /// The luminaire flux the header implies, when it does: EULUMDAT's
    /// header lumens × light output ratio. None for IES (no LOR field).
    pub header_luminaire_lumens: Option<f64>,
    /// The TILT=INCLUDE table, if any.
    pub tilt: Option<TiltTable>,
    /// Notes about fields read but not used (become load warnings).
    pub notes: Vec<String>,
}

impl PhotometricFile {
    /// Whether the distribution is rotationally symmetric (one plane).
    pub fn is_symmetric(&self) -> bool {
        self.c_deg.len() == 1
    }
}

/// Angle equality for deduplicating unfolded planes: 1e-9° is far below any
/// file's printed precision (files print at most 0.01°).
const ANGLE_TOLERANCE_DEG: f64 = 1e-9;

/// Unfolds stored planes by mirror maps into a full [0, 360) set, sorted by
/// C, dropping duplicates (the mirror's fixed planes and a 360° plane that
/// repeats 0°). `maps` are applied to every stored plane.
pub(crate) fn unfold(
    planes: Vec<(f64, Vec<f64>)>,
    maps: &[fn(f64) -> f64],
) -> (Vec<f64>, Vec<Vec<f64>>) {
    let mut all: Vec<(f64, Vec<f64>)> = Vec::with_capacity(planes.len() * (maps.len() + 1));
    let wrap = |c: f64| {
        let w = c.rem_euclid(360.0);
        if (360.0 - w) < ANGLE_TOLERANCE_DEG {
            0.0
        } else {
            w
        }
    };
    for (c, row) in &planes {
        all.push((wrap(*c), row.clone()));
    }
    for map in maps {
        for (c, row) in &planes {
            all.push((wrap(map(*c)), row.clone()));
        }
    }
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    all.dedup_by(|b, a| (a.0 - b.0).abs() < ANGLE_TOLERANCE_DEG);
    all.into_iter().unzip()
}

/// A table whose C planes are all identical is rotationally symmetric:
/// collapse it to the single plane C = 0 (a `Tabulated` distribution is
/// exact for it and cheaper to evaluate). Planes must agree exactly.
pub(crate) fn collapse_identical_planes(
    c: Vec<f64>,
    rows: Vec<Vec<f64>>,
) -> (Vec<f64>, Vec<Vec<f64>>) {
    if rows.len() > 1 && rows.iter().all(|r| *r == rows[0]) {
        (vec![0.0], vec![rows.into_iter().next().unwrap_or_default()])
    } else {
        (c, rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadrant_unfolds_to_full_circle() {
        let planes = vec![(0.0, vec![1.0]), (45.0, vec![2.0]), (90.0, vec![3.0])];
        let (c, rows) = unfold(planes, &[|c| 180.0 - c, |c| 180.0 + c, |c| 360.0 - c]);
        assert_eq!(c, vec![0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0]);
        let v: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        assert_eq!(v, vec![1.0, 2.0, 3.0, 2.0, 1.0, 2.0, 3.0, 2.0]);
    }

    #[test]
    fn the_format_is_the_extension_in_any_case() {
        assert_eq!(
            PhotometricFormat::from_path(Path::new("a/lamp.IES")),
            Some(PhotometricFormat::Ies)
        );
        assert_eq!(
            PhotometricFormat::from_path(Path::new("lamp.ldt")),
            Some(PhotometricFormat::Eulumdat)
        );
        assert_eq!(PhotometricFormat::from_path(Path::new("lamp.txt")), None);
        assert_eq!(PhotometricFormat::from_path(Path::new("ies")), None);
    }

    #[test]
    fn tilt_factor_interpolates_and_clamps() {
        let t = TiltTable {
            geometry: 1,
            angles_deg: vec![0.0, 90.0],
            factors: vec![1.0, 0.5],
        };
        assert_eq!(t.factor(-5.0), 1.0);
        assert_eq!(t.factor(45.0), 0.75);
        assert_eq!(t.factor(120.0), 0.5);
    }
}
