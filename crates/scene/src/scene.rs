//! The validated scene model and its loader.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use scanlux_geom::{Bounds3, DVec3};
use scanlux_photometry::Light;

use crate::camera::{Camera, DEFAULT_FOV_Y_DEG, DEFAULT_HEIGHT, DEFAULT_WIDTH, MAX_IMAGE_SIDE};
use crate::coplanar::remove_covered_faces;
use crate::dedup::remove_duplicate_faces;
use crate::emissive::emissive_lights;
use crate::error::{LoadWarning, Loaded, SceneError, WarningKind};
use crate::file::{DistributionEntry, LightEntry};
use crate::file::{ExposureEntry, SceneFile, Source};
use crate::geometry::{Geometry, GltfCamera, GltfProjection};
use crate::gltf_file::{GeometryOptions, GltfRef, parse_gltf};
use crate::light::{LightOrigin, SceneLight};
use crate::light_gltf::lights_from_gltf;
use crate::light_toml::lights_from_file;
use crate::limits::{
    LONG_CURVE_VALUES, MAX_COORDINATE_M, MAX_GEOMETRY_FILE_BYTES, MAX_LIGHTS,
    MAX_PHOTOMETRY_FILE_BYTES, MAX_PIXELS, MAX_SCENE_FILE_BYTES, check_readable_capped,
    read_capped,
};
use crate::mesh::{Face, Material, Mesh};
use crate::num::{Num, Num3};
use crate::obj::parse_obj;
use crate::texture::{MaterialPbr, Texture};

/// Default relative tolerance of adaptive Gouraud refinement.
pub const DEFAULT_TOLERANCE: f64 = 0.01;

/// How images are shaded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shading {
    /// Exact vertex illuminance, adaptive subdivision, Gouraud interpolation.
    Gouraud,
    /// Exact illuminance at the surface point behind every pixel centre.
    Exact,
}

/// How luminance maps to white.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Exposure {
    /// Chosen from the image.
    Auto,
    /// This luminance (cd/m²) maps to white.
    Luminance(f64),
}

/// The `[render]` section, validated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RenderSettings {
    /// `gouraud` (default) or `exact`.
    pub shading: Shading,
    /// Relative illuminance error adaptive refinement aims for, in (0, 1)
    /// ([`RenderSettings::tolerance_is_valid`]).
    pub tolerance: f64,
    /// `auto` (default) or a luminance in cd/m².
    pub exposure: Exposure,
    /// Constant ambient illuminance added everywhere, lux (≥ 0; default 0):
    /// an explicit extra for direct-only runs.
    pub ambient_lux: f64,
    /// Diffuse interreflection between the surfaces (design §11), when the
    /// file says `interreflection = true`. Off by default for now: the
    /// solve does not yet meet its speed target on the shipped room.
    pub interreflection: bool,
    /// Error bound of the interreflection solve relative to the local total
    /// illuminance, in (0, 1); `None` for the solver's default.
    pub indirect_tolerance: Option<f64>,
}

impl RenderSettings {
    /// The one tolerance rule (scene file and command line): a relative
    /// error strictly inside (0, 1). 1 would let refinement accept any
    /// interpolation, and the renderer's sample tests divide by 1 − t.
    pub fn tolerance_is_valid(tolerance: f64) -> bool {
        tolerance > 0.0 && tolerance < 1.0
    }
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            shading: Shading::Gouraud,
            tolerance: DEFAULT_TOLERANCE,
            exposure: Exposure::Auto,
            ambient_lux: 0.0,
            interreflection: false,
            indirect_tolerance: None,
        }
    }
}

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
        let scale = match &file.scene.scale {
            None => 1.0,
            Some(s) => {
                let v = *s.get_ref();
                if !(v.is_finite() && v > 0.0) {
                    return Err(src.invalid(
                        s.span(),
                        format!("scale = {} must be a positive finite number", Num(v)),
                        "write metres per model unit, e.g. scale = 0.01 for centimetres",
                    ));
                }
                v
            }
        };
        let render = render_settings(&src, &file)?;
        check_light_tables(&src, &file, &mut warnings)?;
        let geometry_path = src.resolve(file.scene.geometry.get_ref());
        let emissive_luminance = emissive_luminance(&src, &file)?;
        let options = GeometryOptions {
            scene: file.scene.gltf_scene.as_ref().map(|s| s.get_ref().clone()),
            emissive_sources: emissive_luminance.is_some(),
        };
        if let Some(s) = &file.scene.gltf_scene
            && !is_gltf(&geometry_path)
        {
            return Err(src.invalid(
                s.span(),
                "gltf_scene applies to .gltf/.glb geometry only",
                "remove gltf_scene or give a glTF file",
            ));
        }
        let mut geometry = load_geometry(&geometry_path, scale, &options, &mut warnings)?;
        let gltf_lights = geometry.lights.len();
        if file.light.len() + gltf_lights > MAX_LIGHTS {
            return Err(SceneError::Geometry {
                path: geometry_path,
                element: "KHR_lights_punctual".to_owned(),
                message: format!(
                    "{gltf_lights} glTF lights and {} in the scene file are more than the {MAX_LIGHTS} a scene may hold (MAX_LIGHTS); remove lights",
                    file.light.len()
                ),
            });
        }
        let mut lights = lights_from_file(&src, &file.light, &mut warnings)?;
        lights.extend(lights_from_gltf(
            &geometry_path,
            &geometry.lights,
            &mut warnings,
        )?);
        check_light_positions(&src, &lights)?;
        long_photometric_tables(&lights, &mut warnings);
        remove_duplicate_faces(&geometry_path, &mut geometry.meshes, &mut warnings);
        remove_covered_faces(&geometry_path, &mut geometry.meshes, &mut warnings);
        if let Some(scale) = emissive_luminance {
            let emitting = emissive_lights(
                &geometry_path,
                &mut geometry.meshes,
                &geometry.materials,
                &geometry.material_pbr,
                scale,
                lights.len(),
            )?;
            if emitting.is_empty() {
                warnings.push(LoadWarning::new(
                    WarningKind::UnusedEmissiveLuminance,
                    geometry_path.display().to_string(),
                    "emissive_luminance is set but no material of the geometry is emissive; \
                     remove it or give the materials an emissiveFactor",
                ));
            }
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
            material_pbr: pbr_list,
            ..
        } = geometry;
        let mut material_pbr = vec![None; materials.len()];
        for (id, p) in pbr_list {
            material_pbr[id as usize] = Some(p);
        }
        if meshes.iter().all(|m| m.polygons.is_empty()) {
            warnings.push(LoadWarning::new(
                WarningKind::EmptyGeometry,
                geometry_path.display().to_string(),
                "the geometry has no usable face; images will show only area lights",
            ));
        }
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

    /// Bounds of the faces and of every light with a position (area light
    /// vertices, segment ends, points): what the camera must see.
    pub fn bounds_with_lights(&self) -> Bounds3 {
        lights_bounds(self.bounds(), &self.lights)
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

    /// The face's ρ averaged over its area: with a texture, the exact mean
    /// of the texture over each fan triangle of the face
    /// ([`Texture::mean_over_triangle`]) weighted by the triangle's world
    /// area (UVs are affine on a triangle, so the UV average is the area
    /// average); otherwise the material's ρ.
    pub fn face_mean_rho(&self, face: &Face<'_>) -> [f64; 3] {
        let (Some(t), Some(uv)) = (self.face_texture(face), self.face_uvs(face)) else {
            return face.rho();
        };
        let v = face.vertex_vec();
        let (mut sum, mut total) = ([0.0; 3], 0.0);
        for k in 1..v.len() - 1 {
            let a = (v[k] - v[0]).cross(v[k + 1] - v[0]).length() / 2.0;
            let m = t.mean_over_triangle(uv[0], uv[k], uv[k + 1]);
            for c in 0..3 {
                sum[c] += a * m[c];
            }
            total += a;
        }
        if total > 0.0 {
            sum.map(|s| s / total)
        } else {
            face.rho()
        }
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
    pub fn vertex_count(&self) -> usize {
        self.meshes.iter().map(|m| m.positions.len()).sum()
    }
}

/// Whether `path` names a glTF file (.gltf or .glb).
fn is_gltf(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

fn load_geometry(
    path: &Path,
    scale: f64,
    options: &GeometryOptions,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Geometry, SceneError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if !matches!(ext.as_str(), "obj" | "gltf" | "glb") {
        return Err(SceneError::UnknownGeometryFormat {
            path: path.to_path_buf(),
        });
    }
    let bytes = read_capped(path, MAX_GEOMETRY_FILE_BYTES, "geometry file")?;
    let base = path.parent().unwrap_or(Path::new(""));
    if ext == "obj" {
        parse_obj(
            path,
            &bytes,
            scale,
            base,
            options.emissive_sources,
            warnings,
        )
    } else {
        parse_gltf(path, &bytes, Some(base), scale, options, warnings)
    }
}

fn render_settings(src: &Source<'_>, file: &SceneFile) -> Result<RenderSettings, SceneError> {
    let mut r = RenderSettings::default();
    let Some(sec) = &file.render else {
        return Ok(r);
    };
    if let Some(s) = &sec.shading {
        r.shading = match s.get_ref().as_str() {
            "gouraud" => Shading::Gouraud,
            "exact" => Shading::Exact,
            other => {
                return Err(src.invalid(
                    s.span(),
                    format!("shading \"{other}\" is unknown"),
                    "write shading = \"gouraud\" or \"exact\"",
                ));
            }
        };
    }
    if let Some(t) = &sec.tolerance {
        let v = *t.get_ref();
        if !RenderSettings::tolerance_is_valid(v) {
            return Err(src.invalid(
                t.span(),
                format!("[render] tolerance = {} must be in (0, 1)", Num(v)),
                "write a relative error such as tolerance = 0.01",
            ));
        }
        r.tolerance = v;
    }
    if let Some(e) = &sec.exposure {
        r.exposure = match e.get_ref() {
            ExposureEntry::Word(w) if w == "auto" => Exposure::Auto,
            ExposureEntry::Luminance(l) if l.is_finite() && *l > 0.0 => Exposure::Luminance(*l),
            other => {
                return Err(src.invalid(
                    e.span(),
                    match other {
                        ExposureEntry::Word(w) => {
                            format!("exposure \"{w}\" is neither \"auto\" nor a positive luminance")
                        }
                        ExposureEntry::Luminance(l) => format!(
                            "exposure = {} is neither \"auto\" nor a positive luminance",
                            Num(*l)
                        ),
                    },
                    "write exposure = \"auto\" or a luminance in cd/m², e.g. exposure = 100.0",
                ));
            }
        };
    }
    if let Some(a) = &sec.ambient {
        let v = *a.get_ref();
        if !(v.is_finite() && v >= 0.0) {
            return Err(src.invalid(
                a.span(),
                format!("ambient = {} must be a finite number ≥ 0", Num(v)),
                "write an illuminance in lux, e.g. ambient = 5.0",
            ));
        }
        r.ambient_lux = v;
    }
    if let Some(i) = &sec.interreflection {
        r.interreflection = *i.get_ref();
    }
    if let Some(t) = &sec.indirect_tolerance {
        let v = *t.get_ref();
        if !(v > 0.0 && v < 1.0) {
            return Err(src.invalid(
                t.span(),
                format!("indirect_tolerance = {v} must lie in (0, 1)"),
                "write a relative error such as indirect_tolerance = 0.01",
            ));
        }
        r.indirect_tolerance = Some(v);
    }
    Ok(r)
}

/// `b` grown by every light with a position (points, segment ends, polygon
/// vertices).
fn lights_bounds(mut b: Bounds3, lights: &[SceneLight]) -> Bounds3 {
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

/// The glTF camera to start from: the one `[camera] gltf` names (an error
/// if there is none such, or it is orthographic), else, without a `[camera]`
/// section, the first perspective camera of the loaded glTF scene.
fn gltf_camera<'c>(
    src: &Source<'_>,
    file: &SceneFile,
    geometry_path: &Path,
    cameras: &'c [GltfCamera],
    warnings: &mut Vec<LoadWarning>,
) -> Result<Option<&'c GltfCamera>, SceneError> {
    let perspective = |c: &&GltfCamera| matches!(c.projection, GltfProjection::Perspective { .. });
    let Some(sec) = file.camera.as_ref() else {
        let first = cameras.iter().find(perspective);
        if first.is_none() && !cameras.is_empty() {
            warnings.push(LoadWarning::new(
                WarningKind::GltfCameraIgnored,
                geometry_path.display().to_string(),
                "the glTF's cameras are orthographic, which scanlux does not render; \
                 the view frames the geometry instead",
            ));
        }
        return Ok(first);
    };
    let Some(wanted) = &sec.gltf else {
        return Ok(None);
    };
    let found = cameras.iter().find(|c| match wanted.get_ref() {
        GltfRef::Index(i) => c.index == *i,
        GltfRef::Name(n) => c.name.as_deref() == Some(n.as_str()) || c.node_name == *n,
    });
    let Some(found) = found else {
        let list: Vec<String> = cameras
            .iter()
            .map(|c| match &c.name {
                Some(n) => format!("{} \"{n}\" (node {} \"{}\")", c.index, c.node, c.node_name),
                None => format!("{} (node {} \"{}\")", c.index, c.node, c.node_name),
            })
            .collect();
        return Err(src.invalid(
            wanted.span(),
            format!(
                "camera gltf = {}: {} has no such camera on a node of the loaded scene; its cameras are: {}",
                wanted.get_ref(),
                geometry_path.display(),
                if list.is_empty() { "none".to_owned() } else { list.join(", ") }
            ),
            "give a camera index or a camera or node name from that list",
        ));
    };
    if !perspective(&found) {
        return Err(src.invalid(
            wanted.span(),
            format!(
                "camera gltf = {}: camera {} is orthographic, which scanlux does not render",
                wanted.get_ref(),
                found.index
            ),
            "pick a perspective camera, or give eye, look_at and fov_y_deg instead",
        ));
    }
    Ok(Some(found))
}

/// The camera: given values, then the glTF camera's, the rest framing the
/// geometry (or, without geometry, the lights).
fn camera(
    src: &Source<'_>,
    file: &SceneFile,
    gltf: Option<&GltfCamera>,
    geometry_bounds: Bounds3,
    bounds: Bounds3,
) -> Result<Camera, SceneError> {
    let sec = file.camera.as_ref();
    let (gltf_fov, gltf_aspect) = match gltf.map(|c| c.projection) {
        Some(GltfProjection::Perspective {
            yfov_rad,
            aspect_ratio,
        }) => (Some(yfov_rad.to_degrees()), aspect_ratio),
        _ => (None, None),
    };
    let get3 =
        |f: fn(&crate::file::CameraSection) -> Option<&toml::Spanned<[f64; 3]>>| sec.and_then(f);
    let fov = sec.and_then(|c| c.fov_y_deg.as_ref());
    let fov_y_deg = fov.map_or(gltf_fov.unwrap_or(DEFAULT_FOV_Y_DEG), |f| *f.get_ref());
    let given_height = sec.and_then(|c| c.height.as_ref()).map(|h| *h.get_ref());
    let height = given_height.unwrap_or(DEFAULT_HEIGHT);
    let width = sec.and_then(|c| c.width.as_ref()).map_or_else(
        || match gltf_aspect {
            // The glTF camera's aspect ratio at the given (or default) height.
            Some(a) if a.is_finite() && a > 0.0 => (f64::from(height) * a)
                .round()
                .clamp(1.0, f64::from(MAX_IMAGE_SIDE))
                as u32,
            _ => DEFAULT_WIDTH,
        },
        |w| *w.get_ref(),
    );
    let aspect = f64::from(width.max(1)) / f64::from(height.max(1));
    let (frame_eye, frame_at) = Camera::framing(
        if geometry_bounds.is_empty() {
            bounds
        } else {
            geometry_bounds
        },
        if fov_y_deg > 0.0 && fov_y_deg < 180.0 {
            fov_y_deg
        } else {
            DEFAULT_FOV_Y_DEG
        },
        aspect,
    );
    let eye_e = get3(|c| c.eye.as_ref());
    let at_e = get3(|c| c.look_at.as_ref());
    let given = |e: Option<&toml::Spanned<[f64; 3]>>| e.map(|v| DVec3::from_array(*v.get_ref()));
    let (eye, look_at, default_up) = match gltf {
        Some(c) => {
            let eye = given(eye_e).unwrap_or(c.eye);
            let at = given(at_e).unwrap_or(eye + c.forward.normalize_or_zero());
            (eye, at, c.up.normalize_or_zero())
        }
        None => {
            let at = given(at_e).unwrap_or(frame_at);
            (
                given(eye_e).unwrap_or(at + (frame_eye - frame_at)),
                at,
                DVec3::Y,
            )
        }
    };
    let up = given(get3(|c| c.up.as_ref())).unwrap_or(default_up);
    for (entry, value, key) in [(eye_e, eye, "eye"), (at_e, look_at, "look_at")] {
        if let Some(g) = entry
            && !(value.abs().max_element() <= MAX_COORDINATE_M)
        {
            return Err(src.invalid(
                g.span(),
                format!(
                    "camera {key} = {} lies beyond the ±{} m coordinate limit (MAX_COORDINATE_M)",
                    Num3(value.to_array()),
                    Num(MAX_COORDINATE_M)
                ),
                "write a position in metres inside the limit",
            ));
        }
    }
    let pixels = u64::from(width) * u64::from(height);
    if pixels > MAX_PIXELS {
        let span = sec
            .and_then(|c| c.width.as_ref().or(c.height.as_ref()))
            .map_or(0..0, |s| s.span());
        return Err(src.invalid(
            span,
            format!(
                "camera width × height = {width} × {height} = {pixels} pixels is more than {MAX_PIXELS} (MAX_PIXELS)"
            ),
            "render a smaller image (e.g. 16384 × 16384 at most)",
        ));
    }
    Camera::new(eye, look_at, up, fov_y_deg, (width, height)).map_err(|e| {
        let SceneError::Camera { field, message } = e else {
            return e;
        };
        let span = sec.and_then(|c| match field {
            "eye" => c.eye.as_ref().map(|s| s.span()),
            "look_at" => c.look_at.as_ref().or(c.eye.as_ref()).map(|s| s.span()),
            "up" => c.up.as_ref().or(c.eye.as_ref()).map(|s| s.span()),
            "fov_y_deg" => c.fov_y_deg.as_ref().map(|s| s.span()),
            "width" => c.width.as_ref().map(|s| s.span()),
            "height" => c.height.as_ref().map(|s| s.span()),
            _ => None,
        });
        let span = span.or_else(|| sec.and_then(|c| c.gltf.as_ref()).map(|s| s.span()));
        src.invalid(
            span.unwrap_or(0..0),
            format!("camera {field}: {message}"),
            "fix the [camera] section",
        )
    })
}

/// Before the lights are built: at most [`MAX_LIGHTS`] `[[light]]` tables;
/// photometric files named by them fit [`MAX_PHOTOMETRY_FILE_BYTES`] (the
/// light builder reads them afterwards; a missing file is left for it to
/// report); tabulated curves longer than [`LONG_CURVE_VALUES`] get a warning.
fn check_light_tables(
    src: &Source<'_>,
    file: &SceneFile,
    warnings: &mut Vec<LoadWarning>,
) -> Result<(), SceneError> {
    if let Some(extra) = file.light.get(MAX_LIGHTS) {
        return Err(src.invalid(
            extra.span(),
            format!(
                "{} [[light]] tables are more than the {MAX_LIGHTS} a scene may hold (MAX_LIGHTS)",
                file.light.len()
            ),
            "remove lights, or merge rows of lamps into linear or area sources",
        ));
    }
    for entry in &file.light {
        let e: &LightEntry = entry.get_ref();
        let Some(d) = &e.distribution else { continue };
        let DistributionEntry::Table(t) = d.get_ref() else {
            continue;
        };
        for (name, what) in [(&t.ies, "IES file"), (&t.ldt, "EULUMDAT file")] {
            if let Some(n) = name {
                match check_readable_capped(&src.resolve(n), MAX_PHOTOMETRY_FILE_BYTES, what) {
                    Err(e @ SceneError::TooLarge { .. }) => return Err(e),
                    _ => continue,
                }
            }
        }
        if let Some(r) = &t.relative
            && r.len() > LONG_CURVE_VALUES
        {
            let (line, _) = src.line_column(d.span().start);
            warnings.push(LoadWarning::new(
                WarningKind::LongCurve,
                format!("{}:{line}", src.path.display()),
                format!(
                    "the intensity table has {} values (more than {LONG_CURVE_VALUES}); accepted; each key angle that bends the curve by more than the refinement can ignore is refined around, so a smooth table renders like its curve but a noisy one (rounded values) costs work per key",
                    r.len()
                ),
            ));
        }
    }
    Ok(())
}

/// Photometric files whose γ curves or C planes are longer than
/// [`LONG_CURVE_VALUES`] get a warning (accepted).
fn long_photometric_tables(lights: &[SceneLight], warnings: &mut Vec<LoadWarning>) {
    for p in lights.iter().filter_map(|l| l.photometric.as_ref()) {
        if p.gamma_angles.max(p.c_planes) > LONG_CURVE_VALUES {
            warnings.push(LoadWarning::new(
                WarningKind::LongCurve,
                p.file.display().to_string(),
                format!(
                    "the table has {} C planes × {} γ angles (more than {LONG_CURVE_VALUES} in one direction); accepted, but slow to render",
                    p.c_planes, p.gamma_angles
                ),
            ));
        }
    }
}

/// `[scene] emissive_luminance`, if given: finite and positive (cd/m²).
fn emissive_luminance(src: &Source<'_>, file: &SceneFile) -> Result<Option<f64>, SceneError> {
    let Some(l) = &file.scene.emissive_luminance else {
        return Ok(None);
    };
    let v = *l.get_ref();
    if v.is_finite() && v > 0.0 {
        Ok(Some(v))
    } else {
        Err(src.invalid(
            l.span(),
            format!("emissive_luminance = {} must be a positive finite number", Num(v)),
            "write the luminance in cd/m² of an emissive factor of 1, e.g. emissive_luminance = 1000.0",
        ))
    }
}

/// Every light position (points, segment ends, polygon vertices) must lie
/// within [`MAX_COORDINATE_M`]; the error names the light's line (scene
/// file) or node (glTF).
fn check_light_positions(src: &Source<'_>, lights: &[SceneLight]) -> Result<(), SceneError> {
    for l in lights {
        let far = lights_bounds(Bounds3::EMPTY, std::slice::from_ref(l));
        if far.is_empty() || far.min.abs().max(far.max.abs()).max_element() <= MAX_COORDINATE_M {
            continue;
        }
        let message = format!(
            "light \"{}\" reaches {} .. {} m, beyond the ±{} m coordinate limit (MAX_COORDINATE_M)",
            l.name,
            Num3(far.min.to_array()),
            Num3(far.max.to_array()),
            Num(MAX_COORDINATE_M)
        );
        return Err(match &l.origin {
            LightOrigin::SceneFile { line, .. } => SceneError::Invalid {
                path: src.path.to_path_buf(),
                line: *line,
                column: 1,
                message,
                hint: "write positions in metres inside the limit".to_owned(),
            },
            LightOrigin::Gltf { file, node } => SceneError::Geometry {
                path: file.clone(),
                element: format!("node {node}"),
                message: format!("{message}; fix the node's transform or the scale"),
            },
            LightOrigin::Emissive { file, mesh, face } => SceneError::Geometry {
                path: file.clone(),
                element: format!("mesh \"{mesh}\" face {face}"),
                message: format!("{message}; fix the face or the scale"),
            },
        });
    }
    Ok(())
}
