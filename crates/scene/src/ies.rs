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
    unfold,
};

/// Largest number of angles accepted in one list: real files have at most a
/// few hundred; the cap stops a corrupted count from allocating gigabytes.
pub const MAX_ANGLES: usize = 10_000;

/// A number and the 1-based line it came from.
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

    fn number(&mut self, what: &str) -> Result<(f64, usize), SceneError> {
        let Some(&(text, line)) = self.tokens.items.get(self.tokens.next) else {
            return Err(self.err(
                self.tokens.last_line,
                format!("the file ends before {what}; the file is truncated"),
            ));
        };
        self.tokens.next += 1;
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok((v, line)),
            _ => Err(self.err(line, format!("{what}: \"{text}\" is not a finite number"))),
        }
    }

    fn count(&mut self, what: &str) -> Result<usize, SceneError> {
        let (v, line) = self.number(what)?;
        if v.fract() != 0.0 || v < 1.0 || v > MAX_ANGLES as f64 {
            return Err(self.err(
                line,
                format!(
                    "{what} = {} must be a whole number from 1 to {MAX_ANGLES}",
                    Num(v)
                ),
            ));
        }
        Ok(v as usize)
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
        (0..n).map(|_| self.number(what).map(|v| v.0)).collect()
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
    let first = lines.first().map(|l| l.trim()).unwrap_or("");
    let version = if first.starts_with("IESNA") || first.starts_with("IES:") {
        first.to_owned()
    } else {
        "LM-63-1986".to_owned()
    };
    let old_factor_applies = version == "LM-63-1986" || version.starts_with("IESNA91");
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
    let tilt_value = tilt_value.trim();
    let mut p = Parser {
        path,
        tokens: Tokens::new(&lines[tilt_at + 1..], tilt_at + 2),
    };
    let tilt = match tilt_value.to_ascii_uppercase().as_str() {
        "NONE" => None,
        "INCLUDE" => {
            let (g, gl) = p.number("the TILT lamp-to-luminaire geometry")?;
            if ![1.0, 2.0, 3.0].contains(&g) {
                return Err(p.err(
                    gl,
                    format!(
                        "TILT lamp-to-luminaire geometry {} must be 1, 2 or 3",
                        Num(g)
                    ),
                ));
            }
            let n = p.count("the number of TILT angles")?;
            let line = p.tokens.items.get(p.tokens.next).map_or(0, |t| t.1);
            let angles_deg = p.list(n, "the TILT angles")?;
            p.increasing(&angles_deg, "TILT angles", line)?;
            let factors = p.list(n, "the TILT multiplying factors")?;
            if let Some(f) = factors.iter().find(|f| **f < 0.0) {
                return Err(p.err(
                    line,
                    format!("TILT multiplying factor {} is negative", Num(*f)),
                ));
            }
            Some(TiltTable {
                geometry: g as u32,
                angles_deg,
                factors,
            })
        }
        _ => {
            return Err(err(
                tilt_at + 1,
                format!(
                    "TILT={tilt_value} refers to a separate tilt file, which scanlux does not read; \
                     copy that file's contents below a TILT=INCLUDE line instead"
                ),
            ));
        }
    };
    // Record 1.
    let (lamps, lamps_line) = p.number("the number of lamps")?;
    let (lumens, lumens_line) = p.number("the lumens per lamp")?;
    let (multiplier, ml) = p.number("the candela multiplier")?;
    let nv_line = p.tokens.items.get(p.tokens.next).map_or(0, |t| t.1);
    let nv = p.count("the number of vertical angles")?;
    let nh_line = p.tokens.items.get(p.tokens.next).map_or(0, |t| t.1);
    let nh = p.count("the number of horizontal angles")?;
    let (ptype, tl) = p.number("the photometric type")?;
    let (units, ul) = p.number("the units type")?;
    for what in [
        "the luminous opening width",
        "the luminous opening length",
        "the luminous opening height",
    ] {
        p.number(what)?;
    }
    // Record 2.
    let (ballast, bl) = p.number("the ballast factor")?;
    let (old_factor, ol) =
        p.number("the ballast-lamp photometric factor / file generation type")?;
    p.number("the input watts")?;
    let photometric_type = match ptype {
        1.0 => PhotometricType::C,
        2.0 => PhotometricType::B,
        3.0 => {
            return Err(p.err(
                tl,
                "photometric type 3 (type A, automotive) is not supported; use a type C or B file"
                    .into(),
            ));
        }
        v => {
            return Err(p.err(
                tl,
                format!("photometric type {} must be 1 (C), 2 (B) or 3 (A)", Num(v)),
            ));
        }
    };
    // The polar (γ) angles of the table: vertical for type C, horizontal
    // for type B (γ = 90° − H); interpolation needs two of them.
    let (polar_count, polar_what, polar_line) = match photometric_type {
        PhotometricType::C => (nv, "vertical", nv_line),
        PhotometricType::B => (nh, "horizontal", nh_line),
    };
    if polar_count < 2 {
        return Err(p.err(
            polar_line,
            format!(
                "{polar_count} {polar_what} angle: the intensity table needs at least 2 to interpolate between; \
                 give the file's full angle list"
            ),
        ));
    }
    if units != 1.0 && units != 2.0 {
        return Err(p.err(
            ul,
            format!("units type {} must be 1 (feet) or 2 (metres)", Num(units)),
        ));
    }
    if !(multiplier > 0.0) {
        return Err(p.err(
            ml,
            format!("candela multiplier {} must be positive", Num(multiplier)),
        ));
    }
    if !(ballast > 0.0) {
        return Err(p.err(
            bl,
            format!("ballast factor {} must be positive", Num(ballast)),
        ));
    }
    if old_factor_applies && !(old_factor > 0.0) {
        return Err(p.err(
            ol,
            format!(
                "ballast-lamp photometric factor {} must be positive",
                Num(old_factor)
            ),
        ));
    }
    let header_lumens = if lumens == -1.0 {
        None
    } else if lumens > 0.0 && lamps >= 1.0 {
        Some(lamps * lumens)
    } else {
        return Err(p.err(
            if lumens > 0.0 { lamps_line } else { lumens_line },
            format!(
                "{lamps} lamps of {lumens} lm: lamps must be at least 1 and lumens positive (or −1 for absolute photometry)"
            ),
        ));
    };
    let vl = p.tokens.items.get(p.tokens.next).map_or(0, |t| t.1);
    let vertical = p.list(nv, "the vertical angles")?;
    p.increasing(&vertical, "vertical angles", vl)?;
    let hl = p.tokens.items.get(p.tokens.next).map_or(0, |t| t.1);
    let horizontal = p.list(nh, "the horizontal angles")?;
    p.increasing(&horizontal, "horizontal angles", hl)?;
    let cl = p.tokens.items.get(p.tokens.next).map_or(0, |t| t.1);
    if p.tokens.remaining() < nv * nh {
        return Err(p.err(
            p.tokens.last_line,
            format!(
                "{nh} × {nv} candela values expected but only {} numbers remain; the file is truncated",
                p.tokens.remaining()
            ),
        ));
    }
    let scale = multiplier * ballast * if old_factor_applies { old_factor } else { 1.0 };
    let mut rows = Vec::with_capacity(nh);
    for _ in 0..nh {
        let row = p.list(nv, "the candela values")?;
        if let Some(v) = row.iter().find(|v| **v < 0.0) {
            return Err(p.err(cl, format!("candela value {} is negative", Num(*v))));
        }
        rows.push(row.into_iter().map(|v| v * scale).collect::<Vec<f64>>());
    }
    let mut notes = Vec::new();
    if p.tokens.remaining() > 0 {
        notes.push(format!(
            "{} numbers after the candela table were ignored",
            p.tokens.remaining()
        ));
    }
    let (c_deg, gamma_deg, candela) = match photometric_type {
        PhotometricType::C => {
            let (lo, hi) = (vertical[0], vertical[nv - 1]);
            if lo < 0.0 || hi > 180.0 {
                return Err(p.err(
                    vl,
                    format!(
                        "type C vertical angles {}..{} must lie within 0..180",
                        Num(lo),
                        Num(hi)
                    ),
                ));
            }
            let (c, rows) = unfold_type_c(&p, horizontal, rows, hl)?;
            let (c, rows) = collapse_identical_planes(c, rows);
            (c, vertical, rows)
        }
        PhotometricType::B => {
            let (c, g, rows) = relabel_type_b(&p, &vertical, &horizontal, rows, vl)?;
            (c, g, rows)
        }
    };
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

/// Is this the `TILT=` line? `TILT`, optional blanks, then `=` (any case):
/// a free-text label line of an untagged 1986 file such as "Tilted lamp"
/// is not.
fn is_tilt_line(line: &str) -> bool {
    let t = line.trim_start();
    t.get(..4).is_some_and(|w| w.eq_ignore_ascii_case("TILT"))
        && t[4..].trim_start().starts_with('=')
}

type Planes = (Vec<f64>, Vec<Vec<f64>>);

/// C angles, γ angles, `candela[c][g]`.
type Grid = (Vec<f64>, Vec<f64>, Vec<Vec<f64>>);

/// Unfolds type C lateral symmetry from the first and last horizontal angle.
fn unfold_type_c(
    p: &Parser<'_>,
    h: Vec<f64>,
    rows: Vec<Vec<f64>>,
    line: usize,
) -> Result<Planes, SceneError> {
    let (first, last) = (h[0], h[h.len() - 1]);
    let planes: Vec<(f64, Vec<f64>)> = h.iter().copied().zip(rows).collect();
    Ok(match (first, last) {
        _ if h.len() == 1 => (vec![0.0], planes.into_iter().map(|p| p.1).collect()),
        (0.0, 90.0) => unfold(planes, &[|c| 180.0 - c, |c| 180.0 + c, |c| 360.0 - c]),
        (0.0, 180.0) => unfold(planes, &[|c| 360.0 - c]),
        (0.0, l) if l > 180.0 && l <= 360.0 => unfold(planes, &[]),
        (90.0, 270.0) => unfold(planes, &[|c| 180.0 - c]),
        _ => {
            return Err(p.err(
                line,
                format!(
                    "horizontal angles {first}..{last} match no LM-63 symmetry; \
                     type C files run 0 (one plane), 0..90, 0..180, 0..360 or 90..270"
                ),
            ));
        }
    })
}

/// Relabels a type B grid (V, H) as C–γ about the lateral axis: C = V,
/// γ = 90° − H. H from 0 only (symmetric about the vertical plane) is mirrored
/// to negative H first; V from 0 only is mirrored to negative V. A zero plane
/// is added at C = 180° (straight behind the floodlight), which type B files
/// do not describe.
fn relabel_type_b(
    p: &Parser<'_>,
    v: &[f64],
    h: &[f64],
    rows: Vec<Vec<f64>>,
    line: usize,
) -> Result<Grid, SceneError> {
    let in_range = |x: &[f64]| x[0] >= -90.0 && x[x.len() - 1] <= 90.0;
    if !in_range(v) || !in_range(h) {
        return Err(p.err(line, "type B angles must lie within −90..90".into()));
    }
    // rows[h][v] → grid[v][h], mirrored as needed.
    let mut hs: Vec<f64> = h.to_vec();
    let mut by_h: Vec<Vec<f64>> = rows;
    if h[0] == 0.0 && h.len() > 1 {
        let mut mh: Vec<f64> = h[1..].iter().rev().map(|x| -x).collect();
        let mut mrows: Vec<Vec<f64>> = by_h[1..].iter().rev().cloned().collect();
        mh.extend(hs);
        mrows.extend(by_h);
        hs = mh;
        by_h = mrows;
    }
    let mut vs: Vec<f64> = v.to_vec();
    let mut columns: Vec<Vec<f64>> = (0..v.len())
        .map(|k| by_h.iter().map(|r| r[k]).collect())
        .collect();
    if v[0] == 0.0 && v.len() > 1 {
        let mut mv: Vec<f64> = v[1..].iter().rev().map(|x| -x).collect();
        let mut mcols: Vec<Vec<f64>> = columns[1..].iter().rev().cloned().collect();
        mv.extend(vs);
        mcols.extend(columns);
        vs = mv;
        columns = mcols;
    }
    // γ = 90 − H: increasing γ means decreasing H.
    let gamma: Vec<f64> = hs.iter().rev().map(|x| 90.0 - x).collect();
    let mut planes: Vec<(f64, Vec<f64>)> = vs
        .iter()
        .zip(columns)
        .map(|(&c, col)| (c, col.into_iter().rev().collect()))
        .collect();
    if vs.len() > 1 {
        planes.push((180.0, vec![0.0; gamma.len()]));
    } else {
        return Ok((vec![0.0], gamma, planes.into_iter().map(|p| p.1).collect()));
    }
    let (c, rows) = unfold(planes, &[]);
    Ok((c, gamma, rows))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<PhotometricFile, SceneError> {
        parse_ies(Path::new("t.ies"), s.as_bytes())
    }

    const SYM: &str = "IESNA:LM-63-2002\n[TEST] t\nTILT=NONE\n1 1000 2 3 1 1 2 0 0 0\n0.5 1 10\n0 45 90\n0\n100 50 0\n";

    #[test]
    fn symmetric_file_applies_multiplier_and_ballast() {
        let f = parse(SYM).unwrap();
        assert!(f.is_symmetric());
        assert_eq!(f.gamma_deg, vec![0.0, 45.0, 90.0]);
        assert_eq!(f.candela, vec![vec![100.0, 50.0, 0.0]]);
        assert_eq!(f.header_lumens, Some(1000.0));
    }

    #[test]
    fn file_generation_type_of_2019_is_not_a_multiplier() {
        let f = parse(
            &SYM.replace("IESNA:LM-63-2002", "IES:LM-63-2019")
                .replace("0.5 1 10", "1 1.10001 10"),
        )
        .unwrap();
        assert_eq!(f.candela[0][0], 200.0);
        let old = parse(
            &SYM.replace("IESNA:LM-63-2002\n", "")
                .replace("0.5 1 10", "1 0.5 10"),
        )
        .unwrap();
        assert_eq!(old.version, "LM-63-1986");
        assert_eq!(
            old.candela[0][0], 100.0,
            "1986 ballast-lamp factor multiplies"
        );
        let v91 = parse(
            &SYM.replace("IESNA:LM-63-2002", "IESNA91")
                .replace("0.5 1 10", "1 0.5 10"),
        )
        .unwrap();
        assert_eq!(
            v91.candela[0][0], 100.0,
            "1991 ballast-lamp factor multiplies"
        );
        let v95 = parse(
            &SYM.replace("IESNA:LM-63-2002", "IESNA:LM-63-1995")
                .replace("0.5 1 10", "1 0.5 10"),
        )
        .unwrap();
        assert_eq!(
            v95.candela[0][0], 200.0,
            "1995: the slot is 'future use', not a multiplier"
        );
    }

    #[test]
    fn comma_separated_and_wrapped_numbers_are_one_stream() {
        let f = parse(
            "IESNA:LM-63-1995\nTILT=NONE\n1,-1,1,3\n1 1 2 0 0 0 1 1 10 0\n45\n90,0,10\n20 30\n",
        )
        .unwrap();
        assert_eq!(f.header_lumens, None);
        assert_eq!(f.candela, vec![vec![10.0, 20.0, 30.0]]);
    }

    #[test]
    fn tilt_include_is_read() {
        let f = parse("IESNA:LM-63-2002\nTILT=INCLUDE\n1\n3\n0 45 90\n1 0.9\n0.8\n1 1000 1 2 1 1 2 0 0 0 1 1 5\n0 90 0 1 0\n").unwrap();
        let t = f.tilt.unwrap();
        assert_eq!(t.angles_deg, vec![0.0, 45.0, 90.0]);
        assert_eq!(t.factors, vec![1.0, 0.9, 0.8]);
    }

    #[test]
    fn half_symmetry_unfolds_about_c0_c180() {
        let f = parse("IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 3 1 2 0 0 0\n1 1 1\n0 90\n0 90 180\n10 1\n20 2\n30 3\n").unwrap();
        assert_eq!(f.c_deg, vec![0.0, 90.0, 180.0, 270.0]);
        let at = |c: usize| f.candela[c][1];
        assert_eq!([at(0), at(1), at(2), at(3)], [1.0, 2.0, 3.0, 2.0]);
    }

    #[test]
    fn ninety_to_270_symmetry_mirrors_across_that_plane() {
        let f = parse(
            "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 3 1 2 0 0 0\n1 1 1\n0 90\n90 180 270\n1 0\n2 0\n3 0\n",
        )
        .unwrap();
        assert_eq!(f.c_deg, vec![0.0, 90.0, 180.0, 270.0]);
        let v: Vec<f64> = f.candela.iter().map(|r| r[0]).collect();
        assert_eq!(v, vec![2.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn a_label_line_starting_with_tilt_is_not_the_tilt_line() {
        let f = parse(&SYM.replace("IESNA:LM-63-2002\n[TEST] t\n", "Tilted track head\n")).unwrap();
        assert_eq!(f.version, "LM-63-1986");
        assert_eq!(f.candela, vec![vec![100.0, 50.0, 0.0]]);
        assert!(is_tilt_line(" tilt = none") && !is_tilt_line("TILTED") && !is_tilt_line("TIL"));
    }

    #[test]
    fn bad_headers_name_line_and_cause() {
        let e = parse("IESNA:LM-63-2002\nTILT=lamp.tlt\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("TILT=INCLUDE"), "{e}");
        let e = parse("IESNA:LM-63-2002\n1 1000\n").unwrap_err().to_string();
        assert!(e.contains("no TILT"), "{e}");
        let e = parse(&SYM.replace("1 1 2 0 0 0", "1 3 2 0 0 0"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("type A"), "{e}");
        let e = parse(&SYM[..SYM.len() - 6]).unwrap_err().to_string();
        assert!(e.contains("truncated"), "{e}");
        let e = parse(&SYM.replace("0 45 90", "0 90 45"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("increase"), "{e}");
        let e = parse(
            &SYM.replace("1 1000 2 3 1", "1 1000 2 1 1")
                .replace("0 45 90\n", "0\n"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 4") && e.contains("at least 2"), "{e}");
        let e = parse(&SYM.replace("1 1000 2 3 1", "1 1000 2 999999999 1"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("whole number from 1"), "{e}");
    }
}
