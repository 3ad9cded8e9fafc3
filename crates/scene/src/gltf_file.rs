//! glTF 2.0 loading (.gltf with .bin buffers, or .glb) through the gltf crate.
//!
//! The default scene (or the first) is walked from its root nodes; each node's
//! world transform is the product of its ancestors' local transforms. Every
//! primitive of mode TRIANGLES becomes faces (others are skipped with a
//! warning); `baseColorFactor` (RGB) becomes ρ. KHR_lights_punctual lights on
//! nodes are returned with world position and the node's −Z direction.
//! Images are never decoded (scanlux does not use textures).

use std::collections::HashMap;
use std::path::Path;

use scanlux_geom::{DMat4, DVec3};

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::geometry::{Geometry, PunctualKind, PunctualLight};
use crate::mesh::{Material, MaterialId, RawFace, build_mesh};

/// Parses glTF JSON or GLB bytes; external buffers are read relative to
/// `base` (None: only embedded / data-URI buffers). `scale` is metres per
/// model unit, applied after the node transforms.
pub(crate) fn parse_gltf(
    path: &Path,
    bytes: &[u8],
    base: Option<&Path>,
    scale: f64,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Geometry, SceneError> {
    let err = |message: String| SceneError::Gltf {
        path: path.to_path_buf(),
        message,
    };
    check_glb_header(bytes).map_err(&err)?;
    let gltf = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| err(e.to_string()))?;
    let gltf::Gltf { document, blob } = gltf;
    check_accessor_indices(document.as_json()).map_err(&err)?;
    let document =
        gltf::Document::from_json(document.into_json()).map_err(|e| err(e.to_string()))?;
    crate::limits::check_gltf_buffers(path, &document, base)?;
    let buffers = gltf::import_buffers(&document, base, blob).map_err(|e| err(e.to_string()))?;
    let loc = path.display().to_string();
    let mut geometry = Geometry::default();
    let mut material_ids: HashMap<usize, MaterialId> = HashMap::new();
    let Some(scene) = document
        .default_scene()
        .or_else(|| document.scenes().next())
    else {
        return Ok(geometry);
    };
    let node_count = document.nodes().len();
    let mut visited = vec![false; node_count];
    let mut stack: Vec<(gltf::Node, DMat4)> = scene.nodes().map(|n| (n, DMat4::IDENTITY)).collect();
    stack.reverse();
    let world_scale = DMat4::from_scale(DVec3::splat(scale));
    let mut counted = (0, 0); // vertices, triangles so far (limits)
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
            let flip = to_metres.determinant() < 0.0;
            for (p, primitive) in mesh.primitives().enumerate() {
                let label = format!("{node_name}/{}#{p}", mesh.name().unwrap_or("mesh"));
                if primitive.mode() != gltf::mesh::Mode::Triangles {
                    warnings.push(LoadWarning::new(
                        WarningKind::UnsupportedPrimitive,
                        format!("{loc}: {label}"),
                        format!(
                            "primitive mode {:?} skipped; only TRIANGLES are loaded",
                            primitive.mode()
                        ),
                    ));
                    continue;
                }
                if let Err(m) = check_primitive_accessors(&primitive) {
                    return Err(err(format!("{label}: {m}")));
                }
                crate::limits::check_gltf_counts(path, &label, &primitive, &mut counted)?;
                let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
                let Some(positions) = reader.read_positions() else {
                    warnings.push(LoadWarning::new(
                        WarningKind::UnsupportedPrimitive,
                        format!("{loc}: {label}"),
                        "primitive has no POSITION attribute; skipped",
                    ));
                    continue;
                };
                let positions: Vec<DVec3> = positions
                    .map(|q| {
                        to_metres.transform_point3(DVec3::new(
                            q[0].into(),
                            q[1].into(),
                            q[2].into(),
                        ))
                    })
                    .collect();
                let indices: Vec<u32> = match reader.read_indices() {
                    Some(i) => i.into_u32().collect(),
                    None => (0..positions.len() as u32).collect(),
                };
                let material = match primitive.material().index() {
                    Some(i) => match material_ids.get(&i) {
                        Some(&id) => id,
                        None => {
                            let m = primitive.material();
                            let c = m.pbr_metallic_roughness().base_color_factor();
                            let id = geometry.add_material(
                                Material {
                                    name: m
                                        .name()
                                        .map(str::to_owned)
                                        .unwrap_or_else(|| format!("material {i}")),
                                    rho: [c[0].into(), c[1].into(), c[2].into()],
                                },
                                &loc,
                                warnings,
                            );
                            material_ids.insert(i, id);
                            id
                        }
                    },
                    None => {
                        warnings.push(LoadWarning::new(
                            WarningKind::MissingMaterial,
                            format!("{loc}: {label}"),
                            "primitive has no material; ρ = 0.8 grey used",
                        ));
                        geometry.default_material()
                    }
                };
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
                let built = build_mesh(path, label, positions, faces, warnings)?;
                geometry.push_mesh(built);
            }
        }
        if let Some(light) = node.light() {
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
            geometry.lights.push(PunctualLight {
                name: light
                    .name()
                    .map(str::to_owned)
                    .unwrap_or_else(|| node_name.clone()),
                node: node.index(),
                kind,
                position,
                direction,
                color: light.color().map(f64::from),
                intensity: light.intensity().into(),
                range: light.range().map(f64::from),
            });
        }
        let mut children: Vec<_> = node.children().map(|c| (c, world)).collect();
        children.reverse();
        stack.extend(children);
    }
    Ok(geometry)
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

/// Positions must be VEC3 of f32 and indices scalars of u8/u16/u32, dense
/// (not sparse), with a byte stride no smaller than one element, at least one
/// element, and every byte they read inside their buffer view and the view
/// inside its buffer: the gltf crate's readers assume all of this (they
/// compute `offset + stride × (count − 1) + size` unchecked, which overflows
/// and panics in debug builds on a count of 0 or a huge offset).
fn check_primitive_accessors(primitive: &gltf::Primitive<'_>) -> Result<(), String> {
    use gltf::accessor::{DataType, Dimensions};
    let dense = |a: &gltf::Accessor<'_>, what: &str| -> Result<(), String> {
        if a.sparse().is_some() {
            return Err(format!(
                "{what} accessor {} is sparse, which scanlux does not read",
                a.index()
            ));
        }
        if let Some(stride) = a.view().and_then(|v| v.stride())
            && stride < a.size()
        {
            return Err(format!(
                "{what} accessor {}: byte stride {stride} is smaller than an element ({} bytes)",
                a.index(),
                a.size()
            ));
        }
        if let Some(view) = a.view() {
            check_ranges(a, &view, what)?;
        }
        Ok(())
    };
    if let Some(a) = primitive.get(&gltf::Semantic::Positions) {
        if a.dimensions() != Dimensions::Vec3 || a.data_type() != DataType::F32 {
            return Err(format!(
                "POSITION accessor {} must be VEC3 of FLOAT",
                a.index()
            ));
        }
        dense(&a, "POSITION")?;
    }
    if let Some(a) = primitive.indices() {
        if a.dimensions() != Dimensions::Scalar
            || !matches!(a.data_type(), DataType::U8 | DataType::U16 | DataType::U32)
        {
            return Err(format!(
                "index accessor {} must be SCALAR of unsigned integers",
                a.index()
            ));
        }
        if a.view().is_none() {
            return Err(format!(
                "index accessor {} has no bufferView (all indices 0); give it one or drop `indices`",
                a.index()
            ));
        }
        dense(&a, "index")?;
    }
    Ok(())
}

/// The accessor `a` reads `offset + stride × (count − 1) + size` bytes of
/// `view`, which must hold them, and `view` must lie inside its buffer (the
/// declared `byteLength`; loading the buffers checked the data is that long).
fn check_ranges(
    a: &gltf::Accessor<'_>,
    view: &gltf::buffer::View<'_>,
    what: &str,
) -> Result<(), String> {
    let (count, size, offset) = (a.count(), a.size(), a.offset());
    if count == 0 {
        return Err(format!(
            "{what} accessor {}: count is 0; an accessor needs at least one element",
            a.index()
        ));
    }
    let stride = view.stride().unwrap_or(size);
    let end = stride
        .checked_mul(count - 1)
        .and_then(|x| x.checked_add(size))
        .and_then(|x| x.checked_add(offset));
    if end.is_none_or(|e| e > view.length()) {
        return Err(format!(
            "{what} accessor {}: {count} elements of {size} bytes (stride {stride}) from byte {offset} \
             run past the {} bytes of buffer view {}; fix the accessor's count or byteOffset",
            a.index(),
            view.length(),
            view.index()
        ));
    }
    let buffer = view.buffer();
    if view
        .offset()
        .checked_add(view.length())
        .is_none_or(|e| e > buffer.length())
    {
        return Err(format!(
            "buffer view {}: {} bytes from byte {} run past the {} bytes of buffer {}; \
             fix the view's byteOffset or byteLength",
            view.index(),
            view.length(),
            view.offset(),
            buffer.length(),
            buffer.index()
        ));
    }
    Ok(())
}
