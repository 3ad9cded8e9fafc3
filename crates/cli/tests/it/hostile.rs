//! Hostile input on the command line: each case runs `scanlux` under an
//! address-space limit and a time limit and must end with a clear exit 2
//! (bad input) or 0, never a panic (4), an abort or a kill. The cases are
//! the ones a mutation campaign found (issue 16).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const FIG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fig7_6/scene.toml"
);

/// Address space a case may use, KiB (`ulimit -v`): 4 GiB, the limit the
/// mutation campaign ran under. An allocation past it aborts the process,
/// which the test sees as a signal instead of exit 2.
const ADDRESS_SPACE_KIB: u64 = 4 << 20;

/// Wall-clock limit of a case. Generous for a loaded 2-core machine: every
/// case is refused before any rendering work, in well under a second.
const TIME_LIMIT: Duration = Duration::from_secs(60);

/// Runs scanlux with `args` under the limits; kills it at the time limit.
fn run_limited(args: &[&str]) -> Output {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {ADDRESS_SPACE_KIB}; exec \"$0\" \"$@\""))
        .arg(env!("CARGO_BIN_EXE_scanlux"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > TIME_LIMIT {
            child.kill().unwrap();
            panic!("scanlux {args:?} ran past {TIME_LIMIT:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Asserts a clear exit 2 whose one-line message contains `needle`.
fn refused(args: &[&str], needle: &str) {
    let o = run_limited(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "scanlux {args:?}: {err}");
    assert!(err.contains(needle), "scanlux {args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// A PNG to compare with itself.
const PNG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../assets/fig7_6/fig7_6.png"
);

/// `illuminance` on a horizontal grid over the Fig 7.6 room's floor at
/// 0.8 m (6 m × 4 m), before its counts or spacing.
const GRID: [&str; 9] = [
    "illuminance",
    FIG,
    "--grid",
    "--origin",
    "0,0.8,0",
    "--edge-u",
    "6,0,0",
    "--edge-v",
    "0,0,4",
];

fn tmp_path(dir: &Path, name: &str) -> String {
    dir.join(name).to_str().unwrap().to_owned()
}

#[test]
fn image_sizes_beyond_the_limits_are_refused_before_work() {
    let d = tempfile::tempdir().unwrap();
    let out = tmp_path(d.path(), "o.png");
    refused(
        &[
            "render",
            FIG,
            "-o",
            &out,
            "--width",
            "4294967295",
            "--height",
            "1",
        ],
        "--width: 4294967295: image sides must be between 1 and 65536",
    );
    refused(
        &["render", FIG, "-o", &out, "--width", "65537"],
        "between 1 and 65536",
    );
    refused(
        &[
            "render", FIG, "-o", &out, "--width", "20000", "--height", "20000",
        ],
        "raise the budget with --memory-budget",
    );
    // 16 × 16 samples hold one band of rows at a time (about 272 MB at
    // 640 × 480, within the default budget); a budget below that refuses.
    refused(
        &[
            "render",
            FIG,
            "-o",
            &out,
            "--samples",
            "16",
            "--memory-budget",
            "0.1",
        ],
        "with 16x16 samples each needs about",
    );
    assert!(!Path::new(&out).exists());
}

#[test]
fn grids_too_large_for_memory_are_refused() {
    let grid = GRID;
    refused(
        &[&grid[..], &["--spacing", "1e-6"]].concat(),
        "probes of 4 lights needs about",
    );
    refused(
        &[&grid[..], &["--spacing", "1e-12"]].concat(),
        "use a larger --spacing",
    );
    refused(
        &[&grid[..], &["--counts", "100000,100000"]].concat(),
        "10000000000 probes",
    );
}

#[test]
fn a_probe_file_that_never_ends_stops_at_the_cap() {
    // /dev/zero: one endless field of NUL bytes, stopped at the line cap
    // (it used to grow one CSV record to the 1 GiB file cap).
    refused(
        &["illuminance", FIG, "--points", "/dev/zero"],
        "a line is longer than 65536 bytes",
    );
}

#[test]
fn outputs_that_collide_or_are_directories_are_refused_and_nothing_is_replaced() {
    let d = tempfile::tempdir().unwrap();
    let out = tmp_path(d.path(), "out.png");
    std::fs::write(&out, b"old").unwrap();
    refused(
        &["render", FIG, "-o", &out, "--false-color", &out],
        "name the same file",
    );
    let dot = format!("{}/./out.png", d.path().display());
    refused(
        &["render", FIG, "-o", &out, "--false-color", &dot],
        "name the same file",
    );
    refused(&["render", FIG, "-o", FIG], "unknown image extension");
    let dir = tmp_path(d.path(), "sub.png");
    std::fs::create_dir(&dir).unwrap();
    refused(&["render", FIG, "-o", &dir], "is a directory");
    let hdr_dir = tmp_path(d.path(), "d.exr");
    std::fs::create_dir(&hdr_dir).unwrap();
    refused(
        &["render", FIG, "-o", &out, "--hdr", &hdr_dir],
        "is a directory",
    );
    assert_eq!(
        std::fs::read(&out).unwrap(),
        b"old",
        "the old image is untouched"
    );
}

/// A tile of fig7_6 at 8×6, then `edit` applied to its JSON header.
fn edited_tile(dir: &Path, name: &str, edit: impl Fn(&mut serde_json::Value)) -> PathBuf {
    let tile = dir.join("part.tile");
    if !tile.exists() {
        let o = run_limited(&[
            "render",
            FIG,
            "--width",
            "8",
            "--height",
            "6",
            "--tile",
            "0/2",
            "-o",
            tile.to_str().unwrap(),
            "--progress",
            "lines",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let bytes = std::fs::read(&tile).unwrap();
    let len = u64::from_le_bytes(bytes[12..20].try_into().unwrap()) as usize;
    let mut header: serde_json::Value = serde_json::from_slice(&bytes[20..20 + len]).unwrap();
    edit(&mut header);
    let h = serde_json::to_vec(&header).unwrap();
    let mut out = bytes[..12].to_vec();
    out.extend_from_slice(&(h.len() as u64).to_le_bytes());
    out.extend_from_slice(&h);
    out.extend_from_slice(&bytes[20 + len..]);
    let p = dir.join(name);
    std::fs::write(&p, out).unwrap();
    p
}

/// An edit of a tile's JSON header.
type HeaderEdit = fn(&mut serde_json::Value);

#[test]
fn tile_headers_are_validated_before_anything_is_allocated() {
    let d = tempfile::tempdir().unwrap();
    let out = tmp_path(d.path(), "out.png");
    let cases: [(&str, &str, HeaderEdit); 4] = [
        ("count0.tile", "garbled header: tile", |h| {
            h["tile"]["count"] = 0.into();
        }),
        ("many.tile", "garbled header: tile", |h| {
            h["tile"]["count"] = 4_294_967_295u64.into();
        }),
        ("wide.tile", "garbled header: image size", |h| {
            h["settings"]["width"] = 4_294_967_295u64.into();
            h["settings"]["height"] = 4_294_967_295u64.into();
        }),
        ("huge.tile", "assembling a 65536x65536 image", |h| {
            h["settings"]["width"] = 65_536.into();
            h["settings"]["height"] = 65_536.into();
        }),
    ];
    for (name, needle, edit) in cases {
        let t = edited_tile(d.path(), name, edit);
        refused(&["assemble", t.to_str().unwrap(), "-o", &out], needle);
    }
    let t = edited_tile(d.path(), "same.tile", |_| {});
    refused(
        &["assemble", t.to_str().unwrap(), "-o", t.to_str().unwrap()],
        "unknown image extension",
    );
}

#[test]
fn chart_sizes_beyond_the_limit_say_too_large() {
    let d = tempfile::tempdir().unwrap();
    let out = tmp_path(d.path(), "c.png");
    let o = run_limited(&["curve", FIG, "-o", &out, "--width", "100000"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("too large"), "{err}");
}

/// Numbers far from 1 in option errors print with an exponent (`1e300`,
/// `1e-9`), not as hundreds of digits (Rust's `{}` for f64 never uses one).
#[test]
fn option_errors_print_extreme_numbers_with_an_exponent() {
    let d = tempfile::tempdir().unwrap();
    let out = tmp_path(d.path(), "o.png");
    let fc = tmp_path(d.path(), "fc.png");
    let grid = GRID;
    let cases: [(Vec<&str>, &str); 9] = [
        (
            vec!["render", FIG, "-o", &out, "--tolerance", "1e300"],
            "not 1e300",
        ),
        (
            vec![
                "render",
                FIG,
                "-o",
                &out,
                "--interreflection",
                "on",
                "--indirect-tolerance",
                "1e300",
            ],
            "not 1e300",
        ),
        (
            vec!["render", FIG, "-o", &out, "--ambient=-1e300"],
            "not -1e300",
        ),
        (
            vec![
                "render",
                FIG,
                "-o",
                &out,
                "--false-color",
                &fc,
                "--scale-max=-1e300",
            ],
            "not -1e300",
        ),
        (
            vec!["bench", FIG, "--indirect-tolerances", "1e300"],
            "1e300 is not below 1",
        ),
        (
            vec!["render", FIG, "-o", &out, "--indirect-interpolation=-1e-3"],
            "--indirect-interpolation must be in [0, 1), not -0.001",
        ),
        (
            vec!["bench", FIG, "--indirect-interpolation", "1"],
            "--indirect-interpolation must be in [0, 1), not 1",
        ),
        (vec!["diff", PNG, PNG, "--threshold=-1e300"], "not -1e300"),
        (
            [&grid[..], &["--spacing", "1e-9"]].concat(),
            "spacing 1e-9 m",
        ),
    ];
    for (args, needle) in cases {
        let o = run_limited(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "scanlux {args:?}: {err}");
        assert!(err.contains(needle), "scanlux {args:?}: {err}");
        assert!(err.len() < 300, "scanlux {args:?}: {err}");
    }
}

/// A reader that has gone (`scanlux info … | head -1`): the commands that
/// print reports stop with success and no message, not with a panic
/// (`println!` panics on a closed pipe, which was exit 4, "internal
/// failure"). The pipe's read end is closed before the command starts, so
/// its first write fails every time.
#[test]
fn a_closed_stdout_pipe_ends_the_command_quietly() {
    let grid = [&GRID[..], &["--counts", "4,4"]].concat();
    let cases: [&[&str]; 3] = [&["info", FIG], &["diff", PNG, PNG], &grid];
    for args in cases {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let o = Command::new(env!("CARGO_BIN_EXE_scanlux"))
            .args(args)
            .stdout(writer)
            .stderr(Stdio::piped())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "scanlux {args:?}: {err}");
        assert!(
            !err.contains("panicked") && !err.contains("error"),
            "scanlux {args:?}: {err}"
        );
    }
}
