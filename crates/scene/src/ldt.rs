//! EULUMDAT (.ldt) parsing.
//!
//! Fields 1–26 sit on fixed lines (one per line); then the lamp-set block
//! 26a–26f, read field by field (n lines of lamp counts, n lines of lamp
//! types, n lines of flux, colour, colour rendering, watts — identical to
//! set-by-set reading when n = 1, the usual case), then from field 27 on a
//! stream of numbers: the ten direct ratios, the Mc C angles, the Ng γ angles
//! and the intensities in cd per 1000 lm of lamp flux. A decimal comma is
//! accepted.
//!
//! Absolute candela = value × (total lamp flux of all sets) / 1000. The
//! stored C planes by symmetry indicator Isym (EULUMDAT's Mc1..Mc2 table):
//! 0 all Mc; 1 one plane; 2 C0..C180 (Mc/2 + 1); 3 C270..C360/C0..C90
//! (Mc/2 + 1, starting at plane index 3Mc/4); 4 C0..C90 (Mc/4 + 1). Isym 3 is
//! read as that table says; implementations are known to disagree, and no
//! real file was available to check.

use std::path::Path;

use crate::error::SceneError;
use crate::num::Num;
use crate::photometric::{
    PhotometricFile, PhotometricFormat, PhotometricType, collapse_identical_planes, unfold,
};

/// Largest Mc or Ng accepted (real files have at most 72 C planes and 181 γ
/// angles); stops a corrupted count from allocating gigabytes.
pub(crate) const MAX_LDT_ANGLES: usize = 3_600;

/// Largest number of lamp sets accepted.
pub(crate) const MAX_LAMP_SETS: usize = 100;

struct Lines<'a> {
    path: &'a Path,
    lines: Vec<&'a str>,
}

impl Lines<'_> {
    fn err(&self, line: usize, message: String) -> SceneError {
        SceneError::Ldt {
            path: self.path.to_path_buf(),
            line,
            message,
        }
    }

    /// The text of 1-based line `n`.
    fn text(&self, n: usize, what: &str) -> Result<&str, SceneError> {
        self.lines.get(n - 1).map(|l| l.trim()).ok_or_else(|| {
            self.err(
                n,
                format!("the file ends before line {n} ({what}); the file is truncated"),
            )
        })
    }

    fn number(&self, n: usize, what: &str) -> Result<f64, SceneError> {
        let t = self.text(n, what)?;
        parse_number(t)
            .ok_or_else(|| self.err(n, format!("{what}: \"{t}\" is not a finite number")))
    }

    fn int(&self, n: usize, what: &str, lo: i64, hi: i64) -> Result<i64, SceneError> {
        let v = self.number(n, what)?;
        if v.fract() != 0.0 || v < lo as f64 || v > hi as f64 {
            return Err(self.err(
                n,
                format!(
                    "{what} = {} must be a whole number from {lo} to {hi}",
                    Num(v)
                ),
            ));
        }
        Ok(v as i64)
    }
}

fn parse_number(t: &str) -> Option<f64> {
    t.replace(',', ".")
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
}

/// A stored C plane: its angle (degrees) and its intensities (cd).
type Plane = (f64, Vec<f64>);

/// Fields 2–25 that the parse uses (the others are only checked to be there).
struct Fixed {
    /// Isym, the symmetry indicator (0–4).
    isym: i64,
    /// Mc, the number of C planes.
    mc: usize,
    /// Ng, the number of intensities per C plane.
    ng: usize,
    /// Light output ratio, %.
    lor: f64,
    /// Conversion factor for intensities (reported, not applied).
    conversion: f64,
}

/// The lamp-set block 26–26f that the parse uses.
struct LampSets {
    /// Number of lamp sets.
    count: usize,
    /// Total lamp flux of all sets, lm.
    total_flux: f64,
    /// Whether a set has a negative lamp count (absolute photometry).
    absolute: bool,
}

/// Parses the bytes of a EULUMDAT file (`path` is for messages only).
pub fn parse_ldt(path: &Path, bytes: &[u8]) -> Result<PhotometricFile, SceneError> {
    let text = String::from_utf8_lossy(bytes);
    let l = Lines {
        path,
        lines: text.split('\n').map(|s| s.trim_end_matches('\r')).collect(),
    };
    let Fixed {
        isym,
        mc,
        ng,
        lor,
        conversion,
    } = l.fixed_fields()?;
    let sets = l.lamp_sets()?;
    let total_flux = sets.total_flux;
    // From field 27 on: a stream of numbers with their lines.
    let first = 27 + 6 * sets.count;
    let tokens: Vec<(&str, usize)> = l
        .lines
        .iter()
        .enumerate()
        .skip(first - 1)
        .flat_map(|(i, s)| s.split_whitespace().map(move |t| (t, i + 1)))
        .collect();
    let (stored, start) = l.stored_planes(isym, mc)?;
    let needed = 10 + mc + ng + stored * ng;
    if tokens.len() < needed {
        return Err(l.err(
            l.lines.len(),
            format!(
                "{needed} numbers expected from line {first} on (10 direct ratios, {mc} C angles, {ng} γ angles, {stored}×{ng} intensities) but only {} found; the file is truncated",
                tokens.len()
            ),
        ));
    }
    let scale = total_flux / 1000.0;
    let (gamma, planes) = l.intensity_table(&tokens, mc, ng, stored, start, scale)?;
    let (c_deg, candela) = full_planes(isym, planes);
    let mut notes = Vec::new();
    if conversion != 1.0 {
        notes.push(format!(
            "conversion factor for intensities (line 24) is {conversion}, not applied: intensities are read as cd/klm"
        ));
    }
    if tokens.len() > needed {
        notes.push(format!(
            "{} numbers after the intensities were ignored",
            tokens.len() - needed
        ));
    }
    Ok(PhotometricFile {
        format: PhotometricFormat::Eulumdat,
        version: "EULUMDAT".to_owned(),
        photometric_type: PhotometricType::C,
        c_deg,
        gamma_deg: gamma,
        candela,
        header_lumens: Some(total_flux),
        // Absolute photometry (negative lamp count): the flux field already
        // is the luminaire's flux.
        header_luminaire_lumens: Some(if sets.absolute {
            total_flux
        } else {
            total_flux * lor / 100.0
        }),
        tilt: None,
        notes,
    })
}

impl Lines<'_> {
    /// Reads and checks fields 2–25, the fixed lines before the lamp sets.
    fn fixed_fields(&self) -> Result<Fixed, SceneError> {
        let _ityp = self.int(2, "Ityp (type indicator)", 0, 3)?;
        let isym = self.int(3, "Isym (symmetry indicator)", 0, 4)?;
        let mc = self.int(4, "Mc (number of C planes)", 1, MAX_LDT_ANGLES as i64)? as usize;
        let _dc = self.number(5, "Dc (C plane spacing)")?;
        // Two γ angles at least: the table interpolates between them.
        let ng = self.int(6, "Ng (intensities per C plane)", 2, MAX_LDT_ANGLES as i64)? as usize;
        let _dg = self.number(7, "Dg (γ spacing)")?;
        for (n, what) in [
            (8, "report number"),
            (9, "luminaire name"),
            (10, "luminaire number"),
            (11, "file name"),
            (12, "date/user"),
        ] {
            self.text(n, what)?;
        }
        for n in 13..=21 {
            self.number(n, "luminaire or luminous area dimension")?;
        }
        let _dff = self.number(22, "downward flux fraction")?;
        let lor = self.number(23, "light output ratio (LOR, %)")?;
        if !(0.0..=100.0).contains(&lor) {
            return Err(self.err(
                23,
                format!("light output ratio {} % must lie in 0..100", Num(lor)),
            ));
        }
        let conversion = self.number(24, "conversion factor")?;
        let _tilt = self.number(25, "tilt during measurement")?;
        Ok(Fixed {
            isym,
            mc,
            ng,
            lor,
            conversion,
        })
    }

    /// Reads and checks field 26 (the number of lamp sets) and the lamp-set
    /// block 26a–26f, field by field.
    fn lamp_sets(&self) -> Result<LampSets, SceneError> {
        let n_sets = self.int(26, "number of lamp sets", 1, MAX_LAMP_SETS as i64)? as usize;
        let base = 27;
        let mut lamps_absolute = false;
        for k in 0..n_sets {
            let n = self.number(base + k, "number of lamps")?;
            lamps_absolute |= n < 0.0;
        }
        for k in 0..n_sets {
            self.text(base + n_sets + k, "lamp type")?;
        }
        let mut total_flux = 0.0;
        for k in 0..n_sets {
            let line = base + 2 * n_sets + k;
            let f = self.number(line, "total lamp flux (lm)")?;
            if !(f > 0.0) {
                return Err(self.err(
                    line,
                    format!("total lamp flux {} lm must be positive", Num(f)),
                ));
            }
            total_flux += f;
        }
        for k in 0..n_sets {
            self.text(base + 3 * n_sets + k, "colour appearance")?;
            self.text(base + 4 * n_sets + k, "colour rendering group")?;
            self.number(base + 5 * n_sets + k, "lamp wattage")?;
        }
        Ok(LampSets {
            count: n_sets,
            total_flux,
            absolute: lamps_absolute,
        })
    }

    /// The number of C planes stored for symmetry `isym` of `mc` planes, and
    /// the index of the first one (EULUMDAT's Mc1..Mc2 table).
    fn stored_planes(&self, isym: i64, mc: usize) -> Result<(usize, usize), SceneError> {
        Ok(match isym {
            0 => (mc, 0),
            1 => (1, 0),
            2 if mc.is_multiple_of(2) => (mc / 2 + 1, 0),
            3 if mc.is_multiple_of(4) => (mc / 2 + 1, 3 * mc / 4),
            4 if mc.is_multiple_of(4) => (mc / 4 + 1, 0),
            _ => {
                return Err(self.err(4, format!("Mc = {mc} C planes cannot carry symmetry Isym = {isym}; Mc must be a multiple of {}", if isym == 2 { 2 } else { 4 })));
            }
        })
    }

    /// Reads and checks the C and γ angles (degrees) and the `stored`
    /// planes of intensities from `tokens` (at least `10 + mc + ng +
    /// stored × ng` of them); returns the γ angles and each stored plane's C
    /// angle with its intensities × `scale` (cd).
    fn intensity_table(
        &self,
        tokens: &[(&str, usize)],
        mc: usize,
        ng: usize,
        stored: usize,
        start: usize,
        scale: f64,
    ) -> Result<(Vec<f64>, Vec<Plane>), SceneError> {
        let num = |k: usize, what: &str| -> Result<f64, SceneError> {
            let (t, line) = tokens[k];
            parse_number(t)
                .ok_or_else(|| self.err(line, format!("{what}: \"{t}\" is not a finite number")))
        };
        let c_angles: Vec<f64> = (0..mc)
            .map(|k| num(10 + k, "C angle"))
            .collect::<Result<_, _>>()?;
        let gamma: Vec<f64> = (0..ng)
            .map(|k| num(10 + mc + k, "γ angle"))
            .collect::<Result<_, _>>()?;
        if c_angles.windows(2).any(|w| !(w[1] > w[0]))
            || c_angles[0] < 0.0
            || c_angles[mc - 1] >= 360.0
        {
            return Err(self.err(
                tokens[10].1,
                format!(
                    "the {} C angles must increase strictly within 0..360",
                    c_angles.len()
                ),
            ));
        }
        if gamma.windows(2).any(|w| !(w[1] > w[0])) || gamma[0] < 0.0 || gamma[ng - 1] > 180.0 {
            return Err(self.err(
                tokens[10 + mc].1,
                format!(
                    "the {} γ angles must increase strictly within 0..180",
                    gamma.len()
                ),
            ));
        }
        let mut planes = Vec::with_capacity(stored);
        for s in 0..stored {
            let c = c_angles[(start + s) % mc];
            let row: Vec<f64> = (0..ng)
                .map(|g| {
                    let k = 10 + mc + ng + s * ng + g;
                    let v = num(k, "intensity")?;
                    if v < 0.0 {
                        return Err(
                            self.err(tokens[k].1, format!("intensity {} is negative", Num(v)))
                        );
                    }
                    Ok(v * scale)
                })
                .collect::<Result<_, _>>()?;
            planes.push((c, row));
        }
        Ok((gamma, planes))
    }
}

/// The stored `planes` unfolded by symmetry `isym` to full C planes
/// (degrees) and their intensities, identical planes collapsed.
fn full_planes(isym: i64, mut planes: Vec<Plane>) -> (Vec<f64>, Vec<Vec<f64>>) {
    let (c_deg, candela) = match isym {
        1 => (vec![0.0], vec![planes.swap_remove(0).1]),
        2 => unfold(planes, &[|c| 360.0 - c]),
        3 => unfold(planes, &[|c| 180.0 - c]),
        4 => unfold(planes, &[|c| 180.0 - c, |c| 180.0 + c, |c| 360.0 - c]),
        _ => unfold(planes, &[]),
    };
    collapse_identical_planes(c_deg, candela)
}
