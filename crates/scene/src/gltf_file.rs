//! glTF 2.0 loading (.gltf with .bin buffers, or .glb) through the gltf crate.
//!
//! The default scene (or the first, or the one `[scene] gltf_scene` names) is
//! walked from its root nodes; each node's world transform is the product of
//! its ancestors' local transforms, and a mesh is placed once per node that
//! uses it (instancing by node) and, with EXT_mesh_gpu_instancing, once per
//! instance (world = node × T·R·S of the instance). Every primitive of mode
//! TRIANGLES becomes faces (others are skipped with a warning);
//! `baseColorFactor` (RGB) becomes ρ. KHR_lights_punctual lights on nodes are
//! returned with world position and the node's −Z direction; cameras on
//! nodes with their world eye, forward (−Z) and up (+Y).
//!
//! Accessors are read by [`crate::gltf_accessor`]: float or
//! KHR_mesh_quantization integer attributes (normalized or not), sparse
//! accessors, every range checked first.
//!
//! Required extensions: those in [`HANDLED_EXTENSIONS`] load; compressed
//! geometry is refused with the command that writes it uncompressed
//! ([`refusal`]), anything else by name.

use std::collections::HashMap;
use std::path::Path;

use gltf::accessor::{DataType, Dimensions};
use scanlux_geom::{DMat4, DVec3, DVec4};

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::geometry::{Geometry, GltfCamera, GltfProjection, PunctualKind, PunctualLight};
use crate::gltf_accessor::{self, Elements, Expect, INDEX_INTEGERS, QUANTIZED_INTEGERS};
use crate::gltf_texture;
use crate::mesh::{Material, MaterialId, RawFace, build_mesh};
use crate::texture::{MaterialPbr, Texture, TextureId};

/// Extensions scanlux reads, so a file may list them in `extensionsRequired`.
pub const HANDLED_EXTENSIONS: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_mesh_quantization",
    "EXT_mesh_gpu_instancing",
    "KHR_texture_transform",
    "KHR_materials_emissive_strength",
];

/// Why a required extension is refused and what to run instead, for the
/// extensions real tools write that scanlux does not decode. The commands
/// were checked with gltf-transform 4.5.1 and gltfpack 1.3.0 (`gltf-pipeline`
/// without `-d` keeps Draco compression, so it is not suggested).
pub fn refusal(extension: &str) -> Option<&'static str> {
    match extension {
        "KHR_draco_mesh_compression" => Some(
            "its meshes are Draco-compressed, which scanlux cannot decode (there is no maintained \
             Rust Draco decoder); write it uncompressed with `npx @gltf-transform/cli copy in.glb out.glb`",
        ),
        "EXT_meshopt_compression" => Some(
            "its buffers are meshopt-compressed, which scanlux does not decode; write it \
             uncompressed with `gltfpack -i in.glb -o out.glb` (no `-c`/`-cc`) or \
             `npx @gltf-transform/cli copy in.glb out.glb`",
        ),
        _ => None,
    }
}

/// Which glTF scene or camera the scene file asks for: by index or by name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum GltfRef {
    /// Position in the file's `scenes` / `cameras` array.
    Index(usize),
    /// The element's `name` (for cameras, the camera's or its node's name).
    Name(String),
}

impl std::fmt::Display for GltfRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GltfRef::Index(i) => write!(f, "{i}"),
            GltfRef::Name(n) => write!(f, "\"{n}\""),
        }
    }
}

/// Loader options from the scene file.
#[derive(Debug, Clone, Default)]
pub(crate) struct GeometryOptions {
    /// `[scene] gltf_scene`: the scene to load (default: the file's default
    /// scene, or its first).
    pub(crate) scene: Option<GltfRef>,
    /// `[scene] emissive_luminance` is given: emissive materials become
    /// sources, so they are not warned about.
    pub(crate) emissive_sources: bool,
}

/// Parses glTF JSON or GLB bytes; external buffers are read relative to
/// `base` (None: only embedded / data-URI buffers). `scale` is metres per
/// model unit, applied after the node transforms.
pub(crate) fn parse_gltf(
    path: &Path,
    bytes: &[u8],
    base: Option<&Path>,
    scale: f64,
    options: &GeometryOptions,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Geometry, SceneError> {
    let err = |message: String| SceneError::Gltf {
        path: path.to_path_buf(),
        message,
    };
    check_glb_header(bytes).map_err(&err)?;
    let gltf = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| err(e.to_string()))?;
    let gltf::Gltf { document, blob } = gltf;
    let mut root = document.into_json();
    accept_required_extensions(&mut root).map_err(&err)?;
    check_accessor_indices(&root).map_err(&err)?;
    check_images(&root).map_err(&err)?;
    let document = gltf::Document::from_json(root).map_err(|e| err(e.to_string()))?;
    crate::limits::check_gltf_buffers(path, &document, base)?;
    let buffers = gltf::import_buffers(&document, base, blob).map_err(|e| err(e.to_string()))?;
    let mut geometry = Geometry::default();
    let Some(scene) = choose_scene(&document, options.scene.as_ref()).map_err(&err)? else {
        return Ok(geometry);
    };
    let mut walk = Walk {
        path,
        loc: path.display().to_string(),
        buffers: &buffers,
        base,
        material_ids: HashMap::new(),
        tex_coords: HashMap::new(),
        counted: (0, 0),
        emissive_sources: options.emissive_sources,
        geometry: &mut geometry,
        warnings,
    };
    let node_count = document.nodes().len();
    let mut visited = vec![false; node_count];
    let mut stack: Vec<(gltf::Node, DMat4)> = scene.nodes().map(|n| (n, DMat4::IDENTITY)).collect();
    stack.reverse();
    let world_scale = DMat4::from_scale(DVec3::splat(scale));
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut visited[node.index()], true) {
            return Err(err(format!(
                "node {} is reached twice (a cycle or a shared child); the node hierarchy must be a tree",
                node.index()
            )));
        }
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let world = parent * local;
        if !world.is_finite() {
            return Err(SceneError::Geometry {
                path: path.to_path_buf(),
                element: format!("node {}", node.index()),
                message: "its transform is not finite; fix the node's matrix/TRS".to_owned(),
            });
        }
        let to_metres = world_scale * world;
        let node_name = node
            .name()
            .map(str::to_owned)
            .unwrap_or_else(|| format!("node {}", node.index()));
        if let Some(mesh) = node.mesh() {
            let per_instance: usize = mesh
                .primitives()
                .map(|p| {
                    p.indices()
                        .or_else(|| p.get(&gltf::Semantic::Positions))
                        .map_or(0, |a| a.count() / 3)
                })
                .sum();
            let max_instances = MAX_INSTANCED_FACES / per_instance.max(1);
            let instances = instance_transforms(&node, &document, &buffers, max_instances)
                .map_err(|m| {
                    err(format!(
                        "node {} \"{node_name}\": EXT_mesh_gpu_instancing: {m}",
                        node.index()
                    ))
                })?;
            match instances {
                None => walk.mesh(&mesh, &node_name, to_metres)?,
                Some(list) => {
                    for (k, t) in list.iter().enumerate() {
                        let name = format!("{node_name}[instance {k}]");
                        walk.mesh(&mesh, &name, to_metres * *t)?;
                    }
                }
            }
        }
        if let Some(light) = node.light() {
            walk.light(&node, &light, &node_name, world, to_metres);
        }
        if let Some(camera) = node.camera() {
            walk.camera(&node, &camera, &node_name, to_metres);
        }
        let mut children: Vec<_> = node.children().map(|c| (c, world)).collect();
        children.reverse();
        stack.extend(children);
    }
    Ok(geometry)
}

/// The state of one scene walk.
struct Walk<'a, 'w> {
    path: &'a Path,
    loc: String,
    buffers: &'a [gltf::buffer::Data],
    base: Option<&'a Path>,
    material_ids: HashMap<usize, MaterialId>,
    /// The TEXCOORD set of each textured glTF material (by glTF index).
    tex_coords: HashMap<usize, u32>,
    /// Vertices and triangles read so far, against the file's limits.
    counted: (usize, usize),
    /// Emissive materials become sources (no warning).
    emissive_sources: bool,
    geometry: &'a mut Geometry,
    warnings: &'w mut Vec<LoadWarning>,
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
pub const MAX_TOTAL_TEXELS: u64 = 2 * crate::texture::MAX_TEXTURE_TEXELS;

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
    fn mesh(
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
            if primitive.mode() != gltf::mesh::Mode::Triangles {
                self.warnings.push(LoadWarning::new(
                    WarningKind::UnsupportedPrimitive,
                    format!("{}: {label}", self.loc),
                    format!(
                        "primitive mode {:?} skipped; only TRIANGLES are loaded",
                        primitive.mode()
                    ),
                ));
                continue;
            }
            let Some(position_accessor) = primitive.get(&gltf::Semantic::Positions) else {
                self.warnings.push(LoadWarning::new(
                    WarningKind::UnsupportedPrimitive,
                    format!("{}: {label}", self.loc),
                    "primitive has no POSITION attribute; skipped",
                ));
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
            let indices: Vec<u32> = match primitive.indices() {
                Some(a) => {
                    if a.view().is_none() && a.sparse().is_none() {
                        return Err(fail(format!(
                            "index accessor {} has no bufferView (all indices 0); give it one or drop `indices`",
                            a.index()
                        )));
                    }
                    let e: Elements =
                        gltf_accessor::read(&a, self.buffers, INDICES).map_err(fail)?;
                    // Integer components of at most 32 bits: exact in f64.
                    e.values.iter().map(|&v| v as u32).collect()
                }
                None => (0..positions.len() as u32).collect(),
            };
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
        let fail = |message: String| SceneError::Geometry {
            path: self.path.to_path_buf(),
            element: element.clone(),
            message,
        };
        let pbr = m.pbr_metallic_roughness();
        let c = pbr.base_color_factor();
        let base_color: [f64; 3] = [c[0].into(), c[1].into(), c[2].into()];
        if base_color
            .iter()
            .any(|v| !(v.is_finite() && (0.0..=1.0).contains(v)))
        {
            return Err(fail(format!(
                "baseColorFactor {base_color:?} has a channel outside [0, 1]: a reflectance above 1 \
                 creates light; give linear values in [0, 1]"
            )));
        }
        let metallic = f64::from(pbr.metallic_factor());
        let roughness = f64::from(pbr.roughness_factor());
        for (key, v) in [("metallicFactor", metallic), ("roughnessFactor", roughness)] {
            if !(0.0..=1.0).contains(&v) {
                return Err(fail(format!("{key} = {v} must lie in [0, 1]")));
            }
        }
        let diffuse = base_color.map(|c| c * (1.0 - metallic));
        let texture = gltf_texture::base_color_texture(&m, diffuse, self.buffers, self.base)
            .map_err(|message| SceneError::Gltf {
                path: self.path.to_path_buf(),
                message: format!("{element}: {message}"),
            })?;
        let strength = m.emissive_strength().map_or(1.0, f64::from);
        let emissive = m.emissive_factor().map(|e| f64::from(e) * strength);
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
        let rho = texture.as_ref().map_or(diffuse, Texture::mean);
        // A material whose faces become sources reflects nothing.
        let source = self.emissive_sources && emissive.iter().any(|&e| e > 0.0);
        if !source && rho.iter().any(|&r| r >= HIGH_REFLECTANCE) {
            self.warnings.push(LoadWarning::new(
                WarningKind::HighReflectance,
                at,
                format!(
                    "ρ = {rho:.3?}{} reaches {HIGH_REFLECTANCE} in a channel; few real surfaces reflect \
                     that much (white paint ≈ 0.85), check the value",
                    if texture.is_some() { " (texture mean)" } else { "" }
                ),
            ));
        }
        if let Some(t) = &texture {
            let held: u64 = self
                .geometry
                .textures
                .iter()
                .map(|t| u64::from(t.width) * u64::from(t.height))
                .sum();
            let total = held + u64::from(t.width) * u64::from(t.height);
            if total > MAX_TOTAL_TEXELS {
                return Err(SceneError::Gltf {
                    path: self.path.to_path_buf(),
                    message: format!(
                        "{element}: the textures reach {total} texels, more than the {MAX_TOTAL_TEXELS} \
                         scanlux holds (each material keeps its own copy); use fewer or smaller images"
                    ),
                });
            }
        }
        let texture = texture.map(|t| {
            self.tex_coords.insert(i, t.tex_coord);
            self.geometry.textures.push(t);
            (self.geometry.textures.len() - 1) as TextureId
        });
        let id = self
            .geometry
            .add_material(Material { name, rho }, &self.loc, self.warnings);
        self.geometry.material_pbr.push((
            id,
            MaterialPbr {
                base_color,
                metallic,
                roughness,
                emissive,
                texture,
            },
        ));
        self.material_ids.insert(i, id);
        Ok(id)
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
    fn light(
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
    fn camera(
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

/// The scene to walk: the one asked for, else the default, else the first.
fn choose_scene<'d>(
    document: &'d gltf::Document,
    wanted: Option<&GltfRef>,
) -> Result<Option<gltf::Scene<'d>>, String> {
    let Some(wanted) = wanted else {
        return Ok(document
            .default_scene()
            .or_else(|| document.scenes().next()));
    };
    let found = document.scenes().find(|s| match wanted {
        GltfRef::Index(i) => s.index() == *i,
        GltfRef::Name(n) => s.name() == Some(n.as_str()),
    });
    found.map(Some).ok_or_else(|| {
        let list: Vec<String> = document
            .scenes()
            .map(|s| match s.name() {
                Some(n) => format!("{} \"{n}\"", s.index()),
                None => s.index().to_string(),
            })
            .collect();
        format!(
            "[scene] gltf_scene = {wanted}: the file has no such scene; its scenes are: {}",
            if list.is_empty() {
                "none".to_owned()
            } else {
                list.join(", ")
            }
        )
    })
}

/// Removes the extensions scanlux handles from `extensionsRequired` (the
/// gltf crate's validation refuses any it does not model itself) and refuses
/// the rest, one line naming the extension and what to do.
fn accept_required_extensions(root: &mut gltf::json::Root) -> Result<(), String> {
    if let Some(ext) = root
        .extensions_required
        .iter()
        .find(|e| !HANDLED_EXTENSIONS.contains(&e.as_str()))
    {
        return Err(match refusal(ext) {
            Some(why) => format!("the file requires {ext}: {why}"),
            None => format!(
                "the file requires the extension {ext}, which scanlux does not read \
                 (it reads {}); export the file without it",
                HANDLED_EXTENSIONS.join(", ")
            ),
        });
    }
    root.extensions_required.clear();
    Ok(())
}

/// Most faces one EXT_mesh_gpu_instancing node may expand to (2²⁴): each
/// instance becomes its own world-space mesh, so a small file could
/// otherwise ask for unbounded memory; 16 M faces is far beyond a room.
pub const MAX_INSTANCED_FACES: usize = 1 << 24;

/// EXT_mesh_gpu_instancing TRANSLATION: float or quantized integers.
const INSTANCE_TRANSLATION: Expect = Expect {
    what: "TRANSLATION",
    dimensions: Dimensions::Vec3,
    float: true,
    integers: QUANTIZED_INTEGERS,
    normalized: None,
};

/// EXT_mesh_gpu_instancing ROTATION: float or normalized signed integers.
const INSTANCE_ROTATION: Expect = Expect {
    what: "ROTATION",
    dimensions: Dimensions::Vec4,
    float: true,
    integers: &[DataType::I8, DataType::I16],
    normalized: Some(true),
};

/// EXT_mesh_gpu_instancing SCALE: float or quantized integers.
const INSTANCE_SCALE: Expect = Expect {
    what: "SCALE",
    dimensions: Dimensions::Vec3,
    float: true,
    integers: QUANTIZED_INTEGERS,
    normalized: None,
};

/// The per-instance T·R·S matrices of a node's EXT_mesh_gpu_instancing
/// (None: the node is not instanced). Missing attributes are identity; all
/// given attributes must have the same count, at most `max_instances`
/// (checked before reading); rotations are normalised and must not be zero.
fn instance_transforms(
    node: &gltf::Node<'_>,
    document: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    max_instances: usize,
) -> Result<Option<Vec<DMat4>>, String> {
    let Some(ext) = node.extension_value("EXT_mesh_gpu_instancing") else {
        return Ok(None);
    };
    let Some(attributes) = ext.get("attributes").and_then(|a| a.as_object()) else {
        return Err("the extension has no `attributes` object".to_owned());
    };
    let document_accessors: Vec<gltf::Accessor<'_>> = document.accessors().collect();
    let read = |key: &str, expect: Expect| -> Result<Option<Elements>, String> {
        let Some(v) = attributes.get(key) else {
            return Ok(None);
        };
        let index = v
            .as_u64()
            .and_then(|i| usize::try_from(i).ok())
            .ok_or_else(|| format!("{key} = {v} is not an accessor index"))?;
        let a = document_accessors.get(index).ok_or_else(|| {
            format!(
                "{key} names accessor {index} but the file has {}",
                document_accessors.len()
            )
        })?;
        if a.count() > max_instances {
            return Err(format!(
                "{key} accessor {index} has {} instances; with this mesh that is more than the \
                 {MAX_INSTANCED_FACES} faces scanlux expands; reduce the instances",
                a.count()
            ));
        }
        gltf_accessor::read(a, buffers, expect).map(Some)
    };
    let t = read("TRANSLATION", INSTANCE_TRANSLATION)?;
    let r = read("ROTATION", INSTANCE_ROTATION)?;
    let s = read("SCALE", INSTANCE_SCALE)?;
    if let Some(key) = attributes.keys().find(|k| {
        !matches!(k.as_str(), "TRANSLATION" | "ROTATION" | "SCALE") && !k.starts_with('_')
    }) {
        return Err(format!(
            "attribute {key} is not TRANSLATION, ROTATION or SCALE; remove it"
        ));
    }
    let counts: Vec<usize> = [&t, &r, &s]
        .iter()
        .filter_map(|e| e.as_ref().map(Elements::len))
        .collect();
    let Some(&n) = counts.first() else {
        return Err("`attributes` names none of TRANSLATION, ROTATION, SCALE".to_owned());
    };
    if counts.iter().any(|&c| c != n) {
        return Err(format!(
            "TRANSLATION, ROTATION and SCALE have different counts {counts:?}; they must be equal"
        ));
    }
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let tr = t
            .as_ref()
            .map_or(DVec3::ZERO, |e| DVec3::from_slice(e.get(k)));
        let sc = s
            .as_ref()
            .map_or(DVec3::ONE, |e| DVec3::from_slice(e.get(k)));
        let rot = match &r {
            None => DMat4::IDENTITY,
            Some(e) => {
                let q = DVec4::from_slice(e.get(k));
                if !(q.length() > 0.0) {
                    return Err(format!("ROTATION of instance {k} is the zero quaternion"));
                }
                rotation(q.normalize())
            }
        };
        out.push(DMat4::from_translation(tr) * rot * DMat4::from_scale(sc));
    }
    Ok(Some(out))
}

/// The rotation matrix of the unit quaternion (x, y, z, w).
fn rotation(q: DVec4) -> DMat4 {
    let (x, y, z, w) = (q.x, q.y, q.z, q.w);
    DMat4::from_cols(
        DVec4::new(
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y + z * w),
            2.0 * (x * z - y * w),
            0.0,
        ),
        DVec4::new(
            2.0 * (x * y - z * w),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z + x * w),
            0.0,
        ),
        DVec4::new(
            2.0 * (x * z + y * w),
            2.0 * (y * z - x * w),
            1.0 - 2.0 * (x * x + y * y),
            0.0,
        ),
        DVec4::W,
    )
}

/// The gltf crate's validation hooks index `accessors` with a primitive's
/// attribute indices before checking them; reject out-of-range indices first.
fn check_accessor_indices(root: &gltf::json::Root) -> Result<(), String> {
    let n = root.accessors.len();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let targets = prim
                .targets
                .iter()
                .flatten()
                .flat_map(|t| [t.positions, t.normals, t.tangents].into_iter().flatten());
            let bad = prim
                .attributes
                .values()
                .copied()
                .chain(prim.indices)
                .chain(targets)
                .find(|a| a.value() >= n);
            if let Some(a) = bad {
                return Err(format!(
                    "mesh {m} primitive {p} uses accessor {} but the file has {n}",
                    a.value()
                ));
            }
        }
    }
    Ok(())
}

/// The gltf crate's `Image::source` unwraps the `mimeType` of an image in
/// a bufferView and the `uri` of any other image: reject images lacking them
/// first.
fn check_images(root: &gltf::json::Root) -> Result<(), String> {
    for (i, image) in root.images.iter().enumerate() {
        match (&image.buffer_view, &image.uri, &image.mime_type) {
            (Some(_), _, None) => {
                return Err(format!(
                    "image {i} is in a bufferView but has no mimeType; add \"mimeType\": \"image/png\" (or image/jpeg)"
                ));
            }
            (None, None, _) => {
                return Err(format!(
                    "image {i} has neither a uri nor a bufferView; give it one"
                ));
            }
            _ => {}
        }
    }
    Ok(())
}

/// Size of the GLB file header (magic, version, length), bytes.
const GLB_HEADER_BYTES: usize = 12;

/// The gltf crate subtracts the header size from a GLB's length field
/// without checking it (an overflow panic in debug builds): reject a length
/// field shorter than the header first.
fn check_glb_header(bytes: &[u8]) -> Result<(), String> {
    if !bytes.starts_with(b"glTF") {
        return Ok(());
    }
    let Some(field) = bytes.get(8..GLB_HEADER_BYTES) else {
        return Err(format!(
            "the GLB header is cut short ({} of {GLB_HEADER_BYTES} bytes); the file is truncated, re-export it",
            bytes.len()
        ));
    };
    let length = u32::from_le_bytes([field[0], field[1], field[2], field[3]]);
    if (length as usize) < GLB_HEADER_BYTES {
        return Err(format!(
            "the GLB header's length field is {length}, less than the {GLB_HEADER_BYTES}-byte header itself; the file is corrupt, re-export it"
        ));
    }
    Ok(())
}
