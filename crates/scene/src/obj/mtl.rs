//! The OBJ's material libraries: each `mtllib` read once and checked
//! ([`crate::mtl_check`]) before tobj sees it, and tobj's materials (or the
//! warnings that say why there are none).

use std::collections::HashMap;
use std::path::Path;

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::limits::{MAX_MTL_FILE_BYTES, read_capped};
use crate::mtl_check::{DiffuseMap, check_mtl};

/// Material name → its map_Kd and the MTL file it was read from.
pub(super) type DiffuseMaps = HashMap<String, (DiffuseMap, std::path::PathBuf)>;

/// tobj's materials, or why they could not be loaded.
pub(super) type Materials = Result<Vec<tobj::Material>, tobj::LoadError>;

/// The OBJ's material libraries, read and checked.
pub(super) struct Libraries {
    /// `mtllib` name → its checked text, for tobj.
    pub(super) texts: HashMap<String, String>,
    /// Material name → its map_Kd and the MTL file it was read from.
    pub(super) maps: DiffuseMaps,
    /// `mtllib` names whose file cannot be opened.
    pub(super) missing: Vec<String>,
}

/// Reads and checks each of `mtllibs` relative to `mtl_base`, once each (a
/// file that cannot be opened is only noted as missing).
pub(super) fn read_libraries(
    mtllibs: &[String],
    mtl_base: &Path,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Libraries, SceneError> {
    let mut libraries: HashMap<String, String> = HashMap::new();
    // Material name → its map_Kd and the MTL file it was read from.
    let mut maps: DiffuseMaps = HashMap::new();
    let mut missing_mtl = Vec::new();
    for name in mtllibs {
        if libraries.contains_key(name) {
            continue;
        }
        let mtl_path = mtl_base.join(name);
        match read_capped(&mtl_path, MAX_MTL_FILE_BYTES, "MTL file") {
            Ok(b) => {
                let (text, found) = check_mtl(&mtl_path, &b, warnings)?;
                for m in found {
                    maps.entry(m.material.clone())
                        .or_insert((m, mtl_path.clone()));
                }
                libraries.insert(name.clone(), text);
            }
            Err(SceneError::Io { .. }) => missing_mtl.push(name.clone()),
            Err(e) => return Err(e),
        }
    }
    Ok(Libraries {
        texts: libraries,
        maps,
        missing: missing_mtl,
    })
}

/// tobj's materials, or none (with a warning when a library cannot be
/// parsed); first warns of each library in `missing_mtl`.
pub(super) fn usable_materials(
    materials: Materials,
    missing_mtl: Vec<String>,
    loc: &str,
    warnings: &mut Vec<LoadWarning>,
) -> Vec<tobj::Material> {
    for m in missing_mtl {
        warnings.push(LoadWarning::new(
            WarningKind::MissingMaterialLibrary,
            loc,
            format!("material library \"{m}\" cannot be read; its faces get ρ = 0.8 grey"),
        ));
    }
    match materials {
        Ok(m) => m,
        Err(tobj::LoadError::OpenFileFailed) => Vec::new(),
        Err(e) => {
            warnings.push(LoadWarning::new(
                WarningKind::MissingMaterialLibrary,
                loc,
                format!("material library cannot be parsed ({e}); faces get ρ = 0.8 grey"),
            ));
            Vec::new()
        }
    }
}
