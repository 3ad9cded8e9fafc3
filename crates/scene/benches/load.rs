//! Load times of the shipped fixtures and photometric files.

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use scanlux_scene::ies::parse_ies;
use scanlux_scene::ldt::parse_ldt;
use scanlux_scene::{Scene, to_distribution};

fn dir(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn bench(c: &mut Criterion) {
    let ies = std::fs::read(dir("../../assets/photometry/wallwasher.ies")).unwrap();
    let ldt = std::fs::read(dir("../../assets/photometry/wallwasher.ldt")).unwrap();
    c.bench_function("parse_ies wallwasher (24×19)", |b| {
        b.iter(|| parse_ies(Path::new("w.ies"), &ies).unwrap())
    });
    c.bench_function("parse_ldt wallwasher (24×37)", |b| {
        b.iter(|| parse_ldt(Path::new("w.ldt"), &ldt).unwrap())
    });
    let parsed = parse_ies(Path::new("w.ies"), &ies).unwrap();
    c.bench_function("to_distribution wallwasher", |b| {
        b.iter(|| to_distribution(&parsed, 1.0).unwrap())
    });
    for name in [
        "box_room.toml",
        "table_room_obj.toml",
        "table_room_gltf.toml",
        "photometry.toml",
    ] {
        let path = dir("tests/fixtures").join(name);
        c.bench_function(&format!("Scene::load {name}"), |b| {
            b.iter(|| Scene::load(&path).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .sample_size(30);
    targets = bench
}
criterion_main!(benches);
