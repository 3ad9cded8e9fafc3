//! `tests/corpus/`: `assets/room/room.obj` converted by real tools (see the
//! corpus README for versions and commands). Each file that loads is
//! compared with the OBJ; Draco files must be refused in one line that
//! names the extension and the command to run. The meshopt file is also
//! damaged on purpose (its stream, its extension objects, a fallback buffer
//! that claims terabytes): each is refused in one line naming the view or
//! buffer.
//!
//! Bounds: every vertex moves by at most `delta` per axis (half a
//! quantization step, or a step for files quantized twice), so a bounds
//! corner moves by at most `delta`, and a triangle's area by at most its
//! perimeter × √3·delta (each vertex moves ≤ √3·delta; ∂A/∂v is half the
//! opposite edge) plus a second-order term 3·(√3·delta)² — summed over the
//! OBJ's triangles.

use std::path::PathBuf;

use scanlux_scene::{Scene, SceneError};

use crate::generate::{crate_dir, glb_of};

fn corpus(name: &str) -> PathBuf {
    crate_dir().join("tests/corpus").join(name)
}

fn load(path: &std::path::Path) -> Result<Scene, SceneError> {
    let toml = format!(
        "[scene]\ngeometry = \"{}\"\n[[light]]\nkind = \"point\"\nposition = [2, 2.5, 3]\nintensity = 100.0\n",
        path.display()
    );
    Scene::from_toml_str(&toml, &crate_dir().join("corpus.toml")).map(|l| l.value)
}

fn obj() -> Scene {
    load(&crate_dir().join("../../assets/room/room.obj")).unwrap()
}

fn area(s: &Scene) -> f64 {
    s.faces().map(|f| scanlux_geom::area(&f.vertex_vec())).sum()
}

fn perimeter(s: &Scene) -> f64 {
    s.faces()
        .map(|f| {
            let v = f.vertex_vec();
            (0..v.len())
                .map(|i| (v[(i + 1) % v.len()] - v[i]).length())
                .sum::<f64>()
        })
        .sum()
}

/// Largest side of the OBJ's bounds, metres.
fn extent(s: &Scene) -> f64 {
    let b = s.bounds();
    (b.max - b.min).max_element()
}

/// Compares a loaded corpus file with the OBJ: same face count and
/// materials, bounds within `delta` per axis, area within the bound above.
fn compare(name: &str, delta: f64) {
    let reference = obj();
    let s = load(&corpus(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(s.face_count(), reference.face_count(), "{name}");
    let (a, b) = (s.bounds(), reference.bounds());
    let corner = (a.min - b.min)
        .abs()
        .max((a.max - b.max).abs())
        .max_element();
    assert!(
        corner <= delta,
        "{name}: bounds differ by {corner} > {delta}"
    );
    let d = 3f64.sqrt() * delta;
    let area_bound = perimeter(&reference) * d + 3.0 * d * d * reference.face_count() as f64;
    let da = (area(&s) - area(&reference)).abs();
    assert!(
        da <= area_bound,
        "{name}: area differs by {da} m² > {area_bound}"
    );
    let mut names: Vec<(&str, [f64; 3])> = s
        .materials
        .iter()
        .map(|m| (m.name.as_str(), m.rho))
        .collect();
    let mut want: Vec<(&str, [f64; 3])> = reference
        .materials
        .iter()
        .map(|m| (m.name.as_str(), m.rho))
        .collect();
    names.sort_by(|x, y| x.0.cmp(y.0));
    want.sort_by(|x, y| x.0.cmp(y.0));
    assert_eq!(names, want, "{name}");
    eprintln!(
        "{name}: {} faces, bounds within {corner:.2e} m (bound {delta:.2e}), area {:.6} vs {:.6} m² (Δ {da:.2e}, bound {area_bound:.2e})",
        s.face_count(),
        area(&s),
        area(&reference)
    );
}

#[test]
fn obj2gltf_glb_matches_the_obj_to_f32_rounding() {
    // f32 positions: ≤ 2⁻²⁴ × 6 m of rounding.
    compare("room_obj2gltf.glb", 6.0 * 2f64.powi(-24));
}

#[test]
fn gltfpack_quantized_glb_matches_the_obj_within_half_a_step() {
    // 14-bit integer positions over the largest side: step = extent / 16383.
    compare("room_gltfpack.glb", extent(&obj()) / 16383.0 / 2.0 + 1e-9);
}

#[test]
fn meshopt_file_unpacked_by_gltfpack_matches_within_a_step() {
    // Quantized twice (gltfpack then gltfpack again): two half steps.
    compare("room_meshopt_unpacked.glb", extent(&obj()) / 16383.0 + 1e-9);
}

#[test]
fn gltfpack_meshopt_compressed_glb_matches_the_obj_within_half_a_step() {
    // EXT_meshopt_compression over the same 14-bit positions as
    // `room_gltfpack.glb`: decoding is lossless, so the same half step.
    compare(
        "room_gltfpack_cc.glb",
        extent(&obj()) / 16383.0 / 2.0 + 1e-9,
    );
}

/// The meshopt file decodes to the very geometry of the file gltfpack wrote
/// from the same input without `-cc` (the same 14-bit positions): the same
/// faces, vertex for vertex (each face's ring started at its least vertex;
/// the encoder may reorder faces and rotate them).
#[test]
fn gltfpack_meshopt_glb_decodes_to_the_uncompressed_gltfpack_geometry() {
    let packed = load(&corpus("room_gltfpack_cc.glb")).unwrap();
    let plain = load(&corpus("room_gltfpack.glb")).unwrap();
    let faces = |s: &Scene| {
        let mut all: Vec<Vec<[u64; 3]>> = Vec::new();
        for m in &s.meshes {
            for f in &m.polygons {
                let mut ring: Vec<[u64; 3]> = f
                    .indices
                    .iter()
                    .map(|&i| m.positions[i as usize].to_array().map(f64::to_bits))
                    .collect();
                let k = (0..ring.len()).min_by_key(|&k| ring[k]).unwrap_or(0);
                ring.rotate_left(k);
                all.push(ring);
            }
        }
        all.sort();
        all
    };
    let (a, b) = (faces(&packed), faces(&plain));
    assert_eq!(a.len(), b.len());
    let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
    assert_eq!(differ, 0, "{differ} of {} faces differ", a.len());
}

#[test]
fn draco_file_decoded_by_gltf_transform_matches_within_half_a_draco_step() {
    // gltf-pipeline's Draco default: 11-bit positions over each mesh's
    // largest side (at most the room's).
    compare(
        "room_draco_copied.glb",
        extent(&obj()) / 2047.0 / 2.0 + 1e-9,
    );
}

#[test]
fn draco_corpus_file_is_refused_with_the_command_to_run() {
    let (name, ext, command) = (
        "room_draco.glb",
        "KHR_draco_mesh_compression",
        "npx @gltf-transform/cli copy in.glb out.glb",
    );
    let e = load(&corpus(name)).unwrap_err();
    let t = e.to_string();
    assert!(matches!(e, SceneError::Gltf { .. }), "{t}");
    assert!(
        t.contains(name) && t.contains(ext) && t.contains(command),
        "{t}"
    );
    assert_eq!(t.lines().count(), 1, "{t}");
}

/// `room_gltfpack_cc.glb` with its JSON edited by `json` and its binary
/// chunk by `bin`, written to `dir/name`.
fn damaged_meshopt(
    dir: &std::path::Path,
    name: &str,
    json: impl FnOnce(&mut serde_json::Value),
    bin: impl FnOnce(&mut Vec<u8>),
) -> PathBuf {
    let glb = std::fs::read(corpus("room_gltfpack_cc.glb")).unwrap();
    let word = |at: usize| u32::from_le_bytes(glb[at..at + 4].try_into().unwrap()) as usize;
    let json_len = word(12);
    let mut doc: serde_json::Value = serde_json::from_slice(&glb[20..20 + json_len]).unwrap();
    let bin_at = 20 + json_len;
    let mut data = glb[bin_at + 8..bin_at + 8 + word(bin_at)].to_vec();
    json(&mut doc);
    bin(&mut data);
    while !data.len().is_multiple_of(4) {
        data.push(0);
    }
    let path = dir.join(name);
    std::fs::write(&path, glb_of(&serde_json::to_vec(&doc).unwrap(), &data)).unwrap();
    path
}

#[test]
fn damaged_meshopt_files_are_refused_in_one_line_naming_the_view_or_buffer() {
    let d = tempfile::tempdir().unwrap();
    let ext = |doc: &mut serde_json::Value, view: usize| -> serde_json::Value {
        doc["bufferViews"][view]["extensions"]["EXT_meshopt_compression"].take()
    };
    let set = |doc: &mut serde_json::Value, view: usize, key: &str, v: serde_json::Value| {
        let mut e = ext(doc, view);
        e[key] = v;
        doc["bufferViews"][view]["extensions"]["EXT_meshopt_compression"] = e;
    };
    let cases: Vec<(&str, PathBuf, &str)> = vec![
        (
            "a broken vertex stream",
            // Byte 0 of the attribute stream is its header (0xa0: version 0).
            damaged_meshopt(d.path(), "header.glb", |_| {}, |b| b[0] = 0x5a),
            "buffer view 0: EXT_meshopt_compression: cannot decode 200 Attributes elements",
        ),
        (
            "a truncated index stream",
            damaged_meshopt(
                d.path(),
                "short.glb",
                |j| set(j, 1, "byteLength", serde_json::json!(40)),
                |_| {},
            ),
            "buffer view 1: EXT_meshopt_compression: cannot decode 690 Triangles elements",
        ),
        (
            "a source range past its buffer",
            damaged_meshopt(
                d.path(),
                "past.glb",
                |j| set(j, 0, "byteOffset", serde_json::json!(1_000_000)),
                |_| {},
            ),
            "buffer view 0: EXT_meshopt_compression: 762 bytes from byte 1000000 run past",
        ),
        (
            "an unknown mode",
            damaged_meshopt(
                d.path(),
                "mode.glb",
                |j| set(j, 0, "mode", serde_json::json!("POINTS")),
                |_| {},
            ),
            "mode \"POINTS\" is not one of ATTRIBUTES, TRIANGLES, INDICES",
        ),
        (
            "a missing count",
            damaged_meshopt(
                d.path(),
                "count.glb",
                |j| {
                    let mut e = ext(j, 0);
                    e.as_object_mut().unwrap().remove("count");
                    j["bufferViews"][0]["extensions"]["EXT_meshopt_compression"] = e;
                },
                |_| {},
            ),
            "buffer view 0: EXT_meshopt_compression: \"count\" is missing",
        ),
        (
            "more decoded bytes than the view holds",
            damaged_meshopt(
                d.path(),
                "count_big.glb",
                |j| set(j, 0, "count", serde_json::json!(400)),
                |_| {},
            ),
            "buffer view 0: EXT_meshopt_compression:",
        ),
        (
            "a count whose decoded size overflows 64 bits",
            damaged_meshopt(
                d.path(),
                "overflow.glb",
                |j| set(j, 0, "count", serde_json::json!(u64::MAX / 2)),
                |_| {},
            ),
            "elements of 8 bytes decode to more than the 536870912 bytes scanlux decodes",
        ),
        (
            "a fallback buffer of a terabyte",
            damaged_meshopt(
                d.path(),
                "huge.glb",
                |j| j["buffers"][1]["byteLength"] = serde_json::json!(1u64 << 40),
                |_| {},
            ),
            "buffer 1: an EXT_meshopt_compression fallback buffer of 1099511627776 bytes",
        ),
    ];
    for (what, path, want) in cases {
        let e = load(&path).unwrap_err();
        let t = e.to_string();
        assert!(matches!(e, SceneError::Gltf { .. }), "{what}: {t}");
        let file = path.file_name().unwrap().to_str().unwrap();
        assert!(t.contains(file) && t.contains(want), "{what}: {t}");
        assert_eq!(t.lines().count(), 1, "{what}: {t}");
    }
}
