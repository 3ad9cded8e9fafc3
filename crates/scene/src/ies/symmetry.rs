//! The IES candela grid as C–γ planes: type C lateral symmetry unfolded
//! to full C planes, type B (V, H) relabelled about the lateral axis.

use super::Parser;
use crate::error::SceneError;
use crate::photometric::unfold;

type Planes = (Vec<f64>, Vec<Vec<f64>>);

/// C angles, γ angles, `candela[c][g]`.
pub(super) type Grid = (Vec<f64>, Vec<f64>, Vec<Vec<f64>>);

/// Unfolds type C lateral symmetry from the first and last horizontal angle.
pub(super) fn unfold_type_c(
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
pub(super) fn relabel_type_b(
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
