//! EXT_meshopt_compression (what `gltfpack -c`/`-cc` writes): buffer views
//! stored compressed in another buffer, decoded when the file is loaded.
//!
//! A compressed view names, in its extension object, the source bytes
//! (`buffer`, `byteOffset`, `byteLength`), the decoded layout (`count`
//! elements of `byteStride` bytes), the codec (`mode`: ATTRIBUTES, TRIANGLES
//! or INDICES) and an optional `filter` (OCTAHEDRAL, QUATERNION,
//! EXPONENTIAL). Its own `buffer` is usually a *fallback* buffer, marked
//! `"fallback": true`, that has a length but no data. Here the buffers are
//! loaded as the gltf crate loads them, except that a fallback buffer
//! without a uri is allocated (zeroed) instead of read; then every
//! compressed view is decoded into its place, so the accessor code reads
//! decoded bytes as from any other file.
//!
//! The codecs and filters are those of the `meshoptimizer-rs` crate (a
//! pure-Rust port of meshoptimizer 1.3, byte-identical to the C++ decoder),
//! with its resource limits; scanlux only parses the extension objects and
//! checks their ranges.

use std::path::Path;

use gltf::buffer::Data;
use meshoptimizer_rs::codec::{Filter, Mode, decode_buffer_view};
use meshoptimizer_rs::{Limits, Workspace};

use crate::limits::MAX_GEOMETRY_FILE_BYTES;

/// The extension's name.
pub(crate) const EXTENSION: &str = "EXT_meshopt_compression";

/// Largest fallback buffer allocated, and largest decoded view: the cap on
/// a geometry file, so that a header claiming terabytes is refused before
/// any allocation (a decoded room is a few times its compressed size).
const MAX_DECODED_BYTES: u64 = MAX_GEOMETRY_FILE_BYTES;

/// A compressed view's extension object, parsed.
struct Compressed {
    buffer: usize,
    offset: usize,
    length: usize,
    stride: usize,
    count: usize,
    mode: Mode,
    filter: Filter,
}

/// Loads the buffers of `document` (GLB binary chunk `blob`, external files
/// relative to `base`) and decodes every meshopt-compressed view into its
/// buffer. Errors are one line naming the buffer or view and what is wrong.
pub(crate) fn import_buffers(
    document: &gltf::Document,
    base: Option<&Path>,
    mut blob: Option<Vec<u8>>,
) -> Result<Vec<Data>, String> {
    let mut buffers = Vec::with_capacity(document.buffers().len());
    for buffer in document.buffers() {
        let fallback = matches!(buffer.source(), gltf::buffer::Source::Bin)
            && buffer
                .extension_value(EXTENSION)
                .and_then(|v| v.get("fallback"))
                .and_then(|v| v.as_bool())
                == Some(true);
        let data = if fallback {
            let len = buffer.length();
            if len as u64 > MAX_DECODED_BYTES {
                return Err(format!(
                    "buffer {}: an {EXTENSION} fallback buffer of {len} bytes, more than the \
                     {MAX_DECODED_BYTES} scanlux decodes; split the file",
                    buffer.index()
                ));
            }
            Data(vec![0; len])
        } else {
            // As `gltf::import_buffers`, with its messages.
            let data = Data::from_source_and_blob(buffer.source(), base, &mut blob)
                .map_err(|e| e.to_string())?;
            if data.len() < buffer.length() {
                return Err(gltf::Error::BufferLength {
                    buffer: buffer.index(),
                    expected: buffer.length(),
                    actual: data.len(),
                }
                .to_string());
            }
            data
        };
        buffers.push(data);
    }
    let mut workspace = Workspace::new(Limits::default());
    for view in document.views() {
        let Some(ext) = view.extension_value(EXTENSION) else {
            continue;
        };
        let at = |m: String| format!("buffer view {}: {EXTENSION}: {m}", view.index());
        let c = parse(ext).map_err(at)?;
        let decoded = decode(&c, &buffers, &mut workspace).map_err(at)?;
        let dest = buffers
            .get_mut(view.buffer().index())
            .map(|d| &mut d.0)
            .ok_or_else(|| at(format!("buffer {} does not exist", view.buffer().index())))?;
        let start = view.offset();
        match start.checked_add(decoded.len()) {
            Some(end) if end <= dest.len() && decoded.len() <= view.length() => {
                dest[start..end].copy_from_slice(&decoded);
            }
            _ => {
                return Err(at(format!(
                    "{} decoded bytes do not fit the view ({} bytes from byte {start} of buffer {}); \
                     fix the view's count or byteStride",
                    decoded.len(),
                    view.length(),
                    view.buffer().index()
                )));
            }
        }
    }
    Ok(buffers)
}

/// The extension object `ext` of a view, checked for its required members.
fn parse(ext: &gltf::json::Value) -> Result<Compressed, String> {
    let size = |key: &str, default: Option<usize>| -> Result<usize, String> {
        match ext.get(key) {
            None => default.ok_or_else(|| format!("\"{key}\" is missing")),
            Some(v) => v
                .as_u64()
                .and_then(|n| usize::try_from(n).ok())
                .ok_or_else(|| format!("\"{key}\" = {v} is not a byte count or element count")),
        }
    };
    let name = |key: &str, default: Option<&'static str>| -> Result<String, String> {
        match ext.get(key) {
            None => default
                .map(str::to_owned)
                .ok_or_else(|| format!("\"{key}\" is missing")),
            Some(v) => v
                .as_str()
                .map(str::to_owned)
                .ok_or_else(|| format!("\"{key}\" = {v} is not a string")),
        }
    };
    let mode = name("mode", None)?;
    let filter = name("filter", Some("NONE"))?;
    Ok(Compressed {
        buffer: size("buffer", None)?,
        offset: size("byteOffset", Some(0))?,
        length: size("byteLength", None)?,
        stride: size("byteStride", None)?,
        count: size("count", None)?,
        mode: Mode::parse(&mode)
            .map_err(|_| format!("mode \"{mode}\" is not one of ATTRIBUTES, TRIANGLES, INDICES"))?,
        filter: Filter::parse(&filter).map_err(|_| {
            format!("filter \"{filter}\" is not one of NONE, OCTAHEDRAL, QUATERNION, EXPONENTIAL")
        })?,
    })
}

/// The decoded bytes (`count × byteStride`) of compressed view `c`.
fn decode(c: &Compressed, buffers: &[Data], workspace: &mut Workspace) -> Result<Vec<u8>, String> {
    let decoded = (c.count as u64).checked_mul(c.stride as u64);
    if decoded.is_none_or(|d| d > MAX_DECODED_BYTES) {
        return Err(format!(
            "{} elements of {} bytes decode to more than the {MAX_DECODED_BYTES} bytes scanlux \
             decodes; split the file",
            c.count, c.stride
        ));
    }
    let source = buffers
        .get(c.buffer)
        .ok_or_else(|| format!("source buffer {} does not exist", c.buffer))?;
    let bytes = c
        .offset
        .checked_add(c.length)
        .and_then(|end| source.0.get(c.offset..end))
        .ok_or_else(|| {
            format!(
                "{} bytes from byte {} run past the {} bytes of source buffer {}; \
                 fix the extension's byteOffset or byteLength",
                c.length,
                c.offset,
                source.0.len(),
                c.buffer
            )
        })?;
    decode_buffer_view(c.mode, c.filter, c.count, c.stride, bytes, workspace).map_err(|e| {
        format!(
            "cannot decode {} {:?} elements of {} bytes ({e}); the file is damaged or was \
             written by a newer encoder",
            c.count, c.mode, c.stride
        )
    })
}
