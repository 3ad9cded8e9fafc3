//! Wavefront OBJ (+ MTL) loading through tobj.
//!
//! The text first goes through [`crate::obj_check`], which refuses malformed
//! lines with their line number, enforces the limits and hands tobj a
//! normalised text it cannot panic on. tobj is then run with `triangulate:
//! false`, so polygons stay polygons, and in f64 (`use_f64`). Each tobj model
//! (object/group × material) becomes one [`Mesh`]. `Kd` becomes ρ; a
//! missing MTL file, a missing material, or a material without `Kd` is a
//! warning and ρ = 0.8 grey.
//!
//! `map_Kd`: the image (PNG or JPEG, beside the MTL file, within
//! [`MAX_IMAGE_BYTES`]) is decoded from sRGB and multiplied by `Kd` (white
//! when absent), as the MTL specification says; the material's ρ is its
//! mean. Faces take their `vt` coordinates; OBJ's v runs up from the
//! image's bottom row, so a corner's stored UV is (u·s_u + o_u, 1 − (v·s_v +
//! o_v)) with `-s` and `-o` applied first (exact: the map is affine). A
//! textured mesh gets one vertex per distinct (position, vt) pair, so UV
//! seams split vertices as in glTF. The material is reported as a PBR
//! material with metallic 0 and roughness 1 (OBJ has neither). An image
//! that cannot be read or decoded is a warning and ρ = Kd.
//!
//! Here: the OBJ's steps in order ([`parse_obj`]); `mtl` reads and checks
//! the material libraries and turns tobj's materials into warnings where
//! there are none.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use scanlux_geom::DVec3;

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::geometry::Geometry;
use crate::gltf_texture::MAX_IMAGE_BYTES;
use crate::gltf_walk::MAX_TOTAL_TEXELS;
use crate::limits::read_capped;
use crate::mesh::MaterialId;
use crate::mesh::{Material, RawFace, build_mesh};
use crate::mtl_check::DiffuseMap;
use crate::obj_check::check_obj;
use crate::texture::{MaterialPbr, Sampler, Texture, TextureId, UvTransform, Wrap, decode_image};
use mtl::{DiffuseMaps, Materials, read_libraries, usable_materials};

mod mtl;

/// Parses OBJ bytes; each `mtllib` is read relative to `mtl_base` (a file
/// that cannot be opened is a warning, one over its size cap or malformed
/// an error). `scale` is metres per model unit.
pub(crate) fn parse_obj(
    path: &Path,
    bytes: &[u8],
    scale: f64,
    mtl_base: &Path,
    emissive_sources: bool,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Geometry, SceneError> {
    let checked = check_obj(path, bytes, scale, warnings)?;
    let libraries = read_libraries(&checked.mtllibs, mtl_base, warnings)?;
    let (models, materials) = load_tobj(path, &checked.text, &libraries.texts)?;
    let loc = path.display().to_string();
    let materials = usable_materials(materials, libraries.missing, &loc, warnings);
    let mut geometry = Geometry::default();
    let mut scene_materials = SceneMaterials {
        materials: &materials,
        maps: &libraries.maps,
        emissive_sources,
        ids: vec![None; materials.len()],
        unmaterialled: 0,
        uv_maps: HashMap::new(),
    };
    for model in models {
        let mesh = &model.mesh;
        if mesh.indices.is_empty() {
            continue;
        }
        let material = scene_materials.id(mesh.material_id, &mut geometry, &loc, warnings);
        let positions: Vec<DVec3> = mesh
            .positions
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]) * scale)
            .collect();
        let (positions, indices, uvs) = apply_uv_map(
            &model,
            positions,
            scene_materials.uv_maps.get(&material),
            &checked.uvless_materials,
            &loc,
            warnings,
        );
        let faces = raw_faces(mesh, &indices, material);
        let mut built = build_mesh(path, model.name.clone(), positions, faces, warnings)?;
        built.uvs = uvs;
        geometry.push_mesh(built);
    }
    let unmaterialled = scene_materials.unmaterialled;
    if unmaterialled > 0 {
        warnings.push(LoadWarning::new(
            WarningKind::MissingMaterial,
            loc,
            format!(
                "{unmaterialled} mesh(es) have no known material (no usemtl, or a name the MTL lacks); ρ = 0.8 grey used"
            ),
        ));
    }
    Ok(geometry)
}

/// Runs tobj on the checked OBJ `text` (polygons kept, points and lines
/// ignored), its `mtllib`s served from `libraries`.
fn load_tobj(
    path: &Path,
    text: &str,
    libraries: &HashMap<String, String>,
) -> Result<(Vec<tobj::Model>, Materials), SceneError> {
    let options = tobj::LoadOptions {
        single_index: false,
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::BufReader::new(text.as_bytes());
    tobj::load_obj_buf(&mut reader, &options, |mtl: &Path| {
        match mtl.to_str().and_then(|m| libraries.get(m)) {
            Some(text) => tobj::load_mtl_buf(&mut std::io::BufReader::new(text.as_bytes())),
            None => Err(tobj::LoadError::OpenFileFailed),
        }
    })
    .map_err(|e| SceneError::Obj {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Scene materials made from tobj's, each added when a mesh first uses it.
struct SceneMaterials<'a> {
    materials: &'a [tobj::Material],
    maps: &'a DiffuseMaps,
    emissive_sources: bool,
    /// tobj material index -> scene material id (lazily added).
    ids: Vec<Option<u32>>,
    /// Meshes with no known material.
    unmaterialled: usize,
    /// Textured material id → (its -s/-o, its name).
    uv_maps: HashMap<MaterialId, (UvOptions, String)>,
}

impl SceneMaterials<'_> {
    /// The scene material for tobj material `material_id` (added on first
    /// use), or the default material, counted, when there is none.
    fn id(
        &mut self,
        material_id: Option<usize>,
        geometry: &mut Geometry,
        loc: &str,
        warnings: &mut Vec<LoadWarning>,
    ) -> MaterialId {
        let materials = self.materials;
        match material_id.filter(|&i| i < materials.len()) {
            Some(i) => match self.ids[i] {
                Some(id) => id,
                None => {
                    let m = &materials[i];
                    let (id, uv) = add_material(
                        m,
                        self.maps.get(&m.name),
                        self.emissive_sources,
                        geometry,
                        loc,
                        warnings,
                    );
                    if let Some(uv) = uv {
                        self.uv_maps.insert(id, (uv, m.name.clone()));
                    }
                    self.ids[i] = Some(id);
                    id
                }
            },
            None => {
                self.unmaterialled += 1;
                geometry.default_material()
            }
        }
    }
}

/// The mesh's positions (m), corner indices and stored UVs: split by
/// texture vertex under a `map_Kd` (`uv_map`), or as they are with a
/// warning when the material's faces name no `vt`.
fn apply_uv_map(
    model: &tobj::Model,
    mut positions: Vec<DVec3>,
    uv_map: Option<&(UvOptions, String)>,
    uvless_materials: &HashSet<String>,
    loc: &str,
    warnings: &mut Vec<LoadWarning>,
) -> (Vec<DVec3>, Vec<u32>, Option<Vec<[f64; 2]>>) {
    let mesh = &model.mesh;
    let mut indices = mesh.indices.clone();
    let mut uvs = None;
    if let Some((options, name)) = uv_map {
        if uvless_materials.contains(name) || mesh.texcoord_indices.len() != mesh.indices.len() {
            warnings.push(LoadWarning::new(
                WarningKind::MissingTexCoords,
                format!("{loc}: mesh \"{}\"", model.name),
                format!(
                    "material \"{name}\" has a map_Kd but faces of this mesh name no texture vertex (vt); they use the texture's mean ρ"
                ),
            ));
        } else {
            let (p, i, u) = split_by_uv(&positions, mesh, *options);
            (positions, indices, uvs) = (p, i, Some(u));
        }
    }
    (positions, indices, uvs)
}

/// The faces of `mesh` (by its face arities, triangles when it has none)
/// as runs of `indices`, all of `material`.
fn raw_faces(mesh: &tobj::Mesh, indices: &[u32], material: MaterialId) -> Vec<RawFace> {
    let mut faces = Vec::new();
    let mut start = 0usize;
    let arities: Vec<usize> = if mesh.face_arities.is_empty() {
        vec![3; mesh.indices.len() / 3]
    } else {
        mesh.face_arities.iter().map(|&a| a as usize).collect()
    };
    for a in arities {
        let end = (start + a).min(indices.len());
        faces.push(RawFace {
            indices: indices[start..end].to_vec(),
            material,
        });
        start = end;
    }
    faces
}

/// `map_Kd`'s `-s` (scale) and `-o` (offset) on the OBJ texture coordinates.
#[derive(Debug, Clone, Copy)]
struct UvOptions {
    scale: [f64; 2],
    offset: [f64; 2],
}

/// The texture of a `map_Kd` read from `mtl` (texels × `kd`), or `None` with
/// a warning naming the MTL line when the image cannot be used.
fn load_map(
    map: &DiffuseMap,
    mtl: &Path,
    kd: [f64; 3],
    geometry: &Geometry,
    warnings: &mut Vec<LoadWarning>,
) -> Option<(Texture, UvOptions)> {
    // Exports from Windows tools write `\` between folders.
    let file = map.file.replace('\\', "/");
    let image_path = crate::atomic::parent_dir(mtl).join(&file);
    let at = format!("{}:{}", mtl.display(), map.line);
    let warn = |warnings: &mut Vec<LoadWarning>, why: String| {
        warnings.push(LoadWarning::new(
            WarningKind::TextureUnread,
            at.clone(),
            format!(
                "material \"{}\": map_Kd \"{file}\" {why}; ρ = Kd is used",
                map.material
            ),
        ));
    };
    let decoded = match read_image(&image_path) {
        Ok(d) => d,
        Err(why) => {
            warn(warnings, why);
            return None;
        }
    };
    let (w, h) = decoded.dimensions();
    let held: u64 = geometry
        .textures
        .iter()
        .map(|t| u64::from(t.width) * u64::from(t.height))
        .sum();
    if held + u64::from(w) * u64::from(h) > MAX_TOTAL_TEXELS {
        warn(
            warnings,
            format!("would bring the textures past the {MAX_TOTAL_TEXELS} texels scanlux holds"),
        );
        return None;
    }
    let Some(texture) = Texture::from_srgb8(
        file.clone(),
        (w, h),
        decoded.as_raw(),
        kd,
        map_sampler(map),
        UvTransform::default(),
        0,
    ) else {
        warn(
            warnings,
            format!("has {w} × {h} texels, more than scanlux accepts"),
        );
        return None;
    };
    Some((
        texture,
        UvOptions {
            scale: map.scale,
            offset: map.offset,
        },
    ))
}

/// The image at `image_path` (within [`MAX_IMAGE_BYTES`]) decoded to 8-bit
/// RGB, or why it cannot be (the text a `map_Kd` warning gives).
fn read_image(image_path: &Path) -> Result<image::RgbImage, String> {
    let bytes = read_capped(image_path, MAX_IMAGE_BYTES, "texture image")
        .map_err(|e| format!("cannot be read ({e})"))?;
    decode_image(&bytes)
}

/// The sampler of a `map_Kd`: clamped to the edge with `-clamp on`, else
/// repeating.
fn map_sampler(map: &DiffuseMap) -> Sampler {
    let wrap = if map.clamp {
        Wrap::ClampToEdge
    } else {
        Wrap::Repeat
    };
    Sampler {
        wrap_s: wrap,
        wrap_t: wrap,
        ..Sampler::default()
    }
}

/// One vertex per distinct (position, texture vertex) pair of `mesh`'s
/// corners: the new positions, the corner indices into them, and each new
/// vertex's stored UV (see the module docs for the v flip and the options).
fn split_by_uv(
    positions: &[DVec3],
    mesh: &tobj::Mesh,
    o: UvOptions,
) -> (Vec<DVec3>, Vec<u32>, Vec<[f64; 2]>) {
    let mut index: HashMap<(u32, u32), u32> = HashMap::new();
    let (mut p, mut i, mut uv) = (
        Vec::new(),
        Vec::with_capacity(mesh.indices.len()),
        Vec::new(),
    );
    for (&pi, &ti) in mesh.indices.iter().zip(&mesh.texcoord_indices) {
        let k = *index.entry((pi, ti)).or_insert_with(|| {
            p.push(positions[pi as usize]);
            let t = ti as usize * 2;
            let (u, v) = (
                mesh.texcoords.get(t).copied().unwrap_or(0.0),
                mesh.texcoords.get(t + 1).copied().unwrap_or(0.0),
            );
            uv.push([
                u * o.scale[0] + o.offset[0],
                1.0 - (v * o.scale[1] + o.offset[1]),
            ]);
            (p.len() - 1) as u32
        });
        i.push(k);
    }
    (p, i, uv)
}

/// Adds the scene material of tobj material `m` (with its `map_Kd`, if
/// any): ρ = Kd (white under a map, 0.8 grey with a warning otherwise),
/// and with a readable map the texture × ρ, its mean as the material's ρ
/// and the map's UV options. A non-zero `Ke` is recorded as the material's
/// emission (warned about unless `emissive_sources`).
fn add_material(
    m: &tobj::Material,
    map: Option<&(DiffuseMap, std::path::PathBuf)>,
    emissive_sources: bool,
    geometry: &mut Geometry,
    loc: &str,
    warnings: &mut Vec<LoadWarning>,
) -> (MaterialId, Option<UvOptions>) {
    let rho = match m.diffuse {
        Some(kd) => kd,
        None if map.is_some() => [1.0; 3],
        None => {
            warnings.push(LoadWarning::new(
                WarningKind::MissingMaterial,
                loc.to_owned(),
                format!("material \"{}\" has no Kd; ρ = 0.8 grey used", m.name),
            ));
            [0.8; 3]
        }
    };
    let texture = map.and_then(|(map, mtl)| load_map(map, mtl, rho, geometry, warnings));
    let id = geometry.add_material(
        Material {
            name: m.name.clone(),
            rho: texture.as_ref().map_or(rho, |(t, _)| t.mean()),
        },
        loc,
        warnings,
    );
    let emissive = m.emissive.unwrap_or([0.0; 3]);
    let emits = emissive.iter().any(|&e| e > 0.0);
    if emits && !emissive_sources {
        warnings.push(LoadWarning::new(
            WarningKind::EmissiveMaterial,
            loc.to_owned(),
            format!(
                "material \"{}\": Ke {emissive:.3?}: its faces do not emit light; set [scene] \
                 emissive_luminance (cd/m² per unit of Ke) to make them area sources, or add an \
                 area [[light]] where it should shine",
                m.name
            ),
        ));
    }
    if texture.is_none() && !emits {
        return (id, None);
    }
    let (texture, uv) = match texture {
        Some((t, uv)) => {
            geometry.textures.push(t);
            (Some((geometry.textures.len() - 1) as TextureId), Some(uv))
        }
        None => (None, None),
    };
    geometry.material_pbr.push((
        id,
        MaterialPbr {
            base_color: rho,
            metallic: 0.0,
            roughness: 1.0,
            emissive,
            texture,
        },
    ));
    (id, uv)
}
