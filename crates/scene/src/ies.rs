//! IES LM-63 parsing (1986 untagged, `IESNA91`, `IESNA:LM-63-1995`,
//! `IESNA:LM-63-2002`, `IES:LM-63-2019`).
//!
//! Lines up to `TILT=` are the version tag and keyword lines. Everything after
//! the TILT line is read as one stream of numbers separated by blanks or
//! commas (records are counts of numbers, not lines):
//! - `TILT=INCLUDE`: lamp geometry, N, N angles, N factors;
//! - record 1: lamps, lumens per lamp (−1 = absolute photometry), candela
//!   multiplier, vertical count, horizontal count, photometric type (1 = C,
//!   2 = B; 3 = A is rejected), units, width, length, height;
//! - record 2: ballast factor, then the ballast-lamp photometric factor
//!   (multiplied in only for 1986 and 1991 files; 1995/2002 call it "future
//!   use" and 2019 uses the slot for the file-generation code, never a
//!   multiplier), input watts;
//! - the vertical angles, the horizontal angles, then one run of candela
//!   values per horizontal angle.
//!
//! Candela = value × multiplier × ballast factor (× ballast-lamp factor, old
//! files). The last horizontal angle encodes the lateral symmetry (0, 90, 180,
//! 360, or a 90–270 range), which is unfolded to full C planes.
//! `TILT=<file name>` is rejected with a message to inline the table.

use std::path::Path;

use crate::error::SceneError;
use crate::num::Num;
use crate::photometric::{
    PhotometricFile, PhotometricFormat, PhotometricType, TiltTable, collapse_identical_planes,
};

mod header;
mod symmetry;

use symmetry::{Grid, relabel_type_b, unfold_type_c};

/// Largest number of angles accepted in one list: real files have at most a
/// few hundred; the cap stops a corrupted count from allocating gigabytes.
pub const MAX_ANGLES: usize = 10_000;

/// The file's numbers in order, each with the 1-based line it came from,
/// read one at a time.
struct Tokens<'a> {
    items: Vec<(&'a str, usize)>,
    next: usize,
    last_line: usize,
}

impl<'a> Tokens<'a> {
    fn new(lines: &[&'a str], first_line: usize) -> Self {
        let mut items = Vec::new();
        for (k, line) in lines.iter().enumerate() {
            for t in line.split(|c: char| c.is_whitespace() || c == ',') {
                if !t.is_empty() {
                    items.push((t, first_line + k));
                }
            }
        }
        Self {
            items,
            next: 0,
            last_line: first_line + lines.len().saturating_sub(1),
        }
    }

    fn remaining(&self) -> usize {
        self.items.len() - self.next
    }

    /// The 1-based line of the next number, 0 when none is left.
    fn next_line(&self) -> usize {
        self.items.get(self.next).map_or(0, |t| t.1)
    }
}

/// A value read from the file with the 1-based line it came from.
#[derive(Debug, Clone, Copy)]
struct Located<T> {
    value: T,
    line: usize,
}

struct Parser<'a> {
    path: &'a Path,
    tokens: Tokens<'a>,
}

impl Parser<'_> {
    fn err(&self, line: usize, message: String) -> SceneError {
        SceneError::Ies {
            path: self.path.to_path_buf(),
            line,
            message,
        }
    }

    /// The next number, finite, with its line (`what` names it in errors).
    fn number(&mut self, what: &str) -> Result<Located<f64>, SceneError> {
        let Some(&(text, line)) = self.tokens.items.get(self.tokens.next) else {
            return Err(self.err(
                self.tokens.last_line,
                format!("the file ends before {what}; the file is truncated"),
            ));
        };
        self.tokens.next += 1;
        match text.parse::<f64>() {
            Ok(value) if value.is_finite() => Ok(Located { value, line }),
            _ => Err(self.err(line, format!("{what}: \"{text}\" is not a finite number"))),
        }
    }

    /// The next number as a whole count from 1 to [`MAX_ANGLES`], with its
    /// line.
    fn count(&mut self, what: &str) -> Result<Located<usize>, SceneError> {
        let Located { value: v, line } = self.number(what)?;
        if v.fract() != 0.0 || v < 1.0 || v > MAX_ANGLES as f64 {
            return Err(self.err(
                line,
                format!(
                    "{what} = {} must be a whole number from 1 to {MAX_ANGLES}",
                    Num(v)
                ),
            ));
        }
        Ok(Located {
            value: v as usize,
            line,
        })
    }

    fn list(&mut self, n: usize, what: &str) -> Result<Vec<f64>, SceneError> {
        if self.tokens.remaining() < n {
            return Err(self.err(
                self.tokens.last_line,
                format!(
                    "{what}: {n} numbers expected but only {} remain; the file is truncated",
                    self.tokens.remaining()
                ),
            ));
        }
        (0..n).map(|_| self.number(what).map(|v| v.value)).collect()
    }

    fn increasing(&self, v: &[f64], what: &str, line: usize) -> Result<(), SceneError> {
        if v.windows(2).any(|w| !(w[1] > w[0])) {
            return Err(self.err(
                line,
                format!("{what} must increase strictly ({} values)", v.len()),
            ));
        }
        Ok(())
    }
}

/// Parses the bytes of an IES file (`path` is for messages only).
pub fn parse_ies(path: &Path, bytes: &[u8]) -> Result<PhotometricFile, SceneError> {
    let text = String::from_utf8_lossy(bytes);
    let lines: Vec<&str> = text.split('\n').map(|l| l.trim_end_matches('\r')).collect();
    let version = version_tag(&lines);
    let old_factor_applies = version == "LM-63-1986" || version.starts_with("IESNA91");
    let (tilt_at, tilt_value) = find_tilt(path, &lines)?;
    let mut p = Parser {
        path,
        tokens: Tokens::new(&lines[tilt_at + 1..], tilt_at + 2),
    };
    let tilt = p.tilt(tilt_value, tilt_at)?;
    let h = p.header()?;
    let photometric_type = p.check_header(&h, old_factor_applies)?;
    let header_lumens = p.header_lumens(&h)?;
    let (nv, nh) = (h.nv.value, h.nh.value);
    let vl = p.tokens.next_line();
    let vertical = p.list(nv, "the vertical angles")?;
    p.increasing(&vertical, "vertical angles", vl)?;
    let hl = p.tokens.next_line();
    let horizontal = p.list(nh, "the horizontal angles")?;
    p.increasing(&horizontal, "horizontal angles", hl)?;
    let (multiplier, ballast, old_factor) =
        (h.multiplier.value, h.ballast.value, h.old_factor.value);
    let scale = multiplier * ballast * if old_factor_applies { old_factor } else { 1.0 };
    let rows = p.candela_rows(nv, nh, scale)?;
    let mut notes = Vec::new();
    if p.tokens.remaining() > 0 {
        notes.push(format!(
            "{} numbers after the candela table were ignored",
            p.tokens.remaining()
        ));
    }
    let (c_deg, gamma_deg, candela) =
        p.c_gamma_grid(photometric_type, vertical, horizontal, rows, vl, hl)?;
    Ok(PhotometricFile {
        format: PhotometricFormat::Ies,
        version,
        photometric_type,
        c_deg,
        gamma_deg,
        candela,
        header_lumens,
        header_luminaire_lumens: None,
        tilt,
        notes,
    })
}

/// The version tag from the first line (`IESNA…` or `IES:…`), or
/// `LM-63-1986` for an untagged file.
fn version_tag(lines: &[&str]) -> String {
    let first = lines.first().map(|l| l.trim()).unwrap_or("");
    if first.starts_with("IESNA") || first.starts_with("IES:") {
        first.to_owned()
    } else {
        "LM-63-1986".to_owned()
    }
}

/// The 0-based index of the `TILT=` line and the trimmed text after its `=`.
fn find_tilt<'a>(path: &Path, lines: &[&'a str]) -> Result<(usize, &'a str), SceneError> {
    let err = |line: usize, message: String| SceneError::Ies {
        path: path.to_path_buf(),
        line,
        message,
    };
    let Some(tilt_at) = lines.iter().position(|l| is_tilt_line(l)) else {
        return Err(err(
            lines.len(),
            "no TILT= line found; an IES file needs TILT=NONE (or TILT=INCLUDE) after its keyword lines"
                .into(),
        ));
    };
    let tilt_line = lines[tilt_at].trim();
    let Some((_, tilt_value)) = tilt_line.split_once('=') else {
        return Err(err(
            tilt_at + 1,
            format!("\"{tilt_line}\" should read TILT=NONE or TILT=INCLUDE"),
        ));
    };
    Ok((tilt_at, tilt_value.trim()))
}

impl Parser<'_> {
    /// The tilt table for `TILT=<tilt_value>` (line `tilt_at + 1`): none for
    /// `NONE`, read from the numbers for `INCLUDE`, an error for a file name.
    fn tilt(&mut self, tilt_value: &str, tilt_at: usize) -> Result<Option<TiltTable>, SceneError> {
        Ok(match tilt_value.to_ascii_uppercase().as_str() {
            "NONE" => None,
            "INCLUDE" => Some(self.tilt_table()?),
            _ => {
                return Err(self.err(
                    tilt_at + 1,
                    format!(
                        "TILT={tilt_value} refers to a separate tilt file, which scanlux does not read; \
                         copy that file's contents below a TILT=INCLUDE line instead"
                    ),
                ));
            }
        })
    }

    /// Reads a `TILT=INCLUDE` table: geometry, N, N angles (degrees), N factors.
    fn tilt_table(&mut self) -> Result<TiltTable, SceneError> {
        let Located { value: g, line: gl } = self.number("the TILT lamp-to-luminaire geometry")?;
        if ![1.0, 2.0, 3.0].contains(&g) {
            return Err(self.err(
                gl,
                format!(
                    "TILT lamp-to-luminaire geometry {} must be 1, 2 or 3",
                    Num(g)
                ),
            ));
        }
        let n = self.count("the number of TILT angles")?.value;
        let line = self.tokens.next_line();
        let angles_deg = self.list(n, "the TILT angles")?;
        self.increasing(&angles_deg, "TILT angles", line)?;
        let factors = self.list(n, "the TILT multiplying factors")?;
        if let Some(f) = factors.iter().find(|f| **f < 0.0) {
            return Err(self.err(
                line,
                format!("TILT multiplying factor {} is negative", Num(*f)),
            ));
        }
        Ok(TiltTable {
            geometry: g as u32,
            angles_deg,
            factors,
        })
    }

    /// Reads `nh` runs of `nv` candela values, each multiplied by `scale`.
    fn candela_rows(
        &mut self,
        nv: usize,
        nh: usize,
        scale: f64,
    ) -> Result<Vec<Vec<f64>>, SceneError> {
        let cl = self.tokens.next_line();
        if self.tokens.remaining() < nv * nh {
            return Err(self.err(
                self.tokens.last_line,
                format!(
                    "{nh} × {nv} candela values expected but only {} numbers remain; the file is truncated",
                    self.tokens.remaining()
                ),
            ));
        }
        let mut rows = Vec::with_capacity(nh);
        for _ in 0..nh {
            let row = self.list(nv, "the candela values")?;
            if let Some(v) = row.iter().find(|v| **v < 0.0) {
                return Err(self.err(cl, format!("candela value {} is negative", Num(*v))));
            }
            rows.push(row.into_iter().map(|v| v * scale).collect::<Vec<f64>>());
        }
        Ok(rows)
    }

    /// C angles, γ angles (degrees) and `candela[c][g]` from the table read
    /// as vertical × horizontal angles (`vl`, `hl`: the lists' first lines).
    fn c_gamma_grid(
        &self,
        photometric_type: PhotometricType,
        vertical: Vec<f64>,
        horizontal: Vec<f64>,
        rows: Vec<Vec<f64>>,
        vl: usize,
        hl: usize,
    ) -> Result<Grid, SceneError> {
        let nv = vertical.len();
        Ok(match photometric_type {
            PhotometricType::C => {
                let (lo, hi) = (vertical[0], vertical[nv - 1]);
                if lo < 0.0 || hi > 180.0 {
                    return Err(self.err(
                        vl,
                        format!(
                            "type C vertical angles {}..{} must lie within 0..180",
                            Num(lo),
                            Num(hi)
                        ),
                    ));
                }
                let (c, rows) = unfold_type_c(self, horizontal, rows, hl)?;
                let (c, rows) = collapse_identical_planes(c, rows);
                (c, vertical, rows)
            }
            PhotometricType::B => {
                let (c, g, rows) = relabel_type_b(self, &vertical, &horizontal, rows, vl)?;
                (c, g, rows)
            }
        })
    }
}

/// Is this the `TILT=` line? `TILT`, optional blanks, then `=` (any case):
/// a free-text label line of an untagged 1986 file such as "Tilted lamp"
/// is not.
fn is_tilt_line(line: &str) -> bool {
    let t = line.trim_start();
    t.get(..4).is_some_and(|w| w.eq_ignore_ascii_case("TILT"))
        && t[4..].trim_start().starts_with('=')
}

#[cfg(test)]
mod tests;
