//! Photometry of RGB light: how much of a linear-RGB quantity the eye
//! counts.

/// Weights of linear-sRGB R, G, B in luminance (ITU-R BT.709 / sRGB
/// primaries, D65): lux of an RGB illuminance, cd/m² of an RGB luminance,
/// are the weighted sum of the channels.
pub const LUMINANCE_WEIGHTS: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// The photometric value (Y) of a linear-RGB triple: lux of RGB lux, cd/m²
/// of RGB cd/m².
#[inline]
pub fn luminance(rgb: [f64; 3]) -> f64 {
    LUMINANCE_WEIGHTS[0] * rgb[0] + LUMINANCE_WEIGHTS[1] * rgb[1] + LUMINANCE_WEIGHTS[2] * rgb[2]
}
