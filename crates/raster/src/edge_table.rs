//! The edge table: every edge of a frame, bucketed by its first scanline.
//!
//! One vector per row, kept (with its capacity) between frames; an edge is
//! pushed straight into the bucket of its first row, so building the table
//! is a single pass and edges of one row stay in submission order
//! (deterministic output, and grouped by polygon).
//!
//! Polygons spanning few rows (most of them when triangles are a few pixels
//! in size) skip the active edge list: their spans are computed at set-up
//! (module `direct`) and bucketed here by row directly.

use crate::edge::Edge;

/// A span of a polygon converted at set-up, with its depth along the row.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SetUpSpan {
    /// Index of the polygon (submission order).
    pub(crate) poly: u32,
    /// Covered columns `start..end`, clamped to the image, non-empty.
    pub(crate) start: i32,
    pub(crate) end: i32,
    /// Depth change per pixel along the row.
    pub(crate) depth_per_pixel: f64,
    /// Depth on this row at `p_x = 0`: the depth test needs no look-up.
    pub(crate) depth_at_origin: f64,
}

/// Edges grouped by first row.
#[derive(Debug, Default)]
pub(crate) struct EdgeTable {
    buckets: Vec<Vec<Edge>>,
    /// Per row: the spans of polygons converted at set-up.
    spans: Vec<Vec<SetUpSpan>>,
    /// Lowest row whose bucket may be non-empty.
    first: usize,
}

impl EdgeTable {
    /// Empties the table and sizes it for rows `0..height`.
    pub(crate) fn reset(&mut self, height: u32) {
        let rows = height as usize;
        self.buckets.resize_with(rows, Vec::new);
        self.buckets.truncate(rows);
        for b in &mut self.buckets {
            b.clear();
        }
        self.spans.resize_with(rows, Vec::new);
        self.spans.truncate(rows);
        for b in &mut self.spans {
            b.clear();
        }
        self.first = rows;
    }

    /// Adds an edge (its `row_start` is below the height given to
    /// [`EdgeTable::reset`]).
    pub(crate) fn push(&mut self, edge: Edge) {
        let row = edge.row_start as usize;
        self.first = self.first.min(row);
        self.buckets[row].push(edge);
    }

    /// Adds `span` on row `row` (below the height given to
    /// [`EdgeTable::reset`]).
    #[inline]
    pub(crate) fn push_span(&mut self, row: u32, span: SetUpSpan) {
        let row = row as usize;
        self.first = self.first.min(row);
        self.spans[row].push(span);
    }

    /// Sorts each bucket by the active list's key (polygon first row,
    /// polygon, column), so the active list can take it as is.
    pub(crate) fn sort_buckets(&mut self) {
        let first = self.first;
        for b in &mut self.buckets[first..] {
            b.sort_unstable_by_key(|e| (e.poly_first_row, e.poly, e.col));
        }
    }

    /// The set-up spans of row `row`.
    pub(crate) fn spans_on(&self, row: u32) -> &[SetUpSpan] {
        &self.spans[row as usize]
    }

    /// The edges starting on row `row`.
    pub(crate) fn starting_on(&self, row: u32) -> &[Edge] {
        &self.buckets[row as usize]
    }

    /// The first row at or after `row` where some edge starts or some
    /// set-up span lies, if any.
    pub(crate) fn next_start_at_or_after(&self, row: u32) -> Option<u32> {
        let from = (row as usize).max(self.first);
        self.buckets
            .get(from..)?
            .iter()
            .zip(&self.spans[from..])
            .position(|(b, s)| !b.is_empty() || !s.is_empty())
            // Rows are below the height, a u32.
            .map(|k| (from + k) as u32)
    }
}
