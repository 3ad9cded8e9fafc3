//! Visible illuminance against independent quadrature over brute-force
//! visibility, and plans against the unplanned path for every light kind.

use crate::common::*;
use scanlux_geom::DVec3;
use scanlux_photometry::{
    AreaSource, CosinePower, DirectionalSource, Distribution, Isotropic, Light, LinearSource,
    PointSource, Spot, Tabulated,
};
use scanlux_visibility::{LightPlan, Occluders};

/// Oracle samples along a linear source.
const SAMPLES: usize = 100_000;
/// Relative agreement where the oracle resolves every feature.
const EXACT_REL: f64 = 1e-9;
/// Largest relative error (to the unshadowed E) allowed where the oracle's
/// samples missed a feature: a missed interval is shorter than 2/SAMPLES =
/// 2e-5 of the source, and 1e-3 lets it carry 50× its length share of E
/// (the integrand peaks where the source passes nearest P).
const UNRESOLVED_REL: f64 = 1e-3;
/// Two routes to the same closed forms (planned vs unplanned visibility, the
/// exact analytic shadow vs the computed one): only rounding may differ.
const SAME_REL: f64 = 1e-12;

#[test]
fn linear_illuminance_matches_quadrature_over_sampled_visibility() {
    let mut rng = Rng::new(0x11_0e);
    let mut worst = 0.0f64;
    let mut unresolved = 0;
    for (k, &count) in [10usize, 30, 60, 100, 150, 200].iter().enumerate() {
        let p = rng.vec_in(DVec3::new(-0.5, 0.0, -0.5), DVec3::new(0.5, 0.0, 0.5));
        let n = (DVec3::Y + rng.unit() * 0.5).normalize();
        let a = rng.vec_in(DVec3::new(-2.0, 2.0, -1.0), DVec3::new(0.0, 3.0, 1.0));
        let b = rng.vec_in(DVec3::new(0.0, 1.0, -1.0), DVec3::new(2.0, 3.0, 1.0));
        let polys: Vec<Vec<DVec3>> = (0..count)
            .map(|_| {
                random_triangle(
                    &mut rng,
                    DVec3::new(-2.0, -0.5, -1.5),
                    DVec3::new(2.0, 3.5, 1.5),
                    0.05,
                    0.4,
                )
            })
            .collect();
        let intensity = 250.0;
        let light = Light::Linear(LinearSource::new(a, b, intensity).unwrap());
        let occ = Occluders::new(polys.clone());
        let mine = occ.visible_illuminance(p, n, &light, None);
        let oracle_iv = oracle_intervals(p, n, a, b, &polys, SAMPLES);
        let oracle = linear_quadrature(p, n, a, b, intensity, &oracle_iv);
        let whole = light.illuminance(p, n);
        assert!(whole > 0.0);
        let rel = (mine - oracle).abs() / whole;
        let my_iv = occ.linear_visible_intervals(p, n, a, b, None);
        if rel > EXACT_REL {
            // Only when the oracle missed a feature finer than its samples;
            // then the error is bounded by what such a feature can carry.
            assert!(
                shortest_feature(&my_iv) < 2.0 / SAMPLES as f64,
                "scene {k}: E {mine} vs oracle {oracle} (rel {rel:e})"
            );
            assert!(rel < UNRESOLVED_REL, "scene {k}: rel {rel:e}");
            unresolved += 1;
        } else {
            worst = worst.max(rel);
        }
        // The same intervals through the quadrature: the kernel sum is the
        // integral of the defining integrand.
        let q_mine = linear_quadrature(p, n, a, b, intensity, &my_iv);
        assert!(
            (q_mine - mine).abs() <= EXACT_REL * whole,
            "scene {k}: kernel vs quadrature"
        );
    }
    eprintln!("linear illuminance: worst relative disagreement {worst:e}, unresolved {unresolved}");
    assert!(unresolved <= 1);
}

#[test]
fn area_illuminance_matches_adaptive_sampling_with_quadrature() {
    let mut rng = Rng::new(0xa4ea);
    let mut worst = 0.0f64;
    for &count in &[10usize, 40, 100] {
        let p = rng.vec_in(DVec3::new(-0.5, 0.0, -0.5), DVec3::new(0.5, 0.0, 0.5));
        let n = (DVec3::Y + rng.unit() * 0.5).normalize();
        let src = Parallelogram {
            o: DVec3::new(-0.8, 2.2, -0.7),
            e1: DVec3::new(1.4, 0.1, 0.0),
            e2: DVec3::new(0.1, -0.2, 1.3),
        };
        let polys: Vec<Vec<DVec3>> = (0..count)
            .map(|_| {
                random_triangle(
                    &mut rng,
                    DVec3::new(-1.5, 0.2, -1.5),
                    DVec3::new(1.5, 2.8, 1.5),
                    0.05,
                    0.35,
                )
            })
            .collect();
        let ls = 1000.0;
        let area = AreaSource::new(src.vertices(), ls).unwrap();
        let ns = normal_of(&src.vertices());
        let light = Light::Area(area);
        let occ = Occluders::new(polys.clone());
        let mine = occ.visible_illuminance(p, n, &light, None);
        let (oracle, bound) = oracle_area(p, n, &src, &polys, 128, 5, &|cell: &[DVec3; 4]| {
            cell_quadrature(p, n, cell, ns, ls)
        });
        let whole = light.illuminance(p, n);
        let err = (mine - oracle).abs();
        assert!(
            err <= bound + EXACT_REL * whole,
            "{count} triangles: E {mine} vs oracle {oracle} ± {bound}"
        );
        assert!(mine < whole, "{count} triangles cast no shadow");
        worst = worst.max(err / whole);
    }
    eprintln!(
        "area illuminance: worst |E − oracle| / E_unoccluded = {worst:e} (within the oracle's bound)"
    );
}

/// Two routes to the same horizon clip (this crate's front interval or
/// Sutherland–Hodgman clip before the shadow work, the kernel's own clip)
/// place the cut with different roundings; the difference is bounded
/// relative to the value (linear) or to π·Ls, the most any part of an area
/// source can give.
const CLIP_ROUTES_REL: f64 = 1e-12;

#[test]
fn without_occluders_every_light_gives_its_kernel() {
    let occ = Occluders::new(Vec::new());
    let lights = lights();
    let mut rng = Rng::new(1);
    for _ in 0..200 {
        let p = rng.vec_in(DVec3::new(0.5, 0.0, 0.5), DVec3::new(9.5, 2.5, 7.5));
        let n = rng.unit();
        for light in &lights {
            let e = occ.visible_illuminance(p, n, light, None);
            let want = light.illuminance(p, n);
            let scale = match light {
                Light::Area(a) => std::f64::consts::PI * a.luminance() * CLIP_ROUTES_REL,
                _ => CLIP_ROUTES_REL * want,
            };
            assert!((e - want).abs() <= scale, "{light:?}: {e} vs {want}");
        }
    }
}

fn lights() -> Vec<Light> {
    let down = DVec3::NEG_Y;
    vec![
        Light::Linear(
            LinearSource::new(
                DVec3::new(2.0, 2.85, 3.0),
                DVec3::new(7.0, 2.85, 3.5),
                300.0,
            )
            .unwrap(),
        ),
        Light::Area(
            AreaSource::new(
                vec![
                    DVec3::new(4.0, 2.9, 5.0),
                    DVec3::new(5.2, 2.9, 5.0),
                    DVec3::new(5.2, 2.9, 6.0),
                    DVec3::new(4.0, 2.9, 6.0),
                ],
                2000.0,
            )
            .unwrap(),
        ),
        Light::Point(
            PointSource::new(
                DVec3::new(6.0, 2.8, 2.0),
                down,
                None,
                Distribution::Spot(Spot::new(900.0, 0.3, 0.6).unwrap()),
            )
            .unwrap(),
        ),
        Light::Point(
            PointSource::new(
                DVec3::new(3.0, 2.7, 6.0),
                DVec3::new(0.3, -1.0, 0.1),
                None,
                Distribution::Tabulated(
                    Tabulated::uniform(10.0, vec![1000.0, 950.0, 800.0, 500.0, 200.0, 0.0])
                        .unwrap(),
                ),
            )
            .unwrap(),
        ),
        Light::Point(
            PointSource::new(
                DVec3::new(8.0, 2.6, 6.5),
                down,
                None,
                Distribution::CosinePower(CosinePower::new(500.0, 2.0).unwrap()),
            )
            .unwrap(),
        ),
        Light::Point(
            PointSource::new(
                DVec3::new(1.5, 1.5, 1.5),
                down,
                None,
                Distribution::Isotropic(Isotropic::new(100.0).unwrap()),
            )
            .unwrap(),
        ),
        Light::Directional(DirectionalSource::new(DVec3::new(0.3, -1.0, 0.2), 5000.0).unwrap()),
    ]
}

#[test]
fn light_plans_give_the_unplanned_illuminance_in_a_room() {
    let mut rng = Rng::new(77);
    let faces = room(&mut rng, DVec3::new(10.0, 3.0, 8.0), 1.0, 25);
    // A closed room: the sun lights nothing inside, which the plan must
    // agree with too.
    let occ = Occluders::new(faces.clone());
    let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
    let mut culled = 0;
    for light in lights() {
        let plan = LightPlan::new(&occ, &light, &normals);
        for _ in 0..500 {
            let face = (rng.next_u64() as usize % faces.len()) as u32;
            let p = point_on(&mut rng, &faces[face as usize]);
            let n = normals[face as usize];
            let planned = plan.illuminance(face, p, n);
            let unplanned = occ.visible_illuminance(p, n, &light, Some(face));
            assert!(
                (planned - unplanned).abs() <= SAME_REL * unplanned.max(f64::MIN_POSITIVE),
                "{light:?} face {face}: planned {planned} vs {unplanned}"
            );
            assert!(planned.is_finite() && planned >= 0.0);
        }
        let s = plan.stats();
        culled += s.queries_unlit + s.queries_unoccluded + s.queries_umbra_face;
        if let Light::Point(ps) = &light
            && !matches!(ps.distribution(), Distribution::Isotropic(_))
        {
            assert!(
                s.faces_outside_cone > 0,
                "{light:?}: no face outside its cone"
            );
        }
    }
    assert!(culled > 0);
}

#[test]
fn region_illuminance_given_the_kernels_is_the_per_point_illuminance_bit_for_bit() {
    // Clusters of receivers (as a pixel tile sees them) on the faces of a
    // cluttered room: region tests settle some clusters unoccluded or dark,
    // the rest are computed point by point; with the lights' own kernels
    // given (`illuminance_region_bounded`), an unoccluded receiver that sees
    // its source whole takes the given kernel instead of building the part.
    let mut rng = Rng::new(91);
    let faces = room(&mut rng, DVec3::new(10.0, 3.0, 8.0), 1.0, 40);
    let occ = Occluders::new(faces.clone());
    let normals: Vec<DVec3> = faces.iter().map(|f| normal_of(f)).collect();
    let (mut unoccluded, mut exact) = (0, 0);
    for light in lights() {
        let plan = LightPlan::new(&occ, &light, &normals);
        for q in 0..300 {
            let face = if q % 3 == 0 {
                (q / 3 % 6) as u32
            } else {
                (rng.next_u64() as usize % faces.len()) as u32
            };
            let poly = &faces[face as usize];
            let centre = point_on(&mut rng, poly);
            let spread = rng.range(0.001, 0.3);
            let points: Vec<DVec3> = (0..16)
                .map(|_| centre + (point_on(&mut rng, poly) - centre) * spread)
                .collect();
            let n = normals[face as usize];
            let kernels: Vec<f64> = points.iter().map(|&p| light.illuminance(p, n)).collect();
            let mut got = Vec::new();
            plan.illuminance_region_bounded(face, n, &points, &kernels, &mut got);
            for (i, &p) in points.iter().enumerate() {
                let own = plan.illuminance(face, p, n);
                assert_eq!(
                    got[i].to_bits(),
                    own.to_bits(),
                    "{light:?} cluster {q} point {i} face {face}: {} vs {own}",
                    got[i]
                );
            }
        }
        let s = plan.stats();
        unoccluded += s.queries_unoccluded_region + s.queries_unoccluded;
        exact += s.queries_exact;
    }
    // Both routes were taken: receivers settled or planned unoccluded, and
    // exact computations (some of which find no shadow and answer whole).
    assert!(
        unoccluded > 1000 && exact > 1000,
        "unoccluded {unoccluded}, exact {exact}"
    );
}

/// Sutherland–Hodgman in 2-D: the part of `poly` left of the directed line
/// a→b (written here, independently of the crate's 3-D clipping).
fn clip_left(poly: &[(f64, f64)], a: (f64, f64), b: (f64, f64)) -> Vec<(f64, f64)> {
    let side = |p: (f64, f64)| (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
    let mut out = Vec::new();
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let (sp, sq) = (side(p), side(q));
        if sp >= 0.0 {
            out.push(p);
        }
        if (sp > 0.0 && sq < 0.0) || (sp < 0.0 && sq > 0.0) {
            let t = sp / (sp - sq);
            out.push((p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)));
        }
    }
    out
}

#[test]
fn single_triangle_shadow_matches_its_central_projection_exactly() {
    // One triangle strictly between P and the source plane y = 2: its
    // shadow is its central projection from P, clipped to the source, so
    // E = E(source) − E(source ∩ projection) with no sampling at all.
    let mut rng = Rng::new(606);
    let ls = 800.0;
    let square = vec![
        DVec3::new(-1.0, 2.0, -1.0),
        DVec3::new(1.0, 2.0, -1.0),
        DVec3::new(1.0, 2.0, 1.0),
        DVec3::new(-1.0, 2.0, 1.0),
    ];
    let light = Light::Area(AreaSource::new(square.clone(), ls).unwrap());
    let mut worst = 0.0f64;
    let mut shadowed = 0;
    for _ in 0..200 {
        let p = rng.vec_in(DVec3::new(-0.5, 0.0, -0.5), DVec3::new(0.5, 0.2, 0.5));
        let n = (DVec3::Y + rng.unit() * 0.7).normalize();
        let tri = random_triangle(
            &mut rng,
            DVec3::new(-0.8, 0.6, -0.8),
            DVec3::new(0.8, 1.4, 0.8),
            0.1,
            0.5,
        );
        let project = |v: DVec3| {
            let x = p + (v - p) * ((2.0 - p.y) / (v.y - p.y));
            (x.x, x.z)
        };
        let mut t2: Vec<(f64, f64)> = tri.iter().map(|&v| project(v)).collect();
        let orient =
            (t2[1].0 - t2[0].0) * (t2[2].1 - t2[0].1) - (t2[1].1 - t2[0].1) * (t2[2].0 - t2[0].0);
        if orient < 0.0 {
            t2.swap(1, 2);
        }
        let mut shadow: Vec<(f64, f64)> = square.iter().map(|v| (v.x, v.z)).collect();
        for i in 0..3 {
            shadow = clip_left(&shadow, t2[i], t2[(i + 1) % 3]);
        }
        let shadow3: Vec<DVec3> = shadow.iter().map(|&(x, z)| DVec3::new(x, 2.0, z)).collect();
        let e_shadow = scanlux_photometry::polygon_illuminance_signed(&shadow3, p, n, ls);
        let oracle = light.illuminance(p, n) - e_shadow;
        let occ = Occluders::new(vec![tri]);
        let mine = occ.visible_illuminance(p, n, &light, None);
        let scale = std::f64::consts::PI * ls;
        let err = (mine - oracle).abs() / scale;
        assert!(
            err <= SAME_REL,
            "E {mine} vs exact {oracle} (rel to πLs {err:e})"
        );
        worst = worst.max(err);
        shadowed += usize::from(shadow.len() >= 3);
    }
    assert!(shadowed > 100, "{shadowed}");
    eprintln!("single-triangle shadows: worst |E − exact| / (π·Ls) = {worst:e}");
}
