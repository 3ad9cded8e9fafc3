//! Polar luminous intensity curves (the excerpt's Fig 7.5, catalogue style).
//!
//! Layout: the source sits at the centre, θ = 0 (the illumination axis)
//! points down, θ = 90° is horizontal, θ = 180° up. The radius is the
//! intensity in cd, linear, from 0 at the centre to the outer ring
//! [`PolarLayout::scale_cd`] (a round number ≥ the largest drawn value).
//! A plane pair is one closed curve: C0 (or C90) on the right half, C180
//! (or C270) on the left, so a rotationally symmetric curve appears
//! mirrored on both sides.

use std::path::Path;

use plotters::prelude::*;
use scanlux_geom::DVec3;
use scanlux_photometry::Distribution;

use crate::bitmap::{Bitmap, write_file};
use crate::error::{PlotError, draw_error};
use crate::font::ensure_font;

mod draw;

use draw::draw_polar;

/// Angular step of the sampled curves in degrees: 721 samples per half
/// plane keep a table's linear pieces within a fraction of a pixel of the
/// drawn chords at the default size (chord sag ≈ R·(Δθ)²/8 ≈ 0.002 px).
pub const THETA_STEP_DEG: f64 = 0.25;

/// Relative difference (to the largest drawn value) below which the
/// C90–C270 pair is taken as equal to C0–C180 and not drawn separately:
/// far below a pixel at any image size this crate accepts.
pub const SAME_PLANE_TOLERANCE: f64 = 1e-9;

/// Smallest accepted image, in pixels (room for title, labels and legend).
pub const MIN_SIZE: (u32, u32) = (320, 240);

/// Largest chart side in pixels: 16384² RGB is 768 MiB, far past any
/// printed chart.
pub const MAX_SIDE: u32 = 16_384;

/// How a curve's C angles are named.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CConvention {
    /// The photometry crate's local frame: C measured from `+x` (C0) toward
    /// `+y` (C90 = `z × x`, `+z` the axis).
    #[default]
    Local,
    /// IES / EULUMDAT naming: C measured the other way round (counter-
    /// clockwise seen from above a downward-facing luminaire). A file read
    /// by `scanlux_scene` is stored mirrored (file C ↦ local 360° − C), so
    /// with this convention the plot's C90 is the file's C90 (local `−y`).
    Luminaire,
}

/// One distribution to draw, with its legend label.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Legend label (e.g. the light's name or the file name).
    pub label: String,
    /// The distribution, in cd.
    pub distribution: Distribution,
    /// How its C planes are named.
    pub convention: CConvention,
}

impl Curve {
    /// A curve in the photometry crate's own C convention.
    pub fn new(label: impl Into<String>, distribution: Distribution) -> Self {
        Self {
            label: label.into(),
            distribution,
            convention: CConvention::Local,
        }
    }

    /// A curve whose C planes are named as in its IES/LDT file
    /// ([`CConvention::Luminaire`]); use it for lights loaded from files.
    pub fn luminaire(label: impl Into<String>, distribution: Distribution) -> Self {
        Self {
            label: label.into(),
            distribution,
            convention: CConvention::Luminaire,
        }
    }

    /// Intensity in cd at polar angle `theta` (radians from the axis) in
    /// the C plane `c_deg` (degrees, this curve's convention).
    pub fn intensity_at(&self, c_deg: f64, theta: f64) -> f64 {
        let c = match self.convention {
            CConvention::Local => c_deg,
            CConvention::Luminaire => -c_deg,
        }
        .to_radians();
        let (s, z) = theta.sin_cos();
        self.distribution
            .intensity(DVec3::new(s * c.cos(), s * c.sin(), z))
    }
}

/// Size and title of a polar plot.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarOptions {
    /// Image width in pixels (≥ [`MIN_SIZE`].0).
    pub width: u32,
    /// Image height in pixels (≥ [`MIN_SIZE`].1).
    pub height: u32,
    /// Title drawn above the chart.
    pub title: String,
}

impl Default for PolarOptions {
    fn default() -> Self {
        Self {
            width: 800,
            height: 600,
            title: "Luminous intensity distribution (cd)".to_owned(),
        }
    }
}

/// Where the polar chart landed in the image (pixels, y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolarLayout {
    /// Pixel of the source (θ origin, 0 cd).
    pub centre_px: (f64, f64),
    /// Radius of the outer ring in pixels.
    pub radius_px: f64,
    /// Intensity of the outer ring in cd.
    pub scale_cd: f64,
    /// Spacing of the grid rings in cd.
    pub ring_step_cd: f64,
}

/// One drawn closed curve: a plane pair of one distribution.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Legend text.
    pub legend: String,
    /// C plane drawn on the right half (degrees, the curve's convention).
    pub right_c_deg: f64,
    /// C plane drawn on the left half.
    pub left_c_deg: f64,
    /// Index of the curve it belongs to (colour).
    pub curve: usize,
    /// Whether it is a curve's second (C90–C270) pair, drawn dashed.
    pub second_pair: bool,
    /// Intensities (cd) at θ = k·[`THETA_STEP_DEG`], k = 0..=720, right half.
    pub right: Vec<f64>,
    /// The same on the left half.
    pub left: Vec<f64>,
}

/// The closed curves a polar plot of `curves` draws: per curve the
/// C0–C180 pair, plus the C90–C270 pair when it differs (non-symmetric
/// tables). Legend text gets the plane names only when a curve has both.
pub fn traces(curves: &[Curve]) -> Result<Vec<Trace>, PlotError> {
    let n = (180.0 / THETA_STEP_DEG).round() as usize;
    let sample = |curve: &Curve, c_deg: f64| -> Result<Vec<f64>, PlotError> {
        (0..=n)
            .map(|k| {
                let theta_deg = k as f64 * THETA_STEP_DEG;
                let v = curve.intensity_at(c_deg, theta_deg.to_radians());
                if v.is_finite() && v >= 0.0 {
                    Ok(v)
                } else {
                    Err(PlotError::BadIntensity {
                        label: curve.label.clone(),
                        theta_deg,
                        c_deg,
                        value: v,
                    })
                }
            })
            .collect()
    };
    let mut out = Vec::new();
    for (i, curve) in curves.iter().enumerate() {
        let a = (sample(curve, 0.0)?, sample(curve, 180.0)?);
        let b = (sample(curve, 90.0)?, sample(curve, 270.0)?);
        let peak =
            a.0.iter()
                .chain(&a.1)
                .chain(&b.0)
                .chain(&b.1)
                .fold(0.0_f64, |m, &v| m.max(v));
        let differs =
            a.0.iter()
                .chain(&a.1)
                .zip(b.0.iter().chain(&b.1))
                .any(|(x, y)| (x - y).abs() > SAME_PLANE_TOLERANCE * peak);
        let (la, lb) = if differs {
            (
                format!("{} C0–C180", curve.label),
                format!("{} C90–C270", curve.label),
            )
        } else {
            (curve.label.clone(), String::new())
        };
        out.push(Trace {
            legend: la,
            right_c_deg: 0.0,
            left_c_deg: 180.0,
            curve: i,
            second_pair: false,
            right: a.0,
            left: a.1,
        });
        if differs {
            out.push(Trace {
                legend: lb,
                right_c_deg: 90.0,
                left_c_deg: 270.0,
                curve: i,
                second_pair: true,
                right: b.0,
                left: b.1,
            });
        }
    }
    Ok(out)
}

/// Ring spacing and outer ring (cd) for a largest value `max_cd` > 0:
/// the spacing is the smallest of {1, 2, 2.5, 5}·10ᵏ giving at most five
/// rings, the outer ring the first multiple of it ≥ `max_cd`.
pub fn ring_scale(max_cd: f64) -> (f64, f64) {
    let raw = max_cd / 5.0;
    let decade = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * decade)
        .find(|&s| s >= raw * (1.0 - 1e-12))
        .unwrap_or(10.0 * decade);
    let rings = (max_cd / step * (1.0 - 1e-12)).ceil().max(1.0);
    (step, rings * step)
}

/// Draws `curves` into an RGB image and says where the chart landed.
pub fn render_polar(
    curves: &[Curve],
    opts: &PolarOptions,
) -> Result<(Bitmap, PolarLayout), PlotError> {
    check_size(opts.width, opts.height)?;
    if curves.is_empty() {
        return Err(PlotError::NoCurves);
    }
    ensure_font()?;
    let traces = traces(curves)?;
    let max = traces
        .iter()
        .flat_map(|t| t.right.iter().chain(&t.left))
        .fold(0.0_f64, |m, &v| m.max(v));
    if max <= 0.0 {
        return Err(PlotError::ZeroIntensity);
    }
    let (step, scale) = ring_scale(max);
    let mut bitmap = Bitmap::white(opts.width, opts.height);
    let layout = {
        let root = BitMapBackend::with_buffer(&mut bitmap.rgb, (opts.width, opts.height))
            .into_drawing_area();
        let layout = draw_polar(&root, &traces, &opts.title, step, scale)?;
        root.present().map_err(draw_error)?;
        layout
    };
    Ok((bitmap, layout))
}

/// [`render_polar`] encoded as PNG bytes.
pub fn polar_png(curves: &[Curve], opts: &PolarOptions) -> Result<Vec<u8>, PlotError> {
    render_polar(curves, opts)?.0.to_png()
}

/// [`polar_png`] written to `path` (temporary file + rename: no partial
/// file on failure).
pub fn write_polar_png(
    path: &Path,
    curves: &[Curve],
    opts: &PolarOptions,
) -> Result<(), PlotError> {
    write_file(path, &polar_png(curves, opts)?)
}

pub(crate) fn check_size(width: u32, height: u32) -> Result<(), PlotError> {
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(PlotError::ImageTooLarge {
            width,
            height,
            max: MAX_SIDE,
        });
    }
    if width < MIN_SIZE.0 || height < MIN_SIZE.1 {
        return Err(PlotError::ImageSize {
            width,
            height,
            min_width: MIN_SIZE.0,
            min_height: MIN_SIZE.1,
        });
    }
    Ok(())
}

/// A ring value in cd without trailing zeros (2.5, 100, 12000).
fn format_cd(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_scale_is_round_and_covers_the_peak() {
        assert_eq!(ring_scale(1000.0), (200.0, 1000.0));
        assert_eq!(ring_scale(1001.0), (250.0, 1250.0));
        assert_eq!(ring_scale(7.3), (2.0, 8.0));
        assert_eq!(ring_scale(123.0), (25.0, 125.0));
    }

    #[test]
    fn format_cd_drops_trailing_zeros() {
        assert_eq!(format_cd(2.5), "2.5");
        assert_eq!(format_cd(100.0), "100");
        assert_eq!(format_cd(0.125), "0.125");
    }
}
