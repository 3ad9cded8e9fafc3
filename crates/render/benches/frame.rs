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
use indicatif::ProgressBar;
use scanlux::camera::View;
use scanlux::frame::Frame;
use scanlux::pipeline::{Job, RenderStats, Settings, Shading, render};
use scanlux::report::relative_error;
use scanlux::shading::normal_toward;
use scanlux::shadows::ShadowedLights;
use scanlux_geom::DVec3;
use scanlux_visibility::Occluders;

#[path = "../tests/common/room.rs"]
mod room;
use room::room;

const W: u32 = 640;
const H: u32 = 480;

fn run(shading: Shading, tolerance: f64) -> (Frame, RenderStats) {
    let (s, e, l) = room();
    // Exact shadows: every surface occludes; one culling plan per light.
    let occluders = Occluders::new(s.iter().map(|f| f.vertices.clone()).collect());
    let eye = DVec3::new(3.0, 1.6, 4.9);
    let normals: Vec<DVec3> = s.iter().map(|f| normal_toward(f, eye)).collect();
    let lights = ShadowedLights::planned(&l, &occluders, &normals);
    let job = Job {
        surfaces: &s,
        emitters: &e,
        lights: &lights,
        view: View::new(
            DVec3::new(3.0, 1.6, 4.9),
            DVec3::new(3.0, 1.0, 0.0),
            DVec3::Y,
            65.0,
            W,
            H,
        ),
        settings: Settings {
            shading,
            tolerance,
            ambient: 0.0,
            samples: 1,
        },
    };
    render(&job, &ProgressBar::hidden())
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
