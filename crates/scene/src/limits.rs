//! Input limits and the one bounded file reader every loader uses.
//!
//! Every file scanlux reads is read through [`read_capped`] with a cap for
//! its kind, so a path pointing at `/dev/zero`, a FIFO or a multi-gigabyte
//! file fails after reading at most the cap (a regular file larger than its
//! cap fails from its metadata, before reading anything). Counts that drive
//! memory or time (vertices, faces, vertices per face, lights, pixels) are
//! checked before the work they cause. The caps are far above any real
//! scene of the kind scanlux renders (a room, a floor of a building); a file
//! that exceeds one is almost certainly corrupt or hostile.

use std::io::Read;
use std::path::Path;

use crate::error::SceneError;

/// One mebibyte, bytes.
const MIB: u64 = 1 << 20;

/// Largest scene file (TOML), bytes: 16 MiB. Scene files are written by
/// hand or by small scripts; a 18,001-value `relative` table is about
/// 200 KiB, so this leaves room for thousands of lights.
pub const MAX_SCENE_FILE_BYTES: u64 = 16 * MIB;

/// Largest IES or EULUMDAT file, bytes: 16 MiB. Real photometric files are
/// a few KiB to 1 MiB (a 1° grid, 361 × 181 values, is about 500 KiB). The
/// parsers tokenise the whole file (24 bytes per number) and unfold
/// symmetric tables up to fourfold, so this cap bounds a parse to a few
/// hundred MB; the IES angle-count cap (`ies::MAX_ANGLES`² values) alone
/// would not.
pub const MAX_PHOTOMETRY_FILE_BYTES: u64 = 16 * MIB;

/// Largest MTL file, bytes: 64 MiB (one material is a few lines; this is
/// ~ a million materials).
pub const MAX_MTL_FILE_BYTES: u64 = 64 * MIB;

/// Largest geometry file (OBJ, glTF JSON, GLB) and largest single external
/// glTF buffer, bytes: 512 MiB. An OBJ of [`MAX_FACES`] triangles with
/// shared vertices is about 120 MiB of text (10⁶ triangles: 29 MB), a GLB
/// of them about 70 MiB; 512 MiB leaves room for verbose exporters (long
/// decimals, normals, texture coordinates) while bounding the memory a load can take (a device such
/// as `/dev/zero` is read up to the cap, so the cap is also the worst-case
/// memory of the read).
pub const MAX_GEOMETRY_FILE_BYTES: u64 = 512 * MIB;

/// Largest number of vertices in one geometry file: 2²³ = 8,388,608. With
/// [`MAX_FACES`] this bounds load memory to a few GiB (positions are 24
/// bytes, each face holds its index list and the validation keeps a key).
pub const MAX_VERTICES: usize = 1 << 23;

/// Largest number of faces in one geometry file (before splitting
/// non-convex faces): 2²² = 4,194,304. A million-triangle OBJ loads in
/// 2.8 s and 231 MB peak (`scanlux info`, measured in the crate README);
/// the renderer's shadow plans and per-face state grow with the face count, and a room of more faces is
/// better simplified before rendering.
pub const MAX_FACES: usize = 1 << 22;

/// Largest total number of face corners (vertex references summed over
/// all faces) in one geometry file: 2²⁵ = 33,554,432, eight per face at
/// [`MAX_FACES`]. Without it a file of a few hundred thousand 1024-gons
/// would pass the face cap and need gigabytes of indices and triangles.
pub const MAX_FACE_CORNERS: usize = 1 << 25;

/// Largest number of vertices in one face: 1024. Non-convex faces are split
/// by ear clipping, which is O(n³) in the vertex count: a 1024-gon takes a
/// fraction of a second, a 10⁵-gon would take hours. Real polygons (a
/// round table top, an L-shaped room) have tens of vertices.
pub const MAX_FACE_VERTICES: usize = 1024;

/// Largest |coordinate| of a vertex, light or camera position in world
/// metres (after `[scene] scale`): 10⁶ m (1000 km). The closed-form
/// kernels square distances and the camera's clip range spans the scene, so
/// coordinates must stay many orders of magnitude inside f64's range; no
/// building needs more.
pub const MAX_COORDINATE_M: f64 = 1e6;

/// Largest number of lights (scene file and glTF together): 10,000. Every
/// light is evaluated at every shaded point and gets its own shadow plan,
/// so render time grows linearly with the count; at the cap a 640×480
/// exact render makes 3·10⁹ closed-form evaluations.
pub const MAX_LIGHTS: usize = 10_000;

/// Largest image in pixels (width × height): 2²⁸ = 268,435,456 (16384²).
/// Each side may be up to `MAX_IMAGE_SIDE` = 65536, but the renderer keeps
/// per-pixel buffers (linear RGB, lux, depth, face id: tens of bytes per
/// pixel) and the assembled 8-bit image alone is 805 MB at this cap; a
/// 65536 × 65536 image (4.3 · 10⁹ pixels) would need hundreds of GB.
pub const MAX_PIXELS: u64 = 1 << 28;

/// Number of values in one tabulated intensity curve (scene-file
/// `relative` table, or the γ angles × C planes of a photometric file)
/// above which a warning says the curve is long: 2000. A 0.1° grid has
/// 1801 values; longer ones (`step_deg = 0.01` gives 18,001) are accepted
/// but make the renderer's per-kink work grow, which it caps.
pub const LONG_CURVE_VALUES: usize = 2000;

/// Reads `path` whole, failing with [`SceneError::TooLarge`] if it holds
/// more than `cap` bytes (`what` names the kind of file in the message, e.g.
/// `"IES file"`). Public so tools reading these files directly (`scanlux
/// curve lamp.ies`) apply the same caps. A regular file is checked by its length first;
/// anything else (a device, a FIFO) is read up to `cap + 1` bytes, so the
/// read stops early and memory stays bounded by the cap.
pub fn read_capped(path: &Path, cap: u64, what: &'static str) -> Result<Vec<u8>, SceneError> {
    let io = |source| SceneError::Io {
        path: path.to_path_buf(),
        source,
    };
    let too_large = || SceneError::TooLarge {
        path: path.to_path_buf(),
        what,
        cap,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    if meta.is_dir() {
        return Err(io(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "it is a directory, not a file",
        )));
    }
    if meta.is_file() && meta.len() > cap {
        return Err(too_large());
    }
    let hint = if meta.is_file() { meta.len() } else { 0 };
    let mut bytes = Vec::with_capacity(usize::try_from(hint).unwrap_or(0));
    file.take(cap + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > cap {
        return Err(too_large());
    }
    Ok(bytes)
}

/// Checks that `path` can be read within `cap` without keeping its bytes
/// (for files another module reads afterwards): the same test as
/// [`read_capped`], reading into a sink.
pub(crate) fn check_readable_capped(
    path: &Path,
    cap: u64,
    what: &'static str,
) -> Result<(), SceneError> {
    let io = |source| SceneError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let meta = file.metadata().map_err(io)?;
    let len = if meta.is_file() {
        meta.len()
    } else {
        std::io::copy(&mut file.take(cap + 1), &mut std::io::sink()).map_err(io)?
    };
    if len > cap {
        return Err(SceneError::TooLarge {
            path: path.to_path_buf(),
            what,
            cap,
        });
    }
    Ok(())
}

/// Checks every external buffer of a glTF document against
/// [`MAX_GEOMETRY_FILE_BYTES`] before the gltf crate reads it (it reads
/// whole files, `/dev/zero` included, without a limit), and refuses a
/// relative URI whose percent-encoding is not UTF-8 (the gltf crate unwraps
/// that decoding and panics). Data URIs are inside the capped JSON; files
/// that cannot be opened are left for the gltf crate to report.
pub(crate) fn check_gltf_buffers(
    path: &Path,
    document: &gltf::Document,
    base: Option<&Path>,
) -> Result<(), SceneError> {
    let Some(base) = base else { return Ok(()) };
    for buffer in document.buffers() {
        let gltf::buffer::Source::Uri(uri) = buffer.source() else {
            continue;
        };
        let file = if let Some(rest) = uri.strip_prefix("file://").or(uri.strip_prefix("file:")) {
            std::path::PathBuf::from(rest)
        } else if uri.contains(':') {
            continue; // data URI (inside the JSON) or a scheme the gltf crate refuses
        } else {
            match percent_decode(uri) {
                Some(rel) => base.join(rel),
                None => {
                    return Err(SceneError::Gltf {
                        path: path.to_path_buf(),
                        message: format!(
                            "buffer {}: uri \"{uri}\" has a percent-encoding that is not UTF-8; write the file name plainly",
                            buffer.index()
                        ),
                    });
                }
            }
        };
        match check_readable_capped(&file, MAX_GEOMETRY_FILE_BYTES, "glTF buffer") {
            Err(e @ SceneError::TooLarge { .. }) => return Err(e),
            _ => continue,
        }
    }
    Ok(())
}

/// Adds a glTF primitive's vertex and triangle counts (from its accessors,
/// before anything is read) to `counted` and refuses a running total above
/// [`MAX_VERTICES`] or [`MAX_FACES`]: one accessor may be drawn by many
/// nodes, so the buffer cap alone does not bound the faces.
pub(crate) fn check_gltf_counts(
    path: &Path,
    label: &str,
    primitive: &gltf::Primitive<'_>,
    counted: &mut (usize, usize),
) -> Result<(), SceneError> {
    let vertices = primitive
        .get(&gltf::Semantic::Positions)
        .map_or(0, |a| a.count());
    let faces = primitive.indices().map_or(vertices, |a| a.count()) / 3;
    counted.0 = counted.0.saturating_add(vertices);
    counted.1 = counted.1.saturating_add(faces);
    if counted.0 > MAX_VERTICES || counted.1 > MAX_FACES {
        return Err(SceneError::Geometry {
            path: path.to_path_buf(),
            element: label.to_owned(),
            message: format!(
                "with this primitive the file holds {} vertices and {} triangles, more than the {MAX_VERTICES} vertices (MAX_VERTICES) or {MAX_FACES} faces (MAX_FACES) a geometry file may hold; simplify the model",
                counted.0, counted.1
            ),
        });
    }
    Ok(())
}

/// `%XX` sequences decoded to bytes (anything else kept), as UTF-8; None if
/// the result is not UTF-8.
fn percent_decode(uri: &str) -> Option<String> {
    let b = uri.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        match (
            b[i],
            b.get(i + 1).copied().and_then(hex),
            b.get(i + 2).copied().and_then(hex),
        ) {
            (b'%', Some(h), Some(l)) => {
                out.push((h * 16 + l) as u8);
                i += 3;
            }
            (c, _, _) => {
                out.push(c);
                i += 1;
            }
        }
    }
    String::from_utf8(out).ok()
}

/// Human size of a cap for messages: `64 MiB`.
pub(crate) fn mib(bytes: u64) -> String {
    format!("{} MiB", bytes / MIB)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dev_zero_fails_at_the_cap() {
        let p = Path::new("/dev/zero");
        if !p.exists() {
            return;
        }
        let e = read_capped(p, 1 << 16, "test input").unwrap_err();
        assert!(matches!(e, SceneError::TooLarge { cap: 65536, .. }), "{e}");
        let e = check_readable_capped(p, 1 << 16, "test input").unwrap_err();
        assert!(e.to_string().contains("/dev/zero"), "{e}");
    }

    #[test]
    fn percent_decoding_matches_the_gltf_crate() {
        assert_eq!(percent_decode("a%20b.bin").as_deref(), Some("a b.bin"));
        assert_eq!(percent_decode("a%zz%2").as_deref(), Some("a%zz%2"));
        assert_eq!(percent_decode("%ff.bin"), None);
    }

    #[test]
    fn small_file_is_read_and_large_one_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        std::fs::write(&p, b"12345").unwrap();
        assert_eq!(read_capped(&p, 5, "t").unwrap(), b"12345");
        assert!(matches!(
            read_capped(&p, 4, "t"),
            Err(SceneError::TooLarge { .. })
        ));
        assert!(check_readable_capped(&p, 5, "t").is_ok());
        assert!(matches!(
            read_capped(dir.path(), 4, "t"),
            Err(SceneError::Io { .. })
        ));
    }
}
