//! Shadow queries per second against scene size, BVH vs brute force, and a
//! room with clutter (point, linear and area sources; unplanned vs planned).
//!
//! Point queries: N random triangles fill the unit cube with edge length
//! ∝ 1/√N, so the total occluder area — and the chance that a segment is
//! blocked — stays the same while N grows. Linear and area queries: a world
//! that grows with N at fixed occluder density (see [`world`]), since the
//! exact interval and polygon work is proportional to the occluders that
//! really cross the light triangle or pyramid. Run with
//! `cargo bench -p scanlux-visibility --bench shadow_queries`.

#[path = "../tests/it/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Duration;

use common::{Rng, normal_of, point_on, random_triangle, room};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use scanlux_geom::DVec3;
use scanlux_visibility::{Acceleration, Occluders, SourceGeometry, SourcePlan};

/// Queries per measured iteration.
const QUERIES: usize = 64;
/// Receivers (uniform over faces) for the room's culling statistics.
const STATS_RECEIVERS: usize = 4096;

fn soup(n: usize, seed: u64) -> Vec<Vec<DVec3>> {
    let mut rng = Rng::new(seed);
    let size = 1.0 / (n as f64).sqrt();
    (0..n)
        .map(|_| random_triangle(&mut rng, DVec3::ZERO, DVec3::ONE, 0.5 * size, size))
        .collect()
}

fn segments(seed: u64) -> Vec<(DVec3, DVec3)> {
    let mut rng = Rng::new(seed);
    (0..QUERIES)
        .map(|_| {
            let p = rng.vec_in(DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.05, 1.0));
            let s = rng.vec_in(DVec3::new(0.0, 0.95, 0.0), DVec3::new(1.0, 1.0, 1.0));
            (p, s)
        })
        .collect()
}

fn scene_size(c: &mut Criterion) {
    let queries = segments(7);
    let mut group = c.benchmark_group("point_shadow_vs_size");
    group.throughput(Throughput::Elements(QUERIES as u64));
    for n in [100usize, 1_000, 10_000, 100_000] {
        let polys = soup(n, n as u64);
        for accel in [Acceleration::Bvh, Acceleration::BruteForce] {
            let occ = Occluders::with_acceleration(polys.clone(), accel);
            let blocked = queries
                .iter()
                .filter(|(p, s)| !occ.point_visible(*p, DVec3::Y, *s, None))
                .count();
            eprintln!("N = {n}: {blocked}/{QUERIES} segments blocked");
            group.bench_with_input(BenchmarkId::new(format!("{accel:?}"), n), &occ, |b, occ| {
                b.iter(|| {
                    queries
                        .iter()
                        .filter(|(p, s)| occ.point_visible(*p, DVec3::Y, *s, None))
                        .count()
                })
            });
        }
    }
    group.finish();
}

/// N triangles of fixed size (0.05–0.3 m) at heights 0.2–1.8 m over a floor
/// that grows with N (25 per m²), like a building with more rooms: a query
/// near P meets the same number of occluders whatever N is.
fn world(n: usize, seed: u64) -> (Vec<Vec<DVec3>>, f64) {
    let mut rng = Rng::new(seed);
    let side = (n as f64 / 25.0).sqrt();
    let polys = (0..n)
        .map(|_| {
            random_triangle(
                &mut rng,
                DVec3::new(0.0, 0.2, 0.0),
                DVec3::new(side, 1.8, side),
                0.05,
                0.3,
            )
        })
        .collect();
    (polys, side)
}

fn growing_world(c: &mut Criterion) {
    for kind in ["linear", "area"] {
        let mut group = c.benchmark_group(format!("{kind}_shadow_vs_size"));
        group.throughput(Throughput::Elements(QUERIES as u64));
        for n in [100usize, 1_000, 10_000, 100_000] {
            let (polys, side) = world(n, n as u64 + 1);
            let mut rng = Rng::new(3);
            let receivers: Vec<DVec3> = (0..QUERIES)
                .map(|_| {
                    let m = 0.5f64.min(side / 4.0);
                    rng.vec_in(DVec3::new(m, 0.0, m), DVec3::new(side - m, 0.0, side - m))
                })
                .collect();
            for accel in [Acceleration::Bvh, Acceleration::BruteForce] {
                let occ = Occluders::with_acceleration(polys.clone(), accel);
                let source = |p: DVec3| match kind {
                    "linear" => SourceGeometry::Linear {
                        a: p + DVec3::new(-0.8, 2.0, -0.2),
                        b: p + DVec3::new(0.8, 2.0, 0.2),
                    },
                    _ => SourceGeometry::Area(vec![
                        p + DVec3::new(-0.5, 2.0, -0.5),
                        p + DVec3::new(0.5, 2.0, -0.5),
                        p + DVec3::new(0.5, 2.0, 0.5),
                        p + DVec3::new(-0.5, 2.0, 0.5),
                    ]),
                };
                let sources: Vec<SourceGeometry> = receivers.iter().map(|&p| source(p)).collect();
                if accel == Acceleration::Bvh {
                    let dark = receivers
                        .iter()
                        .zip(&sources)
                        .filter(|(p, s)| occ.visible_part(**p, DVec3::Y, s, None).is_dark())
                        .count();
                    eprintln!("{kind}, N = {n}: {dark}/{QUERIES} receivers in umbra");
                }
                group.bench_with_input(
                    BenchmarkId::new(format!("{accel:?}"), n),
                    &occ,
                    |bench, occ| {
                        bench.iter(|| {
                            for (p, s) in receivers.iter().zip(&sources) {
                                black_box(occ.visible_part(*p, DVec3::Y, s, None));
                            }
                        })
                    },
                );
            }
        }
        group.finish();
    }
}

fn room_with_clutter(c: &mut Criterion) {
    let mut rng = Rng::new(11);
    let faces = room(&mut rng, DVec3::new(10.0, 3.0, 8.0), 0.5, 60);
    let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
    let receivers: Vec<(u32, DVec3)> = (0..QUERIES)
        .map(|_| {
            let f = (rng.next_u64() as usize % faces.len()) as u32;
            (f, point_on(&mut rng, &faces[f as usize]))
        })
        .collect();
    let sources = [
        ("point", SourceGeometry::Point(DVec3::new(5.0, 2.8, 4.0))),
        (
            "linear",
            SourceGeometry::Linear {
                a: DVec3::new(2.0, 2.85, 4.0),
                b: DVec3::new(8.0, 2.85, 4.2),
            },
        ),
        (
            "area",
            SourceGeometry::Area(vec![
                DVec3::new(4.4, 2.95, 3.4),
                DVec3::new(5.6, 2.95, 3.4),
                DVec3::new(5.6, 2.95, 4.6),
                DVec3::new(4.4, 2.95, 4.6),
            ]),
        ),
    ];
    let bvh = Occluders::new(faces.clone());
    let brute = Occluders::with_acceleration(faces.clone(), Acceleration::BruteForce);
    let mut group = c.benchmark_group(format!("room_{}_faces", faces.len()));
    group.throughput(Throughput::Elements(QUERIES as u64));
    for (name, source) in sources {
        // Culling statistics over many receivers (a fresh plan, so the
        // measured plan below starts its counters at zero).
        let counting = SourcePlan::new(&bvh, source.clone(), &normals, None);
        let mut srng = Rng::new(99);
        for _ in 0..STATS_RECEIVERS {
            let f = (srng.next_u64() as usize % faces.len()) as u32;
            let p = point_on(&mut srng, &faces[f as usize]);
            black_box(counting.visible_part(f, p, normals[f as usize]));
        }
        let stats = counting.stats();
        let plan = SourcePlan::new(&bvh, source.clone(), &normals, None);
        eprintln!(
            "room, {name} source: culling answered {:.1} % of {} queries without a shadow test \
             ({} unlit, {} unoccluded, {} in a face's umbra), {} more dark by one occluder; \
             {} of {} faces unlit, {} without occluders, {} in umbra",
            100.0 * stats.fraction_culled(),
            stats.queries,
            stats.queries_unlit,
            stats.queries_unoccluded,
            stats.queries_umbra_face,
            stats.queries_umbra,
            stats.faces_source_behind + stats.faces_behind_source + stats.faces_outside_cone,
            stats.faces,
            stats.faces_without_occluders,
            stats.faces_in_umbra,
        );
        for (label, occ) in [("bvh", &bvh), ("brute_force", &brute)] {
            group.bench_function(BenchmarkId::new(name, label), |b| {
                b.iter(|| {
                    for &(f, p) in &receivers {
                        black_box(occ.visible_part(p, normals[f as usize], &source, Some(f)));
                    }
                })
            });
        }
        group.bench_function(BenchmarkId::new(name, "plan_build_all_faces"), |b| {
            b.iter(|| SourcePlan::new(&bvh, source.clone(), &normals, None).stats())
        });
        group.bench_function(BenchmarkId::new(name, "bvh_planned"), |b| {
            b.iter(|| {
                for &(f, p) in &receivers {
                    black_box(plan.visible_part(f, p, normals[f as usize]));
                }
            })
        });
    }
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(10)
}

criterion_group! {
    name = benches;
    config = config();
    targets = scene_size, growing_world, room_with_clutter
}
criterion_main!(benches);
