//! Shared test helpers: error measures, the worst-error recorder and the
//! deterministic proptest runner.

use std::cell::Cell;

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseResult, TestRng, TestRunner};

/// The accuracy target: closed form vs reference quadrature.
pub const REL_TOL: f64 = 1e-10;

/// Values below this fraction of the configuration's local illuminance
/// scale are compared absolutely (the floor).
pub const FLOOR: f64 = 1e-12;

/// Tolerance requested from the reference quadrature: two orders below the
/// accuracy asserted, so the oracle's own error cannot matter.
pub const QUAD_REL: f64 = 1e-12;

/// Below the floor, the absolute error allowed, as a fraction of the local
/// scale: a few ulp of the scale (2.2e-16 each), which is what any f64
/// evaluation of a sum of scale-sized terms can promise for a tiny result.
pub const BELOW_FLOOR_ABS: f64 = 1e-15;

/// |a − b| / max(|b|, floor): the relative error above the floor.
pub fn rel_err(a: f64, b: f64, floor: f64) -> f64 {
    (a - b).abs() / b.abs().max(floor)
}

/// The acceptance rule for a closed form `e` against its oracle
/// `reference`, at a configuration whose illuminance scale is `scale`:
/// relative error ≤ REL_TOL where |reference| ≥ FLOOR·scale, absolute
/// error ≤ BELOW_FLOOR_ABS·scale below. Returns (the relative error if
/// above the floor, else 0; whether the rule holds).
pub fn accept(e: f64, reference: f64, scale: f64) -> (f64, bool) {
    let diff = (e - reference).abs();
    if reference.abs() >= FLOOR * scale {
        let rel = diff / reference.abs();
        (rel, rel <= REL_TOL)
    } else {
        (0.0, diff <= BELOW_FLOOR_ABS * scale)
    }
}

/// Runs `test` on `cases` deterministic samples of `strategy` (same cases
/// on every run and machine), returning the worst value `test` reported.
pub fn run_cases<S: Strategy>(
    cases: u32,
    strategy: S,
    test: impl Fn(S::Value, &Cell<f64>) -> TestCaseResult,
) -> f64
where
    S::Value: std::fmt::Debug,
{
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    let worst = Cell::new(0.0f64);
    if let Err(e) = runner.run(&strategy, |v| test(v, &worst)) {
        panic!("{e}");
    }
    worst.get()
}

/// Records `e` into `worst` if larger.
pub fn record(worst: &Cell<f64>, e: f64) {
    if e > worst.get() {
        worst.set(e);
    }
}

/// Spherical angles (θ, φ) of a random direction (not uniform on the
/// sphere; the tests want the poles too).
pub fn angles() -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    (0.0..std::f64::consts::PI, 0.0..std::f64::consts::TAU)
}
