//! `render --interreflection on` end to end on a closed box: the solve runs,
//! `--stats` reports it, and light bounced between the walls only ever adds
//! to the direct light (the numbers of the solve itself are checked against
//! energy balance and closed forms in `scanlux-radiosity`).

use std::path::Path;
use std::process::Command;

/// A closed 4 × 3 × 5 m box, faces wound counter-clockwise seen from inside,
/// ρ = 0.5 grey, lit by one isotropic point source below the ceiling.
fn write_box(dir: &Path) -> std::path::PathBuf {
    let obj = "mtllib box.mtl\nusemtl grey\n\
        v 0 0 0\nv 4 0 0\nv 4 3 0\nv 0 3 0\nv 0 0 5\nv 4 0 5\nv 4 3 5\nv 0 3 5\n\
        f 1 2 6 5\nf 4 8 7 3\nf 1 4 3 2\nf 5 6 7 8\nf 1 5 8 4\nf 2 3 7 6\n";
    std::fs::write(dir.join("box.obj"), obj).unwrap();
    std::fs::write(dir.join("box.mtl"), "newmtl grey\nKd 0.5 0.5 0.5\n").unwrap();
    let toml = "[scene]\ngeometry = \"box.obj\"\n\
        [camera]\neye = [2, 1.5, 4.9]\nlook_at = [2, 1.4, 0]\nfov_y_deg = 70\nwidth = 24\nheight = 18\n\
        [render]\nshading = \"exact\"\nexposure = 30.0\n\
        [[light]]\nkind = \"point\"\nposition = [2, 2.5, 2.5]\nintensity = 100\ndistribution = \"isotropic\"\n";
    let scene = dir.join("box.toml");
    std::fs::write(&scene, toml).unwrap();
    scene
}

/// The RGB floats of a PFM file (rows bottom to top, as written).
fn read_pfm(path: &Path) -> Vec<f32> {
    let bytes = std::fs::read(path).unwrap();
    let mut lines = 0;
    let mut start = 0;
    for (k, b) in bytes.iter().enumerate() {
        if *b == b'\n' {
            lines += 1;
            if lines == 3 {
                start = k + 1;
                break;
            }
        }
    }
    bytes[start..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

fn render(scene: &Path, out: &Path, on: &str) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .arg("render")
        .arg(scene)
        .args(["-o", out.with_extension("png").to_str().unwrap()])
        .args(["--hdr", out.to_str().unwrap()])
        .args(["--interreflection", on, "--stats", "--progress", "lines"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    err
}

#[test]
fn bounced_light_is_solved_reported_and_only_adds() {
    let d = tempfile::tempdir().unwrap();
    let scene = write_box(d.path());
    let off = d.path().join("off.pfm");
    let on = d.path().join("on.pfm");
    let stats_off = render(&scene, &off, "off");
    let stats_on = render(&scene, &on, "on");
    assert!(stats_off.contains("indirect    off"), "{stats_off}");
    assert!(stats_on.contains("indirect    solved in"), "{stats_on}");
    assert!(
        stats_on.contains("progress stage=interreflection"),
        "{stats_on}"
    );
    let (a, b) = (read_pfm(&off), read_pfm(&on));
    assert_eq!(a.len(), 24 * 18 * 3);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert!(
            y.is_finite() && *y >= *x,
            "indirect light is never negative: {x} -> {y}"
        );
    }
    let gain: f64 = a.iter().zip(&b).map(|(x, y)| f64::from(y - x)).sum::<f64>() / a.len() as f64;
    let mean: f64 = a.iter().map(|x| f64::from(*x)).sum::<f64>() / a.len() as f64;
    // A closed grey box (ρ = 0.5) returns a large share of the light: the
    // indirect raises the mean luminance by well over 10 % of the direct.
    assert!(gain > 0.1 * mean, "gain {gain} over mean {mean}");
}

/// The PFM of `scene` rendered with `extra` options.
fn pfm_with(scene: &Path, out: &Path, extra: &[&str]) -> Vec<f32> {
    let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .arg("render")
        .arg(scene)
        .args(["-o", out.with_extension("png").to_str().unwrap()])
        .args(["--hdr", out.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    read_pfm(out)
}

#[test]
fn the_scenes_ambient_is_added_to_direct_light_only_and_the_option_always() {
    let d = tempfile::tempdir().unwrap();
    let scene = write_box(d.path());
    // The same box with an ambient term in its scene file.
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("exposure = 30.0\n", "exposure = 30.0\nambient = 7.0\n");
    assert!(text.contains("ambient = 7.0"));
    let with_ambient = d.path().join("ambient.toml");
    std::fs::write(&with_ambient, text).unwrap();
    let render = |scene: &Path, name: &str, extra: &[&str]| {
        pfm_with(scene, &d.path().join(format!("{name}.pfm")), extra)
    };
    // Direct light: the scene's 7 lx is added (what --ambient 7 adds).
    let direct = render(&with_ambient, "direct", &["--interreflection", "off"]);
    let direct_7 = render(
        &scene,
        "direct7",
        &["--interreflection", "off", "--ambient", "7"],
    );
    assert_eq!(direct, direct_7);
    let bare = render(&scene, "bare", &["--interreflection", "off"]);
    assert!(direct.iter().zip(&bare).all(|(a, b)| a > b));
    // With interreflection the bounced light replaces it...
    let bounced = render(&with_ambient, "on", &["--interreflection", "on"]);
    let bounced_plain = render(&scene, "on_plain", &["--interreflection", "on"]);
    assert_eq!(bounced, bounced_plain);
    // ... and --ambient is still added when asked for.
    let bounced_7 = render(
        &with_ambient,
        "on7",
        &["--interreflection", "on", "--ambient", "7"],
    );
    assert!(bounced_7.iter().zip(&bounced).all(|(a, b)| a > b));
}

fn illuminance(scene: &Path, probes: &Path, extra: &[&str]) -> (String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .arg("illuminance")
        .arg(scene)
        .arg("--points")
        .arg(probes)
        .args(["--progress", "lines"])
        .args(extra)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{err}");
    (String::from_utf8(o.stdout).unwrap(), err)
}

#[test]
fn probes_report_total_lux_with_an_indirect_column_and_direct_only_is_todays_numbers() {
    let d = tempfile::tempdir().unwrap();
    let scene = write_box(d.path());
    let probes = d.path().join("p.csv");
    // A work-plane point in mid-air, one on the floor, one on a wall.
    std::fs::write(
        &probes,
        "x,y,z,nx,ny,nz\n2,0.8,2.5,0,1,0\n1,0,1,0,1,0\n0,1.5,2.5,1,0,0\n",
    )
    .unwrap();
    let (plain, _) = illuminance(&scene, &probes, &["--per-light"]);
    let (direct_only, _) = illuminance(&scene, &probes, &["--per-light", "--direct-only"]);
    let (off, _) = illuminance(
        &scene,
        &probes,
        &["--per-light", "--interreflection", "off"],
    );
    // `--interreflection off` and `--direct-only` are the direct light,
    // byte for byte.
    assert_eq!(off, direct_only);
    assert_eq!(off.lines().next(), Some("x,y,z,nx,ny,nz,lux,light0"));
    let (on, err) = illuminance(
        &scene,
        &probes,
        &["--per-light", "--interreflection", "on", "--stats"],
    );
    // The box's scene file does not say: interreflection is on by default.
    assert_eq!(plain, on);
    assert!(err.contains("indirect    solved in"), "{err}");
    assert!(err.contains("progress stage=interreflection"), "{err}");
    let mut lines = on.lines();
    assert_eq!(lines.next(), Some("x,y,z,nx,ny,nz,lux,light0,indirect"));
    for (row, before) in lines.zip(off.lines().skip(1)) {
        let f: Vec<f64> = row.split(',').map(|t| t.parse().unwrap()).collect();
        let b: Vec<f64> = before.split(',').map(|t| t.parse().unwrap()).collect();
        // The direct column is unchanged, the total is direct + indirect,
        // and a closed grey box returns a good share of the light.
        assert_eq!(f[7], b[7], "{row}");
        assert_eq!(f[6], f[7] + f[8], "{row}");
        assert!(f[8] > 0.1 * f[7], "{row}");
    }
    // --direct-only cannot be combined with --interreflection.
    let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .arg("illuminance")
        .arg(&scene)
        .arg("--points")
        .arg(&probes)
        .args(["--direct-only", "--interreflection", "on"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

/// A scene with more surfaces than the solve's link budget can pair up (the
/// small office, 2,892 faces) is refused at once with exit 2 and what to do,
/// instead of building tens of millions of root links.
#[test]
fn too_many_surfaces_for_the_link_budget_are_refused_up_front() {
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/office/small.toml"
    );
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("office.png");
    let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .arg("render")
        .arg(scene)
        .args([
            "--interreflection",
            "on",
            "--width",
            "32",
            "--height",
            "24",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("2892 surfaces") && err.contains("up to about 1000 surfaces"),
        "{err}"
    );
    assert!(!out.exists(), "no image for a refused solve");

    // Interreflection is on by default, but a scene that does not say and
    // that the solve cannot take renders its direct light, with a warning
    // that says why and what to write; the shipped offices say `false`
    // and render without one.
    let run = |scene: &Path| {
        let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
            .arg("render")
            .arg(scene)
            .args(["--width", "32", "--height", "24", "-o"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let err = run(Path::new(scene));
    assert!(!err.contains("warning"), "{err}");
    let office = Path::new(scene).parent().unwrap().join("small.obj");
    let silent = std::fs::read_to_string(scene)
        .unwrap()
        .replace("interreflection = false\n", "")
        .replace("\"small.obj\"", &format!("{:?}", office.to_str().unwrap()));
    assert!(!silent.contains("interreflection ="), "{silent}");
    let silent_scene = d.path().join("silent.toml");
    std::fs::write(&silent_scene, silent).unwrap();
    let err = run(&silent_scene);
    assert!(
        err.contains("warning: interreflection (on by default) left off for this scene")
            && err.contains("2892 surfaces")
            && err.contains("interreflection = false"),
        "{err}"
    );
}

#[test]
fn a_white_material_is_refused_by_name_only_when_interreflection_is_on() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_box(dir.path());
    // Two materials: the walls stay grey, the floor is white (Kd 1).
    let obj = std::fs::read_to_string(dir.path().join("box.obj"))
        .unwrap()
        .replace("f 1 2 6 5\n", "usemtl white\nf 1 2 6 5\nusemtl grey\n");
    std::fs::write(dir.path().join("box.obj"), obj).unwrap();
    std::fs::write(
        dir.path().join("box.mtl"),
        "newmtl grey\nKd 0.5 0.5 0.5\nnewmtl white\nKd 0.9 1 0.9\n",
    )
    .unwrap();
    let out = dir.path().join("white.png");
    let run = |on: &str| {
        Command::new(env!("CARGO_BIN_EXE_scanlux"))
            .arg("render")
            .arg(&scene)
            .args(["-o", out.to_str().unwrap(), "--interreflection", on])
            .output()
            .unwrap()
    };
    let o = run("on");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("box.obj: material \"white\""), "{err}");
    assert!(err.contains("reflectance 1 in its green channel"), "{err}");
    assert!(err.contains("--interreflection off"), "{err}");
    assert!(!out.exists());
    // Direct light does not mind.
    let o = run("off");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.exists());
    // The box's scene file does not say: on by default, but not for this
    // material, so direct light with a warning naming it.
    std::fs::remove_file(&out).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .arg("render")
        .arg(&scene)
        .args(["-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("interreflection (on by default) left off")
            && err.contains("material \"white\""),
        "{err}"
    );
    assert!(out.exists());
}
