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

/// Edges grouped by first row.
#[derive(Debug, Default)]
pub(crate) struct EdgeTable {
    buckets: Vec<Vec<Edge>>,
    /// Per row: `(poly, start column, end column)` of polygons converted
    /// at set-up, columns clamped to the image.
    spans: Vec<Vec<(u32, i32, i32)>>,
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

    /// Adds the span `start..end` of polygon `poly` on row `row` (below the
    /// height given to [`EdgeTable::reset`]).
    pub(crate) fn push_span(&mut self, row: u32, poly: u32, start: i32, end: i32) {
        let row = row as usize;
        self.first = self.first.min(row);
        self.spans[row].push((poly, start, end));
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
    pub(crate) fn spans_on(&self, row: u32) -> &[(u32, i32, i32)] {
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
