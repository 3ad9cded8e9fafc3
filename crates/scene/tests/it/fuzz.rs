//! Seeded mutation fuzzing of `Scene::load` over the shipped assets.
//!
//! The room (OBJ + MTL, glTF + .bin, its two scene files) and the six
//! photometric files (through a scene that uses all of them) are copied to
//! a temp dir; each case mutates one file with 1–3 edits (byte flips,
//! truncation, line duplication, a number replaced by 1e300, NaN, −0 or a
//! huge integer, a deleted token), loads the scene that reads it and
//! restores the file. No case may panic; every error must have a message
//! naming a file. Outcome classes and cases per second are printed.
//!
//! The run is bounded by a case count, not by time: [`DEFAULT_CASES`]
//! runs at about 100 cases/s in the test profile on the shared 2-core VM
//! (≈ 15 s); `SCANLUX_FUZZ_CASES=N` runs N (and `SCANLUX_FUZZ_SEED` picks
//! the seed, decimal or 0x-hex). Before the validating OBJ/MTL pass, 3000
//! cases found 40 panics (all tobj's MTL colour unwrap); 15,000 cases with
//! another seed find none now.

use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::Instant;

use scanlux_scene::Scene;

use crate::generate::crate_dir;

/// Cases run by default (see the module docs for the time it takes).
const DEFAULT_CASES: usize = 1500;

/// Default seed, so a failure reproduces.
const DEFAULT_SEED: u64 = 0x5ca1_1c5e_ed00_0016;

/// SplitMix64: a tiny, well-mixed PRNG (no dependency needed).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in 0..n (n > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Numbers that break parsers and arithmetic.
const HOSTILE_NUMBERS: &[&str] = &[
    "1e300",
    "-1e300",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "-0",
    "0",
    "1e-300",
    "99999999999999999999",
    "4294967296",
    "18446744073709551616",
    "-2147483649",
    "-1",
    "65537",
];

/// Bytes that matter to the formats.
const INTERESTING_BYTES: &[u8] = b"0123456789-+.,eE \n\t[]{}=\"#/:%nanif";

fn edit(rng: &mut Rng, b: &mut Vec<u8>) -> &'static str {
    match rng.below(6) {
        0 => {
            if !b.is_empty() {
                let k = rng.below(b.len());
                b[k] = if rng.below(2) == 0 {
                    INTERESTING_BYTES[rng.below(INTERESTING_BYTES.len())]
                } else {
                    rng.next() as u8
                };
            }
            "flip"
        }
        1 => {
            let k = rng.below(b.len() + 1);
            b.truncate(k);
            "truncate"
        }
        2 => {
            // Duplicate one line 1…64 times (or, rarely, 2000 times).
            let lines: Vec<usize> = std::iter::once(0)
                .chain(
                    b.iter()
                        .enumerate()
                        .filter(|(_, c)| **c == b'\n')
                        .map(|(i, _)| i + 1),
                )
                .collect();
            let s = lines[rng.below(lines.len())];
            let e = b[s..]
                .iter()
                .position(|c| *c == b'\n')
                .map_or(b.len(), |p| s + p + 1);
            let line = b[s..e].to_vec();
            let times = if rng.below(20) == 0 {
                2000
            } else {
                1 + rng.below(64)
            };
            let mut out = b[..e].to_vec();
            if !line.ends_with(b"\n") {
                out.push(b'\n');
            }
            for _ in 0..times {
                out.extend_from_slice(&line);
                if !line.ends_with(b"\n") {
                    out.push(b'\n');
                }
            }
            out.extend_from_slice(&b[e..]);
            *b = out;
            "duplicate line"
        }
        3 | 4 => {
            // Replace (3) or delete (4) one whitespace/comma-separated token
            // (numbers preferred for replacement).
            let tokens = token_spans(b);
            if tokens.is_empty() {
                return "no token";
            }
            let numeric: Vec<_> = tokens
                .iter()
                .filter(|(s, e)| b[*s..*e].iter().any(u8::is_ascii_digit))
                .copied()
                .collect();
            let replace = rng.below(5) < 3;
            let pool = if replace && !numeric.is_empty() {
                &numeric
            } else {
                &tokens
            };
            let (s, e) = pool[rng.below(pool.len())];
            if replace {
                let n = HOSTILE_NUMBERS[rng.below(HOSTILE_NUMBERS.len())];
                b.splice(s..e, n.bytes());
                "replace number"
            } else {
                b.drain(s..e);
                "delete token"
            }
        }
        _ => {
            // Insert a few interesting bytes.
            let k = rng.below(b.len() + 1);
            let n = 1 + rng.below(8);
            let ins: Vec<u8> = (0..n)
                .map(|_| INTERESTING_BYTES[rng.below(INTERESTING_BYTES.len())])
                .collect();
            b.splice(k..k, ins);
            "insert"
        }
    }
}

/// Byte ranges of tokens separated by ASCII whitespace, commas, brackets
/// and quotes.
fn token_spans(b: &[u8]) -> Vec<(usize, usize)> {
    let sep = |c: u8| c.is_ascii_whitespace() || b",[]{}\"=".contains(&c);
    let mut out = Vec::new();
    let mut start = None;
    for (i, &c) in b.iter().enumerate() {
        match (sep(c), start) {
            (true, Some(s)) => {
                out.push((s, i));
                start = None;
            }
            (false, None) => start = Some(i),
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, b.len()));
    }
    out
}

/// A scene that reads all six photometric assets.
const PHOTO_SCENE: &str = r#"[scene]
geometry = "room.obj"
[camera]
width = 64
height = 48
[[light]]
kind = "point"
position = [1, 2.5, 1]
distribution = { ies = "wallwasher.ies" }
[[light]]
kind = "point"
position = [2, 2.5, 1]
distribution = { ldt = "wallwasher.ldt" }
[[light]]
kind = "point"
position = [3, 2.5, 1]
distribution = { ies = "downlight.ies" }
[[light]]
kind = "point"
position = [1, 2.5, 2]
distribution = { ldt = "downlight.ldt" }
[[light]]
kind = "point"
position = [2, 2.5, 2]
distribution = { ies = "batwing.ies" }
[[light]]
kind = "point"
position = [3, 2.5, 2]
distribution = { ldt = "batwing.ldt" }
"#;

fn setup(dir: &Path) -> Vec<(String, &'static str)> {
    let assets = crate_dir().join("../../assets");
    for f in [
        "room.obj",
        "room.mtl",
        "room.gltf",
        "room.bin",
        "scene.toml",
        "scene_gltf.toml",
    ] {
        std::fs::copy(assets.join("room").join(f), dir.join(f)).unwrap();
    }
    let mut targets = vec![
        ("scene.toml".to_owned(), "scene.toml"),
        ("scene_gltf.toml".to_owned(), "scene_gltf.toml"),
        ("photo.toml".to_owned(), "photo.toml"),
        ("room.obj".to_owned(), "scene.toml"),
        ("room.mtl".to_owned(), "scene.toml"),
        ("room.gltf".to_owned(), "scene_gltf.toml"),
        ("room.bin".to_owned(), "scene_gltf.toml"),
    ];
    for lamp in ["wallwasher", "downlight", "batwing"] {
        for ext in ["ies", "ldt"] {
            let f = format!("{lamp}.{ext}");
            std::fs::copy(assets.join("photometry").join(&f), dir.join(&f)).unwrap();
            targets.push((f, "photo.toml"));
        }
    }
    std::fs::write(dir.join("photo.toml"), PHOTO_SCENE).unwrap();
    targets
}

fn env_number(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|v| {
        let v = v.trim();
        v.strip_prefix("0x")
            .map_or_else(|| v.parse().ok(), |h| u64::from_str_radix(h, 16).ok())
    })
}

/// The error's variant name from its Debug form (`Io`, `ObjLine`, …).
fn class(e: &scanlux_scene::SceneError) -> String {
    let d = format!("{e:?}");
    d.split([' ', '{', '(']).next().unwrap_or("?").to_owned()
}

#[test]
fn mutated_assets_never_panic_and_errors_name_a_file() {
    let cases = env_number("SCANLUX_FUZZ_CASES").map_or(DEFAULT_CASES, |n| n as usize);
    let mut rng = Rng(env_number("SCANLUX_FUZZ_SEED").unwrap_or(DEFAULT_SEED));
    let dir = tempfile::tempdir().unwrap();
    let targets = setup(dir.path());
    let dir_text = dir.path().display().to_string();
    let pristine: Vec<Vec<u8>> = targets
        .iter()
        .map(|(f, _)| std::fs::read(dir.path().join(f)).unwrap())
        .collect();
    // Every target loads before mutation.
    for (_, scene) in &targets {
        Scene::load(dir.path().join(scene)).unwrap();
    }
    let mut outcomes: BTreeMap<String, usize> = BTreeMap::new();
    let mut failures: Vec<String> = Vec::new();
    let mut slowest = (0.0, String::new());
    let start = Instant::now();
    for case in 0..cases {
        let t = rng.below(targets.len());
        let (file, scene) = &targets[t];
        let mut bytes = pristine[t].clone();
        let edits: Vec<&str> = (0..1 + rng.below(3))
            .map(|_| edit(&mut rng, &mut bytes))
            .collect();
        let path: PathBuf = dir.path().join(file);
        std::fs::write(&path, &bytes).unwrap();
        let what = format!("case {case}: {file} ({}) via {scene}", edits.join(", "));
        let t0 = Instant::now();
        let result = catch_unwind(AssertUnwindSafe(|| Scene::load(dir.path().join(scene))));
        let dt = t0.elapsed().as_secs_f64();
        if dt > slowest.0 {
            slowest = (dt, what.clone());
        }
        let key = match result {
            Err(_) => {
                failures.push(format!("{what}: PANIC"));
                let keep = dir.path().join(format!("panic-{case}-{file}"));
                std::fs::write(keep, &bytes).unwrap();
                "panic".to_owned()
            }
            Ok(Ok(_)) => "ok".to_owned(),
            Ok(Err(e)) => {
                let m = e.to_string();
                if m.trim().is_empty() || !m.contains(&dir_text) {
                    failures.push(format!("{what}: message names no file: {m:?}"));
                }
                class(&e)
            }
        };
        *outcomes.entry(key).or_default() += 1;
        std::fs::write(&path, &pristine[t]).unwrap();
    }
    let secs = start.elapsed().as_secs_f64();
    eprintln!(
        "fuzz: {cases} cases in {secs:.2} s ({:.0} cases/s); slowest {:.3} s ({})",
        cases as f64 / secs,
        slowest.0,
        slowest.1
    );
    for (k, n) in &outcomes {
        eprintln!("  {k:<24} {n}");
    }
    if !failures.is_empty() {
        // Keep the inputs for a look.
        let kept = dir.keep();
        panic!(
            "{} failing case(s) (inputs kept in {}):\n{}",
            failures.len(),
            kept.display(),
            failures.join("\n")
        );
    }
}
