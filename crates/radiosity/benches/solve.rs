//! Solve time and link counts against the number of input faces, and the
//! cost of one gather point: a closed box with each wall split k×k, and a
//! furnished room (a 6 × 3 × 8 m room with table tops and a partition,
//! walls split k×k). Run: `cargo bench -p scanlux-radiosity --bench solve`.
//! The patch and link counts are printed before each group.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use scanlux_geom::DVec3;
use scanlux_radiosity::{Settings, solve};
use scanlux_visibility::Occluders;

#[path = "common/scenes.rs"]
mod scenes;

use scenes::{Lights, cases, floor_points, scene};

fn bench(c: &mut Criterion) {
    let settings = Settings::default();
    let cases = cases();
    let mut group = c.benchmark_group("solve");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    for (name, polys, lights) in &cases {
        let occ = Occluders::new(polys.clone());
        let direct = Lights {
            at: lights.clone(),
            occ: &occ,
        };
        let surfaces = scene(polys);
        let sol = solve(&surfaces, &occ, &direct, &settings, &|_, _| {}).unwrap();
        let s = sol.stats();
        eprintln!(
            "{name}: patches {} links {} (clear {}) rounds {} iterations {} est. error {:.4} | setup {:.3}s link {:.3}s refine {:.3}s iterate {:.3}s",
            s.patches,
            s.links,
            s.clear_links,
            s.rounds,
            s.iterations,
            s.estimated_error,
            s.seconds_setup,
            s.seconds_link,
            s.seconds_refine,
            s.seconds_iterate
        );
        group.bench_function(name.as_str(), |b| {
            b.iter(|| {
                solve(black_box(&surfaces), &occ, &direct, &settings, &|_, _| {})
                    .unwrap()
                    .stats()
                    .links
            })
        });
    }
    group.finish();

    // One gather point on the largest furnished room: a 32 × 32 grid on the
    // floor, per point.
    let (name, polys, lights) = cases.last().unwrap();
    let occ = Occluders::new(polys.clone());
    let direct = Lights {
        at: lights.clone(),
        occ: &occ,
    };
    let surfaces = scene(polys);
    let sol = solve(&surfaces, &occ, &direct, &settings, &|_, _| {}).unwrap();
    let floor = floor_points(polys);
    let mut group = c.benchmark_group("gather");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(4));
    group.bench_function(format!("{name}/1024_floor_points"), |b| {
        b.iter(|| {
            floor
                .iter()
                .map(|&(f, p)| sol.indirect(f, p, DVec3::Y)[1])
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
