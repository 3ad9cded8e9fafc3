//! The active edge list: edges crossing the current scanline, ordered by
//! (polygon first row, polygon, column).

use crate::edge::Edge;

/// Active edges, kept sorted by [`key`].
#[derive(Debug, Default)]
pub(crate) struct ActiveEdges {
    edges: Vec<Edge>,
    incoming: Vec<Edge>,
    merged: Vec<Edge>,
}

impl ActiveEdges {
    /// Empties the list.
    pub(crate) fn clear(&mut self) {
        self.edges.clear();
    }

    /// True when no edge is active.
    pub(crate) fn is_empty(&self) -> bool {
        self.edges.is_empty()
    }

    /// The active edges, sorted by [`key`] (so grouped by polygon).
    pub(crate) fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Adds the edges that start on this row and restores the order.
    ///
    /// Edges already active barely change order from one row to the next,
    /// and new edges arrive sorted, so both are sorted by insertion (linear
    /// for nearly sorted input) and then merged, which keeps a row with many
    /// polygons linear; with polygons ordered by first row, most new edges
    /// land at the end.
    pub(crate) fn enter(&mut self, new: &[Edge]) {
        insertion_sort(&mut self.edges);
        if new.is_empty() {
            return;
        }
        self.incoming.clear();
        self.incoming.extend_from_slice(new);
        // Buckets are sorted before the scan; this is a linear check then.
        insertion_sort(&mut self.incoming);
        self.merged.clear();
        self.merged.reserve(self.edges.len() + self.incoming.len());
        let (mut i, mut k) = (0, 0);
        while i < self.edges.len() && k < self.incoming.len() {
            if key(&self.incoming[k]) < key(&self.edges[i]) {
                self.merged.push(self.incoming[k]);
                k += 1;
            } else {
                self.merged.push(self.edges[i]);
                i += 1;
            }
        }
        self.merged.extend_from_slice(&self.edges[i..]);
        self.merged.extend_from_slice(&self.incoming[k..]);
        std::mem::swap(&mut self.edges, &mut self.merged);
    }

    /// Drops edges ending after row `row` and steps the rest to `row + 1`.
    pub(crate) fn advance(&mut self, row: u32) {
        self.edges.retain_mut(|e| {
            if e.row_end <= row + 1 {
                false
            } else {
                e.step();
                true
            }
        });
    }
}

/// Sort key: polygons by first row, then submission (the order of polygon
/// indices renumbered by first row), then edges by column.
fn key(e: &Edge) -> (u32, u32, i32) {
    (e.poly_first_row, e.poly, e.col)
}

fn insertion_sort(edges: &mut [Edge]) {
    for i in 1..edges.len() {
        let mut j = i;
        let k = key(&edges[i]);
        if key(&edges[j - 1]) <= k {
            continue;
        }
        let e = edges[i];
        while j > 0 && key(&edges[j - 1]) > k {
            edges[j] = edges[j - 1];
            j -= 1;
        }
        edges[j] = e;
    }
}
