//! `scanlux curve`: intensity-curve plots from scene lights and photometric files.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scanlux(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_scanlux"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("the scanlux binary runs")
}

#[test]
fn curve_plots_scene_lights_and_files_at_the_asked_size() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("curves.png");
    let o = scanlux(&[
        "curve",
        "assets/fig7_6/scene.toml",
        "assets/photometry/wallwasher.ies",
        "-o",
        out.to_str().unwrap(),
        "--width",
        "400",
        "--height",
        "300",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (400, 300));
}

#[test]
fn curve_of_a_non_point_light_is_a_clear_error_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("panel.png");
    // Light 1 of the room is the ceiling panel (an area source).
    let o = scanlux(&[
        "curve",
        "assets/room/scene.toml",
        "--light",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("light 1") && err.contains("only point lights"),
        "{err}"
    );
    assert!(!out.exists());
    // An index past the scene's lights names the count.
    let o = scanlux(&[
        "curve",
        "assets/room/scene.toml",
        "--light",
        "99",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());
}
