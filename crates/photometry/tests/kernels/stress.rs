//! Named stress regimes where naive formulas break, each against an exact
//! value from an independent computation, plus the never-NaN/never-negative
//! property over extreme inputs.
//!
//! Geometry is axis-aligned where the reference quadrature needs exact
//! differences (a segment on the x axis: q × u and n·q are then exact in
//! f64, so the oracle's integrand is accurate even at h = 1e-8).

use std::f64::consts::PI;

use proptest::prelude::*;
use scanlux_geom::DVec3;
use scanlux_photometry::{
    AreaSource, CosinePower, Distribution, Light, LinearSource, Nishita, PointSource, TUBE_RADIUS,
    Tabulated,
};

use crate::reference::segment_illuminance;
use crate::support::{QUAD_REL, REL_TOL, rel_err, run_cases};

const I: f64 = 100.0;

fn x_segment(l: f64) -> LinearSource {
    LinearSource::new(DVec3::ZERO, DVec3::new(l, 0.0, 0.0), I).unwrap()
}

/// Closed form vs the reference quadrature on the segment [0, l] of the x
/// axis; returns the value.
fn assert_matches_reference(l: f64, p: DVec3, n: DVec3, what: &str) -> f64 {
    let e = x_segment(l).illuminance(p, n);
    let q = segment_illuminance(
        (DVec3::ZERO, DVec3::new(l, 0.0, 0.0), I),
        p,
        n,
        (0.0, 1.0),
        QUAD_REL,
    );
    assert!(q.converged, "{what}: reference did not converge");
    let err = rel_err(e, q.value, 1e-300);
    assert!(
        err <= REL_TOL,
        "{what}: E {e:e} vs reference {:e} ({err:e})",
        q.value
    );
    e
}

#[test]
fn linear_receiver_near_the_line_inside_the_span() {
    for h in [1e-6, 1e-5, 1e-4, 1e-3, 1e-2] {
        let p = DVec3::new(0.37, -h, 0.0);
        // Facing the tube: E ≈ I·π/(2h) for h ≪ L.
        let e = assert_matches_reference(1.0, p, DVec3::Y, &format!("facing, h={h}"));
        // The parallel-case closed form written with φᵢ = atan(sᵢ/h).
        let (p1, p2) = ((-0.37f64 / h).atan(), (0.63f64 / h).atan());
        let want = I / (2.0 * h) * ((p2 - p1) + p2.sin() * p2.cos() - p1.sin() * p1.cos());
        assert!((e - want).abs() < 1e-12 * want, "h={h}: {e} vs {want}");
        // Oblique, and a normal along the axis (the plane then cuts the source at the foot).
        assert_matches_reference(
            1.0,
            p,
            DVec3::new(0.3, 0.9, 0.3).normalize(),
            &format!("oblique, h={h}"),
        );
        assert_matches_reference(1.0, p, DVec3::X, &format!("along the axis, h={h}"));
    }
}

#[test]
fn linear_receiver_on_the_extension_beyond_an_end() {
    // True E is O(h) facing the end (n = u direction) and O(h²) for a wall
    // parallel to the axis; the naive difference of φ + sin φ cos φ returns 0.
    for h in [1e-8, 1e-6, 1e-4, 1e-2] {
        let p = DVec3::new(1.5, -h, 0.0);
        let e_end =
            assert_matches_reference(1.0, p, DVec3::NEG_X, &format!("facing the end, h={h}"));
        assert!(e_end > 0.0);
        let e_wall = assert_matches_reference(1.0, p, DVec3::Y, &format!("wall, h={h}"));
        assert!(e_wall > 0.0);
        // Before the start too.
        assert_matches_reference(
            1.0,
            DVec3::new(-0.2, h, 0.0),
            DVec3::X,
            &format!("before A, h={h}"),
        );
        // Series check of the O(h²) wall value: with αᵢ = atan(h/|sᵢ|),
        // φ + sin φ cos φ = −π/2 + 2α³/3 + O(α⁵), so
        // E = I h²/3 · (1/|s_near|³ − 1/|s_far|³)·(1 + O(h²)).
        let series = I * h * h / 3.0 * (1.0 / 0.125 - 1.0 / 3.375);
        assert!(
            ((e_wall - series) / series).abs() < 10.0 * h * h + 1e-12,
            "h={h}: {e_wall} vs {series}"
        );
    }
    // Exactly on the axis beyond an end: defined as 0.
    assert_eq!(
        x_segment(1.0).illuminance(DVec3::new(2.0, 0.0, 0.0), DVec3::NEG_X),
        0.0
    );
}

#[test]
fn linear_receiver_on_the_source_gets_the_tube_radius_clamp() {
    // A receiver on the axis is evaluated on the tube's surface, on the
    // side its normal faces.
    let src = x_segment(1.0);
    for n in [
        DVec3::Y,
        DVec3::new(0.6, 0.8, 0.0),
        DVec3::new(-0.3, 0.0, 0.9).normalize(),
    ] {
        let across = (n - DVec3::X * n.x).normalize();
        let on = src.illuminance(DVec3::new(0.5, 0.0, 0.0), n);
        let surface = src.illuminance(DVec3::new(0.5, 0.0, 0.0) - across * TUBE_RADIUS, n);
        assert!(on.is_finite() && on > 0.0);
        assert!(
            (on - surface).abs() < 1e-12 * surface,
            "n = {n}: {on} vs {surface}"
        );
        // Closer than the radius, off the axis: moved out radially.
        let inside = src.illuminance(DVec3::new(0.5, 0.0, 0.0) - across * 1e-12, n);
        assert!(
            (inside - surface).abs() < 1e-9 * surface,
            "{inside} vs {surface}"
        );
    }
    let facing = src.illuminance(DVec3::new(0.5, 0.0, 0.0), DVec3::Y);
    assert!((facing - I * PI / (2.0 * TUBE_RADIUS)).abs() < 1e-6 * facing);
    // Along the axis, on the axis: finite too.
    assert!(
        src.illuminance(DVec3::new(0.5, 0.0, 0.0), DVec3::X)
            .is_finite()
    );
}

#[test]
fn linear_receiver_plane_containing_the_source() {
    // Source in the plane z = 0, receiver in it facing +z: cos β = 0 everywhere.
    let src = LinearSource::new(DVec3::new(0.0, 1.0, 0.0), DVec3::new(2.0, 1.5, 0.0), I).unwrap();
    assert_eq!(src.illuminance(DVec3::new(0.3, -0.2, 0.0), DVec3::Z), 0.0);
    assert_eq!(
        src.illuminance(DVec3::new(0.3, -0.2, 0.0), DVec3::NEG_Z),
        0.0
    );
}

#[test]
fn linear_receiver_plane_cutting_the_source_near_an_end_and_in_the_middle() {
    // The plane x = c (normal +x) through P cuts the x-axis source at c.
    for c in [1e-9, 1e-6, 1e-3, 0.5, 1.0 - 1e-6, 1.0 - 1e-9] {
        for n in [
            DVec3::X,
            DVec3::new(1.0, 0.5, 0.0).normalize(),
            DVec3::NEG_X,
        ] {
            let p = DVec3::new(c, -0.3, 0.2);
            // Shift P along n's own plane is not needed: n·(Q − P) = 0 at x = c only for n = ±X;
            // for the tilted normal the crossing moves, still inside the span.
            assert_matches_reference(1.0, p, n, &format!("cut at {c}, n = {n}"));
        }
    }
}

#[test]
fn linear_grazing_normals() {
    // The receiver sees the source at grazing incidence: n almost in the
    // plane of P and the source.
    let p = DVec3::new(0.2, -1.0, 0.0);
    for eps in [1e-9, 1e-6, 1e-3] {
        let n = DVec3::new(0.0, eps, 1.0).normalize();
        let e = assert_matches_reference(1.0, p, n, &format!("grazing {eps}"));
        assert!(e > 0.0);
        let n2 = DVec3::new(eps, 0.0, 1.0).normalize();
        assert_matches_reference(1.0, p, n2, &format!("grazing along the axis {eps}"));
    }
}

#[test]
fn linear_sources_1e_minus_4_m_and_1e3_m_long() {
    for (l, p) in [
        (1e-4, DVec3::new(0.3, -0.7, 0.2)),
        (1e-4, DVec3::new(5e-5, -1e-4, 0.0)),
        (1e3, DVec3::new(400.0, -2.0, 1.0)),
        (1e3, DVec3::new(-3.0, -1.0, 0.5)),
    ] {
        for n in [
            DVec3::Y,
            DVec3::new(0.4, 0.8, 0.2).normalize(),
            DVec3::new(-0.9, 0.3, 0.0).normalize(),
        ] {
            assert_matches_reference(l, p, n, &format!("L = {l}, P = {p}, n = {n}"));
        }
    }
}

#[test]
fn linear_source_1e4_m_away() {
    for p in [
        DVec3::new(0.5, -1e4, 0.0),
        DVec3::new(7e3, -7e3, 3e3),
        DVec3::new(1e4, -1.0, 0.0),
    ] {
        for n in [DVec3::Y, (DVec3::new(0.5, 0.0, 0.0) - p).normalize()] {
            let e = assert_matches_reference(1.0, p, n, &format!("far, P = {p}"));
            assert!(e > 0.0);
        }
        assert_matches_reference(
            1.0,
            p,
            DVec3::new(0.3, 0.9, 0.3).normalize(),
            &format!("far, P = {p}, oblique"),
        );
    }
}

fn square_panel() -> AreaSource {
    // Unit square in y = 0 facing −y (lights the half-space y < 0).
    AreaSource::new(
        vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 0.0, 1.0), DVec3::Z],
        100.0,
    )
    .unwrap()
}

/// F∥ of literature §3.2 (receiver below a corner, planes parallel).
fn f_parallel(a: f64, b: f64, h: f64) -> f64 {
    let (x, y) = (a / h, b / h);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

#[test]
fn area_receiver_on_edge_vertex_plane_and_just_behind() {
    let s = square_panel();
    assert!((s.plane().normal - DVec3::NEG_Y).length() < 1e-15);
    let up = DVec3::Y;
    // In the source's plane: on an edge, at a vertex, inside and outside: 0 (defined).
    for p in [
        DVec3::new(0.5, 0.0, 0.0),
        DVec3::ZERO,
        DVec3::new(1.0, 0.0, 1.0),
        DVec3::new(0.5, 0.0, 0.5),
        DVec3::new(3.0, 0.0, 0.5),
    ] {
        for n in [up, DVec3::new(0.3, 1.0, 0.0).normalize(), DVec3::X] {
            assert_eq!(s.illuminance(p, n), 0.0, "in plane at {p}");
        }
    }
    // Just behind: 0.
    assert_eq!(
        s.illuminance(DVec3::new(0.5, 1e-12, 0.5), DVec3::NEG_Y),
        0.0
    );
    // Just in front of a vertex and of an edge midpoint: the corner formula.
    for h in [1e-9, 1e-6, 1e-3] {
        let e_vertex = s.illuminance(DVec3::new(0.0, -h, 0.0), up);
        let want = PI * 100.0 * f_parallel(1.0, 1.0, h);
        assert!(
            (e_vertex - want).abs() < 1e-12 * want,
            "vertex h={h}: {e_vertex} vs {want}"
        );
        let e_edge = s.illuminance(DVec3::new(0.5, -h, 0.0), up);
        let want = 2.0 * PI * 100.0 * f_parallel(0.5, 1.0, h);
        assert!(
            (e_edge - want).abs() < 1e-12 * want,
            "edge h={h}: {e_edge} vs {want}"
        );
    }
}

#[test]
fn point_source_grazing_and_far() {
    let s = PointSource::new(
        DVec3::ZERO,
        DVec3::NEG_Y,
        None,
        Distribution::Nishita(Nishita::new(1000.0).unwrap()),
    )
    .unwrap();
    // Receiver 1e4 m away on the axis, and at grazing incidence.
    let e = s.illuminance(DVec3::new(0.0, -1e4, 0.0), DVec3::Y);
    assert!((e - 1000.0 / 1e8).abs() < 1e-14 * e);
    let n = DVec3::new(1.0, 1e-9, 0.0).normalize();
    let p = DVec3::new(0.0, -2.0, 0.0);
    let e = s.illuminance(p, n);
    let want = 1000.0 * (2.0 / n.length() * n.y) / 8.0;
    assert!((e - want).abs() < 1e-9 * want, "{e} vs {want}");
}

/// Magnitudes from 1e-12 to 1e12 with either sign, and exact zero.
fn extreme() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => (-12.0f64..12.0, any::<bool>()).prop_map(|(e, s)| if s { 10f64.powf(e) } else { -(10f64.powf(e)) }),
        1 => Just(0.0),
        1 => -1.0f64..1.0,
    ]
}

fn extreme_vec() -> impl Strategy<Value = DVec3> {
    (extreme(), extreme(), extreme()).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

#[test]
fn never_nan_never_negative_over_extreme_inputs() {
    let strategy = (
        extreme_vec(),
        extreme_vec(),
        extreme_vec(),
        extreme_vec(),
        (0usize..4, 0usize..4),
        (extreme(), extreme()),
    );
    let table = Tabulated::uniform(10.0, (0..=18).map(|k| (18 - k) as f64).collect()).unwrap();
    run_cases(
        4000,
        strategy,
        |(a, b, p, n, (coincide, kind), (t0, t1)), _| {
            let Some(n) = n.try_normalize() else {
                return Ok(());
            };
            // Coincident points: P at a source's vertex or end, or the ends equal.
            let p = match coincide {
                0 => a,
                1 => b,
                _ => p,
            };
            let b = if coincide == 3 {
                a + (b - a) * 1e-15
            } else {
                b
            };
            let mut lights: Vec<Light> = Vec::new();
            let dist = match kind {
                0 => Distribution::Nishita(Nishita::new(1e3).unwrap()),
                1 => Distribution::CosinePower(CosinePower::new(1e3, 7.5).unwrap()),
                _ => Distribution::Tabulated(table.clone()),
            };
            if let Ok(s) = PointSource::new(a, b - a, None, dist) {
                lights.push(s.into());
            }
            if let Ok(s) = LinearSource::new(a, b, 1e3) {
                let e = s.illuminance_interval(p, n, t0, t1);
                prop_assert!(e.is_finite() && e >= 0.0, "interval [{t0}, {t1}]: {e}");
                lights.push(s.into());
            }
            let c = a + (b - a).any_orthonormal_vector() * (b - a).length();
            if let Ok(s) = AreaSource::new(vec![a, b, c], 1e3) {
                lights.push(s.into());
            }
            for l in &lights {
                let e = l.illuminance(p, n);
                prop_assert!(e.is_finite() && e >= 0.0, "{l:?} at {p}, n {n}: {e}");
            }
            Ok(())
        },
    );
}
