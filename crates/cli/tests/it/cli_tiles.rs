//! Tiles from the command line: every tile rendered in its own process,
//! assembled, gives the whole render's PNG and EXR byte for byte; bad tile
//! sets, the environment index and the exit codes.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};

const ROOM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/room/scene.toml");
const FIG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fig7_6/scene.toml"
);

/// Small frames keep the file fast in the dev profile; 48 rows split
/// unevenly into 7 bands (6 and 7 rows).
const SIZE: [&str; 4] = ["--width", "64", "--height", "48"];

fn scanlux() -> Command {
    Command::new(env!("CARGO_BIN_EXE_scanlux"))
}

fn run(args: &[&str]) -> Output {
    scanlux().args(args).output().unwrap()
}

/// `run` with a file-size limit of one 512-byte block and SIGXFSZ ignored
/// (an ignored disposition survives `exec`), so writes past it fail with
/// EFBIG instead of killing the process.
fn run_file_limited(args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg("trap '' XFSZ; ulimit -f 1; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_scanlux"))
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: Output) {
    assert!(o.status.success(), "{}", stderr(&o));
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Renders tiles `0/n .. n-1/n` of `scene`, each in its own process (all
/// started before any is waited for, as farm nodes would run), into `dir`.
fn render_tiles(scene: &str, opts: &[&str], n: u32, dir: &Path) -> Vec<PathBuf> {
    let children: Vec<(PathBuf, Child)> = (0..n)
        .map(|i| {
            let out = dir.join(format!("part-{i}-of-{n}.tile"));
            let child = scanlux()
                .args([
                    "render",
                    scene,
                    "-o",
                    s(&out),
                    "--tile",
                    &format!("{i}/{n}"),
                ])
                .args(opts)
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            (out, child)
        })
        .collect();
    children
        .into_iter()
        .map(|(out, child)| {
            ok(child.wait_with_output().unwrap());
            out
        })
        .collect()
}

fn assemble(tiles: &[PathBuf], extra: &[&str]) -> Output {
    scanlux()
        .arg("assemble")
        .args(tiles)
        .args(extra)
        .output()
        .unwrap()
}

/// The whole render's PNG and EXR, then N tiles assembled, for each N.
fn check_identical(scene: &str, opts: &[&str], counts: &[u32]) {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (png, exr) = (d.join("whole.png"), d.join("whole.exr"));
    ok(run(&[
        &["render", scene, "-o", s(&png), "--hdr", s(&exr)],
        opts,
    ]
    .concat()));
    let (png, exr) = (std::fs::read(png).unwrap(), std::fs::read(exr).unwrap());
    for &n in counts {
        let sub = d.join(format!("n{n}"));
        std::fs::create_dir(&sub).unwrap();
        let tiles = render_tiles(scene, opts, n, &sub);
        let (apng, aexr) = (sub.join("a.png"), sub.join("a.exr"));
        ok(assemble(&tiles, &["-o", s(&apng), "--hdr", s(&aexr)]));
        assert!(
            std::fs::read(&apng).unwrap() == png,
            "{scene} {opts:?}: PNG of {n} tiles differs from the whole render"
        );
        assert!(
            std::fs::read(&aexr).unwrap() == exr,
            "{scene} {opts:?}: EXR of {n} tiles differs from the whole render"
        );
    }
}

#[test]
fn tiles_assemble_to_the_whole_render_byte_for_byte_in_both_modes() {
    let counts = [1, 2, 3, 7];
    // The room: tube, area and point sources, shadows, auto exposure;
    // direct light here (every tile solves the interreflection: once below).
    // Tolerance 0.05 keeps the dev-profile subdivision quick.
    let direct = ["--interreflection", "off"];
    let room_gouraud = [
        &SIZE[..],
        &direct,
        &["--shading", "gouraud", "--tolerance", "0.05"],
    ]
    .concat();
    check_identical(ROOM, &room_gouraud, &counts);
    let room_exact = [&SIZE[..], &direct, &["--shading", "exact"]].concat();
    check_identical(ROOM, &room_exact, &counts);
    // With the room's interreflection, its indirect light interpolated on
    // the image's grid of blocks: three bands whose edges cut blocks.
    let room_bounced = [&SIZE[..], &["--shading", "exact"]].concat();
    check_identical(ROOM, &room_bounced, &[3]);
    let fig_gouraud = [&SIZE[..], &["--shading", "gouraud"]].concat();
    check_identical(FIG, &fig_gouraud, &counts);
}

#[test]
fn supersampled_tiles_and_pixel_bounds_tiles_assemble_too() {
    // --samples 2: bounds are output pixels, each tile shades its sample rows.
    let opts = [&SIZE[..], &["--samples", "2"]].concat();
    check_identical(FIG, &opts, &[3]);
    let opts = [&SIZE[..], &["--samples", "2", "--shading", "exact"]].concat();
    check_identical(FIG, &opts, &[7]);

    // Four rectangles of --pixel-bounds, with the false-colour map as well.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let common = [&SIZE[..], &["--shading", "exact"]].concat();
    let (png, exr, fc) = (d.join("w.png"), d.join("w.exr"), d.join("w_fc.png"));
    ok(run(&[
        &["render", FIG, "-o", s(&png), "--hdr", s(&exr)],
        &["--false-color", s(&fc), "--isolux", "4"][..],
        &common,
    ]
    .concat()));
    let mut tiles = Vec::new();
    for (k, b) in ["0,40,0,20", "40,64,0,20", "0,13,20,48", "13,64,20,48"]
        .iter()
        .enumerate()
    {
        let t = d.join(format!("r{k}.tile"));
        ok(run(&[
            &["render", FIG, "-o", s(&t), "--pixel-bounds", b],
            &common[..],
        ]
        .concat()));
        tiles.push(t);
    }
    let (apng, aexr, afc) = (d.join("a.png"), d.join("a.exr"), d.join("a_fc.png"));
    ok(assemble(
        &tiles,
        &[
            "-o",
            s(&apng),
            "--hdr",
            s(&aexr),
            "--false-color",
            s(&afc),
            "--isolux",
            "4",
        ],
    ));
    for (a, b) in [(&png, &apng), (&exr, &aexr), (&fc, &afc)] {
        assert!(
            std::fs::read(a).unwrap() == std::fs::read(b).unwrap(),
            "{} differs from {}",
            b.display(),
            a.display()
        );
    }
    // Three of the four: the gap is named.
    let o = assemble(&tiles[..3], &["-o", s(&d.join("x.png"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("pixels are in no tile, the first at (13, 20)"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn missing_doubled_and_foreign_tiles_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let opts = [&SIZE[..], &["--shading", "exact"]].concat();
    let tiles = render_tiles(FIG, &opts, 7, d);
    let out = d.join("out.png");
    let fails = |tiles: &[PathBuf], expect: &str| {
        let o = assemble(tiles, &["-o", s(&out)]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(expect), "expected {expect:?} in: {e}");
        assert_eq!(e.lines().count(), 1, "one message: {e}");
        assert!(!out.exists(), "no output for a bad tile set");
    };
    let mut missing = tiles.clone();
    missing.remove(3);
    fails(&missing, "error: tile 3/7 missing");
    let copy = d.join("copy.tile");
    std::fs::copy(&tiles[2], &copy).unwrap();
    let mut doubled = tiles.clone();
    doubled.push(copy.clone());
    fails(
        &doubled,
        &format!(
            "tiles {} and {} both hold 2/7",
            tiles[2].display(),
            copy.display()
        ),
    );

    // Another scene: the room's tile 5/7 at the same size and settings.
    let other = d.join("room");
    std::fs::create_dir(&other).unwrap();
    // (Direct light, as Fig 7.6: the settings match, only the scene differs.)
    let room_opts = [&opts[..], &["--interreflection", "off"]].concat();
    let room_tiles = render_tiles(ROOM, &room_opts, 7, &other);
    let mut foreign = tiles.clone();
    foreign[5] = room_tiles[5].clone();
    fails(
        &foreign,
        &format!("{} is from another scene (hash ", room_tiles[5].display()),
    );

    // The same scene with other settings (ambient), and another tile count.
    let amb = d.join("amb.tile");
    ok(run(&[
        &[
            "render",
            FIG,
            "-o",
            s(&amb),
            "--tile",
            "1/7",
            "--ambient",
            "7",
        ],
        &opts[..],
    ]
    .concat()));
    let mut foreign = tiles.clone();
    foreign[1] = amb.clone();
    fails(
        &foreign,
        &format!("{} was rendered with other settings than", amb.display()),
    );
    fails(&foreign, "(ambient 7.0 vs ");
    let eighth = d.join("eighth.tile");
    ok(run(&[
        &["render", FIG, "-o", s(&eighth), "--tile", "1/8"],
        &opts[..],
    ]
    .concat()));
    let mut wrong_n = tiles.clone();
    wrong_n[1] = eighth;
    fails(&wrong_n, "is tile 1/8 but");

    // A truncated tile: an error naming the file.
    let cut = d.join("cut.tile");
    let bytes = std::fs::read(&tiles[0]).unwrap();
    std::fs::write(&cut, &bytes[..bytes.len() - 10]).unwrap();
    let mut truncated = tiles.clone();
    truncated[0] = cut.clone();
    fails(&truncated, &format!("{}: truncated", cut.display()));
}

#[test]
fn the_tile_index_comes_from_the_environment_or_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let opts = [&SIZE[..], &["--shading", "exact"]].concat();
    let whole = d.join("whole.png");
    ok(run(&[&["render", FIG, "-o", s(&whole)], &opts[..]].concat()));
    let env_render = |var: &str, value: Option<&str>, extra: &[&str], out: &Path| {
        let mut c = scanlux();
        c.args(["render", FIG, "-o", s(out), "--tiles", "3"])
            .args(["--tile-index-from-env", var])
            .args(extra)
            .args(&opts)
            .env_remove(var);
        if let Some(v) = value {
            c.env(var, v);
        }
        c.output().unwrap()
    };
    // Kubernetes style (0-based) and Slurm `--array=1-3` style (base 1).
    let mut tiles = Vec::new();
    for i in 0..3 {
        let t = d.join(format!("k{i}.tile"));
        ok(env_render(
            "JOB_COMPLETION_INDEX",
            Some(&i.to_string()),
            &[],
            &t,
        ));
        tiles.push(t);
    }
    let a = d.join("a.png");
    ok(assemble(&tiles, &["-o", s(&a)]));
    assert!(std::fs::read(&a).unwrap() == std::fs::read(&whole).unwrap());
    let mut slurm = Vec::new();
    for i in 1..=3 {
        let t = d.join(format!("s{i}.tile"));
        let v = i.to_string();
        ok(env_render(
            "SLURM_ARRAY_TASK_ID",
            Some(&v),
            &["--tile-index-base", "1", "--threads", "1"],
            &t,
        ));
        slurm.push(t);
    }
    // The same tiles, byte for byte, as the 0-based ones (rendered with
    // the default threads; these with one).
    for (k, s) in tiles.iter().zip(&slurm) {
        assert!(std::fs::read(k).unwrap() == std::fs::read(s).unwrap());
    }

    let out = d.join("e.tile");
    for (value, extra, expect) in [
        (
            None,
            &[][..],
            "--tile-index-from-env SLURM_ARRAY_TASK_ID: the variable SLURM_ARRAY_TASK_ID is not set",
        ),
        (
            Some("two"),
            &[][..],
            "SLURM_ARRAY_TASK_ID=\"two\" is not a whole number",
        ),
        (Some("3"), &[][..], "SLURM_ARRAY_TASK_ID=3 is outside 0..=2"),
        (
            Some("0"),
            &["--tile-index-base", "1"][..],
            "SLURM_ARRAY_TASK_ID=0 is outside 1..=3",
        ),
    ] {
        let o = env_render("SLURM_ARRAY_TASK_ID", value, extra, &out);
        assert_eq!(o.status.code(), Some(2), "{value:?}");
        let e = stderr(&o);
        assert!(e.contains(expect), "expected {expect:?} in: {e}");
        assert!(!out.exists());
    }
    // --tiles without the variable's name is a usage error.
    let o = run(&[&["render", FIG, "-o", s(&out), "--tiles", "3"], &opts[..]].concat());
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn exit_codes_tell_bad_input_from_a_failed_render() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let opts = [&SIZE[..], &["--shading", "exact"]].concat();
    // Bad input, found before rendering: 2.
    for (args, expect) in [
        (
            vec!["render", FIG, "-o", "no/such/dir/out.png"],
            "the directory no/such/dir does not exist",
        ),
        (
            vec!["render", FIG, "-o", "out.png", "--tile", "0/2"],
            "a tile's file name must end in .tile",
        ),
        (
            vec!["render", FIG, "-o", "t.tile", "--tile", "2/2"],
            "tiles are numbered 0 to 1",
        ),
        (
            vec!["render", FIG, "-o", "t.tile", "--tile", "0/49"],
            "between 1 and the image height 48",
        ),
        (
            vec!["render", FIG, "-o", "t.tile", "--pixel-bounds", "0,65,0,1"],
            "--pixel-bounds",
        ),
        (
            vec![
                "render", FIG, "-o", "t.tile", "--tile", "0/2", "--hdr", "a.exr",
            ],
            "written by `scanlux assemble`",
        ),
        (
            vec!["assemble", "no/such.tile", "-o", "out.png"],
            "no/such.tile",
        ),
    ] {
        let size: &[&str] = if args[0] == "render" { &opts } else { &[] };
        let o = run(&[&args[..], size].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(expect), "{args:?}: {}", stderr(&o));
    }
    // A directory where the output should go is bad input, said up front.
    let taken = d.join("taken.png");
    std::fs::create_dir(&taken).unwrap();
    let o = run(&[&["render", FIG, "-o", s(&taken)], &opts[..]].concat());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("is a directory"), "{}", stderr(&o));
    // A failed render: the input is fine, writing the output fails (a
    // file-size limit of 512 bytes, its signal ignored so that the write
    // returns an error): 3, and nothing else is left.
    let out = d.join("out.png");
    let o = run_file_limited(&[&["render", FIG, "-o", s(&out)], &opts[..]].concat());
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).starts_with("error: render failed, output not written: "));
    let tile_out = d.join("out.tile");
    let o = run_file_limited(
        &[
            &["render", FIG, "-o", s(&tile_out), "--tile", "0/1"],
            &opts[..],
        ]
        .concat(),
    );
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    let t = d.join("t.tile");
    ok(run(&[
        &["render", FIG, "-o", s(&t), "--tile", "0/1"],
        &opts[..],
    ]
    .concat()));
    let o = run_file_limited(&["assemble", s(&t), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(!out.exists() && !tile_out.exists());
    let names: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(
        names.iter().all(|n| !n.contains("partial")),
        "no temporaries: {names:?}"
    );
}

#[test]
fn progress_lines_are_machine_readable() {
    let dir = tempfile::tempdir().unwrap();
    let t = dir.path().join("t.tile");
    let o = run(&[
        &[
            "render",
            FIG,
            "-o",
            s(&t),
            "--tile",
            "1/3",
            "--progress=lines",
        ],
        &SIZE[..],
    ]
    .concat());
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    let lines: Vec<&str> = e.lines().collect();
    assert!(
        lines.iter().all(|l| l.starts_with("progress stage=")),
        "{e}"
    );
    let stages: Vec<&str> = lines
        .iter()
        .filter(|l| !l.contains(" done="))
        .map(|l| &l["progress stage=".len()..])
        .collect();
    assert_eq!(
        stages,
        [
            "loading",
            "shadows",
            "subdividing",
            "rasterising",
            "shading",
            "writing",
            "done"
        ]
    );
    // Band 1/3 of 48 rows is 16 rows; the last count line says so.
    let counts: Vec<(u64, u64)> = lines
        .iter()
        .filter_map(|l| {
            let rest = l.strip_prefix("progress stage=shading done=")?;
            let (done, total) = rest.split_once(" total=")?;
            Some((done.parse().unwrap(), total.parse().unwrap()))
        })
        .collect();
    assert_eq!(counts.last(), Some(&(16, 16)), "{e}");
    assert!(counts.windows(2).all(|w| w[0].0 < w[1].0), "{e}");
}
