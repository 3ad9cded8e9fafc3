//! The illuminance scale behind Gouraud's error floor
//! ([`super::ERROR_FLOOR_FRACTION`]), found by branch and bound.

use rayon::prelude::*;
use scanlux_geom::DVec3;

use super::Job;
use crate::shading::{EvalCounter, irradiance, normal_toward};

/// Slack on the unshadowed upper bound of a point's illuminance when
/// [`illuminance_scale`] decides that no remaining point can hold the
/// maximum: a point is skipped only when its bound times (1 + this) is below
/// the maximum found. The exact shadowed sum is at most the unshadowed one
/// (visibility only removes parts of a source); the two are computed by
/// different routes whose rounding differs by about 1e-13 relative, far
/// below this, so the maximum found is the maximum over all points.
const SCALE_BOUND_MARGIN: f64 = 1e-6;

/// Points evaluated together (in parallel) by [`illuminance_scale`] before
/// it checks whether the rest can be skipped.
const SCALE_CHUNK: usize = 256;

/// The illuminance scale E_scale of [`ERROR_FLOOR_FRACTION`]: the largest
/// shadowed illuminance at the faces' vertices and centroids.
///
/// Branch and bound: every point's unshadowed illuminance (closed forms
/// only) bounds its shadowed one, so points are evaluated in decreasing
/// order of that bound until the next bound is below the maximum found
/// ([`SCALE_BOUND_MARGIN`]); the result is the maximum over all points.
pub(super) fn illuminance_scale(job: &Job, counter: &EvalCounter) -> f64 {
    let eye = job.camera.eye();
    let lights = job.lights;
    let mut points: Vec<(u32, DVec3, DVec3, f64)> = job
        .surfaces
        .par_iter()
        .enumerate()
        .flat_map_iter(|(f, s)| {
            let n = normal_toward(s, eye);
            let centroid = scanlux_geom::centroid(&s.vertices);
            s.vertices
                .iter()
                .copied()
                .chain(std::iter::once(centroid))
                .map(move |p| {
                    let bound = (0..lights.len())
                        .map(|l| lights.unshadowed(l, p, n))
                        .fold(0.0, |acc, e| acc + e);
                    (f as u32, p, n, bound)
                })
        })
        .collect();
    // Decreasing bounds (NaN first, so it is evaluated), ties in face order.
    points.sort_by(|a, b| b.3.total_cmp(&a.3));
    let mut m = 0.0f64;
    for chunk in points.chunks(SCALE_CHUNK) {
        let next = chunk[0].3;
        if next <= 0.0 || next * (1.0 + SCALE_BOUND_MARGIN) < m {
            break;
        }
        let found = chunk
            .par_iter()
            .map(|&(f, p, n, _)| irradiance(lights, p, n, Some(f), counter)[3])
            .reduce(|| 0.0, f64::max);
        m = m.max(found);
    }
    if m > 0.0 { m } else { 1.0 }
}
