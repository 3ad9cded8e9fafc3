//! The edge table: every edge of a frame, bucketed by its first scanline.
//!
//! One vector per row, kept (with its capacity) between frames; an edge is
//! pushed straight into the bucket of its first row, so building the table
//! is a single pass and edges of one row stay in submission order
//! (deterministic output, and grouped by polygon).
//!
//! Polygons spanning few rows (most of them when triangles are a few pixels
//! in size) skip the active edge list: their spans are computed at set-up
//! (module `direct`) and kept here in buckets of [`BAND_ROWS`] rows, in
//! submission order; when the scan reaches a band, a stable counting sort
//! orders its spans by row.

use crate::edge::Edge;

/// Rows per bucket of set-up spans. Each bucket is a write stream while
/// polygons are set up; with one bucket per row (480 at 640×480) the
/// streams' tails no longer fit in the L1 cache beside everything else
/// set-up touches. Measured on the bench scenes (median of 21 paired
/// frames against one bucket per row): 100k triangles at 640×480 take
/// 0.80–0.88× the time with bands of 16 rows (4: 0.88×, 8: 0.89×, 32 and
/// 64: as 16), 1M at 1920×1080 0.81×, 1M at 640×480 0.97–0.98×; the
/// scenes of 1k and 10k larger triangles change by less than 8 %.
pub(crate) const BAND_ROWS: usize = 16;

/// A span of a polygon converted at set-up, with its depth along the row.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct SetUpSpan {
    /// Index of the polygon (submission order).
    pub(crate) poly: u32,
    /// Its row.
    pub(crate) row: u32,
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
    /// Per band of [`BAND_ROWS`] rows: the spans of polygons converted at
    /// set-up, in submission order.
    bands: Vec<Vec<SetUpSpan>>,
    /// The spans of band `sorted_band` ordered by row (stable), and where
    /// each of its rows starts.
    sorted: Vec<SetUpSpan>,
    row_starts: Vec<usize>,
    sorted_band: Option<usize>,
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
        let bands = rows.div_ceil(BAND_ROWS);
        self.bands.resize_with(bands, Vec::new);
        self.bands.truncate(bands);
        for b in &mut self.bands {
            b.clear();
        }
        self.sorted_band = None;
        self.first = rows;
    }

    /// Adds an edge (its `row_start` is below the height given to
    /// [`EdgeTable::reset`]).
    pub(crate) fn push(&mut self, edge: Edge) {
        let row = edge.row_start as usize;
        self.first = self.first.min(row);
        self.buckets[row].push(edge);
    }

    /// Adds `span` (its row below the height given to
    /// [`EdgeTable::reset`]).
    #[inline]
    pub(crate) fn push_span(&mut self, span: SetUpSpan) {
        let row = span.row as usize;
        self.first = self.first.min(row);
        self.bands[row / BAND_ROWS].push(span);
    }

    /// Sorts each bucket by the active list's key (polygon first row,
    /// polygon, column), so the active list can take it as is.
    pub(crate) fn sort_buckets(&mut self) {
        let first = self.first;
        for b in &mut self.buckets[first..] {
            b.sort_unstable_by_key(|e| (e.poly_first_row, e.poly, e.col));
        }
    }

    /// The set-up spans of row `row`, in submission order.
    pub(crate) fn spans_on(&mut self, row: u32) -> &[SetUpSpan] {
        let (band, k) = (row as usize / BAND_ROWS, row as usize % BAND_ROWS);
        if self.sorted_band != Some(band) {
            self.sort_band(band);
        }
        &self.sorted[self.row_starts[k]..self.row_starts[k + 1]]
    }

    /// Orders the spans of band `band` by row into `sorted` (a counting
    /// sort: stable, so each row keeps submission order).
    fn sort_band(&mut self, band: usize) {
        let spans = &self.bands[band];
        let mut counts = [0usize; BAND_ROWS];
        for s in spans {
            counts[s.row as usize % BAND_ROWS] += 1;
        }
        self.row_starts.clear();
        self.row_starts.push(0);
        let mut start = 0;
        for count in counts {
            start += count;
            self.row_starts.push(start);
        }
        let mut next: [usize; BAND_ROWS] = std::array::from_fn(|k| self.row_starts[k]);
        self.sorted.clear();
        self.sorted.resize(spans.len(), SetUpSpan::default());
        for s in spans {
            let k = s.row as usize % BAND_ROWS;
            self.sorted[next[k]] = *s;
            next[k] += 1;
        }
        self.sorted_band = Some(band);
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
            .enumerate()
            .position(|(k, b)| !b.is_empty() || !self.bands[(from + k) / BAND_ROWS].is_empty())
            // Rows are below the height, a u32.
            .map(|k| (from + k) as u32)
    }
}
