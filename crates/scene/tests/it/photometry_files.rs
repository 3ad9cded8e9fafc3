//! The shipped IES and EULUMDAT files: flux against the header and the design
//! curves, symmetry unfolding, and the orientation conventions.

use std::f64::consts::PI;
use std::path::Path;

use scanlux_geom::DVec3;
use scanlux_photometry::{Light, PointSource};
use scanlux_scene::ies::parse_ies;
use scanlux_scene::ldt::parse_ldt;
use scanlux_scene::{Scene, WarningKind, to_distribution};

use crate::generate::{self, assets_dir, design, fixtures_dir};

/// Flux of a piecewise-linear table of a smooth curve against the curve's
/// exact integral: linear interpolation errs by at most h²/8·|I''| per
/// interval; for the design curves (|I''| ≤ 10·I0) on 5° (h = 0.087 rad)
/// grids that is ≤ 1 % of I0 at worst and far less on average. 0.5 % of the
/// flux is what the assets achieve with margin (measured ≤ 0.07 %).
const TABLE_FLUX_TOLERANCE: f64 = 0.005;

/// The assets print candela with 3 decimals: ±5e-4 cd each, plus the
/// cd/klm → cd scaling (× 1.5 at most). 2e-3 cd covers that.
const PRINTED_CD_TOLERANCE: f64 = 2e-3;

/// Intensities (cd) of hand-written files with exact decimal values, after
/// bilinear interpolation and the frame rotation in f64: rounding only.
const EXACT_CD: f64 = 1e-9;

/// Relations that are exact in the formulas (flux = table flux × the
/// multiplier, header lumens × LOR, a tilt factor read off its table): f64
/// rounding of a handful of operations.
const EXACT_REL: f64 = 1e-12;

fn asset(name: &str) -> Vec<u8> {
    std::fs::read(assets_dir().join(name)).unwrap()
}

fn flux_of(file: &scanlux_scene::photometric::PhotometricFile) -> f64 {
    to_distribution(file, 1.0).unwrap().flux()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b
}

#[test]
fn each_asset_flux_matches_its_header_and_design() {
    let p = Path::new("x");
    let dl = parse_ies(p, &asset("downlight.ies")).unwrap();
    assert!(dl.is_symmetric());
    assert_eq!(dl.header_lumens, Some(design::DOWNLIGHT_LAMP_LM));
    assert!(rel(flux_of(&dl), design::DOWNLIGHT_FLUX_LM) < TABLE_FLUX_TOLERANCE);
    // The design efficiency is 0.8: the table carries 80 % of the lamp lumens.
    assert!(rel(flux_of(&dl) / dl.header_lumens.unwrap(), 0.8) < TABLE_FLUX_TOLERANCE);

    let ww = parse_ies(p, &asset("wallwasher.ies")).unwrap();
    assert_eq!(
        ww.c_deg.len(),
        24,
        "0..360 every 15°, the 360° plane folded onto 0°"
    );
    assert!(rel(flux_of(&ww), design::WALLWASHER_FLUX_LM) < TABLE_FLUX_TOLERANCE);
    assert!(rel(flux_of(&ww) / ww.header_lumens.unwrap(), 0.7) < TABLE_FLUX_TOLERANCE);

    let bw = parse_ies(p, &asset("batwing.ies")).unwrap();
    assert_eq!(bw.header_lumens, None, "absolute photometry");
    assert_eq!(bw.version, "IES:LM-63-2019");
    assert!(
        rel(flux_of(&bw), design::BATWING_FLUX_LM) < TABLE_FLUX_TOLERANCE,
        "{}",
        flux_of(&bw)
    );

    for (name, flux, lamp) in [
        (
            "downlight.ldt",
            design::DOWNLIGHT_FLUX_LM,
            design::DOWNLIGHT_LAMP_LM,
        ),
        (
            "wallwasher.ldt",
            design::WALLWASHER_FLUX_LM,
            design::WALLWASHER_LAMP_LM,
        ),
        (
            "batwing.ldt",
            design::BATWING_FLUX_LM,
            design::BATWING_LDT_LAMP_LM,
        ),
    ] {
        let f = parse_ldt(p, &asset(name)).unwrap();
        assert_eq!(f.header_lumens, Some(lamp), "{name}");
        // The downlight is stored with quadrant symmetry (Isym 4) but all its
        // planes are equal: it collapses to one plane.
        assert_eq!(f.is_symmetric(), name != "wallwasher.ldt", "{name}");
        let lum = f.header_luminaire_lumens.unwrap();
        assert!(
            rel(lum, flux) < EXACT_REL,
            "{name}: header lamp flux × LOR = {lum}"
        );
        assert!(
            rel(flux_of(&f), lum) < TABLE_FLUX_TOLERANCE,
            "{name}: table {} vs header {lum}",
            flux_of(&f)
        );
    }
}

#[test]
fn scene_reports_header_and_table_flux_of_each_file() {
    let s = Scene::load(fixtures_dir().join("photometry.toml"))
        .unwrap()
        .value;
    for l in &s.lights {
        let p = l.photometric.as_ref().unwrap();
        let flux = l.light.flux().unwrap();
        assert!(
            rel(flux, p.table_flux_lm * p.multiplier) < EXACT_REL,
            "{}",
            l.name
        );
    }
    let bw = s.lights.iter().find(|l| l.name == "batwing ies").unwrap();
    assert_eq!(bw.photometric.as_ref().unwrap().multiplier, 0.5);
    assert!(rel(bw.light.flux().unwrap(), 0.5 * design::BATWING_FLUX_LM) < TABLE_FLUX_TOLERANCE);
}

fn point(scene: &Scene, name: &str) -> PointSource {
    match &scene.lights.iter().find(|l| l.name == name).unwrap().light {
        Light::Point(p) => p.clone(),
        _ => panic!("{name} is not a point light"),
    }
}

/// Direction at angle γ from straight down, turned toward `toward` (a
/// horizontal unit vector).
fn down_toward(gamma_deg: f64, toward: DVec3) -> DVec3 {
    let g = gamma_deg.to_radians();
    DVec3::NEG_Y * g.cos() + toward * g.sin()
}

#[test]
fn wallwasher_orientation_is_pinned() {
    // axis −y, up +z: C0 toward +z. Looking down from above with +z at the
    // top of the page, +x is on the left, and counter-clockwise from the top
    // turns left: the file's C90 plane (the peak) lies toward +x.
    let s = Scene::load(fixtures_dir().join("photometry.toml"))
        .unwrap()
        .value;
    for name in ["washer ies"] {
        let p = point(&s, name);
        for (toward, c_file) in [
            (DVec3::Z, 0.0),
            (DVec3::X, 90.0),
            (DVec3::NEG_Z, 180.0),
            (DVec3::NEG_X, 270.0),
        ] {
            for gamma in [0.0, 30.0, 45.0, 85.0] {
                let got = p.intensity_toward(down_toward(gamma, toward));
                let want = design::wallwasher(c_file, gamma);
                assert!(
                    (got - want).abs() < PRINTED_CD_TOLERANCE,
                    "{name} C{c_file} γ{gamma}: {got} vs {want}"
                );
            }
        }
        let peak = p.intensity_toward(down_toward(45.0, DVec3::X));
        let back = p.intensity_toward(down_toward(45.0, DVec3::NEG_X));
        // (1 + 0.8 sin 45°) / (1 − 0.8 sin 45°) = 3.6.
        assert!(peak > 3.5 * back, "the wall-washer throws toward +x");
    }
    // The LDT copy sits at x = 4.7 with up = −z, so it throws toward −x.
    let p = point(&s, "washer ldt");
    for (toward, c_file) in [
        (DVec3::NEG_Z, 0.0),
        (DVec3::NEG_X, 90.0),
        (DVec3::Z, 180.0),
        (DVec3::X, 270.0),
    ] {
        for gamma in [0.0, 30.0, 45.0, 85.0] {
            let got = p.intensity_toward(down_toward(gamma, toward));
            let want = design::wallwasher(c_file, gamma);
            assert!(
                (got - want).abs() < PRINTED_CD_TOLERANCE,
                "ldt C{c_file} γ{gamma}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn ies_and_ldt_wallwasher_agree_in_every_direction() {
    let p = Path::new("x");
    let ies = to_distribution(&parse_ies(p, &asset("wallwasher.ies")).unwrap(), 1.0).unwrap();
    let ldt = to_distribution(&parse_ldt(p, &asset("wallwasher.ldt")).unwrap(), 1.0).unwrap();
    for k in 0..200 {
        // A deterministic spiral over the lower hemisphere.
        let z = -(k as f64 + 0.5) / 200.0;
        let phi = k as f64 * 2.399_963;
        let r = (1.0 - z * z).sqrt();
        let d = DVec3::new(r * phi.cos(), r * phi.sin(), -z);
        let (a, b) = (ies.intensity(d), ldt.intensity(d));
        assert!((a - b).abs() < PRINTED_CD_TOLERANCE, "{d}: {a} vs {b}");
    }
}

fn full_vs_symmetric_ldt(isym: u32, f: fn(f64, f64) -> f64) {
    let p = Path::new("x");
    let full = parse_ldt(
        p,
        generate::ldt("full", 0, 24, 19, 1000.0, 80.0, f).as_bytes(),
    )
    .unwrap();
    let sym = parse_ldt(
        p,
        generate::ldt("sym", isym, 24, 19, 1000.0, 80.0, f).as_bytes(),
    )
    .unwrap();
    assert_eq!(
        full.c_deg, sym.c_deg,
        "Isym {isym} unfolds to all 24 planes"
    );
    for (a, b) in full
        .candela
        .iter()
        .flatten()
        .zip(sym.candela.iter().flatten())
    {
        assert!(
            (a - b).abs() < PRINTED_CD_TOLERANCE,
            "Isym {isym}: {a} vs {b}"
        );
    }
}

#[test]
fn ldt_symmetries_unfold_to_the_full_table() {
    // Symmetric about C0–C180: f(C) = f(−C).
    full_vs_symmetric_ldt(2, |c, g| {
        100.0 * (1.0 + 0.8 * c.to_radians().cos()) * (1.0 + g / 90.0)
    });
    // Symmetric about C90–C270: f(C) = f(180° − C) (the wall-washer's form).
    full_vs_symmetric_ldt(3, |c, g| {
        100.0 * (1.0 + 0.8 * c.to_radians().sin()) * (1.0 + g / 90.0)
    });
    // Both planes: f(C) = f(−C) = f(180° − C).
    full_vs_symmetric_ldt(4, |c, g| {
        100.0 * (1.0 + 0.5 * (2.0 * c.to_radians()).cos()) * (1.0 + g / 90.0)
    });
}

#[test]
fn ies_quadrant_and_half_files_unfold_to_the_full_table() {
    let p = Path::new("x");
    let v = generate::grid(10.0, 90.0);
    let f = |c: f64, g: f64| 100.0 * (1.0 + 0.5 * (2.0 * c.to_radians()).cos()) * (1.0 + g / 90.0);
    let full = parse_ies(
        p,
        generate::ies(
            "IESNA:LM-63-2002",
            &[],
            1000.0,
            1.0,
            &v,
            &generate::grid(15.0, 360.0),
            f,
        )
        .as_bytes(),
    )
    .unwrap();
    for h_last in [90.0, 180.0] {
        let part = parse_ies(
            p,
            generate::ies(
                "IESNA:LM-63-2002",
                &[],
                1000.0,
                1.0,
                &v,
                &generate::grid(15.0, h_last),
                f,
            )
            .as_bytes(),
        )
        .unwrap();
        assert_eq!(full.c_deg, part.c_deg);
        for (a, b) in full
            .candela
            .iter()
            .flatten()
            .zip(part.candela.iter().flatten())
        {
            assert!(
                (a - b).abs() < PRINTED_CD_TOLERANCE,
                "0..{h_last}: {a} vs {b}"
            );
        }
    }
}

fn inline_scene(dir: &Path, ies_text: &str, light_extra: &str) -> Scene {
    std::fs::write(dir.join("l.ies"), ies_text).unwrap();
    std::fs::write(dir.join("t.obj"), "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 3 2\n").unwrap();
    let toml = format!(
        "[scene]\ngeometry = \"t.obj\"\n[[light]]\nkind = \"point\"\nname = \"l\"\nposition = [0, 3, 0]\n{light_extra}\ndistribution = {{ ies = \"l.ies\" }}\n"
    );
    Scene::from_toml_str(&toml, &dir.join("s.toml"))
        .unwrap()
        .value
}

#[test]
fn type_b_floodlight_aims_along_axis_with_h_to_the_right() {
    // I(H, V) = 100 + H + 0.5 V (H, V in degrees), H and V in −90..90 every 30°.
    let angles: Vec<f64> = (-3..=3).map(|k| f64::from(k) * 30.0).collect();
    let mut s = String::from("IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 7 7 2 2 0 0 0\n1 1 10\n");
    let join = |v: &[f64]| {
        v.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    s += &format!("{}\n{}\n", join(&angles), join(&angles));
    for &h in &angles {
        let row: Vec<f64> = angles.iter().map(|&v| 200.0 + h + 0.5 * v).collect();
        s += &format!("{}\n", join(&row));
    }
    let d = tempfile::tempdir().unwrap();
    // Aimed along +z with up +y: the right-hand side (axis × up) is −x.
    let scene = inline_scene(d.path(), &s, "axis = [0, 0, 1]\nup = [0, 1, 0]");
    let p = point(&scene, "l");
    let dir = |h: f64, v: f64| {
        let (h, v) = (h.to_radians(), v.to_radians());
        DVec3::NEG_X * h.sin() + (DVec3::Z * v.cos() + DVec3::Y * v.sin()) * h.cos()
    };
    for (h, v) in [
        (0.0, 0.0),
        (30.0, 0.0),
        (-60.0, 0.0),
        (0.0, 30.0),
        (0.0, -90.0),
        (30.0, 60.0),
        (-30.0, -30.0),
    ] {
        let got = p.intensity_toward(dir(h, v));
        let want = 200.0 + h + 0.5 * v;
        assert!(
            (got - want).abs() < EXACT_CD,
            "H {h} V {v}: {got} vs {want}"
        );
    }
    assert_eq!(
        p.intensity_toward(DVec3::NEG_Z),
        0.0,
        "nothing straight behind a floodlight"
    );
}

#[test]
fn tilt_include_multiplies_by_the_installed_tilt() {
    let text = "IESNA:LM-63-2002\nTILT=INCLUDE\n1\n3\n0 45 90\n1 0.8 0.5\n1 -1 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n100 100\n";
    let d = tempfile::tempdir().unwrap();
    for (axis, factor) in [
        ("[0, -1, 0]", 1.0),
        ("[1, -1, 0]", 0.8),
        ("[1, 0, 0]", 0.5),
        (
            "[1, -3, 0]",
            1.0 - 0.2 * (1.0f64 / 3.0).atan().to_degrees() / 45.0,
        ),
    ] {
        let scene = inline_scene(d.path(), text, &format!("axis = {axis}"));
        let l = &scene.lights[0];
        let p = point(&scene, "l");
        let got = p.intensity_toward(p.axis());
        assert!(
            (got - 100.0 * factor).abs() < EXACT_CD,
            "axis {axis}: {got}"
        );
        assert!((l.photometric.as_ref().unwrap().tilt_factor.unwrap() - factor).abs() < EXACT_REL);
    }
}

#[test]
fn upward_only_ies_is_dark_below_the_horizon() {
    let text =
        "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 1 1 2 0 0 0\n1 1 10\n90 135 180\n0\n50 80 100\n";
    let d = tempfile::tempdir().unwrap();
    let p = point(&inline_scene(d.path(), text, ""), "l");
    assert_eq!(p.intensity_toward(DVec3::NEG_Y), 0.0);
    assert_eq!(p.intensity_toward(down_toward(60.0, DVec3::X)), 0.0);
    assert!((p.intensity_toward(DVec3::Y) - 100.0).abs() < EXACT_CD);
    // Flux of the upper hemisphere only: 2π ∫ I sin γ over 90..180 > 0.
    assert!(p.flux() > 0.0 && p.flux() < 4.0 * PI * 100.0);
}

#[test]
fn table_flux_disagreeing_with_header_is_warned() {
    // LOR written as 100 % for a table that carries 80 %.
    let text = generate::ldt("wrong lor", 1, 1, 19, 1000.0, 100.0, |_, g| {
        design::downlight(g)
    });
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("w.ldt"), text).unwrap();
    std::fs::write(
        d.path().join("t.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 3 2\n",
    )
    .unwrap();
    let toml = "[scene]\ngeometry = \"t.obj\"\n[[light]]\nkind = \"point\"\nposition = [0, 3, 0]\ndistribution = { ldt = \"w.ldt\" }\n";
    let loaded = Scene::from_toml_str(toml, &d.path().join("s.toml")).unwrap();
    assert!(
        loaded
            .warnings
            .iter()
            .any(|w| w.kind == WarningKind::FluxMismatch),
        "{:?}",
        loaded.warnings
    );
    let ok = generate::ldt("right lor", 1, 1, 19, 1000.0, 80.0, |_, g| {
        design::downlight(g)
    });
    std::fs::write(d.path().join("w.ldt"), ok).unwrap();
    let loaded = Scene::from_toml_str(toml, &d.path().join("s.toml")).unwrap();
    assert!(
        !loaded
            .warnings
            .iter()
            .any(|w| w.kind == WarningKind::FluxMismatch),
        "{:?}",
        loaded.warnings
    );
}
