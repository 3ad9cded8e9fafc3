//! Emissive glTF materials as area sources (`[scene] emissive_luminance`):
//! the sources' luminance, tint, orientation and polygons, checked against
//! the closed form of a rectangle's illuminance, and the warnings and errors
//! around the key.

use scanlux_geom::DVec3;
use scanlux_photometry::Light;
use scanlux_scene::{LightOrigin, WarningKind};

use super::gltf_ext::{Builder, load};

const FLOAT: u32 = 5126;

/// Appends a non-indexed TRIANGLES mesh of `tris` (f32 positions) with
/// material `material` under its own node.
fn mesh(b: &mut Builder, name: &str, tris: &[[[f32; 3]; 3]], material: usize) {
    let pts: Vec<[f32; 3]> = tris.iter().flatten().copied().collect();
    let bytes: Vec<u8> = pts.iter().flatten().flat_map(|c| c.to_le_bytes()).collect();
    let v = b.view(&bytes, None);
    let lo = (0..3).map(|k| pts.iter().map(|p| p[k]).fold(f32::INFINITY, f32::min));
    let hi = (0..3).map(|k| pts.iter().map(|p| p[k]).fold(f32::NEG_INFINITY, f32::max));
    let list =
        |it: &mut dyn Iterator<Item = f32>| it.map(|x| x.to_string()).collect::<Vec<_>>().join(",");
    let acc = b.accessor(format!(
        r#"{{"bufferView":{v},"componentType":{FLOAT},"count":{},"type":"VEC3","min":[{}],"max":[{}]}}"#,
        pts.len(),
        list(&mut lo.into_iter()),
        list(&mut hi.into_iter())
    ));
    b.meshes.push(format!(
        r#"{{"name":"{name}","primitives":[{{"attributes":{{"POSITION":{acc}}},"material":{material},"mode":4}}]}}"#
    ));
    b.nodes
        .push(format!(r#"{{"mesh":{}}}"#, b.meshes.len() - 1));
}

/// A 4 × 4 m floor (material 0, grey) and a 1 × 2 m panel 3 m above its
/// corner facing down (material 1: emissiveFactor [1, 0.5, 0] × strength 4).
fn floor_and_panel() -> Builder {
    let mut b = Builder::default();
    let (a, c, d, e) = (
        [0.0, 0.0, 0.0],
        [4.0, 0.0, 0.0],
        [4.0, 0.0, 4.0],
        [0.0, 0.0, 4.0],
    );
    // Counter-clockwise seen from above: normal +y.
    mesh(&mut b, "floor", &[[a, e, d], [a, d, c]], 0);
    // Counter-clockwise seen from below: normal −y.
    let p = |x: f32, z: f32| [x, 3.0, z];
    mesh(
        &mut b,
        "panel",
        &[
            [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 2.0)],
            [p(0.0, 0.0), p(1.0, 2.0), p(0.0, 2.0)],
        ],
        1,
    );
    b.required.push("KHR_materials_emissive_strength");
    b.top.push(
        r#""materials":[{"name":"grey","pbrMetallicRoughness":{"baseColorFactor":[0.5,0.5,0.5,1],"metallicFactor":0}},{"name":"sign","emissiveFactor":[1,0.5,0],"extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":4}},"pbrMetallicRoughness":{"metallicFactor":0}}]"#
            .to_owned(),
    );
    b
}

/// Illuminance (lux) at a point at height `h` below a corner of an a × b
/// rectangle of luminance `l` facing it, on a plane parallel to the
/// rectangle: the closed form of the differential-to-rectangle form factor.
fn below_corner(l: f64, a: f64, b: f64, h: f64) -> f64 {
    let (x, y) = (a / h, b / h);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    0.5 * l * (x / sx * (y / sx).atan() + y / sy * (x / sy).atan())
}

#[test]
fn emissive_faces_become_area_sources_of_the_stated_luminance() {
    let d = tempfile::tempdir().unwrap();
    let f = floor_and_panel().write(d.path(), "panel");
    let loaded = load(d.path(), &f, "emissive_luminance = 250.0").unwrap();
    let kinds: Vec<WarningKind> = loaded.warnings.iter().map(|w| w.kind).collect();
    assert!(!kinds.contains(&WarningKind::EmissiveMaterial), "{kinds:?}");
    let s = loaded.value;
    // The panel's two triangles left the geometry; the floor's stay.
    assert_eq!(s.faces().count(), 2);
    assert!(s.faces().all(|f| f.material.name == "grey"));
    // The scene file's point light, then the panel: its two coplanar
    // triangles share an edge and make one convex source.
    assert_eq!(s.lights.len(), 2);
    // Y([4, 2, 0]) = 0.2126·4 + 0.7152·2 = 2.2808; × 250 cd/m².
    let luminance = 250.0 * 2.2808;
    let mut total = 0.0;
    for l in &s.lights[1..] {
        let Light::Area(a) = &l.light else {
            panic!("{:?} is not an area source", l.light)
        };
        assert!((a.luminance() - luminance).abs() < 1e-9 * luminance);
        // The tint carries the colour at luminance 1.
        let y: f64 = 0.2126 * l.color[0] + 0.7152 * l.color[1] + 0.0722 * l.color[2];
        assert!(
            (y - 1.0).abs() < 1e-12 && l.color[2] == 0.0,
            "{:?}",
            l.color
        );
        assert!(
            matches!(&l.origin, LightOrigin::Emissive { mesh, face: 0, merged: 1, .. } if mesh.contains("panel")),
            "{:?}",
            l.origin
        );
        let Light::Area(a) = &l.light else {
            unreachable!()
        };
        assert_eq!(a.vertices().len(), 4, "{:?}", a.vertices());
        total += l.light.illuminance(DVec3::ZERO, DVec3::Y);
        // The back of the panel (above it) gets nothing.
        assert_eq!(
            l.light.illuminance(DVec3::new(0.5, 4.0, 1.0), DVec3::NEG_Y),
            0.0
        );
    }
    let expected = below_corner(luminance, 1.0, 2.0, 3.0);
    assert!(
        (total - expected).abs() < 1e-9 * expected,
        "{total} lx from the merged triangles against {expected} lx for the rectangle"
    );
}

#[test]
fn without_the_key_emissive_faces_stay_geometry_with_a_warning() {
    let d = tempfile::tempdir().unwrap();
    let f = floor_and_panel().write(d.path(), "panel");
    let loaded = load(d.path(), &f, "").unwrap();
    let w = loaded
        .warnings
        .iter()
        .find(|w| w.kind == WarningKind::EmissiveMaterial)
        .expect("an emissive warning");
    assert!(w.to_string().contains("emissive_luminance"), "{w}");
    assert_eq!(loaded.value.faces().count(), 4);
    assert_eq!(loaded.value.lights.len(), 1);
}

#[test]
fn the_key_must_be_positive_and_is_warned_about_when_nothing_emits() {
    let d = tempfile::tempdir().unwrap();
    let f = floor_and_panel().write(d.path(), "panel");
    for bad in ["0.0", "-5.0", "inf", "nan"] {
        let e = load(d.path(), &f, &format!("emissive_luminance = {bad}"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("emissive_luminance") && e.contains("positive finite"),
            "{bad}: {e}"
        );
    }
    let mut plain = Builder::default();
    let (a, c, e) = ([0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 0.0, 4.0]);
    mesh(&mut plain, "floor", &[[a, e, c]], 0);
    plain
        .top
        .push(r#""materials":[{"name":"grey"}]"#.to_owned());
    let f = plain.write(d.path(), "plain");
    let loaded = load(d.path(), &f, "emissive_luminance = 100.0").unwrap();
    assert!(
        loaded
            .warnings
            .iter()
            .any(|w| w.kind == WarningKind::UnusedEmissiveLuminance),
        "{:?}",
        loaded.warnings
    );
}

#[test]
fn the_shipped_emissive_room_is_lit_by_its_panel_as_the_closed_form_says() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/emissive/scene.toml"
    );
    let loaded = scanlux_scene::Scene::load(path).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    // `info` says what the source is made of.
    let text = scanlux_scene::SceneReport::from_loaded(&loaded).to_string();
    assert!(
        text.contains("[emissive face 0 (+1 coplanar face merged) of mesh \"panel/panel#0\"]"),
        "{text}"
    );
    let s = loaded.value;
    assert_eq!(s.lights.len(), 1, "the panel's two triangles, merged");
    // The panel as the file stores it (f32), 2.8 m above the floor point
    // below its centre: four rectangles meeting at the point.
    let f = |x: f32| f64::from(x);
    let (x0, x1, z0, z1, h) = (f(1.7), f(2.3), f(1.9), f(3.1), f(2.8));
    let (px, pz) = (2.0, 2.5);
    // emissiveFactor [1, 0.95, 0.85] as f32, × strength 2.
    let e = [f(1.0) * 2.0, f(0.95) * 2.0, f(0.85) * 2.0];
    let luminance = 1500.0 * (0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2]);
    let expected: f64 = [
        (px - x0, pz - z0),
        (x1 - px, pz - z0),
        (px - x0, z1 - pz),
        (x1 - px, z1 - pz),
    ]
    .iter()
    .map(|&(a, b)| below_corner(luminance, a, b, h))
    .sum();
    let p = DVec3::new(px, 0.0, pz);
    let total: f64 = s
        .lights
        .iter()
        .map(|l| l.light.illuminance(p, DVec3::Y))
        .sum();
    assert!(
        (total - expected).abs() < 1e-9 * expected,
        "{total} lx against the closed form {expected} lx"
    );
}

/// The floor and panel of [`floor_and_panel`] as OBJ + MTL, the panel's
/// material with `Ke 4 2 0` (as written: OBJ has no emission strength).
fn obj_floor_and_panel(dir: &std::path::Path) -> String {
    std::fs::write(
        dir.join("p.mtl"),
        "newmtl grey\nKd 0.5 0.5 0.5\nKe 0 0 0\nnewmtl sign\nKd 0.8 0.8 0.8\nKe 4 2 0\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("p.obj"),
        "mtllib p.mtl\n\
         v 0 0 0\nv 4 0 0\nv 4 0 4\nv 0 0 4\n\
         v 0 3 0\nv 1 3 0\nv 1 3 2\nv 0 3 2\n\
         o floor\nusemtl grey\nf 1 4 3 2\n\
         o panel\nusemtl sign\nf 5 6 7 8\n",
    )
    .unwrap();
    "p.obj".to_owned()
}

#[test]
fn obj_ke_makes_sources_too() {
    let d = tempfile::tempdir().unwrap();
    let f = obj_floor_and_panel(d.path());
    let loaded = load(d.path(), &f, "emissive_luminance = 250.0").unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    let s = loaded.value;
    assert_eq!(s.faces().count(), 1, "the floor; the panel is a source");
    assert_eq!(s.lights.len(), 2, "the point light and the panel quad");
    let luminance = 250.0 * 2.2808;
    let total = s.lights[1].light.illuminance(DVec3::ZERO, DVec3::Y);
    let expected = below_corner(luminance, 1.0, 2.0, 3.0);
    assert!(
        (total - expected).abs() < 1e-9 * expected,
        "{total} {expected}"
    );
    // Without the key: a warning that names it; the panel stays a face.
    let loaded = load(d.path(), &f, "").unwrap();
    let w: Vec<String> = loaded
        .warnings
        .iter()
        .filter(|w| w.kind == WarningKind::EmissiveMaterial)
        .map(|w| w.to_string())
        .collect();
    assert!(
        w.len() == 1 && w[0].contains("\"sign\"") && w[0].contains("emissive_luminance"),
        "{w:?}"
    );
    assert_eq!(loaded.value.faces().count(), 2);
}

#[test]
fn a_finely_triangulated_panel_merges_into_few_exact_sources() {
    // A 1 × 2 m panel 3 m up, triangulated as a 100 × 100 grid (20 000
    // triangles: more than the 10 000 sources a scene may hold, refused
    // before merging), wound to face down, with a notch left out of one
    // corner cell so that the union is not convex everywhere.
    let n = 100;
    let mut obj = String::from("mtllib p.mtl\n");
    for j in 0..=n {
        for i in 0..=n {
            obj += &format!(
                "v {} 3 {}\n",
                i as f64 / n as f64,
                2.0 * j as f64 / n as f64
            );
        }
    }
    obj += "v -1 0 -1\nv 5 0 -1\nv 5 0 5\nv -1 0 5\no panel\nusemtl sign\n";
    let at = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            obj += &format!("f {a} {b} {c}\n");
            if (i, j) != (n - 1, n - 1) {
                obj += &format!("f {a} {c} {d}\n");
            }
        }
    }
    let m = (n + 1) * (n + 1);
    obj += &format!(
        "o floor\nusemtl grey\nf {} {} {} {}\n",
        m + 1,
        m + 4,
        m + 3,
        m + 2
    );
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("p.mtl"),
        "newmtl grey\nKd 0.5 0.5 0.5\nnewmtl sign\nKd 0.8 0.8 0.8\nKe 4 2 0\n",
    )
    .unwrap();
    std::fs::write(d.path().join("p.obj"), obj).unwrap();
    let loaded = load(d.path(), "p.obj", "emissive_luminance = 250.0").unwrap();
    let s = loaded.value;
    assert_eq!(s.faces().count(), 1, "only the floor stays geometry");
    let panel = &s.lights[1..];
    // Face by face, a cell's two triangles make a square and the squares
    // of a row a strip (a single face on a strip's long side would make it
    // concave); strips then join along their shared sides. The notched
    // cell's lone triangle makes a reflex corner with its row, and that
    // row one with the rectangle below: three convex sources.
    assert_eq!(panel.len(), 3, "sources");
    let merged: usize = panel
        .iter()
        .map(|l| match &l.origin {
            LightOrigin::Emissive { merged, .. } => merged + 1,
            o => panic!("{o:?}"),
        })
        .sum();
    assert_eq!(merged, 2 * n * n - 1, "every triangle in one source");
    // Exact: the rectangle's closed form at a point below its corner at the
    // origin, less the missing half cell (far away: its share, by the same
    // closed form's difference, is tiny but counted).
    let luminance = 250.0 * 2.2808;
    let total: f64 = panel
        .iter()
        .map(|l| l.light.illuminance(DVec3::ZERO, DVec3::Y))
        .sum();
    let full = below_corner(luminance, 1.0, 2.0, 3.0);
    // The missing triangle (x from 0.99 to 1, z from 1.98 to 2, above the
    // diagonal): half the corner cell's closed form, to first order; the
    // cell's own share bounds the error of that halving.
    let cell =
        full - below_corner(luminance, 0.99, 2.0, 3.0) - below_corner(luminance, 1.0, 1.98, 3.0)
            + below_corner(luminance, 0.99, 1.98, 3.0);
    assert!(
        (total - (full - 0.5 * cell)).abs() <= 0.5 * cell * 0.1,
        "{total} lx against {} lx (cell {cell} lx)",
        full - 0.5 * cell
    );
}
