//! `scanlux bench`: one table from one run, a row per tolerance whose
//! measured max error is within that tolerance, and the error-time plot;
//! `--scaling`: time against pixels and against polygon count.

use std::process::Command;

const FIG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fig7_6/scene.toml"
);

/// Runs `scanlux bench` on the Fig 7.6 scene with `args`; its standard
/// output, after checking it succeeded.
fn bench(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .args(["bench", FIG])
        .args(args)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{}\n{out}",
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

#[test]
fn bench_prints_a_row_per_tolerance_within_it_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("err.png");
    let out = bench(&[
        "--width",
        "120",
        "--height",
        "90",
        "--repeat",
        "1",
        "--tolerances",
        "0.05,0.01",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert!(out.contains("cores available"), "{out}");
    assert!(out.lines().any(|l| l.starts_with("exact ")), "{out}");
    for tol in [0.05, 0.01] {
        let row = out
            .lines()
            .find(|l| l.starts_with(&format!("gouraud {tol} ")))
            .unwrap_or_else(|| panic!("no row for {tol}:\n{out}"));
        let cols: Vec<&str> = row.split_whitespace().collect();
        // gouraud TOL time vertices evaluations max rms speed worst_at
        assert_eq!(cols.len(), 9, "{row}");
        let (x, y) = cols[8].split_once(',').unwrap_or_else(|| panic!("{row}"));
        assert!(
            x.parse::<u32>().is_ok() && y.parse::<u32>().is_ok(),
            "{row}"
        );
        let max: f64 = cols[5].parse().unwrap();
        assert!(max <= tol && max > 0.0, "{row}");
        assert!(cols[3].parse::<u64>().unwrap() > 0, "{row}");
    }
    let png = std::fs::read(&plot).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
}

/// Half a unit in the last printed place of the scaling table's times (it
/// prints seconds with 5 decimals).
const TIME_PRINT_HALF_UNIT_S: f64 = 5e-6;

/// One parsed row of the scaling table.
struct ScalingRow {
    sweep: String,
    mode: String,
    size: (u64, u64),
    split: u64,
    pixels: u64,
    faces: u64,
    lights: u64,
    plan_s: f64,
    time_s: f64,
    evaluations: u64,
    vertices: Option<u64>,
    us_per_px: f64,
    ratio: f64,
}

fn parse_scaling_row(line: &str) -> ScalingRow {
    let c: Vec<&str> = line.split_whitespace().collect();
    // sweep mode size split pixels faces lights plan_s time_s evaluations vertices us_per_px ratio
    assert_eq!(c.len(), 13, "{line}");
    let (w, h) = c[2].split_once('x').expect("size WxH");
    let num = |s: &str| -> f64 { s.parse().unwrap_or_else(|_| panic!("{s:?} in {line}")) };
    ScalingRow {
        sweep: c[0].to_owned(),
        mode: c[1].to_owned(),
        size: (w.parse().unwrap(), h.parse().unwrap()),
        split: c[3].strip_prefix('x').expect("split xN").parse().unwrap(),
        pixels: c[4].parse().unwrap(),
        faces: c[5].parse().unwrap(),
        lights: c[6].parse().unwrap(),
        plan_s: num(c[7]),
        time_s: num(c[8]),
        evaluations: c[9].parse().unwrap(),
        vertices: (c[10] != "-").then(|| c[10].parse().unwrap()),
        us_per_px: num(c[11]),
        ratio: num(c[12].strip_suffix('x').expect("ratio Nx")),
    }
}

/// The rows of the scaling table in `out` (after its `sweep …` header).
fn scaling_table(out: &str) -> Vec<ScalingRow> {
    let header = out
        .lines()
        .position(|l| l.starts_with("sweep "))
        .unwrap_or_else(|| panic!("no scaling header:\n{out}"));
    out.lines()
        .skip(header + 1)
        .map(parse_scaling_row)
        .collect()
}

#[test]
fn bench_scaling_table_grows_pixels_and_faces_by_four_per_step() {
    let out = bench(&[
        "--width",
        "40",
        "--height",
        "32",
        "--repeat",
        "1",
        "--tolerances",
        "0.05",
        "--scaling",
    ]);
    // The settings line, then the header.
    assert!(
        out.lines()
            .any(|l| l.starts_with("scaling: median of 1 renders")),
        "{out}"
    );
    let rows = scaling_table(&out);
    // Two modes × (4 sizes + 4 splits + 3 light counts: fig7_6 has 4).
    assert_eq!(rows.len(), 22, "{out}");
    // fig7_6's room: 5 quadrilaterals.
    let base_faces = 5;
    for (sweep, mode) in [
        ("pixels", "exact"),
        ("pixels", "gouraud"),
        ("faces", "exact"),
        ("faces", "gouraud"),
    ] {
        let group: Vec<&ScalingRow> = rows
            .iter()
            .filter(|r| r.sweep == sweep && r.mode == mode)
            .collect();
        assert_eq!(group.len(), 4, "{sweep} {mode}:\n{out}");
        for (k, r) in group.iter().enumerate() {
            assert_eq!(r.pixels, r.size.0 * r.size.1, "{out}");
            assert!(r.time_s > 0.0 && r.time_s.is_finite(), "{out}");
            assert!(r.plan_s >= 0.0 && r.plan_s.is_finite(), "{out}");
            assert!(r.evaluations > 0, "{out}");
            assert_eq!(r.vertices.is_some(), mode == "gouraud", "{out}");
            // Time per pixel and ratio are what the printed times say, to
            // the rounding of the print (half a unit in the last place).
            let h = TIME_PRINT_HALF_UNIT_S;
            let us = |t: f64| t * 1e6 / r.pixels as f64;
            assert!(
                r.us_per_px >= us(r.time_s - h) - 5e-4 && r.us_per_px <= us(r.time_s + h) + 5e-4,
                "{out}"
            );
            let t0 = group[0].time_s;
            let lo = (r.time_s - h) / (t0 + h);
            let hi = (r.time_s + h) / (t0 - h).max(f64::MIN_POSITIVE);
            assert!(r.ratio >= lo - 0.005 && r.ratio <= hi + 0.005, "{out}");
            if sweep == "pixels" {
                // 1/4, 1/2, 1, 2 × 40×32, all faces.
                let s = [(10, 8), (20, 16), (40, 32), (80, 64)][k];
                assert_eq!(r.size, s, "{out}");
                assert_eq!((r.split, r.faces), (1, base_faces), "{out}");
            } else {
                assert_eq!(r.size, (40, 32), "{out}");
                assert_eq!(r.split, 4u64.pow(k as u32), "{out}");
                assert_eq!(r.faces, base_faces * r.split, "{out}");
            }
        }
        for w in group.windows(2) {
            if sweep == "pixels" {
                assert_eq!(w[1].pixels, 4 * w[0].pixels, "{out}");
                // Exact mode evaluates once per covered pixel and light.
                if mode == "exact" {
                    assert!(w[1].evaluations > 3 * w[0].evaluations, "{out}");
                }
            } else {
                assert_eq!(w[1].faces, 4 * w[0].faces, "{out}");
            }
        }
    }
    // The split scene is the same image: exact mode evaluates at the same
    // pixels whatever the polygon count.
    let exact_faces: Vec<u64> = rows
        .iter()
        .filter(|r| r.sweep == "faces" && r.mode == "exact")
        .map(|r| r.evaluations)
        .collect();
    assert!(exact_faces.iter().all(|&e| e == exact_faces[0]), "{out}");
    // The lights sweep: the first 1, 2 and 4 lights, same geometry and
    // image; exact mode evaluates every light at every covered pixel.
    for mode in ["exact", "gouraud"] {
        let group: Vec<&ScalingRow> = rows
            .iter()
            .filter(|r| r.sweep == "lights" && r.mode == mode)
            .collect();
        let lights: Vec<u64> = group.iter().map(|r| r.lights).collect();
        assert_eq!(lights, [1, 2, 4], "{out}");
        for r in &group {
            assert_eq!(
                (r.size, r.split, r.faces),
                ((40, 32), 1, base_faces),
                "{out}"
            );
            assert!(r.time_s > 0.0 && r.plan_s >= 0.0, "{out}");
            if mode == "exact" {
                assert_eq!(
                    r.evaluations * group[0].lights,
                    group[0].evaluations * r.lights,
                    "{out}"
                );
            }
        }
    }
    assert!(
        rows.iter()
            .filter(|r| r.sweep != "lights")
            .all(|r| r.lights == 4),
        "{out}"
    );
}

#[test]
fn bench_scaling_sweeps_picks_the_sweeps_and_refuses_unknown_ones() {
    let out = bench(&[
        "--width",
        "16",
        "--height",
        "12",
        "--repeat",
        "1",
        "--tolerances",
        "0.05",
        "--scaling",
        "--sweeps",
        "lights",
    ]);
    let rows = scaling_table(&out);
    let seen: Vec<(&str, &str, u64)> = rows
        .iter()
        .map(|r| (r.sweep.as_str(), r.mode.as_str(), r.lights))
        .collect();
    assert_eq!(
        seen,
        [
            ("lights", "exact", 1),
            ("lights", "exact", 2),
            ("lights", "exact", 4),
            ("lights", "gouraud", 1),
            ("lights", "gouraud", 2),
            ("lights", "gouraud", 4),
        ],
        "{out}"
    );
    let refused = |args: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
            .args(["bench", FIG, "--repeat", "1"])
            .args(args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let err = refused(&["--scaling", "--sweeps", "lights,light"]);
    assert!(
        err.contains("'light'") && err.contains("write one of pixels, faces, lights"),
        "{err}"
    );
    // Sweeps without the scaling table would do nothing: refused.
    let err = refused(&["--sweeps", "lights"]);
    assert!(err.contains("--scaling"), "{err}");
}

#[test]
fn bench_reports_its_peak_resident_memory() {
    let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .args(["bench", FIG, "--width", "16", "--height", "12"])
        .args(["--repeat", "1", "--tolerances", "0.05"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    let line = err
        .lines()
        .find(|l| l.starts_with("peak resident memory: "))
        .unwrap_or_else(|| panic!("no peak memory line:\n{err}"));
    if cfg!(target_os = "linux") {
        // A few MB at least (the binary and the scene), far below the budget.
        let mb: f64 = line["peak resident memory: ".len()..]
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(mb > 1.0 && mb < 4096.0, "{line}");
    }
}

/// `--interreflection on`: a row per interreflection tolerance after a
/// reference solved 4× tighter than the tightest; tighter solves refine
/// more, and each row's RMS error against the reference is within its
/// tolerance. `off` (the Fig 7.6 scene's own setting) prints no such table.
#[test]
fn bench_interreflection_prints_time_against_error() {
    let base = [
        "--width",
        "40",
        "--height",
        "30",
        "--repeat",
        "1",
        "--tolerances",
        "0.05",
    ];
    let out = bench(
        &[
            &base[..],
            &[
                "--interreflection",
                "on",
                "--indirect-tolerances",
                "0.2,0.1",
            ],
        ]
        .concat(),
    );
    let row = |tol: &str| -> Vec<String> {
        out.lines()
            .skip_while(|l| !l.starts_with("interreflection:"))
            .find(|l| l.split_whitespace().next() == Some(tol))
            .unwrap_or_else(|| panic!("no interreflection row {tol}:\n{out}"))
            .split_whitespace()
            .map(str::to_owned)
            .collect()
    };
    // tolerance solve_s render_s patches links rounds est_err max_rel rms_rel
    // links_per_patch us_per_nlogn
    let reference = row("0.025");
    assert_eq!(reference[7], "reference", "{reference:?}");
    let links = |r: &[String]| r[4].parse::<usize>().unwrap();
    let (loose, tight) = (row("0.2"), row("0.1"));
    assert!(links(&loose) > 0 && links(&loose) <= links(&tight), "{out}");
    assert!(links(&tight) <= links(&reference), "{out}");
    for (r, tol) in [(&loose, 0.2), (&tight, 0.1)] {
        assert_eq!(r.len(), 11, "{r:?}");
        let rms: f64 = r[8].parse().unwrap();
        assert!(rms.is_finite() && rms <= tol, "{r:?}");
        // The growth columns are the row's own counts and time.
        let (patches, links): (f64, f64) = (r[3].parse().unwrap(), r[4].parse().unwrap());
        let solve_s: f64 = r[1].parse().unwrap();
        let per_patch: f64 = r[9].parse().unwrap();
        assert!((per_patch - links / patches).abs() <= 0.005 + 1e-9, "{r:?}");
        let per_nlogn: f64 = r[10].parse().unwrap();
        let want = solve_s * 1e6 / (patches * patches.log2());
        // solve_s is printed to 1 ms: compare within that rounding.
        let slack = 0.0005 * 1e6 / (patches * patches.log2()) + 0.0005;
        assert!((per_nlogn - want).abs() <= slack, "{r:?}: {want}");
    }
    let off = bench(&base);
    assert!(!off.contains("interreflection:"), "{off}");
}

#[test]
fn bench_refuses_an_indirect_tolerance_of_one() {
    let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .args([
            "bench",
            FIG,
            "--interreflection",
            "on",
            "--indirect-tolerances",
            "0.1,1",
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--indirect-tolerances"), "{err}");
}
