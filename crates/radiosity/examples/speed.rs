//! One solve per bench scene with its stats, the gather cost per point on
//! the largest furnished room, for profiling and the README table (criterion
//! is too slow for the large scenes). Run:
//! `cargo run --release -p scanlux-radiosity --example speed -- [filter]`.

use std::time::Instant;

use scanlux_geom::DVec3;
use scanlux_radiosity::{Settings, solve};
use scanlux_visibility::Occluders;

#[path = "../benches/common/scenes.rs"]
mod scenes;

fn main() {
    let filter = std::env::args().nth(1).unwrap_or_default();
    let settings = Settings::default();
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
        let t = Instant::now();
        let sol = solve(&surfaces, &occ, &direct, &settings, &|_, _| {}).unwrap();
        let secs = t.elapsed().as_secs_f64();
        let s = sol.stats();
        println!(
            "{name}: solve {secs:.3}s patches {} links {} (clear {}) rounds {} iterations {} est. error {:.4} | setup {:.3}s link {:.3}s refine {:.3}s iterate {:.3}s | direct {:.1} lm indirect {:.3} lm",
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
            let t = Instant::now();
            let sum: f64 = floor
                .iter()
                .map(|&(f, p)| sol.indirect(f, p, DVec3::Y)[1])
                .sum();
            let per = t.elapsed().as_secs_f64() / floor.len() as f64;
            println!(
                "  gather: {:.1} µs per floor point (one thread), mean E_i(G) {:.4} lx",
                per * 1e6,
                sum / floor.len() as f64
            );
        }
    }
}
