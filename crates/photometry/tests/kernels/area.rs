//! Area (polygon) kernel against the reference double quadrature.

use scanlux_geom::{DMat3, DVec3};
use scanlux_photometry::{AreaSource, PhotometryError, polygon_illuminance_signed};

use crate::reference::polygon_illuminance;

/// A convex polygon: `k` points on an ellipse (semi-axes `ax`, `ay`) at
/// sorted angles, counter-clockwise about +z, then rotated and moved.
pub fn convex_polygon(angles: &[f64], ax: f64, ay: f64, rot: DMat3, centre: DVec3) -> Vec<DVec3> {
    let mut a: Vec<f64> = angles.to_vec();
    a.sort_by(f64::total_cmp);
    a.iter()
        .map(|&t| centre + rot * DVec3::new(ax * t.cos(), ay * t.sin(), 0.0))
        .collect()
}

pub fn rotation(axis: DVec3, angle: f64) -> DMat3 {
    DMat3::from_axis_angle(axis.normalize(), angle)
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
    let q = polygon_illuminance(&poly, 1.0, DVec3::ZERO, n, 1e-12);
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
    let q_all = polygon_illuminance(&quad, 10.0, p, n, 1e-12).value;
    let q_hole = polygon_illuminance(&hole, 10.0, p, n, 1e-12).value;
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
        Err(E::NonConvex { .. })
    ));
    let mut nan = sq;
    nan[1].y = f64::NAN;
    assert!(matches!(
        AreaSource::new(nan, 1.0),
        Err(E::NonFinite { .. })
    ));
}
