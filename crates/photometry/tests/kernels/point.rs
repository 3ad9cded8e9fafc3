//! Point and directional kernels against their definitions.

use proptest::prelude::*;
use scanlux_geom::DVec3;
use scanlux_photometry::{
    CGammaTable, DirectionalSource, Distribution, Nishita, PhotometryError, PointSource, Tabulated,
};

use crate::support::{record, rel_err, run_cases};

fn unit(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

/// The angle between two vectors from their definition via the law of
/// cosines on the unit vectors' chord (independent of atan2 forms).
fn angle(a: DVec3, b: DVec3) -> f64 {
    let chord = (a.normalize() - b.normalize()).length();
    2.0 * (0.5 * chord).asin()
}

#[test]
fn point_kernel_matches_definition_over_random_configurations() {
    let table = Tabulated::uniform(
        10.0,
        (0..=18)
            .map(|k| 100.0 + 40.0 * ((k * 7) % 5) as f64)
            .collect(),
    )
    .unwrap();
    let strategy = (
        prop::array::uniform3(-5.0f64..5.0),
        crate::support::angles(),
        prop::array::uniform3(-5.0f64..5.0),
        crate::support::angles(),
    );
    let worst = run_cases(512, strategy, |(s, (at, ap), p, (nt, np)), worst| {
        let s = DVec3::from_array(s);
        let p = DVec3::from_array(p);
        prop_assume!((s - p).length() > 1e-3);
        let axis = unit(at, ap);
        let n = unit(nt, np);
        for d in [
            Distribution::Nishita(Nishita::new(1000.0).unwrap()),
            Distribution::Tabulated(table.clone()),
        ] {
            let src = PointSource::new(s, axis, None, d.clone()).unwrap();
            let e = src.illuminance(p, n);
            let to_p = p - s;
            let theta = angle(axis, to_p);
            let i = match &d {
                Distribution::Nishita(_) => 500.0 * (1.0 + theta.cos()),
                Distribution::Tabulated(t) => t.intensity_at_angle(theta),
                _ => unreachable!(),
            };
            let r = to_p.length();
            let cos_a = n.dot(-to_p) / r;
            let want = if cos_a > 0.0 {
                i * cos_a / (r * r)
            } else {
                0.0
            };
            let err = rel_err(e, want, 1e-12 * 1000.0 / (r * r));
            record(worst, err);
            prop_assert!(err < 1e-10, "E {e} vs {want} ({err:e})");
        }
        Ok(())
    });
    eprintln!("point kernel worst relative error: {worst:.2e}");
}

#[test]
fn point_source_behind_the_receiver_gives_zero() {
    let s = PointSource::new(
        DVec3::new(0.0, 2.0, 0.0),
        DVec3::NEG_Y,
        None,
        Distribution::Nishita(Nishita::new(1.0).unwrap()),
    )
    .unwrap();
    assert_eq!(s.illuminance(DVec3::ZERO, DVec3::NEG_Y), 0.0);
    // In the receiver plane: cos α = 0.
    assert_eq!(s.illuminance(DVec3::new(1.0, 2.0, 0.0), DVec3::Y), 0.0);
    // At the source itself: the documented clamp, finite.
    let at = s.illuminance(DVec3::new(0.0, 2.0, 0.0), DVec3::Y);
    assert!(at.is_finite() && at == 0.0);
    let near = s.illuminance(DVec3::new(0.0, 2.0 - 1e-12, 0.0), DVec3::Y);
    assert!(near.is_finite() && near > 0.0);
}

#[test]
fn cgamma_point_source_uses_the_c0_frame() {
    // Light only toward C = 90° (the +y side of the frame) at γ = 90°.
    let t = CGammaTable::new(
        vec![0.0, 90.0, 180.0, 270.0],
        vec![0.0, 90.0, 180.0],
        vec![
            vec![0.0; 3],
            vec![0.0, 100.0, 0.0],
            vec![0.0; 3],
            vec![0.0; 3],
        ],
    )
    .unwrap();
    // Axis down (−y world), C0 along +x world: C90 = axis × C0 = −y × x = +z.
    let s = PointSource::new(
        DVec3::ZERO,
        DVec3::NEG_Y,
        Some(DVec3::new(1.0, 0.3, 0.0)),
        Distribution::CGamma(t),
    )
    .unwrap();
    assert!((s.c0() - DVec3::X).length() < 1e-15);
    let e = s.illuminance(DVec3::new(0.0, 0.0, 2.0), DVec3::NEG_Z);
    assert!((e - 100.0 / 4.0).abs() < 1e-9, "{e}");
    assert_eq!(s.illuminance(DVec3::new(0.0, 0.0, -2.0), DVec3::Z), 0.0);
    assert!(matches!(
        PointSource::new(
            DVec3::ZERO,
            DVec3::Y,
            Some(DVec3::NEG_Y * 3.0),
            Distribution::Nishita(Nishita::new(1.0).unwrap())
        ),
        Err(PhotometryError::C0HintParallelToAxis)
    ));
    assert!(matches!(
        PointSource::new(
            DVec3::ZERO,
            DVec3::ZERO,
            None,
            Distribution::Nishita(Nishita::new(1.0).unwrap())
        ),
        Err(PhotometryError::ZeroDirection { .. })
    ));
    assert!(matches!(
        PointSource::new(
            DVec3::new(f64::NAN, 0.0, 0.0),
            DVec3::Y,
            None,
            Distribution::Nishita(Nishita::new(1.0).unwrap())
        ),
        Err(PhotometryError::NonFinite { .. })
    ));
}

#[test]
fn directional_is_normal_illuminance_times_cosine() {
    let d = DirectionalSource::new(DVec3::new(0.0, -2.0, 0.0), 5000.0).unwrap();
    assert_eq!(d.illuminance(DVec3::Y), 5000.0);
    assert_eq!(d.illuminance(DVec3::NEG_Y), 0.0);
    let n = DVec3::new(0.6, 0.8, 0.0);
    assert!((d.illuminance(n) - 4000.0).abs() < 1e-9);
    assert!(matches!(
        DirectionalSource::new(DVec3::ZERO, 1.0),
        Err(PhotometryError::ZeroDirection { .. })
    ));
    assert!(matches!(
        DirectionalSource::new(DVec3::Y, -1.0),
        Err(PhotometryError::Negative { .. })
    ));
}
