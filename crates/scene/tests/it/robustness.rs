//! Mutated inputs never panic and never hang: byte-level edits of valid
//! TOML, OBJ, glTF, IES and LDT files are loaded under a watchdog.

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use proptest::prelude::*;
use scanlux_scene::Scene;
use scanlux_scene::ies::parse_ies;
use scanlux_scene::ldt::parse_ldt;

use crate::generate::{self, fixtures_dir};

/// A load of these small inputs takes well under a millisecond; a case that
/// has not finished after 20 s is looping (generous for a loaded 2-core CI).
const WATCHDOG: Duration = Duration::from_secs(20);

/// One edit of a byte string.
#[derive(Debug, Clone)]
enum Edit {
    Flip(usize, u8),
    Delete(usize, usize),
    Insert(usize, Vec<u8>),
    Truncate(usize),
    Duplicate(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    // Bytes that matter to the formats: digits, signs, separators, brackets.
    let interesting = prop::sample::select(b"0123456789-+.,eE \n\t[]{}=\"#/nanif".to_vec());
    prop_oneof![
        (
            any::<usize>(),
            prop_oneof![interesting.clone(), any::<u8>()]
        )
            .prop_map(|(i, b)| Edit::Flip(i, b)),
        (any::<usize>(), 1usize..40).prop_map(|(i, n)| Edit::Delete(i, n)),
        (any::<usize>(), prop::collection::vec(interesting, 1..12))
            .prop_map(|(i, v)| Edit::Insert(i, v)),
        any::<usize>().prop_map(Edit::Truncate),
        (any::<usize>(), 1usize..200).prop_map(|(i, n)| Edit::Duplicate(i, n)),
    ]
}

fn apply(base: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut b = base.to_vec();
    for e in edits {
        let len = b.len().max(1);
        match e {
            Edit::Flip(i, v) => {
                if !b.is_empty() {
                    let k = i % b.len();
                    b[k] = *v;
                }
            }
            Edit::Delete(i, n) => {
                let k = i % len;
                let end = (k + n).min(b.len());
                if k < end {
                    b.drain(k..end);
                }
            }
            Edit::Insert(i, v) => {
                let k = i % (b.len() + 1);
                b.splice(k..k, v.iter().copied());
            }
            Edit::Truncate(i) => b.truncate(i % len),
            Edit::Duplicate(i, n) => {
                let k = i % len;
                let end = (k + n).min(b.len());
                if k < end {
                    let piece = b[k..end].to_vec();
                    b.splice(k..k, piece);
                }
            }
        }
    }
    b
}

/// Runs `f` on another thread and fails if it panics or outlives the watchdog.
fn guarded<F: FnOnce() + Send + 'static>(what: &str, f: F) -> Result<(), TestCaseError> {
    let (tx, rx) = mpsc::channel();
    let handle = std::thread::spawn(move || {
        f();
        let _ = tx.send(());
    });
    match rx.recv_timeout(WATCHDOG) {
        Ok(()) => {
            handle
                .join()
                .map_err(|_| TestCaseError::fail(format!("{what} panicked")))?;
            Ok(())
        }
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            Err(TestCaseError::fail(format!("{what} panicked")))
        }
        Err(mpsc::RecvTimeoutError::Timeout) => Err(TestCaseError::fail(format!(
            "{what} did not finish in {WATCHDOG:?}"
        ))),
    }
}

fn read(p: PathBuf) -> Vec<u8> {
    std::fs::read(p).unwrap()
}

fn cases() -> ProptestConfig {
    ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(cases())]

    #[test]
    fn mutated_scene_toml_never_panics(edits in prop::collection::vec(edit(), 1..6), which in 0usize..3) {
        let base = [generate::BOX_ROOM_TOML, generate::DISTRIBUTIONS_TOML, generate::PHOTOMETRY_TOML][which];
        let bytes = apply(base.as_bytes(), &edits);
        guarded("scene TOML", move || {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            let _ = Scene::from_toml_str(&text, &fixtures_dir().join("mutated.toml"));
        })?;
    }

    #[test]
    fn mutated_ies_never_panics(edits in prop::collection::vec(edit(), 1..6), which in 0usize..3) {
        let name = ["downlight.ies", "wallwasher.ies", "batwing.ies"][which];
        let bytes = apply(&read(generate::assets_dir().join(name)), &edits);
        guarded("IES", move || {
            if let Ok(f) = parse_ies(Path::new("m.ies"), &bytes) {
                let _ = scanlux_scene::to_distribution(&f, 1.0);
            }
        })?;
    }

    #[test]
    fn mutated_ldt_never_panics(edits in prop::collection::vec(edit(), 1..6), which in 0usize..3) {
        let name = ["downlight.ldt", "wallwasher.ldt", "batwing.ldt"][which];
        let bytes = apply(&read(generate::assets_dir().join(name)), &edits);
        guarded("LDT", move || {
            if let Ok(f) = parse_ldt(Path::new("m.ldt"), &bytes) {
                let _ = scanlux_scene::to_distribution(&f, 1.0);
            }
        })?;
    }

    #[test]
    fn mutated_obj_and_gltf_never_panic(edits in prop::collection::vec(edit(), 1..6), which in 0usize..4) {
        // (geometry file, the file that is mutated): OBJ, glTF JSON, GLB
        // (header, chunk headers, JSON and BIN), and the glTF's .bin buffer.
        let (name, mutated) = [
            ("m.obj", "table_room.obj"),
            ("table_room.gltf", "table_room.gltf"),
            ("m.glb", "table_room.glb"),
            ("table_room.gltf", "table_room.bin"),
        ][which];
        let bytes = apply(&read(fixtures_dir().join(mutated)), &edits);
        guarded("geometry", move || {
            let d = tempfile::tempdir().unwrap();
            for f in ["rooms.mtl", "table_room.gltf", "table_room.bin"] {
                std::fs::copy(fixtures_dir().join(f), d.path().join(f)).unwrap();
            }
            let target = if mutated == "table_room.bin" { mutated } else { name };
            std::fs::write(d.path().join(target), &bytes).unwrap();
            let toml = format!("[scene]\ngeometry = \"{name}\"\n[[light]]\nkind = \"point\"\nposition = [1, 2, 1]\nintensity = 1.0\n");
            let _ = Scene::from_toml_str(&toml, &d.path().join("s.toml"));
        })?;
    }
}
