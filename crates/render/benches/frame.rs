//! Time per frame against error: a room (6 × 3 × 5 m, box and table-top
//! blocks) lit by a tube, three point sources and a ceiling panel, at
//! 640×480, rendered `exact` and `gouraud` at tolerances 0.05, 0.01 and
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
use scanlux::shading::{Emitter, LightField, Surface};
use scanlux_geom::{DVec3, Plane};
use scanlux_photometry as ph;

const W: u32 = 640;
const H: u32 = 480;

struct Lights(Vec<ph::Light>);

impl LightField for Lights {
    fn len(&self) -> usize {
        self.0.len()
    }
    fn color(&self, _: usize) -> [f64; 3] {
        [1.0; 3]
    }
    fn illuminance(&self, l: usize, p: DVec3, n: DVec3, _: Option<u32>) -> f64 {
        self.0[l].illuminance(p, n)
    }
}

fn quad(a: DVec3, u: DVec3, v: DVec3, rho: [f64; 3]) -> Surface {
    let vertices = vec![a, a + u, a + u + v, a + v];
    Surface {
        plane: Plane::from_polygon(&vertices).unwrap(),
        vertices,
        rho,
    }
}

/// Six faces of an axis-aligned box, outward.
fn block(lo: DVec3, hi: DVec3, rho: [f64; 3], out: &mut Vec<Surface>) {
    let d = hi - lo;
    let (x, y, z) = (DVec3::X * d.x, DVec3::Y * d.y, DVec3::Z * d.z);
    out.push(quad(lo, z, x, rho)); // bottom
    out.push(quad(lo + y, x, z, rho)); // top
    out.push(quad(lo, x, y, rho)); // back (−z)
    out.push(quad(lo + z, y, x, rho)); // front (+z)
    out.push(quad(lo, y, z, rho)); // left (−x)
    out.push(quad(lo + x, z, y, rho)); // right (+x)
}

fn room() -> (Vec<Surface>, Vec<Emitter>, Lights) {
    let (w, h, d) = (6.0, 3.0, 5.0);
    let wall = [0.75; 3];
    let mut s = vec![
        quad(
            DVec3::new(0.0, 0.0, d),
            DVec3::X * w,
            DVec3::NEG_Z * d,
            [0.45, 0.4, 0.35],
        ),
        quad(
            DVec3::new(0.0, h, 0.0),
            DVec3::X * w,
            DVec3::Z * d,
            [0.85; 3],
        ),
        quad(DVec3::ZERO, DVec3::X * w, DVec3::Y * h, wall),
        quad(
            DVec3::new(0.0, 0.0, d),
            DVec3::NEG_Z * d,
            DVec3::Y * h,
            wall,
        ),
        quad(DVec3::new(w, 0.0, 0.0), DVec3::Z * d, DVec3::Y * h, wall),
    ];
    block(
        DVec3::new(1.0, 0.0, 1.0),
        DVec3::new(2.0, 0.8, 2.0),
        [0.6, 0.3, 0.2],
        &mut s,
    );
    block(
        DVec3::new(3.5, 0.7, 2.0),
        DVec3::new(5.0, 0.75, 3.0),
        [0.5; 3],
        &mut s,
    );
    let panel = vec![
        DVec3::new(2.5, 2.99, 2.0),
        DVec3::new(3.5, 2.99, 2.0),
        DVec3::new(3.5, 2.99, 3.0),
        DVec3::new(2.5, 2.99, 3.0),
    ];
    let ls = 800.0;
    let point = |x: f64, z: f64, dist: ph::Distribution| {
        ph::Light::Point(
            ph::PointSource::new(DVec3::new(x, 2.7, z), DVec3::NEG_Y, None, dist).unwrap(),
        )
    };
    let lights = vec![
        ph::Light::Linear(
            ph::LinearSource::new(DVec3::new(1.0, 2.9, 1.0), DVec3::new(5.0, 2.9, 1.0), 60.0)
                .unwrap(),
        ),
        point(
            1.0,
            3.5,
            ph::Distribution::Nishita(ph::Nishita::new(300.0).unwrap()),
        ),
        point(
            3.0,
            0.5,
            ph::Distribution::Spot(
                ph::Spot::new(900.0, 20f64.to_radians(), 35f64.to_radians()).unwrap(),
            ),
        ),
        point(
            5.0,
            3.5,
            ph::Distribution::Tabulated(
                ph::Tabulated::uniform(10.0, vec![400.0, 380.0, 300.0, 150.0, 40.0, 0.0]).unwrap(),
            ),
        ),
        ph::Light::Area(ph::AreaSource::new(panel.clone(), ls).unwrap()),
    ];
    let emitters = vec![Emitter {
        vertices: panel,
        luminance: [ls; 3],
    }];
    (s, emitters, Lights(lights))
}

fn run(shading: Shading, tolerance: f64) -> (Frame, RenderStats) {
    let (s, e, l) = room();
    let job = Job {
        surfaces: &s,
        emitters: &e,
        lights: &l,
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

fn interior(f: &Frame, k: usize) -> bool {
    let (w, h) = (f.width as usize, f.height as usize);
    let (i, j) = (k % w, k / w);
    if i == 0 || j == 0 || i + 1 == w || j + 1 == h || f.face[k].is_none() {
        return false;
    }
    [
        k - 1,
        k + 1,
        k - w,
        k + w,
        k - w - 1,
        k - w + 1,
        k + w - 1,
        k + w + 1,
    ]
    .iter()
    .all(|&q| f.face[q] == f.face[k])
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
        let (mut worst, mut sq, mut n) = (0.0f64, 0.0, 0usize);
        for k in 0..g.illuminance.len() {
            if !interior(&exact, k) || g.face[k] != exact.face[k] {
                continue;
            }
            let e = exact.illuminance[k];
            let r = (g.illuminance[k] - e).abs() / e.max(st.error_floor_lux);
            worst = worst.max(r);
            sq += r * r;
            n += 1;
        }
        let sub = st.subdivision.unwrap_or_default();
        println!(
            "gouraud {tol:<6} {secs:7.3} {:10}  {:11}  {worst:.2e}  {:.2e}",
            sub.vertices,
            st.evaluations,
            (sq / n.max(1) as f64).sqrt()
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
