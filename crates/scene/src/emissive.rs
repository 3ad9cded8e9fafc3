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
//! light. Coplanar neighbours of one material sharing an edge are merged
//! into convex polygons first (module `merge`, face by face; module `join`,
//! the merged pieces along whole shared sides), so a triangulated panel
//! gives one source, not one per triangle (exact either way: the kernel is
//! additive over the pieces).

use std::path::Path;

use scanlux_geom::DVec3;
use scanlux_photometry::{AreaSource, Light, luminance};

use crate::error::SceneError;
use crate::light::{LightOrigin, SceneLight};
use crate::limits::MAX_LIGHTS;
use crate::mesh::{Material, MaterialId, Mesh, remove_polygons};
use crate::texture::MaterialPbr;

mod join;
mod merge;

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
    let emissive = emissive_colours(materials.len(), pbr);
    let merged: Vec<Vec<merge::Merged>> = meshes
        .iter()
        .map(|mesh| merged_sources(mesh, &emissive))
        .collect();
    let count: usize = merged.iter().map(Vec::len).sum();
    check_count(path, count, lights_before)?;
    let mut lights = Vec::with_capacity(count);
    let mut gone = Vec::with_capacity(meshes.len());
    for (mesh, groups) in meshes.iter().zip(&merged) {
        let mut flags = vec![false; mesh.polygons.len()];
        for group in groups {
            let material = mesh.polygons[group.faces[0]].material;
            let Some(e) = emissive.get(material as usize).copied().flatten() else {
                continue;
            };
            for &f in &group.faces {
                flags[f] = true;
            }
            let source = EmissiveGroup {
                path,
                mesh,
                group,
                material: &materials[material as usize].name,
                emissive: e,
            };
            lights.push(source.light(scale, lights.len())?);
        }
        gone.push(flags);
    }
    remove_polygons(meshes, &gone);
    Ok(lights)
}

/// The emissive colour of each material (indexed by [`MaterialId`]), `None`
/// for a material that emits nothing (no channel above 0).
fn emissive_colours(materials: usize, pbr: &[(MaterialId, MaterialPbr)]) -> Vec<Option<[f64; 3]>> {
    let mut emissive: Vec<Option<[f64; 3]>> = vec![None; materials];
    for (id, p) in pbr {
        if p.emissive.iter().any(|&e| e > 0.0)
            && let Some(slot) = emissive.get_mut(*id as usize)
        {
            *slot = Some(p.emissive);
        }
    }
    emissive
}

/// `mesh`'s faces of emissive materials (`emissive`, by material id), merged
/// per material, in the order of each source's first face.
fn merged_sources(mesh: &Mesh, emissive: &[Option<[f64; 3]>]) -> Vec<merge::Merged> {
    let mut by_material: Vec<(MaterialId, Vec<usize>)> = Vec::new();
    for (k, poly) in mesh.polygons.iter().enumerate() {
        if emissive
            .get(poly.material as usize)
            .is_some_and(Option::is_some)
        {
            match by_material.iter_mut().find(|(m, _)| *m == poly.material) {
                Some((_, faces)) => faces.push(k),
                None => by_material.push((poly.material, vec![k])),
            }
        }
    }
    let mut groups: Vec<merge::Merged> = by_material
        .iter()
        .flat_map(|(_, faces)| join::join_neighbours(mesh, merge::merge_coplanar(mesh, faces)))
        .collect();
    groups.sort_by_key(|g| g.faces[0]);
    groups
}

/// Refuses `count` emissive sources when, with the `lights_before` other
/// lights, they are more than [`MAX_LIGHTS`].
fn check_count(path: &Path, count: usize, lights_before: usize) -> Result<(), SceneError> {
    if lights_before + count > MAX_LIGHTS {
        return Err(SceneError::Geometry {
            path: path.to_path_buf(),
            element: "emissive materials".to_owned(),
            message: format!(
                "{count} emissive sources (faces after merging coplanar neighbours) and \
                 {lights_before} other lights are more than the {MAX_LIGHTS} a scene may hold \
                 (MAX_LIGHTS); merge the emissive faces into fewer polygons or remove \
                 emissive_luminance and add area [[light]] tables"
            ),
        });
    }
    Ok(())
}

/// One merged group of emissive faces about to become an area source.
struct EmissiveGroup<'a> {
    /// The geometry file, for messages and the light's origin.
    path: &'a Path,
    /// The mesh holding the faces.
    mesh: &'a Mesh,
    /// The faces and their merged outline.
    group: &'a merge::Merged,
    /// The faces' material name.
    material: &'a str,
    /// The material's emissive colour (relative linear RGB).
    emissive: [f64; 3],
}

impl EmissiveGroup<'_> {
    /// The area source of luminance `scale` × Y(emissive) cd/m², named
    /// after its material and `index` (its place among the scene's
    /// emissive sources).
    fn light(&self, scale: f64, index: usize) -> Result<SceneLight, SceneError> {
        let (path, mesh, group, material, e) = (
            self.path,
            self.mesh,
            self.group,
            self.material,
            self.emissive,
        );
        let k = group.faces[0];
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
        let vertices: Vec<DVec3> = group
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
        Ok(SceneLight {
            light: Light::Area(source),
            color: e.map(|c| c / y),
            name: format!("{material} #{index}"),
            origin: LightOrigin::Emissive {
                file: path.to_path_buf(),
                mesh: mesh.name.clone(),
                face: k,
                merged: group.faces.len() - 1,
            },
            distribution: None,
            photometric: None,
        })
    }
}
