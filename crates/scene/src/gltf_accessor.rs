//! Reading glTF accessors into f64, checked before anything is allocated or
//! sliced.
//!
//! One reader for every attribute scanlux uses (positions, indices, texture
//! coordinates, EXT_mesh_gpu_instancing TRS): float components as they are,
//! KHR_mesh_quantization integer components either as integers or, when the
//! accessor is `normalized`, mapped to [0, 1] (unsigned) or [−1, 1] (signed,
//! `max(c / (2ⁿ⁻¹ − 1), −1)`) as the glTF spec (§3.11) defines. Sparse
//! accessors are applied on top of their base (a bufferView or zeros).
//!
//! Every byte range is checked against its buffer view and the view against
//! its buffer before reading (the gltf crate's own reader computes
//! `offset + stride × (count − 1) + size` unchecked and panics on overflow);
//! a count is only trusted once the bytes it implies are known to exist, or,
//! for an accessor without a buffer view, when it is below
//! [`MAX_VIEWLESS_COUNT`].

use gltf::accessor::{DataType, Dimensions};

/// Largest element count of an accessor without a bufferView (all zeros plus
/// sparse substitutes): nothing in the file bounds such a count, so it is
/// capped. 2²² elements (4 M vertices, ≤ 128 MiB as f64 VEC4) is far beyond
/// any room model and small enough to allocate on any machine.
pub(crate) const MAX_VIEWLESS_COUNT: usize = 1 << 22;

/// An accessor's elements as f64, `components` per element, row by row.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Elements {
    /// Components per element (1 for SCALAR … 4 for VEC4).
    pub(crate) components: usize,
    /// `count × components` values.
    pub(crate) values: Vec<f64>,
}

impl Elements {
    /// Number of elements.
    pub(crate) fn len(&self) -> usize {
        self.values.len() / self.components.max(1)
    }

    /// Element `i` (`components` values).
    pub(crate) fn get(&self, i: usize) -> &[f64] {
        &self.values[i * self.components..(i + 1) * self.components]
    }
}

/// What a caller accepts: the element shape and component types.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Expect {
    /// The semantic for messages (`POSITION`, `indices`, `TEXCOORD_0`…).
    pub(crate) what: &'static str,
    /// Required element shape.
    pub(crate) dimensions: Dimensions,
    /// Whether f32 components are accepted.
    pub(crate) float: bool,
    /// Integer component types accepted (normalized or not, see `normalized`).
    pub(crate) integers: &'static [DataType],
    /// `Some(true)`: integers must be normalized; `Some(false)`: must not be;
    /// `None`: either.
    pub(crate) normalized: Option<bool>,
}

/// Every integer type of KHR_mesh_quantization.
pub(crate) const QUANTIZED_INTEGERS: &[DataType] =
    &[DataType::I8, DataType::U8, DataType::I16, DataType::U16];

/// Index component types (core glTF).
pub(crate) const INDEX_INTEGERS: &[DataType] = &[DataType::U8, DataType::U16, DataType::U32];

fn type_name(t: DataType) -> &'static str {
    match t {
        DataType::I8 => "BYTE",
        DataType::U8 => "UNSIGNED_BYTE",
        DataType::I16 => "SHORT",
        DataType::U16 => "UNSIGNED_SHORT",
        DataType::U32 => "UNSIGNED_INT",
        DataType::F32 => "FLOAT",
    }
}

fn dims_name(d: Dimensions) -> &'static str {
    match d {
        Dimensions::Scalar => "SCALAR",
        Dimensions::Vec2 => "VEC2",
        Dimensions::Vec3 => "VEC3",
        Dimensions::Vec4 => "VEC4",
        Dimensions::Mat2 => "MAT2",
        Dimensions::Mat3 => "MAT3",
        Dimensions::Mat4 => "MAT4",
    }
}

/// Reads accessor `a` from `buffers` (indexed by buffer index) after checking
/// its type against `expect` and every range it touches.
pub(crate) fn read(
    a: &gltf::Accessor<'_>,
    buffers: &[gltf::buffer::Data],
    expect: Expect,
) -> Result<Elements, String> {
    let what = expect.what;
    let id = a.index();
    check_type(a, expect)?;
    let dt = a.data_type();
    let components = a.dimensions().multiplicity();
    let count = a.count();
    if count == 0 {
        return Err(format!(
            "{what} accessor {id}: count is 0; an accessor needs at least one element"
        ));
    }
    let layout = Layout {
        what,
        id,
        count,
        components,
        comp_size: dt.size(),
    };
    let decode = component_decoder(dt, a.normalized());
    let mut values = match a.view() {
        Some(view) => read_view(&view, a.offset(), buffers, &layout, &decode)?,
        None => {
            if count > MAX_VIEWLESS_COUNT {
                return Err(format!(
                    "{what} accessor {id} has no bufferView and {count} elements, more than the \
                     {MAX_VIEWLESS_COUNT} scanlux accepts without data behind them; fix the count"
                ));
            }
            vec![0.0; count * components]
        }
    };
    if let Some(sparse) = a.sparse() {
        apply_sparse(&sparse, buffers, &layout, &decode, &mut values)?;
    }
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "{what} accessor {id}: element {} has a non-finite component; fix the data",
            i / components
        ));
    }
    Ok(Elements { components, values })
}

/// Checks accessor `a`'s element shape and component type against
/// `expect`; the error lists what `expect` accepts.
fn check_type(a: &gltf::Accessor<'_>, expect: Expect) -> Result<(), String> {
    let dt = a.data_type();
    let type_ok = if dt == DataType::F32 {
        expect.float
    } else {
        expect.integers.contains(&dt) && expect.normalized.is_none_or(|n| n == a.normalized())
    };
    if a.dimensions() == expect.dimensions && type_ok {
        return Ok(());
    }
    let mut allowed: Vec<String> = Vec::new();
    if expect.float {
        allowed.push("FLOAT".to_owned());
    }
    let norm = match expect.normalized {
        Some(true) => " normalized",
        Some(false) => "",
        None => " (normalized or not)",
    };
    allowed.extend(
        expect
            .integers
            .iter()
            .map(|&t| format!("{}{norm}", type_name(t))),
    );
    Err(format!(
        "{} accessor {} is {} of {}{}; it must be {} of {}",
        expect.what,
        a.index(),
        dims_name(a.dimensions()),
        type_name(dt),
        if a.normalized() { " normalized" } else { "" },
        dims_name(expect.dimensions),
        allowed.join(", ")
    ))
}

/// The `l.count` elements of an accessor stored in buffer view `view` from
/// byte `offset`, decoded by `decode`, after checking that the view's
/// stride fits an element and that every element lies inside the view.
fn read_view(
    view: &gltf::buffer::View<'_>,
    offset: usize,
    buffers: &[gltf::buffer::Data],
    l: &Layout<'_>,
    decode: &dyn Fn(&[u8]) -> f64,
) -> Result<Vec<f64>, String> {
    let (what, id, count) = (l.what, l.id, l.count);
    let elem_size = l.components * l.comp_size;
    let bytes = view_bytes(view, buffers)?;
    let stride = view.stride().unwrap_or(elem_size);
    if stride < elem_size {
        return Err(format!(
            "{what} accessor {id}: byte stride {stride} is smaller than an element ({elem_size} bytes)"
        ));
    }
    let end = stride
        .checked_mul(count - 1)
        .and_then(|x| x.checked_add(elem_size))
        .and_then(|x| x.checked_add(offset));
    if end.is_none_or(|e| e > bytes.len()) {
        return Err(format!(
            "{what} accessor {id}: {count} elements of {elem_size} bytes (stride {stride}) from byte {offset} \
             run past the {} bytes of buffer view {}; fix the accessor's count or byteOffset",
            bytes.len(),
            view.index()
        ));
    }
    let mut values = Vec::with_capacity(count * l.components);
    for e in 0..count {
        let start = offset + e * stride;
        for c in 0..l.components {
            let at = start + c * l.comp_size;
            values.push(decode(&bytes[at..at + l.comp_size]));
        }
    }
    Ok(values)
}

/// The accessor's layout, for the sparse substitution.
struct Layout<'a> {
    what: &'a str,
    id: usize,
    count: usize,
    components: usize,
    comp_size: usize,
}

/// Replaces the elements a sparse accessor names.
fn apply_sparse(
    sparse: &gltf::accessor::sparse::Sparse<'_>,
    buffers: &[gltf::buffer::Data],
    l: &Layout<'_>,
    decode: &dyn Fn(&[u8]) -> f64,
    values: &mut [f64],
) -> Result<(), String> {
    use gltf::accessor::sparse::IndexType;
    let Layout {
        what,
        id,
        count,
        components,
        comp_size,
    } = *l;
    let n = sparse.count();
    if n == 0 || n > count {
        return Err(format!(
            "{what} accessor {id}: sparse count {n} must lie in 1..={count} (the accessor's count)"
        ));
    }
    let indices = sparse.indices();
    let index_size = match indices.index_type() {
        IndexType::U8 => 1,
        IndexType::U16 => 2,
        IndexType::U32 => 4,
    };
    let idx_bytes = view_bytes(&indices.view(), buffers)?;
    let idx = range(
        idx_bytes,
        indices.offset(),
        n,
        index_size,
        l,
        "sparse indices",
    )?;
    let vals = sparse.values();
    let val_bytes = view_bytes(&vals.view(), buffers)?;
    let elem = components * comp_size;
    let val = range(val_bytes, vals.offset(), n, elem, l, "sparse values")?;
    let mut previous: Option<usize> = None;
    for k in 0..n {
        let b = &idx[k * index_size..(k + 1) * index_size];
        let i = match index_size {
            1 => usize::from(b[0]),
            2 => usize::from(u16::from_le_bytes([b[0], b[1]])),
            _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize,
        };
        if i >= count {
            return Err(format!(
                "{what} accessor {id}: sparse index {i} (entry {k}) is out of range: the accessor has {count} elements"
            ));
        }
        if let Some(p) = previous.filter(|&p| i <= p) {
            return Err(format!(
                "{what} accessor {id}: sparse index {i} (entry {k}) is not increasing after {p}; \
                 sparse indices must strictly increase"
            ));
        }
        previous = Some(i);
        for c in 0..components {
            let at = k * elem + c * comp_size;
            values[i * components + c] = decode(&val[at..at + comp_size]);
        }
    }
    Ok(())
}

/// `n` tightly packed items of `size` bytes from `offset` in `bytes`.
fn range<'b>(
    bytes: &'b [u8],
    offset: usize,
    n: usize,
    size: usize,
    l: &Layout<'_>,
    part: &str,
) -> Result<&'b [u8], String> {
    let end = n.checked_mul(size).and_then(|x| x.checked_add(offset));
    match end {
        Some(e) if e <= bytes.len() => Ok(&bytes[offset..e]),
        _ => Err(format!(
            "{} accessor {}: {part}: {n} items of {size} bytes from byte {offset} run past their \
             {}-byte buffer view; fix the sparse byteOffset or count",
            l.what,
            l.id,
            bytes.len()
        )),
    }
}

/// The bytes of `view`, checked to lie inside its buffer's data.
pub(crate) fn view_bytes<'b>(
    view: &gltf::buffer::View<'_>,
    buffers: &'b [gltf::buffer::Data],
) -> Result<&'b [u8], String> {
    let buffer = view.buffer();
    let data = buffers.get(buffer.index()).map_or(&[][..], |d| &d.0[..]);
    let len = buffer.length().min(data.len());
    match view.offset().checked_add(view.length()) {
        Some(end) if end <= len => Ok(&data[view.offset()..end]),
        _ => Err(format!(
            "buffer view {}: {} bytes from byte {} run past the {} bytes of buffer {}; \
             fix the view's byteOffset or byteLength",
            view.index(),
            view.length(),
            view.offset(),
            buffer.length(),
            buffer.index()
        )),
    }
}

/// The decoder of one component of type `dt` (`normalized` per glTF §3.11).
fn component_decoder(dt: DataType, normalized: bool) -> impl Fn(&[u8]) -> f64 {
    move |b: &[u8]| match (dt, normalized) {
        (DataType::F32, _) => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        (DataType::I8, false) => f64::from(b[0] as i8),
        (DataType::I8, true) => (f64::from(b[0] as i8) / 127.0).max(-1.0),
        (DataType::U8, false) => f64::from(b[0]),
        (DataType::U8, true) => f64::from(b[0]) / 255.0,
        (DataType::I16, false) => f64::from(i16::from_le_bytes([b[0], b[1]])),
        (DataType::I16, true) => (f64::from(i16::from_le_bytes([b[0], b[1]])) / 32767.0).max(-1.0),
        (DataType::U16, false) => f64::from(u16::from_le_bytes([b[0], b[1]])),
        (DataType::U16, true) => f64::from(u16::from_le_bytes([b[0], b[1]])) / 65535.0,
        (DataType::U32, false) => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        (DataType::U32, true) => {
            f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])) / 4294967295.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalized_components_follow_the_gltf_formulas() {
        let d = |t, n, b: &[u8]| component_decoder(t, n)(b);
        // Signed: max(c / (2ⁿ⁻¹ − 1), −1), so both −128 and −127 are −1.
        assert_eq!(d(DataType::I8, true, &[0x80]), -1.0);
        assert_eq!(d(DataType::I8, true, &[0x81]), -1.0);
        assert_eq!(d(DataType::I8, true, &[127]), 1.0);
        assert_eq!(d(DataType::I16, true, &(-32768i16).to_le_bytes()), -1.0);
        assert_eq!(
            d(DataType::I16, true, &16384i16.to_le_bytes()),
            16384.0 / 32767.0
        );
        // Unsigned: c / (2ⁿ − 1).
        assert_eq!(d(DataType::U8, true, &[255]), 1.0);
        assert_eq!(d(DataType::U16, true, &65535u16.to_le_bytes()), 1.0);
        assert_eq!(d(DataType::U16, true, &1u16.to_le_bytes()), 1.0 / 65535.0);
        // Not normalized: the integer itself.
        assert_eq!(d(DataType::I8, false, &[0x80]), -128.0);
        assert_eq!(d(DataType::U16, false, &65535u16.to_le_bytes()), 65535.0);
        assert_eq!(
            d(DataType::U32, false, &u32::MAX.to_le_bytes()),
            4_294_967_295.0
        );
        assert_eq!(d(DataType::F32, false, &1.5f32.to_le_bytes()), 1.5);
    }
}
