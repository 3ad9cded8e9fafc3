//! Interreflection (design §11) for frames and probes: the scene's surfaces
//! handed to `scanlux-radiosity` with the direct light it needs, and its
//! solution as the pipeline's [`Indirect`].
//!
//! The solve sees both sides of every surface, so its direct light is the
//! lights with exact shadows on whichever side a sample lies (no camera
//! plan, which knows only the side the camera sees). Colours: the direct
//! light handed to the solve is Σ colour_l · E_l per RGB channel; the
//! indirect it returns is RGB lux, and lux with interreflection is the
//! luminance-weighted sum ([`crate::shading::LUMINANCE_WEIGHTS`]).

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;
use scanlux_geom::DVec3;
use scanlux_radiosity::DirectField;
pub use scanlux_radiosity::{Settings, Solution, SolveStats};
use scanlux_visibility::Occluders;

use crate::error::RenderError;
use crate::probes::Probe;
use crate::progress::Progress;
use crate::shading::{Indirect, LightField, Surface};

/// The lights as the solve's direct field: colour-weighted RGB lux, exact
/// shadows (the receiver's own face ignored).
struct Direct<'a>(&'a dyn LightField);

impl DirectField for Direct<'_> {
    fn direct(&self, face: u32, p: DVec3, n: DVec3) -> [f64; 3] {
        let mut out = [0.0; 3];
        for l in 0..self.0.len() {
            let e = self.0.illuminance(l, p, n, Some(face));
            let c = self.0.color(l);
            for k in 0..3 {
                out[k] += c[k] * e;
            }
        }
        out
    }
}

impl Indirect for Solution<'_> {
    fn indirect(&self, face: u32, p: DVec3, n: DVec3) -> [f64; 3] {
        Solution::indirect(self, face, p, n)
    }
}

/// Solves the interreflection between `surfaces` (index = face id =
/// occluder id in `occluders`) lit by `lights` (with shadows, unplanned or
/// planned for both sides), to `tolerance` (relative to the local total
/// illuminance; `None` for the solver's default). Progress: the stage
/// `interreflection`, counted in refinement rounds.
pub fn solve<'o>(
    surfaces: &[Surface],
    occluders: &'o Occluders,
    lights: &dyn LightField,
    tolerance: Option<f64>,
    progress: &dyn Progress,
) -> Result<Solution<'o>, RenderError> {
    let input: Vec<scanlux_radiosity::Surface> = surfaces
        .iter()
        .enumerate()
        .map(|(face, s)| scanlux_radiosity::Surface {
            face: face as u32,
            vertices: s.vertices.clone(),
            rho: s.rho,
            texture: s
                .texture
                .clone()
                .map(|t| Arc::new(t) as Arc<dyn scanlux_radiosity::Reflectance>),
        })
        .collect();
    let settings = tolerance.map_or_else(Settings::default, Settings::with_tolerance);
    progress.set_message("interreflection");
    // The solver reports (rounds done, rounds at most), cumulative.
    let reported = AtomicU64::new(0);
    let report = |done: u64, total: u64| {
        if done == 0 {
            progress.set_length(total);
        }
        let before = reported.swap(done, Ordering::Relaxed);
        progress.inc(done.saturating_sub(before));
    };
    Ok(scanlux_radiosity::solve(
        &input,
        occluders,
        &Direct(lights),
        &settings,
        &report,
    )?)
}

/// E_indirect (lux: the luminance-weighted sum of the RGB) at each probe,
/// in probe order, computed in parallel (each value on its own: the same
/// for any thread count). Probes are free points: every lit element is
/// gathered with its exact visible kernel, no face ignored, as the direct
/// light of probes is (`scanlux_radiosity::free`).
pub fn probe_indirect(solution: &Solution, probes: &[Probe]) -> Vec<f64> {
    let gather = solution.point_gather();
    probes
        .par_iter()
        .map(|pr| scanlux_radiosity::lux(gather.indirect(pr.p, pr.n, None)))
        .collect()
}
