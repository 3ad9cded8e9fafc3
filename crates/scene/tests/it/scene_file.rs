//! The scene file: every light kind and distribution form round-trips to
//! the photometry values written; defaults; render settings.

use std::f64::consts::PI;

use scanlux_geom::DVec3;
use scanlux_photometry::{Light, PointSource};
use scanlux_scene::{Exposure, LightOrigin, RenderSettings, Scene, Shading};

use crate::generate::{design, fixtures_dir};

/// Round-off of the photometry kernels evaluated at table nodes (a few
/// f64 operations on values ≤ 1e3 cd).
const CD_TOLERANCE: f64 = 1e-9;

/// The assets print candela with 3 decimals (see photometry_files.rs).
const PRINTED_CD_TOLERANCE: f64 = 2e-3;

fn load(name: &str) -> Scene {
    Scene::load(fixtures_dir().join(name)).unwrap().value
}

fn point(l: &Light) -> &PointSource {
    match l {
        Light::Point(p) => p,
        other => panic!("expected a point light, got {other:?}"),
    }
}

/// Unit direction at θ degrees from straight down.
fn at(theta_deg: f64) -> DVec3 {
    let t = theta_deg.to_radians();
    DVec3::new(t.sin(), -t.cos(), 0.0)
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b}");
}

#[test]
fn every_distribution_form_round_trips() {
    let s = load("distributions.toml");
    let l: Vec<&PointSource> = s.lights.iter().map(|l| point(&l.light)).collect();
    assert_eq!(l.len(), 8);
    // nishita 800: I0 (1 + cos θ)/2.
    close(
        l[0].intensity_toward(at(0.0)),
        800.0,
        CD_TOLERANCE,
        "nishita 0°",
    );
    close(
        l[0].intensity_toward(at(90.0)),
        400.0,
        CD_TOLERANCE,
        "nishita 90°",
    );
    close(
        l[0].intensity_toward(at(120.0)),
        800.0 * 0.25,
        CD_TOLERANCE,
        "nishita 120°",
    );
    close(l[0].flux(), 2.0 * PI * 800.0, 1e-9, "nishita flux");
    // isotropic 100.
    close(
        l[1].intensity_toward(DVec3::new(0.3, 0.4, -0.5).normalize()),
        100.0,
        CD_TOLERANCE,
        "isotropic",
    );
    close(l[1].flux(), 400.0 * PI, 1e-9, "isotropic flux");
    // cosine power 2, I0 = 500.
    close(
        l[2].intensity_toward(at(60.0)),
        125.0,
        CD_TOLERANCE,
        "cos² 60°",
    );
    close(
        l[2].intensity_toward(at(100.0)),
        0.0,
        CD_TOLERANCE,
        "cos² 100°",
    );
    // step 10°, intensity 600 × relative.
    close(
        l[3].intensity_toward(at(10.0)),
        600.0 * 0.97,
        1e-6,
        "step 10°",
    );
    close(
        l[3].intensity_toward(at(15.0)),
        600.0 * (0.97 + 0.9) / 2.0,
        1e-6,
        "step 15°",
    );
    close(
        l[3].intensity_toward(at(95.0)),
        0.0,
        CD_TOLERANCE,
        "step beyond the table",
    );
    // explicit angles, 400 × relative.
    close(l[4].intensity_toward(at(15.0)), 360.0, 1e-6, "angles 15°");
    close(
        l[4].intensity_toward(at(27.5)),
        400.0 * 0.65,
        1e-6,
        "angles 27.5°",
    );
    // spot 20°/30°, I0 1000.
    close(l[5].intensity_toward(at(10.0)), 1000.0, 1e-9, "spot inside");
    close(l[5].intensity_toward(at(31.0)), 0.0, 1e-9, "spot outside");
    // IES downlight: I0 cos γ with I0 = 800/π.
    close(
        l[6].intensity_toward(at(60.0)),
        design::downlight(60.0),
        PRINTED_CD_TOLERANCE,
        "ies 60°",
    );
    // LDT batwing × 2.
    close(
        l[7].intensity_toward(at(45.0)),
        2.0 * design::batwing(45.0),
        2.0 * PRINTED_CD_TOLERANCE,
        "ldt 45°",
    );
    for (k, light) in s.lights.iter().enumerate() {
        assert_eq!(light.name, format!("light {}", k + 1));
        assert!(matches!(light.origin, LightOrigin::SceneFile { index, .. } if index == k));
        assert_eq!(light.color, [1.0; 3]);
        assert_eq!(l[k].axis(), DVec3::NEG_Y, "default axis is straight down");
    }
    let labels: Vec<&str> = s
        .lights
        .iter()
        .map(|l| l.distribution.as_deref().unwrap())
        .collect();
    assert_eq!(labels[0], "nishita");
    assert!(
        labels[6].starts_with("ies") && labels[7].starts_with("ldt"),
        "{labels:?}"
    );
}

#[test]
fn every_light_kind_round_trips() {
    let s = load("box_room.toml");
    let by = |n: &str| s.lights.iter().find(|l| l.name == n).unwrap();
    let pendant = point(&by("pendant").light);
    assert_eq!(pendant.position(), DVec3::new(2.5, 2.9, 2.0));
    close(
        pendant.intensity_toward(DVec3::NEG_Y),
        800.0,
        CD_TOLERANCE,
        "pendant",
    );
    let Light::Linear(tube) = &by("tube").light else {
        panic!()
    };
    assert_eq!(
        (tube.a(), tube.b()),
        (DVec3::new(1.0, 2.9, 1.0), DVec3::new(4.0, 2.9, 1.0))
    );
    assert_eq!(tube.intensity(), 120.0);
    close(tube.flux(), PI * PI * 120.0 * 3.0, 1e-9, "tube flux π² I L");
    let Light::Area(panel) = &by("panel").light else {
        panic!()
    };
    assert_eq!(panel.luminance(), 2000.0);
    assert_eq!(panel.vertices()[0], DVec3::new(2.0, 2.99, 4.0));
    close(panel.flux(), PI * 2000.0 * 1.0, 1e-9, "panel flux π L A");
    assert_eq!(by("panel").color, [1.0, 0.95, 0.9]);
    let Light::Directional(sun) = &by("sun").light else {
        panic!()
    };
    assert!((sun.direction() - DVec3::new(0.3, -1.0, 0.2).normalize()).length() < 1e-15);
    assert_eq!(sun.normal_illuminance(), 10000.0);
    assert_eq!(by("sun").light.flux(), None);
    // Lines of the tables, for messages.
    let LightOrigin::SceneFile { line, .. } = by("pendant").origin else {
        panic!()
    };
    assert_eq!(line, 20);
}

#[test]
fn camera_and_render_settings_round_trip() {
    let s = load("box_room.toml");
    let c = &s.camera;
    assert_eq!(
        (c.eye(), c.look_at(), c.up_given()),
        (
            DVec3::new(2.5, 1.5, 5.9),
            DVec3::new(2.5, 1.3, 0.0),
            DVec3::Y
        )
    );
    assert_eq!((c.fov_y_deg(), c.width(), c.height()), (60.0, 320, 240));
    assert_eq!(
        s.render,
        RenderSettings {
            shading: Shading::Gouraud,
            tolerance: 0.01,
            exposure: Exposure::Auto,
            ambient_lux: 0.0,
            // Not said: the renderer turns it on where the solve takes the scene.
            interreflection: None,
            indirect_tolerance: None,
            indirect_interpolation: None,
        }
    );
    let d = fixtures_dir();
    let text = "[scene]\ngeometry = \"box_room.obj\"\n[render]\nshading = \"exact\"\ntolerance = 0.05\nexposure = 120.5\nambient = 3.0\ninterreflection = true\nindirect_tolerance = 0.02\nindirect_interpolation = 0.01\n[[light]]\nkind = \"point\"\nposition = [1, 2, 3]\nintensity = 10\n";
    let s = Scene::from_toml_str(text, &d.join("x.toml")).unwrap().value;
    assert_eq!(
        s.render,
        RenderSettings {
            shading: Shading::Exact,
            tolerance: 0.05,
            exposure: Exposure::Luminance(120.5),
            ambient_lux: 3.0,
            interreflection: Some(true),
            indirect_tolerance: Some(0.02),
            indirect_interpolation: Some(0.01),
        }
    );
    let off = text.replace("interreflection = true", "interreflection = false");
    let s = Scene::from_toml_str(&off, &d.join("x.toml")).unwrap().value;
    assert_eq!(s.render.interreflection, Some(false));
}

#[test]
fn missing_sections_take_documented_defaults() {
    let d = fixtures_dir();
    let text = "[scene]\ngeometry = \"box_room.obj\"\n[[light]]\nkind = \"point\"\nposition = [1, 2, 3]\nintensity = 10\n";
    let s = Scene::from_toml_str(text, &d.join("x.toml")).unwrap().value;
    assert_eq!(s.render, RenderSettings::default());
    assert_eq!(s.scale, 1.0);
    let c = &s.camera;
    assert_eq!(
        (c.fov_y_deg(), c.width(), c.height(), c.up_given()),
        (50.0, 640, 480, DVec3::Y)
    );
    assert_eq!(
        c.look_at(),
        DVec3::new(2.5, 1.5, 3.0),
        "looks at the bounds' centre"
    );
    // The default view frames the room: every corner projects inside the image.
    let (near, far) = c.clip_range(s.drawn_bounds());
    let m = c.clip_from_world(near, far);
    for k in 0..8 {
        let p = DVec3::new(
            if k & 1 == 0 { 0.0 } else { 5.0 },
            if k & 2 == 0 { 0.0 } else { 3.0 },
            if k & 4 == 0 { 0.0 } else { 6.0 },
        );
        let q = m * p.extend(1.0);
        assert!(
            q.w > 0.0
                && (q.x / q.w).abs() <= 1.0
                && (q.y / q.w).abs() <= 1.0
                && (q.z / q.w).abs() <= 1.0,
            "corner {p}"
        );
    }
    // Nishita is the default distribution; a light without name is "light 1".
    assert_eq!(s.lights[0].distribution.as_deref(), Some("nishita"));
    assert_eq!(s.lights[0].name, "light 1");
}

#[test]
fn gltf_and_toml_lights_add_up() {
    let s = load("table_room_gltf.toml");
    let names: Vec<&str> = s.lights.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["wall-washer", "lamp", "spot"]);
    assert!(matches!(
        s.lights[1].origin,
        LightOrigin::Gltf { node: 3, .. }
    ));
    let obj = load("table_room_obj.toml");
    assert_eq!(obj.lights.len(), 1);
}

#[test]
fn bad_values_of_right_type_point_at_their_key() {
    let d = fixtures_dir();
    let cases = [
        ("color = [1.0, -0.5, 1.0]\nintensity = 10.0", 6, "negative"),
        ("intensity = -10.0", 3, "intensity"),
        (
            "intensity = 10.0\ndistribution = \"lambert\"",
            7,
            "\"lambert\"",
        ),
        (
            "intensity = 10.0\ndistribution = { step_deg = 10.0 }",
            7,
            "mixes or lacks",
        ),
        ("intensity = 10.0\nup = [1, 0, 0]", 7, "`up`"),
    ];
    for (extra, line, part) in cases {
        let text = format!(
            "[scene]\ngeometry = \"box_room.obj\"\n[[light]]\nkind = \"point\"\nposition = [1, 2, 3]\n{extra}\n"
        );
        let e = Scene::from_toml_str(&text, &d.join("x.toml")).unwrap_err();
        let msg = e.to_string();
        assert!(
            matches!(e, scanlux_scene::SceneError::Invalid { line: l, .. } if l == line),
            "{extra}: {msg}"
        );
        assert!(msg.contains(part), "{extra}: {msg}");
    }
}
