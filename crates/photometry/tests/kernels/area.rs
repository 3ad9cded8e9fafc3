//! Area (polygon) kernel against the reference double quadrature.

use std::f64::consts::TAU;

use proptest::prelude::*;
use scanlux_geom::{DMat3, DVec3};
use scanlux_photometry::{AreaSource, PhotometryError, polygon_illuminance_signed};

use crate::reference::polygon_illuminance;
use crate::support::{FLOOR, QUAD_REL, REL_TOL, accept, record, rel_err, run_cases};

fn unit(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// A convex polygon: `k` points on an ellipse (semi-axes `ax`, `ay`) at
/// sorted angles, counter-clockwise about +z, then rotated and moved.
pub fn convex_polygon(angles: &[f64], ax: f64, ay: f64, rot: DMat3, centre: DVec3) -> Vec<DVec3> {
    let mut a: Vec<f64> = angles.to_vec();
    a.sort_by(f64::total_cmp);
    a.iter()
        .map(|&t| centre + rot * DVec3::new(ax * t.cos(), ay * t.sin(), 0.0))
        .collect()
}

/// Absolute accuracy asked of the oracle for a 1000 cd/m² source: far
/// below the comparison floor (FLOOR × Ls), so where the floor applies the
/// oracle's own error cannot show.
const ORACLE_ABS: f64 = 1e-3 * REL_TOL * FLOOR * 1000.0;

pub fn rotation(axis: DVec3, angle: f64) -> DMat3 {
    DMat3::from_axis_angle(axis.normalize(), angle)
}

#[test]
fn area_closed_form_matches_quadrature() {
    let strategy = (
        prop::collection::vec(0.0f64..TAU, 3..=7),
        (0.3f64..1.5, 0.3f64..1.5),
        (crate::support::angles(), 0.0f64..TAU),
        prop::array::uniform3(-1.5f64..1.5),
        0.1f64..2.0,
        crate::support::angles(),
    );
    let clipped = std::cell::Cell::new(0u32);
    let worst = run_cases(
        400,
        strategy,
        |(angles, (ax, ay), ((rt, rp), ra), off, height, (nt, np)), worst| {
            // Skip slivers: every turn of the polygon must be clearly convex.
            let mut s = angles.clone();
            s.sort_by(f64::total_cmp);
            let gaps_ok =
                s.windows(2).all(|w| w[1] - w[0] > 0.05) && (s[0] + TAU - s[s.len() - 1]) > 0.05;
            prop_assume!(gaps_ok);
            let rot = rotation(unit(rt, rp), ra);
            let poly = convex_polygon(&angles, ax, ay, rot, DVec3::new(0.3, -0.2, 0.5));
            let normal = rot * DVec3::Z;
            let p = DVec3::new(0.3, -0.2, 0.5)
                + rot * DVec3::from_array(off).with_z(0.0)
                + normal * height;
            let n = unit(nt, np);
            let src = AreaSource::new(poly.clone(), 1000.0).unwrap();
            let e = src.illuminance(p, n);
            let q = polygon_illuminance(&poly, 1000.0, p, n, QUAD_REL, ORACLE_ABS);
            prop_assert!(q.converged, "reference did not converge");
            // Local scale: π·Ls, the illuminance under a source filling the hemisphere.
            let (err, ok) = accept(e, q.value, std::f64::consts::PI * 1000.0);
            record(worst, err);
            prop_assert!(
                ok,
                "E {e} vs {} ({err:e}) poly {:?} p {:?} n {:?}",
                q.value,
                poly.iter().map(|v| v.to_array()).collect::<Vec<_>>(),
                p.to_array(),
                n.to_array()
            );
            if poly.iter().any(|&v| n.dot(v - p) < 0.0) && poly.iter().any(|&v| n.dot(v - p) > 0.0)
            {
                clipped.set(clipped.get() + 1);
            }
            Ok(())
        },
    );
    eprintln!(
        "area kernel worst relative error: {worst:.2e} ({} horizon-clipped cases)",
        clipped.get()
    );
    assert!(clipped.get() > 20);
}

/// Rounding steps per Lambert edge term (difference, cross product, length,
/// atan2, dot, division — each within an ulp or two): the constant C of
/// the backward-error bound C·κ·ε used for horizon slivers.
const ULPS_PER_TERM: f64 = 8.0;

/// κ = Σ|γᵢ n·ĉᵢ| / |Σ γᵢ n·ĉᵢ| over the horizon-clipped polygon (clipped
/// here with scanlux-geom's Sutherland–Hodgman, not the kernel's code):
/// how much Lambert's sum cancels, hence how far rounding of its terms is
/// amplified in E.
fn lambert_condition(poly: &[DVec3], p: DVec3, n: DVec3) -> f64 {
    let clipped = scanlux_geom::clip_to_front(poly, p, n);
    let (mut sum, mut abs) = (0.0, 0.0);
    for i in 0..clipped.len() {
        let (a, b) = (clipped[i] - p, clipped[(i + 1) % clipped.len()] - p);
        let c = a.cross(b);
        if c.length() > 0.0 {
            let t = c.length().atan2(a.dot(b)) * n.dot(c) / c.length();
            sum += t;
            abs += t.abs();
        }
    }
    abs / sum.abs().max(1e-300)
}

#[test]
fn area_horizon_slivers_match_quadrature() {
    // The receiver's horizon passes just below one vertex (height δ·|q|),
    // leaving a sliver: Lambert's edge terms then cancel by a factor κ up
    // to ~1e9, and no f64 evaluation of the formula is better than κ·ε.
    // This regime MISSES the 1e-10 between the floor and E ≈ 1e-4
    // of the scale: the test holds the kernel to 1e-10 or to the
    // backward-error bound C·κ·ε, whichever is larger, and reports both.
    let strategy = (
        prop::collection::vec(0.0f64..TAU, 3..=6),
        ((crate::support::angles()), 0.0f64..TAU),
        prop::array::uniform3(-1.5f64..1.5),
        0.1f64..2.0,
        crate::support::angles(),
        (-6.0f64..-1.0, 0usize..6),
    );
    let above = std::cell::Cell::new(0u32);
    let beyond_target = std::cell::Cell::new(0u32);
    let worst_vs_bound = std::cell::Cell::new(0.0f64);
    let worst = run_cases(
        100,
        strategy,
        |(angles, ((rt, rp), ra), off, height, (nt, np), (log_delta, k)), worst| {
            let mut s = angles.clone();
            s.sort_by(f64::total_cmp);
            prop_assume!(
                s.windows(2).all(|w| w[1] - w[0] > 0.05) && (s[0] + TAU - s[s.len() - 1]) > 0.05
            );
            let rot = rotation(unit(rt, rp), ra);
            let poly = convex_polygon(&angles, 1.0, 0.7, rot, DVec3::ZERO);
            let normal = rot * DVec3::Z;
            let p = rot * DVec3::from_array(off).with_z(0.0) + normal * height;
            let q = (poly[k % poly.len()] - p).normalize();
            let delta = 10f64.powf(log_delta);
            let n0 = unit(nt, np);
            let n = (n0 - q * n0.dot(q))
                .try_normalize()
                .unwrap_or(q.any_orthonormal_vector());
            let n = (n + q * delta).normalize();
            let src = AreaSource::new(poly.clone(), 1000.0).unwrap();
            let e = src.illuminance(p, n);
            let r = polygon_illuminance(&poly, 1000.0, p, n, QUAD_REL, ORACLE_ABS);
            prop_assert!(r.converged, "reference did not converge");
            let scale = std::f64::consts::PI * 1000.0;
            let (err, ok) = accept(e, r.value, scale);
            if r.value >= FLOOR * scale {
                above.set(above.get() + 1);
                record(worst, err);
                let bound = ULPS_PER_TERM * lambert_condition(&poly, p, n) * f64::EPSILON;
                record(&worst_vs_bound, err / bound.max(REL_TOL));
                if !ok {
                    beyond_target.set(beyond_target.get() + 1);
                }
                prop_assert!(
                    err <= bound.max(REL_TOL),
                    "E {e} vs {} ({err:e}, bound {bound:e})",
                    r.value
                );
            } else {
                prop_assert!(ok, "below the floor: E {e} vs {}", r.value);
            }
            Ok(())
        },
    );
    eprintln!(
        "area kernel (horizon slivers): worst relative error {worst:.2e}; {} of {} cases above the floor \
         exceed 1e-10; worst error / max(1e-10, C·κ·ε) = {:.2}",
        beyond_target.get(),
        above.get(),
        worst_vs_bound.get()
    );
    assert!(above.get() > 50);
}

#[test]
fn area_source_far_away_and_small() {
    // 1e4 m away, and a 1e-4 m panel at 1 m: every edge subtends a tiny
    // angle, where q_i × q_(i+1) would cancel.
    for (scale, dist) in [(1.0, 1e4), (1e-4, 1.0), (1.0, 1e3)] {
        let poly: Vec<DVec3> = [[0.0, 0.0], [1.0, 0.0], [1.2, 0.8], [0.1, 1.0]]
            .iter()
            .map(|&[x, z]| DVec3::new(x * scale, 0.0, z * scale))
            .collect();
        let poly: Vec<DVec3> = poly.into_iter().rev().collect(); // facing −y
        let src = AreaSource::new(poly.clone(), 500.0).unwrap();
        for (p, n) in [
            (DVec3::new(0.3 * scale, -dist, 0.2 * scale), DVec3::Y),
            (
                DVec3::new(dist * 0.6, -dist * 0.8, 0.0),
                DVec3::new(-0.6, 0.8, 0.0),
            ),
            (
                DVec3::new(dist * 0.6, -dist * 0.8, 0.0),
                DVec3::new(0.3, 0.9, 0.3).normalize(),
            ),
        ] {
            let e = src.illuminance(p, n);
            let r = polygon_illuminance(&poly, 500.0, p, n, 1e-12, 0.0);
            assert!(r.converged);
            let err = rel_err(e, r.value, 1e-300);
            assert!(
                err <= REL_TOL,
                "scale {scale}, dist {dist}, n {n}: {e:e} vs {:e} ({err:e})",
                r.value
            );
        }
    }
}

#[test]
fn straddling_rectangle_needs_the_horizon_clip() {
    // A 2×2 m panel facing down at y = 1, receiver at the origin tilted so
    // its horizon cuts the panel: Lambert without clipping is wrong.
    let poly = vec![
        DVec3::new(-1.0, 1.0, -1.0),
        DVec3::new(1.0, 1.0, -1.0),
        DVec3::new(1.0, 1.0, 1.0),
        DVec3::new(-1.0, 1.0, 1.0),
    ];
    let src = AreaSource::new(poly.clone(), 1.0).unwrap();
    assert!((src.plane().normal - DVec3::NEG_Y).length() < 1e-15);
    let n = DVec3::new(2.0, 1.0, 0.0).normalize(); // horizon cuts the panel at x = −0.5
    let e = src.illuminance(DVec3::ZERO, n);
    let q = polygon_illuminance(&poly, 1.0, DVec3::ZERO, n, 1e-12, 0.0);
    assert!(q.converged);
    assert!((e - q.value).abs() < 1e-10 * q.value, "{e} vs {}", q.value);
    // The unclipped vector form n·Φ differs by far more than the tolerance.
    let unclipped: f64 = (0..4)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % 4]);
            let c = a.cross(b);
            -0.5 * c.length().atan2(a.dot(b)) * n.dot(c) / c.length()
        })
        .sum();
    assert!(
        (unclipped - e).abs() > 1e-3 * e,
        "clip must matter here: {unclipped} vs {e}"
    );
}

#[test]
fn signed_form_is_odd_in_winding_and_sums_over_pieces() {
    let quad = vec![
        DVec3::new(0.0, 2.0, 0.0),
        DVec3::new(1.0, 2.0, 0.0),
        DVec3::new(1.0, 2.0, 1.0),
        DVec3::new(0.0, 2.0, 1.0),
    ];
    let (p, n) = (
        DVec3::new(0.2, 0.0, 0.1),
        DVec3::new(0.1, 1.0, 0.2).normalize(),
    );
    let e = polygon_illuminance_signed(&quad, p, n, 10.0);
    assert!(e > 0.0);
    let reversed: Vec<DVec3> = quad.iter().rev().copied().collect();
    assert!((polygon_illuminance_signed(&reversed, p, n, 10.0) + e).abs() < 1e-14 * e);
    // Source minus a hole (a shadow piece wound the other way) = the ring.
    let hole = vec![
        DVec3::new(0.4, 2.0, 0.4),
        DVec3::new(0.6, 2.0, 0.4),
        DVec3::new(0.6, 2.0, 0.6),
        DVec3::new(0.4, 2.0, 0.6),
    ];
    let ring = e - polygon_illuminance_signed(&hole, p, n, 10.0);
    let q_all = polygon_illuminance(&quad, 10.0, p, n, 1e-12, 0.0).value;
    let q_hole = polygon_illuminance(&hole, 10.0, p, n, 1e-12, 0.0).value;
    assert!((ring - (q_all - q_hole)).abs() < 1e-10 * ring);
    assert_eq!(polygon_illuminance_signed(&quad[..2], p, n, 10.0), 0.0);
}

#[test]
fn area_constructor_validates() {
    use PhotometryError as E;
    let sq = vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y];
    let a = AreaSource::new(sq.clone(), 2.0).unwrap();
    assert!((a.flux() - std::f64::consts::PI * 2.0).abs() < 1e-14);
    assert_eq!(a.vertices(), &sq[..]);
    assert!(matches!(
        AreaSource::new(sq[..2].to_vec(), 1.0),
        Err(E::TooFewVertices { count: 2 })
    ));
    assert!(matches!(
        AreaSource::new(vec![DVec3::ZERO, DVec3::X, DVec3::X * 2.0], 1.0),
        Err(E::ZeroArea)
    ));
    assert!(matches!(
        AreaSource::new(sq.clone(), -1.0),
        Err(E::Negative { .. })
    ));
    let mut bent = sq.clone();
    bent[2].z = 0.1;
    assert!(matches!(
        AreaSource::new(bent, 1.0),
        Err(E::NonPlanar { .. })
    ));
    let dart = vec![
        DVec3::ZERO,
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(1.0, 0.3, 0.0),
        DVec3::new(1.0, 2.0, 0.0),
    ];
    assert!(matches!(
        AreaSource::new(dart, 1.0),
        Err(E::NonConvex { index: 2 })
    ));
    // A pentagram turns counter-clockwise at every vertex but twice around.
    let star: Vec<DVec3> = (0..5)
        .map(|k| {
            let a = f64::from(k * 2) * std::f64::consts::TAU / 5.0;
            DVec3::new(a.cos(), a.sin(), 0.0)
        })
        .collect();
    assert!(matches!(
        AreaSource::new(star, 1.0),
        Err(E::NonConvex { index: 0 })
    ));
    let mut nan = sq;
    nan[1].y = f64::NAN;
    assert!(matches!(
        AreaSource::new(nan, 1.0),
        Err(E::NonFinite { .. })
    ));
}

#[test]
fn polyhedron_source_is_its_front_faces() {
    // A unit cube luminaire, each face a source lighting its outside only.
    let c = |x: f64, y: f64, z: f64| DVec3::new(x, y, z) - DVec3::splat(0.5);
    let faces = [
        [
            c(1.0, 0.0, 0.0),
            c(1.0, 1.0, 0.0),
            c(1.0, 1.0, 1.0),
            c(1.0, 0.0, 1.0),
        ], // +x
        [
            c(0.0, 0.0, 0.0),
            c(0.0, 0.0, 1.0),
            c(0.0, 1.0, 1.0),
            c(0.0, 1.0, 0.0),
        ], // −x
        [
            c(0.0, 1.0, 0.0),
            c(0.0, 1.0, 1.0),
            c(1.0, 1.0, 1.0),
            c(1.0, 1.0, 0.0),
        ], // +y
        [
            c(0.0, 0.0, 0.0),
            c(1.0, 0.0, 0.0),
            c(1.0, 0.0, 1.0),
            c(0.0, 0.0, 1.0),
        ], // −y
        [
            c(0.0, 0.0, 1.0),
            c(1.0, 0.0, 1.0),
            c(1.0, 1.0, 1.0),
            c(0.0, 1.0, 1.0),
        ], // +z
        [
            c(0.0, 0.0, 0.0),
            c(0.0, 1.0, 0.0),
            c(1.0, 1.0, 0.0),
            c(1.0, 0.0, 0.0),
        ], // −z
    ];
    let sources: Vec<AreaSource> = faces
        .iter()
        .map(|f| AreaSource::new(f.to_vec(), 100.0).unwrap())
        .collect();
    for (s, want) in sources.iter().zip([
        DVec3::X,
        DVec3::NEG_X,
        DVec3::Y,
        DVec3::NEG_Y,
        DVec3::Z,
        DVec3::NEG_Z,
    ]) {
        assert!(
            (s.plane().normal - want).length() < 1e-15,
            "faces wind outward"
        );
    }
    // On the +x axis only the +x face is in front of the receiver's point.
    let p = DVec3::new(3.0, 0.0, 0.0);
    let total: f64 = sources.iter().map(|s| s.illuminance(p, DVec3::NEG_X)).sum();
    assert!((total - sources[0].illuminance(p, DVec3::NEG_X)).abs() == 0.0);
    // Off-axis the receiver sees three faces; the sum matches quadrature of each front face.
    let p = DVec3::new(2.0, 1.5, 1.2);
    let n = (-p).normalize();
    let total: f64 = sources.iter().map(|s| s.illuminance(p, n)).sum();
    let want: f64 = faces[..]
        .iter()
        .filter(|f| scanlux_geom::unit_normal(&f[..]).unwrap().dot(p - f[0]) > 0.0)
        .map(|f| polygon_illuminance(&f[..], 100.0, p, n, 1e-12, 0.0).value)
        .sum();
    assert!((total - want).abs() < 1e-10 * want, "{total} vs {want}");
    let flux: f64 = sources.iter().map(AreaSource::flux).sum();
    assert!((flux - 6.0 * std::f64::consts::PI * 100.0).abs() < 1e-10);
}
