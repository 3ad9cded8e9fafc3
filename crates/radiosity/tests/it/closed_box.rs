//! Energy balance in a closed box: every lumen is absorbed in the end, so
//! (1 − ρ)·Σ(E_d + E_i)·A = Φ and, with Σ E_d·A = Φ, the area-weighted mean
//! indirect illuminance is ρΦ / (A(1 − ρ)).

use crate::common::*;
use scanlux_geom::DVec3;
use scanlux_radiosity::{Settings, lux, solve};
use scanlux_visibility::Occluders;

/// The mean indirect over all walls (gathered at an m×m rule per fan
/// triangle) against the energy balance; returns (relative error, stats).
fn closed_box(k: usize, rho: f64, settings: &Settings) -> (f64, scanlux_radiosity::SolveStats) {
    let size = DVec3::new(4.0, 3.0, 5.0);
    let polys = box_walls(size, k);
    let occ = Occluders::new(polys.clone());
    let light = PointLight {
        position: DVec3::new(1.3, 2.1, 3.4),
        intensity: [100.0; 3],
        occluders: &occ,
    };
    let surfaces = surfaces(&polys, [rho; 3]);
    let sol = solve(&surfaces, &occ, &light, settings, &|_, _| {}).unwrap();
    let normals: Vec<DVec3> = polys
        .iter()
        .map(|p| scanlux_geom::unit_normal(p).unwrap())
        .collect();
    let m = 24 / k.max(1);
    let mean = area_mean(&polys, m.max(2), |i, x| {
        lux(sol.indirect(i as u32, x, normals[i]))
    });
    let area = 2.0 * (size.x * size.y + size.y * size.z + size.x * size.z);
    let flux = 4.0 * std::f64::consts::PI * 100.0;
    let expected = rho * flux / (area * (1.0 - rho));
    ((mean - expected) / expected, sol.stats().clone())
}

#[test]
fn closed_box_default_settings_within_half_a_percent() {
    for rho in [0.5, 0.8] {
        let (err, stats) = closed_box(1, rho, &Settings::default());
        println!("rho {rho}: error {err:+.5}, {stats:?}");
        assert!(err.abs() < 0.005, "rho {rho}: relative error {err}");
    }
}

/// The convergence table of the README (run with `--ignored --nocapture`).
#[test]
#[ignore]
fn closed_box_convergence_table() {
    println!(
        "| ρ | tolerance | patches | links | rounds | iterations | mean E_i error | est. error (max) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for rho in [0.5, 0.8] {
        for tol in [0.02, 0.01, 0.005] {
            let (err, s) = closed_box(1, rho, &Settings::with_tolerance(tol));
            println!(
                "| {rho} | {tol} | {} | {} | {} | {} | {:+.3} % | {:.3} |",
                s.patches,
                s.links,
                s.rounds,
                s.iterations,
                100.0 * err,
                s.estimated_error
            );
        }
    }
}
