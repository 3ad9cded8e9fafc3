//! `scanlux render` and `scanlux illuminance` from the command line: exit
//! codes and messages for bad input, no partial output, same bytes for any
//! thread count, and probe values against independent formulas.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const FIG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fig7_6/scene.toml"
);

fn scanlux(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A copy of the fig7_6 scene in `dir` with `edit` applied to its text.
fn edited_scene(dir: &Path, edit: impl Fn(String) -> String) -> PathBuf {
    let src = Path::new(FIG).parent().unwrap();
    for f in ["room.obj", "room.mtl"] {
        std::fs::copy(src.join(f), dir.join(f)).unwrap();
    }
    let text = std::fs::read_to_string(FIG).unwrap();
    let p = dir.join("scene.toml");
    std::fs::write(&p, edit(text)).unwrap();
    p
}

#[test]
fn missing_scene_is_one_clear_error_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.png");
    let o = scanlux(&["render", "no/such/scene.toml", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.starts_with("error: ") && e.contains("no/such/scene.toml"),
        "{e}"
    );
    assert_eq!(e.lines().count(), 1, "one message: {e}");
    assert!(!out.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no temporaries left"
    );
}

#[test]
fn unknown_key_is_an_error_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let scene = edited_scene(dir.path(), |t| {
        t.replace("ambient = 4.0", "ambient = 4.0\nambiant = 1.0")
    });
    let out = dir.path().join("out.png");
    let o = scanlux(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("ambiant") && e.contains("scene.toml"), "{e}");
    assert!(!out.exists());
}

#[test]
fn bad_options_fail_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.jpg");
    let o = scanlux(&["render", FIG, "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains(".png"), "{}", stderr(&o));
    let png = dir.path().join("out.png");
    let o = scanlux(&[
        "render",
        FIG,
        "-o",
        png.to_str().unwrap(),
        "--tolerance",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--tolerance"));
    assert!(!png.exists());
}

#[test]
fn threads_one_and_two_write_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for shading in ["gouraud", "exact"] {
        for threads in ["1", "2"] {
            let p = dir.path().join(format!("{shading}{threads}.png"));
            let hdr = dir.path().join(format!("{shading}{threads}.exr"));
            let o = scanlux(&[
                "render",
                FIG,
                "-o",
                p.to_str().unwrap(),
                "--hdr",
                hdr.to_str().unwrap(),
                "--width",
                "96",
                "--height",
                "72",
                "--shading",
                shading,
                "--threads",
                threads,
            ]);
            assert!(o.status.success(), "{}", stderr(&o));
            outputs.push((std::fs::read(&p).unwrap(), std::fs::read(&hdr).unwrap()));
        }
    }
    assert!(
        outputs[0] == outputs[1],
        "gouraud differs between 1 and 2 threads"
    );
    assert!(
        outputs[2] == outputs[3],
        "exact differs between 1 and 2 threads"
    );
}

/// The fig7_6 lamps by hand: position, I(cos θ) (axis straight down), for
/// an independent check of `scanlux illuminance`.
/// A lamp: position and intensity as a function of cos θ.
type Lamp = ([f64; 3], Box<dyn Fn(f64) -> f64>);

fn fig_lamps() -> Vec<Lamp> {
    let table = |angles: Vec<f64>, rel: Vec<f64>, i0: f64| {
        move |c: f64| {
            let t = c.clamp(-1.0, 1.0).acos().to_degrees();
            for k in 0..angles.len() - 1 {
                if t >= angles[k] && t <= angles[k + 1] {
                    let f = (t - angles[k]) / (angles[k + 1] - angles[k]);
                    return i0 * (rel[k] + f * (rel[k + 1] - rel[k]));
                }
            }
            0.0
        }
    };
    let (ci, co) = (20f64.to_radians().cos(), 35f64.to_radians().cos());
    vec![
        ([0.75, 2.6, 0.5], Box::new(|c: f64| 200.0 * (1.0 + c) / 2.0)),
        (
            [2.25, 2.6, 0.5],
            Box::new(table(
                vec![0.0, 10.0, 20.0, 30.0],
                vec![1.0, 0.5, 0.1, 0.0],
                4000.0,
            )),
        ),
        (
            [3.75, 2.6, 0.5],
            Box::new(table(
                vec![0.0, 15.0, 30.0, 45.0, 55.0, 65.0],
                vec![0.85, 0.9, 1.0, 0.95, 0.6, 0.0],
                300.0,
            )),
        ),
        (
            [5.25, 2.6, 0.5],
            Box::new(move |c: f64| 900.0 * ((c - co) / (ci - co)).clamp(0.0, 1.0).powi(2)),
        ),
    ]
}

fn expected_lux(p: [f64; 3], n: [f64; 3]) -> Vec<f64> {
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    fig_lamps()
        .iter()
        .map(|(s, i)| {
            let d = [s[0] - p[0], s[1] - p[1], s[2] - p[2]];
            let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let cos_theta = d[1] / r; // axis (0, −1, 0) · (P − S) / r
            let cos_alpha = (n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / (len * r);
            if cos_alpha > 0.0 {
                i(cos_theta) * cos_alpha / (r * r)
            } else {
                0.0
            }
        })
        .collect()
}

/// Agreement with the hand formulas: the kernels are closed forms; the
/// tabulated curves interpolate linearly in θ via a cosine look-up table
/// whose deviation from exact θ interpolation is bounded far below this.
const PROBE_REL_TOL: f64 = 1e-9;

#[test]
fn illuminance_probes_match_the_formulas_per_light() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("p.csv");
    let probes = [
        ([2.25, 0.0, 0.5], [0.0, 1.0, 0.0]),
        ([3.0, 0.0, 2.0], [0.0, 2.0, 0.0]),
        ([2.25, 1.9, 0.0], [0.0, 0.0, 1.0]),
        ([5.25, 2.2, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 1.5, 1.0], [1.0, 0.0, 0.0]),
        ([3.0, 3.0, 1.0], [0.0, -1.0, 0.0]),
        // Facing away from every lamp: nothing arrives on its front side.
        ([3.0, 1.0, 2.0], [0.0, 0.0, 1.0]),
    ];
    let mut text = String::from("x,y,z,nx,ny,nz\n");
    for (p, n) in &probes {
        text += &format!("{},{},{},{},{},{}\n", p[0], p[1], p[2], n[0], n[1], n[2]);
    }
    std::fs::write(&csv, text).unwrap();
    let o = scanlux(&[
        "illuminance",
        FIG,
        "--points",
        csv.to_str().unwrap(),
        "--per-light",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    let mut lines = out.lines();
    assert_eq!(
        lines.next(),
        Some("x,y,z,nx,ny,nz,lux,light0,light1,light2,light3")
    );
    let mut rows = 0;
    for ((p, n), line) in probes.iter().zip(lines) {
        let f: Vec<f64> = line.split(',').map(|t| t.parse().unwrap()).collect();
        assert_eq!(&f[..3], p);
        assert_eq!(&f[3..6], n, "the normal is echoed as given");
        let want = expected_lux(*p, *n);
        let total: f64 = want.iter().sum();
        let close = |a: f64, b: f64| (a - b).abs() <= PROBE_REL_TOL * b.abs().max(1e-9);
        assert!(close(f[6], total), "{line}: lux {} vs {total}", f[6]);
        for l in 0..4 {
            assert!(
                close(f[7 + l], want[l]),
                "{line}: light{l} {} vs {}",
                f[7 + l],
                want[l]
            );
        }
        rows += 1;
    }
    assert_eq!(rows, probes.len());
}

#[test]
fn grid_summary_matches_the_formulas() {
    let o = scanlux(&[
        "illuminance",
        FIG,
        "--grid",
        "--origin",
        "0,0.8,4",
        "--edge-u",
        "6,0,0",
        "--edge-v",
        "0,0,-4",
        "--counts",
        "6,4",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let mut lux = Vec::new();
    for j in 0..4 {
        for i in 0..6 {
            let p = [0.5 + f64::from(i), 0.8, 4.0 - 0.5 - f64::from(j)];
            lux.push(expected_lux(p, [0.0, 1.0, 0.0]).iter().sum::<f64>());
        }
    }
    let min = lux.iter().copied().fold(f64::INFINITY, f64::min);
    let max = lux.iter().copied().fold(0.0, f64::max);
    let avg = lux.iter().sum::<f64>() / 24.0;
    let close = |k: &str, b: f64| {
        let a = s[k].as_f64().unwrap();
        assert!((a - b).abs() <= 1e-9 * b, "{k}: {a} vs {b}");
    };
    close("e_min", min);
    close("e_max", max);
    close("e_avg", avg);
    close("u0", min / avg);
    assert_eq!(s["points"].as_u64(), Some(24));
}

#[test]
fn bad_csv_row_is_an_error_with_its_row_number() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("p.csv");
    std::fs::write(&csv, "x,y,z,nx,ny,nz\n1,1,1,0,1,0\n1,1,oops,0,1,0\n").unwrap();
    let o = scanlux(&["illuminance", FIG, "--points", csv.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("row 2") && e.contains("oops") && e.contains("p.csv"),
        "{e}"
    );
    assert!(o.stdout.is_empty(), "no partial CSV on stdout");
}

#[test]
fn info_reports_the_lamps_with_their_flux() {
    let o = scanlux(&["info", FIG, "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["geometry"]["faces"].as_u64(), Some(5));
    let text = String::from_utf8(scanlux(&["info", FIG]).stdout).unwrap();
    // Closed-form fluxes: 2π·200 (eq. 7.6 curve) and the spot's
    // 2π·900·[(1 − cos 20°) + (cos 20° − cos 35°)/3].
    assert!(text.contains("1256.6 lm"), "{text}");
    assert!(text.contains("568.2 lm"), "{text}");
    let o = scanlux(&["info", "missing.toml"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("missing.toml") && e.lines().count() == 1, "{e}");
}

/// The "lights skipped" line of `render --stats`: (evaluations left out,
/// largest bound relative to the local total).
fn lights_skipped(stderr: &str) -> (u64, f64) {
    let line = stderr
        .lines()
        .find(|l| l.starts_with("lights skipped "))
        .unwrap_or_else(|| panic!("no lights-skipped line in\n{stderr}"));
    let words: Vec<&str> = line.split_whitespace().collect();
    let bound = words
        .iter()
        .position(|&w| w == "most")
        .and_then(|i| words.get(i + 1))
        .unwrap();
    (words[2].parse().unwrap(), bound.parse().unwrap())
}

#[test]
fn stats_say_what_light_selection_left_out_and_no_light_skip_leaves_out_nothing() {
    let room = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/room/scene.toml");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("room.png");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "render",
            room,
            "-o",
            out.to_str().unwrap(),
            "--width",
            "80",
            "--height",
            "60",
            "--shading",
            "exact",
            "--interreflection",
            "off",
            "--stats",
        ];
        args.extend_from_slice(extra);
        let o = scanlux(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        lights_skipped(&stderr(&o))
    };
    let (skipped, bound) = run(&[]);
    assert!(skipped > 0, "the room has lights behind its faces");
    assert!(
        bound <= scanlux_render::light_skip::EXACT_SKIP_RELATIVE,
        "{bound}"
    );
    assert_eq!(run(&["--no-light-skip"]), (0, 0.0));
}
