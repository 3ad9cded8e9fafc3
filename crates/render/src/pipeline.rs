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
//!   shaded exactly per pixel instead.
//!
//! Pixels are shaded in parallel rows collected in order, and every sum runs
//! in a fixed order, so the frame is the same bytes for any thread count.

use std::time::{Duration, Instant};

use rayon::prelude::*;
use scanlux_geom::{Bounds3, DVec3};
use serde::Serialize;

use crate::frame::Frame;
use crate::progress::Progress;
use crate::raster_pass::{RasterPoly, raster_pass};
use crate::settings::{Settings, Shading};
use crate::shading::{
    Emitter, EvalCounter, Indirect, Irradiance, LightField, RegionShadow, Surface, irradiance,
    irradiance_known, irradiance_region, normal_toward, ray_surface, surface_pixel, with_indirect,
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
pub const MIN_EDGE_DIVISIONS: f64 = 16.0;

/// Most 1→4 splits of a face's fan triangle (a 6 m face bottoms out near
/// 5 cm). Triangles still off at this depth (hard shadow edges, steep
/// penumbrae) are shaded exactly per pixel, so the limit trades time, not
/// accuracy: deeper limits spend more vertices on discontinuities than the
/// exact pixels along them cost (measured with the frame bench).
pub const MAX_SUBDIVISION_DEPTH: u32 = 7;

/// Marks a raster polygon id as an unresolved Gouraud triangle, whose
/// pixels are shaded exactly (face ids stay below this bit).
const EXACT_FLAG: u32 = 1 << 31;

/// Exact pixels are shaded in square tiles of this many pixels a side: the
/// points of one tile on one face share one candidate-occluder query per
/// light (`LightField::illuminance_region`). 8 pixels keep a tile's points
/// close together on a face (its query's hull a little larger than one
/// pixel's light triangle or pyramid) while one query serves up to 64
/// pixels.
const SHADE_TILE: usize = 8;

/// One shaded pixel: luminance (cd/m², RGB), illuminance (lux), what it shows.
type ShadedPixel = ([f64; 3], f64, Option<u32>);

/// What a render did, for `--stats`.
#[derive(Debug, Clone, Default, Serialize)]
pub struct RenderStats {
    /// Surfaces (faces) in the scene.
    pub faces: usize,
    /// Subdivision counters (Gouraud only).
    pub subdivision: Option<SubdivStats>,
    /// The absolute error floor used by Gouraud refinement, lux.
    pub error_floor_lux: f64,
    /// Illuminance evaluations (points × lights).
    pub evaluations: u64,
    /// Polygons handed to the rasteriser.
    pub raster_polygons: usize,
    /// Pixels the rasteriser wrote (before hidden-surface removal between
    /// rows of polygons is final, i.e. span pixels).
    pub raster_pixels: u64,
    /// Polygons the rasteriser dropped (degenerate, edge-on, off screen).
    pub raster_dropped: u64,
    /// Gouraud pixels on unresolved triangles, shaded exactly.
    pub exact_fallback_pixels: u64,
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
    /// Interreflected light, added to the direct light at every point
    /// shaded (Gouraud vertices, exact pixels), or `None` for direct light
    /// only.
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
fn illuminance_scale(job: &Job, counter: &EvalCounter) -> f64 {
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
    let (near, far) = job.camera.clip_range(bounds);
    let diag = if bounds.is_empty() {
        1.0
    } else {
        bounds.extent().length().max(1e-9)
    };
    let n_surf = job.surfaces.len() as u32;
    let eye = job.camera.eye();

    // 1. Polygons with per-vertex values. Gouraud triangles shaded exactly
    // get raster id EXACT_FLAG | k, k indexing `exact_tris` (their face and
    // what is known of each light over them).
    let t0 = Instant::now();
    let mut exact_tris: Vec<(u32, Box<[RegionShadow]>)> = Vec::new();
    let mut polys: Vec<RasterPoly> = match job.settings.shading {
        Shading::Exact => job
            .surfaces
            .iter()
            .enumerate()
            .map(|(f, s)| RasterPoly {
                world: s.vertices.clone(),
                id: f as u32,
                attrs: vec![[0.0; 4]; s.vertices.len()],
            })
            .collect(),
        Shading::Gouraud => {
            let e_scale = illuminance_scale(job, &counter);
            let params = SubdivParams {
                tolerance: job.settings.tolerance,
                floor: ERROR_FLOOR_FRACTION * e_scale,
                min_edge: diag / MIN_EDGE_DIVISIONS,
                max_depth: MAX_SUBDIVISION_DEPTH,
                footprint: Some(Footprint {
                    eye,
                    pixel_at_unit_distance: 2.0 * view.tan_half_fov() / f64::from(view.height()),
                }),
            };
            stats.error_floor_lux = params.floor;
            let normals: Vec<DVec3> = job.surfaces.iter().map(|s| normal_toward(s, eye)).collect();
            let faces: Vec<Vec<DVec3>> = job.surfaces.iter().map(|s| s.vertices.clone()).collect();
            progress.set_message("subdividing");
            let eval = |f: usize, p: DVec3, known: &[RegionShadow]| -> Irradiance {
                let e =
                    irradiance_known(job.lights, p, normals[f], Some(f as u32), known, &counter);
                with_indirect(e, job.indirect, f as u32, p, normals[f])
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
            stats.subdivision = Some(sub);
            tris.into_iter()
                .map(|t| {
                    let id = if t.exact {
                        // Fewer than 2³¹ triangles: memory bounds the mesh
                        // long before.
                        let k = exact_tris.len() as u32;
                        exact_tris.push((t.face, t.known));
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
    };
    for (k, e) in job.emitters.iter().enumerate() {
        // Drawn only from its lit side; from behind it is not there (sources
        // are not geometry).
        if let Some(plane) = scanlux_geom::Plane::from_polygon(&e.vertices) {
            if plane.signed_distance_from(e.vertices[0], eye) > 0.0 {
                let l = e.luminance;
                polys.push(RasterPoly {
                    world: e.vertices.clone(),
                    id: n_surf + k as u32,
                    attrs: vec![[l[0], l[1], l[2], 0.0]; e.vertices.len()],
                });
            }
        }
    }
    stats.time_subdivide_s = secs(t0.elapsed());
    stats.raster_polygons = polys.len();

    // 2–3. Rasterise and shade, band by band of whole output rows
    // (`limits::BAND_SAMPLES`): each band's samples are box-filtered into
    // the frame before the next band is rasterised. Every band's raster pass
    // walks the whole image (the same as for one band) and keeps its rows.
    let band = crate::limits::band_rows(view.width(), samples);
    let mut frame = Frame::new(window.width(), window.height());
    let exact_pixels = std::sync::atomic::AtomicU64::new(0);
    let shader = BandShader {
        job,
        view: &view,
        exact_tris: &exact_tris,
        counter: &counter,
        exact_pixels: &exact_pixels,
    };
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
        let (hits, raster_stats) = raster_pass(&view, near, far, &polys, win.y0..win.y1);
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
    stats.covered_pixels = frame.face.iter().filter(|f| f.is_some()).count();
    stats.evaluations = counter.get();
    stats.exact_fallback_pixels = exact_pixels.into_inner();
    (frame, stats)
}

/// What shading a band needs besides its hits: the job, the supersampled
/// view, the Gouraud triangles shaded exactly (raster ids with
/// `EXACT_FLAG`), and the counters of evaluations and exact pixels.
struct BandShader<'a> {
    job: &'a Job<'a>,
    view: &'a Camera,
    exact_tris: &'a [(u32, Box<[RegionShadow]>)],
    counter: &'a EvalCounter,
    exact_pixels: &'a std::sync::atomic::AtomicU64,
}

impl BandShader<'_> {
    /// Shades the sample window `win` (rows of the supersampled image) from
    /// its raster `hits` (full-width rows, the first for row `win.y0`): the
    /// band's frame of samples, rows in parallel and collected in order.
    fn shade(
        &self,
        hits: &crate::raster_pass::Hits,
        win: PixelBounds,
        progress: &dyn Progress,
    ) -> Frame {
        let BandShader {
            job,
            view,
            exact_tris,
            counter,
            exact_pixels,
        } = *self;
        let n_surf = job.surfaces.len() as u32;
        let eye = job.camera.eye();
        let ambient = job.settings.ambient;
        let width = win.width() as usize;
        let (x0, x1) = (win.x0 as usize, win.x1 as usize);
        let rows = (win.y1 - win.y0) as usize;
        // Strips of SHADE_TILE rows in parallel, collected in order; each
        // strip is shaded tile by tile.
        let strips: Vec<Vec<ShadedPixel>> = (0..rows.div_ceil(SHADE_TILE))
            .into_par_iter()
            .map(|strip| {
                let r0 = strip * SHADE_TILE;
                let r1 = (r0 + SHADE_TILE).min(rows);
                let mut out = vec![([0.0; 3], 0.0, None); (r1 - r0) * width];
                // The tile's exact points, grouped by raster id: (raster id,
                // [(index in `out`, point)]).
                let mut groups: Vec<(u32, Vec<(usize, DVec3)>)> = Vec::new();
                for t0 in (x0..x1).step_by(SHADE_TILE) {
                    let t1 = (t0 + SHADE_TILE).min(x1);
                    groups.iter_mut().for_each(|g| g.1.clear());
                    for r in r0..r1 {
                        let j = win.y0 as usize + r;
                        for i in t0..t1 {
                            let k = (r - r0) * width + (i - x0);
                            let Some((raw, attrs)) = hits[r * view.width() as usize + i] else {
                                continue;
                            };
                            let flagged = raw & EXACT_FLAG != 0;
                            let id = if flagged {
                                exact_tris[(raw & !EXACT_FLAG) as usize].0
                            } else {
                                raw
                            };
                            if id >= n_surf {
                                out[k] = ([attrs[0], attrs[1], attrs[2]], 0.0, Some(id));
                                continue;
                            }
                            let s = &job.surfaces[id as usize];
                            if job.settings.shading == Shading::Gouraud && !flagged {
                                // A texture's ρ(uv) at the pixel's point on
                                // the face, under the interpolated E.
                                let rho = match &s.texture {
                                    Some(_) => {
                                        ray_surface(eye, view.pixel_ray(i as u32, j as u32), s)
                                            .map_or(s.rho, |p| s.rho_at(p))
                                    }
                                    None => s.rho,
                                };
                                let (l, lux) = surface_pixel(rho, &attrs, ambient);
                                out[k] = (l, lux, Some(id));
                                continue;
                            }
                            if flagged {
                                exact_pixels.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                            }
                            let dir = view.pixel_ray(i as u32, j as u32);
                            match ray_surface(eye, dir, s) {
                                Some(p) => match groups.iter_mut().find(|g| g.0 == raw) {
                                    Some(g) => g.1.push((k, p)),
                                    None => groups.push((raw, vec![(k, p)])),
                                },
                                // Edge-on face: the rasteriser drew a sliver.
                                None => {
                                    let (l, lux) = surface_pixel(s.rho, &[0.0; 4], ambient);
                                    out[k] = (l, lux, Some(id));
                                }
                            }
                        }
                    }
                    for (raw, pixels) in &groups {
                        if pixels.is_empty() {
                            continue;
                        }
                        // Lights known dark or unoccluded over a flagged
                        // triangle skip their shadow queries (`known` is
                        // empty otherwise).
                        let (id, known): (u32, &[RegionShadow]) = if raw & EXACT_FLAG != 0 {
                            let (face, known) = &exact_tris[(raw & !EXACT_FLAG) as usize];
                            (*face, known)
                        } else {
                            (*raw, &[])
                        };
                        let s = &job.surfaces[id as usize];
                        let n = normal_toward(s, eye);
                        let points: Vec<DVec3> = pixels.iter().map(|&(_, p)| p).collect();
                        let values = irradiance_region(job.lights, &points, n, id, known, counter);
                        for (&(k, p), e) in pixels.iter().zip(values) {
                            let e = with_indirect(e, job.indirect, id, p, n);
                            let (l, lux) = surface_pixel(s.rho_at(p), &e, ambient);
                            out[k] = (l, lux, Some(id));
                        }
                    }
                }
                progress.inc((r1 - r0) as u64);
                out
            })
            .collect();
        let mut frame = Frame::new(win.width(), win.height());
        for (k, (l, lux, id)) in strips.into_iter().flatten().enumerate() {
            frame.luminance[k] = l;
            frame.illuminance[k] = lux;
            frame.face[k] = id;
        }
        frame
    }
}
