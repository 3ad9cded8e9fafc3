//! EXT_mesh_gpu_instancing for glTF loading ([`crate::gltf_file`]): the
//! per-instance T·R·S matrices of a node, read and checked against the
//! face budget ([`MAX_INSTANCED_FACES`]).

use gltf::accessor::{DataType, Dimensions};
use scanlux_geom::{DMat4, DVec3, DVec4};

use crate::gltf_accessor::{self, Elements, Expect, QUANTIZED_INTEGERS};

/// Most faces one EXT_mesh_gpu_instancing node may expand to (2²⁴): each
/// instance becomes its own world-space mesh, so a small file could
/// otherwise ask for unbounded memory; 16 M faces is far beyond a room.
pub(crate) const MAX_INSTANCED_FACES: usize = 1 << 24;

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
pub(crate) fn instance_transforms(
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
    let reader = AccessorReader {
        accessors: document.accessors().collect(),
        buffers,
        max_instances,
    };
    let read = |key: &str, expect: Expect| reader.read(key, attributes.get(key), expect);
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
    (0..n)
        .map(|k| instance_matrix(t.as_ref(), r.as_ref(), s.as_ref(), k))
        .collect::<Result<Vec<DMat4>, String>>()
        .map(Some)
}

/// What reading an EXT_mesh_gpu_instancing attribute's accessor needs.
struct AccessorReader<'a, 'd> {
    /// The document's accessors, by index.
    accessors: Vec<gltf::Accessor<'d>>,
    /// The loaded buffers, by buffer index.
    buffers: &'a [gltf::buffer::Data],
    /// Most instances the node may have.
    max_instances: usize,
}

impl AccessorReader<'_, '_> {
    /// Attribute `key`, of value `v` in the extension's `attributes` (None:
    /// absent), read as `expect` says (None when absent), after checking
    /// its accessor index and its count against `max_instances`.
    fn read(
        &self,
        key: &str,
        v: Option<&gltf::json::Value>,
        expect: Expect,
    ) -> Result<Option<Elements>, String> {
        let Some(v) = v else {
            return Ok(None);
        };
        let index = v
            .as_u64()
            .and_then(|i| usize::try_from(i).ok())
            .ok_or_else(|| format!("{key} = {v} is not an accessor index"))?;
        let a = self.accessors.get(index).ok_or_else(|| {
            format!(
                "{key} names accessor {index} but the file has {}",
                self.accessors.len()
            )
        })?;
        if a.count() > self.max_instances {
            return Err(format!(
                "{key} accessor {index} has {} instances; with this mesh that is more than the \
                 {MAX_INSTANCED_FACES} faces scanlux expands; reduce the instances",
                a.count()
            ));
        }
        gltf_accessor::read(a, self.buffers, expect).map(Some)
    }
}

/// Instance `k`'s matrix T·R·S from its translation `t`, rotation `r`
/// (normalised; refused when zero) and scale `s`, each identity when absent.
fn instance_matrix(
    t: Option<&Elements>,
    r: Option<&Elements>,
    s: Option<&Elements>,
    k: usize,
) -> Result<DMat4, String> {
    let tr = t.map_or(DVec3::ZERO, |e| DVec3::from_slice(e.get(k)));
    let sc = s.map_or(DVec3::ONE, |e| DVec3::from_slice(e.get(k)));
    let rot = match r {
        None => DMat4::IDENTITY,
        Some(e) => {
            let q = DVec4::from_slice(e.get(k));
            if !(q.length() > 0.0) {
                return Err(format!("ROTATION of instance {k} is the zero quaternion"));
            }
            rotation(q.normalize())
        }
    };
    Ok(DMat4::from_translation(tr) * rot * DMat4::from_scale(sc))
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
