//! `scanlux diff`: image comparison for users' tests and scanlux's own.
//!
//! Metrics over all channel values of two equally sized images:
//! - RMSE and the largest absolute difference, in the images' own units
//!   (encoded sRGB in [0, 1] for PNG; linear cd/m² for EXR/PFM);
//! - PSNR = 20 log10(peak / RMSE) with peak 1 for PNG and the largest value
//!   of the first (reference) image for EXR/PFM; infinite for equal images;
//! - the number of pixels whose largest channel difference exceeds a threshold;
//! - mean FLIP (Andersson et al. 2020, NVIDIA's reference implementation via
//!   the `nv-flip` crate), on 8-bit sRGB. Linear images are first tone-mapped
//!   with one exposure for both: the reference's
//!   [`crate::tonemap::AUTO_PERCENTILE`] luminance maps to white.
//!
//! The heat map (`--diff out.png`) is FLIP's per-pixel error through the
//! magma colour map (black = equal, yellow = very different).

use std::path::Path;

use serde::Serialize;

use crate::error::RenderError;
use crate::frame::{Frame, luma};
use crate::output::ImageFormat;
use crate::settings::Exposure;
use crate::tonemap::{to_srgb8, white_level};

/// An image read for comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// True for linear float images (EXR, PFM), false for 8-bit sRGB.
    pub linear: bool,
    /// RGB values, 3 per pixel, row 0 at the top: encoded sRGB in [0, 1]
    /// for 8-bit images, linear values for float images.
    pub rgb: Vec<f64>,
}

/// Reads a PNG, EXR (channels R, G, B) or PFM file.
pub fn load_image(path: &Path) -> Result<LoadedImage, RenderError> {
    match ImageFormat::from_path(path)? {
        ImageFormat::Png => {
            let img = image::open(path).map_err(|e| RenderError::image(path, e))?;
            let rgb = img.to_rgb8();
            Ok(LoadedImage {
                width: rgb.width(),
                height: rgb.height(),
                linear: false,
                rgb: rgb.as_raw().iter().map(|&b| f64::from(b) / 255.0).collect(),
            })
        }
        ImageFormat::Exr => {
            use exr::prelude::*;
            let image = read_first_rgba_layer_from_file(
                path,
                |res, _| (res.width(), vec![0.0f64; res.width() * res.height() * 3]),
                |(w, buf): &mut (usize, Vec<f64>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                    let k = (pos.y() * *w + pos.x()) * 3;
                    buf[k] = f64::from(r);
                    buf[k + 1] = f64::from(g);
                    buf[k + 2] = f64::from(b);
                },
            )
            .map_err(|e| RenderError::image(path, e))?;
            let size = image.layer_data.size;
            Ok(LoadedImage {
                width: size.width() as u32,
                height: size.height() as u32,
                linear: true,
                rgb: image.layer_data.channel_data.pixels.1,
            })
        }
        ImageFormat::Pfm => {
            let bytes = std::fs::read(path).map_err(|e| RenderError::io(path, e))?;
            parse_pfm(&bytes).map_err(|m| RenderError::image(path, m))
        }
    }
}

fn parse_pfm(bytes: &[u8]) -> Result<LoadedImage, String> {
    // Header: three whitespace-separated tokens after the magic, then one
    // whitespace byte, then the floats.
    let mut pos = 0;
    let mut token = || -> Result<String, String> {
        while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        let start = pos;
        while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
            pos += 1;
        }
        if start == pos {
            return Err("truncated PFM header".into());
        }
        Ok(String::from_utf8_lossy(&bytes[start..pos]).into_owned())
    };
    let magic = token()?;
    let channels = match magic.as_str() {
        "PF" => 3,
        "Pf" => 1,
        _ => return Err(format!("not a PFM file (magic {magic:?})")),
    };
    let parse_u32 = |s: String| s.parse::<u32>().map_err(|_| format!("bad PFM size {s:?}"));
    let width = parse_u32(token()?)?;
    let height = parse_u32(token()?)?;
    let scale_tok = token()?;
    let scale: f64 = scale_tok
        .parse()
        .map_err(|_| format!("bad PFM scale {scale_tok:?}"))?;
    let data = &bytes[(pos + 1).min(bytes.len())..];
    let n = width as usize * height as usize * channels;
    if data.len() < n * 4 {
        return Err(format!(
            "PFM data truncated: {} bytes for {n} floats",
            data.len()
        ));
    }
    let mut rgb = vec![0.0; width as usize * height as usize * 3];
    for k in 0..n {
        let b = [
            data[4 * k],
            data[4 * k + 1],
            data[4 * k + 2],
            data[4 * k + 3],
        ];
        let v = if scale < 0.0 {
            f32::from_le_bytes(b)
        } else {
            f32::from_be_bytes(b)
        };
        let px = k / channels;
        let (row_from_bottom, col) = (px / width as usize, px % width as usize);
        let row = height as usize - 1 - row_from_bottom;
        let o = (row * width as usize + col) * 3;
        if channels == 3 {
            rgb[o + k % 3] = f64::from(v);
        } else {
            rgb[o..o + 3].fill(f64::from(v));
        }
    }
    Ok(LoadedImage {
        width,
        height,
        linear: true,
        rgb,
    })
}

/// What `diff` measured.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct DiffReport {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Root-mean-square difference over all channel values.
    pub rmse: f64,
    /// Peak signal-to-noise ratio in dB; `None` when the images are equal (∞).
    pub psnr_db: Option<f64>,
    /// Largest absolute channel difference.
    pub max_abs: f64,
    /// The per-pixel threshold used for `above_threshold`.
    pub threshold: f64,
    /// Pixels whose largest channel difference exceeds `threshold`.
    pub above_threshold: usize,
    /// Mean FLIP error in [0, 1] (0 = equal).
    pub flip_mean: f64,
}

/// Compares `a` (reference) with `b`. Returns the report and the FLIP heat
/// map as 8-bit RGB.
pub fn diff_images(
    a: &LoadedImage,
    b: &LoadedImage,
    threshold: f64,
) -> Result<(DiffReport, Vec<u8>), String> {
    if a.width != b.width || a.height != b.height {
        return Err("sizes differ".into());
    }
    let mut sum_sq = 0.0;
    let mut max_abs: f64 = 0.0;
    let mut above = 0;
    for (pa, pb) in a.rgb.chunks_exact(3).zip(b.rgb.chunks_exact(3)) {
        let mut px_max: f64 = 0.0;
        for c in 0..3 {
            let d = (pa[c] - pb[c]).abs();
            sum_sq += d * d;
            px_max = px_max.max(d);
        }
        max_abs = max_abs.max(px_max);
        if px_max > threshold {
            above += 1;
        }
    }
    let rmse = (sum_sq / a.rgb.len().max(1) as f64).sqrt();
    let peak = if a.linear {
        a.rgb.iter().copied().fold(0.0, f64::max)
    } else {
        1.0
    };
    let psnr_db = (rmse > 0.0).then(|| 20.0 * (peak / rmse).log10());
    let (la, lb) = if a.linear {
        let fa = as_frame(a);
        let white = white_level(&fa, Exposure::Auto);
        (
            to_srgb8(&fa.luminance, white),
            to_srgb8(&as_frame(b).luminance, white),
        )
    } else {
        let q = |img: &LoadedImage| -> Vec<u8> {
            img.rgb.iter().map(|v| (v * 255.0).round() as u8).collect()
        };
        (q(a), q(b))
    };
    let fa = nv_flip::FlipImageRgb8::with_data(a.width, a.height, &la);
    let fb = nv_flip::FlipImageRgb8::with_data(b.width, b.height, &lb);
    let err = nv_flip::flip(fa, fb, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let flip_mean = f64::from(nv_flip::FlipPool::from_image(&err).mean());
    let heat = err.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    Ok((
        DiffReport {
            width: a.width,
            height: a.height,
            rmse,
            psnr_db,
            max_abs,
            threshold,
            above_threshold: above,
            flip_mean,
        },
        heat,
    ))
}

fn as_frame(img: &LoadedImage) -> Frame {
    let mut f = Frame::new(img.width, img.height);
    for (k, px) in img.rgb.chunks_exact(3).enumerate() {
        f.luminance[k] = [px[0], px[1], px[2]];
        f.face[k] = (luma(f.luminance[k]) > 0.0).then_some(0);
    }
    f
}

/// Loads two images and compares them; sizes and kinds must match.
pub fn diff_files(
    a_path: &Path,
    b_path: &Path,
    threshold: f64,
) -> Result<(DiffReport, Vec<u8>), RenderError> {
    let a = load_image(a_path)?;
    let b = load_image(b_path)?;
    if a.width != b.width || a.height != b.height {
        return Err(RenderError::SizeMismatch {
            a_path: a_path.to_path_buf(),
            a_width: a.width,
            a_height: a.height,
            b_path: b_path.to_path_buf(),
            b_width: b.width,
            b_height: b.height,
        });
    }
    if a.linear != b.linear {
        return Err(RenderError::KindMismatch {
            a_path: a_path.to_path_buf(),
            b_path: b_path.to_path_buf(),
        });
    }
    diff_images(&a, &b, threshold).map_err(|m| RenderError::image(b_path, m))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(rgb: Vec<f64>, w: u32, h: u32, linear: bool) -> LoadedImage {
        LoadedImage {
            width: w,
            height: h,
            linear,
            rgb,
        }
    }

    #[test]
    fn metrics_match_hand_computed_values() {
        // Two 2×1 images: one channel differs by 0.2, another by 0.1.
        let a = img(vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0], 2, 1, false);
        let b = img(vec![0.2, 0.0, 0.0, 1.0, 0.9, 1.0], 2, 1, false);
        let (r, heat) = diff_images(&a, &b, 0.15).unwrap();
        let rmse = ((0.04 + 0.01) / 6.0f64).sqrt();
        assert!((r.rmse - rmse).abs() < 1e-12);
        assert!((r.psnr_db.unwrap() - 20.0 * (1.0 / rmse).log10()).abs() < 1e-9);
        assert!((r.max_abs - 0.2).abs() < 1e-12);
        assert_eq!(r.above_threshold, 1);
        assert!(r.flip_mean > 0.0);
        assert_eq!(heat.len(), 6);
    }

    #[test]
    fn equal_images_have_zero_error_and_infinite_psnr() {
        let a = img((0..48).map(|k| f64::from(k) / 47.0).collect(), 4, 4, false);
        let (r, _) = diff_images(&a, &a.clone(), 0.0).unwrap();
        assert_eq!(r.rmse, 0.0);
        assert_eq!(r.psnr_db, None);
        assert_eq!(r.above_threshold, 0);
        assert_eq!(r.flip_mean, 0.0);
    }

    #[test]
    fn pfm_parses_both_endiannesses_bottom_row_first() {
        // 1×2 RGB: bottom row (stored first) = 1,2,3; top row = 4,5,6.
        let mut le = b"PF\n1 2\n-1.0\n".to_vec();
        let mut be = b"PF\n1 2\n1.0\n".to_vec();
        for v in [1.0f32, 2.0, 3.0, 4.0, 5.0, 6.0] {
            le.extend(v.to_le_bytes());
            be.extend(v.to_be_bytes());
        }
        for bytes in [le, be] {
            let i = parse_pfm(&bytes).unwrap();
            assert_eq!(i.rgb, vec![4.0, 5.0, 6.0, 1.0, 2.0, 3.0]);
        }
        assert!(parse_pfm(b"PF\n1 2\n-1.0\n\0\0").is_err());
        assert!(parse_pfm(b"P6\n1 1\n255\n").is_err());
    }
}
