//! Emissive materials as area sources (`[scene] emissive_luminance`).
//!
//! glTF's `emissiveFactor` (× `KHR_materials_emissive_strength`) and OBJ's
//! `Ke` are relative linear RGB without a photometric unit, so scanlux
//! emits nothing from them unless the scene file gives the scale. With
//! `emissive_luminance = L` (cd/m²), every face of a material whose emissive
//! e is non-zero becomes a Lambertian area source of luminance
//!
//! ```text
//! L_face = L · Y(e),   Y(e) = 0.2126 e_R + 0.7152 e_G + 0.0722 e_B,
//! ```
//!
//! tinted e / Y(e) (a tint of luminance 1, so lux are L_face's alone), lit
//! on the face's front side (the side its counter-clockwise winding's
//! normal points to; glTF's `doubleSided` does not make it emit backwards).
//! The face leaves the geometry: like every scanlux area source it is drawn
//! at its luminance from its lit side, casts no shadow and receives no
//! light. One source per face (a triangulated panel gives one per triangle,
//! exact either way: the kernel is additive over the pieces).

use std::path::Path;

use scanlux_geom::DVec3;
use scanlux_photometry::{AreaSource, Light, luminance};

use crate::error::SceneError;
use crate::light::{LightOrigin, SceneLight};
use crate::limits::MAX_LIGHTS;
use crate::mesh::{Material, MaterialId, Mesh, remove_polygons};
use crate::texture::MaterialPbr;

/// Turns the faces of emissive materials into area sources of luminance
/// `scale` × Y(emissive) cd/m² (module docs) and removes them from `meshes`.
/// `lights_before` is the number of lights already in the scene (for the
/// [`MAX_LIGHTS`] limit). Returns the sources in face order.
pub(crate) fn emissive_lights(
    path: &Path,
    meshes: &mut [Mesh],
    materials: &[Material],
    pbr: &[(MaterialId, MaterialPbr)],
    scale: f64,
    lights_before: usize,
) -> Result<Vec<SceneLight>, SceneError> {
    let mut emissive: Vec<Option<[f64; 3]>> = vec![None; materials.len()];
    for (id, p) in pbr {
        if p.emissive.iter().any(|&e| e > 0.0)
            && let Some(slot) = emissive.get_mut(*id as usize)
        {
            *slot = Some(p.emissive);
        }
    }
    let count: usize = meshes
        .iter()
        .flat_map(|m| &m.polygons)
        .filter(|p| {
            emissive
                .get(p.material as usize)
                .is_some_and(Option::is_some)
        })
        .count();
    if lights_before + count > MAX_LIGHTS {
        return Err(SceneError::Geometry {
            path: path.to_path_buf(),
            element: "emissive materials".to_owned(),
            message: format!(
                "{count} emissive faces and {lights_before} other lights are more than the \
                 {MAX_LIGHTS} a scene may hold (MAX_LIGHTS); merge the emissive faces into fewer \
                 polygons or remove emissive_luminance and add area [[light]] tables"
            ),
        });
    }
    let mut lights = Vec::with_capacity(count);
    let mut gone = Vec::with_capacity(meshes.len());
    for mesh in meshes.iter() {
        let mut flags = Vec::with_capacity(mesh.polygons.len());
        for (k, poly) in mesh.polygons.iter().enumerate() {
            let Some(e) = emissive.get(poly.material as usize).copied().flatten() else {
                flags.push(false);
                continue;
            };
            flags.push(true);
            let material = &materials[poly.material as usize].name;
            let y = luminance(e);
            let element = || format!("mesh \"{}\" face {k} (material \"{material}\")", mesh.name);
            let face_luminance = scale * y;
            if !(y > 0.0 && face_luminance.is_finite()) {
                return Err(SceneError::Geometry {
                    path: path.to_path_buf(),
                    element: element(),
                    message: format!(
                        "emissive {e:?} × emissive_luminance {scale} gives no finite positive \
                         luminance; give a smaller emissive_luminance or a visible emissive colour"
                    ),
                });
            }
            let vertices: Vec<DVec3> = poly
                .indices
                .iter()
                .map(|&i| mesh.positions[i as usize])
                .collect();
            let source =
                AreaSource::new(vertices, face_luminance).map_err(|err| SceneError::Geometry {
                    path: path.to_path_buf(),
                    element: element(),
                    message: format!("cannot be an area source: {err}"),
                })?;
            lights.push(SceneLight {
                light: Light::Area(source),
                color: e.map(|c| c / y),
                name: format!("{material} #{}", lights.len()),
                origin: LightOrigin::Emissive {
                    file: path.to_path_buf(),
                    mesh: mesh.name.clone(),
                    face: k,
                },
                distribution: None,
                photometric: None,
            });
        }
        gone.push(flags);
    }
    remove_polygons(meshes, &gone);
    Ok(lights)
}
