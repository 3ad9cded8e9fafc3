//! Determinism across thread counts and no NaN in degenerate situations:
//! receivers on edges and corners, coincident planes, a room that reflects
//! nothing, a scene without light, bad input rejected.

use crate::common::*;
use scanlux_geom::DVec3;
use scanlux_radiosity::{RadiosityError, Settings, Surface, lux, solve};
use scanlux_visibility::Occluders;

/// A room with a table and a light (as in the Monte-Carlo test).
fn room() -> (Vec<Vec<DVec3>>, Vec<Surface>) {
    let mut polys = box_walls(DVec3::new(4.0, 3.0, 5.0), 2);
    polys.push(vec![
        DVec3::new(1.0, 1.0, 1.5),
        DVec3::new(1.0, 1.0, 3.5),
        DVec3::new(2.5, 1.0, 3.5),
        DVec3::new(2.5, 1.0, 1.5),
    ]);
    let mut s = surfaces(&polys, [0.6, 0.5, 0.3]);
    s.last_mut().unwrap().rho = [0.2, 0.4, 0.7];
    (polys, s)
}

fn probes(polys: &[Vec<DVec3>]) -> Vec<(u32, DVec3, DVec3)> {
    let mut out = Vec::new();
    for (i, p) in polys.iter().enumerate() {
        let n = scanlux_geom::unit_normal(p).unwrap();
        let c = scanlux_geom::centroid(p);
        for q in [c, p[0], (p[0] + p[1]) * 0.5, c + (p[2] - c) * 0.999] {
            out.push((i as u32, q, n));
            out.push((i as u32, q, -n));
        }
    }
    out
}

#[test]
fn bit_identical_with_one_and_two_threads() {
    let (polys, surfaces) = room();
    let occ = Occluders::new(polys.clone());
    let light = PointLight {
        position: DVec3::new(1.8, 2.6, 2.5),
        intensity: [150.0, 120.0, 90.0],
        occluders: &occ,
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let sol = solve(&surfaces, &occ, &light, &Settings::default(), &|_, _| {}).unwrap();
            let values: Vec<[f64; 3]> = probes(&polys)
                .into_iter()
                .map(|(f, p, n)| sol.indirect(f, p, n))
                .collect();
            let mut stats = sol.stats().clone();
            stats.seconds_setup = 0.0;
            stats.seconds_link = 0.0;
            stats.seconds_refine = 0.0;
            stats.seconds_iterate = 0.0;
            (values, stats, sol.patches())
        })
    };
    let (a, sa, pa) = run(1);
    let (b, sb, pb) = run(2);
    assert_eq!(sa, sb);
    assert_eq!(pa, pb);
    for (x, y) in a.iter().zip(&b) {
        for c in 0..3 {
            assert_eq!(x[c].to_bits(), y[c].to_bits());
        }
    }
}

#[test]
fn corners_edges_and_both_sides_are_finite_and_continuous() {
    let (polys, surfaces) = room();
    let occ = Occluders::new(polys.clone());
    let light = PointLight {
        position: DVec3::new(1.8, 2.6, 2.5),
        intensity: [150.0; 3],
        occluders: &occ,
    };
    let sol = solve(&surfaces, &occ, &light, &Settings::default(), &|_, _| {}).unwrap();
    for (f, p, n) in probes(&polys) {
        let e = sol.indirect(f, p, n);
        assert!(
            e.iter().all(|v| v.is_finite() && *v >= 0.0),
            "face {f} at {p:?}: {e:?}"
        );
    }
    // At a room corner the value is the limit from inside the floor.
    let at = lux(sol.indirect(0, DVec3::ZERO, DVec3::Y));
    let near = lux(sol.indirect(0, DVec3::new(1e-7, 0.0, 1e-7), DVec3::Y));
    assert!(
        at > 0.0 && (at - near).abs() < 1e-3 * at,
        "corner {at} vs {near}"
    );
    // Outer sides of a closed room get nothing.
    assert_eq!(
        sol.indirect(0, DVec3::new(1.0, 0.0, 1.0), -DVec3::Y),
        [0.0; 3]
    );
    // Unknown faces and non-finite points answer 0.
    assert_eq!(sol.indirect(999, DVec3::ZERO, DVec3::Y), [0.0; 3]);
    assert_eq!(sol.indirect(0, DVec3::splat(f64::NAN), DVec3::Y), [0.0; 3]);
}

#[test]
fn coincident_planes_and_touching_surfaces() {
    // A rug lying on the floor (coplanar, overlapping) and a box pushed
    // against a wall (touching faces).
    let mut polys = box_walls(DVec3::new(3.0, 2.5, 3.0), 1);
    polys.push(vec![
        DVec3::new(0.5, 0.0, 0.5),
        DVec3::new(0.5, 0.0, 1.5),
        DVec3::new(1.5, 0.0, 1.5),
        DVec3::new(1.5, 0.0, 0.5),
    ]);
    polys.push(vec![
        DVec3::new(0.0, 0.0, 2.0),
        DVec3::new(0.0, 1.0, 2.0),
        DVec3::new(1.0, 1.0, 2.0),
        DVec3::new(1.0, 0.0, 2.0),
    ]);
    let occ = Occluders::new(polys.clone());
    let light = PointLight {
        position: DVec3::new(1.5, 2.0, 1.5),
        intensity: [80.0; 3],
        occluders: &occ,
    };
    let sol = solve(
        &surfaces(&polys, [0.7; 3]),
        &occ,
        &light,
        &Settings {
            // A T-junction (the box's edge against the middle of the wall)
            // refines to the smallest elements along it: keep the test fast.
            max_links: 200_000,
            ..Settings::with_tolerance(0.05)
        },
        &|_, _| {},
    )
    .unwrap();
    for (f, p, n) in probes(&polys) {
        let e = sol.indirect(f, p, n);
        assert!(
            e.iter().all(|v| v.is_finite() && *v >= 0.0),
            "face {f} at {p:?}: {e:?}"
        );
    }
    let s = sol.stats();
    println!("{s:?}");
    assert!(s.residual_bound.is_finite() && s.estimated_error.is_finite());
}

#[test]
fn no_reflectance_and_no_light_give_zero() {
    let polys = box_walls(DVec3::new(2.0, 2.0, 2.0), 1);
    let occ = Occluders::new(polys.clone());
    let light = PointLight {
        position: DVec3::splat(1.0),
        intensity: [100.0; 3],
        occluders: &occ,
    };
    let black = solve(
        &surfaces(&polys, [0.0; 3]),
        &occ,
        &light,
        &Settings::default(),
        &|_, _| {},
    )
    .unwrap();
    let dark = solve(
        &surfaces(&polys, [0.5; 3]),
        &occ,
        &(),
        &Settings::default(),
        &|_, _| {},
    )
    .unwrap();
    for (f, p, n) in probes(&polys) {
        assert_eq!(black.indirect(f, p, n), [0.0; 3]);
        assert_eq!(dark.indirect(f, p, n), [0.0; 3]);
    }
    assert_eq!(
        dark.stats().links,
        0,
        "a scene without light costs no links"
    );
    assert!(dark.stats().residual_bound == 0.0);
    // An empty scene.
    let none = Occluders::new(Vec::new());
    let sol = solve(&[], &none, &(), &Settings::default(), &|_, _| {}).unwrap();
    assert_eq!(sol.stats().patches, 0);
}

#[test]
fn bad_input_is_rejected() {
    let occ = Occluders::new(vec![vec![DVec3::ZERO, DVec3::X, DVec3::Y]]);
    let ok = Surface {
        face: 0,
        vertices: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
        rho: [0.5; 3],
        texture: None,
    };
    let bad = |s: Surface| solve(&[s], &occ, &(), &Settings::default(), &|_, _| {}).err();
    assert!(matches!(
        bad(Surface {
            rho: [1.0, 0.5, 0.5],
            ..ok.clone()
        }),
        Some(RadiosityError::Reflectance { .. })
    ));
    assert!(matches!(
        bad(Surface {
            rho: [f64::NAN; 3],
            ..ok.clone()
        }),
        Some(RadiosityError::Reflectance { .. })
    ));
    assert!(matches!(
        bad(Surface {
            face: 3,
            ..ok.clone()
        }),
        Some(RadiosityError::UnknownFace { .. })
    ));
    assert!(matches!(
        bad(Surface {
            vertices: vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0],
            ..ok.clone()
        }),
        Some(RadiosityError::ZeroArea { .. })
    ));
    assert!(matches!(
        bad(Surface {
            vertices: vec![DVec3::ZERO, DVec3::X],
            ..ok.clone()
        }),
        Some(RadiosityError::TooFewVertices { .. })
    ));
    assert!(matches!(
        bad(Surface {
            vertices: vec![DVec3::ZERO, DVec3::X, DVec3::splat(f64::INFINITY)],
            ..ok.clone()
        }),
        Some(RadiosityError::NonFiniteVertex { .. })
    ));
    assert!(matches!(
        bad(Surface {
            vertices: vec![
                DVec3::ZERO,
                DVec3::new(2.0, 0.0, 0.0),
                DVec3::new(1.0, 0.2, 0.0),
                DVec3::new(1.0, 1.0, 0.0)
            ],
            ..ok.clone()
        }),
        Some(RadiosityError::NonConvex { .. })
    ));
    let r = solve(&[ok], &occ, &(), &Settings::with_tolerance(0.0), &|_, _| {});
    assert!(matches!(r, Err(RadiosityError::Setting { .. })));
}
