//! Wavefront OBJ (+ MTL) loading through tobj.
//!
//! The text first goes through [`crate::obj_check`], which refuses malformed
//! lines with their line number, enforces the limits and hands tobj a
//! normalised text it cannot panic on. tobj is then run with `triangulate:
//! false`, so polygons stay polygons, and in f64 (`use_f64`). Each tobj model
//! (object/group × material) becomes one [`Mesh`]. `Kd` becomes ρ; a
//! missing MTL file, a missing material, or a material without `Kd` is a
//! warning and ρ = 0.8 grey.

use std::collections::HashMap;
use std::path::Path;

use scanlux_geom::DVec3;

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::geometry::Geometry;
use crate::limits::{MAX_MTL_FILE_BYTES, read_capped};
use crate::mesh::{Material, RawFace, build_mesh};
use crate::obj_check::{check_mtl, check_obj};

/// Parses OBJ bytes; each `mtllib` is read relative to `mtl_base` (a file
/// that cannot be opened is a warning, one over its size cap or malformed
/// an error). `scale` is metres per model unit.
pub(crate) fn parse_obj(
    path: &Path,
    bytes: &[u8],
    scale: f64,
    mtl_base: &Path,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Geometry, SceneError> {
    let checked = check_obj(path, bytes, scale, warnings)?;
    let mut libraries: HashMap<String, String> = HashMap::new();
    let mut missing_mtl = Vec::new();
    for name in &checked.mtllibs {
        if libraries.contains_key(name) {
            continue;
        }
        let mtl_path = mtl_base.join(name);
        match read_capped(&mtl_path, MAX_MTL_FILE_BYTES, "MTL file") {
            Ok(b) => {
                let text = check_mtl(&mtl_path, &b, warnings)?;
                libraries.insert(name.clone(), text);
            }
            Err(SceneError::Io { .. }) => missing_mtl.push(name.clone()),
            Err(e) => return Err(e),
        }
    }
    let options = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::BufReader::new(checked.text.as_bytes());
    let (models, materials) = tobj::load_obj_buf(&mut reader, &options, |mtl: &Path| {
        match mtl.to_str().and_then(|m| libraries.get(m)) {
            Some(text) => tobj::load_mtl_buf(&mut std::io::BufReader::new(text.as_bytes())),
            None => Err(tobj::LoadError::OpenFileFailed),
        }
    })
    .map_err(|e| SceneError::Obj {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let loc = path.display().to_string();
    for m in missing_mtl {
        warnings.push(LoadWarning::new(
            WarningKind::MissingMaterialLibrary,
            loc.clone(),
            format!("material library \"{m}\" cannot be read; its faces get ρ = 0.8 grey"),
        ));
    }
    let materials = match materials {
        Ok(m) => m,
        Err(tobj::LoadError::OpenFileFailed) => Vec::new(),
        Err(e) => {
            warnings.push(LoadWarning::new(
                WarningKind::MissingMaterialLibrary,
                loc.clone(),
                format!("material library cannot be parsed ({e}); faces get ρ = 0.8 grey"),
            ));
            Vec::new()
        }
    };
    let mut geometry = Geometry::default();
    // tobj material index -> scene material id (lazily added).
    let mut ids: Vec<Option<u32>> = vec![None; materials.len()];
    let mut unmaterialled = 0usize;
    for model in models {
        let mesh = &model.mesh;
        if mesh.indices.is_empty() {
            continue;
        }
        let material = match mesh.material_id.filter(|&i| i < materials.len()) {
            Some(i) => match ids[i] {
                Some(id) => id,
                None => {
                    let m = &materials[i];
                    let rho = match m.diffuse {
                        Some(kd) => kd,
                        None => {
                            warnings.push(LoadWarning::new(
                                WarningKind::MissingMaterial,
                                loc.clone(),
                                format!("material \"{}\" has no Kd; ρ = 0.8 grey used", m.name),
                            ));
                            [0.8; 3]
                        }
                    };
                    let id = geometry.add_material(
                        Material {
                            name: m.name.clone(),
                            rho,
                        },
                        &loc,
                        warnings,
                    );
                    ids[i] = Some(id);
                    id
                }
            },
            None => {
                unmaterialled += 1;
                geometry.default_material()
            }
        };
        let positions: Vec<DVec3> = mesh
            .positions
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]) * scale)
            .collect();
        let mut faces = Vec::new();
        let mut start = 0usize;
        let arities: Vec<usize> = if mesh.face_arities.is_empty() {
            vec![3; mesh.indices.len() / 3]
        } else {
            mesh.face_arities.iter().map(|&a| a as usize).collect()
        };
        for a in arities {
            let end = (start + a).min(mesh.indices.len());
            faces.push(RawFace {
                indices: mesh.indices[start..end].to_vec(),
                material,
            });
            start = end;
        }
        let built = build_mesh(path, model.name.clone(), positions, faces, warnings)?;
        geometry.push_mesh(built);
    }
    if unmaterialled > 0 {
        warnings.push(LoadWarning::new(
            WarningKind::MissingMaterial,
            loc,
            format!(
                "{unmaterialled} mesh(es) have no known material (no usemtl, or a name the MTL lacks); ρ = 0.8 grey used"
            ),
        ));
    }
    Ok(geometry)
}
