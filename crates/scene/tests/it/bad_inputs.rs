//! The bad-input corpus (`tests/bad/`): each file fails with its specific
//! error, naming the file and the line or element, and saying what to do.

use scanlux_scene::{Scene, SceneError};

use crate::generate::crate_dir;

fn fail(name: &str) -> (SceneError, String) {
    let path = crate_dir().join("tests/bad").join(name);
    match Scene::load(&path) {
        Ok(_) => panic!("{name} loaded but must fail"),
        Err(e) => {
            let text = e.to_string();
            (e, text)
        }
    }
}

fn has(text: &str, parts: &[&str]) {
    for p in parts {
        assert!(text.contains(p), "message lacks {p:?}: {text}");
    }
}

#[test]
fn truncated_scene_file_is_a_syntax_error_at_its_line() {
    let (e, t) = fail("truncated.toml");
    assert!(matches!(e, SceneError::Syntax { line: 1, .. }), "{t}");
    has(&t, &["truncated.toml:1:"]);
}

#[test]
fn wrong_type_is_a_syntax_error_at_the_value() {
    let (e, t) = fail("wrong_type.toml");
    assert!(
        matches!(
            e,
            SceneError::Syntax {
                line: 4,
                column: 9,
                ..
            }
        ),
        "{t}"
    );
    has(&t, &["wrong_type.toml:4:9", "u32"]);
}

#[test]
fn unknown_key_is_named_with_the_expected_ones() {
    let (e, t) = fail("unknown_key.toml");
    assert!(
        matches!(
            e,
            SceneError::Syntax {
                line: 4,
                column: 1,
                ..
            }
        ),
        "{t}"
    );
    has(&t, &["unknown field `shadng`", "shading"]);
}

#[test]
fn nan_light_position_is_invalid_at_its_line() {
    let (e, t) = fail("nan_light.toml");
    assert!(matches!(e, SceneError::Invalid { line: 5, .. }), "{t}");
    has(&t, &["not finite", "write three finite numbers"]);
}

#[test]
fn nan_vertex_names_file_line_and_vertex() {
    let (e, t) = fail("nan_vertex.toml");
    assert!(matches!(e, SceneError::ObjLine { line: 2, .. }), "{t}");
    has(
        &t,
        &[
            "nan_vertex.obj:2:",
            "vertex 2",
            "not a finite number",
            "v nan 0 0",
        ],
    );
}

#[test]
fn out_of_range_index_names_the_line() {
    let (e, t) = fail("bad_index.toml");
    assert!(matches!(e, SceneError::ObjLine { line: 4, .. }), "{t}");
    has(&t, &["bad_index.obj:4:", "out of range", "f 1 2 9"]);
}

#[test]
fn missing_geometry_file_names_the_resolved_path() {
    let (e, t) = fail("missing_geometry.toml");
    assert!(
        matches!(e, SceneError::Io { ref path, .. } if path.ends_with("no_such_room.obj")),
        "{t}"
    );
    has(&t, &["relative to it"]);
}

#[test]
fn missing_photometric_file_is_an_io_error() {
    let (e, t) = fail("missing_ies.toml");
    assert!(
        matches!(e, SceneError::Io { ref path, .. } if path.ends_with("missing.ies")),
        "{t}"
    );
}

#[test]
fn broken_ies_header_says_what_is_missing() {
    let (e, t) = fail("broken_ies.toml");
    assert!(matches!(e, SceneError::Ies { .. }), "{t}");
    has(&t, &["broken_header.ies", "no TILT= line", "TILT=NONE"]);
}

#[test]
fn tilt_file_reference_says_to_inline_it() {
    let (e, t) = fail("tilt_file.toml");
    assert!(matches!(e, SceneError::Ies { line: 3, .. }), "{t}");
    has(&t, &["TILT=lamp.tlt", "TILT=INCLUDE"]);
}

#[test]
fn short_ldt_is_truncated() {
    let (e, t) = fail("short_ldt.toml");
    assert!(matches!(e, SceneError::Ldt { .. }), "{t}");
    has(&t, &["short.ldt", "truncated"]);
}

#[test]
fn degenerate_camera_points_at_the_camera_table() {
    let (e, t) = fail("degenerate_camera.toml");
    assert!(matches!(e, SceneError::Invalid { line: 5, .. }), "{t}");
    has(&t, &["look_at", "same point"]);
}

#[test]
fn zero_length_and_zero_area_lights_are_invalid() {
    let (e, t) = fail("zero_length_light.toml");
    assert!(matches!(e, SceneError::Invalid { line: 3, .. }), "{t}");
    let (e, t) = fail("zero_area_light.toml");
    assert!(matches!(e, SceneError::Invalid { line: 5, .. }), "{t}");
}

#[test]
fn a_scene_needs_a_light() {
    let (e, t) = fail("no_lights.toml");
    assert!(matches!(e, SceneError::NoLights { .. }), "{t}");
    has(&t, &["[[light]]"]);
}

#[test]
fn unknown_kind_and_foreign_keys_are_invalid() {
    let (e, t) = fail("unknown_kind.toml");
    assert!(matches!(e, SceneError::Invalid { line: 4, .. }), "{t}");
    has(&t, &["\"spot\"", "kind = \"point\""]);
    let (e, t) = fail("key_of_other_kind.toml");
    assert!(matches!(e, SceneError::Invalid { line: 7, .. }), "{t}");
    has(&t, &["`vertices` is not a key of a point light"]);
}

#[test]
fn unknown_geometry_format_is_named() {
    let (e, t) = fail("unknown_format.toml");
    assert!(matches!(e, SceneError::UnknownGeometryFormat { .. }), "{t}");
    has(&t, &[".obj, .gltf or .glb"]);
}

#[test]
fn broken_gltf_and_missing_buffer_are_gltf_errors() {
    let (e, t) = fail("broken_gltf.toml");
    assert!(matches!(e, SceneError::Gltf { .. }), "{t}");
    let (e, t) = fail("missing_bin.toml");
    assert!(matches!(e, SceneError::Gltf { .. }), "{t}");
}

#[test]
fn bad_table_step_and_negative_scale_are_invalid() {
    let (e, t) = fail("bad_step.toml");
    assert!(matches!(e, SceneError::Invalid { line: 3, .. }), "{t}");
    let (e, t) = fail("negative_scale.toml");
    assert!(
        matches!(
            e,
            SceneError::Invalid {
                line: 3,
                column: 9,
                ..
            }
        ),
        "{t}"
    );
    has(&t, &["scale"]);
}

/// A one-triangle glTF whose accessor and buffer-view fields are replaced:
/// `accessor` and `view` are JSON objects, the 36-byte buffer `tri.bin` is
/// written next to it.
fn gltf_case(accessor: &str, view: &str) -> Result<(), SceneError> {
    let d = tempfile::tempdir().unwrap();
    let mut bin = Vec::new();
    for c in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend_from_slice(&c.to_le_bytes());
    }
    std::fs::write(d.path().join("tri.bin"), &bin).unwrap();
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],"accessors":[{accessor}],"bufferViews":[{view}],"buffers":[{{"byteLength":36,"uri":"tri.bin"}}]}}"#
    );
    std::fs::write(d.path().join("m.gltf"), json).unwrap();
    gltf_scene(d.path(), "m.gltf")
}

fn gltf_scene(dir: &std::path::Path, name: &str) -> Result<(), SceneError> {
    let toml = format!(
        "[scene]\ngeometry = \"{name}\"\n[[light]]\nkind = \"point\"\nposition = [1, 2, 1]\nintensity = 1.0\n"
    );
    Scene::from_toml_str(&toml, &dir.join("s.toml")).map(|_| ())
}

const GOOD_ACCESSOR: &str =
    r#"{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}"#;
const GOOD_VIEW: &str = r#"{"buffer":0,"byteLength":36}"#;

#[test]
fn hand_made_triangle_gltf_loads() {
    gltf_case(GOOD_ACCESSOR, GOOD_VIEW).unwrap();
}

#[test]
fn gltf_accessor_and_view_ranges_are_checked_before_reading() {
    // Each of these made the gltf crate's reader overflow `usize` (a panic
    // in debug builds) or slice past its data.
    let cases = [
        (
            r#"{"bufferView":0,"componentType":5126,"count":0,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}"#,
            GOOD_VIEW,
            "count",
        ),
        (
            r#"{"bufferView":0,"componentType":5126,"count":18446744073709551615,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}"#,
            GOOD_VIEW,
            "accessor 0",
        ),
        (
            r#"{"bufferView":0,"byteOffset":18446744073709551600,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}"#,
            GOOD_VIEW,
            "accessor 0",
        ),
        (
            GOOD_ACCESSOR,
            r#"{"buffer":0,"byteOffset":18446744073709551600,"byteLength":36}"#,
            "buffer view 0",
        ),
        (
            r#"{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}"#,
            GOOD_VIEW,
            "accessor 0",
        ),
    ];
    for (accessor, view, part) in cases {
        let e = gltf_case(accessor, view).expect_err(accessor);
        let t = e.to_string();
        assert!(matches!(e, SceneError::Gltf { .. }), "{t}");
        has(&t, &["m.gltf", part]);
    }
}

#[test]
fn glb_with_a_short_length_field_is_an_error() {
    // The gltf crate subtracts the 12-byte header from the length field
    // without checking it (a panic in debug builds).
    let d = tempfile::tempdir().unwrap();
    let mut glb = b"glTF".to_vec();
    glb.extend_from_slice(&2u32.to_le_bytes());
    glb.extend_from_slice(&4u32.to_le_bytes());
    std::fs::write(d.path().join("m.glb"), &glb).unwrap();
    let e = gltf_scene(d.path(), "m.glb").unwrap_err();
    let t = e.to_string();
    assert!(matches!(e, SceneError::Gltf { .. }), "{t}");
    has(&t, &["m.glb", "length"]);
}

#[test]
fn invalid_gltf_spot_names_light_node_and_remedy() {
    // outerConeAngle below innerConeAngle: the spot cannot be built.
    let d = tempfile::tempdir().unwrap();
    let json = r#"{"asset":{"version":"2.0"},"extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":{"lights":[{"name":"bad spot","type":"spot","intensity":10,"spot":{"innerConeAngle":0.6,"outerConeAngle":0.3}}]}},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"extensions":{"KHR_lights_punctual":{"light":0}}}]}"#;
    std::fs::write(d.path().join("m.gltf"), json).unwrap();
    let e = gltf_scene(d.path(), "m.gltf").unwrap_err();
    let t = e.to_string();
    assert!(matches!(e, SceneError::Light { .. }), "{t}");
    has(
        &t,
        &[
            "m.gltf",
            "bad spot",
            "node 0",
            "fix this KHR_lights_punctual light",
        ],
    );
}

#[test]
fn gltf_node_with_a_missing_light_is_an_error() {
    // The gltf crate's Node::light unwraps both the root's light list and
    // the index; validation must reject these before it is called.
    let d = tempfile::tempdir().unwrap();
    for (json, what) in [
        (
            r#"{"asset":{"version":"2.0"},"extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":{"lights":[{"type":"point"}]}},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"extensions":{"KHR_lights_punctual":{"light":5}}}]}"#,
            "index out of range",
        ),
        (
            r#"{"asset":{"version":"2.0"},"extensionsUsed":["KHR_lights_punctual"],"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"extensions":{"KHR_lights_punctual":{"light":0}}}]}"#,
            "no light list",
        ),
    ] {
        std::fs::write(d.path().join("m.gltf"), json).unwrap();
        let e = gltf_scene(d.path(), "m.gltf").expect_err(what);
        let t = e.to_string();
        assert!(matches!(e, SceneError::Gltf { .. }), "{what}: {t}");
        has(&t, &["m.gltf"]);
    }
}

#[test]
fn ies_with_one_vertical_angle_is_an_ies_error_not_a_scene_file_error() {
    // One vertical angle: photometry's table refused it, and the error was
    // placed at the scene file's light table ("fix the light's values").
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("one.ies"),
        "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 1 1 1 2 0 0 0\n1 1 10\n0\n0\n100\n",
    )
    .unwrap();
    std::fs::write(
        d.path().join("t.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 3 2\n",
    )
    .unwrap();
    let toml = "[scene]\ngeometry = \"t.obj\"\n[[light]]\nkind = \"point\"\nposition = [1, 2, 1]\ndistribution = { ies = \"one.ies\" }\n";
    let e = Scene::from_toml_str(toml, &d.path().join("s.toml")).unwrap_err();
    let t = e.to_string();
    assert!(matches!(e, SceneError::Ies { line: 3, .. }), "{t}");
    has(&t, &["one.ies", "1 vertical angle", "at least 2"]);
}
