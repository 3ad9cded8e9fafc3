//! A sink counting how often each pixel is written (for tests and stats).

use super::{SpanSink, row_range};
use crate::span::Span;

/// Counts spans, pixels, and hits per pixel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CountSink {
    width: u32,
    height: u32,
    hits: Vec<u32>,
    spans: u64,
    pixels: u64,
}

impl CountSink {
    /// A `width`×`height` counter, all zero.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            hits: vec![0; width as usize * height as usize],
            spans: 0,
            pixels: 0,
        }
    }

    /// How many times pixel `(x, y)` was written; 0 outside.
    pub fn hits(&self, x: u32, y: u32) -> u32 {
        if x < self.width && y < self.height {
            self.hits[y as usize * self.width as usize + x as usize]
        } else {
            0
        }
    }

    /// Hit counts row by row from the top.
    pub fn hit_counts(&self) -> &[u32] {
        &self.hits
    }

    /// Largest hit count of any pixel.
    pub fn max_hits(&self) -> u32 {
        self.hits.iter().copied().max().unwrap_or(0)
    }

    /// Number of pixels hit at least once.
    pub fn covered(&self) -> u64 {
        self.hits.iter().filter(|&&h| h > 0).count() as u64
    }

    /// The first pixel `(x, y)` (row-major) hit more than `n` times.
    pub fn first_over(&self, n: u32) -> Option<(u32, u32)> {
        let w = self.width.max(1) as usize;
        self.hits
            .iter()
            .position(|&h| h > n)
            .map(|i| ((i % w) as u32, (i / w) as u32))
    }

    /// Spans received.
    pub fn spans(&self) -> u64 {
        self.spans
    }

    /// Pixels received (sum of span lengths, including any outside the
    /// counter's own size).
    pub fn pixels(&self) -> u64 {
        self.pixels
    }
}

impl<const N: usize> SpanSink<N> for CountSink {
    fn span(&mut self, span: &Span<N>) {
        self.spans += 1;
        self.pixels += u64::from(span.len());
        let range = row_range(self.width, self.height, span.y, span.x_start, span.x_end);
        for h in &mut self.hits[range] {
            *h += 1;
        }
    }
}
