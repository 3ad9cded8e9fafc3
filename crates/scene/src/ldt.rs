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
pub const MAX_LDT_ANGLES: usize = 3_600;

/// Largest number of lamp sets accepted.
pub const MAX_LAMP_SETS: usize = 100;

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

/// Parses the bytes of a EULUMDAT file (`path` is for messages only).
pub fn parse_ldt(path: &Path, bytes: &[u8]) -> Result<PhotometricFile, SceneError> {
    let text = String::from_utf8_lossy(bytes);
    let l = Lines {
        path,
        lines: text.split('\n').map(|s| s.trim_end_matches('\r')).collect(),
    };
    let _ityp = l.int(2, "Ityp (type indicator)", 0, 3)?;
    let isym = l.int(3, "Isym (symmetry indicator)", 0, 4)?;
    let mc = l.int(4, "Mc (number of C planes)", 1, MAX_LDT_ANGLES as i64)? as usize;
    let _dc = l.number(5, "Dc (C plane spacing)")?;
    // Two γ angles at least: the table interpolates between them.
    let ng = l.int(6, "Ng (intensities per C plane)", 2, MAX_LDT_ANGLES as i64)? as usize;
    let _dg = l.number(7, "Dg (γ spacing)")?;
    for (n, what) in [
        (8, "report number"),
        (9, "luminaire name"),
        (10, "luminaire number"),
        (11, "file name"),
        (12, "date/user"),
    ] {
        l.text(n, what)?;
    }
    for n in 13..=21 {
        l.number(n, "luminaire or luminous area dimension")?;
    }
    let _dff = l.number(22, "downward flux fraction")?;
    let lor = l.number(23, "light output ratio (LOR, %)")?;
    if !(0.0..=100.0).contains(&lor) {
        return Err(l.err(
            23,
            format!("light output ratio {} % must lie in 0..100", Num(lor)),
        ));
    }
    let conversion = l.number(24, "conversion factor")?;
    let _tilt = l.number(25, "tilt during measurement")?;
    let n_sets = l.int(26, "number of lamp sets", 1, MAX_LAMP_SETS as i64)? as usize;
    let base = 27;
    let mut lamps_absolute = false;
    for k in 0..n_sets {
        let n = l.number(base + k, "number of lamps")?;
        lamps_absolute |= n < 0.0;
    }
    for k in 0..n_sets {
        l.text(base + n_sets + k, "lamp type")?;
    }
    let mut total_flux = 0.0;
    for k in 0..n_sets {
        let line = base + 2 * n_sets + k;
        let f = l.number(line, "total lamp flux (lm)")?;
        if !(f > 0.0) {
            return Err(l.err(
                line,
                format!("total lamp flux {} lm must be positive", Num(f)),
            ));
        }
        total_flux += f;
    }
    for k in 0..n_sets {
        l.text(base + 3 * n_sets + k, "colour appearance")?;
        l.text(base + 4 * n_sets + k, "colour rendering group")?;
        l.number(base + 5 * n_sets + k, "lamp wattage")?;
    }
    // From field 27 on: a stream of numbers with their lines.
    let first = base + 6 * n_sets;
    let tokens: Vec<(&str, usize)> = l
        .lines
        .iter()
        .enumerate()
        .skip(first - 1)
        .flat_map(|(i, s)| s.split_whitespace().map(move |t| (t, i + 1)))
        .collect();
    let (stored, start) = match isym {
        0 => (mc, 0),
        1 => (1, 0),
        2 if mc.is_multiple_of(2) => (mc / 2 + 1, 0),
        3 if mc.is_multiple_of(4) => (mc / 2 + 1, 3 * mc / 4),
        4 if mc.is_multiple_of(4) => (mc / 4 + 1, 0),
        _ => {
            return Err(l.err(4, format!("Mc = {mc} C planes cannot carry symmetry Isym = {isym}; Mc must be a multiple of {}", if isym == 2 { 2 } else { 4 })));
        }
    };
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
    let num = |k: usize, what: &str| -> Result<f64, SceneError> {
        let (t, line) = tokens[k];
        parse_number(t)
            .ok_or_else(|| l.err(line, format!("{what}: \"{t}\" is not a finite number")))
    };
    let c_angles: Vec<f64> = (0..mc)
        .map(|k| num(10 + k, "C angle"))
        .collect::<Result<_, _>>()?;
    let gamma: Vec<f64> = (0..ng)
        .map(|k| num(10 + mc + k, "γ angle"))
        .collect::<Result<_, _>>()?;
    if c_angles.windows(2).any(|w| !(w[1] > w[0])) || c_angles[0] < 0.0 || c_angles[mc - 1] >= 360.0
    {
        return Err(l.err(
            tokens[10].1,
            format!(
                "the {} C angles must increase strictly within 0..360",
                c_angles.len()
            ),
        ));
    }
    if gamma.windows(2).any(|w| !(w[1] > w[0])) || gamma[0] < 0.0 || gamma[ng - 1] > 180.0 {
        return Err(l.err(
            tokens[10 + mc].1,
            format!(
                "the {} γ angles must increase strictly within 0..180",
                gamma.len()
            ),
        ));
    }
    let scale = total_flux / 1000.0;
    let mut planes = Vec::with_capacity(stored);
    for s in 0..stored {
        let c = c_angles[(start + s) % mc];
        let row: Vec<f64> = (0..ng)
            .map(|g| {
                let k = 10 + mc + ng + s * ng + g;
                let v = num(k, "intensity")?;
                if v < 0.0 {
                    return Err(l.err(tokens[k].1, format!("intensity {} is negative", Num(v))));
                }
                Ok(v * scale)
            })
            .collect::<Result<_, _>>()?;
        planes.push((c, row));
    }
    let (c_deg, candela) = match isym {
        1 => (vec![0.0], vec![planes.swap_remove(0).1]),
        2 => unfold(planes, &[|c| 360.0 - c]),
        3 => unfold(planes, &[|c| 180.0 - c]),
        4 => unfold(planes, &[|c| 180.0 - c, |c| 180.0 + c, |c| 360.0 - c]),
        _ => unfold(planes, &[]),
    };
    let (c_deg, candela) = collapse_identical_planes(c_deg, candela);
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
        header_luminaire_lumens: Some(if lamps_absolute {
            total_flux
        } else {
            total_flux * lor / 100.0
        }),
        tilt: None,
        notes,
    })
}
