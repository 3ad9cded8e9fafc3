//! Exposure and the sRGB transfer, applied once, at output.
//!
//! `auto` exposure maps the [`AUTO_PERCENTILE`] of the luminance Y of the
//! pixels that show a surface to white; brighter pixels clip. A fixed exposure
//! gives the luminance in cd/m² that maps to white directly, so that images of
//! different scenes (or modes) can be compared on one scale.

use std::sync::OnceLock;

use crate::frame::{Frame, luma, percentile};
use crate::settings::Exposure;

/// Fraction of covered pixels that `auto` exposure keeps below white: the
/// brightest 1 % (lamp hot spots) clip, the rest of the image keeps its
/// gradients. Chosen by looking at the shipped scenes.
pub const AUTO_PERCENTILE: f64 = 0.99;

/// The luminance (cd/m²) that maps to white for this frame. Always finite and
/// positive: a black frame gets white = 1 cd/m² (and stays black).
pub fn white_level(frame: &Frame, exposure: Exposure) -> f64 {
    match exposure {
        Exposure::Luminance(w) => w,
        Exposure::Auto => {
            let ys: Vec<f64> = frame
                .luminance
                .iter()
                .zip(&frame.face)
                .filter(|(_, f)| f.is_some())
                .map(|(l, _)| luma(*l))
                .collect();
            match percentile(ys, AUTO_PERCENTILE) {
                Some(w) if w > 0.0 && w.is_finite() => w,
                _ => 1.0,
            }
        }
    }
}

/// The sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
pub fn srgb_encode(linear: f64) -> f64 {
    let x = linear.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// Inverse of [`srgb_encode`].
pub fn srgb_decode(encoded: f64) -> f64 {
    let x = encoded.clamp(0.0, 1.0);
    if x <= 0.040_45 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

/// Quantises an encoded value in [0, 1] to 8 bits (round to nearest).
pub(crate) fn quantize(encoded: f64) -> u8 {
    (encoded.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The 8-bit sRGB code of a linear value: `quantize(srgb_encode(x))`.
fn srgb8(x: f64) -> u8 {
    quantize(srgb_encode(x))
}

/// Buckets of [0, 1) in the coarse index of [`Srgb8Steps`]: fine enough that
/// one holds at most a few steps (the steepest part of the curve, 12.92 ×
/// 255 codes per unit, puts 0.8 codes in a bucket of 1/4096).
const SRGB8_BUCKETS: usize = 4096;

/// The 8-bit sRGB transfer as a table: for each code k in 1..=255, the
/// smallest linear value x in [0, 1] with `srgb8(x) ≥ k` (its *step*), and
/// for each bucket [j, j + 1)/4096 of [0, 1) the code at its start. The code
/// of any x is the number of steps at most x: from its bucket's first code,
/// a step or two are compared (instead of a `powf` per channel and pixel, 7 %
/// of the Fig 7.6 Gouraud frame's instructions). The steps are
/// found by bisection on the bit patterns of non-negative f64, which are
/// ordered as the values are, so each is exact for the `srgb8` this build
/// computes; the table agrees with `srgb8` wherever it does not decrease,
/// which the tests check around every step
/// (`lut_codes_equal_the_transfer_function`).
struct Srgb8Steps {
    steps: [f64; 255],
    bucket_start: [u8; SRGB8_BUCKETS],
}

impl Srgb8Steps {
    fn get() -> &'static Srgb8Steps {
        static TABLE: OnceLock<Srgb8Steps> = OnceLock::new();
        TABLE.get_or_init(|| {
            let steps = std::array::from_fn(|i| {
                let k = i as u8 + 1;
                // srgb8(0) = 0 < k and srgb8(1) = 255 ≥ k.
                let (mut lo, mut hi) = (0.0f64.to_bits(), 1.0f64.to_bits());
                while hi - lo > 1 {
                    let mid = lo + (hi - lo) / 2;
                    if srgb8(f64::from_bits(mid)) >= k {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                f64::from_bits(hi)
            });
            // Each bucket start j/4096 is exact; at most 255 steps are at
            // most it, so the count fits.
            let bucket_start = std::array::from_fn(|j| {
                let x = j as f64 / SRGB8_BUCKETS as f64;
                steps.partition_point(|&t| t <= x) as u8
            });
            Srgb8Steps {
                steps,
                bucket_start,
            }
        })
    }

    /// `srgb8(x)`: 0 for NaN and x below the first step, 255 from the last
    /// one on.
    fn code(&self, x: f64) -> u8 {
        if x.is_nan() || x < 0.0 {
            return 0;
        }
        if x >= 1.0 {
            return 255;
        }
        // x·4096 is exact (a power of two), so x is at least its bucket's
        // start and its code at least the bucket's first.
        let mut c = self.bucket_start[(x * SRGB8_BUCKETS as f64) as usize];
        while c < 255 && self.steps[c as usize] <= x {
            c += 1;
        }
        c
    }
}

/// Linear RGB luminance → 8-bit sRGB, `white` (cd/m²) mapping to 255.
/// Returns `width × height × 3` bytes, row 0 at the top.
pub fn to_srgb8(luminance: &[[f64; 3]], white: f64) -> Vec<u8> {
    let inv = 1.0 / white;
    let table = Srgb8Steps::get();
    luminance
        .iter()
        .flat_map(|rgb| rgb.map(|v| table.code(v * inv)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_round_trips_and_matches_known_points() {
        // Known points of the sRGB curve: 0.5 linear ≈ 0.7354 encoded, 0.18 ≈ 0.4614.
        assert!((srgb_encode(0.5) - 0.735_356_9).abs() < 1e-6);
        assert!((srgb_encode(0.18) - 0.461_356_1).abs() < 1e-6);
        for k in 0..=100 {
            let x = f64::from(k) / 100.0;
            assert!((srgb_decode(srgb_encode(x)) - x).abs() < 1e-12);
        }
        assert_eq!(quantize(srgb_encode(1.0)), 255);
        assert_eq!(quantize(srgb_encode(2.0)), 255);
        assert_eq!(quantize(srgb_encode(-1.0)), 0);
    }

    #[test]
    fn lut_codes_equal_the_transfer_function() {
        let table = Srgb8Steps::get();
        // Around every step, 2 000 neighbouring f64 values (far more than any
        // rounding of `powf` could move a step), and where the steps are.
        for (i, &t) in table.steps.iter().enumerate() {
            assert_eq!(srgb8(t), i as u8 + 1, "step {i} at {t}");
            let bits = t.to_bits();
            for b in bits.saturating_sub(1000)..bits + 1000 {
                let x = f64::from_bits(b);
                assert_eq!(table.code(x), srgb8(x), "near step {i}: {x}");
            }
        }
        // Every bucket's start and the values just below it, a dense sweep
        // of [−0.1, 1.1], and the values outside [0, 1].
        for j in 0..=SRGB8_BUCKETS {
            let x = j as f64 / SRGB8_BUCKETS as f64;
            for x in [x, f64::from_bits(x.to_bits().saturating_sub(1))] {
                assert_eq!(table.code(x), srgb8(x), "bucket {j}: {x}");
            }
        }
        for k in 0..=1_200_000 {
            let x = -0.1 + f64::from(k) * 1e-6;
            assert_eq!(table.code(x), srgb8(x), "{x}");
        }
        let odd = [
            f64::NAN,
            f64::NEG_INFINITY,
            -0.0,
            0.0,
            f64::MIN_POSITIVE,
            1.0,
            7.0,
            f64::INFINITY,
        ];
        for x in odd {
            assert_eq!(table.code(x), srgb8(x), "{x}");
        }
    }

    #[test]
    fn auto_exposure_is_the_documented_percentile_of_covered_pixels() {
        // 201 covered pixels with Y = 0..200 (grey), plus one uncovered bright pixel.
        let mut f = Frame::new(202, 1);
        for i in 0..201 {
            f.luminance[i] = [i as f64; 3];
            f.face[i] = Some(0);
        }
        f.luminance[201] = [1e9; 3];
        let w = white_level(&f, Exposure::Auto);
        // Index round(200 * 0.99) = 198 of the sorted values 0..200.
        assert!((w - 198.0).abs() < 1e-9, "{w}");
        assert_eq!(white_level(&f, Exposure::Luminance(42.0)), 42.0);
        assert_eq!(white_level(&Frame::new(3, 3), Exposure::Auto), 1.0);
    }
}
