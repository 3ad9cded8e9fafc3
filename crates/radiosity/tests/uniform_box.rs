//! A closed box lit uniformly everywhere (E_d = E0 on every inner wall):
//! the exact indirect is ρE0/(1 − ρ) at every point (literature §9: a
//! closed box whose every surface emits M has radiosity M/(1 − ρ)).

mod common;

use common::*;
use scanlux_geom::DVec3;
use scanlux_radiosity::{DirectField, Settings, lux, solve};
use scanlux_visibility::Occluders;

struct Uniform;
impl DirectField for Uniform {
    fn direct(&self, _face: u32, p: DVec3, n: DVec3) -> [f64; 3] {
        // Inside the box only: the inner normal points toward the centre.
        if n.dot(DVec3::new(2.0, 1.5, 2.5) - p) > 0.0 {
            [100.0; 3]
        } else {
            [0.0; 3]
        }
    }
}

#[test]
fn uniformly_lit_box_has_uniform_indirect() {
    let size = DVec3::new(4.0, 3.0, 5.0);
    let polys = box_walls(size, 1);
    let occ = Occluders::new(polys.clone());
    let rho = std::env::var("RHO").map_or(0.5, |s| s.parse().unwrap());
    let sol = solve(
        &surfaces(&polys, [rho; 3]),
        &occ,
        &Uniform,
        &Settings::with_tolerance(
            std::env::var("TOL").map_or(scanlux_radiosity::settings::DEFAULT_TOLERANCE, |s| {
                s.parse().unwrap()
            }),
        ),
        &|_, _| {},
    )
    .unwrap();
    println!("{:?}", sol.stats());
    let expected = rho * 100.0 / (1.0 - rho);
    let mut worst: f64 = 0.0;
    for (i, p) in polys.iter().enumerate() {
        let n = scanlux_geom::unit_normal(p).unwrap();
        for (a, b) in [(0.5, 0.5), (0.01, 0.5), (0.0, 0.0), (0.0, 0.5), (0.2, 0.9)] {
            let x = p[0] + (p[1] - p[0]) * a + (p[3] - p[0]) * b;
            let e = lux(sol.indirect(i as u32, x, n));
            println!("wall {i} ({a}, {b}): {e:.4}");
            worst = worst.max((e - expected).abs() / expected);
        }
    }
    assert!(worst < 0.01, "worst relative error {worst}");
}
