//! Tests of the subdivision: refinement against tolerances, kinks, shadow
//! boundaries, crack-free shared edges and thread-count independence.

use std::collections::HashMap;

use super::*;
use scanlux_geom::Plane;

fn params(tolerance: f64) -> SubdivParams {
    SubdivParams {
        tolerance,
        floor: 1e-3,
        min_edge: 10.0,
        max_depth: 10,
        footprint: None,
    }
}

type Classify = fn(usize, u32, &[DVec3; 3], Option<&[u32]>) -> RegionTest;

/// A classifier's answer without a narrowed list.
fn answer(shadow: RegionShadow) -> RegionTest {
    RegionTest { shadow, near: None }
}

fn no_shadow(_: usize, _: u32, _: &[DVec3; 3], _: Option<&[u32]>) -> RegionTest {
    answer(RegionShadow::Unoccluded)
}

/// No shadow boundary anywhere.
const NEVER: Shadows<'static, Classify> = Shadows {
    lights: 1,
    classify: &(no_shadow as Classify),
};

fn square(x0: f64, x1: f64) -> Vec<DVec3> {
    vec![
        DVec3::new(x0, 0.0, 0.0),
        DVec3::new(x1, 0.0, 0.0),
        DVec3::new(x1, 1.0, 0.0),
        DVec3::new(x0, 1.0, 0.0),
    ]
}

/// Barycentric interpolation of a triangle's values at `p` (in its plane).
fn interp(t: &Tri<1>, p: DVec3) -> Option<f64> {
    let [a, b, c] = t.p;
    let n = (b - a).cross(c - a);
    let area = n.length_squared();
    let l0 = (b - p).cross(c - p).dot(n) / area;
    let l1 = (c - p).cross(a - p).dot(n) / area;
    let l2 = 1.0 - l0 - l1;
    let eps = -1e-12;
    (l0 >= eps && l1 >= eps && l2 >= eps).then(|| l0 * t.v[0][0] + l1 * t.v[1][0] + l2 * t.v[2][0])
}

#[test]
fn steps_are_refined_to_the_limit_and_marked_unresolved() {
    // A hard step (like a point source's shadow edge) at y = 0.37.
    let f = |_: usize, p: DVec3, _: &[RegionShadow]| [if p.y < 0.37 { 1.0 } else { 2.0 }];
    let mut p = params(0.01);
    p.max_depth = 6;
    let (tris, stats) = subdivide(&[square(0.0, 1.0)], &p, &[], &f, &NEVER);
    assert!(stats.unresolved > 0);
    for t in &tris {
        let lo = t.p.iter().map(|q| q.y).fold(f64::INFINITY, f64::min);
        let hi = t.p.iter().map(|q| q.y).fold(f64::NEG_INFINITY, f64::max);
        if t.exact {
            // Only triangles at the step are unresolved, and they are small.
            assert!(hi - lo <= 1.0 / 64.0 + 1e-12 && lo <= 0.37 && hi >= 0.37 - 1.0 / 64.0);
        }
        if lo > 0.37 + 1.0 / 32.0 || hi < 0.37 - 1.0 / 32.0 {
            assert!(!t.exact);
        }
    }
}

#[test]
fn steps_stop_at_triangles_small_on_screen() {
    // The same step seen from 10 m with 1 cm pixels at unit distance
    // (10 cm at the square): the unit square covers 100 pixels, so
    // splits stop at triangles of 100 / 2 / 4ᵏ ≤ 8 pixels, before the
    // depth limit, and nothing that small is sampled or classified.
    let f = |_: usize, p: DVec3, _: &[RegionShadow]| [if p.y < 0.37 { 1.0 } else { 2.0 }];
    let mut p = params(0.01);
    p.max_depth = 6;
    p.footprint = Some(Footprint {
        eye: DVec3::new(0.5, 0.5, 10.0),
        pixel_at_unit_distance: 0.01,
    });
    let counted = std::sync::atomic::AtomicUsize::new(0);
    let classify = |_: usize, _: u32, _: &[DVec3; 3], _: Option<&[u32]>| {
        counted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        answer(RegionShadow::Unoccluded)
    };
    let shadows = Shadows {
        lights: 1,
        classify: &classify,
    };
    let (tris, stats) = subdivide(&[square(0.0, 1.0)], &p, &[], &f, &shadows);
    assert!(stats.small_leaves > 0 && stats.small_leaves == stats.unresolved);
    for t in tris.iter().filter(|t| t.exact) {
        let area = 0.5 * (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]).length();
        // 8 pixels of (0.1 m)² at most, seen from about 10 m.
        assert!(area <= 8.0 * 0.1 * 0.1 && area > 8.0 * 0.1 * 0.1 / 4.0 * 0.9);
    }
    // Classified: the triangles bigger than that, none of the small ones.
    assert_eq!(
        counted.into_inner(),
        stats.shadow_tests,
        "every classification is counted"
    );
    assert!(stats.shadow_tests < stats.triangles);
}

#[test]
fn linear_fields_need_no_refinement() {
    let f = |_: usize, p: DVec3, _: &[RegionShadow]| [1.0 + 2.0 * p.x + 3.0 * p.y];
    let (tris, stats) = subdivide(&[square(0.0, 1.0)], &params(1e-6), &[], &f, &NEVER);
    assert_eq!(tris.len(), 2);
    assert_eq!(stats.vertices, 4);
}

#[test]
fn interpolation_error_meets_the_tolerance_on_a_smooth_peak() {
    // A point-source-like field: E = 1 / (d² + r²)^(3/2) with d = 0.3.
    let f = |_: usize, p: DVec3, _: &[RegionShadow]| {
        let r2 = (p.x - 0.4).powi(2) + (p.y - 0.6).powi(2);
        [0.3 / (0.09 + r2).powf(1.5)]
    };
    for tol in [0.05, 0.01, 0.002] {
        let (tris, _) = subdivide(&[square(0.0, 1.0)], &params(tol), &[], &f, &NEVER);
        let mut worst: f64 = 0.0;
        for i in 0..=100 {
            for j in 0..=100 {
                let p = DVec3::new(f64::from(i) / 100.0, f64::from(j) / 100.0, 0.0);
                let exact = f(0, p, &[])[0];
                let g = tris.iter().find_map(|t| interp(t, p)).expect("covered");
                worst = worst.max((g - exact).abs() / exact.max(1e-3));
            }
        }
        assert!(
            worst <= tol,
            "tolerance {tol}: worst relative error {worst}"
        );
    }
}

#[test]
fn kinks_on_a_given_plane_are_found_and_refined() {
    // E = 1 + 10·max(x − 0.3, 0): linear on both sides of the plane
    // x = 0.3, with a kink on it. Refinement concentrates on the kink and
    // the error meets the tolerance.
    let f = |_: usize, p: DVec3, _: &[RegionShadow]| [1.0 + 10.0 * (p.x - 0.3).max(0.0)];
    let plane = Plane::from_point_normal(DVec3::new(0.3, 0.0, 0.0), DVec3::X).unwrap();
    let tol = 0.01;
    let (tris, _) = subdivide(
        &[square(0.0, 1.0)],
        &params(tol),
        &[Kink::Plane(plane)],
        &f,
        &NEVER,
    );
    let mut worst: f64 = 0.0;
    for i in 0..=200 {
        for j in 0..=20 {
            let p = DVec3::new(f64::from(i) / 200.0, f64::from(j) / 20.0, 0.0);
            let g = tris.iter().find_map(|t| interp(t, p)).expect("covered");
            worst = worst.max((g - f(0, p, &[])[0]).abs() / f(0, p, &[])[0]);
        }
    }
    assert!(worst <= tol, "worst {worst}");
    // Away from the kink nothing is refined: the field is linear there.
    let far = tris
        .iter()
        .filter(|t| t.p.iter().all(|q| q.x > 0.6))
        .count();
    assert!(far < 40, "{far} triangles right of x = 0.6");
}

#[test]
fn shared_edges_match_vertex_for_vertex() {
    // Two faces sharing the edge x = 1; only the left one has a sharp feature.
    let f = |face: usize, p: DVec3, _: &[RegionShadow]| {
        if face == 0 {
            [1.0 / (0.01 + (p.x - 0.9).powi(2) + (p.y - 0.5).powi(2))]
        } else {
            [1.0]
        }
    };
    let faces = [square(0.0, 1.0), square(1.0, 2.0)];
    let (tris, stats) = subdivide(&faces, &params(0.01), &[], &f, &NEVER);
    assert!(stats.conformed > 0);
    // Every triangle edge on x = 1, collected per side, gives the same set of
    // segments: no vertex of one side lies inside an edge of the other.
    let mut sides: [Vec<(u64, u64)>; 2] = [Vec::new(), Vec::new()];
    for t in &tris {
        for k in 0..3 {
            let (p, q) = (t.p[k], t.p[(k + 1) % 3]);
            if p.x == 1.0 && q.x == 1.0 {
                let (lo, hi) = if p.y < q.y { (p.y, q.y) } else { (q.y, p.y) };
                sides[t.face as usize].push((lo.to_bits(), hi.to_bits()));
            }
        }
    }
    for s in &mut sides {
        s.sort_unstable();
    }
    assert!(sides[0].len() > 2);
    assert_eq!(sides[0], sides[1]);
    // And inside one face: every interior edge is used by exactly two triangles.
    let mut count: HashMap<(Key, Key), usize> = HashMap::new();
    for t in tris.iter().filter(|t| t.face == 0) {
        for k in 0..3 {
            let (p, q) = (key(t.p[k]), key(t.p[(k + 1) % 3]));
            *count
                .entry(if p < q { (p, q) } else { (q, p) })
                .or_default() += 1;
        }
    }
    for ((p, q), n) in count {
        let on_boundary = |k: Key| {
            let x = f64::from_bits(k[0]);
            let y = f64::from_bits(k[1]);
            (x, y)
        };
        let (p, q) = (on_boundary(p), on_boundary(q));
        let boundary = (p.0 == q.0 && (p.0 == 0.0 || p.0 == 1.0))
            || (p.1 == q.1 && (p.1 == 0.0 || p.1 == 1.0));
        assert_eq!(n, if boundary { 1 } else { 2 }, "edge {p:?}–{q:?}");
    }
}

#[test]
fn same_output_for_one_and_two_threads() {
    let f = |face: usize, p: DVec3, _: &[RegionShadow]| {
        [(face as f64 + 1.0) / (0.05 + p.length_squared())]
    };
    let faces = [square(0.0, 1.0), square(1.0, 2.0), square(-1.0, 0.0)];
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| subdivide(&faces, &params(0.01), &[], &f, &NEVER))
    };
    assert_eq!(run(1), run(2));
}

/// A sliver of light 0.4 < y < 0.41 on a dark square: too thin for any
/// sample point of a coarse mesh to land in.
fn sliver(_: usize, p: DVec3, _: &[RegionShadow]) -> [f64; 1] {
    [if p.y > 0.4 && p.y < 0.41 { 1.0 } else { 0.0 }]
}

/// The classifier a visibility plan would give for the sliver: dark or
/// lit for certain away from its edges, unknown across them.
fn sliver_classes(_: usize, _: u32, t: &[DVec3; 3], _: Option<&[u32]>) -> RegionTest {
    let lo = t.iter().map(|q| q.y).fold(f64::INFINITY, f64::min);
    let hi = t.iter().map(|q| q.y).fold(f64::NEG_INFINITY, f64::max);
    answer(if hi <= 0.4 || lo >= 0.41 {
        RegionShadow::Dark
    } else if lo >= 0.4 && hi <= 0.41 {
        RegionShadow::Unoccluded
    } else {
        RegionShadow::Partial
    })
}

#[test]
fn shadow_boundaries_are_shaded_exactly_where_samples_cannot_see_them() {
    let mut p = params(0.01);
    p.min_edge = 0.5;
    // Without the classifier the samples miss the sliver: all zeros.
    let (blind, _) = subdivide(&[square(0.0, 1.0)], &p, &[], &sliver, &NEVER);
    assert!(
        blind
            .iter()
            .all(|t| !t.exact && t.v.iter().all(|v| v[0] == 0.0))
    );
    // With it, every point is either in an exact triangle or
    // interpolated right, and the sliver's edges are shaded exactly.
    let shadows = Shadows {
        lights: 1,
        classify: &(sliver_classes as Classify),
    };
    let (tris, stats) = subdivide(&[square(0.0, 1.0)], &p, &[], &sliver, &shadows);
    assert!(stats.shadowed_leaves > 0 && stats.shadowed_leaves == stats.unresolved);
    for i in 0..=100 {
        for y in [0.1, 0.3999, 0.4001, 0.405, 0.4099, 0.4101, 0.7] {
            let q = DVec3::new(f64::from(i) / 100.0, y, 0.0);
            for t in tris.iter().filter(|t| !t.exact) {
                if let Some(g) = interp(t, q) {
                    // Barycentric rounding only.
                    assert!((g - sliver(0, q, &[])[0]).abs() < 1e-12, "{q:?}: {g}");
                }
            }
        }
    }
    assert!(
        tris.iter()
            .any(|t| !t.exact && t.p.iter().all(|q| q.y < 0.3))
    );
    // Exact triangles carry no vertex values (never used).
    assert!(tris.iter().filter(|t| t.exact).all(|t| t.v == [[0.0]; 3]));
}

#[test]
fn evaluations_are_told_what_is_known_about_each_light() {
    // Interpolated triangles are only ever evaluated with every light
    // known (dark or unoccluded); unknown lights would need shadow tests.
    let seen = std::sync::Mutex::new(Vec::new());
    let f = |face: usize, p: DVec3, known: &[RegionShadow]| {
        seen.lock().unwrap().extend_from_slice(known);
        sliver(face, p, known)
    };
    let mut p = params(0.01);
    p.min_edge = 0.5;
    let shadows = Shadows {
        lights: 1,
        classify: &(sliver_classes as Classify),
    };
    subdivide(&[square(0.0, 1.0)], &p, &[], &f, &shadows);
    let seen = seen.into_inner().unwrap();
    assert!(!seen.is_empty());
    assert!(seen.iter().all(|&k| k != RegionShadow::Partial));
    assert!(seen.contains(&RegionShadow::Dark));
}

#[test]
fn a_partial_triangles_narrowed_list_reaches_the_tests_of_its_parts() {
    // Each partial answer hands out a list naming the triangle it was
    // found for; every test given a list must be of a part of that triangle.
    let found = std::sync::Mutex::new(Vec::<[DVec3; 3]>::new());
    let given = std::sync::Mutex::new(Vec::<([DVec3; 3], u32)>::new());
    let classify = |face: usize, l: u32, t: &[DVec3; 3], within: Option<&[u32]>| {
        if let Some(&[id]) = within {
            given.lock().unwrap().push((*t, id));
        }
        let mut answer = sliver_classes(face, l, t, within);
        if answer.shadow == RegionShadow::Partial {
            let mut found = found.lock().unwrap();
            answer.near = Some(vec![found.len() as u32]);
            found.push(*t);
        }
        answer
    };
    let mut p = params(0.01);
    p.min_edge = 0.5;
    let shadows = Shadows {
        lights: 1,
        classify: &classify,
    };
    subdivide(&[square(0.0, 1.0)], &p, &[], &sliver, &shadows);
    let (found, given) = (found.into_inner().unwrap(), given.into_inner().unwrap());
    assert!(given.len() > 10, "{} tests were given a list", given.len());
    let inside = |q: DVec3, [a, b, c]: [DVec3; 3]| {
        let area = |x: DVec3, y: DVec3, z: DVec3| (y - x).cross(z - x).z;
        let whole = area(a, b, c);
        [area(q, b, c), area(a, q, c), area(a, b, q)]
            .iter()
            .all(|&w| w / whole >= -1e-12)
    };
    for (t, id) in given {
        let parent = found[id as usize];
        assert!(
            t.iter().all(|&q| inside(q, parent)),
            "{t:?} not in {parent:?}"
        );
    }
}

#[test]
fn kink_lookup_keeps_every_straddling_key_of_a_long_table() {
    // 18,001 keys every 0.01° from a source above the unit square, in
    // two runs (two sources), and a plane between them.
    let mut kinks = Vec::new();
    let apex = DVec3::new(0.5, 0.5, 0.6);
    for (axis, _) in [(-DVec3::Z, 0), (DVec3::new(0.6, 0.0, -0.8), 1)] {
        for k in 1..18_000 {
            let (sin, cos) = (f64::from(k) * 0.01).to_radians().sin_cos();
            kinks.push(Kink::Cone {
                bend: f64::INFINITY,
                apex,
                axis,
                cos,
                sin,
            });
        }
        kinks.push(Kink::Plane(
            Plane::from_point_normal(DVec3::new(0.3, 0.0, 0.0), DVec3::X).unwrap(),
        ));
    }
    let index = KinkIndex::new(&kinks);
    assert_eq!(index.runs.len(), 4);
    let mut seed = 0x2545_F491_4F6C_DD1Du64;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut out = Vec::new();
    for _ in 0..300 {
        let c = DVec3::new(rnd(), rnd(), 0.0);
        let r = 10f64.powf(-4.0 * rnd());
        let t = [0, 1, 2].map(|_| c + DVec3::new(rnd() - 0.5, rnd() - 0.5, 0.0) * r);
        let longest = (t[0] - t[1])
            .length()
            .max((t[1] - t[2]).length())
            .max((t[2] - t[0]).length());
        let eps = STRADDLE_REL * longest;
        index.candidates(&t, 0.0, &mut out);
        assert!(out.windows(2).all(|w| w[0] < w[1]));
        for (k, kink) in kinks.iter().enumerate() {
            let d = t.map(|p| kink.side(p));
            if d.iter().any(|&x| x > eps) && d.iter().any(|&x| x < -eps) {
                assert!(out.binary_search(&k).is_ok(), "kink {k} straddles {t:?}");
            }
        }
        // Small triangles see a few keys, not the whole table.
        if r < 1e-3 {
            assert!(out.len() < 200, "{} candidates for r = {r}", out.len());
        }
    }
}

#[test]
fn kink_cones_are_found_and_refined() {
    // A spot-like corner: E = 1 + 20·max(cos θ − cos 30°, 0) for θ from
    // the axis −z of a point 0.6 above (0.5, 0.5, 0): a kink on a circle
    // of radius 0.6·tan 30° ≈ 0.35.
    let apex = DVec3::new(0.5, 0.5, 0.6);
    let cos30 = 30f64.to_radians().cos();
    let f = |_: usize, p: DVec3, _: &[RegionShadow]| {
        let c = (p - apex).normalize().dot(DVec3::NEG_Z);
        [1.0 + 20.0 * (c - cos30).max(0.0)]
    };
    let kink = Kink::Cone {
        apex,
        axis: DVec3::NEG_Z,
        cos: cos30,
        sin: 0.5,
        bend: f64::INFINITY,
    };
    // The crossing lies on the cone.
    let (a, b) = (DVec3::new(0.5, 0.5, 0.0), DVec3::new(1.0, 0.5, 0.0));
    let x = kink.crossing(a, b, kink.side(a), kink.side(b));
    let r = 0.6 * 30f64.to_radians().tan();
    assert!((0.5 + 0.5 * x - (0.5 + r)).abs() < 1e-12, "{x}");
    let tol = 0.01;
    let mut p = params(tol);
    p.min_edge = 0.5;
    let (tris, stats) = subdivide(&[square(0.0, 1.0)], &p, &[kink], &f, &NEVER);
    let mut worst: f64 = 0.0;
    for i in 0..=80 {
        for j in 0..=80 {
            let q = DVec3::new(f64::from(i) / 80.0, f64::from(j) / 80.0, 0.0);
            let exact = f(0, q, &[])[0];
            // Unresolved triangles are shaded exactly by the caller.
            let g = tris
                .iter()
                .find_map(|t| interp(t, q).map(|g| if t.exact { exact } else { g }))
                .expect("covered");
            worst = worst.max((g - exact).abs() / exact);
        }
    }
    assert!(worst <= tol, "worst {worst}");
    // Refinement follows the circle; only a few triangles on it are left
    // to exact shading.
    assert!(stats.unresolved * 20 < stats.triangles, "{stats:?}");
}
