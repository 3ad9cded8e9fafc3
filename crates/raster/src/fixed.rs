//! Sub-pixel fixed point: screen coordinates in 1/256 pixel (24.8).
//!
//! Vertices are snapped once to this grid; all coverage decisions after that
//! are exact integer arithmetic (see [`crate::edge`]), so coverage is the same
//! on every machine and the shared-edge rule holds exactly.

/// Bits of sub-pixel precision.
pub(crate) const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed-point units.
pub(crate) const ONE: i64 = 1 << SUBPIXEL_BITS;
/// Half a pixel in fixed-point units: pixel centres lie at `k·ONE + HALF`.
pub(crate) const HALF: i64 = ONE / 2;

/// Largest magnitude of a snapped coordinate, in fixed-point units (2²⁸,
/// i.e. 2²⁰ px). The guard band and [`crate::MAX_DIMENSION`] keep every
/// clipped vertex well inside it; with it, every product in the edge setup
/// (`|x|·|Δy| + |Δx|·|Δy| < 2⁶⁰`) fits in `i64`.
pub(crate) const MAX_ABS: i64 = 1 << 28;

/// A screen coordinate in 1/256 pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct Sub8(i32);

impl Sub8 {
    /// Rounds a pixel coordinate to the nearest 1/256 px (ties away from
    /// zero); `None` when it is not finite or beyond ±[`MAX_ABS`].
    #[inline]
    pub(crate) fn from_px(px: f64) -> Option<Sub8> {
        let v = px * ONE as f64;
        // `contains` is false for NaN.
        if !(-(MAX_ABS as f64)..=MAX_ABS as f64).contains(&v) {
            return None;
        }
        // Round half away from zero without a libm call: truncate (exact
        // cast in range), then the fraction `v − t` is exact in f64.
        let t = v as i64;
        let frac = v - t as f64;
        // Branch-free: the fraction's sign is as random as the input, and a
        // mispredicted branch per coordinate costs more than the compares.
        let r = t + i64::from(frac >= 0.5) - i64::from(frac <= -0.5);
        let r = r.clamp(-MAX_ABS, MAX_ABS);
        // |r| ≤ 2²⁸, so it fits in i32.
        Some(Sub8(r as i32))
    }

    /// The raw value in 1/256 px, widened for exact products.
    pub(crate) fn raw(self) -> i64 {
        i64::from(self.0)
    }
}

/// `(⌊n / d⌋, n mod d)` for `d > 0`, exact, with the remainder in `[0, d)`.
///
/// The quotient is estimated in f64 (one division, much cheaper than a
/// 64-bit integer division) and corrected with exact integer arithmetic; for
/// the magnitudes used here (`|n| < 2⁶⁰`, quotients below 2³⁰) the estimate
/// is off by at most one, so each loop runs at most once.
pub(crate) fn floor_div_rem(n: i64, d: i64) -> (i64, i64) {
    debug_assert!(d > 0, "invariant: positive denominator");
    // Truncation (a plain cast, no libm call) is within one of the floor.
    let mut q = (n as f64 / d as f64) as i64;
    let mut r = n - q * d;
    while r < 0 {
        q -= 1;
        r += d;
    }
    while r >= d {
        q += 1;
        r -= d;
    }
    (q, r)
}

/// The first pixel (row or column) index whose centre is at or after the
/// fixed-point coordinate `v`: `⌈(v − ½) / 1⌉` in pixel units.
///
/// `⌈(v − HALF) / ONE⌉ = ⌊(v − HALF + ONE − 1) / ONE⌋`, and an arithmetic
/// right shift is the floor division by a power of two (one add and one
/// shift; `|v| ≤ MAX_ABS`, so the sum cannot overflow).
#[inline]
pub(crate) fn first_centre_at_or_after(v: i64) -> i64 {
    (v - HALF + ONE - 1) >> SUBPIXEL_BITS
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `⌈n / d⌉` for `d > 0`, exact for all `i64` inputs.
    fn ceil_div(n: i64, d: i64) -> i64 {
        debug_assert!(d > 0, "invariant: positive denominator");
        let q = n.div_euclid(d);
        if n.rem_euclid(d) == 0 { q } else { q + 1 }
    }

    #[test]
    fn snapping_rounds_to_nearest_256th() {
        assert_eq!(Sub8::from_px(1.0).map(Sub8::raw), Some(256));
        assert_eq!(Sub8::from_px(0.5 / 256.0).map(Sub8::raw), Some(1));
        assert_eq!(Sub8::from_px(-0.4 / 256.0).map(Sub8::raw), Some(0));
        assert_eq!(Sub8::from_px(f64::NAN), None);
        assert_eq!(Sub8::from_px(f64::INFINITY), None);
        assert_eq!(Sub8::from_px(2.0e6), None);
        assert_eq!(Sub8::from_px(-1.5 / 256.0).map(Sub8::raw), Some(-2));
        assert_eq!(Sub8::from_px(2.5 / 256.0).map(Sub8::raw), Some(3));
        assert_eq!(Sub8::from_px(-0.49 / 256.0).map(Sub8::raw), Some(0));
    }

    #[test]
    fn first_centre_matches_exact_ceiling() {
        for v in -5000..5000 {
            let exact = (v - HALF).div_euclid(ONE) + i64::from((v - HALF).rem_euclid(ONE) != 0);
            assert_eq!(first_centre_at_or_after(v), exact, "{v}");
        }
        for v in [MAX_ABS, -MAX_ABS, MAX_ABS - 1, -MAX_ABS + 1] {
            let exact = (v - HALF).div_euclid(ONE) + i64::from((v - HALF).rem_euclid(ONE) != 0);
            assert_eq!(first_centre_at_or_after(v), exact, "{v}");
        }
    }

    #[test]
    fn ceil_div_matches_float_ceil_on_small_values() {
        for n in -600..600 {
            for d in 1..40 {
                assert_eq!(
                    ceil_div(n, d),
                    (n as f64 / d as f64).ceil() as i64,
                    "{n}/{d}"
                );
            }
        }
    }

    #[test]
    fn floor_div_rem_is_exact_at_extreme_magnitudes() {
        let cases = [
            (0, 7),
            (-1, 7),
            (i64::from(i32::MAX) * 977, 3),
            ((1 << 59) + 12345, (1 << 37) - 1),
            (-(1 << 59) + 1, 256),
            ((1 << 58) - 1, 1 << 30),
        ];
        for (n, d) in cases {
            let (q, r) = floor_div_rem(n, d);
            assert_eq!((q, r), (n.div_euclid(d), n.rem_euclid(d)), "{n}/{d}");
        }
    }

    #[test]
    fn pixel_centre_on_coordinate_counts_as_after() {
        // Centre of pixel 3 is at 3.5 px = 896.
        assert_eq!(first_centre_at_or_after(896), 3);
        assert_eq!(first_centre_at_or_after(897), 4);
        assert_eq!(first_centre_at_or_after(895), 3);
        assert_eq!(first_centre_at_or_after(-1000), -4);
    }
}
