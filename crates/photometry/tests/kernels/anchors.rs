//! Analytic anchors: CIE 171:2006 case 5.2, the segment aspect factors and
//! the rectangle corner formulas (literature §3.2, §5.2, §5.4).

use std::f64::consts::PI;

use scanlux_geom::DVec3;
use scanlux_photometry::{AreaSource, CosinePower, Distribution, LinearSource, PointSource};

/// The published values (DAU 2016, Table 7) follow from rounded distances
/// and angles; they agree with E = I cos γ / d² to 0.03 lx (literature
/// §5.2), so that is the tolerance against them. The analytic form is
/// checked to 1e-12 as well.
const PUBLISHED_TOLERANCE: f64 = 0.03;

#[test]
fn cie171_case_5_2_point_source_photometry_1() {
    // A source 3 m above ten points A–J, I(γ) = 1000·cos γ cd.
    let points: [(f64, f64, f64); 10] = [
        (0.0, 0.0, 111.11),
        (0.5, 0.0, 105.21),
        (1.0, 0.0, 90.02),
        (1.5, 0.0, 71.11),
        (0.5, 0.5, 99.73),
        (1.0, 0.5, 85.64),
        (1.5, 0.5, 68.06),
        (1.0, 1.0, 74.36),
        (1.5, 1.0, 59.98),
        (1.5, 1.5, 49.39),
    ];
    let lamp = PointSource::new(
        DVec3::new(0.0, 3.0, 0.0),
        DVec3::NEG_Y,
        None,
        Distribution::CosinePower(CosinePower::new(1000.0, 1.0).unwrap()),
    )
    .unwrap();
    for (name, &(x, z, lux)) in "ABCDEFGHIJ".chars().zip(points.iter()) {
        let e = lamp.illuminance(DVec3::new(x, 0.0, z), DVec3::Y);
        assert!(
            (e - lux).abs() <= PUBLISHED_TOLERANCE,
            "point {name}: {e:.4} lx, published {lux}"
        );
        // And the analytic form (1000/9)·cos⁴γ to full precision.
        let cos_g = 3.0 / (9.0 + x * x + z * z).sqrt();
        assert!((e - 1000.0 / 9.0 * cos_g.powi(4)).abs() < 1e-12 * e);
    }
}

#[test]
fn segment_aspect_factors_opposite_one_end() {
    // Literature §5.4: receiver at distance h from the line, opposite end A
    // (s1 = 0, s2 = L, tan φ = L/h).
    let i = 300.0;
    for &(h, l) in &[(1.0, 1.0), (0.5, 2.0), (2.0, 0.3), (1e-3, 1.0), (1e3, 1.0)] {
        let src = LinearSource::new(DVec3::ZERO, DVec3::new(l, 0.0, 0.0), i).unwrap();
        let p = DVec3::new(0.0, -h, 0.0);
        let phi = (l / h).atan();
        // Parallel plane facing the segment: E = I/(2h)·(φ + sin φ cos φ).
        let par = i / (2.0 * h) * (phi + phi.sin() * phi.cos());
        let e = src.illuminance(p, DVec3::Y);
        assert!(
            (e - par).abs() < 1e-13 * par,
            "parallel h={h} L={l}: {e} vs {par}"
        );
        // Perpendicular plane facing along the segment: E = I/(2h)·sin²φ.
        let perp = i / (2.0 * h) * phi.sin().powi(2);
        let e = src.illuminance(p, DVec3::X);
        assert!(
            (e - perp).abs() < 1e-13 * perp,
            "perpendicular h={h} L={l}: {e} vs {perp}"
        );
        // Oblique normal: the linear combination (no clipping: both ends in front).
        let n = DVec3::new(0.6, 0.8, 0.0);
        let e = src.illuminance(p, n);
        let obl = 0.8 * par + 0.6 * perp;
        assert!(
            (e - obl).abs() < 1e-13 * obl,
            "oblique h={h} L={l}: {e} vs {obl}"
        );
    }
}

/// F∥ of literature §3.2: receiver below one corner of an a × b rectangle
/// at height h, planes parallel.
fn f_parallel(a: f64, b: f64, h: f64) -> f64 {
    let (x, y) = (a / h, b / h);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

/// F⊥ of literature §3.2: receiver in a plane perpendicular to the
/// rectangle, whose edge of length b lies in the receiver's plane at
/// distance c; a is the extent away from that plane.
fn f_perpendicular(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / b, c / b);
    let r = (x * x + y * y).sqrt();
    ((1.0 / y).atan() - y / r * (1.0 / r).atan()) / (2.0 * PI)
}

fn rect(v: [[f64; 3]; 4], ls: f64) -> AreaSource {
    AreaSource::new(v.iter().map(|&c| DVec3::from_array(c)).collect(), ls).unwrap()
}

#[test]
fn rectangle_corner_formulas() {
    // The published anchor values.
    assert!((f_parallel(1.0, 1.0, 1.0) - 0.1385316060).abs() < 5e-11);
    assert!((f_perpendicular(1.0, 1.0, 1.0) - 0.0557341970).abs() < 5e-11);
    let ls = 1000.0;
    for &(a, b, h) in &[
        (1.0, 1.0, 1.0),
        (2.0, 0.5, 0.3),
        (0.1, 3.0, 2.0),
        (5.0, 5.0, 1e-3),
    ] {
        // Parallel: a × b rectangle at height h facing down, receiver under a corner, facing up.
        let src = rect([[0.0, h, 0.0], [a, h, 0.0], [a, h, b], [0.0, h, b]], ls);
        let e = src.illuminance(DVec3::ZERO, DVec3::Y);
        let want = PI * ls * f_parallel(a, b, h);
        assert!(
            (e - want).abs() < 1e-12 * want,
            "F∥ a={a} b={b} h={h}: {e} vs {want}"
        );
    }
    for &(a, b, c) in &[(1.0, 1.0, 1.0), (2.0, 0.5, 0.3), (0.1, 3.0, 2.0)] {
        // Perpendicular: receiver at the origin facing +y (plane y = 0); the
        // rectangle in the plane x = c, spanning y ∈ [0, a], z ∈ [0, b],
        // facing −x toward the receiver's side.
        let src = rect([[c, 0.0, 0.0], [c, 0.0, b], [c, a, b], [c, a, 0.0]], ls);
        assert!((src.plane().normal - DVec3::NEG_X).length() < 1e-15);
        let e = src.illuminance(DVec3::ZERO, DVec3::Y);
        let want = PI * ls * f_perpendicular(a, b, c);
        assert!(
            (e - want).abs() < 1e-12 * want,
            "F⊥ a={a} b={b} c={c}: {e} vs {want}"
        );
    }
    // Superposition: a receiver under the centre of a 2×2 panel sees four corner rectangles.
    let src = rect(
        [
            [-1.0, 1.0, -1.0],
            [1.0, 1.0, -1.0],
            [1.0, 1.0, 1.0],
            [-1.0, 1.0, 1.0],
        ],
        ls,
    );
    let want = 4.0 * PI * ls * f_parallel(1.0, 1.0, 1.0);
    let e = src.illuminance(DVec3::ZERO, DVec3::Y);
    assert!((e - want).abs() < 1e-12 * want);
}
