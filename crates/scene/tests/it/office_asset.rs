//! `assets/office/`: the committed open-plan offices are the generator's
//! output, load without warnings with the documented triangle and light
//! counts, cycle the four luminaire kinds, and keep their camera and
//! furniture inside the room.

use std::path::{Path, PathBuf};
use std::process::Command;

use scanlux_geom::DVec3;
use scanlux_photometry::{Distribution, Light};
use scanlux_scene::{Loaded, Scene};

use crate::generate::crate_dir;

/// The room shell sits exactly on the coordinates the generator writes
/// (0.1 mm grid, exact decimals); 1e-9 m is far above f64 parsing error and
/// far below that grid.
const BOUNDS_TOLERANCE_M: f64 = 1e-9;

/// Ceiling height of every office, m (generate.py `H`).
const CEILING_M: f64 = 2.8;

/// Tubes hang this far below the ceiling, m (generate.py `TUBE_DROP`); the
/// same 1e-9 m as [`BOUNDS_TOLERANCE_M`] for the comparison.
const TUBE_DROP_M: f64 = 0.3;

/// (scene, triangles, lights) as README.md lists them.
const OFFICES: [(&str, usize, usize); 3] = [
    ("small", 2892, 6),
    ("medium", 22722, 24),
    ("large", 96820, 72),
];

fn office_dir() -> PathBuf {
    crate_dir().join("../../assets/office")
}

fn load(path: &Path) -> Loaded<Scene> {
    Scene::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn committed_office_files_equal_the_generator_output() {
    let dir = tempfile::tempdir().unwrap();
    let status = Command::new("python3")
        .arg(office_dir().join("generate.py"))
        .arg("--out")
        .arg(dir.path())
        .status();
    match status {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            eprintln!("SKIPPED: python3 is not installed, assets/office/generate.py cannot be run");
            return;
        }
        Err(e) => panic!("cannot run python3: {e}"),
        Ok(s) => assert!(s.success(), "generate.py failed: {s}"),
    }
    let mut expected = Vec::new();
    for (name, _, _) in OFFICES {
        for ext in ["obj", "mtl", "toml"] {
            expected.push(format!("{name}.{ext}"));
        }
    }
    for file in &expected {
        let fresh = std::fs::read(dir.path().join(file)).unwrap();
        let committed = std::fs::read(office_dir().join(file)).unwrap();
        assert!(
            fresh == committed,
            "assets/office/{file} differs from generate.py's output; run python3 assets/office/generate.py"
        );
    }
    let mut written: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    written.sort();
    expected.sort();
    assert_eq!(written, expected, "generate.py writes exactly these files");
}

#[test]
fn offices_load_with_the_documented_counts() {
    for (name, triangles, lights) in OFFICES {
        let loaded = load(&office_dir().join(format!("{name}.toml")));
        assert!(loaded.warnings.is_empty(), "{name}: {:?}", loaded.warnings);
        let s = &loaded.value;
        assert_eq!(s.face_count(), triangles, "{name} triangles");
        assert!(
            s.faces().all(|f| f.vertex_vec().len() == 3),
            "{name}: everything is triangles"
        );
        assert_eq!(s.lights.len(), lights, "{name} lights");
        assert_eq!((s.camera.width(), s.camera.height()), (640, 480), "{name}");
    }
}

/// The kind of a luminaire in generate.py's cycle.
fn cycle_kind(light: &Light) -> &'static str {
    match light {
        Light::Area(_) => "area",
        Light::Linear(_) => "tube",
        Light::Point(p) => match p.distribution() {
            Distribution::Nishita(_) => "nishita",
            Distribution::Tabulated(_) => "table",
            _ => "other point",
        },
        Light::Directional(_) => "directional",
    }
}

#[test]
fn luminaires_cycle_the_four_kinds_under_the_ceiling() {
    let cycle = ["area", "tube", "nishita", "table"];
    for (name, _, _) in OFFICES {
        let s = load(&office_dir().join(format!("{name}.toml"))).value;
        for (k, l) in s.lights.iter().enumerate() {
            assert_eq!(cycle_kind(&l.light), cycle[k % 4], "{name} light {k}");
            let p = l.position().unwrap();
            assert!(p.y < CEILING_M, "{name} {}: above the ceiling", l.name);
            match &l.light {
                Light::Linear(t) => {
                    assert!((t.a().distance(t.b()) - 1.2).abs() < BOUNDS_TOLERANCE_M);
                    assert!((p.y - (CEILING_M - TUBE_DROP_M)).abs() < BOUNDS_TOLERANCE_M);
                }
                Light::Area(a) => {
                    assert!(a.plane().normal.y < -0.999, "{name}: panels emit downward");
                }
                Light::Point(pt) => assert_eq!(pt.axis(), DVec3::NEG_Y),
                Light::Directional(_) => {}
            }
        }
    }
}

#[test]
fn camera_and_furniture_stay_inside_the_room() {
    for (name, _, _) in OFFICES {
        let s = load(&office_dir().join(format!("{name}.toml"))).value;
        let b = s.bounds();
        assert!(
            b.min.abs().max_element() < BOUNDS_TOLERANCE_M,
            "{name}: {b:?}"
        );
        assert!(
            (b.max.y - CEILING_M).abs() < BOUNDS_TOLERANCE_M,
            "{name}: {b:?}"
        );
        let shell = scanlux_geom::Bounds3::from_points(
            s.faces()
                .filter(|f| s.meshes[f.mesh].name.starts_with("room"))
                .flat_map(|f| f.vertex_vec()),
        );
        assert_eq!((shell.min, shell.max), (b.min, b.max), "{name}");
        let inside = |p: DVec3| p.cmpgt(b.min).all() && p.cmplt(b.max).all();
        assert!(inside(s.camera.eye()), "{name}: eye {}", s.camera.eye());
        assert!(
            inside(s.camera.look_at()),
            "{name}: look_at {}",
            s.camera.look_at()
        );
    }
}
