//! Curves from what `scanlux curve` is given: a light of a loaded scene, or
//! an IES / EULUMDAT file loaded on its own by `scanlux_scene` (this crate
//! reads no input files).

use std::path::Path;

use scanlux_photometry::Light;
use scanlux_scene::photometric::PhotometricFile;
use scanlux_scene::{Scene, SceneLight, to_distribution};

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

/// The curve of a photometric file loaded from `path` (e.g. with
/// `scanlux_scene::parse_photometric`), candela as in the file
/// (multipliers applied, no tilt), labelled with the file name, planes
/// named as in the file.
pub fn curve_from_photometric(path: &Path, file: &PhotometricFile) -> Result<Curve, PlotError> {
    let distribution = to_distribution(file, 1.0).map_err(|e| PlotError::Photometric {
        message: format!("{}: {e}", path.display()),
    })?;
    let label = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    Ok(Curve::luminaire(label, distribution))
}
