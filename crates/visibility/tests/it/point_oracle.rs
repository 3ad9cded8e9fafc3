//! Point visibility against brute-force ray casting, and robustness far
//! from the origin.

use crate::common::*;
use scanlux_geom::{DVec3, polygon};
use scanlux_visibility::{Acceleration, Occluders};

/// Visible length (fraction of the source) of the same scene at the origin
/// and shifted by 1e5 m: coordinates of 1e5 m carry ≈ 1.5e-11 m of rounding,
/// so parameters agree to about that over a 2 m source; 1e-8 leaves room for
/// the rounding of the chord and clipping arithmetic.
const OFFSET_LENGTH: f64 = 1e-8;
/// Visible area (m²) of a 1 m² source in the same two scenes: the same
/// rounding on every piece's vertices, times the pieces' perimeter.
const OFFSET_AREA_M2: f64 = 1e-7;

#[test]
fn random_segments_match_brute_force_ray_casts() {
    let mut rng = Rng::new(31337);
    let mut blocked = 0;
    let mut total = 0;
    for &count in &[10usize, 50, 200] {
        let polys: Vec<Vec<DVec3>> = (0..count)
            .map(|_| random_triangle(&mut rng, DVec3::splat(-1.0), DVec3::splat(1.0), 0.05, 0.5))
            .collect();
        let bvh = Occluders::new(polys.clone());
        let brute = Occluders::with_acceleration(polys.clone(), Acceleration::BruteForce);
        for _ in 0..2000 {
            let p = rng.vec_in(DVec3::splat(-1.2), DVec3::splat(1.2));
            let s = rng.vec_in(DVec3::splat(-1.2), DVec3::splat(1.2));
            let n = (s - p).normalize() + rng.unit() * 0.5;
            let oracle = sees(p, n, s, &polys, None);
            assert_eq!(bvh.point_visible(p, n, s, None), oracle, "{p} → {s}");
            assert_eq!(brute.point_visible(p, n, s, None), oracle);
            total += 1;
            blocked += usize::from(!oracle);
        }
    }
    // Both outcomes are exercised.
    assert!(
        blocked > total / 10 && blocked < total * 9 / 10,
        "{blocked}/{total}"
    );
}

#[test]
fn answers_survive_coordinates_offset_by_1e5_metres() {
    let mut rng = Rng::new(5);
    let polys: Vec<Vec<DVec3>> = (0..60)
        .map(|_| {
            random_triangle(
                &mut rng,
                DVec3::new(-1.0, 0.3, -1.0),
                DVec3::new(1.0, 1.7, 1.0),
                0.05,
                0.3,
            )
        })
        .collect();
    let offset = DVec3::new(1e5, -1e5, 1e5);
    let shifted: Vec<Vec<DVec3>> = polys
        .iter()
        .map(|p| p.iter().map(|&v| v + offset).collect())
        .collect();
    let here = Occluders::new(polys);
    let there = Occluders::new(shifted);
    let (a, b) = (DVec3::new(-1.0, 2.0, 0.1), DVec3::new(1.0, 2.0, -0.1));
    let source = vec![
        DVec3::new(-0.5, 2.0, -0.5),
        DVec3::new(0.5, 2.0, -0.5),
        DVec3::new(0.5, 2.0, 0.5),
        DVec3::new(-0.5, 2.0, 0.5),
    ];
    let source_there: Vec<DVec3> = source.iter().map(|&v| v + offset).collect();
    let area = |pieces: &[(Vec<DVec3>, f64)]| -> f64 {
        pieces.iter().map(|(p, s)| s * polygon::area(p)).sum()
    };
    for _ in 0..50 {
        let p = rng.vec_in(DVec3::new(-0.5, 0.0, -0.5), DVec3::new(0.5, 0.0, 0.5));
        let n = DVec3::Y;
        let l0 = total_length(&here.linear_visible_intervals(p, n, a, b, None));
        let l1 = total_length(&there.linear_visible_intervals(
            p + offset,
            n,
            a + offset,
            b + offset,
            None,
        ));
        assert!((l0 - l1).abs() < OFFSET_LENGTH, "{l0} vs {l1}");
        let a0 = area(&here.area_visible_pieces(p, n, &source, None));
        let a1 = area(&there.area_visible_pieces(p + offset, n, &source_there, None));
        assert!((a0 - a1).abs() < OFFSET_AREA_M2, "{a0} vs {a1}");
        let s = DVec3::new(0.1, 2.0, 0.2);
        assert_eq!(
            here.point_visible(p, n, s, None),
            there.point_visible(p + offset, n, s + offset, None)
        );
    }
}

#[test]
fn directional_visibility_matches_a_far_ray() {
    let mut rng = Rng::new(8);
    let polys: Vec<Vec<DVec3>> = (0..100)
        .map(|_| random_triangle(&mut rng, DVec3::splat(-1.0), DVec3::splat(1.0), 0.05, 0.4))
        .collect();
    let occ = Occluders::new(polys.clone());
    let mut blocked = 0;
    for _ in 0..1000 {
        let p = rng.vec_in(DVec3::splat(-1.0), DVec3::splat(1.0));
        let dir = rng.unit();
        let n = (dir + rng.unit() * 0.3).normalize();
        let oracle = sees(p, n, p + dir * 100.0, &polys, None);
        assert_eq!(occ.direction_visible(p, n, dir, None), oracle);
        blocked += usize::from(!oracle);
    }
    assert!(blocked > 100 && blocked < 900, "{blocked}");
}
