//! Distributions: definitions, closed-form flux against quadrature, the
//! cosine look-up path against interpolation in θ, and validation.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use scanlux_geom::DVec3;
use scanlux_photometry::{
    CGammaTable, CosinePower, Distribution, Isotropic, LUT_DEVIATION_BOUND, Nishita,
    PhotometryError, Spot, Tabulated,
};

use crate::reference::integrate;

/// Flux quadrature tolerance; flux closed forms must agree to 1e-10.
const FLUX_TOL: f64 = 1e-10;

fn dir(theta: f64, c: f64) -> DVec3 {
    DVec3::new(theta.sin() * c.cos(), theta.sin() * c.sin(), theta.cos())
}

/// Φ = 2π ∫ I(θ) sin θ dθ by quadrature, split at `kinks` (radians).
fn symmetric_flux_by_quadrature(d: &Distribution, kinks: &[f64]) -> f64 {
    let mut breaks = vec![0.0, PI];
    breaks.extend_from_slice(kinks);
    let q = integrate(
        |t| TAU * d.intensity(dir(t, 0.0)) * t.sin(),
        &breaks,
        1e-13,
        0.0,
    );
    assert!(q.converged, "flux quadrature did not converge");
    q.value
}

fn assert_flux(d: &Distribution, kinks: &[f64]) {
    let closed = d.flux();
    let quad = symmetric_flux_by_quadrature(d, kinks);
    let err = (closed - quad).abs() / quad.abs().max(1e-300);
    assert!(
        err < FLUX_TOL,
        "flux {closed} vs quadrature {quad}: rel err {err:e} for {d:?}"
    );
}

/// Key values every 10° of the textbook curve (1 + cos θ)/2 · 1000 cd.
fn nishita_table_10deg() -> Vec<f64> {
    (0..=18)
        .map(|k| 500.0 * (1.0 + (k as f64 * 10f64.to_radians()).cos()))
        .collect()
}

/// An irregular 10° table (a batwing-like downlight, zero from 90° on).
fn batwing_table_10deg() -> Vec<f64> {
    vec![
        620.0, 700.0, 810.0, 930.0, 990.0, 870.0, 560.0, 240.0, 60.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.0,
    ]
}

#[test]
fn analytic_distributions_follow_their_definitions() {
    let iso = Distribution::Isotropic(Isotropic::new(7.0).unwrap());
    let nis = Distribution::Nishita(Nishita::new(100.0).unwrap());
    let cp = Distribution::CosinePower(CosinePower::new(50.0, 3.0).unwrap());
    for k in 0..=36 {
        let t = k as f64 * 5f64.to_radians();
        let v = dir(t, 0.3 * k as f64);
        assert_eq!(iso.intensity(v), 7.0);
        assert!((nis.intensity(v) - 50.0 * (1.0 + t.cos())).abs() < 1e-12);
        let want = if t < FRAC_PI_2 {
            50.0 * t.cos().powi(3)
        } else {
            0.0
        };
        assert!((cp.intensity(v) - want).abs() < 1e-12, "cos^3 at {t}");
    }
    // The textbook's curve: I at 0°, I/2 at 90°, 0 at 180°.
    assert_eq!(nis.intensity(DVec3::Z), 100.0);
    assert!((nis.intensity(DVec3::X) - 50.0).abs() < 1e-15);
    assert_eq!(nis.intensity(DVec3::NEG_Z), 0.0);
}

#[test]
fn spot_matches_gltf_reference_falloff() {
    // The KHR_lights_punctual README's recommended implementation, written out.
    for &(inner, outer) in &[(0.2, 0.5), (0.0, FRAC_PI_2), (0.3, 0.3), (0.5, 0.5004)] {
        let s = Spot::new(10.0, inner, outer).unwrap();
        let d = Distribution::Spot(s);
        let scale = 1.0 / (f64::cos(inner) - f64::cos(outer)).max(0.001);
        let offset = -f64::cos(outer) * scale;
        for k in 0..=1000 {
            let t = k as f64 * 0.001 * PI;
            let a = (t.cos() * scale + offset).clamp(0.0, 1.0);
            let want = 10.0 * a * a;
            assert!(
                (d.intensity(dir(t, 1.0)) - want).abs() < 1e-9,
                "spot {inner}/{outer} at {t}"
            );
        }
    }
}

#[test]
fn closed_form_flux_matches_quadrature_for_every_distribution() {
    assert_flux(&Distribution::Isotropic(Isotropic::new(3.0).unwrap()), &[]);
    let n = Distribution::Nishita(Nishita::new(1000.0).unwrap());
    assert_flux(&n, &[]);
    assert!((n.flux() - TAU * 1000.0).abs() < 1e-9);
    for &e in &[0.0, 1.0, 2.5, 10.0, 100.0] {
        assert_flux(
            &Distribution::CosinePower(CosinePower::new(10.0, e).unwrap()),
            &[FRAC_PI_2],
        );
    }
    // Three cone pairs, a hard cut-off and one where glTF's 0.001 guard acts.
    for &(i, o) in &[
        (0.0, std::f64::consts::FRAC_PI_4),
        (0.349, 0.524),
        (1.0, 1.5),
        (0.4, 0.4),
        (0.5, 0.5004),
        (0.01, 0.02),
    ] {
        let s = Spot::new(100.0, i, o).unwrap();
        let g = 1.0 / (f64::cos(i) - f64::cos(o)).max(0.001);
        // The ramp reaches 1 where cos θ = cos θo + 1/g.
        let full = (f64::cos(o) + 1.0 / g).min(1.0).acos();
        assert_flux(&Distribution::Spot(s), &[i, o, full]);
        if f64::cos(i) - f64::cos(o) >= 0.001 {
            let lit = (1.0 - f64::cos(i)) + (f64::cos(i) - f64::cos(o)) / 3.0;
            assert!((s.flux() - TAU * 100.0 * lit).abs() < 1e-10 * s.flux());
        }
    }
    let nodes10: Vec<f64> = (0..=18).map(|k| (10.0 * k as f64).to_radians()).collect();
    for table in [nishita_table_10deg(), batwing_table_10deg()] {
        let t = Distribution::Tabulated(Tabulated::uniform(10.0, table).unwrap());
        assert_flux(&t, &nodes10);
    }
    // The tabulated Nishita curve approaches 2π·1000 (piecewise-linear error).
    let t = Tabulated::uniform(10.0, nishita_table_10deg()).unwrap();
    assert!((t.flux() / (TAU * 1000.0) - 1.0).abs() < 2e-3);
    // A partial table (to 60°) and a non-uniform one, including narrow steps.
    let partial = Tabulated::uniform(2.5, (0..=24).map(|k| 100.0 - k as f64).collect()).unwrap();
    let partial_nodes: Vec<f64> = (0..=24).map(|k| (2.5 * k as f64).to_radians()).collect();
    assert_flux(&Distribution::Tabulated(partial), &partial_nodes);
    let angles = vec![0.0, 0.05, 0.1, 5.0, 30.0, 90.0, 91.0, 150.0, 180.0];
    let values = vec![300.0, 301.0, 305.0, 280.0, 200.0, 50.0, 40.0, 10.0, 0.0];
    let nodes: Vec<f64> = angles.iter().map(|a: &f64| a.to_radians()).collect();
    let nu = Tabulated::from_angles(angles, values).unwrap();
    assert_flux(&Distribution::Tabulated(nu), &nodes);
}

#[test]
fn cgamma_flux_matches_2d_quadrature() {
    let c = vec![0.0, 45.0, 90.0, 200.0, 300.0];
    let g = vec![0.0, 10.0, 30.0, 60.0, 90.0, 135.0];
    let cd: Vec<Vec<f64>> = (0..c.len())
        .map(|i| {
            (0..g.len())
                .map(|k| 100.0 + 37.0 * ((i * 7 + k * 3) % 5) as f64 - 10.0 * k as f64)
                .collect()
        })
        .collect();
    let table = CGammaTable::new(c.clone(), g.clone(), cd).unwrap();
    let d = Distribution::CGamma(table.clone());
    let mut cb: Vec<f64> = c.iter().map(|x| x.to_radians()).collect();
    cb.push(TAU);
    let gb: Vec<f64> = g.iter().map(|x| x.to_radians()).chain([PI]).collect();
    let mut ok = true;
    let q = integrate(
        |ca| {
            let inner = integrate(|ga| d.intensity(dir(ga, ca)) * ga.sin(), &gb, 1e-13, 0.0);
            ok &= inner.converged;
            inner.value
        },
        &[&[0.0][..], &cb].concat(),
        1e-13,
        0.0,
    );
    assert!(q.converged && ok);
    let err = (table.flux() - q.value).abs() / q.value;
    assert!(
        err < FLUX_TOL,
        "C-γ flux {} vs {}: {err:e}",
        table.flux(),
        q.value
    );
}

#[test]
fn cgamma_is_bilinear_and_periodic_in_c() {
    let c = vec![0.0, 90.0, 180.0, 270.0];
    let g = vec![0.0, 90.0, 180.0];
    let cd = vec![
        vec![100.0, 50.0, 0.0],
        vec![200.0, 80.0, 10.0],
        vec![100.0, 60.0, 0.0],
        vec![40.0, 20.0, 0.0],
    ];
    let t = CGammaTable::new(c, g, cd).unwrap();
    let d90 = 90f64.to_radians();
    // Nodes are reproduced.
    assert!((t.intensity_at(d90, d90) - 80.0).abs() < 1e-12);
    assert!((t.intensity_dir(dir(d90, d90)) - 80.0).abs() < 1e-9);
    // Cell centre = mean of the four corners.
    let mid = t.intensity_at(45f64.to_radians(), 45f64.to_radians());
    assert!((mid - (100.0 + 50.0 + 200.0 + 80.0) / 4.0).abs() < 1e-12);
    // Between C270 and C360 = C0: the wrap interval.
    let wrap = t.intensity_at(315f64.to_radians(), d90);
    assert!((wrap - 0.5 * (20.0 + 50.0)).abs() < 1e-12);
    assert!((t.intensity_at(-45f64.to_radians(), d90) - wrap).abs() < 1e-12);
    // One plane = a rotationally symmetric table.
    let one = CGammaTable::new(
        vec![0.0],
        vec![0.0, 90.0, 180.0],
        vec![vec![10.0, 5.0, 1.0]],
    )
    .unwrap();
    let tab = Tabulated::from_angles(vec![0.0, 90.0, 180.0], vec![10.0, 5.0, 1.0]).unwrap();
    assert!((one.flux() - tab.flux()).abs() < 1e-12 * tab.flux());
    for k in 0..50 {
        let th = k as f64 * 0.06;
        assert!((one.intensity_dir(dir(th, k as f64)) - tab.intensity_at_angle(th)).abs() < 1e-9);
    }
}

/// Max |I_lut − I_θ| / peak over a dense sweep of θ (including the nodes,
/// both poles and points just off them), and over the azimuth.
fn lut_deviation(t: &Tabulated) -> f64 {
    let mut worst = 0.0f64;
    let n = 200_000;
    for k in 0..=n {
        let base = PI * k as f64 / n as f64;
        for theta in [base, (base + 1e-9).min(PI), (base - 1e-9).max(0.0)] {
            let v = dir(theta, 0.7 * k as f64);
            let lut = t.intensity_dir(v);
            // θ is known from the construction (acos of v.z would be the
            // least accurate quantity here, near the poles).
            let exact = t.intensity_at_angle(theta);
            worst = worst.max((lut - exact).abs() / t.peak());
        }
    }
    worst
}

#[test]
fn cosine_lut_matches_interpolation_in_theta() {
    let mut report = Vec::new();
    for (name, table) in [
        ("nishita 10°", nishita_table_10deg()),
        ("batwing 10°", batwing_table_10deg()),
    ] {
        let t = Tabulated::uniform(10.0, table).unwrap();
        let dev = lut_deviation(&t);
        report.push(format!("{name}: {dev:.2e}"));
        assert!(
            dev <= LUT_DEVIATION_BOUND,
            "{name}: cosine LUT deviates {dev:e} of peak"
        );
    }
    // A non-uniform table goes through the node→interval map.
    let nu = Tabulated::from_angles(
        vec![0.0, 0.3, 7.0, 45.0, 89.9, 90.0, 179.0, 180.0],
        vec![10.0, 11.0, 30.0, 20.0, 5.0, 0.0, 3.0, 1.0],
    )
    .unwrap();
    let dev = lut_deviation(&nu);
    report.push(format!("non-uniform: {dev:.2e}"));
    assert!(dev <= LUT_DEVIATION_BOUND, "non-uniform: {dev:e}");
    eprintln!("cosine LUT deviation / peak: {}", report.join(", "));
}

#[test]
fn tables_reproduce_keys_and_are_zero_beyond_the_last_angle() {
    let t = Tabulated::uniform(10.0, vec![5.0, 4.0, 3.0, 2.0]).unwrap();
    for k in 0..4 {
        let th = (10.0 * k as f64).to_radians();
        assert!((t.intensity_at_angle(th) - (5.0 - k as f64)).abs() < 1e-12);
        assert!((t.intensity_dir(dir(th, 0.0)) - (5.0 - k as f64)).abs() < 1e-9);
    }
    assert!((t.intensity_at_angle(15f64.to_radians()) - 3.5).abs() < 1e-12);
    // Beyond 30°: zero, documented.
    assert_eq!(t.intensity_at_angle(31f64.to_radians()), 0.0);
    assert_eq!(t.intensity_dir(dir(31f64.to_radians(), 0.0)), 0.0);
    assert_eq!(t.intensity_dir(DVec3::NEG_Z), 0.0);
}

#[test]
fn constructors_reject_bad_input_with_typed_errors() {
    use PhotometryError as E;
    assert!(matches!(Isotropic::new(-1.0), Err(E::Negative { .. })));
    assert!(matches!(Nishita::new(f64::NAN), Err(E::NonFinite { .. })));
    assert!(matches!(
        CosinePower::new(1.0, -0.5),
        Err(E::Negative { .. })
    ));
    assert!(matches!(
        CosinePower::new(f64::INFINITY, 1.0),
        Err(E::NonFinite { .. })
    ));
    assert!(matches!(
        Spot::new(1.0, 0.6, 0.5),
        Err(E::ConeAngles { .. })
    ));
    assert!(matches!(
        Spot::new(1.0, -0.1, 0.5),
        Err(E::ConeAngles { .. })
    ));
    assert!(matches!(
        Spot::new(1.0, 0.1, 2.0),
        Err(E::ConeAngles { .. })
    ));
    assert!(matches!(
        Tabulated::uniform(10.0, vec![]),
        Err(E::TableTooShort { .. })
    ));
    assert!(matches!(
        Tabulated::uniform(10.0, vec![1.0]),
        Err(E::TableTooShort { .. })
    ));
    assert!(matches!(
        Tabulated::uniform(7.0, vec![1.0, 2.0]),
        Err(E::StepDoesNotDivide180 { .. })
    ));
    assert!(matches!(
        Tabulated::uniform(0.0, vec![1.0, 2.0]),
        Err(E::StepDoesNotDivide180 { .. })
    ));
    assert!(matches!(
        Tabulated::uniform(90.0, vec![1.0; 4]),
        Err(E::TableTooLong { .. })
    ));
    assert!(matches!(
        Tabulated::uniform(10.0, vec![1.0, -2.0]),
        Err(E::Negative { .. })
    ));
    assert!(matches!(
        Tabulated::uniform(10.0, vec![1.0, f64::NAN]),
        Err(E::NonFinite { .. })
    ));
    assert!(Tabulated::uniform(2.5, vec![1.0; 73]).is_ok());
    assert!(Tabulated::uniform(0.1, vec![1.0; 1801]).is_ok());
    assert!(matches!(
        Tabulated::from_angles(vec![0.0, 10.0, 10.0], vec![1.0; 3]),
        Err(E::AnglesNotIncreasing { index: 2, .. })
    ));
    assert!(matches!(
        Tabulated::from_angles(vec![0.0, 190.0], vec![1.0; 2]),
        Err(E::AngleOutOfRange { index: 1, .. })
    ));
    assert!(matches!(
        Tabulated::from_angles(vec![0.0, 90.0], vec![1.0; 3]),
        Err(E::LengthMismatch { .. })
    ));
    assert!(matches!(
        CGammaTable::new(vec![0.0, 90.0], vec![0.0, 90.0], vec![vec![1.0, 1.0]]),
        Err(E::LengthMismatch { .. })
    ));
    assert!(matches!(
        CGammaTable::new(vec![0.0], vec![0.0, 90.0], vec![vec![1.0]]),
        Err(E::LengthMismatch { .. })
    ));
    assert!(matches!(
        CGammaTable::new(vec![0.0, 400.0], vec![0.0, 90.0], vec![vec![1.0; 2]; 2]),
        Err(E::AngleOutOfRange { .. })
    ));
    assert!(matches!(
        CGammaTable::new(vec![], vec![0.0, 90.0], vec![]),
        Err(E::TableTooShort { .. })
    ));
    // Messages say what is wrong.
    let msg = Spot::new(1.0, 0.6, 0.5).unwrap_err().to_string();
    assert!(msg.contains("inner") && msg.contains("outer"), "{msg}");
    let msg = Tabulated::uniform(7.0, vec![1.0, 2.0])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("does not divide 180"), "{msg}");
}
