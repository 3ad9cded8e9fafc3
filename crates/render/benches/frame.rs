//! Time per frame against error: a room (6 × 3 × 5 m, box and table-top
//! blocks; `tests/common/room.rs`) lit by a tube, three point sources and a
//! ceiling panel, with exact shadows, at 640×480, rendered `exact` and `gouraud` at tolerances 0.05, 0.01 and
//! 0.002. Before timing, one run of each mode prints its measured error
//! against exact (max and RMS relative illuminance error on pixels away
//! from silhouettes, relative to max(E, floor)).
//!
//! Run: `cargo bench -p scanlux --bench frame -- --warm-up-time 1 --measurement-time 3`

use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use scanlux_render::frame::Frame;
use scanlux_render::pipeline::RenderStats;
use scanlux_render::report::relative_error;
use scanlux_render::settings::Shading;

#[path = "../tests/it/common/room.rs"]
mod room;

const W: u32 = 640;
const H: u32 = 480;

fn run(shading: Shading, tolerance: f64) -> (Frame, RenderStats) {
    room::render_room(shading, tolerance, W, H)
}

fn report() {
    let t = Instant::now();
    let (exact, xs) = run(Shading::Exact, 0.01);
    let t_exact = t.elapsed().as_secs_f64();
    println!("time against error, {W}x{H}, one run each (criterion medians follow)");
    println!("mode            time_s   vertices  evaluations   max_rel   rms_rel");
    println!(
        "exact          {t_exact:7.3}          -  {:11}         0         0",
        xs.evaluations
    );
    for tol in [0.05, 0.01, 0.002] {
        let t = Instant::now();
        let (g, st) = run(Shading::Gouraud, tol);
        let secs = t.elapsed().as_secs_f64();
        let err = relative_error(&exact, &g, st.error_floor_lux);
        let sub = st.subdivision.unwrap_or_default();
        println!(
            "gouraud {tol:<6} {secs:7.3} {:10}  {:11}  {:.2e}  {:.2e}",
            sub.vertices, st.evaluations, err.max_rel, err.rms_rel
        );
    }
}

fn bench(c: &mut Criterion) {
    report();
    let mut g = c.benchmark_group("frame_640x480");
    g.sample_size(10);
    g.bench_function("exact", |b| b.iter(|| run(Shading::Exact, 0.01)));
    for tol in [0.05, 0.01, 0.002] {
        g.bench_function(format!("gouraud_{tol}"), |b| {
            b.iter(|| run(Shading::Gouraud, tol))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
