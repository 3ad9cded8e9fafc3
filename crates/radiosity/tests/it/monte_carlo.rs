//! An independent Monte-Carlo oracle: cosine-weighted path tracing with
//! Russian roulette, its own ray–polygon intersection and shadow rays,
//! sharing no code with the solver (only the scene description). The direct
//! light at each hit is the point source's closed form, I·cos/d².
//!
//! Scene: a closed 4 × 3 × 5 m room (ρ = 0.6), a two-sided table top
//! (ρ = 0.4) floating at 1 m, and a point light above it, so the floor
//! under the table and the table's underside get indirect light only.

use crate::common::*;
use scanlux_geom::DVec3;
use scanlux_radiosity::{DirectField, Settings, lux, solve};
use scanlux_visibility::Occluders;

/// scanlux's own stated accuracy at default settings: the indirect within
/// 1 % of the local total illuminance.
const STATED: f64 = 0.01;

/// The coarse tolerance of [`a_coarse_solve_stays_unbiased`].
const COARSE_TOLERANCE: f64 = 0.2;

/// What that test allows beyond 3σ, relative to the local total: an eighth
/// of its tolerance.
///
/// Reason: the tolerance bounds each link's error against its own value,
/// and the errors of a point's many links have both signs, so the measured
/// error at 0.2 is about 1 % (crate README); an error common to all the
/// links adds up instead: the gather's removed cheap form was 5–7 % low
/// here at 0.2, well outside this allowance.
const COARSE_STATED: f64 = COARSE_TOLERANCE / 8.0;
const LIGHT: DVec3 = DVec3::new(1.8, 2.6, 2.5);
const INTENSITY: f64 = 150.0;

struct Poly {
    v: Vec<DVec3>,
    n: DVec3,
    rho: f64,
}

/// xorshift64* (Vigna), seeded; uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Nearest hit of the ray o + t·d (t > 1e-9) with any polygon but `skip`.
fn hit(polys: &[Poly], o: DVec3, d: DVec3, skip: usize, t_max: f64) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (i, p) in polys.iter().enumerate() {
        if i == skip {
            continue;
        }
        let denom = p.n.dot(d);
        if denom.abs() < 1e-15 {
            continue;
        }
        let t = p.n.dot(p.v[0] - o) / denom;
        if t <= 1e-9 || t >= t_max || best.is_some_and(|b| t >= b.1) {
            continue;
        }
        let x = o + d * t;
        let k = p.v.len();
        let inside =
            (0..k).all(|e| (p.v[(e + 1) % k] - p.v[e]).cross(x - p.v[e]).dot(p.n) >= -1e-12);
        if inside {
            best = Some((i, t));
        }
    }
    best
}

/// Direct illuminance at y (on polygon `face`, unit normal n) from the light.
fn direct(polys: &[Poly], face: usize, y: DVec3, n: DVec3) -> f64 {
    let d = LIGHT - y;
    let cos = n.dot(d);
    if cos <= 0.0 || hit(polys, y, d, face, 1.0 - 1e-9).is_some() {
        return 0.0;
    }
    INTENSITY * cos / d.length().powi(3)
}

/// One sample of E_i at x (normal n, on polygon `face`).
fn path(polys: &[Poly], face: usize, x: DVec3, n: DVec3, rng: &mut Rng) -> f64 {
    let (mut x, mut n, mut face) = (x, n, face);
    let mut total = 0.0;
    loop {
        // Cosine-weighted direction about n.
        let (r1, r2) = (rng.next(), rng.next());
        let phi = std::f64::consts::TAU * r1;
        let (s, c) = (r2.sqrt(), (1.0 - r2).sqrt());
        let t = if n.x.abs() > 0.5 { DVec3::Y } else { DVec3::X };
        let u = n.cross(t).normalize();
        let v = n.cross(u);
        let d = u * (s * phi.cos()) + v * (s * phi.sin()) + n * c;
        let Some((i, t)) = hit(polys, x, d, face, f64::INFINITY) else {
            return total; // cannot happen in a closed room
        };
        let y = x + d * t;
        let p = &polys[i];
        let ny = if p.n.dot(d) < 0.0 { p.n } else { -p.n };
        // X = ρ E_d(y) + [survive with probability ρ] X(y).
        total += p.rho * direct(polys, i, y, ny);
        if rng.next() >= p.rho {
            return total;
        }
        (x, n, face) = (y, ny, i);
    }
}

#[test]
fn scanlux_agrees_with_an_independent_path_tracer() {
    let tol = std::env::var("TOL").map_or(scanlux_radiosity::settings::DEFAULT_TOLERANCE, |s| {
        s.parse().unwrap()
    });
    agree_with_the_path_tracer(tol, STATED);
}

/// A coarse solve's errors are of both signs: no systematic bias of the
/// gather or the solve shows at every probe.
#[test]
fn a_coarse_solve_stays_unbiased() {
    agree_with_the_path_tracer(COARSE_TOLERANCE, COARSE_STATED);
}

/// Solves the table room at `tol` and checks every probe not marked as a
/// known limit against the path tracer: within 3σ plus `stated` times the
/// local total illuminance.
fn agree_with_the_path_tracer(tol: f64, stated: f64) {
    let mut polys = box_walls(DVec3::new(4.0, 3.0, 5.0), 1);
    // Table top at y = 1, front side up (Z × X = +Y).
    polys.push(vec![
        DVec3::new(1.0, 1.0, 1.5),
        DVec3::new(1.0, 1.0, 3.5),
        DVec3::new(2.5, 1.0, 3.5),
        DVec3::new(2.5, 1.0, 1.5),
    ]);
    let rho = |i: usize| if i == 6 { 0.4 } else { 0.6 };
    let occ = Occluders::new(polys.clone());
    let light = PointLight {
        position: LIGHT,
        intensity: [INTENSITY; 3],
        occluders: &occ,
    };
    let mut surfaces = surfaces(&polys, [0.6; 3]);
    surfaces[6].rho = [0.4; 3];
    let sol = solve(
        &surfaces,
        &occ,
        &light,
        &Settings::with_tolerance(tol),
        &|_, _| {},
    )
    .unwrap();
    println!("{:?}", sol.stats());
    let mc_polys: Vec<Poly> = polys
        .iter()
        .enumerate()
        .map(|(i, v)| {
            // The polygon's normal, by hand (Newell over a convex quad).
            let n = (v[1] - v[0]).cross(v[2] - v[0]).normalize();
            Poly {
                v: v.clone(),
                n,
                rho: rho(i),
            }
        })
        .collect();
    // (face, point, normal, known limit): floor under the table, the
    // table's underside, the wall x = 0 high and low, the ceiling, the table
    // top, the lit floor, 1 mm from a floor corner; then free points (face
    // None). The marked probes are known limits (see the crate README):
    // they are printed, not asserted.
    let probes = [
        (Some(0), DVec3::new(1.75, 0.0, 2.5), DVec3::Y, false),
        (Some(6), DVec3::new(1.5, 1.0, 2.0), -DVec3::Y, true),
        (Some(2), DVec3::new(0.0, 1.5, 2.5), DVec3::X, false),
        (Some(2), DVec3::new(0.0, 0.5, 2.5), DVec3::X, false),
        (Some(1), DVec3::new(3.0, 3.0, 4.0), -DVec3::Y, false),
        (Some(6), DVec3::new(2.0, 1.0, 2.0), DVec3::Y, false),
        (Some(0), DVec3::new(3.5, 0.0, 2.5), DVec3::Y, false),
        (Some(0), DVec3::new(1e-3, 0.0, 1e-3), DVec3::Y, true),
        // Free points (no surface: probes of `PointGather`, a work plane at
        // 0.8 m and a meter held in mid-air), by the same path tracer from a
        // point on no polygon. The point under
        // the table facing up is the known limit of the table's underside
        // (crate README) seen from the other side (+11 %); the one facing down
        // sees the shadowed floor under it (+2.7 %, within the allowance; +29 %
        // before the emitters' luminances were re-gathered).
        (None, DVec3::new(1.75, 0.8, 2.5), DVec3::Y, true),
        (None, DVec3::new(3.2, 0.8, 1.0), DVec3::Y, false),
        (None, DVec3::new(2.0, 1.5, 4.0), DVec3::X, false),
        (None, DVec3::new(3.0, 2.0, 2.0), -DVec3::Y, false),
        (None, DVec3::new(1.75, 0.5, 2.5), -DVec3::Y, false),
    ];
    let mut failures: Vec<String> = Vec::new();
    let paths: usize = std::env::var("PATHS").map_or(100_000, |s| s.parse().unwrap());
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let gather = sol.point_gather();
    println!("| probe | E_d | scanlux E_i | MC E_i | 3σ | \\|diff\\| | allowed |");
    for (face, p, n, known_limit) in probes {
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..paths {
            // usize::MAX names no polygon: a free point skips none.
            let x = path(&mc_polys, face.unwrap_or(usize::MAX), p, n, &mut rng);
            sum += x;
            sum2 += x * x;
        }
        let mean = sum / paths as f64;
        let sigma = ((sum2 / paths as f64 - mean * mean) / paths as f64).sqrt();
        // u32::MAX names no face: nothing is ignored.
        let ed = lux(light.direct(face.map_or(u32::MAX, |f| f as u32), p, n));
        let ours = lux(match face {
            Some(f) => sol.indirect(f as u32, p, n),
            None => gather.indirect(p, n, None),
        });
        let allowed = 3.0 * sigma + stated * (ed + mean);
        let kind = if face.is_some() { "" } else { "free " };
        println!(
            "| {kind}{p:?} n {n:?}{} | {ed:.3} | {ours:.4} | {mean:.4} | {:.4} | {:.4} | {allowed:.4} |",
            if known_limit { " (known limit)" } else { "" },
            3.0 * sigma,
            (ours - mean).abs()
        );
        assert!(ours.is_finite());
        if (ours - mean).abs() > allowed && !known_limit {
            failures.push(format!(
                "{kind}probe {p:?}: scanlux {ours} vs MC {mean} ± {sigma}"
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
