//! OBJ and glTF fixtures: counts, materials, transforms, lights, and the same
//! room through both loaders.

use std::f64::consts::PI;
use std::path::Path;

use scanlux_geom::DVec3;
use scanlux_photometry::Light;
use scanlux_scene::{Loaded, Scene, SceneReport, WarningKind};

use crate::generate::{
    self, GLTF_POINT, GLTF_SPOT, MATERIALS, fixtures_dir, table_world_from_local,
};

/// glTF stores positions as f32: coordinates up to 6 m carry up to
/// 6 · 2⁻²⁴ ≈ 4e-7 m of rounding, and the node transforms (f32 quaternion,
/// scale 2) add a few ulps more. 1e-5 m is well above that and far below
/// any geometric feature of the fixtures (5 cm table legs).
const F32_TOLERANCE_M: f64 = 1e-5;

/// Per-material area (m²) of the same room from OBJ (f64) and glTF (f32):
/// each face's area moves by about its perimeter × [`F32_TOLERANCE_M`];
/// the walls total ≈ 60 m of edges, so 1e-4 m² bounds it with room to spare.
const F32_AREA_TOLERANCE_M2: f64 = 1e-4;

/// Intensities (cd) the glTF gives as exact f32 values, compared after the
/// f64 kernels: only rounding of a few operations.
const CD_ROUNDING: f64 = 1e-9;

/// Spot intensities (cd) off the axis: the spot's axis comes from f32 node
/// rotations (≈ 1e-7 rad of error), and the smooth falloff's slope at 25° is
/// ≈ 3000 cd/rad for this 500 cd spot: ≈ 3e-4 cd, bounded by 1e-3 cd.
const SPOT_FALLOFF_CD: f64 = 1e-3;

/// Spot flux, relative: the cone angles are stored as f32 radians (relative
/// rounding 6e-8), which the closed-form flux passes on scaled by at most
/// a few.
const SPOT_FLUX_REL: f64 = 1e-6;

/// f32 reflectances (glTF baseColorFactor) carry ≤ 6e-8 rounding.
const F32_RHO_TOLERANCE: f64 = 1e-6;

/// Loads geometry through a minimal scene file placed beside it.
pub fn load_geometry(dir: &Path, geometry: &str) -> Loaded<Scene> {
    let toml = format!(
        "[scene]\ngeometry = \"{geometry}\"\n[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nilluminance = 1.0\n"
    );
    Scene::from_toml_str(&toml, &dir.join("probe.toml"))
        .unwrap_or_else(|e| panic!("{geometry}: {e}"))
}

fn load(name: &str) -> Loaded<Scene> {
    Scene::load(fixtures_dir().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn every_fixture_scene_loads_and_reports_without_warnings() {
    for name in [
        "box_room.toml",
        "table_room_obj.toml",
        "table_room_gltf.toml",
        "table_room_glb.toml",
        "photometry.toml",
        "distributions.toml",
    ] {
        let loaded = load(name);
        assert!(loaded.warnings.is_empty(), "{name}: {:?}", loaded.warnings);
        let report = SceneReport::from_loaded(&loaded);
        let text = report.to_string();
        assert!(text.contains("lights") && text.contains("camera"), "{text}");
        let json: serde_json::Value = serde_json::to_value(&report).unwrap();
        assert_eq!(
            json["lights"].as_array().unwrap().len(),
            loaded.value.lights.len()
        );
        assert_eq!(
            json["geometry"]["faces"].as_u64().unwrap() as usize,
            loaded.value.face_count()
        );
    }
}

#[test]
fn box_room_obj_has_six_inward_quads_with_mtl_reflectance() {
    let s = load_geometry(&fixtures_dir(), "box_room.obj");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let scene = s.value;
    assert_eq!(scene.face_count(), 6);
    let b = scene.bounds();
    assert_eq!((b.min, b.max), (DVec3::ZERO, DVec3::new(5.0, 3.0, 6.0)));
    let centre = DVec3::new(2.5, 1.5, 3.0);
    let mut area = 0.0;
    for f in scene.faces() {
        let v = f.vertex_vec();
        assert_eq!(v.len(), 4, "quads stay quads");
        let c = v.iter().copied().sum::<DVec3>() / 4.0;
        assert!(
            f.normal().dot(centre - c) > 0.0,
            "face {} faces outward",
            f.id
        );
        area += scanlux_geom::area(&v);
        let expected = MATERIALS.iter().find(|m| m.0 == f.material.name).unwrap().1;
        assert_eq!(f.rho(), expected);
    }
    assert!((area - 126.0).abs() < 1e-12, "{area}");
    let ids: Vec<u32> = scene.faces().map(|f| f.id).collect();
    assert_eq!(ids, (0..6).collect::<Vec<u32>>());
    assert_eq!(scene.face_polygons().len(), 6);
}

/// Finds, for each face of `a`, the face of `b` with the same vertices
/// (within the tolerance, same order up to rotation) and material.
fn assert_same_faces(a: &Scene, b: &Scene) {
    assert_eq!(a.face_count(), b.face_count());
    let fb: Vec<_> = b.faces().collect();
    let mut used = vec![false; fb.len()];
    for f in a.faces() {
        let va = f.vertex_vec();
        let hit = fb.iter().position(|g| {
            let vb = g.vertex_vec();
            vb.len() == va.len()
                && (0..vb.len()).any(|r| {
                    (0..va.len()).all(|k| va[k].distance(vb[(k + r) % vb.len()]) < F32_TOLERANCE_M)
                })
        });
        let k = hit.unwrap_or_else(|| panic!("face {} {:?} has no twin", f.id, va));
        assert!(!used[k], "face matched twice");
        used[k] = true;
        assert_eq!(f.material.name, fb[k].material.name);
        for c in 0..3 {
            assert!((f.rho()[c] - fb[k].rho()[c]).abs() < F32_RHO_TOLERANCE);
        }
    }
}

#[test]
fn same_room_as_obj_and_gltf_gives_the_same_model() {
    let dir = fixtures_dir();
    let obj = load_geometry(&dir, "table_room_tri.obj").value;
    let gltf = load_geometry(&dir, "table_room.gltf").value;
    let glb = load_geometry(&dir, "table_room.glb").value;
    assert_same_faces(&obj, &gltf);
    assert_eq!(
        gltf.meshes, glb.meshes,
        "GLB and .gltf+.bin hold the same data"
    );
    // The quad OBJ: same bounds and the same area per material.
    let quads = load_geometry(&dir, "table_room.obj").value;
    assert_eq!(quads.face_count(), 36);
    let per_material = |s: &Scene| {
        let mut m: Vec<(String, f64)> = Vec::new();
        for f in s.faces() {
            let a = scanlux_geom::area(&f.vertex_vec());
            match m.iter_mut().find(|e| e.0 == f.material.name) {
                Some(e) => e.1 += a,
                None => m.push((f.material.name.clone(), a)),
            }
        }
        m.sort_by(|x, y| x.0.cmp(&y.0));
        m
    };
    for ((na, aa), (nb, ab)) in per_material(&quads).iter().zip(per_material(&gltf).iter()) {
        assert_eq!(na, nb);
        assert!(
            (aa - ab).abs() < F32_AREA_TOLERANCE_M2,
            "{na}: {aa} vs {ab}"
        );
    }
    assert!((quads.bounds().min - gltf.bounds().min).length() < F32_TOLERANCE_M);
    assert!((quads.bounds().max - gltf.bounds().max).length() < F32_TOLERANCE_M);
}

#[test]
fn gltf_node_hierarchy_places_the_table() {
    // The table's local frame is rotated 90° about y and scaled 2 under a
    // translated root: its top's world corners are the generator's.
    let gltf = load_geometry(&fixtures_dir(), "table_room.gltf").value;
    let table: Vec<DVec3> = gltf
        .faces()
        .filter(|f| f.material.name == "wood")
        .flat_map(|f| f.vertex_vec())
        .collect();
    let lo = table.iter().fold(DVec3::INFINITY, |a, &p| a.min(p));
    let hi = table.iter().fold(DVec3::NEG_INFINITY, |a, &p| a.max(p));
    assert!(
        (lo - DVec3::new(1.9, 0.0, 2.6)).length() < F32_TOLERANCE_M,
        "{lo}"
    );
    assert!(
        (hi - DVec3::new(3.1, 0.76, 3.4)).length() < F32_TOLERANCE_M,
        "{hi}"
    );
    // The transform helper of the generator agrees with the rotation sense.
    assert!((table_world_from_local(DVec3::X) - DVec3::new(2.5, 0.0, 1.0)).length() < 1e-12);
}

#[test]
fn gltf_point_and_spot_lights_follow_their_nodes() {
    let scene = load("table_room_gltf.toml").value;
    let lamp = scene.lights.iter().find(|l| l.name == "lamp").unwrap();
    let spot = scene.lights.iter().find(|l| l.name == "spot").unwrap();
    let (pp, pi, pc) = GLTF_POINT;
    let (sp, si, inner, outer) = GLTF_SPOT;
    assert_eq!(lamp.color, pc.map(|c| f64::from(c as f32)));
    let Light::Point(p) = &lamp.light else {
        panic!()
    };
    assert!((p.position() - DVec3::from_array(pp)).length() < F32_TOLERANCE_M);
    for d in [
        DVec3::X,
        DVec3::NEG_Y,
        DVec3::new(1.0, 2.0, 3.0).normalize(),
    ] {
        assert!((p.intensity_toward(d) - pi).abs() < CD_ROUNDING);
    }
    assert!((p.flux() - 4.0 * PI * pi).abs() < CD_ROUNDING);
    let Light::Point(s) = &spot.light else {
        panic!()
    };
    assert!((s.position() - DVec3::from_array(sp)).length() < F32_TOLERANCE_M);
    // The rig node turns −Z to straight down.
    assert!(
        (s.axis() - DVec3::NEG_Y).length() < F32_TOLERANCE_M,
        "{}",
        s.axis()
    );
    assert!((s.intensity_toward(DVec3::NEG_Y) - si).abs() < CD_ROUNDING);
    let tilt = |deg: f64| {
        let t = deg.to_radians();
        DVec3::new(t.sin(), -t.cos(), 0.0)
    };
    assert!((s.intensity_toward(tilt(inner - 1.0)) - si).abs() < CD_ROUNDING);
    assert_eq!(s.intensity_toward(tilt(outer + 1.0)), 0.0);
    let (ci, co) = (inner.to_radians().cos(), outer.to_radians().cos());
    let t = (tilt(25.0).dot(DVec3::NEG_Y) - co) / (ci - co);
    assert!(
        (s.intensity_toward(tilt(25.0)) - si * t * t).abs() < SPOT_FALLOFF_CD,
        "glTF smooth falloff"
    );
    let flux = 2.0 * PI * si * ((1.0 - ci) + (ci - co) / 3.0);
    assert!((s.flux() - flux).abs() < SPOT_FLUX_REL * flux);
}

#[test]
fn scale_converts_model_units_to_metres() {
    let dir = fixtures_dir();
    let toml = "[scene]\ngeometry = \"box_room.obj\"\nscale = 0.01\n[[light]]\nkind = \"directional\"\ndirection = [0, -1, 0]\nilluminance = 1.0\n";
    let s = Scene::from_toml_str(toml, &dir.join("probe.toml"))
        .unwrap()
        .value;
    assert!((s.bounds().max - DVec3::new(0.05, 0.03, 0.06)).length() < 1e-15);
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

#[test]
fn obj_faces_are_kept_split_or_dropped_and_counted() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "m.mtl", "newmtl grey\nKd 0.5 0.5 0.5\n");
    write(
        d.path(),
        "f.obj",
        "mtllib m.mtl\nusemtl grey\n\
         v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0.5\nv 2 2 0\nv 1 2 0\nv 3 0 0\n\
         f 1 2 3 4\n\
         f 1 5 6 4\n\
         f 1 5 6 3 8 4\n\
         f 1 2 5\n\
         f 1 2 2 3\n",
    );
    let s = load_geometry(d.path(), "f.obj");
    let kinds: Vec<WarningKind> = s.warnings.iter().map(|w| w.kind).collect();
    assert!(
        kinds.contains(&WarningKind::NonPlanarFacesSplit),
        "{kinds:?}"
    );
    assert!(
        kinds.contains(&WarningKind::DegenerateFacesDropped),
        "{kinds:?}"
    );
    assert!(
        kinds.contains(&WarningKind::RepeatedVerticesRemoved),
        "{kinds:?}"
    );
    let sizes: Vec<usize> = s.value.faces().map(|f| f.vertex_vec().len()).collect();
    // twisted quad → 2 triangles; non-planar hexagon → 4, one of which
    // repeats a triangle of the twisted quad and is removed as a duplicate;
    // line dropped; repeated vertex removed → triangle (0,0), (1,0), (1,1),
    // which lies inside the first quad on its plane with its material, so
    // it is removed as covered. Two of the hexagon's triangles lie on the
    // quad's plane z = 0 and cover the unit quad between them: (0,1),
    // (0,0), (2,0) of the same area 1 and later, and (0,1), (2,0), (1,1)
    // of area 0.5; the quad is cut around both and nothing of it is left.
    assert!(
        kinds.contains(&WarningKind::DuplicateFacesRemoved),
        "{kinds:?}"
    );
    assert!(kinds.contains(&WarningKind::CoplanarFaces), "{kinds:?}");
    assert_eq!(sizes, vec![3, 3, 3, 3, 3]);
    // What is left on z = 0 covers the union of the faces there once: the
    // three triangles (0,1),(0,0),(2,0); (0,1),(2,0),(1,1); (1,1),(1,2),(0,1).
    let flat: f64 = s
        .value
        .faces()
        .map(|f| f.vertex_vec())
        .filter(|v| v.iter().all(|p| p.z == 0.0))
        .map(|v| scanlux_geom::polygon::area(&v))
        .sum();
    assert!((flat - 2.0).abs() < 1e-12, "{flat}");
}

#[test]
fn non_convex_planar_face_is_split_with_warning() {
    let d = tempfile::tempdir().unwrap();
    write(
        d.path(),
        "l.obj",
        "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n",
    );
    let s = load_geometry(d.path(), "l.obj");
    let kinds: Vec<WarningKind> = s.warnings.iter().map(|w| w.kind).collect();
    assert!(
        kinds.contains(&WarningKind::NonConvexFacesSplit),
        "{kinds:?}"
    );
    assert!(
        kinds.contains(&WarningKind::MissingMaterial),
        "no usemtl → default grey: {kinds:?}"
    );
    let area: f64 = s
        .value
        .faces()
        .map(|f| scanlux_geom::area(&f.vertex_vec()))
        .sum();
    assert!((area - 3.0).abs() < 1e-12);
    assert!(s.value.faces().all(|f| f.rho() == [0.8; 3]));
}

#[test]
fn missing_mtl_and_unknown_material_are_warnings_with_grey() {
    let d = tempfile::tempdir().unwrap();
    write(
        d.path(),
        "a.obj",
        "mtllib nowhere.mtl\nusemtl paint\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    let s = load_geometry(d.path(), "a.obj");
    let kinds: Vec<WarningKind> = s.warnings.iter().map(|w| w.kind).collect();
    assert!(
        kinds.contains(&WarningKind::MissingMaterialLibrary),
        "{kinds:?}"
    );
    assert!(kinds.contains(&WarningKind::MissingMaterial), "{kinds:?}");
    assert_eq!(s.value.faces().next().unwrap().rho(), [0.8; 3]);
}

#[test]
fn generated_fixtures_describe_the_expected_objects() {
    // Guards the generator itself: the room encloses the table.
    let room = generate::room();
    let table = generate::table();
    assert_eq!(room.faces.len(), 6);
    assert_eq!(table.faces.len(), 30);
}

#[test]
fn gltf_non_triangle_primitives_and_light_range_are_warned() {
    let (json, bin) = generate::gltf(Some("t.bin"));
    let json = json.replacen("\"mode\":4", "\"mode\":1", 1).replacen(
        "\"type\":\"point\"",
        "\"type\":\"point\",\"range\":10.0",
        1,
    );
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("t.gltf"), json).unwrap();
    std::fs::write(d.path().join("t.bin"), bin).unwrap();
    let s = load_geometry(d.path(), "t.gltf");
    let kinds: Vec<WarningKind> = s.warnings.iter().map(|w| w.kind).collect();
    assert!(
        kinds.contains(&WarningKind::UnsupportedPrimitive),
        "{kinds:?}"
    );
    assert!(kinds.contains(&WarningKind::LightRangeIgnored), "{kinds:?}");
    // The first primitive (the room's walls, 8 triangles) is gone.
    assert_eq!(s.value.face_count(), 72 - 8);
}
