//! One solve per bench scene with its stats, the gather cost per point on
//! the largest furnished room, for profiling and the README table (criterion
//! is too slow for the large scenes). Run:
//! `cargo run --release -p scanlux-radiosity --example speed -- [filter]`.
//!
//! Environment: `TOL` sets the tolerance (default: the crate's; the shipped
//! room runs 0.01 and 0.005 without it); `VALUES=dir` writes each furnished
//! room's floor-grid E_i (green channel, lux, one per line) to
//! `dir/<scene>.txt`; `REFERENCE=dir` reads such files (written by a
//! tighter-tolerance run) and prints the achieved error against them,
//! |E_i − E_i,ref| / (E_d + E_i,ref) at each floor point (max and mean), the
//! measure the tolerance is stated in.

use std::time::Instant;

use scanlux_geom::DVec3;
use scanlux_radiosity::{DirectField, Settings, Surface, solve};
use scanlux_visibility::Occluders;

#[path = "../benches/common/scenes.rs"]
mod scenes;

fn main() {
    let filter = std::env::args().nth(1).unwrap_or_default();
    let tol = std::env::var("TOL").ok().map(|t| t.parse::<f64>().unwrap());
    let settings = tol.map_or_else(Settings::default, Settings::with_tolerance);
    let values = std::env::var("VALUES").ok();
    let reference = std::env::var("REFERENCE").ok();
    if "shipped_room".contains(&filter)
        && let Some((polys, rho, lights)) = scenes::shipped_room()
    {
        let occ = Occluders::new(polys.clone());
        let direct = scenes::DownLights {
            at: lights,
            occ: &occ,
        };
        let surfaces: Vec<Surface> = polys
            .iter()
            .zip(&rho)
            .enumerate()
            .map(|(i, (v, &rho))| Surface {
                face: i as u32,
                vertices: v.clone(),
                rho,
                texture: None,
            })
            .collect();
        let tolerances = tol.map_or(vec![0.01, 0.005], |t| vec![t]);
        for tolerance in tolerances {
            let (t, cpu) = (Instant::now(), cpu_seconds());
            let sol = solve(
                &surfaces,
                &occ,
                &direct,
                &Settings::with_tolerance(tolerance),
                &|_, _| {},
            )
            .unwrap();
            let secs = t.elapsed().as_secs_f64();
            let cpu = cpu_seconds() - cpu;
            let s = sol.stats();
            println!(
                "shipped_room/{}_faces tolerance {tolerance}: solve {secs:.3}s (cpu {cpu:.2}s) patches {} links {} (clear {}) rounds {} | link {:.3}s refine {:.3}s iterate {:.3}s",
                polys.len(),
                s.patches,
                s.links,
                s.clear_links,
                s.rounds,
                s.seconds_link,
                s.seconds_refine,
                s.seconds_iterate
            );
            // Floor points (the floor is y = 0, faces found by containment).
            let pts: Vec<(u32, DVec3)> = (0..32 * 32)
                .filter_map(|i| {
                    let p = DVec3::new(
                        5.0 * ((i % 32) as f64 + 0.5) / 32.0,
                        0.0,
                        6.0 * ((i / 32) as f64 + 0.5) / 32.0,
                    );
                    let f = polys
                        .iter()
                        .position(|v| v.iter().all(|q| q.y == 0.0) && inside(v, p))?;
                    Some((f as u32, p))
                })
                .collect();
            let t = Instant::now();
            let sum: f64 = pts
                .iter()
                .map(|&(f, p)| sol.indirect(f, p, DVec3::Y)[1])
                .sum();
            println!(
                "  gather: {:.1} µs per floor point over {} (one thread), mean E_i(G) {:.4} lx",
                t.elapsed().as_secs_f64() * 1e6 / pts.len() as f64,
                pts.len(),
                sum / pts.len() as f64
            );
        }
    }
    for (name, polys, lights) in scenes::cases() {
        if !name.contains(&filter) {
            continue;
        }
        let occ = Occluders::new(polys.clone());
        let direct = scenes::Lights {
            at: lights.clone(),
            occ: &occ,
        };
        let surfaces = scenes::scene(&polys);
        let (t, cpu) = (Instant::now(), cpu_seconds());
        let sol = solve(&surfaces, &occ, &direct, &settings, &|_, _| {}).unwrap();
        let secs = t.elapsed().as_secs_f64();
        let cpu = cpu_seconds() - cpu;
        let s = sol.stats();
        println!(
            "{name}: solve {secs:.3}s (cpu {cpu:.2}s) patches {} links {} (clear {}) rounds {} iterations {} est. error {:.4} | setup {:.3}s link {:.3}s refine {:.3}s iterate {:.3}s | direct {:.1} lm indirect {:.3} lm",
            s.patches,
            s.links,
            s.clear_links,
            s.rounds,
            s.iterations,
            s.estimated_error,
            s.seconds_setup,
            s.seconds_link,
            s.seconds_refine,
            s.seconds_iterate,
            s.direct_lumens,
            s.indirect_lumens,
        );
        if name.starts_with("furnished") {
            let floor = scenes::floor_points(&polys);
            let mut best = f64::INFINITY;
            let mut e_i = Vec::new();
            for _ in 0..5 {
                let t = Instant::now();
                e_i = floor
                    .iter()
                    .map(|&(f, p)| sol.indirect(f, p, DVec3::Y)[1])
                    .collect::<Vec<f64>>();
                best = best.min(t.elapsed().as_secs_f64());
            }
            let per = best / floor.len() as f64;
            println!(
                "  gather: {:.1} µs per floor point (one thread, best of 5), mean E_i(G) {:.4} lx",
                per * 1e6,
                e_i.iter().sum::<f64>() / floor.len() as f64
            );
            let file = format!("{}.txt", name.replace('/', "_"));
            if let Some(dir) = &values {
                let text: String = e_i.iter().map(|v| format!("{v:e}\n")).collect();
                std::fs::write(std::path::Path::new(dir).join(&file), text).unwrap();
            }
            if let Some(dir) = &reference {
                let text = std::fs::read_to_string(std::path::Path::new(dir).join(&file)).unwrap();
                let (mut max, mut sum) = (0.0f64, 0.0);
                for ((&(f, p), &v), r) in floor.iter().zip(&e_i).zip(text.lines()) {
                    let r: f64 = r.parse().unwrap();
                    let rel = (v - r).abs() / (direct.direct(f, p, DVec3::Y)[1] + r);
                    max = max.max(rel);
                    sum += rel;
                }
                println!(
                    "  error against {dir}: max {max:.2e}, mean {:.2e} of E_d + E_i,ref",
                    sum / floor.len() as f64
                );
            }
        }
    }
}

/// Is `p` inside the triangle (or convex polygon) `v` in the xz plane?
fn inside(v: &[DVec3], p: DVec3) -> bool {
    let k = v.len();
    let s: Vec<f64> = (0..k)
        .map(|i| {
            let (a, b) = (v[i], v[(i + 1) % k]);
            (b.x - a.x) * (p.z - a.z) - (b.z - a.z) * (p.x - a.x)
        })
        .collect();
    s.iter().all(|&x| x >= 0.0) || s.iter().all(|&x| x <= 0.0)
}

/// CPU seconds used by this process so far (user + system, all threads),
/// from /proc/self/stat (0 where that is not available): wall times on a
/// shared machine vary with its load, CPU times much less.
fn cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            let rest = &s[s.rfind(')')? + 2..];
            let f: Vec<&str> = rest.split_whitespace().collect();
            // Fields 14 and 15 of stat (utime, stime), in clock ticks.
            Some((f[11].parse::<f64>().ok()? + f[12].parse::<f64>().ok()?) / 100.0)
        })
        .unwrap_or(0.0)
}
