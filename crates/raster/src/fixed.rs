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
    pub(crate) fn from_px(px: f64) -> Option<Sub8> {
        let v = (px * ONE as f64).round();
        if v.is_finite() && v.abs() <= MAX_ABS as f64 {
            // In range by the test above, so the cast is exact.
            Some(Sub8(v as i32))
        } else {
            None
        }
    }

    /// The raw value in 1/256 px, widened for exact products.
    pub(crate) fn raw(self) -> i64 {
        i64::from(self.0)
    }
}

/// `⌈n / d⌉` for `d > 0`, exact for all `i64` inputs.
pub(crate) fn ceil_div(n: i64, d: i64) -> i64 {
    debug_assert!(d > 0, "invariant: positive denominator");
    let q = n.div_euclid(d);
    if n.rem_euclid(d) == 0 { q } else { q + 1 }
}

/// The first pixel (row or column) index whose centre is at or after the
/// fixed-point coordinate `v`: `⌈(v − ½) / 1⌉` in pixel units.
pub(crate) fn first_centre_at_or_after(v: i64) -> i64 {
    ceil_div(v - HALF, ONE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapping_rounds_to_nearest_256th() {
        assert_eq!(Sub8::from_px(1.0).map(Sub8::raw), Some(256));
        assert_eq!(Sub8::from_px(0.5 / 256.0).map(Sub8::raw), Some(1));
        assert_eq!(Sub8::from_px(-0.4 / 256.0).map(Sub8::raw), Some(0));
        assert_eq!(Sub8::from_px(f64::NAN), None);
        assert_eq!(Sub8::from_px(f64::INFINITY), None);
        assert_eq!(Sub8::from_px(2.0e6), None);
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
    fn pixel_centre_on_coordinate_counts_as_after() {
        // Centre of pixel 3 is at 3.5 px = 896.
        assert_eq!(first_centre_at_or_after(896), 3);
        assert_eq!(first_centre_at_or_after(897), 4);
        assert_eq!(first_centre_at_or_after(895), 3);
        assert_eq!(first_centre_at_or_after(-1000), -4);
    }
}
