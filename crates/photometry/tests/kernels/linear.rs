//! Linear (segment) kernel against the reference quadrature of its defining
//! integral, over random configurations of every kind.

use std::cell::Cell;

use proptest::prelude::*;
use scanlux_geom::DVec3;
use scanlux_photometry::{LinearSource, PhotometryError};

use crate::reference::segment_illuminance;
use crate::support::{QUAD_REL, accept, record, run_cases};

fn unit(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// Distance from `p` to the segment a–b.
fn distance_to_segment(a: DVec3, b: DVec3, p: DVec3) -> f64 {
    let d = b - a;
    let t = ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0);
    (a + d * t - p).length()
}

/// Which receiver normal a case uses.
#[derive(Clone, Copy, Debug)]
enum Normal {
    /// Uniformly random.
    Random,
    /// Almost perpendicular to the source axis (receiver ∥ source), n·u = ε.
    NearParallel(f64),
    /// Almost along the axis (receiver ⟂ source), tilted by ε.
    NearPerpendicular(f64),
}

fn normal_strategy() -> impl Strategy<Value = Normal> {
    prop_oneof![
        2 => Just(Normal::Random),
        1 => (-8.0f64..-1.0, any::<bool>()).prop_map(|(e, s)| Normal::NearParallel(if s { 1.0 } else { -1.0 } * 10f64.powf(e))),
        1 => (-8.0f64..-1.0, any::<bool>()).prop_map(|(e, s)| Normal::NearPerpendicular(if s { 1.0 } else { -1.0 } * 10f64.powf(e))),
    ]
}

/// Checks the closed form against quadrature for one configuration and
/// records the relative error; returns whether the receiver plane clipped
/// the (sub-)segment.
fn check(
    a: DVec3,
    b: DVec3,
    p: DVec3,
    n: DVec3,
    t0: f64,
    t1: f64,
    worst: &Cell<f64>,
) -> Result<bool, TestCaseError> {
    let i = 250.0;
    let src = LinearSource::new(a, b, i).unwrap();
    let e = src.illuminance_interval(p, n, t0, t1);
    let q = segment_illuminance((a, b, i), p, n, (t0, t1), QUAD_REL);
    prop_assert!(q.converged, "reference did not converge: {q:?}");
    let dist = distance_to_segment(a, b, p);
    // Local scale: I/d, the order of E at distance d from a line.
    let (err, ok) = accept(e, q.value, i / dist);
    record(worst, err);
    prop_assert!(ok, "E {e} vs reference {} (rel {err:e})", q.value);
    let (fa, fb) = (n.dot(a + (b - a) * t0 - p), n.dot(a + (b - a) * t1 - p));
    Ok((fa > 0.0) != (fb > 0.0))
}

#[test]
fn linear_closed_form_matches_quadrature_in_every_orientation() {
    let strategy = (
        prop::array::uniform3(-2.0f64..2.0),
        prop::array::uniform3(-2.0f64..2.0),
        prop::array::uniform3(-2.0f64..2.0),
        crate::support::angles(),
        normal_strategy(),
        (0.0f64..1.0, 0.0f64..1.0),
        any::<bool>(),
    );
    let clipped = Cell::new(0u32);
    let unclipped = Cell::new(0u32);
    let worst = run_cases(
        600,
        strategy,
        |(a, b, p, (nt, np), kind, (ta, tb), whole), worst| {
            let (a, b, p) = (
                DVec3::from_array(a),
                DVec3::from_array(b),
                DVec3::from_array(p),
            );
            prop_assume!((b - a).length() > 1e-2 && distance_to_segment(a, b, p) > 1e-2);
            let u = (b - a).normalize();
            let perp = u.any_orthonormal_vector();
            let r = unit(nt, np);
            let n = match kind {
                Normal::Random => r,
                Normal::NearParallel(eps) => {
                    let across = (r - u * r.dot(u)).try_normalize().unwrap_or(perp);
                    (across + u * eps).normalize()
                }
                Normal::NearPerpendicular(eps) => {
                    let across = (r - u * r.dot(u)).try_normalize().unwrap_or(perp);
                    (u * eps.signum() + across * eps.abs()).normalize()
                }
            };
            let (t0, t1) = if whole {
                (0.0, 1.0)
            } else {
                (ta.min(tb), ta.max(tb))
            };
            prop_assume!(t1 - t0 > 1e-3);
            if check(a, b, p, n, t0, t1, worst)? {
                clipped.set(clipped.get() + 1);
            } else {
                unclipped.set(unclipped.get() + 1);
            }
            Ok(())
        },
    );
    eprintln!(
        "linear kernel worst relative error: {worst:.2e} ({} clipped, {} unclipped cases)",
        clipped.get(),
        unclipped.get()
    );
    assert!(
        clipped.get() > 50 && unclipped.get() > 50,
        "both regimes must be covered"
    );
}

#[test]
fn nishita_three_cases_are_special_cases() {
    // Segment on the x axis from 0 to 2; receiver 1 m below its middle.
    let (a, b) = (DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0));
    let src = LinearSource::new(a, b, 100.0).unwrap();
    let p = DVec3::new(1.0, -1.0, 0.0);
    let worst = Cell::new(0.0);
    for n in [
        DVec3::Y,                              // parallel: n·u = 0
        DVec3::X,                              // perpendicular: n ∥ u, clipped at x = 1
        DVec3::new(1.0, 1.0, 0.0).normalize(), // oblique
        DVec3::new(0.3, 0.8, 0.52).normalize(),
    ] {
        check(a, b, p, n, 0.0, 1.0, &worst).unwrap();
    }
    // Parallel case in closed form (literature §5.4 form, both halves):
    // E = 2 · (I/(2h)) (φ + sin φ cos φ), tan φ = 1.
    let phi = std::f64::consts::FRAC_PI_4;
    let want = 2.0 * 100.0 / 2.0 * (phi + phi.sin() * phi.cos());
    assert!((src.illuminance(p, DVec3::Y) - want).abs() < 1e-13 * want);
}

#[test]
fn faces_invisible_from_both_ends_get_exactly_zero() {
    let src =
        LinearSource::new(DVec3::new(0.0, 1.0, 0.0), DVec3::new(1.0, 2.0, 0.0), 10.0).unwrap();
    assert_eq!(src.illuminance(DVec3::ZERO, DVec3::NEG_Y), 0.0);
    // Both ends exactly in the receiver plane.
    let flat =
        LinearSource::new(DVec3::new(0.0, 1.0, 0.0), DVec3::new(1.0, 1.0, 0.0), 10.0).unwrap();
    assert_eq!(flat.illuminance(DVec3::new(0.0, 1.0, 1.0), DVec3::Y), 0.0);
    // Empty and reversed intervals.
    assert_eq!(
        src.illuminance_interval(DVec3::ZERO, DVec3::Y, 0.5, 0.5),
        0.0
    );
    assert_eq!(
        src.illuminance_interval(DVec3::ZERO, DVec3::Y, 0.7, 0.2),
        0.0
    );
}

#[test]
fn linear_constructor_validates() {
    assert!(matches!(
        LinearSource::new(DVec3::ONE, DVec3::ONE, 1.0),
        Err(PhotometryError::ZeroLength { .. })
    ));
    assert!(matches!(
        LinearSource::new(DVec3::ZERO, DVec3::X, -1.0),
        Err(PhotometryError::Negative { .. })
    ));
    assert!(matches!(
        LinearSource::new(DVec3::new(f64::INFINITY, 0.0, 0.0), DVec3::X, 1.0),
        Err(PhotometryError::NonFinite { .. })
    ));
    let s = LinearSource::new(DVec3::ZERO, DVec3::new(1.2, 0.0, 0.0), 253.0).unwrap();
    assert!((s.flux() - std::f64::consts::PI.powi(2) * 253.0 * 1.2).abs() < 1e-9);
    assert_eq!(s.a(), DVec3::ZERO);
    assert_eq!(s.b(), DVec3::new(1.2, 0.0, 0.0));
}
