//! `assets/room/`: the OBJ and glTF versions of the office load to the same
//! model, without warnings; the committed files are the generator's output;
//! `--subdiv` multiplies faces as promised; meshes are conforming and wound
//! as documented; the furniture casts umbrae and penumbrae.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use scanlux_geom::DVec3;
use scanlux_photometry::Light;
use scanlux_scene::{Loaded, Scene};

use crate::generate::crate_dir;

/// glTF stores positions as f32: room coordinates up to 6 m round by at most
/// 2⁻²¹/2 ≈ 2.4e-7 m. 1e-6 m is above that and far below any feature of the
/// room (4 cm chair legs). The OBJ holds the decimal values in f64.
const VERTEX_TOLERANCE_M: f64 = 1e-6;

/// Fluxes of the two versions' lights: the glTF spot angles are f32, the
/// scene file gives the same angles in degrees to 17 digits, so they agree
/// to a few f64 ulps; 1e-9 relative is far above that and far below any
/// photometric difference.
const FLUX_TOLERANCE: f64 = 1e-9;

/// Illuminance of the two versions' lights at probe points, relative: same
/// reasoning as [`FLUX_TOLERANCE`].
const ILLUMINANCE_TOLERANCE: f64 = 1e-9;

/// Summed face area per material, subdivided against not: the pieces tile
/// the same rectangles; rounding of ~10⁴ f64 triangle areas stays far below.
const AREA_TOLERANCE_M2: f64 = 1e-9;

/// A point counts as lying on an edge (a T-junction) closer than this, m.
/// Features are ≥ 1 cm apart, rounding is ≤ 1e-6 m.
const ON_EDGE_TOLERANCE_M: f64 = 1e-5;

/// Segment–triangle tests ignore hits this close to the segment's ends
/// (relative parameter), so a receiver on a face is not shadowed by it.
const SEGMENT_END_EPSILON: f64 = 1e-9;

fn room_dir() -> PathBuf {
    crate_dir().join("../../assets/room")
}

fn load(path: &Path) -> Loaded<Scene> {
    Scene::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Runs the generator into a fresh temporary folder; None (with a message)
/// when python3 is not installed.
fn generate(subdiv: u32) -> Option<tempfile::TempDir> {
    let dir = tempfile::tempdir().unwrap();
    let status = Command::new("python3")
        .arg(room_dir().join("generate.py"))
        .arg("--subdiv")
        .arg(subdiv.to_string())
        .arg("--out")
        .arg(dir.path())
        .status();
    match status {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            eprintln!("SKIPPED: python3 is not installed, assets/room/generate.py cannot be run");
            None
        }
        Err(e) => panic!("cannot run python3: {e}"),
        Ok(s) => {
            assert!(s.success(), "generate.py --subdiv {subdiv} failed: {s}");
            Some(dir)
        }
    }
}

/// The files generate.py writes.
const GENERATED: [&str; 6] = [
    "room.obj",
    "room.mtl",
    "room.gltf",
    "room.bin",
    "scene.toml",
    "scene_gltf.toml",
];

/// A face in a canonical form: vertices rotated to start at the
/// lexicographically smallest (winding kept), and ρ.
type Canonical = (Vec<DVec3>, [f64; 3]);

fn canonical_faces(scene: &Scene) -> Vec<Canonical> {
    let lex = |a: &DVec3, b: &DVec3| {
        a.x.total_cmp(&b.x)
            .then(a.y.total_cmp(&b.y))
            .then(a.z.total_cmp(&b.z))
    };
    let mut faces: Vec<Canonical> = scene
        .faces()
        .map(|f| {
            let mut v = f.vertex_vec();
            let start = (0..v.len()).min_by(|&i, &j| lex(&v[i], &v[j])).unwrap();
            v.rotate_left(start);
            (v, f.rho())
        })
        .collect();
    // f32 rounding is monotonic and the room's distinct coordinates are ≥ 1 cm
    // apart, so both versions sort into the same order.
    faces.sort_by(|a, b| {
        a.0.iter()
            .zip(&b.0)
            .map(|(p, q)| lex(p, q))
            .find(|o| o.is_ne())
            .unwrap_or(a.0.len().cmp(&b.0.len()))
    });
    faces
}

#[test]
fn room_scenes_load_without_warnings() {
    for name in ["scene.toml", "scene_gltf.toml"] {
        let loaded = load(&room_dir().join(name));
        assert!(loaded.warnings.is_empty(), "{name}: {:?}", loaded.warnings);
        let s = &loaded.value;
        assert!(s.face_count() > 200, "{name}: {} faces", s.face_count());
        let kinds: Vec<&str> = s.lights.iter().map(|l| l.kind()).collect();
        assert_eq!(kinds, ["linear", "area", "point", "point"], "{name}");
    }
}

#[test]
fn obj_and_gltf_rooms_are_the_same_model() {
    let obj = load(&room_dir().join("scene.toml")).value;
    let gltf = load(&room_dir().join("scene_gltf.toml")).value;
    assert_eq!(obj.face_count(), gltf.face_count());
    let (fa, fb) = (canonical_faces(&obj), canonical_faces(&gltf));
    for (k, (a, b)) in fa.iter().zip(&fb).enumerate() {
        assert_eq!(a.0.len(), b.0.len(), "face {k}");
        for (p, q) in a.0.iter().zip(&b.0) {
            assert!(
                p.distance(*q) < VERTEX_TOLERANCE_M,
                "face {k}: {p} vs {q} ({:?} vs {:?})",
                a.0,
                b.0
            );
        }
        // ρ are multiples of 1/64, exact in f32 and in decimal.
        assert_eq!(a.1, b.1, "face {k} ρ");
    }

    assert_eq!(obj.lights.len(), gltf.lights.len());
    let probes = [
        (DVec3::new(2.5, 0.75, 3.0), DVec3::Y),
        (DVec3::new(1.25, 0.0, 1.2), DVec3::Y),
        (DVec3::new(3.75, 1.0, 0.0), DVec3::Z),
        (DVec3::new(1.8, 0.0, 0.3), DVec3::Y),
        (DVec3::new(4.0, 0.0, 1.0), DVec3::Y),
    ];
    for (a, b) in obj.lights.iter().zip(&gltf.lights) {
        assert_eq!(a.kind(), b.kind(), "{}", a.name);
        assert_eq!(a.name, b.name);
        assert_eq!(a.color, b.color, "{}", a.name);
        let (pa, pb) = (a.position().unwrap(), b.position().unwrap());
        assert!(
            pa.distance(pb) < VERTEX_TOLERANCE_M,
            "{}: {pa} vs {pb}",
            a.name
        );
        let (ea, eb) = (a.light.flux().unwrap(), b.light.flux().unwrap());
        assert!(
            ((ea - eb) / ea).abs() < FLUX_TOLERANCE,
            "{}: {ea} lm vs {eb} lm",
            a.name
        );
        if let (Light::Point(x), Light::Point(y)) = (&a.light, &b.light) {
            assert!(
                x.axis().distance(y.axis()) < VERTEX_TOLERANCE_M,
                "{}",
                a.name
            );
        }
        let mut lit = 0;
        for (p, n) in probes {
            let (ia, ib) = (a.light.illuminance(p, n), b.light.illuminance(p, n));
            assert!(
                (ia - ib).abs() <= ILLUMINANCE_TOLERANCE * ia.abs().max(1.0),
                "{} at {p}: {ia} vs {ib} lx",
                a.name
            );
            lit += usize::from(ia > 0.0);
        }
        assert!(lit > 0, "{}: no probe is lit", a.name);
    }
    let (ca, cb) = (&obj.camera, &gltf.camera);
    assert_eq!(
        (
            ca.eye(),
            ca.look_at(),
            ca.up_given(),
            ca.fov_y_deg(),
            ca.width(),
            ca.height()
        ),
        (
            cb.eye(),
            cb.look_at(),
            cb.up_given(),
            cb.fov_y_deg(),
            cb.width(),
            cb.height()
        )
    );
    // The clip range comes from the bounds, which carry the f32 rounding.
    let (far_a, far_b) = (
        ca.clip_range(obj.drawn_bounds()).1,
        cb.clip_range(gltf.drawn_bounds()).1,
    );
    assert!(
        (far_a - far_b).abs() < VERTEX_TOLERANCE_M * 10.0,
        "{far_a} vs {far_b}"
    );
    assert_eq!(obj.render, gltf.render);
}

#[test]
fn light_values_are_those_of_an_office() {
    let s = load(&room_dir().join("scene.toml")).value;
    for l in &s.lights {
        let flux = l.light.flux().unwrap();
        match &l.light {
            Light::Linear(t) => {
                let len = t.a().distance(t.b());
                assert!((1.2..=1.5).contains(&len), "tube {len} m");
                // π² I L (design §2) with I = 250 cd/m.
                let expected = std::f64::consts::PI.powi(2) * 250.0 * len;
                assert!((flux - expected).abs() < 1e-9 * expected, "{flux}");
            }
            Light::Area(a) => {
                let area = scanlux_geom::area(a.vertices());
                assert!((area - 0.36).abs() < 1e-12, "panel {area} m²");
                let expected = std::f64::consts::PI * 3000.0 * 0.36;
                assert!((flux - expected).abs() < 1e-9 * expected, "{flux}");
                assert!(a.plane().normal.y < -0.999, "the panel emits downward");
            }
            Light::Point(p) => {
                assert_eq!(p.axis(), DVec3::NEG_Y);
                assert!((300.0..1500.0).contains(&flux), "downlight {flux} lm");
            }
            Light::Directional(_) => panic!("no directional light expected"),
        }
    }
}

#[test]
fn committed_room_files_equal_the_generator_output() {
    let Some(dir) = generate(1) else { return };
    for name in GENERATED {
        let fresh = std::fs::read(dir.path().join(name)).unwrap();
        let committed = std::fs::read(room_dir().join(name)).unwrap();
        assert!(
            fresh == committed,
            "assets/room/{name} differs from generate.py's output; run python3 assets/room/generate.py"
        );
    }
    let mut written: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    written.sort();
    let mut expected: Vec<String> = GENERATED.iter().map(|s| s.to_string()).collect();
    expected.sort();
    assert_eq!(written, expected, "generate.py writes exactly these files");
}

fn area_per_material(scene: &Scene) -> HashMap<String, f64> {
    let mut m = HashMap::new();
    for f in scene.faces() {
        *m.entry(f.material.name.clone()).or_insert(0.0) += scanlux_geom::area(&f.vertex_vec());
    }
    m
}

#[test]
fn subdiv_4_gives_16_times_the_faces_over_the_same_surface() {
    let Some(dir) = generate(4) else { return };
    for name in ["scene.toml", "scene_gltf.toml"] {
        let base = load(&room_dir().join(name)).value;
        let fine = load(&dir.path().join(name));
        assert!(fine.warnings.is_empty(), "{name}: {:?}", fine.warnings);
        let fine = fine.value;
        assert_eq!(fine.face_count(), 16 * base.face_count(), "{name}");
        let (a, b) = (area_per_material(&base), area_per_material(&fine));
        assert_eq!(a.len(), b.len());
        for (m, area) in &a {
            assert!(
                (area - b[m]).abs() < AREA_TOLERANCE_M2,
                "{name} {m}: {area} vs {}",
                b[m]
            );
        }
        check_conforming_and_wound(&fine, name);
    }
}

/// Faces grouped into connected components through bit-identical shared
/// vertex positions (union–find).
fn components(faces: &[Vec<DVec3>]) -> Vec<Vec<usize>> {
    fn find(p: &mut [usize], i: usize) -> usize {
        let mut r = i;
        while p[r] != r {
            r = p[r];
        }
        p[i] = r;
        r
    }
    let key = |v: DVec3| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
    let mut parent: Vec<usize> = (0..faces.len()).collect();
    let mut owner: HashMap<[u64; 3], usize> = HashMap::new();
    for (i, f) in faces.iter().enumerate() {
        for &v in f {
            let j = *owner.entry(key(v)).or_insert(i);
            let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
            parent[ri] = rj;
        }
    }
    let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
    for i in 0..faces.len() {
        let r = find(&mut parent, i);
        groups.entry(r).or_default().push(i);
    }
    let mut out: Vec<Vec<usize>> = groups.into_values().collect();
    out.sort();
    out
}

/// Within each connected surface: no vertex lies inside another face's edge
/// (T-junction), no directed edge is used twice (consistent winding), and
/// normals point out of the (convex, box-shaped) furniture and into the
/// room shell (the component whose bounds hold all others).
fn check_conforming_and_wound(scene: &Scene, label: &str) {
    let faces = scene.face_polygons();
    let comps = components(&faces);
    let bounds = |c: &[usize]| {
        scanlux_geom::Bounds3::from_points(c.iter().flat_map(|&i| faces[i].iter().copied()))
    };
    let shell = comps
        .iter()
        .max_by(|a, b| {
            let (x, y) = (bounds(a).extent(), bounds(b).extent());
            (x.x * x.y * x.z).total_cmp(&(y.x * y.y * y.z))
        })
        .unwrap();
    let shell_bounds = bounds(shell);
    assert!(comps.len() > 10, "{label}: {} components", comps.len());
    for comp in &comps {
        let b = bounds(comp);
        assert!(
            shell_bounds.min.cmple(b.min).all() && b.max.cmple(shell_bounds.max).all(),
            "{label}: an object sticks out of the room"
        );
        let centre = b.center();
        let is_shell = std::ptr::eq(comp, shell);
        let mut points: Vec<DVec3> = comp.iter().flat_map(|&i| faces[i].clone()).collect();
        points.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
        points.dedup();
        let mut directed: HashMap<[[u64; 3]; 2], usize> = HashMap::new();
        let key = |v: DVec3| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
        for &i in comp {
            let f = &faces[i];
            let n = scanlux_geom::unit_normal(f).unwrap();
            let c = scanlux_geom::centroid(f);
            let outward = n.dot(c - centre);
            if is_shell {
                assert!(outward < 0.0, "{label}: shell face {i} {f:?} faces outward");
            } else {
                assert!(outward > 0.0, "{label}: face {i} {f:?} faces inward");
            }
            for k in 0..f.len() {
                let (a, e) = (f[k], f[(k + 1) % f.len()]);
                let seen = directed.entry([key(a), key(e)]).or_insert(0);
                *seen += 1;
                assert_eq!(*seen, 1, "{label}: edge {a} → {e} used twice");
                let d = e - a;
                for &p in &points {
                    let t = (p - a).dot(d) / d.length_squared();
                    if t > 1e-9 && t < 1.0 - 1e-9 {
                        let off = (p - (a + t * d)).length();
                        assert!(
                            off > ON_EDGE_TOLERANCE_M,
                            "{label}: T-junction: {p} lies on edge {a} → {e} of face {i}"
                        );
                    }
                }
            }
        }
        if is_shell {
            // The shell is closed: every edge is used once each way.
            for (k, _) in directed.iter() {
                assert!(
                    directed.contains_key(&[k[1], k[0]]),
                    "{label}: shell edge without its twin (a hole)"
                );
            }
        }
    }
}

#[test]
fn room_meshes_are_conforming_and_wound_as_documented() {
    for name in ["scene.toml", "scene_gltf.toml"] {
        let s = load(&room_dir().join(name)).value;
        check_conforming_and_wound(&s, name);
    }
}

#[test]
fn camera_stands_inside_the_room_looking_at_the_interior() {
    let s = load(&room_dir().join("scene.toml")).value;
    let inside = |p: DVec3| p.cmpgt(DVec3::ZERO).all() && p.cmplt(DVec3::new(5.0, 2.8, 6.0)).all();
    assert!(inside(s.camera.eye()), "{}", s.camera.eye());
    assert!(inside(s.camera.look_at()), "{}", s.camera.look_at());
}

/// Does the open segment p → s cross triangle or convex polygon `f`?
/// (Fan triangles, Möller–Trumbore.)
fn segment_hits(p: DVec3, s: DVec3, f: &[DVec3]) -> bool {
    let d = s - p;
    (1..f.len() - 1).any(|k| {
        let (a, b, c) = (f[0], f[k], f[k + 1]);
        let (e1, e2) = (b - a, c - a);
        let h = d.cross(e2);
        let det = e1.dot(h);
        if det.abs() < 1e-15 {
            return false;
        }
        let q = p - a;
        let u = q.dot(h) / det;
        let qe = q.cross(e1);
        let v = d.dot(qe) / det;
        let t = e2.dot(qe) / det;
        u >= 0.0
            && v >= 0.0
            && u + v <= 1.0
            && t > SEGMENT_END_EPSILON
            && t < 1.0 - SEGMENT_END_EPSILON
    })
}

/// Fraction of `samples` (points on a source) hidden from `p` by `faces`.
fn hidden_fraction(p: DVec3, samples: &[DVec3], faces: &[Vec<DVec3>]) -> f64 {
    let hidden = samples
        .iter()
        .filter(|&&s| faces.iter().any(|f| segment_hits(p, s, f)))
        .count();
    hidden as f64 / samples.len() as f64
}

/// Floor points on a 5 cm grid outside the objects' footprints, classified
/// against the samples of one source: (umbra count, penumbra count).
fn floor_shadow(objects: &[Vec<DVec3>], samples: &[DVec3]) -> (usize, usize) {
    let b = scanlux_geom::Bounds3::from_points(objects.iter().flatten().copied());
    let (mut umbra, mut penumbra) = (0, 0);
    for i in 0..100 {
        for k in 0..120 {
            let p = DVec3::new(
                0.025 + 0.05 * f64::from(i),
                0.0,
                0.025 + 0.05 * f64::from(k),
            );
            let under = p.x > b.min.x && p.x < b.max.x && p.z > b.min.z && p.z < b.max.z;
            if under {
                continue;
            }
            let h = hidden_fraction(p, samples, objects);
            if h == 1.0 {
                umbra += 1;
            } else if h > 0.0 {
                penumbra += 1;
            }
        }
    }
    (umbra, penumbra)
}

#[test]
fn furniture_casts_umbra_and_penumbra_from_the_tube_and_the_panel() {
    let s = load(&room_dir().join("scene.toml")).value;
    let faces_of = |prefix: &str| -> Vec<Vec<DVec3>> {
        s.faces()
            .filter(|f| s.meshes[f.mesh].name.starts_with(prefix))
            .map(|f| f.vertex_vec())
            .collect()
    };
    let mut tube = Vec::new();
    let mut panel = Vec::new();
    for l in &s.lights {
        match &l.light {
            Light::Linear(t) => {
                tube = (0..64)
                    .map(|k| t.a().lerp(t.b(), (f64::from(k) + 0.5) / 64.0))
                    .collect();
            }
            Light::Area(a) => {
                let v = a.vertices();
                for i in 0..12 {
                    for j in 0..12 {
                        let (u, w) = ((f64::from(i) + 0.5) / 12.0, (f64::from(j) + 0.5) / 12.0);
                        panel.push(v[0].lerp(v[1], u).lerp(v[3].lerp(v[2], u), w));
                    }
                }
            }
            _ => {}
        }
    }
    // The table top under the tube: umbra beneath, penumbrae at its ends.
    let (u, p) = floor_shadow(&faces_of("table"), &tube);
    assert!(
        u > 20 && p > 20,
        "table from the tube: umbra {u}, penumbra {p} points"
    );
    // The panel behind the cabinet and the chairs: penumbrae (and umbrae).
    for name in ["cabinet", "chair_1", "chair_2"] {
        let (u, p) = floor_shadow(&faces_of(name), &panel);
        assert!(
            p > 20,
            "{name} from the panel: umbra {u}, penumbra {p} points"
        );
        eprintln!("{name} from the panel: umbra {u}, penumbra {p} floor points");
    }
}
