//! Wavefront OBJ (+ MTL) loading through tobj.
//!
//! tobj is run with `triangulate: false`, so polygons stay polygons, and in
//! f64 (`use_f64`). Each tobj model (object/group × material) becomes one
//! [`Mesh`]. `Kd` becomes ρ; a missing MTL file, a missing material, or a
//! material without `Kd` is a warning and ρ = 0.8 grey.

use std::path::Path;

use scanlux_geom::DVec3;

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::geometry::Geometry;
use crate::mesh::{Material, RawFace, build_mesh};

/// Parses OBJ text; `load_mtl` is asked for each `mtllib` (relative name) and
/// returns its text, or `None` when it cannot be read. `scale` is metres per
/// model unit.
pub(crate) fn parse_obj(
    path: &Path,
    bytes: &[u8],
    scale: f64,
    load_mtl: &dyn Fn(&Path) -> Option<Vec<u8>>,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Geometry, SceneError> {
    let options = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let missing_mtl = std::cell::RefCell::new(Vec::<String>::new());
    let mut reader = std::io::BufReader::new(bytes);
    let (models, materials) =
        tobj::load_obj_buf(&mut reader, &options, |mtl: &Path| match load_mtl(mtl) {
            Some(text) => tobj::load_mtl_buf(&mut std::io::BufReader::new(text.as_slice())),
            None => {
                missing_mtl.borrow_mut().push(mtl.display().to_string());
                Err(tobj::LoadError::OpenFileFailed)
            }
        })
        .map_err(|e| SceneError::Obj {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
    let loc = path.display().to_string();
    for m in missing_mtl.into_inner() {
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
