//! Nanoseconds per evaluation of every kernel and distribution, and, in the
//! same run, the reference quadrature of the defining integrals at 1e-10
//! relative (the accuracy the closed forms are tested to).
//!
//! Each closed-form benchmark evaluates a batch of 1024 receivers (fixed
//! pseudo-random positions and normals) per iteration; criterion's
//! throughput line gives evaluations per second. Run with
//! `cargo bench -p scanlux-photometry --bench kernels`.
//!
//! Time is the benchmark thread's CPU time ([`ThreadCpu`]), not wall time:
//! the 2-core machine is shared with other builds (load averages of 8–9
//! were seen), and wall time would charge their time slices to us.

use std::hint::black_box;
use std::time::Duration;

use cpu_time::ThreadTime;
use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use scanlux_geom::DVec3;
use scanlux_photometry::{
    AreaSource, CGammaTable, CosinePower, DirectionalSource, Distribution, Isotropic, Light,
    LinearSource, Nishita, PointSource, Spot, Tabulated,
};

// The bench uses the kernel oracles only, not the box/flux helpers.
#[allow(dead_code)]
#[path = "../tests/kernels/reference.rs"]
mod reference;

const BATCH: usize = 1024;

/// Criterion measurement by the current thread's CPU time.
struct ThreadCpu;

impl Measurement for ThreadCpu {
    type Intermediate = ThreadTime;
    type Value = Duration;

    fn start(&self) -> ThreadTime {
        ThreadTime::now()
    }

    fn end(&self, i: ThreadTime) -> Duration {
        i.elapsed()
    }

    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }

    fn zero(&self) -> Duration {
        Duration::ZERO
    }

    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }

    fn formatter(&self) -> &dyn ValueFormatter {
        &NanosFormatter
    }
}

/// Formats CPU nanoseconds (ns/µs/ms) and element throughput.
struct NanosFormatter;

impl ValueFormatter for NanosFormatter {
    fn scale_values(&self, typical: f64, values: &mut [f64]) -> &'static str {
        let (div, unit) = if typical < 1e3 {
            (1.0, "ns")
        } else if typical < 1e6 {
            (1e3, "µs")
        } else {
            (1e6, "ms")
        };
        values.iter_mut().for_each(|v| *v /= div);
        unit
    }

    fn scale_throughputs(
        &self,
        typical: f64,
        throughput: &Throughput,
        values: &mut [f64],
    ) -> &'static str {
        let elements = match *throughput {
            Throughput::Elements(e) | Throughput::ElementsAndBytes { elements: e, .. } => e as f64,
            Throughput::Bytes(b) | Throughput::BytesDecimal(b) => b as f64,
            Throughput::Bits(b) => b as f64,
        };
        let per_second = elements * 1e9 / typical;
        let (div, unit) = if per_second < 1e6 {
            (1e3, "Kelem/s")
        } else {
            (1e6, "Melem/s")
        };
        values
            .iter_mut()
            .for_each(|v| *v = elements * 1e9 / *v / div);
        unit
    }

    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

/// Accuracy asked of the reference quadrature: the closed forms' tested accuracy.
const REFERENCE_REL: f64 = 1e-10;

/// A deterministic generator (SplitMix64) for the receivers.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// Receivers in a 4 m room below a source near y = 2.5, normals mostly up
/// (tilted by up to ~60°), so that some configurations are clipped.
fn receivers(tilt: f64) -> Vec<(DVec3, DVec3)> {
    let mut rng = Rng(7);
    (0..BATCH)
        .map(|_| {
            let p = DVec3::new(
                rng.range(-2.0, 2.0),
                rng.range(0.0, 1.5),
                rng.range(-2.0, 2.0),
            );
            let n = DVec3::new(rng.range(-tilt, tilt), 1.0, rng.range(-tilt, tilt)).normalize();
            (p, n)
        })
        .collect()
}

/// Benchmarks `kernel` over the receivers, one batch per iteration.
fn bench_batch(
    c: &mut Criterion<ThreadCpu>,
    group: &str,
    name: &str,
    kernel: impl Fn(DVec3, DVec3) -> f64,
    rx: &[(DVec3, DVec3)],
) {
    let mut g = c.benchmark_group(group);
    g.throughput(Throughput::Elements(rx.len() as u64));
    g.bench_function(name, |b| {
        b.iter(|| {
            // The receivers are opaque to the optimiser through the slice;
            // black-boxing each vector would add a memory round trip per call.
            let rx = black_box(rx);
            let mut sum = 0.0;
            for &(p, n) in rx {
                sum += kernel(p, n);
            }
            sum
        })
    });
    g.finish();
}

fn point_lamp(d: Distribution) -> PointSource {
    PointSource::new(DVec3::new(0.1, 2.5, -0.2), DVec3::NEG_Y, Some(DVec3::X), d).unwrap()
}

fn ten_degree_table() -> Tabulated {
    Tabulated::uniform(
        10.0,
        (0..=18)
            .map(|k| 500.0 * (1.0 + (k as f64 * 10f64.to_radians()).cos()))
            .collect(),
    )
    .unwrap()
}

fn cgamma_table() -> CGammaTable {
    let c: Vec<f64> = (0..24).map(|i| 15.0 * i as f64).collect();
    let g: Vec<f64> = (0..=36).map(|k| 5.0 * k as f64).collect();
    let cd = (0..c.len())
        .map(|i| (0..g.len()).map(|k| 100.0 + (i * 3 + k) as f64).collect())
        .collect();
    CGammaTable::new(c, g, cd).unwrap()
}

fn point_kernels(c: &mut Criterion<ThreadCpu>) {
    let rx = receivers(0.6);
    let cases = [
        (
            "isotropic",
            Distribution::Isotropic(Isotropic::new(1000.0).unwrap()),
        ),
        (
            "nishita",
            Distribution::Nishita(Nishita::new(1000.0).unwrap()),
        ),
        (
            "cosine_power_2.5",
            Distribution::CosinePower(CosinePower::new(1000.0, 2.5).unwrap()),
        ),
        (
            "tabulated_10deg_lut",
            Distribution::Tabulated(ten_degree_table()),
        ),
        (
            "spot",
            Distribution::Spot(Spot::new(1000.0, 0.3, 0.6).unwrap()),
        ),
        ("cgamma_24x37", Distribution::CGamma(cgamma_table())),
    ];
    for (name, d) in cases {
        // Opaque to the optimiser, so the distribution is dispatched at run time.
        let lamp = black_box(point_lamp(d));
        bench_batch(c, "point", name, |p, n| lamp.illuminance(p, n), &rx);
    }
    // The same through the `Light` enum (the dispatch a renderer pays when
    // it matches per call instead of once per light).
    let iso: Light = point_lamp(Distribution::Isotropic(Isotropic::new(1000.0).unwrap())).into();
    let iso = black_box(iso);
    bench_batch(
        c,
        "light_enum",
        "point_isotropic",
        |p, n| iso.illuminance(p, n),
        &rx,
    );
    let sun: Light = DirectionalSource::new(DVec3::new(0.3, -1.0, 0.2), 1e5)
        .unwrap()
        .into();
    let sun = black_box(sun);
    bench_batch(
        c,
        "light_enum",
        "directional",
        |p, n| sun.illuminance(p, n),
        &rx,
    );
}

/// The distributions alone: intensity toward 1024 unit directions.
fn distributions(c: &mut Criterion<ThreadCpu>) {
    let mut rng = Rng(11);
    let dirs: Vec<DVec3> = (0..BATCH)
        .map(|_| {
            DVec3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            )
            .normalize()
        })
        .collect();
    let table = ten_degree_table();
    let mut g = c.benchmark_group("intensity");
    g.throughput(Throughput::Elements(BATCH as u64));
    for (name, d) in [
        (
            "nishita",
            Distribution::Nishita(Nishita::new(1000.0).unwrap()),
        ),
        (
            "cosine_power_2.5",
            Distribution::CosinePower(CosinePower::new(1000.0, 2.5).unwrap()),
        ),
        (
            "spot",
            Distribution::Spot(Spot::new(1000.0, 0.3, 0.6).unwrap()),
        ),
        (
            "tabulated_10deg_lut",
            Distribution::Tabulated(table.clone()),
        ),
        ("cgamma_24x37", Distribution::CGamma(cgamma_table())),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| dirs.iter().map(|&v| d.intensity(black_box(v))).sum::<f64>())
        });
    }
    // The same table interpolated in θ from atan2 (what the LUT replaces).
    g.bench_function("tabulated_10deg_atan2", |b| {
        b.iter(|| {
            dirs.iter()
                .map(|&v| {
                    let v = black_box(v);
                    table.intensity_at_angle((v.x * v.x + v.y * v.y).sqrt().atan2(v.z))
                })
                .sum::<f64>()
        })
    });
    g.finish();
}

fn tube() -> LinearSource {
    LinearSource::new(
        DVec3::new(-0.6, 2.5, 0.3),
        DVec3::new(0.6, 2.4, -0.1),
        250.0,
    )
    .unwrap()
}

fn panel() -> AreaSource {
    AreaSource::new(
        vec![
            DVec3::new(-0.3, 2.5, -0.3),
            DVec3::new(0.3, 2.5, -0.3),
            DVec3::new(0.3, 2.5, 0.3),
            DVec3::new(-0.3, 2.5, 0.3),
        ],
        1000.0,
    )
    .unwrap()
}

fn extended_kernels(c: &mut Criterion<ThreadCpu>) {
    // Upward normals (few clipped), and strongly tilted ones (most clipped).
    for (label, tilt) in [("", 0.3), ("_tilted", 3.0)] {
        let rx = receivers(tilt);
        let (t, a) = (black_box(tube()), black_box(panel()));
        bench_batch(
            c,
            "linear",
            &format!("closed_form{label}"),
            |p, n| t.illuminance(p, n),
            &rx,
        );
        bench_batch(
            c,
            "area",
            &format!("quad_closed_form{label}"),
            |p, n| a.illuminance(p, n),
            &rx,
        );
    }
    let rx = receivers(0.3);
    {
        let tube_src = tube();
        let mut rng = Rng(3);
        let near: Vec<(DVec3, DVec3)> = (0..BATCH)
            .map(|_| {
                let t = rng.range(0.05, 0.95);
                let on = tube_src.a() + (tube_src.b() - tube_src.a()) * t;
                let off = DVec3::new(rng.range(-1.0, 1.0), -1.0, rng.range(-1.0, 1.0)).normalize()
                    * rng.range(1e-3, 1e-2);
                (
                    on + off,
                    DVec3::new(rng.range(-0.3, 0.3), 1.0, rng.range(-0.3, 0.3)).normalize(),
                )
            })
            .collect();
        let t = black_box(tube_src);
        bench_batch(
            c,
            "linear",
            "closed_form_within_1cm",
            |p, n| t.illuminance(p, n),
            &near,
        );
    }
    let sun = black_box(DirectionalSource::new(DVec3::new(0.3, -1.0, 0.2), 1e5).unwrap());
    bench_batch(
        c,
        "directional",
        "closed_form",
        |_, n| sun.illuminance(n),
        &rx,
    );

    // The reference quadrature at 1e-10 on the first 16 receivers.
    let few = &rx[..16];
    let (src, pan) = (tube(), panel());
    let mut g = c.benchmark_group("reference_1e-10");
    g.throughput(Throughput::Elements(few.len() as u64));
    g.sample_size(10);
    g.bench_function("linear", |b| {
        b.iter(|| {
            few.iter()
                .map(|&(p, n)| {
                    reference::segment_illuminance(
                        (src.a(), src.b(), 250.0),
                        black_box(p),
                        n,
                        (0.0, 1.0),
                        REFERENCE_REL,
                    )
                    .value
                })
                .sum::<f64>()
        })
    });
    // Receivers 1–10 mm from the tube: the integrand peaks sharply and
    // the quadrature must refine, while the closed form costs the same.
    let tube_src = tube();
    let mut rng = Rng(3);
    let near: Vec<(DVec3, DVec3)> = (0..16)
        .map(|_| {
            let t = rng.range(0.05, 0.95);
            let on = tube_src.a() + (tube_src.b() - tube_src.a()) * t;
            let off = DVec3::new(rng.range(-1.0, 1.0), -1.0, rng.range(-1.0, 1.0)).normalize()
                * rng.range(1e-3, 1e-2);
            (
                on + off,
                DVec3::new(rng.range(-0.3, 0.3), 1.0, rng.range(-0.3, 0.3)).normalize(),
            )
        })
        .collect();
    g.bench_function("linear_within_1cm", |b| {
        b.iter(|| {
            near.iter()
                .map(|&(p, n)| {
                    reference::segment_illuminance(
                        (src.a(), src.b(), 250.0),
                        black_box(p),
                        n,
                        (0.0, 1.0),
                        REFERENCE_REL,
                    )
                    .value
                })
                .sum::<f64>()
        })
    });
    g.bench_function("area_quad", |b| {
        b.iter(|| {
            few.iter()
                .map(|&(p, n)| {
                    reference::polygon_illuminance(
                        pan.vertices(),
                        1000.0,
                        black_box(p),
                        n,
                        REFERENCE_REL,
                        0.0,
                    )
                    .value
                })
                .sum::<f64>()
        })
    });
    g.finish();
}

fn config() -> Criterion<ThreadCpu> {
    Criterion::default()
        .with_measurement(ThreadCpu)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
}

criterion_group! {
    name = benches;
    config = config();
    targets = point_kernels, distributions, extended_kernels
}
criterion_main!(benches);
