//! Physical laws: inverse square, additivity over pieces, translation
//! invariance and flux conservation through a closed box.

use std::f64::consts::TAU;

use proptest::prelude::*;
use scanlux_geom::DVec3;
use scanlux_photometry::{
    AreaSource, CosinePower, Distribution, Isotropic, Light, LinearSource, Nishita, PointSource,
    Spot, Tabulated, polygon_illuminance_signed,
};

use crate::area::{convex_polygon, rotation};
use crate::reference::integrate_rect;
use crate::support::{record, run_cases};

/// Additivity must hold to this relative accuracy (the 1e-13).
const SPLIT_TOL: f64 = 1e-13;

/// Absolute slack for additivity, as a fraction of the source's scale
/// (π·Ls for a polygon): Lambert's sum adds O(1) edge terms, so a result
/// far below the scale (near edge-on views) carries ~10 ulp of the scale
/// in absolute rounding whatever the algorithm.
const SPLIT_ABS: f64 = 2e-15;

/// Translating everything by 1e5 m must keep E to this relative accuracy.
const TRANSLATION_TOL: f64 = 1e-9;

/// Flux through a closed box vs closed form; the face quadratures are asked
/// for 1e-11.
const BOX_FLUX_TOL: f64 = 1e-9;

fn unit(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

#[test]
fn inverse_square_on_the_axis() {
    let p = PointSource::new(
        DVec3::ZERO,
        DVec3::NEG_Y,
        None,
        Distribution::Nishita(Nishita::new(800.0).unwrap()),
    )
    .unwrap();
    for r in [1e-3, 0.5, 1.0, 7.0, 1e4] {
        let e = p.illuminance(DVec3::new(0.0, -r, 0.0), DVec3::Y);
        assert!(
            (e * r * r - 800.0).abs() < 1e-12 * 800.0,
            "r = {r}: E r² = {}",
            e * r * r
        );
    }
    // Far from a segment (broadside) and a panel (on its axis), E·r² tends
    // to the point-source value I·L and Ls·A, with a (size/r)² correction.
    let l =
        LinearSource::new(DVec3::new(-0.5, 0.0, 0.0), DVec3::new(0.5, 0.0, 0.0), 100.0).unwrap();
    let a = AreaSource::new(
        vec![
            DVec3::new(-0.5, 0.0, -0.5),
            DVec3::new(0.5, 0.0, -0.5),
            DVec3::new(0.5, 0.0, 0.5),
            DVec3::new(-0.5, 0.0, 0.5),
        ],
        100.0,
    )
    .unwrap();
    for r in [1e2, 1e3, 1e4] {
        let el = l.illuminance(DVec3::new(0.0, -r, 0.0), DVec3::Y) * r * r;
        assert!(
            (el / 100.0 - 1.0).abs() < 1.0 / (r * r),
            "segment at {r}: {el}"
        );
        let ea = a.illuminance(DVec3::new(0.0, -r, 0.0), DVec3::Y) * r * r;
        assert!(
            (ea / 100.0 - 1.0).abs() < 1.0 / (r * r),
            "panel at {r}: {ea}"
        );
    }
}

#[test]
fn splitting_a_segment_sums_to_the_whole() {
    let strategy = (
        prop::array::uniform3(-2.0f64..2.0),
        prop::array::uniform3(-2.0f64..2.0),
        prop::array::uniform3(-2.0f64..2.0),
        crate::support::angles(),
        prop::collection::vec(0.0f64..1.0, 1..6),
    );
    let worst = run_cases(400, strategy, |(a, b, p, (nt, np), mut cuts), worst| {
        let (a, b, p) = (
            DVec3::from_array(a),
            DVec3::from_array(b),
            DVec3::from_array(p),
        );
        prop_assume!((b - a).length() > 1e-2);
        let n = unit(nt, np);
        let src = LinearSource::new(a, b, 100.0).unwrap();
        let whole = src.illuminance(p, n);
        cuts.push(0.0);
        cuts.push(1.0);
        cuts.sort_by(f64::total_cmp);
        let parts: f64 = cuts
            .windows(2)
            .map(|w| src.illuminance_interval(p, n, w[0], w[1]))
            .sum();
        // As separate sources too (one cut, the midpoint of the parameter range).
        let m = a + (b - a) * cuts[1];
        let two = if cuts[1] > 1e-6 && cuts[1] < 1.0 - 1e-6 {
            LinearSource::new(a, m, 100.0).unwrap().illuminance(p, n)
                + LinearSource::new(m, b, 100.0).unwrap().illuminance(p, n)
        } else {
            whole
        };
        let scale = whole.max(1e-300);
        let err = ((parts - whole).abs() / scale).max((two - whole).abs() / scale);
        record(worst, err);
        prop_assert!(
            whole == 0.0 && parts == 0.0 || err <= SPLIT_TOL,
            "whole {whole} parts {parts} two {two}: {err:e}"
        );
        Ok(())
    });
    eprintln!("segment splitting worst relative mismatch: {worst:.2e}");
}

#[test]
fn splitting_a_polygon_sums_to_the_whole() {
    let strategy = (
        prop::collection::vec(0.0f64..TAU, 4..=8),
        (crate::support::angles(), 0.0f64..TAU),
        prop::array::uniform3(-1.5f64..1.5),
        0.05f64..2.0,
        crate::support::angles(),
        2usize..4,
    );
    let worst = run_cases(
        400,
        strategy,
        |(angles, ((rt, rp), ra), off, height, (nt, np), cut), worst| {
            let rot = rotation(unit(rt, rp), ra);
            let poly = convex_polygon(&angles, 1.0, 0.6, rot, DVec3::ZERO);
            let normal = rot * DVec3::Z;
            let p = rot * DVec3::from_array(off).with_z(0.0) + normal * height;
            let n = unit(nt, np);
            // Cut along the diagonal from vertex 0 to vertex `cut`: two convex pieces.
            let cut = cut.min(poly.len() - 2);
            let first: Vec<DVec3> = poly[..=cut].to_vec();
            let second: Vec<DVec3> = poly[cut..].iter().copied().chain([poly[0]]).collect();
            let whole = polygon_illuminance_signed(&poly, p, n, 50.0);
            let parts = polygon_illuminance_signed(&first, p, n, 50.0)
                + polygon_illuminance_signed(&second, p, n, 50.0);
            let abs = SPLIT_ABS * std::f64::consts::PI * 50.0;
            let err = (parts - whole).abs() / whole.abs().max(abs / SPLIT_TOL);
            record(worst, err);
            prop_assert!(err <= SPLIT_TOL, "whole {whole} parts {parts}: {err:e}");
            Ok(())
        },
    );
    eprintln!("polygon splitting worst relative mismatch: {worst:.2e}");
}

/// The three finite sources of the translation test, from the reference
/// point `q` of each.
fn sources_at(q: DVec3, v: [DVec3; 4]) -> Vec<Light> {
    vec![
        PointSource::new(
            q,
            DVec3::NEG_Y,
            None,
            Distribution::Nishita(Nishita::new(100.0).unwrap()),
        )
        .unwrap()
        .into(),
        LinearSource::new(v[0], v[2], 100.0).unwrap().into(),
        AreaSource::new(v.to_vec(), 100.0).unwrap().into(),
    ]
}

#[test]
fn translation_by_1e5_m_keeps_the_result() {
    // The far scene is built at 1e5 m (so its coordinates carry the f64
    // grid there, ulp 1.5e-11 m); the near scene is the far one shifted
    // back by exactly t (x − t is exact for these magnitudes), so both are
    // the same geometry and any difference is the kernels' own loss of
    // accuracy at large coordinates.
    let strategy = (
        prop::array::uniform3(-2.0f64..2.0),
        prop::array::uniform3(-2.0f64..2.0),
        crate::support::angles(),
        prop::array::uniform3(-1.0f64..1.0),
    );
    let worst = run_cases(400, strategy, |(p, q, (nt, np), dir), worst| {
        let (p, q) = (DVec3::from_array(p), DVec3::from_array(q));
        let n = unit(nt, np);
        let t = DVec3::from_array(dir).try_normalize().unwrap_or(DVec3::X) * 1e5;
        prop_assume!((p - q).length() > 1e-3);
        let offsets = [
            DVec3::ZERO,
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(0.0, 0.0, 1.0),
        ];
        let far_v = offsets.map(|o| q + t + o);
        let (far_q, far_p) = (q + t, p + t);
        let near_v = far_v.map(|v| v - t);
        let (near_q, near_p) = (far_q - t, far_p - t);
        for (near, far) in sources_at(near_q, near_v)
            .iter()
            .zip(sources_at(far_q, far_v).iter())
        {
            let e0 = near.illuminance(near_p, n);
            let e1 = far.illuminance(far_p, n);
            let err = (e1 - e0).abs() / e0.abs().max(1e-300);
            record(worst, err);
            prop_assert!(
                e0 == 0.0 && e1 == 0.0 || err <= TRANSLATION_TOL,
                "{near:?}: {e0} vs translated {e1}: {err:e}"
            );
        }
        Ok(())
    });
    eprintln!("translation by 1e5 m worst relative change: {worst:.2e}");
}

/// ∮ E dA over the closed box [lo, hi] (receivers facing inward), with
/// extra break coordinates per axis.
fn box_flux(light: &Light, lo: DVec3, hi: DVec3, breaks: [&[f64]; 3]) -> f64 {
    let mut total = 0.0;
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let ub: Vec<f64> = [lo[u], hi[u]].iter().chain(breaks[u]).copied().collect();
        let vb: Vec<f64> = [lo[v], hi[v]].iter().chain(breaks[v]).copied().collect();
        for (side, inward) in [(lo[axis], 1.0), (hi[axis], -1.0)] {
            let mut n = DVec3::ZERO;
            n[axis] = inward;
            let q = integrate_rect(
                |x, y| {
                    let mut p = DVec3::ZERO;
                    p[axis] = side;
                    p[u] = x;
                    p[v] = y;
                    light.illuminance(p, n)
                },
                &ub,
                &vb,
                1e-11,
            );
            assert!(q.converged, "box face quadrature did not converge");
            total += q.value;
        }
    }
    total
}

#[test]
fn flux_through_a_closed_box_equals_closed_form_flux() {
    let lo = DVec3::new(-1.0, -1.3, -0.9);
    let hi = DVec3::new(1.2, 1.0, 1.1);
    let at = DVec3::new(0.1, 0.2, -0.1);
    let none: &[f64] = &[];
    let mut cases: Vec<(&str, Light, [&[f64]; 3])> = vec![
        (
            "isotropic",
            PointSource::new(
                at,
                DVec3::Y,
                None,
                Distribution::Isotropic(Isotropic::new(50.0).unwrap()),
            )
            .unwrap()
            .into(),
            [none; 3],
        ),
        (
            "nishita",
            PointSource::new(
                at,
                DVec3::new(0.3, -1.0, 0.2),
                None,
                Distribution::Nishita(Nishita::new(50.0).unwrap()),
            )
            .unwrap()
            .into(),
            [none; 3],
        ),
    ];
    // Kinks on the faces at the source's horizontal plane (cos θ = 0 for an axis along −y).
    let y_kink = [at.y];
    cases.push((
        "cosine power n=1",
        PointSource::new(
            at,
            DVec3::NEG_Y,
            None,
            Distribution::CosinePower(CosinePower::new(50.0, 1.0).unwrap()),
        )
        .unwrap()
        .into(),
        [none, &y_kink, none],
    ));
    cases.push((
        "linear",
        LinearSource::new(DVec3::new(-0.5, 0.3, 0.1), DVec3::new(0.7, -0.2, 0.4), 30.0)
            .unwrap()
            .into(),
        [none; 3],
    ));
    let y0 = [0.1];
    cases.push((
        "area",
        AreaSource::new(
            vec![
                DVec3::new(-0.4, 0.1, -0.3),
                DVec3::new(0.5, 0.1, -0.35),
                DVec3::new(0.45, 0.1, 0.4),
                DVec3::new(-0.3, 0.1, 0.5),
            ],
            20.0,
        )
        .unwrap()
        .into(),
        [none, &y0, none],
    ));
    for (name, light, breaks) in &cases {
        let through = box_flux(light, lo, hi, *breaks);
        let closed = light.flux().unwrap();
        let err = (through - closed).abs() / closed;
        eprintln!("box flux {name}: {through:.12} lm vs closed form {closed:.12} lm ({err:.1e})");
        assert!(
            err < BOX_FLUX_TOL,
            "{name}: box {through} vs closed form {closed}: {err:e}"
        );
    }
    // Tabulated and spot distributions have kinks on cones; their flux is
    // checked against 1-D quadrature in distributions.rs, and here (with
    // a looser, kink-limited tolerance) through the box as a whole.
    let table = Tabulated::uniform(30.0, vec![100.0, 90.0, 60.0, 30.0, 10.0, 5.0, 0.0]).unwrap();
    let spot = Spot::new(100.0, 0.3, 0.6).unwrap();
    for (name, d) in [
        ("tabulated", Distribution::Tabulated(table)),
        ("spot", Distribution::Spot(spot)),
    ] {
        let light: Light = PointSource::new(at, DVec3::NEG_Y, None, d).unwrap().into();
        let through = box_flux(&light, lo, hi, [none, none, none]);
        let closed = light.flux().unwrap();
        let err = (through - closed).abs() / closed;
        eprintln!("box flux {name}: {through:.10} lm vs closed form {closed:.10} lm ({err:.1e})");
        assert!(err < BOX_FLUX_TOL, "{name}: {err:e}");
    }
}
