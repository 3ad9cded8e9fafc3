//! Scan conversion throughput: scanlux's scanline rasterizer against euc
//! (a well-known Rust software rasterizer) on the same triangles in the same
//! run.
//!
//! Scene: `n` random triangles over the image with a mean depth complexity
//! of 2 (each triangle covers about `2·W·H/n` px), per-vertex clip `w` in
//! 1..5.2 (perspective), NDC depth in −0.9..0.9 (so triangles interpenetrate),
//! and 4 random attributes per vertex. Both rasterizers depth-test and write
//! the 4 perspective-correct attributes of the nearest triangle per pixel
//! (scanlux: `AttributeBuffer<4>` in f64; euc: `Buffer2d<[f32; 4]>` plus an
//! f32 depth buffer). Buffers are cleared inside the timed loop for both.
//! The triangles are fixed by a seed.
//!
//! Besides criterion's estimates, each scene prints the median ratio
//! euc/scanlux of 15 pairs of frames run back to back (alternating which
//! goes first): on a shared machine whose speed drifts over seconds, the
//! paired ratio is the steadier reading.
//!
//! Run: `cargo bench -p scanlux-raster --bench scanline`.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use euc::buffer::Buffer2d;
use euc::rasterizer::{BackfaceCullingDisabled, Triangles};
use euc::{DepthStrategy, Pipeline, Target};
use scanlux_geom::DVec4;
use scanlux_raster::{AttributeBuffer, Polygon, Rasterizer, Vertex};

/// Mean number of triangles covering a pixel.
const DEPTH_COMPLEXITY: f64 = 2.0;

/// Untimed-by-criterion frame pairs (one frame of each rasterizer) whose
/// time ratio is reported per scene.
const PAIRED_FRAMES: usize = 15;

/// SplitMix64: a small seeded generator, so both rasterizers see the same
/// triangles on every run.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

struct Scene {
    scanlux: Vec<Vertex<4>>,
    euc: Vec<EucVertex>,
}

type EucVertex = ([f32; 4], Attr4);
type Attr4 = ((f32, f32), (f32, f32));

fn scene(n: usize, width: u32, height: u32, seed: u64) -> Scene {
    let mut rng = SplitMix(seed);
    let (w, h) = (f64::from(width), f64::from(height));
    let area_px = DEPTH_COMPLEXITY * w * h / n as f64;
    // Equilateral triangle of that area: A = (3√3/4)·r².
    let r_px = (4.0 * area_px / (3.0 * 3f64.sqrt())).sqrt();
    let mut scanlux = Vec::with_capacity(3 * n);
    let mut euc = Vec::with_capacity(3 * n);
    for _ in 0..n {
        let (cx, cy) = (rng.range(0.0, w), rng.range(0.0, h));
        let base_w = rng.range(1.0, 4.0);
        let a0 = rng.range(0.0, std::f64::consts::TAU);
        for k in 0..3 {
            let a = a0 + f64::from(k) * std::f64::consts::TAU / 3.0 + rng.range(-0.3, 0.3);
            let r = r_px * rng.range(0.8, 1.2);
            let (px, py) = (cx + r * a.cos(), cy + r * a.sin());
            let (x, y) = (2.0 * px / w - 1.0, 1.0 - 2.0 * py / h);
            let cw = base_w * rng.range(1.0, 1.3);
            let z = rng.range(-0.9, 0.9);
            let attr = [rng.next(), rng.next(), rng.next(), rng.next()];
            let clip = DVec4::new(x * cw, y * cw, z * cw, cw);
            scanlux.push(Vertex::new(clip, attr));
            let f = |v: f64| v as f32;
            euc.push((
                [f(clip.x), f(clip.y), f(clip.z), f(clip.w)],
                ((f(attr[0]), f(attr[1])), (f(attr[2]), f(attr[3]))),
            ));
        }
    }
    Scene { scanlux, euc }
}

/// euc pipeline: pass-through vertex shader, the 4 interpolated attributes
/// as the pixel, less-or-equal depth test with write.
struct Pass;

impl Pipeline for Pass {
    type Vertex = EucVertex;
    type VsOut = Attr4;
    type Pixel = [f32; 4];

    fn vert(&self, v: &EucVertex) -> ([f32; 4], Attr4) {
        *v
    }

    fn frag(&self, a: &Attr4) -> [f32; 4] {
        [a.0.0, a.0.1, a.1.0, a.1.1]
    }

    fn get_depth_strategy(&self) -> DepthStrategy {
        DepthStrategy::IfLessWrite
    }
}

type EucTriangles<'a> = Triangles<'a, Buffer2d<f32>, BackfaceCullingDisabled>;

fn label(n: usize) -> String {
    match n {
        n if n >= 1_000_000 => format!("{}M", n / 1_000_000),
        n if n >= 1000 => format!("{}k", n / 1000),
        n => n.to_string(),
    }
}

/// FNV-1a over the bits of every attribute: equal checksums before and
/// after a change to the rasterizer show it kept the output bit for bit.
fn checksum(pixels: &[[f64; 4]]) -> u64 {
    pixels
        .iter()
        .flatten()
        .flat_map(|v| v.to_bits().to_le_bytes())
        .fold(0xCBF2_9CE4_8422_2325, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01B3)
        })
}

fn bench_resolution(c: &mut Criterion, width: u32, height: u32) {
    let mut group = c.benchmark_group(format!("scanline_{width}x{height}"));
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for n in [1_000, 10_000, 100_000, 1_000_000] {
        let s = scene(n, width, height, 0x5CA1_u64 + n as u64);
        let polys: Vec<Polygon<'_, 4>> = s.scanlux.chunks(3).map(|t| Polygon::new(t, 0)).collect();
        let mut raster = Rasterizer::new(width, height);
        let mut buf = AttributeBuffer::new(width, height, [0.0; 4]);
        let (w, h) = (width as usize, height as usize);
        let mut colour = Buffer2d::new([w, h], [0.0f32; 4]);
        let mut depth = Buffer2d::new([w, h], 1.0f32);

        // One untimed frame each: report spans/pixels and how closely the
        // two outputs agree (same coverage, attributes within f32 precision).
        let stats = raster.rasterize(&polys, &mut buf);
        Pass.draw::<EucTriangles, _>(&s.euc, &mut colour, Some(&mut depth));
        let (mut same_coverage, mut close) = (0usize, 0usize);
        for (a, b) in buf.pixels().iter().zip(colour.as_ref()) {
            let covered_a = a.iter().any(|&v| v != 0.0);
            let covered_b = b.iter().any(|&v| v != 0.0);
            same_coverage += usize::from(covered_a == covered_b);
            close += usize::from(
                a.iter()
                    .zip(b)
                    .all(|(&x, &y)| (x - f64::from(y)).abs() < 1e-3),
            );
        }
        eprintln!(
            "scanline {width}x{height} {}: scanlux spans/frame {} pixels/frame {}; \
             coverage agrees with euc on {:.3}% of pixels, attributes within 1e-3 on {:.3}%; \
             scanlux output checksum {:016x}",
            label(n),
            stats.spans,
            stats.pixels,
            100.0 * same_coverage as f64 / (w * h) as f64,
            100.0 * close as f64 / (w * h) as f64,
            checksum(buf.pixels()),
        );

        // Paired frames, alternating which rasterizer goes first: the
        // median of the per-pair ratios is robust to the slow drifts of a
        // shared machine, which shift criterion's two estimates apart.
        let mut ratios: Vec<f64> = (0..PAIRED_FRAMES)
            .map(|k| {
                let mut time_scanlux = || {
                    let t = Instant::now();
                    buf.clear();
                    black_box(raster.rasterize(&polys, &mut buf));
                    t.elapsed().as_secs_f64()
                };
                let mut time_euc = || {
                    let t = Instant::now();
                    colour.clear([0.0; 4]);
                    depth.clear(1.0);
                    Pass.draw::<EucTriangles, _>(&s.euc, &mut colour, Some(&mut depth));
                    black_box(colour.as_ref()[0]);
                    t.elapsed().as_secs_f64()
                };
                let (a, b) = if k % 2 == 0 {
                    let a = time_scanlux();
                    (a, time_euc())
                } else {
                    let b = time_euc();
                    (time_scanlux(), b)
                };
                b / a
            })
            .collect();
        ratios.sort_by(f64::total_cmp);
        eprintln!(
            "scanline {width}x{height} {}: paired frames euc/scanlux median {:.2} (range {:.2}..{:.2}, {} pairs)",
            label(n),
            ratios[ratios.len() / 2],
            ratios[0],
            ratios[ratios.len() - 1],
            ratios.len(),
        );

        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("scanlux", label(n)), &polys, |b, polys| {
            b.iter(|| {
                buf.clear();
                black_box(raster.rasterize(polys, &mut buf))
            })
        });
        group.bench_with_input(BenchmarkId::new("euc", label(n)), &s.euc, |b, verts| {
            b.iter(|| {
                colour.clear([0.0; 4]);
                depth.clear(1.0);
                Pass.draw::<EucTriangles, _>(verts, &mut colour, Some(&mut depth));
                black_box(colour.as_ref()[0])
            })
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    bench_resolution(c, 640, 480);
    bench_resolution(c, 1920, 1080);
}

criterion_group!(scanline, benches);
criterion_main!(scanline);
