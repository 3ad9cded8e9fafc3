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

/// Bytes a frame holds per (super)sample while it is rendered: luminance
/// (3 × f64), illuminance (f64), face id (`Option<u32>`, 8 bytes), the
/// rasteriser's depth and id per pixel of a row band (f64 + u32, rounded to
/// 16), exact-mode points and normals of a row (2 × 24), and the 8-bit
/// output (4). 40 + 16 + 48 + 4 = 108, rounded up to 128.
pub const FRAME_BYTES_PER_SAMPLE: u64 = 128;

/// Bytes per probe: position, normal and the normal as given (3 × 24), its
/// `Vec` of per-light values (24 + 8 per light, counted separately) and the
/// CSV line written for it (≤ 200 characters at shortest round-trip).
pub const PROBE_BYTES: u64 = 72 + 24 + 200;

/// Largest probe CSV read: 1 GiB (about ten million probes at 100 bytes a
/// line). A file that never ends (`/dev/zero`) stops here instead of
/// filling memory.
pub const MAX_PROBE_FILE_BYTES: u64 = 1 << 30;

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
/// supersampling plans to hold.
pub fn frame_bytes(width: u32, height: u32, samples: u32) -> u64 {
    let s = u64::from(samples);
    u64::from(width) * u64::from(height) * s * s * FRAME_BYTES_PER_SAMPLE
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
pub struct Capped<R> {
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
    fn budgets_refuse_what_does_not_fit_and_say_how_much() {
        assert!(check_budget("x", 10, 10).is_ok());
        let e = check_budget("a 20000x20000 image", 51_200_000_000, 4 << 30).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("47.68 GiB") && m.contains("4.00 GiB"), "{m}");
        assert_eq!(
            frame_bytes(640, 480, 4),
            640 * 480 * 16 * FRAME_BYTES_PER_SAMPLE
        );
        assert!(check_image_side("--width", 65_537).is_err());
        assert!(check_image_side("--width", 0).is_err());
        assert!(check_image_side("--width", 65_536).is_ok());
    }
}
