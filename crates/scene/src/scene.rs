//! The validated scene model and its loader.

use std::path::{Path, PathBuf};

use scanlux_geom::{Bounds3, DVec3};
use scanlux_photometry::Light;

use crate::camera::Camera;
use crate::coplanar::remove_covered_faces;
use crate::dedup::remove_duplicate_faces;
use crate::error::{Loaded, SceneError};
use crate::file::{SceneFile, Source};
use crate::geometry::Geometry;
use crate::light::SceneLight;
use crate::light_checks::check_light_tables;
use crate::limits::{MAX_SCENE_FILE_BYTES, read_capped};
use crate::mesh::{Face, Material, Mesh};
use crate::render_settings::{RenderSettings, render_settings};
use crate::scene_camera::{camera, gltf_camera};
use crate::texture::{MaterialPbr, Texture};

mod load;

use load::{
    emissive_luminance, emissive_sources, geometry_options, load_geometry, metres_per_unit,
    pbr_by_material, scene_lights, warn_if_no_faces,
};

/// A validated scene: geometry in world metres, materials, lights, camera and
/// render settings. Nothing downstream needs to re-check it.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene file.
    pub path: PathBuf,
    /// The geometry file (resolved).
    pub geometry_path: PathBuf,
    /// Metres per model unit applied to the geometry.
    pub scale: f64,
    /// Meshes of planar convex polygons, world metres.
    pub meshes: Vec<Mesh>,
    /// Materials; polygons index them.
    pub materials: Vec<Material>,
    /// glTF metallic-roughness parameters per material id (None: the
    /// material did not come from a glTF, or is the grey default).
    pub material_pbr: Vec<Option<MaterialPbr>>,
    /// Base-colour textures (glTF); [`MaterialPbr::texture`] indexes them.
    pub textures: Vec<Texture>,
    /// Lights of the scene file, then those of the glTF, then the emissive
    /// faces made sources.
    pub lights: Vec<SceneLight>,
    /// `[scene] emissive_luminance` (cd/m² per unit of glTF emissive), if
    /// given: emissive faces are area sources (module `emissive`).
    pub emissive_luminance: Option<f64>,
    /// The camera.
    pub camera: Camera,
    /// Render settings.
    pub render: RenderSettings,
}

impl Scene {
    /// Loads and validates a scene file and everything it refers to.
    pub fn load(path: impl AsRef<Path>) -> Result<Loaded<Scene>, SceneError> {
        let path = path.as_ref();
        let bytes = read_capped(path, MAX_SCENE_FILE_BYTES, "scene file")?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let src = Source {
                path,
                text: std::str::from_utf8(&e.as_bytes()[..at]).unwrap_or(""),
            };
            src.invalid(
                at..at,
                "the scene file is not UTF-8 text",
                "save it as UTF-8 (TOML files must be UTF-8)",
            )
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Loads a scene from scene-file text; `path` names the file for
    /// messages and is the base for relative paths.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Loaded<Scene>, SceneError> {
        let src = Source { path, text };
        let file: SceneFile = src.parse()?;
        let mut warnings = Vec::new();
        let scale = metres_per_unit(&src, &file)?;
        let render = render_settings(&src, &file)?;
        check_light_tables(&src, &file, &mut warnings)?;
        let geometry_path = src.resolve(file.scene.geometry.get_ref());
        let emissive_luminance = emissive_luminance(&src, &file)?;
        let options = geometry_options(&src, &file, &geometry_path, emissive_luminance)?;
        let mut geometry = load_geometry(&geometry_path, scale, &options, &mut warnings)?;
        let mut lights = scene_lights(&src, &file, &geometry_path, &geometry, &mut warnings)?;
        remove_duplicate_faces(&geometry_path, &mut geometry.meshes, &mut warnings);
        remove_covered_faces(&geometry_path, &mut geometry.meshes, &mut warnings);
        if let Some(scale) = emissive_luminance {
            let emitting = emissive_sources(
                &geometry_path,
                &mut geometry,
                scale,
                lights.len(),
                &mut warnings,
            )?;
            lights.extend(emitting);
        }
        if lights.is_empty() {
            return Err(SceneError::NoLights {
                path: path.to_path_buf(),
            });
        }
        let Geometry {
            meshes,
            materials,
            cameras,
            textures,
            material_pbr,
            ..
        } = geometry;
        let material_pbr = pbr_by_material(material_pbr, materials.len());
        warn_if_no_faces(&geometry_path, &meshes, &mut warnings);
        let geometry_bounds = meshes
            .iter()
            .fold(Bounds3::EMPTY, |b, m| b.union(m.bounds()));
        let gltf_camera = gltf_camera(&src, &file, &geometry_path, &cameras, &mut warnings)?;
        let camera = camera(
            &src,
            &file,
            gltf_camera,
            geometry_bounds,
            lights_bounds(geometry_bounds, &lights),
        )?;
        let scene = Scene {
            path: path.to_path_buf(),
            geometry_path,
            scale,
            meshes,
            materials,
            material_pbr,
            textures,
            lights,
            emissive_luminance,
            camera,
            render,
        };
        Ok(Loaded {
            value: scene,
            warnings,
        })
    }

    /// World-space bounds of all faces, metres (empty when there are none).
    pub fn bounds(&self) -> Bounds3 {
        self.meshes
            .iter()
            .fold(Bounds3::EMPTY, |b, m| b.union(m.bounds()))
    }

    /// Bounds of what the renderer draws, metres: the faces and the area
    /// lights' polygons. [`Camera::clip_range`] of it is the render's clip
    /// range (the one `info` reports).
    pub fn drawn_bounds(&self) -> Bounds3 {
        self.lights
            .iter()
            .fold(self.bounds(), |b, l| match &l.light {
                Light::Area(a) => a.vertices().iter().fold(b, |b, &v| b.include(v)),
                _ => b,
            })
    }

    /// Every face in world space with its id, material and vertices: meshes
    /// in order, polygons in order; the id is the position in this sequence.
    pub fn faces(&self) -> impl Iterator<Item = Face<'_>> + '_ {
        self.meshes
            .iter()
            .enumerate()
            .flat_map(move |(mi, m)| m.polygons.iter().map(move |p| (mi, m, p)))
            .enumerate()
            .map(move |(id, (mi, m, p))| Face {
                id: id as u32,
                mesh: mi,
                polygon: p,
                positions: &m.positions,
                material: &self.materials[p.material as usize],
            })
    }

    /// The base-colour texture of a face's material, if it has one and the
    /// face's mesh has the texture coordinates it reads.
    pub fn face_texture(&self, face: &Face<'_>) -> Option<&Texture> {
        self.textures.get(self.face_texture_id(face)? as usize)
    }

    /// The index in [`Scene::textures`] of [`Scene::face_texture`].
    pub fn face_texture_id(&self, face: &Face<'_>) -> Option<u32> {
        self.meshes[face.mesh].uvs.as_ref()?;
        self.material_pbr[face.polygon.material as usize]
            .as_ref()?
            .texture
            .filter(|&id| (id as usize) < self.textures.len())
    }

    /// The texture coordinates of a face's vertices, in winding order
    /// (None: the face's mesh has none).
    pub fn face_uvs(&self, face: &Face<'_>) -> Option<Vec<[f64; 2]>> {
        let uvs = self.meshes[face.mesh].uvs.as_ref()?;
        Some(
            face.polygon
                .indices
                .iter()
                .map(|&i| uvs[i as usize])
                .collect(),
        )
    }

    /// The face's ρ averaged over its area: with a texture, its exact mean
    /// over the face ([`Texture::mean_over_polygon`]); otherwise (or for a
    /// face of no area) the material's ρ.
    pub fn face_mean_rho(&self, face: &Face<'_>) -> [f64; 3] {
        let (Some(t), Some(uv)) = (self.face_texture(face), self.face_uvs(face)) else {
            return face.rho();
        };
        t.mean_over_polygon(&face.vertex_vec(), &uv)
            .unwrap_or_else(|| face.rho())
    }

    /// Number of faces (= one past the largest face id).
    pub fn face_count(&self) -> usize {
        self.meshes.iter().map(|m| m.polygons.len()).sum()
    }

    /// The face polygons as vertex lists, index = face id (the input of the
    /// visibility crate's occluder set).
    pub fn face_polygons(&self) -> Vec<Vec<DVec3>> {
        self.faces().map(|f| f.vertex_vec()).collect()
    }

    /// Number of vertices over all meshes.
    pub(crate) fn vertex_count(&self) -> usize {
        self.meshes.iter().map(|m| m.positions.len()).sum()
    }
}

/// `b` grown by every light with a position (points, segment ends, polygon
/// vertices).
pub(crate) fn lights_bounds(mut b: Bounds3, lights: &[SceneLight]) -> Bounds3 {
    for l in lights {
        match &l.light {
            Light::Point(p) => b = b.include(p.position()),
            Light::Linear(s) => b = b.include(s.a()).include(s.b()),
            Light::Area(a) => {
                for &v in a.vertices() {
                    b = b.include(v);
                }
            }
            Light::Directional(_) => {}
        }
    }
    b
}
