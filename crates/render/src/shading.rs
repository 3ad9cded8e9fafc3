//! Turning what the rasteriser saw into luminance and illuminance.
//!
//! Surfaces are opaque, Lambertian and two-sided: a face's normal is turned
//! toward the camera, and light counts only on that side. The reflected
//! luminance per RGB channel is L = ρ·(Σ_l colour_l·E_l + ambient)/π (cd/m²),
//! and the illuminance channel is Σ_l E_l + ambient (lux, colours ignored).
//! Area sources are drawn at their own luminance (colour × Ls) and have no
//! illuminance.

use std::f64::consts::PI;
use std::sync::atomic::{AtomicU64, Ordering};

use scanlux_geom::{DVec3, Plane};
pub use scanlux_visibility::{RegionShadow, RegionTest};

use crate::kink::Kink;
use crate::light_skip::{Points, irradiance_skipping};
pub use crate::light_skip::{SkipBudget, SkipCounter};
use crate::surface_texture::FaceTexture;

/// Values carried per vertex in Gouraud mode and computed per pixel in exact
/// mode: the colour-weighted illuminance (R, G, B) and the photometric
/// illuminance, all in lux, without the ambient term.
pub type Irradiance = [f64; 4];

/// The lights of a scene as the pipeline sees them.
pub trait LightField: Sync {
    /// Number of lights.
    fn len(&self) -> usize;
    /// Whether there are no lights.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Linear RGB tint of light `light` (images only).
    fn color(&self, light: usize) -> [f64; 3];
    /// Illuminance (lux) of light `light` at `p` on the front side of unit
    /// normal `n`, with shadows unless they are turned off; `face` is the
    /// surface `p` lies on (which cannot shadow it), if any.
    fn illuminance(&self, light: usize, p: DVec3, n: DVec3, face: Option<u32>) -> f64;
    /// [`LightField::illuminance`] of light `light` at each of `points` (on
    /// surface `face`, unit normal `n`), appended to `out` in order. The
    /// values must be those of `illuminance` bit for bit; an implementation
    /// may share work between the points (neighbouring pixels of one face).
    fn illuminance_region(
        &self,
        light: usize,
        face: u32,
        n: DVec3,
        points: &[DVec3],
        out: &mut Vec<f64>,
    ) {
        out.extend(
            points
                .iter()
                .map(|&p| self.illuminance(light, p, n, Some(face))),
        );
    }
    /// [`LightField::illuminance_region`] given `unshadowed[i]`, the value
    /// [`LightField::unshadowed`] returns at `points[i]`: the same values
    /// bit for bit. An implementation may take it as the value where the
    /// whole light is seen and its shadowed illuminance is that same closed
    /// form (point and directional lights), instead of evaluating it again.
    fn illuminance_region_bounded(
        &self,
        light: usize,
        face: u32,
        n: DVec3,
        points: &[DVec3],
        unshadowed: &[f64],
        out: &mut Vec<f64>,
    ) {
        let _ = unshadowed;
        self.illuminance_region(light, face, n, points, out);
    }
    /// Surfaces across which some light's illuminance has a kink; Gouraud
    /// refinement tests where they cross a triangle.
    fn kinks(&self) -> Vec<Kink> {
        Vec::new()
    }
    /// Whether a shadow of light `light` can fall on the convex polygon
    /// `region` of surface `face` (lit on the side the frame's normals face).
    /// Anything but [`RegionShadow::Partial`] must be certain: Gouraud
    /// interpolates only across regions without shadow boundaries. `within`
    /// is the [`RegionTest::near`] list of an earlier test of this light over
    /// a region of the face that contains `region`, if there was one (the
    /// test may scan it instead of the face's candidates).
    fn region_shadow(
        &self,
        light: usize,
        face: u32,
        region: &[DVec3],
        within: Option<&[u32]>,
    ) -> RegionTest;
    /// Illuminance (lux) of light `light` at `p` (front side of unit normal
    /// `n`) as if nothing occluded it: the closed-form kernel alone.
    fn unshadowed(&self, light: usize, p: DVec3, n: DVec3) -> f64;
}

/// Interreflected light as the pipeline sees it (a radiosity solution).
pub trait Indirect: Sync {
    /// Indirect illuminance (lux, RGB: the lights' colours times the
    /// surfaces' reflectances along the way) at `p` on surface `face`, on
    /// the side of unit normal `n`.
    fn indirect(&self, face: u32, p: DVec3, n: DVec3) -> [f64; 3];
}

/// Weights of linear-sRGB R, G, B in luminance: lux of an RGB illuminance
/// is their weighted sum.
pub use scanlux_photometry::LUMINANCE_WEIGHTS;

/// `e` plus the indirect `rgb` (RGB lux): channel by channel, and the
/// photometric channel its luminance-weighted sum ([`LUMINANCE_WEIGHTS`]).
pub(crate) fn plus_indirect(mut e: Irradiance, rgb: [f64; 3]) -> Irradiance {
    for c in 0..3 {
        e[c] += rgb[c];
        e[3] += LUMINANCE_WEIGHTS[c] * rgb[c];
    }
    e
}

/// A surface of the scene: a planar convex polygon and its reflectance.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// World vertices, metres.
    pub vertices: Vec<DVec3>,
    /// Its plane (normal from the vertex winding).
    pub plane: Plane,
    /// Diffuse reflectance ρ, linear RGB in [0, 1]; for a textured face
    /// the texture's mean over the face
    /// ([`scanlux_scene::Scene::face_mean_rho`]).
    pub rho: [f64; 3],
    /// The face's base-colour texture, if any: images take ρ from it per
    /// pixel sample ([`Surface::rho_at`]).
    pub texture: Option<FaceTexture>,
}

impl Surface {
    /// An untextured surface of reflectance `rho` (linear RGB); `None` when
    /// the polygon has no plane.
    pub fn new(vertices: Vec<DVec3>, rho: [f64; 3]) -> Option<Self> {
        Some(Self {
            plane: Plane::from_polygon(&vertices)?,
            vertices,
            rho,
            texture: None,
        })
    }

    /// ρ (linear RGB) at `p` on the surface: the texture's there, else the
    /// face's uniform ρ.
    pub fn rho_at(&self, p: DVec3) -> [f64; 3] {
        self.texture.as_ref().map_or(self.rho, |t| t.rho_at(p))
    }
}

/// An area source as drawn: its polygon and the luminance it shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Emitter {
    /// World vertices, metres, counter-clockwise seen from the lit side.
    pub vertices: Vec<DVec3>,
    /// Colour × luminance, cd/m² per channel.
    pub luminance: [f64; 3],
}

/// Counts illuminance evaluations (points × lights, those a
/// [`SkipBudget`] left out included) and what the budget left out;
/// thread-safe.
#[derive(Debug, Default)]
pub struct EvalCounter {
    evaluations: AtomicU64,
    /// The (point, light) evaluations left out, and their largest bound.
    pub skips: SkipCounter,
}

impl EvalCounter {
    /// Adds `n`.
    pub fn add(&self, n: u64) {
        self.evaluations.fetch_add(n, Ordering::Relaxed);
    }
    /// The count so far.
    pub fn get(&self) -> u64 {
        self.evaluations.load(Ordering::Relaxed)
    }
}

/// The unit normal of `surface` turned toward `eye`.
pub fn normal_toward(surface: &Surface, eye: DVec3) -> DVec3 {
    if surface.plane.signed_distance_from(surface.vertices[0], eye) >= 0.0 {
        surface.plane.normal
    } else {
        -surface.plane.normal
    }
}

/// The irradiance vector at `p` (on face `face`, normal `n`), lights summed
/// in their order.
pub fn irradiance(
    lights: &dyn LightField,
    p: DVec3,
    n: DVec3,
    face: Option<u32>,
    counter: &EvalCounter,
) -> Irradiance {
    irradiance_known(lights, p, n, face, &[], counter)
}

/// [`irradiance`] at a point of a region of surface `face` over which
/// `known[l]` holds for light `l` (from [`LightField::region_shadow`]; lights
/// beyond `known` are not known): a light known dark adds nothing, one known
/// unoccluded its kernel alone, and only the others run shadow queries. The
/// same values as [`irradiance`] up to rounding. Nothing is left out: its
/// callers are probes, Gouraud vertices (every light known over their
/// triangle) and the error floor's scale (see [`crate::light_skip`]).
pub fn irradiance_known(
    lights: &dyn LightField,
    p: DVec3,
    n: DVec3,
    face: Option<u32>,
    known: &[RegionShadow],
    counter: &EvalCounter,
) -> Irradiance {
    let mut out = [0.0; 4];
    for l in 0..lights.len() {
        let e = match known.get(l) {
            Some(RegionShadow::Dark) => 0.0,
            Some(RegionShadow::Unoccluded) => lights.unshadowed(l, p, n),
            _ => lights.illuminance(l, p, n, face),
        };
        let c = lights.color(l);
        out[0] += c[0] * e;
        out[1] += c[1] * e;
        out[2] += c[2] * e;
        out[3] += e;
    }
    counter.add(lights.len() as u64);
    out
}

/// [`irradiance_known`] at each of `points` on surface `face` (normal `n`),
/// in order, with each light's values found together
/// ([`LightField::illuminance_region`]): the same values bit for bit, since
/// every point sums the same terms in the same light order. With a `skip`
/// budget the lights it allows are left out ([`crate::light_skip`]).
pub fn irradiance_region(
    lights: &dyn LightField,
    points: &[DVec3],
    n: DVec3,
    face: u32,
    known: &[RegionShadow],
    skip: Option<&SkipBudget>,
    counter: &EvalCounter,
) -> Vec<Irradiance> {
    let at = Points { points, n, known };
    if let Some(budget) = skip.filter(|_| !at.all_known(lights.len())) {
        counter.add(lights.len() as u64 * points.len() as u64);
        let mut compute = |l: usize, pts: &[DVec3], u: &[f64], out: &mut Vec<f64>| {
            lights.illuminance_region_bounded(l, face, n, pts, u, out);
        };
        return irradiance_skipping(lights, &at, budget, &counter.skips, &mut compute);
    }
    let mut out = vec![[0.0; 4]; points.len()];
    let mut values = Vec::with_capacity(points.len());
    for l in 0..lights.len() {
        values.clear();
        match known.get(l) {
            Some(RegionShadow::Dark) => values.resize(points.len(), 0.0),
            Some(RegionShadow::Unoccluded) => {
                values.extend(points.iter().map(|&p| lights.unshadowed(l, p, n)));
            }
            _ => lights.illuminance_region(l, face, n, points, &mut values),
        }
        let c = lights.color(l);
        for (o, &e) in out.iter_mut().zip(&values) {
            o[0] += c[0] * e;
            o[1] += c[1] * e;
            o[2] += c[2] * e;
            o[3] += e;
        }
    }
    counter.add(lights.len() as u64 * points.len() as u64);
    out
}

/// Luminance (cd/m², RGB) and illuminance (lux) of a surface point.
pub(crate) fn surface_pixel(rho: [f64; 3], e: &Irradiance, ambient: f64) -> ([f64; 3], f64) {
    (
        [
            rho[0] * (e[0] + ambient) / PI,
            rho[1] * (e[1] + ambient) / PI,
            rho[2] * (e[2] + ambient) / PI,
        ],
        e[3] + ambient,
    )
}

/// Where the ray `eye + t·dir` meets the plane of `surface`, if in front of
/// the eye (distances taken from a vertex, for accuracy far from the origin).
pub(crate) fn ray_surface(eye: DVec3, dir: DVec3, surface: &Surface) -> Option<DVec3> {
    let plane = &surface.plane;
    let denom = plane.normal.dot(dir);
    if denom == 0.0 {
        return None;
    }
    let t = -plane.signed_distance_from(surface.vertices[0], eye) / denom;
    (t > 0.0 && t.is_finite()).then(|| eye + t * dir)
}
