//! Illuminance probes (`scanlux illuminance`): CSV in, CSV out, and
//! work-plane grids with the summary lighting designers read.
//!
//! Input CSV: header `x,y,z,nx,ny,nz` (metres; the normal need not be unit
//! length but must not be zero). Output: the same columns, then `lux`, then
//! with per-light output `light0`, `light1`, … and, with interreflection,
//! `indirect`. Numbers are printed in Rust's shortest round-trip form, never
//! rounded. Probes report the illuminance on the front side of their
//! normal: the direct light of the scene's lights, plus with interreflection
//! the indirect light (lux, the luminance-weighted sum of its RGB; see
//! [`crate::interreflection::probe_indirect`]); the scene's `ambient` term
//! is an image-model constant and is not included.

use std::io::Write;
use std::path::Path;

use rayon::prelude::*;
use scanlux_geom::DVec3;
use scanlux_scene::Num;
use serde::Serialize;

use crate::error::RenderError;
use crate::limits::{Capped, LineCapped, MAX_PROBE_FILE_BYTES, MAX_PROBE_LINE_BYTES};

/// The CSV header probes are read with.
pub(crate) const PROBE_HEADER: [&str; 6] = ["x", "y", "z", "nx", "ny", "nz"];

/// A receiver point with its normal (unit length).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// Position, metres.
    pub p: DVec3,
    /// Unit normal; only light arriving on its side counts.
    pub n: DVec3,
    /// The normal as given (echoed in the output).
    pub n_given: DVec3,
}

/// Reads probes from a CSV file (see the module docs). Malformed rows are
/// errors naming the row (1-based, after the header).
pub fn read_probes(path: &Path) -> Result<Vec<Probe>, RenderError> {
    let file = std::fs::File::open(path).map_err(|e| RenderError::io(path, e))?;
    let capped = Capped::new(file, MAX_PROBE_FILE_BYTES);
    read_probes_from(LineCapped::new(capped, MAX_PROBE_LINE_BYTES), path)
}

fn row_err(path: &Path, row: usize, message: impl Into<String>) -> RenderError {
    RenderError::Probe {
        path: path.to_path_buf(),
        row,
        message: message.into(),
    }
}

/// Reads probes from any reader; `path` names it in errors.
pub(crate) fn read_probes_from(
    reader: impl std::io::Read,
    path: &Path,
) -> Result<Vec<Probe>, RenderError> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(reader);
    let header = rdr
        .headers()
        .map_err(|e| row_err(path, 0, format!("cannot read the header: {e}")))?
        .clone();
    if header.iter().collect::<Vec<_>>() != PROBE_HEADER {
        return Err(row_err(
            path,
            0,
            format!(
                "the header must be `x,y,z,nx,ny,nz`, found `{}`",
                header.iter().collect::<Vec<_>>().join(",")
            ),
        ));
    }
    let mut probes = Vec::new();
    for (k, rec) in rdr.records().enumerate() {
        let row = k + 1;
        let rec = rec.map_err(|e| row_err(path, row, e.to_string()))?;
        if rec.len() != 6 {
            return Err(row_err(
                path,
                row,
                format!(
                    "expected 6 numbers (x,y,z,nx,ny,nz), found {} fields",
                    rec.len()
                ),
            ));
        }
        let mut v = [0.0; 6];
        for (c, field) in rec.iter().enumerate() {
            v[c] = field
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    row_err(
                        path,
                        row,
                        format!(
                            "column {}: `{field}` is not a finite number",
                            PROBE_HEADER[c]
                        ),
                    )
                })?;
        }
        let n = DVec3::new(v[3], v[4], v[5]);
        let len = n.length();
        if !(len > 0.0 && len.is_finite()) {
            return Err(row_err(path, row, "the normal (nx,ny,nz) must not be zero"));
        }
        probes.push(Probe {
            p: DVec3::new(v[0], v[1], v[2]),
            n: n / len,
            n_given: n,
        });
    }
    Ok(probes)
}

/// Evaluates every probe in parallel; `per_light(probe)` returns the
/// illuminance of each light in lux. Results are in probe order whatever the
/// thread count, and each probe's total is summed in light order.
pub fn evaluate<F>(probes: &[Probe], per_light: F) -> Vec<Vec<f64>>
where
    F: Fn(&Probe) -> Vec<f64> + Sync,
{
    probes.par_iter().map(&per_light).collect()
}

/// Sum of the per-light values in their order.
pub fn total(values: &[f64]) -> f64 {
    values.iter().sum()
}

/// The total lux of each probe: its lights' direct values summed in light
/// order, plus its indirect value if there is one.
pub fn totals(values: &[Vec<f64>], indirect: Option<&[f64]>) -> Vec<f64> {
    values
        .iter()
        .enumerate()
        .map(|(k, v)| total(v) + indirect.map_or(0.0, |i| i[k]))
        .collect()
}

/// Writes the probe results as CSV (module docs): `values` the direct lux
/// per light of each probe, `indirect` (with interreflection) the indirect
/// lux of each probe, in probe order.
pub fn write_csv(
    out: &mut impl Write,
    probes: &[Probe],
    values: &[Vec<f64>],
    indirect: Option<&[f64]>,
    per_light: bool,
) -> std::io::Result<()> {
    let lights = values.first().map_or(0, Vec::len);
    write!(out, "x,y,z,nx,ny,nz,lux")?;
    if per_light {
        for l in 0..lights {
            write!(out, ",light{l}")?;
        }
        if indirect.is_some() {
            write!(out, ",indirect")?;
        }
    }
    writeln!(out)?;
    let lux = totals(values, indirect);
    for (k, (pr, v)) in probes.iter().zip(values).enumerate() {
        let n = pr.n_given;
        write!(
            out,
            "{},{},{},{},{},{},{}",
            pr.p.x, pr.p.y, pr.p.z, n.x, n.y, n.z, lux[k]
        )?;
        if per_light {
            for e in v {
                write!(out, ",{e}")?;
            }
            if let Some(i) = indirect {
                write!(out, ",{}", i[k])?;
            }
        }
        writeln!(out)?;
    }
    Ok(())
}

/// A rectangular grid of probes on a plane: cell centres of `counts.0 ×
/// counts.1` cells spanning `origin + s·edge_u + t·edge_v`, s, t ∈ [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// A corner, metres.
    pub origin: DVec3,
    /// First edge vector, metres.
    pub edge_u: DVec3,
    /// Second edge vector, metres.
    pub edge_v: DVec3,
    /// Cells along each edge.
    pub counts: (u32, u32),
    /// Unit normal of the probes.
    pub normal: DVec3,
}

impl Grid {
    /// Checks the grid and fills the normal (`edge_u × edge_v` when `None`).
    /// `spacing` (metres) sets the counts when `counts` is `None`.
    pub fn new(
        origin: DVec3,
        edge_u: DVec3,
        edge_v: DVec3,
        counts: Option<(u32, u32)>,
        spacing: Option<f64>,
        normal: Option<DVec3>,
    ) -> Result<Self, RenderError> {
        let bad = |m: String| RenderError::Option {
            option: "--grid",
            message: m,
        };
        let finite = |v: DVec3| v.is_finite();
        if !finite(origin) || !finite(edge_u) || !finite(edge_v) {
            return Err(bad("origin and edges must be finite".into()));
        }
        let cross = edge_u.cross(edge_v);
        if cross.length_squared() == 0.0 {
            return Err(bad(
                "the two edge vectors must be non-zero and not parallel".into(),
            ));
        }
        let counts = match (counts, spacing) {
            (Some(c), _) => c,
            (None, Some(s)) if s > 0.0 && s.is_finite() => {
                let count = |edge: DVec3| {
                    let n = (edge.length() / s).round().max(1.0);
                    // `as` saturates; refuse instead of silently capping.
                    (n <= f64::from(u32::MAX)).then_some(n as u32)
                };
                match (count(edge_u), count(edge_v)) {
                    (Some(nu), Some(nv)) => (nu, nv),
                    _ => {
                        return Err(bad(format!(
                            "spacing {} m gives more than {} points along an edge; use a larger --spacing",
                            Num(s),
                            u32::MAX
                        )));
                    }
                }
            }
            (None, Some(s)) => return Err(bad(format!("spacing must be > 0, not {}", Num(s)))),
            (None, None) => return Err(bad("give --counts NU,NV or --spacing S".into())),
        };
        if counts.0 == 0 || counts.1 == 0 {
            return Err(bad("counts must be at least 1".into()));
        }
        // A horizontal grid's probes face up unless told otherwise: a floor
        // grid given x-then-z edges has edge_u × edge_v pointing down, and
        // would read 0 lux from every ceiling light without a word.
        let normal = normal.unwrap_or(if is_horizontal(cross) {
            DVec3::Y
        } else {
            cross
        });
        if normal.length_squared() == 0.0 || !normal.is_finite() {
            return Err(bad("the normal must be finite and non-zero".into()));
        }
        Ok(Grid {
            origin,
            edge_u,
            edge_v,
            counts,
            normal: normal.normalize(),
        })
    }

    /// Number of probes, `NU × NV`.
    pub fn probe_count(&self) -> u64 {
        u64::from(self.counts.0) * u64::from(self.counts.1)
    }

    /// The probes' unit normal.
    pub fn normal(&self) -> DVec3 {
        self.normal
    }

    /// The probes, row by row along `edge_u`, then `edge_v`.
    pub fn probes(&self) -> Vec<Probe> {
        let (nu, nv) = self.counts;
        let mut out = Vec::with_capacity(nu as usize * nv as usize);
        for j in 0..nv {
            for i in 0..nu {
                let s = (f64::from(i) + 0.5) / f64::from(nu);
                let t = (f64::from(j) + 0.5) / f64::from(nv);
                out.push(Probe {
                    p: self.origin + s * self.edge_u + t * self.edge_v,
                    n: self.normal,
                    n_given: self.normal,
                });
            }
        }
        out
    }
}

/// Sine of the largest tilt (about 0.06°) at which a grid still counts as
/// horizontal for its default normal: edges typed to a few digits
/// (`2.5,0,0` and `0,0,3.0001`) stay horizontal.
const HORIZONTAL_SINE: f64 = 1e-3;

/// Whether a plane of normal `cross` (any length > 0) is horizontal
/// (normal along ±y), within [`HORIZONTAL_SINE`].
fn is_horizontal(cross: DVec3) -> bool {
    let len = cross.length();
    DVec3::new(cross.x, 0.0, cross.z).length() <= HORIZONTAL_SINE * len
}

/// The work-plane summary: minimum, average, maximum and uniformity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GridSummary {
    /// Number of points.
    pub points: usize,
    /// Minimum illuminance, lux.
    pub e_min: f64,
    /// Mean illuminance, lux.
    pub e_avg: f64,
    /// Maximum illuminance, lux.
    pub e_max: f64,
    /// Uniformity U0 = Emin / Eavg (0 when Eavg is 0).
    pub u0: f64,
}

/// Summarises grid values (lux).
pub fn summarize(lux: &[f64]) -> GridSummary {
    let n = lux.len();
    let e_min = lux.iter().copied().fold(f64::INFINITY, f64::min);
    let e_max = lux.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let e_avg = lux.iter().sum::<f64>() / n.max(1) as f64;
    GridSummary {
        points: n,
        e_min: if n == 0 { 0.0 } else { e_min },
        e_avg,
        e_max: if n == 0 { 0.0 } else { e_max },
        u0: if e_avg > 0.0 { e_min / e_avg } else { 0.0 },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<Vec<Probe>, RenderError> {
        read_probes_from(s.as_bytes(), Path::new("p.csv"))
    }

    #[test]
    fn reads_probes_and_normalises_normals() {
        let p = parse("x,y,z,nx,ny,nz\n1,2,3,0,2,0\n 0.5 , 0 ,0,1,1,0\n").unwrap();
        assert_eq!(p.len(), 2);
        assert_eq!(p[0].p, DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(p[0].n, DVec3::Y);
        assert!((p[1].n.length() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn malformed_rows_name_their_row() {
        let msg = |s: &str| parse(s).unwrap_err().to_string();
        assert!(msg("x,y,z,nx,ny,nz\n1,2,3,0,1,0\n1,2,zz,0,1,0\n").contains("row 2"));
        assert!(msg("x,y,z,nx,ny,nz\n1,2,3,0,1\n").contains("row 1: expected 6"));
        assert!(msg("x,y,z,nx,ny,nz\n1,2,3,0,0,0\n").contains("must not be zero"));
        assert!(msg("x,y,z,nx,ny,nz\n1,2,NaN,0,1,0\n").contains("not a finite number"));
        assert!(msg("a,b,c\n1,2,3\n").contains("row 0: the header"));
    }

    #[test]
    fn csv_output_is_shortest_round_trip() {
        let probes = [Probe {
            p: DVec3::new(0.1, 0.0, -2.5),
            n: DVec3::Y,
            n_given: DVec3::Y,
        }];
        let v = vec![vec![1.0 / 3.0, 2.0]];
        let mut out = Vec::new();
        write_csv(&mut out, &probes, &v, None, true).unwrap();
        let s = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines[0], "x,y,z,nx,ny,nz,lux,light0,light1");
        let fields: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(fields[6].parse::<f64>().unwrap(), 1.0 / 3.0 + 2.0);
        assert_eq!(fields[7].parse::<f64>().unwrap(), 1.0 / 3.0);
        assert_eq!(fields[0], "0.1");
    }

    #[test]
    fn indirect_is_added_to_the_total_and_gets_its_own_column() {
        let probes = [Probe {
            p: DVec3::ZERO,
            n: DVec3::Y,
            n_given: DVec3::Y,
        }];
        let v = vec![vec![1.0, 2.0]];
        let mut out = Vec::new();
        write_csv(&mut out, &probes, &v, Some(&[0.5]), true).unwrap();
        let s = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = s.lines().collect();
        assert_eq!(lines[0], "x,y,z,nx,ny,nz,lux,light0,light1,indirect");
        assert_eq!(lines[1], "0,0,0,0,1,0,3.5,1,2,0.5");
        let mut out = Vec::new();
        write_csv(&mut out, &probes, &v, Some(&[0.5]), false).unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "x,y,z,nx,ny,nz,lux\n0,0,0,0,1,0,3.5\n"
        );
    }

    #[test]
    fn grid_points_are_cell_centres_and_summary_is_right() {
        let g = Grid::new(
            DVec3::ZERO,
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, -1.0),
            None,
            Some(0.5),
            None,
        )
        .unwrap();
        assert_eq!(g.counts, (4, 2));
        assert_eq!(g.normal, DVec3::Y);
        let p = g.probes();
        assert_eq!(p[0].p, DVec3::new(0.25, 0.0, -0.25));
        assert_eq!(p[7].p, DVec3::new(1.75, 0.0, -0.75));
        let s = summarize(&[100.0, 200.0, 300.0, 400.0]);
        assert_eq!((s.e_min, s.e_avg, s.e_max), (100.0, 250.0, 400.0));
        assert!((s.u0 - 0.4).abs() < 1e-15);
        assert!(Grid::new(DVec3::ZERO, DVec3::X, DVec3::X, Some((1, 1)), None, None).is_err());
    }

    #[test]
    fn a_floor_grid_faces_up_whatever_the_order_of_its_edges() {
        // x then z: edge_u × edge_v points down (−y).
        let g = Grid::new(DVec3::ZERO, DVec3::X, DVec3::Z, Some((2, 2)), None, None).unwrap();
        assert_eq!(g.normal(), DVec3::Y);
        // A wall grid keeps edge_u × edge_v; an explicit normal is used as given.
        let wall = Grid::new(DVec3::ZERO, DVec3::X, DVec3::Y, Some((2, 2)), None, None).unwrap();
        assert_eq!(wall.normal(), DVec3::Z);
        let down = Some(DVec3::NEG_Y);
        let g = Grid::new(DVec3::ZERO, DVec3::X, DVec3::Z, Some((2, 2)), None, down).unwrap();
        assert_eq!(g.normal(), DVec3::NEG_Y);
    }

    #[test]
    fn absurd_spacings_are_refused_and_counts_do_not_overflow() {
        let e = Grid::new(
            DVec3::ZERO,
            10.0 * DVec3::X,
            DVec3::Z,
            None,
            Some(1e-12),
            None,
        );
        assert!(e.unwrap_err().to_string().contains("larger --spacing"));
        let g = Grid::new(DVec3::ZERO, DVec3::X, DVec3::Z, None, Some(1e-9), None).unwrap();
        assert_eq!(g.probe_count(), 1_000_000_000 * 1_000_000_000);
    }
}
