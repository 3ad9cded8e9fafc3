//! The furnished room shipped as OBJ (`scene.toml`) and as glTF
//! (`scene_gltf.toml`) must give the same image (issue 7 §3), judged by the
//! `scanlux diff` command users would run.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Largest RMSE (sRGB code units in [0, 1]) between the two renders: one
/// 8-bit step. The two files describe the same scene; only the glTF's f32
/// storage of positions and cone angles (rounding near 1e-7) differs.
const MAX_RMSE: f64 = 1.0 / 255.0;
/// Largest mean FLIP error: far below a visible difference.
const MAX_FLIP: f64 = 0.001;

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
fn room_renders_the_same_from_obj_and_gltf() {
    let dir = tempfile::tempdir().unwrap();
    let mut outs = Vec::new();
    for scene in ["assets/room/scene.toml", "assets/room/scene_gltf.toml"] {
        let out = dir.path().join(format!("{}.png", outs.len()));
        let o = scanlux(&[
            "render",
            scene,
            "-o",
            out.to_str().unwrap(),
            "--width",
            "160",
            "--height",
            "120",
            "--shading",
            "exact",
        ]);
        assert!(
            o.status.success(),
            "{scene}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        outs.push(out);
    }
    let o = scanlux(&[
        "diff",
        outs[0].to_str().unwrap(),
        outs[1].to_str().unwrap(),
        "--max-rmse",
        &MAX_RMSE.to_string(),
        "--max-flip",
        &MAX_FLIP.to_string(),
    ]);
    assert!(
        o.status.success(),
        "OBJ and glTF rooms differ:\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}
