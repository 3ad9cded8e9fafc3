//! `tests/corpus/`: `assets/room/room.obj` converted by real tools (see the
//! corpus README for versions and commands). Each file that loads is
//! compared with the OBJ; the compressed ones must be refused in one line
//! that names the extension and the command to run.
//!
//! Bounds: every vertex moves by at most `delta` per axis (half a
//! quantization step, or a step for files quantized twice), so a bounds
//! corner moves by at most `delta`, and a triangle's area by at most its
//! perimeter × √3·delta (each vertex moves ≤ √3·delta; ∂A/∂v is half the
//! opposite edge) plus a second-order term 3·(√3·delta)² — summed over the
//! OBJ's triangles.

use std::path::PathBuf;

use scanlux_scene::{Scene, SceneError};

use crate::generate::crate_dir;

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
fn draco_file_decoded_by_gltf_transform_matches_within_half_a_draco_step() {
    // gltf-pipeline's Draco default: 11-bit positions over each mesh's
    // largest side (at most the room's).
    compare(
        "room_draco_copied.glb",
        extent(&obj()) / 2047.0 / 2.0 + 1e-9,
    );
}

#[test]
fn compressed_corpus_files_are_refused_with_the_command_to_run() {
    for (name, ext, command) in [
        (
            "room_draco.glb",
            "KHR_draco_mesh_compression",
            "npx @gltf-transform/cli copy in.glb out.glb",
        ),
        (
            "room_gltfpack_cc.glb",
            "EXT_meshopt_compression",
            "gltfpack -i in.glb -o out.glb",
        ),
    ] {
        let e = load(&corpus(name)).unwrap_err();
        let t = e.to_string();
        assert!(matches!(e, SceneError::Gltf { .. }), "{t}");
        assert!(
            t.contains(name) && t.contains(ext) && t.contains(command),
            "{t}"
        );
        assert_eq!(t.lines().count(), 1, "{t}");
    }
}
