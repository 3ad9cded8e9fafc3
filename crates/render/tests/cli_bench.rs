//! `scanlux bench`: one table from one run, a row per tolerance whose
//! measured max error is within that tolerance, and the error-time plot.

use std::process::Command;

const FIG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fig7_6/scene.toml"
);

#[test]
fn bench_prints_a_row_per_tolerance_within_it_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("err.png");
    let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .args([
            "bench", FIG, "--width", "120", "--height", "90", "--repeat", "1",
        ])
        .args([
            "--tolerances",
            "0.05,0.01",
            "--plot",
            plot.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{}\n{out}",
        String::from_utf8_lossy(&o.stderr)
    );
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
