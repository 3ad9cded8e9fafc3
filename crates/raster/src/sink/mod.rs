//! The [`SpanSink`] seam and the sinks shipped with the crate.
//!
//! The rasterizer hands every visible span to a sink and knows nothing about
//! what the sink does with it; shading, face-id buffers and test counters are
//! just different sinks.

mod attribute;
mod count;
mod face_depth;

pub use attribute::AttributeBuffer;
pub use count::CountSink;
pub use face_depth::{FaceDepthBuffer, FaceSample};

use crate::span::Span;

/// Receives scan-converted spans.
///
/// With [`HiddenSurface::DepthRow`](crate::HiddenSurface::DepthRow) the spans
/// of one [`rasterize`](crate::Rasterizer::rasterize) call never overlap:
/// each pixel is handed over at most once, already resolved to the nearest
/// polygon, rows top to bottom and spans within a row left to right.
pub trait SpanSink<const N: usize> {
    /// Pixels `span.x_start..span.x_end` of row `span.y`.
    fn span(&mut self, span: &Span<N>);
}

/// The part of `x_start..x_end` of row `y` inside a `width`×`height` buffer,
/// as an index range; empty when the span lies outside. Keeps sinks of a
/// different size from the rasterizer safe.
fn row_range(
    width: u32,
    height: u32,
    span_y: u32,
    x_start: u32,
    x_end: u32,
) -> std::ops::Range<usize> {
    if span_y >= height {
        return 0..0;
    }
    let row = span_y as usize * width as usize;
    let end = x_end.min(width);
    let start = x_start.min(end);
    row + start as usize..row + end as usize
}
