//! RGB pixel buffers, PNG encoding and the all-or-nothing file write.

use std::path::Path;

use image::ImageEncoder;
use image::codecs::png::PngEncoder;

use crate::error::PlotError;

/// An 8-bit RGB image, rows top to bottom, 3 bytes per pixel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Bitmap {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height × 3` bytes, row-major from the top-left pixel.
    pub rgb: Vec<u8>,
}

impl Bitmap {
    /// A white image.
    pub(crate) fn white(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            rgb: vec![255; width as usize * height as usize * 3],
        }
    }

    /// The pixel at column `x`, row `y` (0 = top), or `None` outside.
    pub fn pixel(&self, x: i64, y: i64) -> Option<[u8; 3]> {
        if x < 0 || y < 0 || x >= i64::from(self.width) || y >= i64::from(self.height) {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 3;
        Some([self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]])
    }

    /// The image as PNG bytes (deterministic: same pixels, same bytes).
    pub fn to_png(&self) -> Result<Vec<u8>, PlotError> {
        let mut out = Vec::new();
        PngEncoder::new(&mut out)
            .write_image(
                &self.rgb,
                self.width,
                self.height,
                image::ExtendedColorType::Rgb8,
            )
            .map_err(|e| PlotError::Encode {
                message: e.to_string(),
            })?;
        Ok(out)
    }
}

/// Writes `bytes` to `path` all or nothing ([`scanlux_scene::write_atomic`]:
/// a temporary file in the same folder and a rename; a replaced file keeps
/// its permissions, a new one gets 0644 on Unix).
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    scanlux_scene::write_atomic(path, bytes).map_err(|source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    })
}
