//! Exposure and the sRGB transfer, applied once, at output.
//!
//! `auto` exposure maps the [`AUTO_PERCENTILE`] of the luminance Y of the
//! pixels that show a surface to white; brighter pixels clip. A fixed exposure
//! gives the luminance in cd/m² that maps to white directly, so that images of
//! different scenes (or modes) can be compared on one scale.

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

/// Linear RGB luminance → 8-bit sRGB, `white` (cd/m²) mapping to 255.
/// Returns `width × height × 3` bytes, row 0 at the top.
pub fn to_srgb8(luminance: &[[f64; 3]], white: f64) -> Vec<u8> {
    let inv = 1.0 / white;
    luminance
        .iter()
        .flat_map(|rgb| rgb.map(|v| quantize(srgb_encode(v * inv))))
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
