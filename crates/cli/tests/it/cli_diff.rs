//! `scanlux diff` from the command line: metrics, thresholds, exit codes.

use std::path::Path;
use std::process::Command;

fn scanlux() -> Command {
    Command::new(env!("CARGO_BIN_EXE_scanlux"))
}

fn write_png(path: &Path, w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) {
    let mut img = image::RgbImage::new(w, h);
    for (x, y, p) in img.enumerate_pixels_mut() {
        *p = image::Rgb(f(x, y));
    }
    img.save(path).unwrap();
}

#[test]
fn equal_images_pass_and_report_zero() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.png");
    write_png(&a, 16, 8, |x, y| [(x * 16) as u8, (y * 30) as u8, 7]);
    let out = scanlux()
        .args([
            "diff",
            a.to_str().unwrap(),
            a.to_str().unwrap(),
            "--max-rmse",
            "0",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let s = String::from_utf8(out.stdout).unwrap();
    assert!(s.contains("rmse        0\n"), "{s}");
    assert!(s.contains("psnr_db     inf"), "{s}");
}

#[test]
fn thresholds_set_the_exit_status_and_heat_map_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
    write_png(&a, 16, 16, |_, _| [100, 100, 100]);
    // One pixel off by 255 in one channel: RMSE = 255/255 / sqrt(16·16·3).
    write_png(&b, 16, 16, |x, y| {
        if (x, y) == (3, 4) {
            [255, 100, 100]
        } else {
            [100, 100, 100]
        }
    });
    let heat = dir.path().join("heat.png");
    let run = |extra: &[&str]| {
        let mut c = scanlux();
        c.args(["diff", a.to_str().unwrap(), b.to_str().unwrap(), "--json"]);
        c.args(extra);
        c.output().unwrap()
    };
    let out = run(&["--max-rmse", "0.1", "--diff", heat.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rmse = (155.0f64 / 255.0).powi(2) / (16.0 * 16.0 * 3.0);
    assert!((report["rmse"].as_f64().unwrap() - rmse.sqrt()).abs() < 1e-12);
    assert_eq!(report["above_threshold"].as_u64(), Some(1));
    let h = image::open(&heat).unwrap();
    assert_eq!((h.width(), h.height()), (16, 16));

    let out = run(&["--max-rmse", "0.01"]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("rmse"));
    let out = run(&["--max-flip", "0"]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
}

#[test]
fn size_mismatch_and_missing_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
    write_png(&a, 4, 4, |_, _| [0, 0, 0]);
    write_png(&b, 4, 5, |_, _| [0, 0, 0]);
    let out = scanlux()
        .args(["diff", a.to_str().unwrap(), b.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("image sizes differ") && err.contains("4x5"),
        "{err}"
    );

    let out = scanlux()
        .args(["diff", a.to_str().unwrap(), "nope.png"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nope.png"));
    // Usage errors are errors too, with clap's message.
    let out = scanlux().args(["diff"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}
