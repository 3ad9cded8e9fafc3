//! The edge table: every edge of a frame, bucketed by its first scanline.
//!
//! One vector per row, kept (with its capacity) between frames; an edge is
//! pushed straight into the bucket of its first row, so building the table
//! is a single pass and edges of one row stay in submission order
//! (deterministic output, and grouped by polygon).

use crate::edge::Edge;

/// Edges grouped by first row.
#[derive(Debug, Default)]
pub(crate) struct EdgeTable {
    buckets: Vec<Vec<Edge>>,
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
        self.first = rows;
    }

    /// Adds an edge (its `row_start` is below the height given to
    /// [`EdgeTable::reset`]).
    pub(crate) fn push(&mut self, edge: Edge) {
        let row = edge.row_start as usize;
        self.first = self.first.min(row);
        self.buckets[row].push(edge);
    }

    /// The edges starting on row `row`.
    pub(crate) fn starting_on(&self, row: u32) -> &[Edge] {
        &self.buckets[row as usize]
    }

    /// The first row at or after `row` where some edge starts, if any.
    pub(crate) fn next_start_at_or_after(&self, row: u32) -> Option<u32> {
        let from = (row as usize).max(self.first);
        self.buckets
            .get(from..)?
            .iter()
            .position(|b| !b.is_empty())
            // Rows are below the height, a u32.
            .map(|k| (from + k) as u32)
    }
}
