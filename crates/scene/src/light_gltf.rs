//! glTF KHR_lights_punctual lights as scene lights: point lights are
//! isotropic, spot lights the extension's smooth falloff, directional lights
//! lux along the node's −Z.

use std::path::Path;

use scanlux_geom::DVec3;
use scanlux_photometry::{DirectionalSource, Distribution, Isotropic, Light, PointSource, Spot};

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::geometry::{PunctualKind, PunctualLight};
use crate::light::{DEFAULT_AXIS, LightOrigin, SceneLight};

/// Converts glTF punctual lights (intensities in cd, directional in lux).
pub(crate) fn lights_from_gltf(
    file: &Path,
    lights: &[PunctualLight],
    warnings: &mut Vec<LoadWarning>,
) -> Result<Vec<SceneLight>, SceneError> {
    let mut out = Vec::with_capacity(lights.len());
    for l in lights {
        if l.range.is_some() {
            warnings.push(LoadWarning::new(
                WarningKind::LightRangeIgnored,
                format!("{}: light \"{}\"", file.display(), l.name),
                "`range` ignored: scanlux lights follow the inverse-square law to any distance",
            ));
        }
        if l.color.iter().any(|c| !(c.is_finite() && *c >= 0.0)) {
            return Err(SceneError::Light {
                path: file.to_path_buf(),
                name: l.name.clone(),
                message: format!(
                    "color {:?} (node {}) has a negative or non-finite channel; give three numbers ≥ 0",
                    l.color, l.node
                ),
            });
        }
        let (light, label) = punctual(file, l)?;
        out.push(SceneLight {
            light,
            color: l.color,
            name: l.name.clone(),
            origin: LightOrigin::Gltf {
                file: file.to_path_buf(),
                node: l.node,
            },
            distribution: label,
            photometric: None,
        });
    }
    Ok(out)
}

/// The light of punctual light `l` of glTF file `file`, and its
/// distribution's label (`None` for a directional light).
fn punctual(file: &Path, l: &PunctualLight) -> Result<(Light, Option<String>), SceneError> {
    let err = |e: scanlux_photometry::PhotometryError| SceneError::Light {
        path: file.to_path_buf(),
        name: l.name.clone(),
        message: format!(
            "{e}; fix this KHR_lights_punctual light (on node {}) or its node's transform",
            l.node
        ),
    };
    Ok(match l.kind {
        PunctualKind::Point => (
            PointSource::new(
                l.position,
                if l.direction == DVec3::ZERO {
                    DEFAULT_AXIS
                } else {
                    l.direction
                },
                None,
                Isotropic::new(l.intensity)
                    .map(Distribution::Isotropic)
                    .map_err(err)?,
            )
            .map_err(err)?
            .into(),
            Some("isotropic (glTF point)".to_owned()),
        ),
        PunctualKind::Spot {
            inner_rad,
            outer_rad,
        } => (
            PointSource::new(
                l.position,
                l.direction,
                None,
                Spot::new(l.intensity, inner_rad, outer_rad)
                    .map(Distribution::Spot)
                    .map_err(err)?,
            )
            .map_err(err)?
            .into(),
            Some(format!(
                "spot {:.2}°/{:.2}° (glTF)",
                inner_rad.to_degrees(),
                outer_rad.to_degrees()
            )),
        ),
        PunctualKind::Directional => (
            DirectionalSource::new(l.direction, l.intensity)
                .map_err(err)?
                .into(),
            None,
        ),
    })
}
