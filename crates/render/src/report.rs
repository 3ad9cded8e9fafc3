//! Gouraud against exact: the relative illuminance error of one frame
//! against a reference, on pixels away from silhouettes.
//!
//! A pixel counts when its 3×3 neighbourhood shows one face (the same face)
//! in both frames: at silhouettes the two modes legitimately differ by which
//! face a pixel shows, not by how well that face is shaded. The error of a
//! pixel is |E − E_ref| / max(E_ref, floor), with `floor` the absolute error
//! floor Gouraud refinement used ([`crate::pipeline::RenderStats`]'s
//! `error_floor_lux`), so dark regions are measured as refinement measured
//! them. This is the one measure behind `scanlux bench`, the frame bench and
//! the Gouraud-against-exact tests.

use serde::Serialize;

use crate::frame::Frame;

/// The measured error of a frame against a reference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorSummary {
    /// Largest relative illuminance error over the compared pixels.
    pub max_rel: f64,
    /// Root mean square of the relative errors over the compared pixels.
    pub rms_rel: f64,
    /// Pixels compared (away from silhouettes in both frames).
    pub pixels: usize,
    /// Where the largest error is, as (column, row) from the top left; `None`
    /// when no pixel is compared or every compared pixel is exact.
    pub worst_pixel: Option<(u32, u32)>,
}

/// Whether pixel `k`'s 3×3 neighbourhood lies inside the image and shows the
/// same face in both frames.
pub fn interior(a: &Frame, b: &Frame, k: usize) -> bool {
    let (w, h) = (i64::from(a.width), i64::from(a.height));
    let (i, j) = ((k as i64) % w, (k as i64) / w);
    let Some(f) = a.face[k] else { return false };
    for dj in -1..=1 {
        for di in -1..=1 {
            let (x, y) = (i + di, j + dj);
            if x < 0 || y < 0 || x >= w || y >= h {
                return false;
            }
            let q = (y * w + x) as usize;
            if a.face[q] != Some(f) || b.face[q] != Some(f) {
                return false;
            }
        }
    }
    true
}

/// The relative illuminance error of `frame` against `reference` (same
/// size), relative to max(E_ref, `floor_lux`), on [`interior`] pixels. Sums
/// run in pixel order (deterministic). With no pixel to compare both errors
/// are 0 and `pixels` is 0.
pub fn relative_error(reference: &Frame, frame: &Frame, floor_lux: f64) -> ErrorSummary {
    assert_eq!(
        (reference.width, reference.height),
        (frame.width, frame.height),
        "frames of different sizes"
    );
    let (mut worst, mut sq, mut n) = (0.0f64, 0.0f64, 0usize);
    let mut worst_k = None;
    for k in 0..reference.illuminance.len() {
        if !interior(reference, frame, k) {
            continue;
        }
        let e = reference.illuminance[k];
        let denom = e.max(floor_lux);
        if denom <= 0.0 {
            // Unlit in the reference with no floor: both must be 0 for the
            // pixel to be right; count it as exact or as a full miss.
            let r = if frame.illuminance[k] == 0.0 {
                0.0
            } else {
                1.0
            };
            if r > worst {
                (worst, worst_k) = (r, Some(k));
            }
            sq += r * r;
            n += 1;
            continue;
        }
        let r = (frame.illuminance[k] - e).abs() / denom;
        if r > worst {
            (worst, worst_k) = (r, Some(k));
        }
        sq += r * r;
        n += 1;
    }
    ErrorSummary {
        max_rel: worst,
        rms_rel: if n > 0 { (sq / n as f64).sqrt() } else { 0.0 },
        pixels: n,
        worst_pixel: worst_k.map(|k| {
            let w = reference.width as usize;
            ((k % w) as u32, (k / w) as u32)
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(w: u32, h: u32, lux: impl Fn(usize) -> f64) -> Frame {
        let mut f = Frame::new(w, h);
        for k in 0..(w * h) as usize {
            f.face[k] = Some(0);
            f.illuminance[k] = lux(k);
        }
        f
    }

    #[test]
    fn interior_pixels_exclude_the_border_and_face_changes() {
        let a = frame(5, 5, |_| 1.0);
        let mut b = a.clone();
        b.face[12] = Some(1); // centre pixel shows another face in b
        // 3×3 interior of a 5×5 image = 9 pixels, all touching the centre.
        assert_eq!((0..25).filter(|&k| interior(&a, &a, k)).count(), 9);
        assert_eq!((0..25).filter(|&k| interior(&a, &b, k)).count(), 0);
    }

    #[test]
    fn hand_computed_errors() {
        // 4×3: interior pixels are k = 5 and 6.
        let reference = frame(4, 3, |_| 100.0);
        let f = frame(4, 3, |k| match k {
            5 => 103.0,
            6 => 96.0,
            _ => 1000.0, // border: ignored
        });
        let s = relative_error(&reference, &f, 1.0);
        assert_eq!(s.pixels, 2);
        assert!((s.max_rel - 0.04).abs() < 1e-12);
        assert_eq!(s.worst_pixel, Some((2, 1)));
        let rms = ((0.03f64 * 0.03 + 0.04 * 0.04) / 2.0).sqrt();
        assert!((s.rms_rel - rms).abs() < 1e-12);
        // The floor applies where the reference is darker than it.
        let dark = frame(4, 3, |_| 1.0);
        let f2 = frame(4, 3, |_| 2.0);
        assert!((relative_error(&dark, &f2, 10.0).max_rel - 0.1).abs() < 1e-12);
    }
}
