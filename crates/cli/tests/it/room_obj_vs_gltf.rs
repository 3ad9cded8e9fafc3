//! The furnished room shipped as OBJ (`scene.toml`) and as glTF
//! (`scene_gltf.toml`) must give the same image (issue 7 §3), and so must
//! the room as real tools rewrote it (`crates/scene/tests/corpus`), within
//! their quantization; judged by the `scanlux diff` command users would
//! run.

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
    let outs: Vec<PathBuf> = ["assets/room/scene.toml", "assets/room/scene_gltf.toml"]
        .iter()
        .enumerate()
        .map(|(k, scene)| {
            render_exact(
                &repo().join(scene),
                &dir.path().join(format!("{k}.png")),
                &[],
            )
        })
        .collect();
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

/// Bits per coordinate of gltfpack's default position quantization.
const GLTFPACK_BITS: u32 = 14;
/// Bits per coordinate of gltf-pipeline's Draco position quantization.
const DRACO_BITS: u32 = 11;
/// The Draco file's error may be this many times that of the OBJ snapped
/// to an 11-bit grid of our own: Draco's grid (per mesh, its own origin)
/// is not ours, so its pixels differ elsewhere, by the same kind of amount.
const QUANTIZED_RMSE_FACTOR: f64 = 2.0;

/// The room's OBJ text with every vertex snapped to a grid of
/// 2^`bits` − 1 steps over the largest side of its bounds, from the bounds'
/// minimum corner: what a quantizing exporter stores.
fn snapped_obj(bits: u32) -> String {
    let text = std::fs::read_to_string(repo().join("assets/room/room.obj")).unwrap();
    let verts: Vec<[f64; 3]> = text
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let lo: [f64; 3] = std::array::from_fn(|k| verts.iter().map(|v| v[k]).fold(f64::MAX, f64::min));
    let hi: [f64; 3] = std::array::from_fn(|k| verts.iter().map(|v| v[k]).fold(f64::MIN, f64::max));
    let side = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    let step = side / f64::from((1u32 << bits) - 1);
    let mut verts = verts.iter();
    text.lines()
        .map(|l| match l.strip_prefix("v ") {
            Some(_) => {
                let v = verts.next().unwrap();
                let q: Vec<String> = (0..3)
                    .map(|k| (((v[k] - lo[k]) / step).round() * step + lo[k]).to_string())
                    .collect();
                format!("v {}", q.join(" "))
            }
            None => l.to_owned(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Renders the room's scene file with `geometry` (a path) at 160x120,
/// exact, direct light only, into `dir`; returns the image. (Direct only:
/// these compare loaders; with interreflection a file whose faces come in
/// another order, gltfpack's, differs by a mean FLIP of 0.004, the solve's
/// sums and the indirect's interpolation taking them in that order.)
fn render_room_with(dir: &Path, name: &str, geometry: &Path) -> PathBuf {
    let toml = std::fs::read_to_string(repo().join("assets/room/scene.toml"))
        .unwrap()
        .replace(
            "geometry = \"room.obj\"",
            &format!("geometry = {:?}", geometry.to_str().unwrap()),
        );
    let scene = dir.join(format!("{name}.toml"));
    std::fs::write(&scene, toml).unwrap();
    render_exact(
        &scene,
        &dir.join(format!("{name}.png")),
        &["--interreflection", "off"],
    )
}

/// Renders `scene` at 160x120, exact mode, with `extra` options, to `out`;
/// returns `out`.
fn render_exact(scene: &Path, out: &Path, extra: &[&str]) -> PathBuf {
    let o = scanlux(
        &[
            &[
                "render",
                scene.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--width",
                "160",
                "--height",
                "120",
                "--shading",
                "exact",
            ][..],
            extra,
        ]
        .concat(),
    );
    assert!(
        o.status.success(),
        "{}: {}",
        scene.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    out.to_path_buf()
}

/// `scanlux diff a b --json`: (RMSE, mean FLIP).
fn diff(a: &Path, b: &Path) -> (f64, f64) {
    let o = scanlux(&["diff", a.to_str().unwrap(), b.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    (
        v["rmse"].as_f64().unwrap(),
        v["flip_mean"].as_f64().unwrap(),
    )
}

/// The corpus files render as the OBJ does: obj2gltf (f32 positions) and
/// gltfpack's files (14-bit positions; with meshopt compression; unpacked
/// by gltfpack itself) within the f32 thresholds above of, respectively,
/// the OBJ and the OBJ snapped to gltfpack's 14-bit grid (the quantized
/// files store exactly that grid, so what is left is the f32 rounding of
/// its dequantization; measured: byte-identical images). The Draco file
/// after `gltf-transform copy` (11-bit, its own per-mesh grid) within
/// `QUANTIZED_RMSE_FACTOR` times the RMSE between the OBJ and the OBJ
/// snapped to an 11-bit grid (measured 0.0027 against 0.0033).
#[test]
fn corpus_files_render_as_the_obj_within_their_quantization() {
    let dir = tempfile::tempdir().unwrap();
    let corpus = repo().join("crates/scene/tests/corpus");
    let obj = render_room_with(dir.path(), "obj", &repo().join("assets/room/room.obj"));
    let mut snapped = Vec::new();
    for bits in [GLTFPACK_BITS, DRACO_BITS] {
        let path = dir.path().join(format!("room_q{bits}.obj"));
        std::fs::write(&path, snapped_obj(bits)).unwrap();
        std::fs::copy(
            repo().join("assets/room/room.mtl"),
            dir.path().join("room.mtl"),
        )
        .unwrap();
        snapped.push(render_room_with(dir.path(), &format!("q{bits}"), &path));
    }
    let f32_close = |(rmse, flip): (f64, f64), what: &str| {
        assert!(
            rmse <= MAX_RMSE && flip <= MAX_FLIP,
            "{what}: rmse {rmse}, flip {flip}"
        );
    };
    let file =
        |name: &str| render_room_with(dir.path(), name, &corpus.join(format!("room_{name}.glb")));
    f32_close(diff(&obj, &file("obj2gltf")), "obj2gltf");
    for name in ["gltfpack", "gltfpack_cc", "meshopt_unpacked"] {
        f32_close(diff(&snapped[0], &file(name)), name);
    }
    let (grid_rmse, _) = diff(&obj, &snapped[1]);
    let (draco_rmse, _) = diff(&obj, &file("draco_copied"));
    println!("11-bit grid: rmse {grid_rmse}; Draco: rmse {draco_rmse}");
    assert!(grid_rmse > 0.0, "the 11-bit grid moved nothing");
    assert!(
        draco_rmse <= QUANTIZED_RMSE_FACTOR * grid_rmse,
        "Draco: rmse {draco_rmse} against {grid_rmse} for the 11-bit grid"
    );
}
