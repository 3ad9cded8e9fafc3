//! The edge table: every edge of a frame, bucketed by its first scanline.
//!
//! Built once per `rasterize` call by a stable counting sort on the first
//! row, so edges of one row stay in submission order (deterministic output).

use crate::edge::Edge;

/// Edges grouped by first row.
#[derive(Debug, Default)]
pub(crate) struct EdgeTable {
    /// Edges in submission order, while polygons are being set up.
    pending: Vec<Edge>,
    /// Edges sorted by `row_start`.
    sorted: Vec<Edge>,
    /// `bucket_end[j]`: one past the last edge of `sorted` starting on row ≤ j.
    bucket_end: Vec<usize>,
}

impl EdgeTable {
    /// Empties the table.
    pub(crate) fn clear(&mut self) {
        self.pending.clear();
        self.sorted.clear();
        self.bucket_end.clear();
    }

    /// Number of pending edges (used to roll back a rejected polygon).
    pub(crate) fn len(&self) -> usize {
        self.pending.len()
    }

    /// Adds an edge.
    pub(crate) fn push(&mut self, edge: Edge) {
        self.pending.push(edge);
    }

    /// Removes edges added after the table had `len` edges.
    pub(crate) fn truncate(&mut self, len: usize) {
        self.pending.truncate(len);
    }

    /// Buckets the pending edges for rows `0..height`.
    pub(crate) fn build(&mut self, height: u32) {
        let rows = height as usize;
        self.bucket_end.clear();
        self.bucket_end.resize(rows, 0);
        for e in &self.pending {
            self.bucket_end[e.row_start as usize] += 1;
        }
        // Exclusive prefix sums give each bucket's start; `fill` advances them.
        let mut start = 0;
        for b in &mut self.bucket_end {
            let count = *b;
            *b = start;
            start += count;
        }
        self.sorted.clear();
        self.sorted.resize(self.pending.len(), Edge::PLACEHOLDER);
        for e in &self.pending {
            let slot = &mut self.bucket_end[e.row_start as usize];
            self.sorted[*slot] = *e;
            *slot += 1;
        }
        self.pending.clear();
    }

    /// The edges starting on row `row` (after [`EdgeTable::build`]).
    pub(crate) fn starting_on(&self, row: u32) -> &[Edge] {
        let j = row as usize;
        let end = self.bucket_end[j];
        let start = if j == 0 { 0 } else { self.bucket_end[j - 1] };
        &self.sorted[start..end]
    }

    /// The first row at or after `row` where some edge starts, if any.
    pub(crate) fn next_start_at_or_after(&self, row: u32) -> Option<u32> {
        let j = row as usize;
        if j >= self.bucket_end.len() {
            return None;
        }
        let before = if j == 0 { 0 } else { self.bucket_end[j - 1] };
        self.sorted.get(before).map(|e| e.row_start)
    }
}
