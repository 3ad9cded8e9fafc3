//! A face-id + depth buffer carrying each pixel's interpolated attributes,
//! for per-pixel exact shading.

use super::{SpanSink, row_range};
use crate::span::Span;

/// What a [`FaceDepthBuffer`] holds for one covered pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceSample<const N: usize> {
    /// The `face_id` of the nearest polygon.
    pub face_id: u32,
    /// Its NDC depth `z/w` at the pixel centre.
    pub depth: f64,
    /// Its `1/w` at the pixel centre.
    pub inv_w: f64,
    /// Its perspective-correct attributes at the pixel centre (for example a
    /// world position, so the caller can shade the exact surface point).
    pub attributes: [f64; N],
}

/// Per pixel: the nearest face id, its depth, and its attributes.
///
/// Writes pass a less-than depth test of their own, so several
/// [`rasterize`](crate::Rasterizer::rasterize) calls into one buffer also
/// resolve visibility (ties keep the earlier write).
#[derive(Clone, Debug, PartialEq)]
pub struct FaceDepthBuffer<const N: usize> {
    width: u32,
    height: u32,
    samples: Vec<Option<FaceSample<N>>>,
}

impl<const N: usize> FaceDepthBuffer<N> {
    /// An empty `width`×`height` buffer.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            samples: vec![None; width as usize * height as usize],
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The sample at pixel `(x, y)` (row 0 at the top); `None` when nothing
    /// covers it or it is outside the buffer.
    pub fn get(&self, x: u32, y: u32) -> Option<&FaceSample<N>> {
        if x < self.width && y < self.height {
            self.samples[y as usize * self.width as usize + x as usize].as_ref()
        } else {
            None
        }
    }

    /// All samples, row by row from the top.
    pub fn samples(&self) -> &[Option<FaceSample<N>>] {
        &self.samples
    }

    /// Empties every pixel.
    pub fn clear(&mut self) {
        self.samples.fill(None);
    }
}

impl<const N: usize> SpanSink<N> for FaceDepthBuffer<N> {
    fn span(&mut self, span: &Span<N>) {
        let range = row_range(self.width, self.height, span.y, span.x_start, span.x_end);
        let first = span.x_start;
        for (k, px) in self.samples[range].iter_mut().enumerate() {
            let x = first + k as u32;
            let depth = span.depth(x);
            if px.is_none_or(|s| depth < s.depth) {
                *px = Some(FaceSample {
                    face_id: span.face_id,
                    depth,
                    inv_w: span.inv_w(x),
                    attributes: span.attributes(x),
                });
            }
        }
    }
}
