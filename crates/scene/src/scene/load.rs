//! The steps of [`Scene::from_toml_str`](super::Scene::from_toml_str)
//! between the scene file and the scene: the scale, the geometry's options
//! and loading, the lights of the file, the glTF and the emissive faces,
//! and the materials' glTF parameters by id.

use std::path::Path;

use crate::emissive::emissive_lights;
use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::file::{SceneFile, Source};
use crate::geometry::Geometry;
use crate::gltf_file::{GeometryOptions, parse_gltf};
use crate::light::SceneLight;
use crate::light_checks::{check_light_positions, long_photometric_tables};
use crate::light_gltf::lights_from_gltf;
use crate::light_toml::lights_from_file;
use crate::limits::{MAX_GEOMETRY_FILE_BYTES, MAX_LIGHTS, read_capped};
use crate::mesh::{MaterialId, Mesh};
use crate::num::Num;
use crate::obj::parse_obj;
use crate::texture::MaterialPbr;

/// Whether `path` names a glTF file (.gltf or .glb).
fn is_gltf(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// Reads and parses the geometry file at `path`, an OBJ or a glTF by its
/// extension, at `scale` metres per model unit.
pub(super) fn load_geometry(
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

/// `[scene] scale`, metres per model unit: 1 when absent, else finite and
/// positive.
pub(super) fn metres_per_unit(src: &Source<'_>, file: &SceneFile) -> Result<f64, SceneError> {
    let Some(s) = &file.scene.scale else {
        return Ok(1.0);
    };
    let v = *s.get_ref();
    if !(v.is_finite() && v > 0.0) {
        return Err(src.invalid(
            s.span(),
            format!("scale = {} must be a positive finite number", Num(v)),
            "write metres per model unit, e.g. scale = 0.01 for centimetres",
        ));
    }
    Ok(v)
}

/// How to load the geometry at `geometry_path`: the `[scene] gltf_scene`
/// (an error unless the geometry is a glTF file) and whether emissive
/// faces become sources (`emissive_luminance` is given).
pub(super) fn geometry_options(
    src: &Source<'_>,
    file: &SceneFile,
    geometry_path: &Path,
    emissive_luminance: Option<f64>,
) -> Result<GeometryOptions, SceneError> {
    if let Some(s) = &file.scene.gltf_scene
        && !is_gltf(geometry_path)
    {
        return Err(src.invalid(
            s.span(),
            "gltf_scene applies to .gltf/.glb geometry only",
            "remove gltf_scene or give a glTF file",
        ));
    }
    Ok(GeometryOptions {
        scene: file.scene.gltf_scene.as_ref().map(|s| s.get_ref().clone()),
        emissive_sources: emissive_luminance.is_some(),
    })
}

/// The lights of the scene file, then those of the glTF, checked: no more
/// than [`MAX_LIGHTS`] together, positions inside the coordinate limit;
/// long photometric tables are warned about.
pub(super) fn scene_lights(
    src: &Source<'_>,
    file: &SceneFile,
    geometry_path: &Path,
    geometry: &Geometry,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Vec<SceneLight>, SceneError> {
    let gltf_lights = geometry.lights.len();
    if file.light.len() + gltf_lights > MAX_LIGHTS {
        return Err(SceneError::Geometry {
            path: geometry_path.to_path_buf(),
            element: "KHR_lights_punctual".to_owned(),
            message: format!(
                "{gltf_lights} glTF lights and {} in the scene file are more than the {MAX_LIGHTS} a scene may hold (MAX_LIGHTS); remove lights",
                file.light.len()
            ),
        });
    }
    let mut lights = lights_from_file(src, &file.light, warnings)?;
    lights.extend(lights_from_gltf(geometry_path, &geometry.lights, warnings)?);
    check_light_positions(src, &lights)?;
    long_photometric_tables(&lights, warnings);
    Ok(lights)
}

/// The area sources the emissive faces of `geometry` become at
/// `emissive_luminance` (cd/m² per unit of emissive), removed from its
/// meshes ([`emissive_lights`]; `lights_before` lights are already in the
/// scene); a warning when no material emits.
pub(super) fn emissive_sources(
    geometry_path: &Path,
    geometry: &mut Geometry,
    emissive_luminance: f64,
    lights_before: usize,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Vec<SceneLight>, SceneError> {
    let emitting = emissive_lights(
        geometry_path,
        &mut geometry.meshes,
        &geometry.materials,
        &geometry.material_pbr,
        emissive_luminance,
        lights_before,
    )?;
    if emitting.is_empty() {
        warnings.push(LoadWarning::new(
            WarningKind::UnusedEmissiveLuminance,
            geometry_path.display().to_string(),
            "emissive_luminance is set but no material of the geometry is emissive; \
             remove it or give the materials an emissiveFactor",
        ));
    }
    Ok(emitting)
}

/// The glTF metallic-roughness parameters indexed by material id, for
/// `materials` materials (None where a material has none).
pub(super) fn pbr_by_material(
    pbr: Vec<(MaterialId, MaterialPbr)>,
    materials: usize,
) -> Vec<Option<MaterialPbr>> {
    let mut by_id = vec![None; materials];
    for (id, p) in pbr {
        by_id[id as usize] = Some(p);
    }
    by_id
}

/// Warns when no mesh has a usable face.
pub(super) fn warn_if_no_faces(
    geometry_path: &Path,
    meshes: &[Mesh],
    warnings: &mut Vec<LoadWarning>,
) {
    if meshes.iter().all(|m| m.polygons.is_empty()) {
        warnings.push(LoadWarning::new(
            WarningKind::EmptyGeometry,
            geometry_path.display().to_string(),
            "the geometry has no usable face; images will show only area lights",
        ));
    }
}

/// `[scene] emissive_luminance`, if given: finite and positive (cd/m²).
pub(super) fn emissive_luminance(
    src: &Source<'_>,
    file: &SceneFile,
) -> Result<Option<f64>, SceneError> {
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
