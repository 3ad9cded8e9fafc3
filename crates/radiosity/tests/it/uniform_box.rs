//! A closed box lit uniformly everywhere (E_d = E0 on every inner wall):
//! the exact indirect is ρE0/(1 − ρ) at every point (literature §9: a
//! closed box whose every surface emits M has radiosity M/(1 − ρ)).

use crate::common::*;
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
    let tol = std::env::var("TOL").map_or(scanlux_radiosity::settings::DEFAULT_TOLERANCE, |s| {
        s.parse().unwrap()
    });
    let sol = solve(
        &surfaces(&polys, [rho; 3]),
        &occ,
        &Uniform,
        &Settings::with_tolerance(tol),
        &|_, _| {},
    )
    .unwrap();
    println!("{:?}", sol.stats());
    let expected = rho * 100.0 / (1.0 - rho);
    // Interior points within 1 %; points on edges and corners within 5 %
    // (a known limit: the receiving elements next to an edge keep the
    // average of their coarser ancestors' links, so the neighbours they
    // re-emit to near the edge are a few per cent off; see the README).
    let (mut worst_inner, mut worst_edge): (f64, f64) = (0.0, 0.0);
    for (i, p) in polys.iter().enumerate() {
        let n = scanlux_geom::unit_normal(p).unwrap();
        for (a, b) in [
            (0.5, 0.5),
            (0.2, 0.9),
            (0.3, 0.3),
            (0.01, 0.5),
            (0.0, 0.0),
            (0.0, 0.5),
        ] {
            let x = p[0] + (p[1] - p[0]) * a + (p[3] - p[0]) * b;
            let e = lux(sol.indirect(i as u32, x, n));
            let err = (e - expected).abs() / expected;
            println!("wall {i} ({a}, {b}): {e:.4}");
            if a < 0.1 {
                worst_edge = worst_edge.max(err);
            } else {
                worst_inner = worst_inner.max(err);
            }
        }
    }
    // Free points inside the box see uniform luminance ρ(E0 + E_i)/π in
    // every direction: E_i there is the same, whatever the normal. They
    // are held to the solve's tolerance (measured: 2e-5 at the default,
    // 1.7 % before the emitters' luminances were re-gathered).
    let gather = sol.point_gather();
    let mut worst_free: f64 = 0.0;
    for (p, n) in [
        (DVec3::new(2.0, 1.5, 2.5), DVec3::Y),
        (
            DVec3::new(0.5, 0.8, 4.0),
            DVec3::new(1.0, 2.0, -0.5).normalize(),
        ),
        (DVec3::new(3.9, 2.9, 0.1), -DVec3::X),
        (DVec3::new(1.0, 0.01, 1.0), DVec3::Y),
    ] {
        let e = lux(gather.indirect(p, n, None));
        println!("free {p:?} n {n:?}: {e:.4}");
        worst_free = worst_free.max((e - expected).abs() / expected);
    }
    println!(
        "worst interior {worst_inner:.5}, worst at edges {worst_edge:.5}, free {worst_free:.5}"
    );
    assert!(
        worst_free < 0.01,
        "free points: worst relative error {worst_free}"
    );
    assert!(
        worst_inner < 0.01,
        "interior: worst relative error {worst_inner}"
    );
    assert!(
        worst_edge < 0.05,
        "edges: worst relative error {worst_edge}"
    );
}
