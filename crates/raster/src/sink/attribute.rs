//! A buffer of interpolated attributes per pixel (a colour buffer).

use super::{SpanSink, row_range};
use crate::span::Span;

/// Stores the perspective-correct attributes of the last span written to each
/// pixel (with depth-row hidden-surface removal: the nearest polygon).
#[derive(Clone, Debug, PartialEq)]
pub struct AttributeBuffer<const N: usize> {
    width: u32,
    height: u32,
    background: [f64; N],
    data: Vec<[f64; N]>,
}

impl<const N: usize> AttributeBuffer<N> {
    /// A `width`×`height` buffer filled with `background`.
    pub fn new(width: u32, height: u32, background: [f64; N]) -> Self {
        Self {
            width,
            height,
            background,
            data: vec![background; width as usize * height as usize],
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

    /// The value at pixel `(x, y)` (row 0 at the top); `None` outside.
    pub fn get(&self, x: u32, y: u32) -> Option<[f64; N]> {
        (x < self.width && y < self.height)
            .then(|| self.data[y as usize * self.width as usize + x as usize])
    }

    /// All pixels, row by row from the top.
    pub fn pixels(&self) -> &[[f64; N]] {
        &self.data
    }

    /// Resets every pixel to the background.
    pub fn clear(&mut self) {
        self.data.fill(self.background);
    }
}

impl<const N: usize> SpanSink<N> for AttributeBuffer<N> {
    fn span(&mut self, span: &Span<N>) {
        let range = row_range(self.width, self.height, span.y, span.x_start, span.x_end);
        let first = span.x_start;
        for (k, px) in self.data[range].iter_mut().enumerate() {
            *px = span.attributes(first + k as u32);
        }
    }
}
