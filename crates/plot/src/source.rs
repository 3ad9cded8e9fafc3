//! Curves from what `scanlux curve` is given: a light of a loaded scene, or
//! an IES / EULUMDAT file read on its own.

use std::path::Path;

use scanlux_photometry::Light;
use scanlux_scene::{Scene, SceneLight, ies, ldt, to_distribution};

use crate::error::PlotError;
use crate::polar::Curve;

/// The curve of a scene light, labelled with the light's name. Lights from
/// IES/LDT files get [`crate::CConvention::Luminaire`] (planes named as in
/// the file), the others the photometry crate's local convention.
/// Only point lights have an intensity distribution.
pub fn curve_from_scene_light(light: &SceneLight) -> Result<Curve, PlotError> {
    match &light.light {
        Light::Point(p) => {
            let d = p.distribution().clone();
            Ok(if light.photometric.is_some() {
                Curve::luminaire(light.name.clone(), d)
            } else {
                Curve::new(light.name.clone(), d)
            })
        }
        _ => Err(PlotError::NotAPointLight {
            name: light.name.clone(),
            kind: light.kind(),
        }),
    }
}

/// The curve of `scene.lights[index]` (0-based, the order of `scanlux
/// info`: the scene file's `[[light]]` tables, then glTF lights).
pub fn curve_from_scene(scene: &Scene, index: usize) -> Result<Curve, PlotError> {
    let light = scene.lights.get(index).ok_or(PlotError::LightIndex {
        index,
        count: scene.lights.len(),
    })?;
    curve_from_scene_light(light)
}

/// The curve of an IES (`.ies`) or EULUMDAT (`.ldt`) file, read and parsed
/// by `scanlux_scene`, candela as in the file (multipliers applied, no
/// tilt), labelled with the file name, planes named as in the file.
pub fn curve_from_photometric_file(path: &Path) -> Result<Curve, PlotError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let parse = match ext.as_deref() {
        Some("ies") => ies::parse_ies,
        Some("ldt") => ldt::parse_ldt,
        _ => {
            return Err(PlotError::UnknownExtension {
                path: path.to_path_buf(),
            });
        }
    };
    // The scene crate's capped read: a huge file or /dev/zero stops at the
    // photometry cap instead of filling memory.
    let bytes = scanlux_scene::read_capped(
        path,
        scanlux_scene::MAX_PHOTOMETRY_FILE_BYTES,
        "photometric file",
    )
    .map_err(|e| match e {
        scanlux_scene::SceneError::Io { path, source } => PlotError::Read { path, source },
        other => PlotError::Photometric {
            message: other.to_string(),
        },
    })?;
    let file = parse(path, &bytes).map_err(|e| PlotError::Photometric {
        message: e.to_string(),
    })?;
    let distribution = to_distribution(&file, 1.0).map_err(|e| PlotError::Photometric {
        message: format!("{}: {e}", path.display()),
    })?;
    let label = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    Ok(Curve::luminaire(label, distribution))
}
