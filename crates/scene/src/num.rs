//! The one way scanlux prints numbers in messages and reports (the other
//! crates and the command line use [`Num`] too).
//!
//! Rust's `{}` for f64 is the shortest round-trip decimal but never uses an
//! exponent, so 1e300 prints as 301 digits. [`Num`] prints the shortest
//! round-trip form in plain decimal inside [`PLAIN_MIN`, `PLAIN_MAX`) and in
//! exponent form (`1e300`, `2.5e-7`) outside it; [`Fixed`] prints a fixed
//! number of decimals inside that range and the shortest exponent form
//! outside it.

use std::fmt;

/// Smallest magnitude printed without an exponent: 10⁻⁴ (a tenth of a
/// millimetre in metres).
pub(crate) const PLAIN_MIN: f64 = 1e-4;

/// Magnitude from which numbers get an exponent: 10⁹ (plain decimals
/// longer than ten digits are hard to read).
pub(crate) const PLAIN_MAX: f64 = 1e9;

/// Whether `x` is printed without an exponent (zero and non-finite values
/// included).
fn plain(x: f64) -> bool {
    let a = x.abs();
    !a.is_finite() || a == 0.0 || (PLAIN_MIN..PLAIN_MAX).contains(&a)
}

/// Shortest round-trip form of an f64, with an exponent outside
/// [`PLAIN_MIN`, `PLAIN_MAX`).
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if plain(self.0) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// `decimals` fixed decimals inside [`PLAIN_MIN`, `PLAIN_MAX`) (and for 0),
/// the shortest exponent form outside.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fixed(pub(crate) f64, pub(crate) usize);

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Fixed(x, d) = *self;
        if plain(x) || x.abs() < PLAIN_MIN {
            // Small values round to 0.000… at fixed precision, as intended.
            write!(f, "{x:.d$}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// A 3-vector as `(x, y, z)` with [`Num`] components.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Num3(pub(crate) [f64; 3]);

impl fmt::Display for Num3 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [x, y, z] = self.0;
        write!(f, "({}, {}, {})", Num(x), Num(y), Num(z))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_inside_the_range_exponent_outside() {
        assert_eq!(Num(0.5).to_string(), "0.5");
        assert_eq!(Num(0.0).to_string(), "0");
        assert_eq!(Num(-0.0).to_string(), "-0");
        assert_eq!(Num(123456.0).to_string(), "123456");
        assert_eq!(Num(1e300).to_string(), "1e300");
        assert_eq!(Num(-2.5e-7).to_string(), "-2.5e-7");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
        assert_eq!(Num(f64::INFINITY).to_string(), "inf");
        assert_eq!(Num(0.1 + 0.2).to_string(), "0.30000000000000004");
        assert_eq!(Num3([1.0, 1e300, 0.25]).to_string(), "(1, 1e300, 0.25)");
    }

    #[test]
    fn fixed_keeps_decimals_inside_and_exponent_outside() {
        assert_eq!(Fixed(1.23456, 3).to_string(), "1.235");
        assert_eq!(Fixed(1e-7, 3).to_string(), "0.000");
        assert_eq!(Fixed(1e301, 1).to_string(), "1e301");
        assert_eq!(Fixed(0.0, 1).to_string(), "0.0");
    }
}
