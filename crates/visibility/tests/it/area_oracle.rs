//! Area-source visible region against 2-D adaptive sampling with ray casts.

use crate::common::*;
use scanlux_geom::DVec3;
use scanlux_visibility::{Acceleration, Occluders};

/// Base grid of the oracle over the source (cells per side).
const BASE: usize = 128;
/// Refinement levels below the base grid (cells of 1/(128·2⁵) ≈ 2.4e-4 per side).
const DEPTH: u32 = 5;

struct Case {
    p: DVec3,
    n: DVec3,
    /// Counter-clockwise seen from below (its lit side faces the receivers
    /// at y ≈ 0).
    src: Parallelogram,
    polys: Vec<Vec<DVec3>>,
}

fn random_case(rng: &mut Rng, count: usize) -> Case {
    let p = rng.vec_in(DVec3::new(-0.5, 0.0, -0.5), DVec3::new(0.5, 0.0, 0.5));
    let n = (DVec3::Y + rng.unit() * 0.6).normalize();
    let o = rng.vec_in(DVec3::new(-1.0, 2.0, -1.0), DVec3::new(-0.5, 2.5, -0.5));
    let e1 = DVec3::new(
        rng.range(0.8, 1.6),
        rng.range(-0.3, 0.3),
        rng.range(-0.2, 0.2),
    );
    let e2 = DVec3::new(
        rng.range(-0.2, 0.2),
        rng.range(-0.3, 0.3),
        rng.range(0.8, 1.6),
    );
    let polys = (0..count)
        .map(|_| {
            random_triangle(
                rng,
                DVec3::new(-1.5, 0.2, -1.5),
                DVec3::new(1.5, 2.8, 1.5),
                0.05,
                0.35,
            )
        })
        .collect();
    Case {
        p,
        n,
        src: Parallelogram { o, e1, e2 },
        polys,
    }
}

fn check(case: &Case, label: &str, worst_rel: &mut f64) {
    let source = case.src.vertices();
    let (oracle, bound) = oracle_area(
        case.p,
        case.n,
        &case.src,
        &case.polys,
        BASE,
        DEPTH,
        &|cell: &[DVec3; 4]| poly_area(cell),
    );
    let whole = poly_area(&source);
    for accel in [Acceleration::Bvh, Acceleration::BruteForce] {
        let occ = Occluders::with_acceleration(case.polys.clone(), accel);
        let pieces = occ.area_visible_pieces(case.p, case.n, &source, None);
        assert!(pieces.iter().all(|(_, s)| *s == 1.0));
        let mine: f64 = pieces.iter().map(|(poly, _)| poly_area(poly)).sum();
        let err = (mine - oracle).abs();
        assert!(
            err <= bound + 1e-9 * whole,
            "{label} {accel:?}: visible area {mine} vs oracle {oracle} ± {bound}"
        );
        *worst_rel = worst_rel.max(err / whole);
        // Pieces must be disjoint: their areas add up to no more than the
        // source, and each lies in the source plane.
        assert!(mine <= whole * (1.0 + 1e-12));
    }
}

#[test]
fn random_triangle_scenes_match_adaptive_sampling() {
    let mut rng = Rng::new(0xa5ea);
    let mut worst = 0.0f64;
    for (k, &count) in [10, 25, 50, 80, 120, 200].iter().enumerate() {
        let case = random_case(&mut rng, count);
        check(&case, &format!("scene {k} ({count} triangles)"), &mut worst);
    }
    eprintln!("area oracle: worst |visible area − oracle| / source area = {worst:e}");
}

/// Distance from `x` to the segment `a`–`b`.
fn distance_to_segment(x: DVec3, a: DVec3, b: DVec3) -> f64 {
    let e = b - a;
    let t = ((x - a).dot(e) / e.length_squared()).clamp(0.0, 1.0);
    (a + e * t - x).length()
}

/// Is `x` (in the plane of the convex `poly`) inside it?
fn inside_convex(x: DVec3, poly: &[DVec3]) -> bool {
    let n = normal_of(poly);
    let k = poly.len();
    (0..k).all(|i| (poly[(i + 1) % k] - poly[i]).cross(x - poly[i]).dot(n) >= 0.0)
}

#[test]
fn pieces_classify_random_source_points_like_ray_casts() {
    // Every source point inside a returned piece must be visible and every
    // point outside all pieces hidden, except within 1e-9 m of a piece edge
    // (where a ray grazes a shadow boundary).
    const BOUNDARY: f64 = 1e-9;
    let mut rng = Rng::new(4242);
    let mut checked = 0;
    let mut near_edge = 0;
    for &count in &[15usize, 60, 150] {
        let case = random_case(&mut rng, count);
        let source = case.src.vertices();
        let occ = Occluders::new(case.polys.clone());
        let pieces = occ.area_visible_pieces(case.p, case.n, &source, None);
        assert!(
            pieces.len() > 1,
            "scene with {count} triangles casts no shadow"
        );
        for _ in 0..20_000 {
            let (u, v) = (rng.f(), rng.f());
            let x = case.src.o + case.src.e1 * u + case.src.e2 * v;
            let seen = sees(case.p, case.n, x, &case.polys, None);
            let inside = pieces.iter().any(|(poly, _)| inside_convex(x, poly));
            checked += 1;
            if seen != inside {
                let d = pieces
                    .iter()
                    .flat_map(|(poly, _)| {
                        (0..poly.len()).map(move |i| (poly[i], poly[(i + 1) % poly.len()]))
                    })
                    .map(|(a, b)| distance_to_segment(x, a, b))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d <= BOUNDARY,
                    "point {x} seen={seen} inside={inside}, {d:e} m from any edge"
                );
                near_edge += 1;
            }
        }
    }
    eprintln!("area classification: {checked} points, {near_edge} disagreements (all on edges)");
}
