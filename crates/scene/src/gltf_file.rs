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
//! accessors, every range checked first. What a node contributes (faces,
//! materials, lights, cameras) is read by [`crate::gltf_walk`], the
//! instances of EXT_mesh_gpu_instancing by [`crate::gltf_instancing`];
//! buffers are loaded, and EXT_meshopt_compression views decoded, by
//! [`crate::gltf_meshopt`].
//!
//! Required extensions: those in [`HANDLED_EXTENSIONS`] load; Draco
//! geometry is refused with the command that writes it uncompressed
//! ([`refusal`]), anything else by name.

use std::collections::HashMap;
use std::path::Path;

use scanlux_geom::{DMat4, DVec3};

use crate::error::{LoadWarning, SceneError};
use crate::geometry::Geometry;
use crate::gltf_instancing::{MAX_INSTANCED_FACES, instance_transforms};
use crate::gltf_walk::Walk;

/// Extensions scanlux reads, so a file may list them in `extensionsRequired`.
pub const HANDLED_EXTENSIONS: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_mesh_quantization",
    "EXT_mesh_gpu_instancing",
    "KHR_texture_transform",
    "KHR_materials_emissive_strength",
    crate::gltf_meshopt::EXTENSION,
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
    let err = |message: String| gltf_error(path, message);
    let (document, buffers) = document_and_buffers(path, bytes, base)?;
    let mut geometry = Geometry::default();
    let Some(scene) = choose_scene(&document, options.scene.as_ref()).map_err(err)? else {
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
        let world = world_transform(path, &node, parent)?;
        let to_metres = world_scale * world;
        let node_name = node
            .name()
            .map(str::to_owned)
            .unwrap_or_else(|| format!("node {}", node.index()));
        if let Some(mesh) = node.mesh() {
            place_mesh(&mut walk, &document, &node, &mesh, &node_name, to_metres)?;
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

/// A [`SceneError::Gltf`] about the file at `path`.
fn gltf_error(path: &Path, message: String) -> SceneError {
    SceneError::Gltf {
        path: path.to_path_buf(),
        message,
    }
}

/// The glTF document in `bytes`, checked where the gltf crate would panic
/// or refuse (GLB header, required extensions, accessor indices, images,
/// buffer sizes), and its buffers loaded (external ones relative to `base`).
fn document_and_buffers(
    path: &Path,
    bytes: &[u8],
    base: Option<&Path>,
) -> Result<(gltf::Document, Vec<gltf::buffer::Data>), SceneError> {
    let err = |message: String| gltf_error(path, message);
    check_glb_header(bytes).map_err(err)?;
    let gltf = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| err(e.to_string()))?;
    let gltf::Gltf { document, blob } = gltf;
    let mut root = document.into_json();
    accept_required_extensions(&mut root).map_err(err)?;
    check_accessor_indices(&root).map_err(err)?;
    check_images(&root).map_err(err)?;
    let document = gltf::Document::from_json(root).map_err(|e| err(e.to_string()))?;
    crate::limits::check_gltf_buffers(path, &document, base)?;
    let buffers = crate::gltf_meshopt::import_buffers(&document, base, blob).map_err(err)?;
    Ok((document, buffers))
}

/// `node`'s world transform: its local transform after its `parent`'s;
/// refused when not finite.
fn world_transform(path: &Path, node: &gltf::Node<'_>, parent: DMat4) -> Result<DMat4, SceneError> {
    let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
    let world = parent * local;
    if !world.is_finite() {
        return Err(SceneError::Geometry {
            path: path.to_path_buf(),
            element: format!("node {}", node.index()),
            message: "its transform is not finite; fix the node's matrix/TRS".to_owned(),
        });
    }
    Ok(world)
}

/// Places `node`'s `mesh` once at `to_metres` (node to world metres), or
/// once per EXT_mesh_gpu_instancing instance, within
/// [`MAX_INSTANCED_FACES`].
fn place_mesh(
    walk: &mut Walk<'_, '_>,
    document: &gltf::Document,
    node: &gltf::Node<'_>,
    mesh: &gltf::Mesh<'_>,
    node_name: &str,
    to_metres: DMat4,
) -> Result<(), SceneError> {
    let per_instance: usize = mesh
        .primitives()
        .map(|p| {
            p.indices()
                .or_else(|| p.get(&gltf::Semantic::Positions))
                .map_or(0, |a| a.count() / 3)
        })
        .sum();
    let max_instances = MAX_INSTANCED_FACES / per_instance.max(1);
    let instances =
        instance_transforms(node, document, walk.buffers, max_instances).map_err(|m| {
            gltf_error(
                walk.path,
                format!(
                    "node {} \"{node_name}\": EXT_mesh_gpu_instancing: {m}",
                    node.index()
                ),
            )
        })?;
    match instances {
        None => walk.mesh(mesh, node_name, to_metres)?,
        Some(list) => {
            for (k, t) in list.iter().enumerate() {
                let name = format!("{node_name}[instance {k}]");
                walk.mesh(mesh, &name, to_metres * *t)?;
            }
        }
    }
    Ok(())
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
