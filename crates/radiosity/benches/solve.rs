//! Solve time and link counts against the number of input faces, and the
//! cost of one gather point: a closed box with each wall split k×k, and a
//! furnished room (a 6 × 3 × 8 m room with table tops and a partition,
//! walls split k×k). Run: `cargo bench -p scanlux-radiosity --bench solve`.
//! The patch and link counts are printed before each group.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use scanlux_geom::DVec3;
use scanlux_radiosity::{DirectField, Settings, Surface, solve};
use scanlux_visibility::Occluders;

fn grid(origin: DVec3, u: DVec3, v: DVec3, k: usize, out: &mut Vec<Vec<DVec3>>) {
    for i in 0..k {
        for j in 0..k {
            let p =
                |a: usize, b: usize| origin + u * (a as f64 / k as f64) + v * (b as f64 / k as f64);
            out.push(vec![p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
}

fn box_walls(size: DVec3, k: usize, out: &mut Vec<Vec<DVec3>>) {
    let (x, y, z) = (DVec3::X * size.x, DVec3::Y * size.y, DVec3::Z * size.z);
    let o = DVec3::ZERO;
    for (origin, u, v) in [
        (o, z, x),
        (y, x, z),
        (o, y, z),
        (x, z, y),
        (o, x, y),
        (z, y, x),
    ] {
        grid(origin, u, v, k, out);
    }
}

/// The furnished room: walls k×k, `tables` table tops (both sides reflect)
/// and a partition wall (a two-sided quad) across part of the room.
fn furnished(k: usize, tables: usize) -> Vec<Vec<DVec3>> {
    let mut polys = Vec::new();
    box_walls(DVec3::new(6.0, 3.0, 8.0), k, &mut polys);
    for t in 0..tables {
        let (cx, cz) = (1.0 + 1.3 * (t % 4) as f64, 1.0 + 1.6 * (t / 4) as f64);
        polys.push(vec![
            DVec3::new(cx, 0.75, cz),
            DVec3::new(cx, 0.75, cz + 0.8),
            DVec3::new(cx + 0.9, 0.75, cz + 0.8),
            DVec3::new(cx + 0.9, 0.75, cz),
        ]);
    }
    polys.push(vec![
        DVec3::new(0.0, 0.0, 5.5),
        DVec3::new(3.5, 0.0, 5.5),
        DVec3::new(3.5, 2.2, 5.5),
        DVec3::new(0.0, 2.2, 5.5),
    ]);
    polys
}

struct Lights<'a> {
    at: Vec<DVec3>,
    occ: &'a Occluders,
}

impl DirectField for Lights<'_> {
    fn direct(&self, face: u32, p: DVec3, n: DVec3) -> [f64; 3] {
        let mut e = 0.0;
        for &s in &self.at {
            let d = s - p;
            if n.dot(d) > 0.0 && self.occ.point_visible(p, n, s, Some(face)) {
                e += 300.0 * n.dot(d) / d.length().powi(3);
            }
        }
        [e; 3]
    }
}

fn scene(polys: &[Vec<DVec3>]) -> Vec<Surface> {
    polys
        .iter()
        .enumerate()
        .map(|(i, v)| Surface {
            face: i as u32,
            vertices: v.clone(),
            rho: [0.6, 0.55, 0.5],
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let settings = Settings::default();
    let cases: Vec<(String, Vec<Vec<DVec3>>, Vec<DVec3>)> = [1, 2, 4]
        .into_iter()
        .map(|k| {
            let mut p = Vec::new();
            box_walls(DVec3::new(4.0, 3.0, 5.0), k, &mut p);
            (
                format!("closed_box/{}_faces", p.len()),
                p,
                vec![DVec3::new(1.3, 2.1, 3.4)],
            )
        })
        .chain([(1, 4), (2, 8), (3, 12)].into_iter().map(|(k, t)| {
            let p = furnished(k, t);
            (
                format!("furnished_room/{}_faces", p.len()),
                p,
                vec![
                    DVec3::new(1.5, 2.8, 2.0),
                    DVec3::new(4.5, 2.8, 2.0),
                    DVec3::new(3.0, 2.8, 6.5),
                ],
            )
        }))
        .collect();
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
    let floor: Vec<(u32, DVec3)> = (0..32 * 32)
        .map(|i| {
            let p = DVec3::new(
                6.0 * ((i % 32) as f64 + 0.5) / 32.0,
                0.0,
                8.0 * ((i / 32) as f64 + 0.5) / 32.0,
            );
            // The floor faces are the first k×k of the room.
            let face = (0..polys.len()).find(|&f| {
                let v = &polys[f];
                v.iter().all(|q| q.y == 0.0)
                    && (v.iter().map(|q| q.x).fold(f64::INFINITY, f64::min)
                        ..=v.iter().map(|q| q.x).fold(0.0, f64::max))
                        .contains(&p.x)
                    && (v.iter().map(|q| q.z).fold(f64::INFINITY, f64::min)
                        ..=v.iter().map(|q| q.z).fold(0.0, f64::max))
                        .contains(&p.z)
            });
            (face.unwrap() as u32, p)
        })
        .collect();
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
