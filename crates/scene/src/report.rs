//! `SceneReport`: what `scanlux info` prints, as text (Display) or JSON
//! (serde).

use std::fmt;

use serde::Serialize;

use scanlux_geom::DVec3;
use scanlux_photometry::Light;

use crate::error::{LoadWarning, Loaded};
use crate::light::{LightOrigin, PhotometricSummary};
use crate::num::{Fixed, Num};
use crate::render_settings::{Exposure, RenderSettings};
use crate::scene::Scene;
use crate::texture::{Sampler, UvTransform};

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
        let b = scene.bounds();
        let mut material_faces = vec![0usize; scene.materials.len()];
        let mut area = 0.0;
        for f in scene.faces() {
            material_faces[f.polygon.material as usize] += 1;
            area += scanlux_geom::area(&f.vertex_vec());
        }
        let lights: Vec<LightReport> = scene
            .lights
            .iter()
            .map(|l| {
                let (direction, illuminance_lux, size) = match &l.light {
                    Light::Point(p) => (Some(arr(p.axis())), None, None),
                    Light::Linear(s) => (None, None, Some(s.length())),
                    Light::Area(a) => (None, None, Some(a.area())),
                    Light::Directional(d) => {
                        (Some(arr(d.direction())), Some(d.normal_illuminance()), None)
                    }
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
            })
            .collect();
        let c = &scene.camera;
        let (near, far) = c.clip_range(scene.drawn_bounds());
        Self {
            scene: scene.path.display().to_string(),
            geometry: GeometryReport {
                file: scene.geometry_path.display().to_string(),
                scale: scene.scale,
                meshes: scene.meshes.len(),
                faces: scene.face_count(),
                vertices: scene.vertex_count(),
                bounds_min: (!b.is_empty()).then(|| arr(b.min)),
                bounds_max: (!b.is_empty()).then(|| arr(b.max)),
                area_m2: area,
            },
            materials: scene
                .materials
                .iter()
                .enumerate()
                .map(|(i, m)| MaterialReport {
                    id: i as u32,
                    name: m.name.clone(),
                    rho: m.rho,
                    faces: material_faces[i],
                    pbr: scene
                        .material_pbr
                        .get(i)
                        .cloned()
                        .flatten()
                        .map(|p| PbrReport {
                            base_color: p.base_color,
                            metallic: p.metallic,
                            roughness: p.roughness,
                            emissive: p.emissive,
                            source_luminance: scene
                                .emissive_luminance
                                .filter(|_| p.emissive.iter().any(|&e| e > 0.0))
                                .map(|l| l * scanlux_photometry::luminance(p.emissive)),
                            texture: p.texture.and_then(|t| scene.textures.get(t as usize)).map(
                                |t| TextureReport {
                                    name: t.name.clone(),
                                    width: t.width,
                                    height: t.height,
                                    tex_coord: t.tex_coord,
                                    sampler: t.sampler,
                                    transform: t.transform,
                                    mean_rho: t.mean(),
                                },
                            ),
                        }),
                })
                .collect(),
            total_flux_lm: lights.iter().filter_map(|l| l.flux_lm).sum(),
            lights,
            camera: CameraReport {
                eye: arr(c.eye()),
                look_at: arr(c.look_at()),
                up: arr(c.up_given()),
                fov_y_deg: c.fov_y_deg(),
                width: c.width(),
                height: c.height(),
                near,
                far,
            },
            render: scene.render,
            warnings: warnings.to_vec(),
        }
    }

    /// The report of a [`Loaded`] scene.
    pub fn from_loaded(loaded: &Loaded<Scene>) -> Self {
        Self::new(&loaded.value, &loaded.warnings)
    }
}

struct V3([f64; 3]);

impl fmt::Display for V3 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `+ 0.0` turns −0 into +0, so an axis prints as (0.000, -1.000, 0.000).
        let [x, y, z] = self.0.map(|c| c + 0.0);
        write!(f, "({}, {}, {})", Fixed(x, 3), Fixed(y, 3), Fixed(z, 3))
    }
}

impl fmt::Display for SceneReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let g = &self.geometry;
        writeln!(f, "scene     {}", self.scene)?;
        writeln!(
            f,
            "geometry  {} (scale {} m per unit)",
            g.file,
            Num(g.scale)
        )?;
        writeln!(
            f,
            "          {} meshes, {} faces, {} vertices, {} m² of surface",
            g.meshes,
            g.faces,
            g.vertices,
            Fixed(g.area_m2, 3)
        )?;
        match (g.bounds_min, g.bounds_max) {
            (Some(lo), Some(hi)) => {
                let size = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
                writeln!(
                    f,
                    "          bounds {} .. {} m, size {} × {} × {} m",
                    V3(lo),
                    V3(hi),
                    Fixed(size[0], 3),
                    Fixed(size[1], 3),
                    Fixed(size[2], 3)
                )?;
            }
            _ => writeln!(f, "          bounds: empty (no faces)")?,
        }
        writeln!(f, "materials {}", self.materials.len())?;
        for m in &self.materials {
            writeln!(
                f,
                "  [{}] {:<20} ρ = {}  {} faces",
                m.id,
                m.name,
                V3(m.rho),
                m.faces
            )?;
            if let Some(p) = &m.pbr {
                write!(
                    f,
                    "      baseColor {}, metallic {:.3}, roughness {:.3} (ρ = baseColor·(1 − metallic))",
                    V3(p.base_color),
                    p.metallic,
                    p.roughness
                )?;
                if p.emissive.iter().any(|&e| e > 0.0) {
                    write!(f, ", emissive {}", V3(p.emissive))?;
                    match p.source_luminance {
                        Some(l) => write!(f, " (faces are area sources of {} cd/m²)", Fixed(l, 1))?,
                        None => write!(f, " (not a light source)")?,
                    }
                }
                writeln!(f)?;
                if let Some(t) = &p.texture {
                    writeln!(
                        f,
                        "      texture {} {}×{} TEXCOORD_{}, mean ρ {}, wrap {:?}/{:?}, filter {:?}",
                        t.name,
                        t.width,
                        t.height,
                        t.tex_coord,
                        V3(t.mean_rho),
                        t.sampler.wrap_s,
                        t.sampler.wrap_t,
                        t.sampler.mag_filter
                    )?;
                }
            }
        }
        writeln!(
            f,
            "lights    {} (total flux {} lm)",
            self.lights.len(),
            Fixed(self.total_flux_lm, 1)
        )?;
        for l in &self.lights {
            let origin = match &l.origin {
                LightOrigin::SceneFile { line, .. } => format!("scene file line {line}"),
                LightOrigin::Gltf { node, .. } => format!("glTF node {node}"),
                LightOrigin::Emissive { mesh, face, .. } => {
                    format!("emissive face {face} of mesh \"{mesh}\"")
                }
            };
            write!(f, "  {:<12} {:<11}", l.name, l.kind)?;
            if let Some(p) = l.position {
                write!(f, " at {}", V3(p))?;
            }
            match (l.kind.as_str(), l.direction) {
                ("directional", Some(d)) => write!(f, " travelling {}", V3(d))?,
                (_, Some(d)) => write!(f, " axis {}", V3(d))?,
                _ => {}
            }
            match (l.flux_lm, l.illuminance_lux) {
                (Some(flux), _) => write!(f, "  {} lm", Fixed(flux, 1))?,
                (None, Some(e)) => write!(f, "  {} lx", Fixed(e, 1))?,
                _ => {}
            }
            writeln!(f, "  [{origin}]")?;
            if let Some(d) = &l.distribution {
                writeln!(f, "               distribution {d}")?;
            }
            if let Some(p) = &l.photometric {
                let lamps = p
                    .header_lumens
                    .map_or("absolute photometry".to_owned(), |h| {
                        format!("{} lm lamps", Fixed(h, 1))
                    });
                write!(
                    f,
                    "               file {} ({}, type {:?}): header {lamps}",
                    p.file.display(),
                    p.version,
                    p.photometric_type
                )?;
                if let Some(lum) = p.header_luminaire_lumens {
                    write!(f, ", {} lm luminaire", Fixed(lum, 1))?;
                }
                write!(f, "; table flux {} lm", Fixed(p.table_flux_lm, 1))?;
                if p.multiplier != 1.0 {
                    write!(f, ", × {} (intensity)", Num(p.multiplier))?;
                }
                if let Some(t) = p.tilt_factor {
                    write!(f, ", × {} (tilt)", Fixed(t, 3))?;
                }
                writeln!(f)?;
            }
            if l.color != [1.0; 3] {
                writeln!(f, "               color {}", V3(l.color))?;
            }
        }
        let c = &self.camera;
        writeln!(
            f,
            "camera    eye {} looking at {} up {}",
            V3(c.eye),
            V3(c.look_at),
            V3(c.up)
        )?;
        writeln!(
            f,
            "          fov_y {}°, {}×{} px, clip {:.3e}..{} m",
            Num(c.fov_y_deg),
            c.width,
            c.height,
            c.near,
            Fixed(c.far, 3)
        )?;
        let r = &self.render;
        writeln!(
            f,
            "render    shading {:?}, tolerance {}, exposure {}, ambient {} lx",
            r.shading,
            Num(r.tolerance),
            match r.exposure {
                Exposure::Auto => "Auto".to_owned(),
                Exposure::Luminance(l) => format!("Luminance({})", Num(l)),
            },
            Num(r.ambient_lux)
        )?;
        if self.warnings.is_empty() {
            writeln!(f, "warnings  none")?;
        } else {
            writeln!(f, "warnings  {}", self.warnings.len())?;
            for w in &self.warnings {
                writeln!(f, "  warning: {w}")?;
            }
        }
        Ok(())
    }
}
