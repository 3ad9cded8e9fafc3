//! The frame pipeline (design §4): subdivide or not, rasterise, shade.
//!
//! - `exact`: the rasteriser finds the face seen through every pixel centre;
//!   the point is recovered exactly as the intersection of the pixel's ray
//!   (design §2) with the face's plane, and the illuminance is evaluated
//!   there in closed form.
//! - `gouraud`: exact illuminance at the vertices of an adaptive subdivision
//!   ([`crate::subdivide`]); the rasteriser interpolates it
//!   (perspective-correct, i.e. linearly on the surface). Triangles a shadow
//!   boundary may cross (the visibility plans' region test) and those the
//!   subdivision could not bring within tolerance by its depth limit are
//!   shaded exactly per pixel instead. Only the faces that some sample
//!   shows are subdivided: a raster pass of the unsubdivided faces (the
//!   exact mode's) over the whole image finds them first.
//! - With interreflection, in both modes: the indirect light is added to
//!   each pixel's direct light (exact, or Gouraud's interpolated), gathered
//!   from the solution or interpolated between gathers per plane and
//!   screen block (`indirect_fill`, `planes`). Gouraud's subdivision
//!   follows the direct light only.
//!
//! Pixels are shaded in parallel rows collected in order, and every sum runs
//! in a fixed order, so the frame is the same bytes for any thread count.
//!
//! Here: the frame's stages in order ([`render_window`]); `band` shades one
//! band of rows from its raster hits, `error_floor` finds the illuminance
//! scale behind Gouraud's error floor, `on_screen` the faces Gouraud
//! subdivides.

use std::time::{Duration, Instant};

use scanlux_geom::{Bounds3, DVec3};
use serde::Serialize;

mod band;
mod error_floor;
mod indirect_fill;
mod on_screen;
mod planes;

use band::BandShader;
use error_floor::illuminance_scale;
use on_screen::faces_on_screen;

use crate::frame::Frame;
use crate::light_skip::SkipBudget;
use crate::progress::Progress;
use crate::raster_pass::{RasterPoly, raster_pass};
use crate::settings::{Settings, Shading};
use crate::shading::{
    Emitter, EvalCounter, Indirect, Irradiance, LightField, RegionShadow, Surface,
    irradiance_known, normal_toward,
};
use crate::subdivide::{Footprint, Shadows, SubdivParams, SubdivStats, subdivide};
use crate::window::PixelBounds;
use scanlux_scene::Camera;

/// Fraction of the scene's illuminance scale below which Gouraud refinement
/// measures error absolutely: errors are relative to
/// max(E, `ERROR_FLOOR_FRACTION` × E_scale), where E_scale is the largest
/// exact illuminance at the input faces' vertices and centroids. 1 % keeps
/// dark regions (beyond a beam's cut-off) from demanding endless refinement
/// for errors far below what any exposure shows.
pub const ERROR_FLOOR_FRACTION: f64 = 0.01;

/// The subdivision's density floor: triangles are split until their longest
/// edge is at most the scene's bounding-box diagonal over this, so a light
/// feature smaller than a whole face still gets sample points.
pub(crate) const MIN_EDGE_DIVISIONS: f64 = 16.0;

/// Most 1→4 splits of a face's fan triangle (a 6 m face bottoms out near
/// 5 cm). Triangles still off at this depth (hard shadow edges, steep
/// penumbrae) are shaded exactly per pixel, so the limit trades time, not
/// accuracy: deeper limits spend more vertices on discontinuities than the
/// exact pixels along them cost (measured with the frame bench).
pub(crate) const MAX_SUBDIVISION_DEPTH: u32 = 7;

/// Marks a raster polygon id as an unresolved Gouraud triangle, whose
/// pixels are shaded exactly (face ids stay below this bit).
const EXACT_FLAG: u32 = 1 << 31;

/// What a render did, for `--stats`.
#[derive(Debug, Clone, Default, Serialize)]
pub struct RenderStats {
    /// Surfaces (faces) in the scene.
    pub faces: usize,
    /// Faces that some sample shows (Gouraud only: the others are not
    /// subdivided).
    pub faces_on_screen: Option<usize>,
    /// Subdivision counters (Gouraud only).
    pub subdivision: Option<SubdivStats>,
    /// The absolute error floor used by Gouraud refinement, lux.
    pub error_floor_lux: f64,
    /// Illuminance evaluations (points × lights), those left out included.
    pub evaluations: u64,
    /// (point, light) evaluations left out by the light-selection budget
    /// ([`crate::light_skip`]).
    pub skipped_evaluations: u64,
    /// The largest bound of what one point's left-out lights could have
    /// added, relative to what the budget measures it against (the point's
    /// computed illuminance, or Gouraud's error floor where that is larger).
    pub skipped_bound_max: f64,
    /// Polygons handed to the rasteriser.
    pub raster_polygons: usize,
    /// Pixels the rasteriser wrote (before hidden-surface removal between
    /// rows of polygons is final, i.e. span pixels).
    pub raster_pixels: u64,
    /// Polygons the rasteriser dropped (degenerate, edge-on, off screen).
    pub raster_dropped: u64,
    /// Gouraud pixels on unresolved triangles, shaded exactly.
    pub exact_fallback_pixels: u64,
    /// Gathers of the indirect light (with interreflection), at pixels or
    /// at interpolation nodes hidden behind other surfaces.
    pub indirect_gathers: u64,
    /// Pixels whose indirect light was interpolated between gathered ones
    /// ([`crate::settings::Settings::indirect_interpolation`]).
    pub indirect_interpolated_pixels: u64,
    /// Pixels that show a surface or source.
    pub covered_pixels: usize,
    /// Time subdividing (Gouraud), seconds.
    pub time_subdivide_s: f64,
    /// Time rasterising, seconds.
    pub time_raster_s: f64,
    /// Time shading pixels, seconds.
    pub time_shade_s: f64,
}

/// A frame to render.
pub struct Job<'a> {
    /// The scene's surfaces; index = face id.
    pub surfaces: &'a [Surface],
    /// Area sources as drawn.
    pub emitters: &'a [Emitter],
    /// The lights.
    pub lights: &'a dyn LightField,
    /// Interreflected light, added to the direct light at every pixel
    /// (gathered or interpolated, `indirect_fill`; Gouraud vertices and
    /// its subdivision see the direct light alone), or `None` for direct
    /// light only.
    pub indirect: Option<&'a dyn Indirect>,
    /// The camera.
    pub camera: Camera,
    /// Settings.
    pub settings: Settings,
}

fn secs(d: Duration) -> f64 {
    d.as_secs_f64()
}

fn drawn_bounds(job: &Job) -> Bounds3 {
    let pts = job
        .surfaces
        .iter()
        .flat_map(|s| s.vertices.iter().copied())
        .chain(job.emitters.iter().flat_map(|e| e.vertices.iter().copied()));
    let mut b = Bounds3::EMPTY;
    for p in pts {
        b = b.include(p);
    }
    b
}

/// Renders a frame.
pub fn render(job: &Job, progress: &dyn Progress) -> (Frame, RenderStats) {
    render_window(
        job,
        PixelBounds::full(job.camera.width(), job.camera.height()),
        progress,
    )
}

/// Renders the output pixels `window` of the frame (a tile): a frame of the
/// window's size whose values are bit for bit those of the same pixels of
/// [`render`]. Everything that decides a pixel's value is done for the whole
/// frame as [`render`] does it: the Gouraud subdivision runs on the whole
/// scene, and the rasteriser clips against the whole image and walks every
/// row (so plane equations and coverage are the whole frame's); only the
/// spans in the window's rows are stored, and only the window's pixels are
/// shaded. With supersampling the window's sample rows and columns are
/// shaded and filtered.
///
/// `window` must lie inside the image.
pub fn render_window(
    job: &Job,
    window: PixelBounds,
    progress: &dyn Progress,
) -> (Frame, RenderStats) {
    assert!(
        window.x0 < window.x1
            && window.x1 <= job.camera.width()
            && window.y0 < window.y1
            && window.y1 <= job.camera.height(),
        "the window lies inside the image"
    );
    let samples = job.settings.samples.max(1);
    let view = job.camera.supersampled(samples);
    let counter = EvalCounter::default();
    let mut stats = RenderStats {
        faces: job.surfaces.len(),
        ..RenderStats::default()
    };
    let bounds = drawn_bounds(job);
    let clip = job.camera.clip_range(bounds);
    let diag = if bounds.is_empty() {
        1.0
    } else {
        bounds.extent().length().max(1e-9)
    };

    // 1. Polygons with per-vertex values. Gouraud triangles shaded exactly
    // get raster id EXACT_FLAG | k, k indexing `exact_tris` (their face and
    // what is known of each light over them).
    let t0 = Instant::now();
    let mut exact_tris: Vec<(u32, Box<[RegionShadow]>)> = Vec::new();
    let mut polys: Vec<RasterPoly> = match job.settings.shading {
        Shading::Exact => face_polys(job),
        Shading::Gouraud => {
            let mut gouraud = GouraudPolys {
                job,
                view: &view,
                counter: &counter,
                stats: &mut stats,
                exact_tris: &mut exact_tris,
            };
            gouraud.subdivided(diag, clip, progress)
        }
    };
    polys.extend(emitter_polys(job));
    stats.time_subdivide_s = secs(t0.elapsed());
    stats.raster_polygons = polys.len();

    // 2–3. Rasterise and shade, band by band.
    let exact_pixels = std::sync::atomic::AtomicU64::new(0);
    let fills = indirect_fill::FillCounter::default();
    // The faces by plane: the indirect's interpolation works per plane,
    // and a pixel's point is checked against its plane's faces.
    let planes = planes::Planes::new(job.surfaces, job.camera.eye());
    let skip = job.settings.light_skip.then(|| match job.settings.shading {
        Shading::Exact => SkipBudget::EXACT,
        Shading::Gouraud => SkipBudget::gouraud(job.settings.tolerance, stats.error_floor_lux),
    });
    let shader = BandShader {
        job,
        skip,
        view: &view,
        exact_tris: &exact_tris,
        counter: &counter,
        exact_pixels: &exact_pixels,
        fills: &fills,
        planes: &planes,
    };
    let frame = raster_and_shade(&shader, &polys, clip, window, &mut stats, progress);
    stats.covered_pixels = frame.face.iter().filter(|f| f.is_some()).count();
    stats.evaluations = counter.get();
    stats.skipped_evaluations = counter.skips.skipped();
    stats.skipped_bound_max = counter.skips.worst_share();
    stats.exact_fallback_pixels = exact_pixels.into_inner();
    let fills = fills.get();
    stats.indirect_gathers = fills.gathers;
    stats.indirect_interpolated_pixels = fills.interpolated;
    (frame, stats)
}

/// What the Gouraud subdivision of a frame writes to: its counters and the
/// triangles it leaves to exact shading.
struct GouraudPolys<'a> {
    job: &'a Job<'a>,
    view: &'a Camera,
    counter: &'a EvalCounter,
    stats: &'a mut RenderStats,
    exact_tris: &'a mut Vec<(u32, Box<[RegionShadow]>)>,
}

impl GouraudPolys<'_> {
    /// The subdivision's triangles as raster polygons (scene diagonal
    /// `diag`, clip range `clip`, metres): interpolated ones with their
    /// vertex values, exact ones with id `EXACT_FLAG | k` for
    /// `exact_tris[k]`. Faces that no sample shows are not subdivided.
    fn subdivided(
        &mut self,
        diag: f64,
        clip: (f64, f64),
        progress: &dyn Progress,
    ) -> Vec<RasterPoly> {
        let (job, view, counter) = (self.job, self.view, self.counter);
        let eye = job.camera.eye();
        let e_scale = illuminance_scale(job, counter);
        let floor = ERROR_FLOOR_FRACTION * e_scale;
        let params = SubdivParams {
            tolerance: job.settings.tolerance,
            floor,
            min_edge: diag / MIN_EDGE_DIVISIONS,
            max_depth: MAX_SUBDIVISION_DEPTH,
            footprint: Some(Footprint {
                eye,
                pixel_at_unit_distance: 2.0 * view.tan_half_fov() / f64::from(view.height()),
            }),
        };
        self.stats.error_floor_lux = params.floor;
        let normals: Vec<DVec3> = job.surfaces.iter().map(|s| normal_toward(s, eye)).collect();
        let shown = faces_on_screen(job, view, clip);
        self.stats.faces_on_screen = Some(shown.iter().filter(|&&s| s).count());
        let faces: Vec<Vec<DVec3>> = job
            .surfaces
            .iter()
            .zip(&shown)
            .map(|(s, &on)| if on { s.vertices.clone() } else { Vec::new() })
            .collect();
        progress.set_message("subdividing");
        let eval = |f: usize, p: DVec3, known: &[RegionShadow]| -> Irradiance {
            // Vertex values are interpolated only where every light is
            // known dark or unoccluded over the triangle, so no shadow query
            // runs and nothing is left out ([`crate::light_skip`]). Direct
            // light only: the indirect is added per pixel (`band`).
            irradiance_known(job.lights, p, normals[f], Some(f as u32), known, counter)
        };
        let lights = job.lights;
        let classify = |f: usize, l: u32, t: &[DVec3; 3], within: Option<&[u32]>| {
            lights.region_shadow(l as usize, f as u32, t, within)
        };
        let shadows = Shadows {
            lights: lights.len() as u32,
            classify: &classify,
        };
        let kinks = job.lights.kinks();
        let (tris, sub) = subdivide(&faces, &params, &kinks, &eval, &shadows);
        self.stats.subdivision = Some(sub);
        tris.into_iter()
            .map(|t| {
                let id = if t.exact {
                    // Fewer than 2³¹ triangles: memory bounds the mesh
                    // long before.
                    let k = self.exact_tris.len() as u32;
                    self.exact_tris.push((t.face, t.known));
                    EXACT_FLAG | k
                } else {
                    t.face
                };
                RasterPoly {
                    world: t.p.to_vec(),
                    id,
                    attrs: t.v.to_vec(),
                }
            })
            .collect()
    }
}

/// The surfaces as raster polygons, id = face index, values unused.
fn face_polys(job: &Job) -> Vec<RasterPoly> {
    job.surfaces
        .iter()
        .enumerate()
        .map(|(f, s)| RasterPoly {
            world: s.vertices.clone(),
            id: f as u32,
            attrs: vec![[0.0; 4]; s.vertices.len()],
        })
        .collect()
}

/// The area sources as drawn, with ids after the surfaces': each only from
/// its lit side (from behind it is not there; sources are not geometry).
fn emitter_polys(job: &Job) -> Vec<RasterPoly> {
    let n_surf = job.surfaces.len() as u32;
    let eye = job.camera.eye();
    let mut polys = Vec::new();
    for (k, e) in job.emitters.iter().enumerate() {
        if let Some(plane) = scanlux_geom::Plane::from_polygon(&e.vertices)
            && plane.signed_distance_from(e.vertices[0], eye) > 0.0
        {
            let l = e.luminance;
            polys.push(RasterPoly {
                world: e.vertices.clone(),
                id: n_surf + k as u32,
                attrs: vec![[l[0], l[1], l[2], 0.0]; e.vertices.len()],
            });
        }
    }
    polys
}

/// Rasterises `polys` (clip range `(near, far)`, metres) and shades the
/// output pixels `window`, band by band of whole output rows
/// (`limits::BAND_SAMPLES`): each band's samples are box-filtered into the
/// frame before the next band is rasterised. Every band's raster pass walks
/// the whole image (the same as for one band) and keeps its rows. Fills the
/// raster and time counters of `stats`.
fn raster_and_shade(
    shader: &BandShader<'_>,
    polys: &[RasterPoly],
    (near, far): (f64, f64),
    window: PixelBounds,
    stats: &mut RenderStats,
    progress: &dyn Progress,
) -> Frame {
    let view = shader.view;
    let samples = shader.job.settings.samples.max(1);
    let band = crate::limits::band_rows(view.width(), samples);
    let mut frame = Frame::new(window.width(), window.height());
    let (mut t_raster, mut t_shade) = (Duration::ZERO, Duration::ZERO);
    let mut y = window.y0;
    while y < window.y1 {
        let rows = PixelBounds {
            y0: y,
            y1: window.y1.min(y.saturating_add(band)),
            ..window
        };
        let t1 = Instant::now();
        progress.set_message("rasterising");
        let win = rows.scaled(samples);
        let (hits, raster_stats) = raster_pass(view, near, far, polys, win.y0..win.y1);
        if y == window.y0 {
            // Every band's pass walks the same whole image.
            stats.raster_pixels = raster_stats.pixels;
            stats.raster_dropped = raster_stats.dropped();
        }
        t_raster += t1.elapsed();
        let t2 = Instant::now();
        progress.set_message("shading");
        if y == window.y0 {
            progress.set_length(u64::from(window.scaled(samples).height()));
        }
        let part = shader.shade(&hits, win, progress).downsample(samples);
        let offset = (rows.y0 - window.y0) as usize * frame.width as usize;
        let n = part.luminance.len();
        frame.luminance[offset..offset + n].copy_from_slice(&part.luminance);
        frame.illuminance[offset..offset + n].copy_from_slice(&part.illuminance);
        frame.face[offset..offset + n].copy_from_slice(&part.face);
        t_shade += t2.elapsed();
        y = rows.y1;
    }
    stats.time_raster_s = secs(t_raster);
    stats.time_shade_s = secs(t_shade);
    frame
}
