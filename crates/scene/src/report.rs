//! `SceneReport`: what `scanlux info` prints, as text (Display, in
//! `report/text.rs`) or JSON (serde).

use serde::Serialize;

use scanlux_geom::DVec3;
use scanlux_photometry::Light;

use crate::error::{LoadWarning, Loaded};
use crate::light::{LightOrigin, PhotometricSummary, SceneLight};
use crate::render_settings::RenderSettings;
use crate::scene::Scene;
use crate::texture::{Sampler, Texture, UvTransform};

mod text;

/// Geometry counts and bounds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GeometryReport {
    /// The geometry file.
    pub file: String,
    /// Metres per model unit applied.
    pub scale: f64,
    /// Number of meshes.
    pub meshes: usize,
    /// Number of faces (planar convex polygons after validation).
    pub faces: usize,
    /// Number of vertices.
    pub vertices: usize,
    /// Bounds minimum corner, metres (None: no faces).
    pub bounds_min: Option<[f64; 3]>,
    /// Bounds maximum corner, metres.
    pub bounds_max: Option<[f64; 3]>,
    /// Total face area, m².
    pub area_m2: f64,
}

/// One material and how many faces use it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MaterialReport {
    /// Material id.
    pub id: u32,
    /// Name.
    pub name: String,
    /// Diffuse reflectance (linear RGB).
    pub rho: [f64; 3],
    /// Faces using it.
    pub faces: usize,
    /// glTF metallic-roughness parameters (None: not from a glTF).
    pub pbr: Option<PbrReport>,
}

/// A glTF material's parameters and base-colour texture, as `info` shows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PbrReport {
    /// `baseColorFactor` RGB.
    pub base_color: [f64; 3],
    /// `metallicFactor` (ρ = baseColor·(1 − metallic)).
    pub metallic: f64,
    /// `roughnessFactor` (not used by the diffuse model).
    pub roughness: f64,
    /// `emissiveFactor` × emissive strength.
    pub emissive: [f64; 3],
    /// With `[scene] emissive_luminance` and a non-zero emissive: the
    /// luminance of the area sources its faces became, cd/m² (None: its
    /// faces do not emit).
    pub source_luminance: Option<f64>,
    /// The base-colour texture.
    pub texture: Option<TextureReport>,
}

/// One base-colour texture.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TextureReport {
    /// Image name or URI.
    pub name: String,
    /// Width, texels.
    pub width: u32,
    /// Height, texels.
    pub height: u32,
    /// The TEXCOORD set read.
    pub tex_coord: u32,
    /// Wrap and filters.
    pub sampler: Sampler,
    /// KHR_texture_transform.
    pub transform: UvTransform,
    /// Mean ρ over the image (linear RGB, factor and metallic applied).
    pub mean_rho: [f64; 3],
}

/// One light.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LightReport {
    /// Label.
    pub name: String,
    /// `point`, `linear`, `area`, `directional`.
    pub kind: String,
    /// Where it was defined.
    pub origin: LightOrigin,
    /// Position (point), midpoint (linear), centroid (area), metres.
    pub position: Option<[f64; 3]>,
    /// Axis (point, θ = 0) or direction of travel (directional).
    pub direction: Option<[f64; 3]>,
    /// The distribution (point lights).
    pub distribution: Option<String>,
    /// Total flux, lm (None: directional).
    pub flux_lm: Option<f64>,
    /// Illuminance on a plane facing a directional light, lux.
    pub illuminance_lux: Option<f64>,
    /// Length (linear, m) or area (area, m²).
    pub size: Option<f64>,
    /// Image tint.
    pub color: [f64; 3],
    /// Photometric file header and table flux.
    pub photometric: Option<PhotometricSummary>,
}

/// The camera as used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CameraReport {
    /// Eye, metres.
    pub eye: [f64; 3],
    /// Look-at point, metres.
    pub look_at: [f64; 3],
    /// Up hint.
    pub up: [f64; 3],
    /// Vertical field of view, degrees.
    pub fov_y_deg: f64,
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Near clip distance the renderer uses, m ([`crate::Camera::clip_range`]).
    pub near: f64,
    /// Far clip distance the renderer uses, m.
    pub far: f64,
}

/// Everything `scanlux info` shows about a loaded scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneReport {
    /// The scene file.
    pub scene: String,
    /// Geometry.
    pub geometry: GeometryReport,
    /// Materials.
    pub materials: Vec<MaterialReport>,
    /// Lights.
    pub lights: Vec<LightReport>,
    /// Sum of the lights' flux, lm (directional lights excluded).
    pub total_flux_lm: f64,
    /// Camera.
    pub camera: CameraReport,
    /// Render settings.
    pub render: RenderSettings,
    /// All load warnings.
    pub warnings: Vec<LoadWarning>,
}

fn arr(v: DVec3) -> [f64; 3] {
    v.to_array()
}

impl SceneReport {
    /// The report of a loaded scene and its warnings.
    pub fn new(scene: &Scene, warnings: &[LoadWarning]) -> Self {
        let (material_faces, area) = faces_per_material(scene);
        let lights: Vec<LightReport> = scene.lights.iter().map(light_report).collect();
        Self {
            scene: scene.path.display().to_string(),
            geometry: geometry_report(scene, area),
            materials: scene
                .materials
                .iter()
                .enumerate()
                .map(|(i, m)| MaterialReport {
                    id: i as u32,
                    name: m.name.clone(),
                    rho: m.rho,
                    faces: material_faces[i],
                    pbr: pbr_report(scene, i),
                })
                .collect(),
            total_flux_lm: lights.iter().filter_map(|l| l.flux_lm).sum(),
            lights,
            camera: camera_report(scene),
            render: scene.render,
            warnings: warnings.to_vec(),
        }
    }

    /// The report of a [`Loaded`] scene.
    pub fn from_loaded(loaded: &Loaded<Scene>) -> Self {
        Self::new(&loaded.value, &loaded.warnings)
    }
}

/// The number of faces of each material (by id) and the total face area,
/// m².
fn faces_per_material(scene: &Scene) -> (Vec<usize>, f64) {
    let mut material_faces = vec![0usize; scene.materials.len()];
    let mut area = 0.0;
    for f in scene.faces() {
        material_faces[f.polygon.material as usize] += 1;
        area += scanlux_geom::area(&f.vertex_vec());
    }
    (material_faces, area)
}

/// The geometry's file, scale, counts and bounds, with its total face area
/// `area_m2` (m²).
fn geometry_report(scene: &Scene, area_m2: f64) -> GeometryReport {
    let b = scene.bounds();
    GeometryReport {
        file: scene.geometry_path.display().to_string(),
        scale: scene.scale,
        meshes: scene.meshes.len(),
        faces: scene.face_count(),
        vertices: scene.vertex_count(),
        bounds_min: (!b.is_empty()).then(|| arr(b.min)),
        bounds_max: (!b.is_empty()).then(|| arr(b.max)),
        area_m2,
    }
}

/// One light's report: its place, direction, flux or illuminance and size
/// by kind, with its label, origin, distribution, tint and file summary.
fn light_report(l: &SceneLight) -> LightReport {
    let (direction, illuminance_lux, size) = match &l.light {
        Light::Point(p) => (Some(arr(p.axis())), None, None),
        Light::Linear(s) => (None, None, Some(s.length())),
        Light::Area(a) => (None, None, Some(a.area())),
        Light::Directional(d) => (Some(arr(d.direction())), Some(d.normal_illuminance()), None),
    };
    LightReport {
        name: l.name.clone(),
        kind: l.kind().to_owned(),
        origin: l.origin.clone(),
        position: l.position().map(arr),
        direction,
        distribution: l.distribution.clone(),
        flux_lm: l.light.flux(),
        illuminance_lux,
        size,
        color: l.color,
        photometric: l.photometric.clone(),
    }
}

/// Material `i`'s glTF parameters and base-colour texture, with the
/// luminance (cd/m²) of the area sources its faces became (None: the
/// material has no glTF parameters).
fn pbr_report(scene: &Scene, i: usize) -> Option<PbrReport> {
    let p = scene.material_pbr.get(i)?.as_ref()?;
    Some(PbrReport {
        base_color: p.base_color,
        metallic: p.metallic,
        roughness: p.roughness,
        emissive: p.emissive,
        source_luminance: scene
            .emissive_luminance
            .filter(|_| p.emissive.iter().any(|&e| e > 0.0))
            .map(|l| l * scanlux_photometry::luminance(p.emissive)),
        texture: p
            .texture
            .and_then(|t| scene.textures.get(t as usize))
            .map(texture_report),
    })
}

/// A base-colour texture's name, size, TEXCOORD set, sampler, transform
/// and mean ρ.
fn texture_report(t: &Texture) -> TextureReport {
    TextureReport {
        name: t.name.clone(),
        width: t.width,
        height: t.height,
        tex_coord: t.tex_coord,
        sampler: t.sampler,
        transform: t.transform,
        mean_rho: t.mean(),
    }
}

/// The camera as used, with the clip range (m) the renderer takes for the
/// scene's drawn bounds.
fn camera_report(scene: &Scene) -> CameraReport {
    let c = &scene.camera;
    let (near, far) = c.clip_range(scene.drawn_bounds());
    CameraReport {
        eye: arr(c.eye()),
        look_at: arr(c.look_at()),
        up: arr(c.up_given()),
        fov_y_deg: c.fov_y_deg(),
        width: c.width(),
        height: c.height(),
        near,
        far,
    }
}
