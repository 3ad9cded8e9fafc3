//! The scene's camera: the glTF camera the `[camera]` section names (or the
//! file's first perspective one), overridden by the section's values, the
//! rest framing the geometry.

use std::path::Path;

use scanlux_geom::{Bounds3, DVec3};
use toml::Spanned;

use crate::camera::{Camera, DEFAULT_FOV_Y_DEG, DEFAULT_HEIGHT, DEFAULT_WIDTH, MAX_IMAGE_SIDE};
use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::file::{CameraSection, SceneFile, Source};
use crate::geometry::{GltfCamera, GltfProjection};
use crate::gltf_file::GltfRef;
use crate::limits::{MAX_COORDINATE_M, MAX_PIXELS};
use crate::num::{Num, Num3};

/// The glTF camera to start from: the one `[camera] gltf` names (an error
/// if there is none such, or it is orthographic), else, without a `[camera]`
/// section, the first perspective camera of the loaded glTF scene.
pub(crate) fn gltf_camera<'c>(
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
pub(crate) fn camera(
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
    let fov = sec.and_then(|c| c.fov_y_deg.as_ref());
    let fov_y_deg = fov.map_or(gltf_fov.unwrap_or(DEFAULT_FOV_Y_DEG), |f| *f.get_ref());
    let (width, height) = image_size(sec, gltf_aspect);
    let aspect = f64::from(width.max(1)) / f64::from(height.max(1));
    let framing = Camera::framing(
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
    let eye_e = sec.and_then(|c| c.eye.as_ref());
    let at_e = sec.and_then(|c| c.look_at.as_ref());
    let (eye, look_at, default_up) = eye_and_look_at(gltf, given(eye_e), given(at_e), framing);
    let up = given(sec.and_then(|c| c.up.as_ref())).unwrap_or(default_up);
    for (entry, value, key) in [(eye_e, eye, "eye"), (at_e, look_at, "look_at")] {
        check_coordinate(src, entry, value, key)?;
    }
    check_pixels(src, sec, width, height)?;
    Camera::new(eye, look_at, up, fov_y_deg, (width, height))
        .map_err(|e| section_error(src, sec, e))
}

/// Width and height in pixels: as given, else the default height and, with
/// a glTF aspect ratio, the width it gives at that height (else the default
/// width).
fn image_size(sec: Option<&CameraSection>, gltf_aspect: Option<f64>) -> (u32, u32) {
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
    (width, height)
}

/// A position given in the `[camera]` section, metres.
fn given(entry: Option<&Spanned<[f64; 3]>>) -> Option<DVec3> {
    entry.map(|v| DVec3::from_array(*v.get_ref()))
}

/// Eye, look-at point (m) and default up from the given `eye` and `at`,
/// the rest from the glTF camera (looking down its forward, its up) or,
/// without one, from `framing` (the framing eye and look-at point, +Y up).
fn eye_and_look_at(
    gltf: Option<&GltfCamera>,
    eye: Option<DVec3>,
    at: Option<DVec3>,
    (frame_eye, frame_at): (DVec3, DVec3),
) -> (DVec3, DVec3, DVec3) {
    match gltf {
        Some(c) => {
            let eye = eye.unwrap_or(c.eye);
            let at = at.unwrap_or(eye + c.forward.normalize_or_zero());
            (eye, at, c.up.normalize_or_zero())
        }
        None => {
            let at = at.unwrap_or(frame_at);
            (eye.unwrap_or(at + (frame_eye - frame_at)), at, DVec3::Y)
        }
    }
}

/// Refuses a given camera `key` whose `value` (m) lies beyond
/// [`MAX_COORDINATE_M`].
fn check_coordinate(
    src: &Source<'_>,
    entry: Option<&Spanned<[f64; 3]>>,
    value: DVec3,
    key: &str,
) -> Result<(), SceneError> {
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
    Ok(())
}

/// Refuses an image of more than [`MAX_PIXELS`].
fn check_pixels(
    src: &Source<'_>,
    sec: Option<&CameraSection>,
    width: u32,
    height: u32,
) -> Result<(), SceneError> {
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
    Ok(())
}

/// A [`SceneError::Camera`] from [`Camera::new`] as an error pointing at
/// the `[camera]` entry it is about (other errors unchanged).
fn section_error(src: &Source<'_>, sec: Option<&CameraSection>, e: SceneError) -> SceneError {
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
}
