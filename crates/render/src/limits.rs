//! Resource limits, checked before any work starts: image sizes, the
//! memory a frame or a probe set will need against a budget, and the size
//! of files read. Every limit says what it guards against; the memory budget
//! can be raised (`--memory-budget` on the command line).
//!
//! The estimates are upper bounds of what the buffers that grow with the
//! request hold, per unit (a sample of a frame, a probe), rounded up; they
//! do not count the scene, which its loader bounds.

use std::io::Read;
use std::path::Path;

use crate::error::RenderError;

/// Largest image side in pixels (the scene file's limit, one rule for the
/// scene file and the command line).
pub const MAX_IMAGE_SIDE: u32 = scanlux_scene::MAX_IMAGE_SIDE;

/// Memory a run may plan to use unless the user raises it: 4 GiB, a sixth
/// of this project's 24 GiB machines, so two renders and a build fit.
pub const DEFAULT_MEMORY_BUDGET_BYTES: u64 = 4 << 30;

/// Bytes a frame holds per (super)sample of the band being rendered:
/// luminance (3 × f64), illuminance (f64), face id (`Option<u32>`, 8
/// bytes), the rasteriser's depth and id per sample (f64 + u32, rounded to
/// 16), exact-mode points and normals of a row (2 × 24), and the
/// interpolated values of the hit (4 × f64, counted in the 8-byte
/// rounding of the rest): 40 + 16 + 48 = 104, rounded up to 128.
pub(crate) const FRAME_BYTES_PER_SAMPLE: u64 = 128;

/// Bytes the finished frame holds per output pixel: luminance,
/// illuminance and face id (40), the 8-bit image (4) and a linear HDR copy
/// (3 × f32), 56 rounded up to 64.
pub(crate) const OUTPUT_BYTES_PER_PIXEL: u64 = 64;

/// Most samples a frame renders at once: the window is rendered in bands
/// of whole output rows of at most this many samples (but at least one
/// row), each band rasterised, shaded and box-filtered before the next.
///
/// Reason: supersampling holds its samples only while a band is shaded, so
/// `--samples 16` costs the output frame plus one band (2²¹ samples × 128
/// bytes = 256 MiB) instead of 256 samples per pixel. Ordinary frames
/// (up to 2²¹ pixels without supersampling, e.g. 1920 × 1080) are one band.
/// Every band rasterises the whole image and keeps its own rows, as tiles
/// do, so the pixels are the same bits whatever the banding.
pub const BAND_SAMPLES: u64 = 1 << 21;

/// Output rows per band of a frame whose rasterised sample rows are
/// `sample_width` samples wide (the whole supersampled image's width) with
/// `samples × samples` samples per pixel: as many as fit in
/// [`BAND_SAMPLES`], at least one.
pub fn band_rows(sample_width: u32, samples: u32) -> u32 {
    let per_row = u64::from(sample_width) * u64::from(samples.max(1));
    (BAND_SAMPLES / per_row.max(1)).clamp(1, u64::from(u32::MAX)) as u32
}

/// Bytes per probe: position, normal and the normal as given (3 × 24), its
/// `Vec` of per-light values (24 + 8 per light, counted separately) and the
/// CSV line written for it (≤ 200 characters at shortest round-trip).
pub(crate) const PROBE_BYTES: u64 = 72 + 24 + 200;

/// Largest probe CSV read: 1 GiB (about ten million probes at 100 bytes a
/// line). A file that never ends (`/dev/zero`) stops here instead of
/// filling memory.
pub(crate) const MAX_PROBE_FILE_BYTES: u64 = 1 << 30;

/// Longest line of a probe CSV: 64 KiB (a probe line is six numbers, at
/// most about 150 characters). A file without line breaks (`/dev/zero`)
/// stops here instead of growing one CSV record to the file cap (it held
/// 1 GiB of memory before failing).
pub(crate) const MAX_PROBE_LINE_BYTES: u64 = 64 << 10;

/// `bytes` as GiB with two decimals, for messages.
fn gib(bytes: u64) -> String {
    format!("{:.2} GiB", bytes as f64 / f64::from(1u32 << 30))
}

/// Checks an image size given on the command line or in a tile header:
/// both sides in `1..=`[`MAX_IMAGE_SIDE`]. `what` names where it came from
/// (`--width`, `the tile header`).
pub fn check_image_side(what: &'static str, side: u32) -> Result<(), RenderError> {
    if side == 0 || side > MAX_IMAGE_SIDE {
        return Err(RenderError::Option {
            option: what,
            message: format!("{side}: image sides must be between 1 and {MAX_IMAGE_SIDE} pixels"),
        });
    }
    Ok(())
}

/// Memory (bytes) a `width × height` frame with `samples × samples`
/// supersampling plans to hold: the output pixels and one band of samples
/// ([`BAND_SAMPLES`]; the band's sample rows span the whole image width,
/// taken here as `width`).
pub fn frame_bytes(width: u32, height: u32, samples: u32) -> u64 {
    let s = u64::from(samples.max(1));
    let pixels = u64::from(width) * u64::from(height);
    let band = u64::from(band_rows(width.saturating_mul(samples.max(1)), samples).min(height));
    pixels * OUTPUT_BYTES_PER_PIXEL + band * u64::from(width) * s * s * FRAME_BYTES_PER_SAMPLE
}

/// Memory (bytes) `probes` probes of `lights` lights plan to hold.
pub fn probe_bytes(probes: u64, lights: usize) -> u64 {
    probes.saturating_mul(PROBE_BYTES + 24 + 8 * lights as u64)
}

/// Refuses a request whose estimate `needed` exceeds `budget` bytes, naming
/// `what` was asked for.
pub fn check_budget(what: &str, needed: u64, budget: u64) -> Result<(), RenderError> {
    if needed > budget {
        return Err(RenderError::Budget {
            what: what.to_owned(),
            needed: gib(needed),
            budget: gib(budget),
        });
    }
    Ok(())
}

/// A reader that fails with a clear error once more than `cap` bytes were
/// read from it.
pub(crate) struct Capped<R> {
    inner: R,
    left: u64,
    cap: u64,
}

impl<R: Read> Capped<R> {
    /// `inner`, allowed `cap` bytes.
    pub fn new(inner: R, cap: u64) -> Self {
        Capped {
            inner,
            left: cap,
            cap,
        }
    }
}

impl<R: Read> Read for Capped<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.left == 0 {
            // One byte more than allowed means the file is too long.
            let mut probe = [0u8; 1];
            return match self.inner.read(&mut probe)? {
                0 => Ok(0),
                _ => Err(std::io::Error::other(format!(
                    "the file is larger than {} bytes, the most scanlux reads",
                    self.cap
                ))),
            };
        }
        let n = buf
            .len()
            .min(usize::try_from(self.left).unwrap_or(usize::MAX));
        let got = self.inner.read(&mut buf[..n])?;
        self.left -= got as u64;
        Ok(got)
    }
}

/// A reader that fails with a clear error once a line (bytes between line
/// feeds) is longer than `cap` bytes.
pub(crate) struct LineCapped<R> {
    inner: R,
    line: u64,
    cap: u64,
}

impl<R: Read> LineCapped<R> {
    /// `inner`, allowed lines of `cap` bytes.
    pub fn new(inner: R, cap: u64) -> Self {
        LineCapped {
            inner,
            line: 0,
            cap,
        }
    }
}

impl<R: Read> Read for LineCapped<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let got = self.inner.read(buf)?;
        for &b in &buf[..got] {
            if b == b'\n' {
                self.line = 0;
            } else {
                self.line += 1;
                if self.line > self.cap {
                    return Err(std::io::Error::other(format!(
                        "a line is longer than {} bytes, the most scanlux reads in one line",
                        self.cap
                    )));
                }
            }
        }
        Ok(got)
    }
}

/// Reads a whole file of at most `cap` bytes (tile files, scene files for
/// hashing); a longer one is an error naming the file and the cap.
pub fn read_capped(path: &Path, cap: u64) -> Result<Vec<u8>, RenderError> {
    let file = std::fs::File::open(path).map_err(|e| RenderError::io(path, e))?;
    let mut out = Vec::new();
    Capped::new(file, cap)
        .read_to_end(&mut out)
        .map_err(|e| RenderError::io(path, e))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capped_reads_stop_with_an_error_past_the_cap() {
        let mut out = Vec::new();
        let r = Capped::new(std::io::repeat(0), 1000).read_to_end(&mut out);
        assert!(
            r.unwrap_err()
                .to_string()
                .contains("larger than 1000 bytes")
        );
        assert_eq!(out.len(), 1000);
        let mut out = Vec::new();
        Capped::new(&[1u8, 2, 3][..], 3)
            .read_to_end(&mut out)
            .unwrap();
        assert_eq!(out, [1, 2, 3]);
    }

    #[test]
    fn line_capped_reads_stop_at_a_long_line_and_pass_short_ones() {
        let mut out = Vec::new();
        let r = LineCapped::new(std::io::repeat(0), 100).read_to_end(&mut out);
        assert!(r.unwrap_err().to_string().contains("longer than 100 bytes"));
        // Lines of exactly the cap pass, however many there are.
        let text = format!("{}\n", "x".repeat(100)).repeat(50);
        let mut out = Vec::new();
        LineCapped::new(text.as_bytes(), 100)
            .read_to_end(&mut out)
            .unwrap();
        assert_eq!(out, text.as_bytes());
        let mut out = Vec::new();
        assert!(
            LineCapped::new(format!("{}\n", "x".repeat(101)).as_bytes(), 100)
                .read_to_end(&mut out)
                .is_err()
        );
    }

    #[test]
    fn budgets_refuse_what_does_not_fit_and_say_how_much() {
        assert!(check_budget("x", 10, 10).is_ok());
        let e = check_budget("a 20000x20000 image", 51_200_000_000, 4 << 30).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("47.68 GiB") && m.contains("4.00 GiB"), "{m}");
        // 4 × 4: a sample row is 2560 wide, an output row 10 240 samples,
        // so a band is ⌊2²¹ / 10 240⌋ = 204 rows.
        assert_eq!(band_rows(2560, 4), 204);
        assert_eq!(
            frame_bytes(640, 480, 4),
            640 * 480 * OUTPUT_BYTES_PER_PIXEL + 204 * 640 * 16 * FRAME_BYTES_PER_SAMPLE
        );
        // 16 × 16 at 640 × 480 holds one band of 12 rows: about 272 MB, not
        // the 10 GB of all its samples at once.
        assert_eq!(band_rows(640 * 16, 16), 12);
        assert_eq!(
            frame_bytes(640, 480, 16),
            640 * 480 * OUTPUT_BYTES_PER_PIXEL + 12 * 640 * 256 * FRAME_BYTES_PER_SAMPLE
        );
        // Without supersampling a 1920 × 1080 frame is one band.
        assert!(band_rows(1920, 1) >= 1080);
        assert_eq!(band_rows(u32::MAX, 16), 1);
        assert!(check_image_side("--width", 65_537).is_err());
        assert!(check_image_side("--width", 0).is_err());
        assert!(check_image_side("--width", 65_536).is_ok());
    }
}
