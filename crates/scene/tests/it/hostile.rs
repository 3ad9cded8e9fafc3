//! Hostile inputs (issue 16): the corpus in `tests/bad/` and cases built at
//! run time (devices, sparse huge files, many copies). Each fails with its
//! error class, naming the file and the line or element — or loads with the
//! warning that says what was done.

use std::path::{Path, PathBuf};
use std::time::Instant;

use scanlux_scene::{
    LONG_CURVE_VALUES, MAX_FACE_VERTICES, MAX_LIGHTS, Scene, SceneError, SceneReport, WarningKind,
};

use crate::generate::crate_dir;

fn bad(name: &str) -> PathBuf {
    crate_dir().join("tests/bad").join(name)
}

fn fail_at(path: &Path) -> (SceneError, String) {
    match Scene::load(path) {
        Ok(_) => panic!("{} loaded but must fail", path.display()),
        Err(e) => {
            let text = e.to_string();
            (e, text)
        }
    }
}

fn fail(name: &str) -> (SceneError, String) {
    fail_at(&bad(name))
}

fn has(text: &str, parts: &[&str]) {
    for p in parts {
        assert!(text.contains(p), "message lacks {p:?}: {text}");
    }
}

/// A scene file in `dir` naming `geometry` with one point light.
fn scene_in(dir: &Path, geometry: &str) -> PathBuf {
    let p = dir.join("s.toml");
    std::fs::write(
        &p,
        format!(
            "[scene]\ngeometry = \"{geometry}\"\n[[light]]\nkind = \"point\"\nposition = [1, 2, 1]\nintensity = 100.0\n"
        ),
    )
    .unwrap();
    p
}

#[test]
fn mtl_colour_of_two_numbers_is_an_error_at_its_line() {
    let (e, t) = fail("short_kd.toml");
    assert!(matches!(e, SceneError::ObjLine { line: 2, .. }), "{t}");
    has(&t, &["short_kd.mtl:2:", "Kd 0.5 0.5", "write `Kd r g b`"]);
}

#[test]
fn one_number_colours_are_grey_and_malformed_unused_ones_warn() {
    let loaded = Scene::load(bad("short_ke.toml")).unwrap();
    let wall = loaded
        .value
        .materials
        .iter()
        .find(|m| m.name == "wall")
        .unwrap();
    assert_eq!(wall.rho, [0.5; 3]);
    let w: Vec<_> = loaded
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::MalformedLineIgnored)
        .collect();
    assert_eq!(w.len(), 1, "{:?}", loaded.warnings);
    has(&w[0].to_string(), &["short_ke.mtl:5", "1 malformed"]);
}

#[test]
fn obj_parse_error_names_line_and_text() {
    let (e, t) = fail("bad_number.toml");
    assert!(matches!(e, SceneError::ObjLine { line: 3, .. }), "{t}");
    has(
        &t,
        &["bad_number.obj:3:", "\"x\" is not a number", "v 0 1 x"],
    );
}

#[test]
fn huge_coordinate_blames_the_geometry_line() {
    let (e, t) = fail("huge_coordinate.toml");
    assert!(matches!(e, SceneError::ObjLine { line: 2, .. }), "{t}");
    has(
        &t,
        &[
            "huge_coordinate.obj:2:",
            "1e300",
            "MAX_COORDINATE_M",
            "vertex 2",
        ],
    );
    assert!(t.len() < 400, "message too long: {t}");
}

#[test]
fn huge_scale_is_reported_in_exponent_form() {
    let (e, t) = fail("huge_scale.toml");
    assert!(matches!(e, SceneError::ObjLine { line: 2, .. }), "{t}");
    has(&t, &["bad_index.obj:2:", "1e300 m after scale 1e300"]);
    assert!(t.len() < 400, "message too long: {t}");
}

#[test]
fn zero_index_and_empty_usemtl_name_their_lines() {
    let (e, t) = fail("zero_index.toml");
    assert!(matches!(e, SceneError::ObjLine { line: 4, .. }), "{t}");
    has(&t, &["zero_index.obj:4:", "start at 1"]);
    let (e, t) = fail("empty_usemtl.toml");
    assert!(matches!(e, SceneError::ObjLine { line: 4, .. }), "{t}");
    has(&t, &["empty_usemtl.obj:4:", "usemtl NAME"]);
}

#[test]
fn tolerance_one_is_refused_at_load() {
    let (e, t) = fail("tolerance_one.toml");
    assert!(matches!(e, SceneError::Invalid { line: 4, .. }), "{t}");
    has(
        &t,
        &[
            "tolerance_one.toml:4:",
            "[render] tolerance = 1 must be in (0, 1)",
        ],
    );
}

#[test]
fn indirect_interpolation_one_is_refused_at_load() {
    let (e, t) = fail("interpolation_one.toml");
    assert!(matches!(e, SceneError::Invalid { line: 4, .. }), "{t}");
    has(
        &t,
        &[
            "interpolation_one.toml:4:",
            "indirect_interpolation = 1 must lie in [0, 1)",
            "or 0 to gather",
        ],
    );
}

#[test]
fn pixel_count_is_capped() {
    let (e, t) = fail("too_many_pixels.toml");
    assert!(matches!(e, SceneError::Invalid { line: 4, .. }), "{t}");
    has(&t, &["too_many_pixels.toml:4:", "MAX_PIXELS", "4294967296"]);
}

#[test]
fn far_light_and_camera_name_their_lines() {
    let (e, t) = fail("far_light.toml");
    assert!(matches!(e, SceneError::Invalid { line: 7, .. }), "{t}");
    has(&t, &["far_light.toml:7:", "1e300", "MAX_COORDINATE_M"]);
    let (e, t) = fail("far_camera.toml");
    assert!(matches!(e, SceneError::Invalid { line: 4, .. }), "{t}");
    has(&t, &["far_camera.toml:4:", "1e300", "MAX_COORDINATE_M"]);
}

#[test]
fn dev_zero_inputs_fail_fast_naming_file_and_cap() {
    if !Path::new("/dev/zero").exists() {
        return;
    }
    let start = Instant::now();
    for (scene, what) in [
        ("dev_zero_ies.toml", "IES file"),
        ("dev_zero_ldt.toml", "EULUMDAT file"),
        ("dev_zero_mtl.toml", "MTL file"),
        ("dev_zero_buffer.toml", "glTF buffer"),
    ] {
        let (e, t) = fail(scene);
        assert!(matches!(e, SceneError::TooLarge { .. }), "{scene}: {t}");
        has(&t, &["/dev/zero", what, "MiB"]);
    }
    let (e, t) = fail_at(Path::new("/dev/zero"));
    assert!(matches!(e, SceneError::TooLarge { .. }), "{t}");
    has(&t, &["/dev/zero", "scene file", "16 MiB"]);
    let d = tempfile::tempdir().unwrap();
    std::os::unix::fs::symlink("/dev/zero", d.path().join("zero.obj")).unwrap();
    let (e, t) = fail_at(&scene_in(d.path(), "zero.obj"));
    assert!(matches!(e, SceneError::TooLarge { .. }), "{t}");
    has(&t, &["zero.obj", "geometry file", "512 MiB"]);
    eprintln!("dev/zero cases: {:.2} s", start.elapsed().as_secs_f64());
}

#[test]
fn huge_regular_files_fail_before_reading() {
    let d = tempfile::tempdir().unwrap();
    let obj = d.path().join("big.obj");
    // Sparse: no disk space used; refused from the length alone.
    std::fs::File::create(&obj)
        .unwrap()
        .set_len(600 << 20)
        .unwrap();
    let (e, t) = fail_at(&scene_in(d.path(), "big.obj"));
    assert!(matches!(e, SceneError::TooLarge { .. }), "{t}");
    has(&t, &["big.obj", "512 MiB"]);
    let toml = d.path().join("big.toml");
    std::fs::File::create(&toml)
        .unwrap()
        .set_len(17 << 20)
        .unwrap();
    let (e, t) = fail_at(&toml);
    assert!(matches!(e, SceneError::TooLarge { .. }), "{t}");
}

#[test]
fn bad_percent_encoding_in_a_buffer_uri_is_an_error_not_a_panic() {
    let (e, t) = fail("bad_uri.toml");
    assert!(matches!(e, SceneError::Gltf { .. }), "{t}");
    has(&t, &["bad_uri.gltf", "buffer 0", "%ff.bin"]);
}

#[test]
fn duplicate_faces_are_removed_with_one_warning() {
    let loaded = Scene::load(bad("duplicate_faces.toml")).unwrap();
    assert_eq!(loaded.value.face_count(), 2);
    let w: Vec<_> = loaded
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::DuplicateFacesRemoved)
        .collect();
    assert_eq!(w.len(), 1);
    has(
        &w[0].to_string(),
        &["duplicate_faces.obj", "4 duplicate face(s)"],
    );
    let report = SceneReport::from_loaded(&loaded).to_string();
    has(&report, &["4 duplicate face(s) removed"]);
}

#[test]
fn twenty_thousand_copies_of_a_wall_load_as_one_face() {
    let d = tempfile::tempdir().unwrap();
    let mut obj = String::from("v 0 0 0\nv 4 0 0\nv 4 3 0\nv 0 3 0\n");
    for k in 0..20_000 {
        obj.push_str(if k % 2 == 0 {
            "f 1 2 3 4\n"
        } else {
            "f 3 2 1 4\n"
        });
    }
    std::fs::write(d.path().join("w.obj"), obj).unwrap();
    let start = Instant::now();
    let loaded = Scene::load(scene_in(d.path(), "w.obj")).unwrap();
    eprintln!("20,000 copies: {:.3} s", start.elapsed().as_secs_f64());
    assert_eq!(loaded.value.face_count(), 1);
    assert!(
        loaded
            .warnings
            .iter()
            .any(|w| w.message.starts_with("19999 duplicate")),
        "{:?}",
        loaded.warnings
    );
}

#[test]
fn a_face_with_too_many_vertices_is_refused() {
    let d = tempfile::tempdir().unwrap();
    let n = MAX_FACE_VERTICES + 1;
    let mut obj = String::new();
    for k in 0..n {
        let a = std::f64::consts::TAU * k as f64 / n as f64;
        obj.push_str(&format!("v {} {} 0\n", a.cos(), a.sin()));
    }
    obj.push('f');
    for k in 1..=n {
        obj.push_str(&format!(" {k}"));
    }
    obj.push('\n');
    std::fs::write(d.path().join("f.obj"), obj).unwrap();
    let (e, t) = fail_at(&scene_in(d.path(), "f.obj"));
    assert!(
        matches!(e, SceneError::ObjLine { line, .. } if line == n + 1),
        "{t}"
    );
    has(&t, &["MAX_FACE_VERTICES", "f.obj:"]);
}

#[test]
fn too_many_lights_are_refused_at_the_first_extra_table() {
    let d = tempfile::tempdir().unwrap();
    std::fs::copy(
        crate_dir().join("tests/fixtures/box_room.obj"),
        d.path().join("b.obj"),
    )
    .unwrap();
    let mut s = String::from("[scene]\ngeometry = \"b.obj\"\n");
    for _ in 0..=MAX_LIGHTS {
        s.push_str("[[light]]\nkind = \"point\"\nposition = [1, 2, 1]\n");
    }
    let p = d.path().join("many.toml");
    std::fs::write(&p, s).unwrap();
    let (e, t) = fail_at(&p);
    let line = 3 + 3 * MAX_LIGHTS;
    assert!(
        matches!(e, SceneError::Invalid { line: l, .. } if l == line),
        "{t}"
    );
    has(&t, &["MAX_LIGHTS", &format!("many.toml:{line}:")]);
}

#[test]
fn a_long_tabulated_curve_is_accepted_with_a_warning() {
    let d = tempfile::tempdir().unwrap();
    std::fs::copy(
        crate_dir().join("tests/fixtures/box_room.obj"),
        d.path().join("b.obj"),
    )
    .unwrap();
    let values: Vec<String> = (0..18_001)
        .map(|k| format!("{}", (k as f64 * 0.01).to_radians().cos().max(0.0)))
        .collect();
    let p = d.path().join("long.toml");
    std::fs::write(
        &p,
        format!(
            "[scene]\ngeometry = \"b.obj\"\n[[light]]\nkind = \"point\"\nposition = [1, 2, 1]\nintensity = 100.0\ndistribution = {{ step_deg = 0.01, relative = [{}] }}\n",
            values.join(", ")
        ),
    )
    .unwrap();
    let loaded = Scene::load(&p).unwrap();
    let w: Vec<_> = loaded
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::LongCurve)
        .collect();
    assert_eq!(w.len(), 1, "{:?}", loaded.warnings);
    has(
        &w[0].to_string(),
        &[
            "long.toml:7",
            "18001 values",
            &LONG_CURVE_VALUES.to_string(),
        ],
    );
}

#[test]
fn a_long_photometric_table_is_accepted_with_a_warning() {
    let d = tempfile::tempdir().unwrap();
    std::fs::copy(
        crate_dir().join("tests/fixtures/box_room.obj"),
        d.path().join("b.obj"),
    )
    .unwrap();
    let nv = 2001;
    // γ = 0, 0.05, …, 100° written exactly; 100 cd everywhere.
    let angles: Vec<String> = (0..nv)
        .map(|k| format!("{}.{:02}", k * 5 / 100, k * 5 % 100))
        .collect();
    let ies = format!(
        "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 {nv} 1 1 2 0 0 0\n1 1 100\n{}\n0\n{}\n",
        angles.join(" "),
        vec!["100"; nv].join(" ")
    );
    std::fs::write(d.path().join("long.ies"), ies).unwrap();
    let p = d.path().join("s.toml");
    std::fs::write(
        &p,
        "[scene]\ngeometry = \"b.obj\"\n[[light]]\nkind = \"point\"\nposition = [1, 2, 1]\ndistribution = { ies = \"long.ies\" }\n",
    )
    .unwrap();
    let loaded = Scene::load(&p).unwrap();
    let w: Vec<_> = loaded
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::LongCurve)
        .collect();
    assert_eq!(w.len(), 1, "{:?}", loaded.warnings);
    has(&w[0].to_string(), &["long.ies", "2001 γ angles"]);
}
