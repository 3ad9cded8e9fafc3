//! Checks on the scene's lights: the `[[light]]` tables before the lights
//! are built (count, photometric file sizes, long curves), long
//! photometric tables, and light positions within the coordinate limit.

use scanlux_geom::Bounds3;

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::file::{DistributionEntry, LightEntry, SceneFile, Source};
use crate::light::{LightOrigin, SceneLight};
use crate::limits::{
    LONG_CURVE_VALUES, MAX_COORDINATE_M, MAX_LIGHTS, MAX_PHOTOMETRY_FILE_BYTES,
    check_readable_capped,
};
use crate::num::{Num, Num3};
use crate::scene::lights_bounds;

/// Before the lights are built: at most [`MAX_LIGHTS`] `[[light]]` tables;
/// photometric files named by them fit [`MAX_PHOTOMETRY_FILE_BYTES`] (the
/// light builder reads them afterwards; a missing file is left for it to
/// report); tabulated curves longer than [`LONG_CURVE_VALUES`] get a warning.
pub(crate) fn check_light_tables(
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
pub(crate) fn long_photometric_tables(lights: &[SceneLight], warnings: &mut Vec<LoadWarning>) {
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

/// Every light position (points, segment ends, polygon vertices) must lie
/// within [`MAX_COORDINATE_M`]; the error names the light's line (scene
/// file) or node (glTF).
pub(crate) fn check_light_positions(
    src: &Source<'_>,
    lights: &[SceneLight],
) -> Result<(), SceneError> {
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
            LightOrigin::Emissive {
                file, mesh, face, ..
            } => SceneError::Geometry {
                path: file.clone(),
                element: format!("mesh \"{mesh}\" face {face}"),
                message: format!("{message}; fix the face or the scale"),
            },
        });
    }
    Ok(())
}
