//! `SceneReport`: what `scanlux info` prints, as text and JSON.

use scanlux_scene::{Scene, SceneReport};

use crate::generate::{design, fixtures_dir};

#[test]
fn report_lists_geometry_materials_lights_camera() {
    let loaded = Scene::load(fixtures_dir().join("photometry.toml")).unwrap();
    let r = SceneReport::from_loaded(&loaded);
    assert_eq!(
        (r.geometry.meshes, r.geometry.faces, r.geometry.vertices),
        (3, 6, 24)
    );
    assert_eq!(r.geometry.bounds_min, Some([0.0; 3]));
    assert_eq!(r.geometry.bounds_max, Some([5.0, 3.0, 6.0]));
    assert_eq!(r.materials.len(), 3);
    assert_eq!(r.materials.iter().map(|m| m.faces).sum::<usize>(), 6);
    let j = serde_json::to_value(&r).unwrap();
    let l0 = &j["lights"][0];
    assert_eq!(l0["kind"], "point");
    assert_eq!(l0["position"], serde_json::json!([1.0, 2.9, 1.5]));
    assert_eq!(
        l0["photometric"]["header_lumens"],
        design::DOWNLIGHT_LAMP_LM
    );
    let table = l0["photometric"]["table_flux_lm"].as_f64().unwrap();
    assert!((table - design::DOWNLIGHT_FLUX_LM).abs() < 0.005 * design::DOWNLIGHT_FLUX_LM);
    assert_eq!(
        j["lights"][4]["photometric"]["header_lumens"],
        serde_json::Value::Null,
        "absolute photometry"
    );
    assert_eq!(j["camera"]["width"], 640);
    assert_eq!(j["render"]["shading"], "gouraud");
    let text = r.to_string();
    for part in [
        "6 faces",
        "24 vertices",
        "bounds (0.000, 0.000, 0.000) .. (5.000, 3.000, 6.000) m",
        "header 1000.0 lm lamps",
        "table flux 799.",
        "absolute photometry",
        "warnings  none",
        "camera    eye",
    ] {
        assert!(text.contains(part), "report lacks {part:?}:\n{text}");
    }
}

#[test]
fn report_shows_every_warning() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("a.obj"),
        "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 2 4\n",
    )
    .unwrap();
    let toml = "[scene]\ngeometry = \"a.obj\"\n[[light]]\nkind = \"area\"\nvertices = [[0, 2, 0], [0, 2, 1], [1, 2, 1]]\nluminance = 10\n";
    let loaded = Scene::from_toml_str(toml, &d.path().join("s.toml")).unwrap();
    let r = SceneReport::from_loaded(&loaded);
    assert!(r.warnings.len() >= 2, "{:?}", r.warnings);
    let text = r.to_string();
    assert_eq!(
        text.matches("warning: ").count(),
        r.warnings.len(),
        "{text}"
    );
    assert!(
        text.contains("gone.mtl") && text.contains("zero area"),
        "{text}"
    );
    let j = serde_json::to_value(&r).unwrap();
    assert_eq!(j["warnings"].as_array().unwrap().len(), r.warnings.len());
    assert!(
        j["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w["kind"] == "missing_material_library")
    );
}

#[test]
fn report_says_what_the_file_says_of_interreflection() {
    let d = fixtures_dir();
    let base = "[scene]\ngeometry = \"box_room.obj\"\n[[light]]\nkind = \"point\"\nposition = [1, 2, 3]\nintensity = 10\n";
    for (render, line, json) in [
        (
            "",
            "          interreflection not said: on where the solve takes the scene",
            serde_json::Value::Null,
        ),
        (
            "[render]\ninterreflection = true\nindirect_tolerance = 0.4\n",
            "          interreflection on, indirect_tolerance 0.4\n",
            serde_json::Value::Bool(true),
        ),
        (
            "[render]\ninterreflection = false\n",
            "          interreflection off\n",
            serde_json::Value::Bool(false),
        ),
    ] {
        let text = format!("{base}{render}");
        let loaded = Scene::from_toml_str(&text, &d.join("x.toml")).unwrap();
        let r = SceneReport::from_loaded(&loaded);
        let shown = r.to_string();
        assert!(shown.contains(line), "{render:?}: lacks {line:?}:\n{shown}");
        let j = serde_json::to_value(&r).unwrap();
        assert_eq!(j["render"]["interreflection"], json, "{render:?}");
    }
}
