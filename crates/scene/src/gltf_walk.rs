//! The scene walk's per-node work for glTF loading ([`crate::gltf_file`]):
//! a mesh's TRIANGLES primitives become faces with their material (ρ,
//! metallic-roughness, base-colour texture) and texture coordinates, and
//! KHR_lights_punctual lights and cameras on nodes are recorded in world
//! metres.

use std::collections::HashMap;
use std::path::Path;

use gltf::accessor::Dimensions;
use scanlux_geom::{DMat4, DVec3};

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::geometry::{Geometry, GltfCamera, GltfProjection, PunctualKind, PunctualLight};
use crate::gltf_accessor::{self, Elements, Expect, INDEX_INTEGERS, QUANTIZED_INTEGERS};
use crate::gltf_texture;
use crate::mesh::{Material, MaterialId, RawFace, build_mesh};
use crate::texture::{MaterialPbr, Texture, TextureId};

/// The state of one scene walk.
pub(crate) struct Walk<'a, 'w> {
    pub(crate) path: &'a Path,
    pub(crate) loc: String,
    pub(crate) buffers: &'a [gltf::buffer::Data],
    pub(crate) base: Option<&'a Path>,
    pub(crate) material_ids: HashMap<usize, MaterialId>,
    /// The TEXCOORD set of each textured glTF material (by glTF index).
    pub(crate) tex_coords: HashMap<usize, u32>,
    /// Vertices and triangles read so far, against the file's limits.
    pub(crate) counted: (usize, usize),
    /// Emissive materials become sources (no warning).
    pub(crate) emissive_sources: bool,
    pub(crate) geometry: &'a mut Geometry,
    pub(crate) warnings: &'w mut Vec<LoadWarning>,
}

/// POSITION: float, or any KHR_mesh_quantization integer type.
const POSITION: Expect = Expect {
    what: "POSITION",
    dimensions: Dimensions::Vec3,
    float: true,
    integers: QUANTIZED_INTEGERS,
    normalized: None,
};

/// TEXCOORD_n: float, or any KHR_mesh_quantization integer type (core
/// glTF: normalized u8/u16).
const TEXCOORD: Expect = Expect {
    what: "TEXCOORD",
    dimensions: Dimensions::Vec2,
    float: true,
    integers: QUANTIZED_INTEGERS,
    normalized: None,
};

/// A reflectance at or above this in any channel is warned about: matte
/// white paint is about 0.85, fresh snow about 0.9.
pub const HIGH_REFLECTANCE: f64 = 0.95;

/// Most texels all textures of one file may hold together: two images at
/// the per-image cap ([`crate::texture::MAX_TEXTURE_TEXELS`], 384 MiB of
/// f32 texels). Each material keeps its own copy (its factor is baked in),
/// so without a total a file could multiply one image by its material count.
pub(crate) const MAX_TOTAL_TEXELS: u64 = 2 * crate::texture::MAX_TEXTURE_TEXELS;

/// Indices: unsigned integers, not normalized.
const INDICES: Expect = Expect {
    what: "indices",
    dimensions: Dimensions::Scalar,
    float: false,
    integers: INDEX_INTEGERS,
    normalized: Some(false),
};

impl Walk<'_, '_> {
    /// Adds every primitive of `mesh`, placed by `to_metres`.
    pub(crate) fn mesh(
        &mut self,
        mesh: &gltf::Mesh<'_>,
        node_name: &str,
        to_metres: DMat4,
    ) -> Result<(), SceneError> {
        let flip = to_metres.determinant() < 0.0;
        let mesh_name = mesh.name().unwrap_or("mesh");
        for (p, primitive) in mesh.primitives().enumerate() {
            let label = format!("{node_name}/{mesh_name}#{p}");
            let element = format!(
                "mesh {} \"{mesh_name}\", primitive {p} (node \"{node_name}\")",
                mesh.index()
            );
            let fail = |m: String| SceneError::Gltf {
                path: self.path.to_path_buf(),
                message: format!("{element}: {m}"),
            };
            let Some(position_accessor) = self.position_accessor(&primitive, &label) else {
                continue;
            };
            if position_accessor.view().is_none() && position_accessor.sparse().is_none() {
                return Err(fail(format!(
                    "POSITION accessor {} has no bufferView and no sparse data (a compressed \
                     primitive without fallback?); re-export the file uncompressed",
                    position_accessor.index()
                )));
            }
            let positions =
                gltf_accessor::read(&position_accessor, self.buffers, POSITION).map_err(fail)?;
            // After the read, which checked the accessor against its buffer
            // (itself capped): the totals over the file are bounded here.
            crate::limits::check_gltf_counts(self.path, &label, &primitive, &mut self.counted)?;
            let positions: Vec<DVec3> = (0..positions.len())
                .map(|i| {
                    let q = positions.get(i);
                    to_metres.transform_point3(DVec3::new(q[0], q[1], q[2]))
                })
                .collect();
            let indices = self.indices(&primitive, positions.len()).map_err(fail)?;
            let material = self.material(&primitive, &label)?;
            let uvs = self
                .uvs(&primitive, &label, positions.len())
                .map_err(fail)?;
            let faces = indices
                .chunks(3)
                .map(|t| {
                    let mut indices = t.to_vec();
                    if flip {
                        indices.reverse();
                    }
                    RawFace { indices, material }
                })
                .collect();
            let mut built = build_mesh(self.path, label, positions, faces, self.warnings)?;
            built.uvs = uvs;
            self.geometry.push_mesh(built);
        }
        Ok(())
    }

    /// The POSITION accessor of a TRIANGLES primitive (None, with a
    /// warning, for another mode or a primitive without POSITION: skipped).
    fn position_accessor<'g>(
        &mut self,
        primitive: &gltf::Primitive<'g>,
        label: &str,
    ) -> Option<gltf::Accessor<'g>> {
        if primitive.mode() != gltf::mesh::Mode::Triangles {
            self.warnings.push(LoadWarning::new(
                WarningKind::UnsupportedPrimitive,
                format!("{}: {label}", self.loc),
                format!(
                    "primitive mode {:?} skipped; only TRIANGLES are loaded",
                    primitive.mode()
                ),
            ));
            return None;
        }
        let accessor = primitive.get(&gltf::Semantic::Positions);
        if accessor.is_none() {
            self.warnings.push(LoadWarning::new(
                WarningKind::UnsupportedPrimitive,
                format!("{}: {label}", self.loc),
                "primitive has no POSITION attribute; skipped",
            ));
        }
        accessor
    }

    /// The primitive's vertex indices, or `0..vertices` without an index
    /// accessor (`Err`: what is wrong with the accessor).
    fn indices(
        &self,
        primitive: &gltf::Primitive<'_>,
        vertices: usize,
    ) -> Result<Vec<u32>, String> {
        let Some(a) = primitive.indices() else {
            return Ok((0..vertices as u32).collect());
        };
        if a.view().is_none() && a.sparse().is_none() {
            return Err(format!(
                "index accessor {} has no bufferView (all indices 0); give it one or drop `indices`",
                a.index()
            ));
        }
        let e: Elements = gltf_accessor::read(&a, self.buffers, INDICES)?;
        // Integer components of at most 32 bits: exact in f64.
        Ok(e.values.iter().map(|&v| v as u32).collect())
    }

    /// The material id of a primitive's material, added on first use, with
    /// its metallic-roughness parameters and base-colour texture.
    fn material(
        &mut self,
        primitive: &gltf::Primitive<'_>,
        label: &str,
    ) -> Result<MaterialId, SceneError> {
        let m = primitive.material();
        let Some(i) = m.index() else {
            self.warnings.push(LoadWarning::new(
                WarningKind::MissingMaterial,
                format!("{}: {label}", self.loc),
                "primitive has no material; ρ = 0.8 grey used",
            ));
            return Ok(self.geometry.default_material());
        };
        if let Some(&id) = self.material_ids.get(&i) {
            return Ok(id);
        }
        let name = m
            .name()
            .map(str::to_owned)
            .unwrap_or_else(|| format!("material {i}"));
        let element = format!("material {i} \"{name}\"");
        let mut pbr = pbr_factors(&m).map_err(|message| SceneError::Geometry {
            path: self.path.to_path_buf(),
            element: element.clone(),
            message,
        })?;
        let diffuse = pbr.base_color.map(|c| c * (1.0 - pbr.metallic));
        let texture = gltf_texture::base_color_texture(&m, diffuse, self.buffers, self.base)
            .map_err(|message| self.gltf_error(&element, message))?;
        let rho = texture.as_ref().map_or(diffuse, Texture::mean);
        self.material_warnings(&element, &pbr, diffuse, rho, texture.is_some());
        if let Some(t) = &texture {
            self.check_texel_total(&element, t)?;
        }
        pbr.texture = texture.map(|t| {
            self.tex_coords.insert(i, t.tex_coord);
            self.geometry.textures.push(t);
            (self.geometry.textures.len() - 1) as TextureId
        });
        let id = self
            .geometry
            .add_material(Material { name, rho }, &self.loc, self.warnings);
        self.geometry.material_pbr.push((id, pbr));
        self.material_ids.insert(i, id);
        Ok(id)
    }

    /// A [`SceneError::Gltf`] about `element` of this file.
    fn gltf_error(&self, element: &str, message: String) -> SceneError {
        SceneError::Gltf {
            path: self.path.to_path_buf(),
            message: format!("{element}: {message}"),
        }
    }

    /// Warnings about a material (`element`) read as `pbr`, with diffuse
    /// part `diffuse` and mean ρ `rho` (`textured`: the mean of its
    /// texture): metallic, emissive without becoming a source, ρ at or above
    /// [`HIGH_REFLECTANCE`].
    fn material_warnings(
        &mut self,
        element: &str,
        pbr: &MaterialPbr,
        diffuse: [f64; 3],
        rho: [f64; 3],
        textured: bool,
    ) {
        let (metallic, emissive) = (pbr.metallic, pbr.emissive);
        let at = format!("{}: {element}", self.loc);
        if metallic > 0.0 {
            self.warnings.push(LoadWarning::new(
                WarningKind::MetallicMaterial,
                at.clone(),
                format!(
                    "metallicFactor {metallic} (1 when the file omits it): scanlux uses the diffuse part \
                     ρ = baseColor·(1 − metallic) = {diffuse:.3?}; set metallicFactor 0 for a matte surface"
                ),
            ));
        }
        if !self.emissive_sources && emissive.iter().any(|&e| e > 0.0) {
            self.warnings.push(LoadWarning::new(
                WarningKind::EmissiveMaterial,
                at.clone(),
                format!(
                    "emissive {emissive:.3?}: its faces do not emit light; set [scene] \
                     emissive_luminance (cd/m² per unit of emissive) to make them area sources, or \
                     add an area [[light]] where it should shine"
                ),
            ));
        }
        // A material whose faces become sources reflects nothing.
        let source = self.emissive_sources && emissive.iter().any(|&e| e > 0.0);
        if !source && rho.iter().any(|&r| r >= HIGH_REFLECTANCE) {
            self.warnings.push(LoadWarning::new(
                WarningKind::HighReflectance,
                at,
                format!(
                    "ρ = {rho:.3?}{} reaches {HIGH_REFLECTANCE} in a channel; few real surfaces reflect \
                     that much (white paint ≈ 0.85), check the value",
                    if textured { " (texture mean)" } else { "" }
                ),
            ));
        }
    }

    /// Refuses texture `t` of material `element` if it would bring the
    /// textures held past [`MAX_TOTAL_TEXELS`].
    fn check_texel_total(&self, element: &str, t: &Texture) -> Result<(), SceneError> {
        let held: u64 = self
            .geometry
            .textures
            .iter()
            .map(|t| u64::from(t.width) * u64::from(t.height))
            .sum();
        let total = held + u64::from(t.width) * u64::from(t.height);
        if total > MAX_TOTAL_TEXELS {
            return Err(self.gltf_error(
                element,
                format!(
                    "the textures reach {total} texels, more than the {MAX_TOTAL_TEXELS} \
                     scanlux holds (each material keeps its own copy); use fewer or smaller images"
                ),
            ));
        }
        Ok(())
    }

    /// The texture coordinates a textured material reads from `primitive`
    /// (None: untextured, or the set is missing, with a warning).
    fn uvs(
        &mut self,
        primitive: &gltf::Primitive<'_>,
        label: &str,
        vertices: usize,
    ) -> Result<Option<Vec<[f64; 2]>>, String> {
        let Some(&set) = primitive
            .material()
            .index()
            .and_then(|i| self.tex_coords.get(&i))
        else {
            return Ok(None);
        };
        let Some(a) = primitive.get(&gltf::Semantic::TexCoords(set)) else {
            self.warnings.push(LoadWarning::new(
                WarningKind::MissingTexCoords,
                format!("{}: {label}", self.loc),
                format!(
                    "the material's texture reads TEXCOORD_{set}, which the primitive lacks; \
                     the texture's mean ρ is used"
                ),
            ));
            return Ok(None);
        };
        let e = gltf_accessor::read(&a, self.buffers, TEXCOORD)?;
        if e.len() != vertices {
            return Err(format!(
                "TEXCOORD_{set} accessor {} has {} elements but POSITION has {vertices}",
                a.index(),
                e.len()
            ));
        }
        Ok(Some(
            (0..e.len()).map(|k| [e.get(k)[0], e.get(k)[1]]).collect(),
        ))
    }

    /// Records a KHR_lights_punctual light on `node`.
    pub(crate) fn light(
        &mut self,
        node: &gltf::Node<'_>,
        light: &gltf::khr_lights_punctual::Light<'_>,
        node_name: &str,
        world: DMat4,
        to_metres: DMat4,
    ) {
        let position = to_metres.transform_point3(DVec3::ZERO);
        let direction = world.transform_vector3(DVec3::NEG_Z).normalize_or_zero();
        let kind = match light.kind() {
            gltf::khr_lights_punctual::Kind::Point => PunctualKind::Point,
            gltf::khr_lights_punctual::Kind::Directional => PunctualKind::Directional,
            gltf::khr_lights_punctual::Kind::Spot {
                inner_cone_angle,
                outer_cone_angle,
            } => PunctualKind::Spot {
                inner_rad: inner_cone_angle.into(),
                outer_rad: outer_cone_angle.into(),
            },
        };
        self.geometry.lights.push(PunctualLight {
            name: light
                .name()
                .map(str::to_owned)
                .unwrap_or_else(|| node_name.to_owned()),
            node: node.index(),
            kind,
            position,
            direction,
            color: light.color().map(f64::from),
            intensity: light.intensity().into(),
            range: light.range().map(f64::from),
        });
    }

    /// Records a camera on `node`: eye at the node's origin, looking down
    /// its −Z with +Y up (glTF §3.10), in world metres.
    pub(crate) fn camera(
        &mut self,
        node: &gltf::Node<'_>,
        camera: &gltf::Camera<'_>,
        node_name: &str,
        to_metres: DMat4,
    ) {
        let projection = match camera.projection() {
            gltf::camera::Projection::Perspective(p) => GltfProjection::Perspective {
                yfov_rad: p.yfov().into(),
                aspect_ratio: p.aspect_ratio().map(f64::from),
            },
            gltf::camera::Projection::Orthographic(_) => GltfProjection::Orthographic,
        };
        self.geometry.cameras.push(GltfCamera {
            index: camera.index(),
            name: camera.name().map(str::to_owned),
            node: node.index(),
            node_name: node_name.to_owned(),
            eye: to_metres.transform_point3(DVec3::ZERO),
            forward: to_metres.transform_vector3(DVec3::NEG_Z),
            up: to_metres.transform_vector3(DVec3::Y),
            projection,
        });
    }
}

/// A glTF material's checked factors: `baseColorFactor` RGB in [0, 1],
/// `metallicFactor` and `roughnessFactor` in [0, 1], and `emissiveFactor` ×
/// KHR_materials_emissive_strength; no texture yet. `Err`: what is wrong.
fn pbr_factors(m: &gltf::Material<'_>) -> Result<MaterialPbr, String> {
    let pbr = m.pbr_metallic_roughness();
    let c = pbr.base_color_factor();
    let base_color: [f64; 3] = [c[0].into(), c[1].into(), c[2].into()];
    if base_color
        .iter()
        .any(|v| !(v.is_finite() && (0.0..=1.0).contains(v)))
    {
        return Err(format!(
            "baseColorFactor {base_color:?} has a channel outside [0, 1]: a reflectance above 1 \
             creates light; give linear values in [0, 1]"
        ));
    }
    let metallic = f64::from(pbr.metallic_factor());
    let roughness = f64::from(pbr.roughness_factor());
    for (key, v) in [("metallicFactor", metallic), ("roughnessFactor", roughness)] {
        if !(0.0..=1.0).contains(&v) {
            return Err(format!("{key} = {v} must lie in [0, 1]"));
        }
    }
    let strength = m.emissive_strength().map_or(1.0, f64::from);
    Ok(MaterialPbr {
        base_color,
        metallic,
        roughness,
        emissive: m.emissive_factor().map(|e| f64::from(e) * strength),
        texture: None,
    })
}
