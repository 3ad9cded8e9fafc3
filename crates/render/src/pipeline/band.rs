//! Shading one band of rows from its raster hits: interpolated Gouraud
//! pixels as they are, exact pixels tile by tile, the points of one tile on
//! one face (or one exact Gouraud triangle) evaluated together.

use rayon::prelude::*;
use scanlux_geom::DVec3;

use super::indirect_fill::{FillCounter, PlaneAccess, Point, fill};
use super::planes::Planes;
use super::{EXACT_FLAG, Job};
use crate::frame::Frame;
use crate::progress::Progress;
use crate::settings::Shading;
use crate::shading::{
    EvalCounter, RegionShadow, SkipBudget, irradiance, irradiance_region, normal_toward,
    plus_indirect, ray_surface, surface_pixel,
};
use crate::window::PixelBounds;
use scanlux_scene::Camera;

/// Exact pixels are shaded in square tiles of this many pixels a side: the
/// points of one tile on one face share one candidate-occluder query per
/// light (`LightField::illuminance_region`). 8 pixels keep a tile's points
/// close together on a face (its query's hull a little larger than one
/// pixel's light triangle or pyramid) while one query serves up to 64
/// pixels.
const SHADE_TILE: usize = 8;

/// With interreflection, the indirect light of every pixel is found per
/// plane in the blocks of the image's grid of this many samples a side
/// ([`indirect_fill`](super::indirect_fill)), and strips are one row of
/// blocks: a block the indirect is smooth over costs 13 gathers for up to
/// 1024 pixels.
const INDIRECT_BLOCK: usize = 32;

/// Points of a strip awaiting their indirect light: (plane group, index in
/// the strip's output, point).
type Deferred = Vec<(u32, usize, Point)>;

/// One shaded pixel: luminance (cd/m², RGB), illuminance (lux), what it shows.
type ShadedPixel = ([f64; 3], f64, Option<u32>);

/// What shading a band needs besides its hits: the job, the supersampled
/// view, the Gouraud triangles shaded exactly (raster ids with
/// `EXACT_FLAG`), and the counters of evaluations and exact pixels.
pub(super) struct BandShader<'a> {
    pub(super) job: &'a Job<'a>,
    /// What exact pixels may leave out ([`crate::light_skip`]), if anything.
    pub(super) skip: Option<SkipBudget>,
    pub(super) view: &'a Camera,
    pub(super) exact_tris: &'a [(u32, Box<[RegionShadow]>)],
    pub(super) counter: &'a EvalCounter,
    pub(super) exact_pixels: &'a std::sync::atomic::AtomicU64,
    /// Gathers and interpolated pixels of the indirect light.
    pub(super) fills: &'a FillCounter,
    /// The faces by plane, for the indirect's interpolation.
    pub(super) planes: &'a Planes,
}

/// The exact points of one pixel tile, grouped by raster id: (raster id,
/// [(index in the strip's output, sample pixel, point on the face)]).
type Groups = Vec<(u32, Vec<(usize, (u32, u32), DVec3)>)>;

impl BandShader<'_> {
    /// Shades the sample window `win` (rows of the supersampled image) from
    /// its raster `hits` (full-width rows, the first for row `win.y0`): the
    /// band's frame of samples, rows in parallel and collected in order.
    pub(super) fn shade(
        &self,
        hits: &crate::raster_pass::Hits,
        win: PixelBounds,
        progress: &dyn Progress,
    ) -> Frame {
        let width = win.width() as usize;
        let (x0, x1) = (win.x0 as usize, win.x1 as usize);
        let rows = (win.y1 - win.y0) as usize;
        // Strips of rows in parallel, collected in order; each strip is
        // shaded tile by tile, then its indirect light (if any) block by
        // block. With interreflection the strips follow the image's grid
        // of INDIRECT_BLOCK rows (a window's first and last may be
        // partial), so a tile's blocks are the whole frame's.
        let starts: Vec<usize> = match self.job.indirect {
            Some(_) => {
                let y0 = win.y0 as usize;
                std::iter::once(0)
                    .chain(
                        (y0 / INDIRECT_BLOCK + 1..)
                            .map(|b| b * INDIRECT_BLOCK - y0)
                            .take_while(|&r| r < rows),
                    )
                    .collect()
            }
            None => (0..rows).step_by(SHADE_TILE).collect(),
        };
        let strips: Vec<Vec<ShadedPixel>> = (0..starts.len())
            .into_par_iter()
            .map(|strip| {
                let r0 = starts[strip];
                let r1 = starts.get(strip + 1).copied().unwrap_or(rows);
                let mut out = vec![([0.0; 3], 0.0, None); (r1 - r0) * width];
                let mut deferred: Deferred = Vec::new();
                for s0 in (r0..r1).step_by(SHADE_TILE) {
                    let s1 = (s0 + SHADE_TILE).min(r1);
                    let mut groups: Groups = Vec::new();
                    for t0 in (x0..x1).step_by(SHADE_TILE) {
                        let t1 = (t0 + SHADE_TILE).min(x1);
                        // Only the previous tile's groups are kept (their
                        // buffers reused, cleared): a group is looked up by
                        // a linear scan, and Gouraud's exact triangles of a
                        // few pixels each would otherwise pile up a strip's
                        // worth.
                        groups.retain_mut(|g| {
                            let used = !g.1.is_empty();
                            g.1.clear();
                            used
                        });
                        for r in s0..s1 {
                            let j = win.y0 as usize + r;
                            for i in t0..t1 {
                                let k = (r - r0) * width + (i - x0);
                                if let Some(hit) = hits[r * self.view.width() as usize + i] {
                                    self.place(
                                        hit,
                                        (i as u32, j as u32),
                                        k,
                                        &mut out,
                                        &mut groups,
                                        &mut deferred,
                                    );
                                }
                            }
                        }
                        self.shade_groups(&groups, &mut out, &mut deferred);
                    }
                }
                self.shade_indirect(deferred, &mut out);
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

    /// The point of face `id` that sample pixel `(i, j)` shows: where its
    /// ray meets the face's plane, moved onto the face's polygon when it
    /// lies outside every polygon of that plane. (A pixel centre on the
    /// edge where two faces meet can be given to one whose plane the ray
    /// meets a hair past it, by rounding or the coverage rule: on a floor
    /// beyond the wall it meets, a point the lights do not reach and the
    /// gather sees nothing from; the shipped emissive room's two bottom
    /// corners were black in exact mode. A point inside a coplanar
    /// neighbour is left as it is: the plane's light is continuous there.)
    fn face_point(&self, id: u32, (i, j): (u32, u32)) -> Option<DVec3> {
        let surfaces = self.job.surfaces;
        let s = &surfaces[id as usize];
        let p = ray_surface(self.job.camera.eye(), self.view.pixel_ray(i, j), s)?;
        let on_plane = inside(s, p)
            || self
                .planes
                .faces(self.planes.of(id))
                .iter()
                .any(|&f| inside(&surfaces[f as usize], p));
        Some(if on_plane {
            p
        } else {
            scanlux_geom::nearest_in_convex(&s.vertices, s.plane.normal, p)
        })
    }

    /// The raster hit `(raw, attrs)` at sample pixel `(i, j)`, strip
    /// output index `k`: an emitter's luminance, or a Gouraud pixel under
    /// its interpolated E (× the texture's ρ there), goes into `out[k]` as
    /// it is (with interreflection a Gouraud pixel goes to `deferred` for
    /// its indirect light); a pixel to shade exactly joins its raster id's
    /// group with its point on the face (an edge-on face's sliver takes E =
    /// 0).
    fn place(
        &self,
        (raw, attrs): (u32, crate::shading::Irradiance),
        (i, j): (u32, u32),
        k: usize,
        out: &mut [ShadedPixel],
        groups: &mut Groups,
        deferred: &mut Deferred,
    ) {
        let job = self.job;
        let ambient = job.settings.ambient;
        let flagged = raw & EXACT_FLAG != 0;
        let id = if flagged {
            self.exact_tris[(raw & !EXACT_FLAG) as usize].0
        } else {
            raw
        };
        if id >= job.surfaces.len() as u32 {
            out[k] = ([attrs[0], attrs[1], attrs[2]], 0.0, Some(id));
            return;
        }
        let s = &job.surfaces[id as usize];
        if job.settings.shading == Shading::Gouraud && !flagged {
            // With interreflection the interpolated E is the direct light
            // alone; the indirect is added per plane and block like exact
            // pixels' ([`Self::shade_indirect`]).
            if job.indirect.is_some()
                && let Some(p) = self.face_point(id, (i, j))
            {
                let point = Point {
                    face: id,
                    pixel: (i, j),
                    p,
                    direct: attrs,
                };
                deferred.push((self.planes.of(id), k, point));
                return;
            }
            // A texture's ρ(uv) at the pixel's point on the face, under the
            // interpolated E.
            let rho = match &s.texture {
                Some(_) => self.face_point(id, (i, j)).map_or(s.rho, |p| s.rho_at(p)),
                None => s.rho,
            };
            let (l, lux) = surface_pixel(rho, &attrs, ambient);
            out[k] = (l, lux, Some(id));
            return;
        }
        if flagged {
            self.exact_pixels
                .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        match self.face_point(id, (i, j)) {
            Some(p) => match groups.iter_mut().find(|g| g.0 == raw) {
                Some(g) => g.1.push((k, (i, j), p)),
                None => groups.push((raw, vec![(k, (i, j), p)])),
            },
            // Edge-on face: the rasteriser drew a sliver.
            None => {
                let (l, lux) = surface_pixel(s.rho, &[0.0; 4], ambient);
                out[k] = (l, lux, Some(id));
            }
        }
    }

    /// Shades each group's points exactly into `out`: the points of one
    /// tile on one face (or one exact Gouraud triangle) share one region
    /// query per light, and lights known dark or unoccluded over a flagged
    /// triangle skip their shadow queries. With interreflection the points
    /// and their direct light go to `deferred` instead, for
    /// [`Self::shade_indirect`].
    fn shade_groups(&self, groups: &Groups, out: &mut [ShadedPixel], deferred: &mut Deferred) {
        let job = self.job;
        let eye = job.camera.eye();
        for (raw, pixels) in groups {
            if pixels.is_empty() {
                continue;
            }
            // `known` is empty for exact-mode faces.
            let (id, known): (u32, &[RegionShadow]) = if raw & EXACT_FLAG != 0 {
                let (face, known) = &self.exact_tris[(raw & !EXACT_FLAG) as usize];
                (*face, known)
            } else {
                (*raw, &[])
            };
            let s = &job.surfaces[id as usize];
            let n = normal_toward(s, eye);
            let points: Vec<DVec3> = pixels.iter().map(|&(_, _, p)| p).collect();
            let values = irradiance_region(
                job.lights,
                &points,
                n,
                id,
                known,
                self.skip.as_ref(),
                self.counter,
            );
            for (&(k, pixel, p), direct) in pixels.iter().zip(values) {
                if job.indirect.is_some() {
                    let point = Point {
                        face: id,
                        pixel,
                        p,
                        direct,
                    };
                    deferred.push((self.planes.of(id), k, point));
                } else {
                    let (l, lux) = surface_pixel(s.rho_at(p), &direct, job.settings.ambient);
                    out[k] = (l, lux, Some(id));
                }
            }
        }
    }

    /// Adds the indirect light to a strip's `deferred` points and shades
    /// them into `out`: per plane and block of the image's grid of
    /// [`INDIRECT_BLOCK`] samples (the strip is one row of blocks),
    /// gathered or interpolated ([`indirect_fill`](super::indirect_fill)).
    fn shade_indirect(&self, mut deferred: Deferred, out: &mut [ShadedPixel]) {
        let job = self.job;
        let Some(indirect) = job.indirect else {
            return;
        };
        let eye = job.camera.eye();
        let tolerance = job.settings.indirect_interpolation;
        let b = INDIRECT_BLOCK as u32;
        let block = |pixel: (u32, u32)| pixel.0 / b;
        // Stable: each group keeps the order its points were shaded in.
        deferred.sort_by_key(|(plane, _, pt)| (block(pt.pixel), *plane));
        for group in deferred.chunk_by(|a, b| (block(a.2.pixel), a.0) == (block(b.2.pixel), b.0)) {
            let plane = PlaneView {
                surfaces: job.surfaces,
                faces: self.planes.faces(group[0].0),
                eye,
                view: self.view,
                indirect,
                lights: job.lights,
                counter: self.counter,
            };
            let (bi, bj) = (group[0].2.pixel.0 / b, group[0].2.pixel.1 / b);
            let bounds = [
                bi * b,
                bj * b,
                ((bi + 1) * b).min(self.view.width()) - 1,
                ((bj + 1) * b).min(self.view.height()) - 1,
            ];
            let points: Vec<Point> = group.iter().map(|d| d.2).collect();
            let (values, count) = fill(&points, bounds, tolerance, &plane);
            self.fills.add(count);
            for (&(_, k, pt), rgb) in group.iter().zip(values) {
                let s = &job.surfaces[pt.face as usize];
                let e = plus_indirect(pt.direct, rgb);
                let (l, lux) = surface_pixel(s.rho_at(pt.p), &e, job.settings.ambient);
                out[k] = (l, lux, Some(pt.face));
            }
        }
    }
}

/// One plane's faces as [`fill`] reaches them: through the camera's pixel
/// rays, the solution's gather and the lights' exact direct light (point
/// queries, the same for any tile) on the side the camera sees.
struct PlaneView<'a> {
    surfaces: &'a [crate::shading::Surface],
    faces: &'a [u32],
    eye: DVec3,
    view: &'a Camera,
    indirect: &'a dyn crate::shading::Indirect,
    lights: &'a dyn crate::shading::LightField,
    counter: &'a EvalCounter,
}

impl PlaneAccess for PlaneView<'_> {
    fn locate(&self, (i, j): (u32, u32)) -> Option<(u32, DVec3)> {
        let first = &self.surfaces[*self.faces.first()? as usize];
        // One plane: the ray meets every face's plane at the same point.
        let p = ray_surface(self.eye, self.view.pixel_ray(i, j), first)?;
        self.faces
            .iter()
            .find(|&&f| inside(&self.surfaces[f as usize], p))
            .map(|&f| (f, p))
    }

    fn gather(&self, face: u32, p: DVec3) -> [f64; 3] {
        let s = &self.surfaces[face as usize];
        self.indirect.indirect(face, p, normal_toward(s, self.eye))
    }

    fn direct(&self, face: u32, p: DVec3) -> [f64; 3] {
        let s = &self.surfaces[face as usize];
        let n = normal_toward(s, self.eye);
        let e = irradiance(self.lights, p, n, Some(face), self.counter);
        [e[0], e[1], e[2]]
    }
}

/// Is `p` (on `s`'s plane) inside `s`'s polygon or on its edge?
fn inside(s: &crate::shading::Surface, p: DVec3) -> bool {
    scanlux_geom::in_convex(&s.vertices, s.plane.normal, p)
}
