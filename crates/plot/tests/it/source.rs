//! Curves from scene lights and from IES/LDT files.

use std::path::{Path, PathBuf};

use scanlux_plot::{
    CConvention, Curve, PlotError, curve_from_photometric, curve_from_scene,
    curve_from_scene_light, traces,
};
use scanlux_scene::photometric::PhotometricFormat;
use scanlux_scene::{Scene, parse_photometric};

/// Relative agreement between the plotted samples and the file's own
/// numbers: both are the same decimal values, only the bilinear table
/// lookup's arithmetic separates them.
const FILE_VALUE_TOLERANCE: f64 = 1e-9;

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/photometry")
        .join(name)
}

/// An IES or LDT file loaded the way `scanlux curve` loads it (format from
/// the extension, parsed by `scanlux_scene`), then plotted.
fn file_curve(path: &Path) -> Curve {
    let format = PhotometricFormat::from_path(path).unwrap();
    let file = parse_photometric(format, path, &std::fs::read(path).unwrap()).unwrap();
    curve_from_photometric(path, &file).unwrap()
}

/// The wall-washer IES's candela rows, read here straight from its
/// numbers (LM-63: after TILT=NONE, 10 header numbers, 3 more, the vertical
/// then horizontal angles, then one row of candela per horizontal angle).
fn ies_rows(path: &Path) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let after = text.split("TILT=NONE").nth(1).unwrap();
    let nums: Vec<f64> = after
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    let (nv, nh) = (nums[3] as usize, nums[4] as usize);
    let scale = nums[2] * nums[10];
    let v = nums[13..13 + nv].to_vec();
    let h = nums[13 + nv..13 + nv + nh].to_vec();
    let data = &nums[13 + nv + nh..];
    let rows = (0..nh)
        .map(|i| {
            data[i * nv..(i + 1) * nv]
                .iter()
                .map(|c| c * scale)
                .collect()
        })
        .collect();
    (v, h, rows)
}

#[test]
fn ies_file_planes_are_named_as_in_the_file() {
    let path = asset("wallwasher.ies");
    let curve = file_curve(&path);
    assert_eq!(curve.label, "wallwasher.ies");
    assert_eq!(curve.convention, CConvention::Luminaire);
    let (v, h, rows) = ies_rows(&path);
    let t = traces(std::slice::from_ref(&curve)).unwrap();
    assert_eq!(t.len(), 2, "the wall-washer is not symmetric");
    let step = scanlux_plot::THETA_STEP_DEG;
    for (trace, c_right, c_left) in [(&t[0], 0.0, 180.0), (&t[1], 90.0, 270.0)] {
        for (side, c) in [(&trace.right, c_right), (&trace.left, c_left)] {
            let row = &rows[h.iter().position(|&x| x == c).unwrap()];
            for (k, gamma) in v.iter().enumerate() {
                let got = side[(gamma / step).round() as usize];
                let want = row[k];
                assert!(
                    (got - want).abs() <= FILE_VALUE_TOLERANCE * want.max(1.0),
                    "C{c} γ {gamma}: plotted {got} cd, file {want} cd"
                );
            }
        }
    }
}

#[test]
fn ldt_files_load_and_other_files_are_refused() {
    let curve = file_curve(&asset("downlight.ldt"));
    assert_eq!(curve.label, "downlight.ldt");
    assert!(curve.distribution.peak() > 0.0);
    // Which files are photometric, and refusing a broken one with its name,
    // is the scene crate's part (the CLI reads the file; plot gets it parsed).
    assert_eq!(PhotometricFormat::from_path(Path::new("lamp.txt")), None);
    let bad = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scene/tests/bad/short.ldt");
    let e = parse_photometric(
        PhotometricFormat::Eulumdat,
        &bad,
        &std::fs::read(&bad).unwrap(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("short.ldt"), "{e}");
}

#[test]
fn scene_lights_become_curves_by_index() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("floor.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 3 2\n",
    )
    .unwrap();
    let ies = asset("wallwasher.ies");
    let toml = format!(
        r#"[scene]
geometry = "floor.obj"

[[light]]
kind = "point"
name = "pendant"
position = [0.5, 2.0, 0.5]
intensity = 800.0
distribution = "nishita"

[[light]]
kind = "linear"
name = "tube"
from = [0.0, 2.0, 0.0]
to = [1.0, 2.0, 0.0]
intensity = 100.0

[[light]]
kind = "point"
name = "washer"
position = [0.5, 2.0, 0.2]
distribution = {{ ies = "{}" }}
"#,
        ies.display()
    );
    let scene_path = dir.path().join("scene.toml");
    std::fs::write(&scene_path, toml).unwrap();
    let scene = Scene::load(&scene_path).unwrap().value;

    let pendant = curve_from_scene(&scene, 0).unwrap();
    assert_eq!(
        (pendant.label.as_str(), pendant.convention),
        ("pendant", CConvention::Local)
    );
    for theta in [0.0_f64, 0.7, 2.0] {
        let want = 800.0 * (1.0 + theta.cos()) / 2.0;
        assert!((pendant.intensity_at(0.0, theta) - want).abs() < 1e-9 * 800.0);
    }
    assert!(matches!(
        curve_from_scene(&scene, 1),
        Err(PlotError::NotAPointLight { kind: "linear", .. })
    ));
    assert!(matches!(
        curve_from_scene(&scene, 3),
        Err(PlotError::LightIndex { index: 3, count: 3 })
    ));
    let washer = curve_from_scene_light(&scene.lights[2]).unwrap();
    assert_eq!(washer.convention, CConvention::Luminaire);
    // Same numbers as the file read on its own (multiplier 1, no tilt).
    let file = file_curve(&ies);
    for c in [0.0, 90.0, 180.0, 270.0] {
        for theta in [0.1, 0.5, 1.2] {
            assert_eq!(washer.intensity_at(c, theta), file.intensity_at(c, theta));
        }
    }
}
