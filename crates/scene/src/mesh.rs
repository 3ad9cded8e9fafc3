//! The geometry model: meshes of planar convex polygons in world metres, and
//! their materials.

use serde::Serialize;

use scanlux_geom::{Bounds3, DVec3};

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::limits::MAX_COORDINATE_M;
use crate::num::{Num, Num3};
use crate::tessellate::{Prepared, SplitReason, prepare_face};

/// Diffuse reflectance used when a face has no usable material.
pub const DEFAULT_REFLECTANCE: [f64; 3] = [0.8, 0.8, 0.8];

/// Index of a material in [`crate::Scene::materials`].
pub type MaterialId = u32;

/// A Lambertian, opaque, two-sided surface material.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Material {
    /// The name in the source file (or `"default"`).
    pub name: String,
    /// Diffuse reflectance ρ per linear RGB channel, each in [0, 1].
    pub rho: [f64; 3],
}

impl Material {
    /// The grey default material (ρ = 0.8).
    pub(crate) fn default_grey() -> Self {
        Self {
            name: "default".to_owned(),
            rho: DEFAULT_REFLECTANCE,
        }
    }
}

/// One planar convex polygon of a mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    /// Indices into the mesh's `positions`, counter-clockwise about the
    /// face's Newell normal; at least 3, planar and convex (checked at load).
    pub indices: Vec<u32>,
    /// The face's material.
    pub material: MaterialId,
}

/// A mesh: world-space positions (metres, scene `scale` and node transforms
/// applied) and polygons indexing them.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// The name in the source file (OBJ object/group, glTF node or mesh).
    pub name: String,
    /// Vertex positions in world metres.
    pub positions: Vec<DVec3>,
    /// Planar convex polygons.
    pub polygons: Vec<Polygon>,
    /// Texture coordinates per position (glTF meshes whose material has a
    /// base-colour texture: the set the material names), else None.
    pub uvs: Option<Vec<[f64; 2]>>,
}

impl Mesh {
    /// The world-space bounds of the positions the polygons use.
    pub fn bounds(&self) -> Bounds3 {
        Bounds3::from_points(
            self.polygons
                .iter()
                .flat_map(|p| p.indices.iter().map(|&i| self.positions[i as usize])),
        )
    }
}

/// One world-space face as the renderer sees it: see [`crate::Scene::faces`].
#[derive(Debug, Clone, Copy)]
pub struct Face<'a> {
    /// Face id: the face's position in [`crate::Scene::faces`] order (meshes
    /// in order, polygons in order). Stable for a given scene.
    pub id: u32,
    /// Index of the mesh in [`crate::Scene::meshes`].
    pub mesh: usize,
    /// The polygon (indices into `positions`).
    pub polygon: &'a Polygon,
    /// The mesh's positions.
    pub positions: &'a [DVec3],
    /// The face's material.
    pub material: &'a Material,
}

impl Face<'_> {
    /// The face's vertices in world metres, in winding order.
    pub fn vertices(&self) -> impl ExactSizeIterator<Item = DVec3> + '_ {
        self.polygon
            .indices
            .iter()
            .map(|&i| self.positions[i as usize])
    }

    /// The vertices collected into a vector.
    pub fn vertex_vec(&self) -> Vec<DVec3> {
        self.vertices().collect()
    }

    /// Diffuse reflectance ρ (linear RGB).
    pub fn rho(&self) -> [f64; 3] {
        self.material.rho
    }

    /// Unit normal by Newell's method (right-hand rule about the winding).
    pub fn normal(&self) -> DVec3 {
        scanlux_geom::unit_normal(&self.vertex_vec()).unwrap_or(DVec3::Y)
    }
}

/// Removes polygon `p` of mesh `m` wherever `gone[m][p]` (one flag per
/// polygon of each mesh), keeping the others in order.
pub(crate) fn remove_polygons(meshes: &mut [Mesh], gone: &[Vec<bool>]) {
    for (mesh, gone) in meshes.iter_mut().zip(gone) {
        let mut k = 0;
        mesh.polygons.retain(|_| {
            k += 1;
            !gone[k - 1]
        });
    }
}

/// A face as read from a file, before validation.
pub(crate) struct RawFace {
    pub(crate) indices: Vec<u32>,
    pub(crate) material: MaterialId,
}

/// Validates a raw mesh once: finite positions, indices in range, degenerate
/// faces dropped, non-planar and non-convex faces split. Warnings are counted
/// per mesh (one warning per kind, not one per face).
pub(crate) fn build_mesh(
    file: &std::path::Path,
    name: String,
    positions: Vec<DVec3>,
    faces: Vec<RawFace>,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Mesh, SceneError> {
    check_positions(file, &name, &positions)?;
    let mut polygons = Vec::with_capacity(faces.len());
    let mut counts = FaceCounts::default();
    for (f, face) in faces.into_iter().enumerate() {
        if let Some(&bad) = face
            .indices
            .iter()
            .find(|&&i| i as usize >= positions.len())
        {
            return Err(SceneError::Geometry {
                path: file.to_path_buf(),
                element: format!("mesh \"{name}\", face {}", f + 1),
                message: format!(
                    "vertex index {} is out of range (the mesh has {} vertices); fix the face",
                    bad as u64 + 1,
                    positions.len()
                ),
            });
        }
        counts.add(&positions, face, &mut polygons);
    }
    counts.warn(&format!("{}: mesh \"{name}\"", file.display()), warnings);
    Ok(Mesh {
        name,
        positions,
        polygons,
        uvs: None,
    })
}

/// Refuses mesh `name`'s positions when one is not finite or lies beyond
/// [`MAX_COORDINATE_M`] (metres), naming the first such vertex.
fn check_positions(
    file: &std::path::Path,
    name: &str,
    positions: &[DVec3],
) -> Result<(), SceneError> {
    if let Some((i, p)) = positions.iter().enumerate().find(|(_, p)| !p.is_finite()) {
        return Err(SceneError::Geometry {
            path: file.to_path_buf(),
            element: format!("mesh \"{name}\", vertex {}", i + 1),
            message: format!(
                "coordinate {} is not a finite number; fix the vertex",
                Num3(p.to_array())
            ),
        });
    }
    if let Some((i, p)) = positions
        .iter()
        .enumerate()
        .find(|(_, p)| !(p.abs().max_element() <= MAX_COORDINATE_M))
    {
        return Err(SceneError::Geometry {
            path: file.to_path_buf(),
            element: format!("mesh \"{name}\", vertex {}", i + 1),
            message: format!(
                "position {} m lies beyond the ±{} m coordinate limit (MAX_COORDINATE_M); fix the vertex, the node transform or the scale",
                Num3(p.to_array()),
                Num(MAX_COORDINATE_M)
            ),
        });
    }
    Ok(())
}

/// How many of a mesh's faces were repaired or dropped, by kind.
#[derive(Default)]
struct FaceCounts {
    degenerate: usize,
    repeats: usize,
    non_planar: usize,
    non_convex: usize,
}

impl FaceCounts {
    /// Prepares `face` (indices in range of `positions`), pushes its
    /// polygon, or its triangles when it is split, onto `polygons`, and
    /// counts what was done to it.
    fn add(&mut self, positions: &[DVec3], face: RawFace, polygons: &mut Vec<Polygon>) {
        let prepared = prepare_face(positions, &face.indices);
        self.repeats += usize::from(prepared.removed_repeats);
        match prepared.outcome {
            Prepared::Kept(indices) => polygons.push(Polygon {
                indices,
                material: face.material,
            }),
            Prepared::Degenerate => self.degenerate += 1,
            Prepared::Split(reason, tris) => {
                match reason {
                    SplitReason::NonPlanar => self.non_planar += 1,
                    SplitReason::NonConvex => self.non_convex += 1,
                }
                polygons.extend(tris.into_iter().map(|t| Polygon {
                    indices: t.to_vec(),
                    material: face.material,
                }));
            }
        }
    }

    /// Pushes one warning at `loc` per kind of repair that happened.
    fn warn(&self, loc: &str, warnings: &mut Vec<LoadWarning>) {
        let mut warn = |kind, n: usize, what: &str| {
            if n > 0 {
                warnings.push(LoadWarning::new(
                    kind,
                    loc.to_owned(),
                    format!("{n} {what}"),
                ));
            }
        };
        warn(
            WarningKind::RepeatedVerticesRemoved,
            self.repeats,
            "face(s) had repeated consecutive vertices, removed",
        );
        warn(
            WarningKind::DegenerateFacesDropped,
            self.degenerate,
            "face(s) with zero area dropped",
        );
        warn(
            WarningKind::NonPlanarFacesSplit,
            self.non_planar,
            "non-planar face(s) split into triangles",
        );
        warn(
            WarningKind::NonConvexFacesSplit,
            self.non_convex,
            "non-convex face(s) split into triangles",
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn raw(indices: &[u32]) -> RawFace {
        RawFace {
            indices: indices.to_vec(),
            material: 0,
        }
    }

    #[test]
    fn out_of_range_index_and_nan_vertex_are_errors_naming_the_element() {
        let pts = vec![DVec3::ZERO, DVec3::X, DVec3::Y];
        let mut w = Vec::new();
        let e = build_mesh(
            Path::new("m.gltf"),
            "walls".into(),
            pts.clone(),
            vec![raw(&[0, 1, 2]), raw(&[0, 1, 7])],
            &mut w,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("face 2") && e.contains("index 8") && e.contains("3 vertices"),
            "{e}"
        );
        let mut bad = pts;
        bad[1].y = f64::INFINITY;
        let e = build_mesh(
            Path::new("m.gltf"),
            "walls".into(),
            bad,
            vec![raw(&[0, 1, 2])],
            &mut w,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("vertex 2") && e.contains("not a finite number"),
            "{e}"
        );
        assert!(w.is_empty());
    }
}
