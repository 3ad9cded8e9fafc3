//! Kinks of the illuminance field: surfaces across which a light's
//! illuminance has a slope jump (an area source's plane, a spot's cone
//! edges, the key angles of a table), and their index by angle that the
//! subdivision's straddle test looks kinks up in ([`crate::subdivide`]).

use scanlux_geom::{DVec3, Plane};

/// Bisection steps that place a kink cone's crossing on an edge: 2⁻⁶⁰ of
/// the edge, below the rounding of the edge's own coordinates.
const CROSSING_BISECTIONS: u32 = 60;

/// A surface across which some light's illuminance has a kink (its slope
/// jumps), which the four sample points of a triangle can straddle unseen:
/// refinement adds test points where it crosses a triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kink {
    /// A plane: an area source's, where the source sets below a receiver's
    /// horizon.
    Plane(Plane),
    /// The cone of directions θ = θk about `axis` from a point source at
    /// `apex`: a spot's inner or outer edge, a key angle of a table (linear
    /// in θ between keys).
    Cone {
        /// Source position, metres.
        apex: DVec3,
        /// Unit axis.
        axis: DVec3,
        /// cos θk.
        cos: f64,
        /// sin θk.
        sin: f64,
        /// How far the corner alone moves the intensity (in any image
        /// channel) from a smooth curve through the neighbouring keys,
        /// cd ([`scanlux_photometry::Corner::bend_cd`] × the largest colour
        /// channel, at least 1); infinite where it is a step or a spot edge.
        bend: f64,
    },
}

impl Kink {
    /// A signed distance-like value (metres), positive on one side: the
    /// plane's signed distance, or |d|·sin(θk − θ) for the cone (positive
    /// inside it), in the atan2-free form sin θk·(axis·d) − cos θk·|axis × d|.
    pub fn side(&self, p: DVec3) -> f64 {
        match *self {
            Kink::Plane(pl) => pl.signed_distance(p),
            Kink::Cone {
                apex,
                axis,
                cos,
                sin,
                ..
            } => {
                let d = p - apex;
                sin * axis.dot(d) - cos * axis.cross(d).length()
            }
        }
    }

    /// Where on the edge a→b (whose ends have side values `da`, `db` of
    /// opposite signs) the surface crosses, as a fraction of the edge:
    /// linear for a plane, by bisection on [`Kink::side`] for a cone.
    pub(crate) fn crossing(&self, a: DVec3, b: DVec3, da: f64, db: f64) -> f64 {
        match self {
            Kink::Plane(_) => da / (da - db),
            Kink::Cone { .. } => {
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..CROSSING_BISECTIONS {
                    let m = 0.5 * (lo + hi);
                    if (self.side(a + (b - a) * m) > 0.0) == (da > 0.0) {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                0.5 * (lo + hi)
            }
        }
    }
}

/// Slack (radians) around a triangle's angular range from a cone kink's
/// source when looking up the key angles that can cross it.
///
/// Reason: a key angle θk separates two vertices only when
/// |d|·sin(θk − θ) exceeds `subdivide::STRADDLE_REL` × the longest edge on both
/// sides, i.e. when θk lies strictly between the vertices' angles; atan2
/// and the side values round at 1e-16, so 1e-9 rad keeps every such key
/// (the lookup only narrows which kinks get the exact straddle test).
const KINK_ANGLE_SLACK: f64 = 1e-9;

/// The kinks arranged for the straddle test: runs of consecutive cones of
/// one source (the same apex and axis) with increasing angles, so that a
/// triangle visits only the key angles between its vertices' angles (a
/// binary search) instead of every key of a long table (issue 16: a table
/// of 18,001 keys made every triangle test 18,001 cones). The kinks visited
/// are the ones the full scan would find straddling, in the same order.
pub(crate) struct KinkIndex<'a> {
    pub(crate) kinks: &'a [Kink],
    pub(crate) runs: Vec<KinkRun>,
}

/// Kinks `start..start + angles.len()` of a [`KinkIndex`]; a plane, or a
/// run of cones of one source with `angles` (θk, radians) increasing and
/// their bends ([`Kink::Cone`]) in a range-maximum table.
pub(crate) struct KinkRun {
    start: usize,
    cone: Option<(DVec3, DVec3)>,
    angles: Vec<f64>,
    bends: RangeMax,
}

/// Largest value over any index range in O(1): `levels[j][i]` is the
/// maximum of `values[i .. i + 2^j]` (a sparse table, n·log n values).
struct RangeMax {
    levels: Vec<Vec<f64>>,
}

impl RangeMax {
    fn new(values: Vec<f64>) -> Self {
        let mut levels = vec![values];
        let mut width = 1;
        while 2 * width <= levels[0].len() {
            let prev = &levels[levels.len() - 1];
            let next = (0..prev.len() - width)
                .map(|i| prev[i].max(prev[i + width]))
                .collect();
            levels.push(next);
            width *= 2;
        }
        Self { levels }
    }

    /// The value at `i`.
    fn get(&self, i: usize) -> f64 {
        self.levels[0][i]
    }

    /// The maximum over `range` (non-empty).
    fn max(&self, range: std::ops::Range<usize>) -> f64 {
        let j = (range.len().ilog2()) as usize;
        let level = &self.levels[j];
        level[range.start].max(level[range.end - (1 << j)])
    }
}

impl<'a> KinkIndex<'a> {
    pub(crate) fn new(kinks: &'a [Kink]) -> Self {
        // (start, cone, angles, bends) of each run.
        type Run = (usize, Option<(DVec3, DVec3)>, Vec<f64>, Vec<f64>);
        let mut runs: Vec<Run> = Vec::new();
        for (k, kink) in kinks.iter().enumerate() {
            match *kink {
                Kink::Plane(_) => runs.push((k, None, vec![0.0], vec![f64::INFINITY])),
                Kink::Cone {
                    apex,
                    axis,
                    cos,
                    sin,
                    bend,
                } => {
                    let theta = sin.atan2(cos);
                    match runs.last_mut() {
                        Some((_, cone, angles, bends))
                            if *cone == Some((apex, axis))
                                && angles.last().is_some_and(|&t| t < theta) =>
                        {
                            angles.push(theta);
                            bends.push(bend);
                        }
                        _ => runs.push((k, Some((apex, axis)), vec![theta], vec![bend])),
                    }
                }
            }
        }
        let runs = runs
            .into_iter()
            .map(|(start, cone, angles, bends)| KinkRun {
                start,
                cone,
                angles,
                bends: RangeMax::new(bends),
            })
            .collect();
        Self { kinks, runs }
    }

    /// Indices of the kinks that can straddle triangle `t`, increasing,
    /// leaving out the cones whose bend moves the illuminance by at most
    /// `smooth` (lux) anywhere on `t` (bend / r², r ≥ the distance of the
    /// nearest vertex less the longest edge, since E = I·cos/r² ≤ I/r²).
    pub(crate) fn candidates(&self, t: &[DVec3; 3], smooth: f64, out: &mut Vec<usize>) {
        out.clear();
        let longest = (t[1] - t[0])
            .length()
            .max((t[2] - t[1]).length())
            .max((t[0] - t[2]).length());
        for run in &self.runs {
            let mut limit = f64::NEG_INFINITY;
            let range = match run.cone {
                None => 0..1,
                Some((apex, axis)) => {
                    let near = t
                        .iter()
                        .map(|p| (*p - apex).length())
                        .fold(f64::INFINITY, f64::min)
                        - longest;
                    if near > 0.0 {
                        limit = smooth * near * near;
                    }
                    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                    for p in t {
                        let d = *p - apex;
                        let theta = axis.cross(d).length().atan2(axis.dot(d));
                        lo = lo.min(theta);
                        hi = hi.max(theta);
                    }
                    if lo > hi {
                        // No angle (non-finite vertices): test the whole
                        // run, as the full scan would.
                        0..run.angles.len()
                    } else {
                        let a = run.angles.partition_point(|&x| x < lo - KINK_ANGLE_SLACK);
                        let b = run.angles.partition_point(|&x| x <= hi + KINK_ANGLE_SLACK);
                        a..b
                    }
                }
            };
            if range.is_empty() || run.bends.max(range.clone()) <= limit {
                continue;
            }
            out.extend(
                range
                    .filter(|&i| run.bends.get(i) > limit)
                    .map(|i| run.start + i),
            );
        }
    }
}
