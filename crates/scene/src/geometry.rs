//! What a geometry file yields: meshes, materials and (glTF) punctual lights.

use scanlux_geom::DVec3;

use crate::error::{LoadWarning, WarningKind};
use crate::mesh::{Material, MaterialId, Mesh};

/// A KHR_lights_punctual light as read from a glTF node, in world metres.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PunctualLight {
    /// The light's name, or the node's, or `"light N"`.
    pub(crate) name: String,
    /// The glTF node index the light is attached to.
    pub(crate) node: usize,
    /// Point, spot or directional, with the spot's cone angles (radians).
    pub(crate) kind: PunctualKind,
    /// World position (node origin), metres.
    pub(crate) position: DVec3,
    /// World direction of the node's −Z axis (unit).
    pub(crate) direction: DVec3,
    /// Linear RGB colour.
    pub(crate) color: [f64; 3],
    /// cd (point, spot: inside the inner cone) or lux (directional).
    pub(crate) intensity: f64,
    /// The `range` hint, if any (ignored, with a warning).
    pub(crate) range: Option<f64>,
}

/// The three KHR_lights_punctual types.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum PunctualKind {
    Point,
    Spot { inner_rad: f64, outer_rad: f64 },
    Directional,
}

/// A glTF camera placed by a node of the loaded scene, in world metres.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GltfCamera {
    /// Index in the file's `cameras`.
    pub(crate) index: usize,
    /// The camera's `name`, if any.
    pub(crate) name: Option<String>,
    /// The node it hangs on.
    pub(crate) node: usize,
    /// The node's name (or `node N`).
    pub(crate) node_name: String,
    /// Eye: the node's origin, metres.
    pub(crate) eye: DVec3,
    /// The node's −Z in world space (not normalised).
    pub(crate) forward: DVec3,
    /// The node's +Y in world space (not normalised).
    pub(crate) up: DVec3,
    /// The projection.
    pub(crate) projection: GltfProjection,
}

/// A glTF camera's projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum GltfProjection {
    /// `yfov` (radians) and the optional `aspectRatio` (width / height).
    Perspective {
        yfov_rad: f64,
        aspect_ratio: Option<f64>,
    },
    /// Orthographic (scanlux renders pinhole views only).
    Orthographic,
}

/// Meshes, materials and punctual lights of one geometry file.
#[derive(Debug, Default)]
pub(crate) struct Geometry {
    pub(crate) meshes: Vec<crate::mesh::Mesh>,
    pub(crate) materials: Vec<Material>,
    default_id: Option<MaterialId>,
    pub(crate) lights: Vec<PunctualLight>,
    /// glTF cameras on nodes of the loaded scene, in walk order.
    pub(crate) cameras: Vec<GltfCamera>,
    /// Base-colour textures (glTF).
    pub(crate) textures: Vec<crate::texture::Texture>,
    /// The metallic-roughness parameters of glTF materials, by material id.
    pub(crate) material_pbr: Vec<(MaterialId, crate::texture::MaterialPbr)>,
}

impl Geometry {
    /// The id of the grey default material, added on first use.
    pub(crate) fn default_material(&mut self) -> MaterialId {
        if let Some(id) = self.default_id {
            return id;
        }
        let id = self.materials.len() as MaterialId;
        self.materials.push(Material::default_grey());
        self.default_id = Some(id);
        id
    }

    /// Adds a material, clamping ρ into [0, 1] (non-finite → 0.8) with a warning.
    pub(crate) fn add_material(
        &mut self,
        mut material: Material,
        location: &str,
        warnings: &mut Vec<LoadWarning>,
    ) -> MaterialId {
        let original = material.rho;
        for c in &mut material.rho {
            *c = if c.is_finite() {
                c.clamp(0.0, 1.0)
            } else {
                0.8
            };
        }
        if original != material.rho {
            warnings.push(LoadWarning::new(
                WarningKind::ReflectanceClamped,
                location.to_owned(),
                format!(
                    "material \"{}\": reflectance {:?} is outside [0, 1]; using {:?}",
                    material.name, original, material.rho
                ),
            ));
        }
        let id = self.materials.len() as MaterialId;
        self.materials.push(material);
        id
    }

    /// Appends a validated mesh.
    pub(crate) fn push_mesh(&mut self, mesh: Mesh) {
        self.meshes.push(mesh);
    }
}
