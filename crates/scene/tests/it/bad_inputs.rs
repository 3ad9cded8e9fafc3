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
fn nan_vertex_names_mesh_and_vertex() {
    let (e, t) = fail("nan_vertex.toml");
    assert!(matches!(e, SceneError::Geometry { .. }), "{t}");
    has(&t, &["nan_vertex.obj", "vertex 2", "not a finite number"]);
}

#[test]
fn out_of_range_index_is_an_obj_error() {
    let (e, t) = fail("bad_index.toml");
    assert!(matches!(e, SceneError::Obj { .. }), "{t}");
    has(&t, &["bad_index.obj", "out of bounds"]);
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
