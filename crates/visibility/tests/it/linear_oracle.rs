//! Linear-source visibility against 10⁵ ray samples with bisection.

use crate::common::*;
use scanlux_geom::DVec3;
use scanlux_visibility::{Acceleration, Occluders};

/// Sampling resolution of the oracle along the source.
const SAMPLES: usize = 100_000;
/// Agreement required where the oracle resolves every feature.
const EXACT: f64 = 1e-9;

struct Case {
    p: DVec3,
    n: DVec3,
    a: DVec3,
    b: DVec3,
    polys: Vec<Vec<DVec3>>,
}

fn random_case(rng: &mut Rng, count: usize) -> Case {
    let p = rng.vec_in(DVec3::new(-0.5, 0.0, -0.5), DVec3::new(0.5, 0.0, 0.5));
    let mut n = DVec3::Y + rng.unit() * 0.6;
    n = n.normalize();
    let a = rng.vec_in(DVec3::new(-2.0, 2.0, -1.0), DVec3::new(0.0, 3.0, 1.0));
    let b = rng.vec_in(DVec3::new(0.0, 1.0, -1.0), DVec3::new(2.0, 3.0, 1.0));
    let polys = (0..count)
        .map(|_| {
            random_triangle(
                rng,
                DVec3::new(-2.0, -0.5, -1.5),
                DVec3::new(2.0, 3.5, 1.5),
                0.05,
                0.4,
            )
        })
        .collect();
    Case { p, n, a, b, polys }
}

fn check(case: &Case, label: &str, worst: &mut f64, unresolved: &mut usize) {
    let oracle = oracle_intervals(case.p, case.n, case.a, case.b, &case.polys, SAMPLES);
    for accel in [Acceleration::Bvh, Acceleration::BruteForce] {
        let occ = Occluders::with_acceleration(case.polys.clone(), accel);
        let mine = occ.linear_visible_intervals(case.p, case.n, case.a, case.b, None);
        let diff = (total_length(&mine) - total_length(&oracle)).abs();
        assert!(
            diff <= 2.0 / SAMPLES as f64,
            "{label} {accel:?}: visible length {} vs oracle {} (beyond sampling resolution)\nmine {mine:?}\noracle {oracle:?}",
            total_length(&mine),
            total_length(&oracle)
        );
        if diff > EXACT {
            // Only allowed when the oracle could not resolve a feature.
            assert!(
                shortest_feature(&mine) < 2.0 / SAMPLES as f64,
                "{label} {accel:?}: length differs by {diff:e} with every feature resolvable\nmine {mine:?}\noracle {oracle:?}"
            );
            *unresolved += 1;
        } else {
            assert_eq!(mine.len(), oracle.len(), "{label}: interval count");
            for (m, o) in mine.iter().zip(&oracle) {
                let e = (m.0 - o.0).abs().max((m.1 - o.1).abs());
                assert!(e <= EXACT, "{label}: endpoint error {e:e}: {m:?} vs {o:?}");
                *worst = worst.max(e);
            }
            *worst = worst.max(diff);
        }
    }
}

#[test]
fn random_triangle_scenes_match_ray_sampling_oracle() {
    let mut rng = Rng::new(0x5ca1_ab1e);
    let mut worst = 0.0f64;
    let mut unresolved = 0;
    let sizes = [10, 20, 40, 60, 100, 150, 200];
    for (k, &count) in sizes.iter().cycle().take(14).enumerate() {
        let case = random_case(&mut rng, count);
        check(
            &case,
            &format!("scene {k} ({count} triangles)"),
            &mut worst,
            &mut unresolved,
        );
    }
    eprintln!(
        "linear oracle: worst resolved disagreement {worst:e}, unresolved cases {unresolved}"
    );
    assert!(
        unresolved <= 2,
        "too many cases the oracle could not resolve"
    );
}

#[test]
fn concave_occluders_match_oracle() {
    // L-shaped and star-shaped planar faces, randomly placed and rotated.
    let mut rng = Rng::new(77);
    let mut worst = 0.0f64;
    let mut unresolved = 0;
    for k in 0..8 {
        let mut case = random_case(&mut rng, 0);
        for _ in 0..12 {
            let c = rng.vec_in(DVec3::new(-1.5, 0.3, -1.0), DVec3::new(1.5, 2.0, 1.0));
            let u = rng.unit();
            let w = u.any_orthonormal_vector();
            let v = u.cross(w);
            let s = rng.range(0.1, 0.5);
            let star: Vec<DVec3> = (0..10)
                .map(|i| {
                    let ang = i as f64 * std::f64::consts::TAU / 10.0;
                    let r = if i % 2 == 0 { s } else { 0.35 * s };
                    c + (w * ang.cos() + v * ang.sin()) * r
                })
                .collect();
            case.polys.push(star);
            let l = [
                (0.0, 0.0),
                (2.0, 0.0),
                (2.0, 1.0),
                (1.0, 1.0),
                (1.0, 2.0),
                (0.0, 2.0),
            ];
            case.polys.push(
                l.iter()
                    .map(|&(x, y)| c + (w * x + v * y) * (0.5 * s))
                    .collect(),
            );
        }
        check(
            &case,
            &format!("concave scene {k}"),
            &mut worst,
            &mut unresolved,
        );
    }
    eprintln!("concave oracle: worst {worst:e}, unresolved {unresolved}");
    assert!(unresolved <= 1);
}
