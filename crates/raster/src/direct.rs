//! Scan conversion at set-up time, for polygons that span few rows.
//!
//! A polygon whose bounding box holds at most [`DIRECT_MAX_ROWS`] row
//! centres (most of them when triangles are up to some tens of pixels in
//! size) does not go through the edge table and the active edge list: its
//! spans are computed at once and bucketed by band of rows (module
//! `edge_table`). Each edge's crossing of each of those rows is the exact
//! column the stepped edges of module `edge` compute,
//!
//! ```text
//! c(j) = ⌈N_j / D⌉,   N_j = x_a·Δy + Δx·(y_c − y_a) − ½·Δy,  D = Δy·1 px,
//! ```
//!
//! and the crossings of a row are paired by the same non-zero winding walk.
//! The pixels covered are therefore exactly those the active edge list would
//! produce, so the output does not depend on which path a polygon takes.
//! (A triangle's row has exactly two crossings: no sort, no walk; taller
//! triangles step them with the DDA of module `edge`, and triangles whose
//! box holds only a few centres test each centre against the three edges
//! by the same crossing rule.) What the direct path buys: no edge is
//! entered, sorted, merged, stepped in the list or retired, and a polygon
//! that covers no pixel centre at all (a sub-pixel triangle between
//! centres) is known before its plane equations are solved, and is dropped.

use std::ops::Range;

use crate::edge::Edge;
use crate::fixed::{HALF, ONE, Sub8, first_centre_at_or_after, floor_div_rem};

/// Largest number of row centres a polygon's bounding box may hold for it to
/// be converted at set-up. Measured with the `scanline` bench scenes (and
/// cachegrind counts): 2 rows cost a third more instructions and twice the
/// L1 misses of 4 at 100k triangles (640×480), 16 saves 6 % of the
/// instructions and 40 % of the L1 misses of 4 at 10k. Beyond 16, taller
/// polygons trade L1 misses of the active list for last-level misses of
/// their stored per-row spans (32 and 64 rows: up to 15 % more of those at
/// 1k–10k triangles), with no clear gain where scanlux is already fastest.
/// Large polygons keep the active list.
pub(crate) const DIRECT_MAX_ROWS: i64 = 16;

/// The column and row centres of a `width`×`height` image inside the
/// bounding box `[min, max)` of the snapped outline `points`, or `None` when
/// the box holds no pixel centre of the image (then no span can be produced).
pub(crate) fn centre_box(
    points: &[(Sub8, Sub8)],
    width: u32,
    height: u32,
) -> Option<(Range<i64>, Range<i64>)> {
    let (mut x0, mut y0) = (i64::MAX, i64::MAX);
    let (mut x1, mut y1) = (i64::MIN, i64::MIN);
    for (x, y) in points {
        x0 = x0.min(x.raw());
        x1 = x1.max(x.raw());
        y0 = y0.min(y.raw());
        y1 = y1.max(y.raw());
    }
    let cols =
        first_centre_at_or_after(x0).max(0)..first_centre_at_or_after(x1).min(i64::from(width));
    let rows =
        first_centre_at_or_after(y0).max(0)..first_centre_at_or_after(y1).min(i64::from(height));
    (!cols.is_empty() && !rows.is_empty()).then_some((cols, rows))
}

/// Largest number of column centres in a polygon's bounding box for which a
/// crossing's column is found by comparing it with each centre (one multiply
/// and compare per centre, no division, no branch); wider boxes divide. The
/// comparisons are the exact ceiling, clamped to the box, which changes no
/// covered pixel: every covered centre lies in the box.
const COUNT_MAX_COLS: i64 = 8;

/// Triangles whose box holds at most this many pixel centres are converted
/// by testing each centre (no per-row ceilings; see
/// `DirectSpans::test_triangle_centres`). Measured on the bench scenes
/// (cachegrind counts of one frame): with 1M triangles at 640×480 (boxes
/// of 1–4 centres) the whole frame takes 7.8 % fewer instructions than the
/// per-row ceilings and runs about 8 % faster; at 100k (boxes of about 12
/// centres) the counts for 4, 9, 16 and 128 are within 0.3 % of each other
/// and of the ceilings. 16 covers the boxes of the 100k scene without
/// reaching the wider boxes where stepping wins.
const TEST_MAX_CENTRES: i64 = 16;

/// Triangles whose box is wider than [`COUNT_MAX_COLS`] and holds at least
/// this many row centres step their crossings with the edge DDA (two
/// divisions per edge at set-up, additions per row); the others evaluate
/// each crossing on each row (in narrow boxes by comparisons, without any
/// division). Measured on the bench scenes: 3 rows beat 2 and 4 by
/// cachegrind counts; and evaluating narrow triangles instead of stepping
/// them took 18 % less time at 100k triangles (640×480, best of 4×25 frames)
/// although it executes 2 % more instructions — the divisions are on the
/// critical path.
const STEP_MIN_ROWS: i64 = 3;

/// One edge of a polygon, oriented downward (`dy > 0`), in 1/256 px.
#[derive(Clone, Copy, Debug)]
struct RowEdge {
    xa: i64,
    ya: i64,
    dx: i64,
    dy: i64,
    /// +1 for an edge going down the screen, −1 going up.
    winding: i32,
    /// Rows `first..end` whose centre the edge crosses (`y_a ≤ y_c < y_b`).
    first: i64,
    end: i64,
}

/// Scratch storage and result of one direct conversion.
#[derive(Debug, Default)]
pub(crate) struct DirectSpans {
    edges: Vec<RowEdge>,
    crossings: Vec<(i64, i32)>,
    /// `(row, start, end)` of the covered pixels, rows ascending, columns
    /// clamped to the image and non-empty.
    pub(crate) spans: Vec<(u32, i32, i32)>,
}

impl DirectSpans {
    /// Converts the snapped outline `points` into [`DirectSpans::spans`];
    /// `cols` and `rows` are the column and row centres inside its bounding
    /// box, clamped to the image (non-empty). Returns the number of edges
    /// that cross a row centre of the image.
    pub(crate) fn convert(
        &mut self,
        points: &[(Sub8, Sub8)],
        cols: Range<i64>,
        rows: Range<i64>,
    ) -> usize {
        self.edges.clear();
        self.spans.clear();
        if let [a, b, c] = *points
            && (rows.end - rows.start) * (cols.end - cols.start) <= TEST_MAX_CENTRES
        {
            return self.test_triangle_centres([a, b, c], cols, rows);
        }
        if let [a, b, c] = *points
            && rows.end - rows.start >= STEP_MIN_ROWS
            && cols.end - cols.start > COUNT_MAX_COLS
        {
            return self.step_triangle([a, b, c], cols, rows);
        }
        let n = points.len();
        for i in 0..n {
            let (p, q) = (points[i], points[if i + 1 == n { 0 } else { i + 1 }]);
            let (x0, y0, x1, y1) = (p.0.raw(), p.1.raw(), q.0.raw(), q.1.raw());
            let (winding, xa, ya, xb, yb) = match y0.cmp(&y1) {
                std::cmp::Ordering::Equal => continue,
                std::cmp::Ordering::Less => (1, x0, y0, x1, y1),
                std::cmp::Ordering::Greater => (-1, x1, y1, x0, y0),
            };
            let first = first_centre_at_or_after(ya).max(rows.start);
            let end = first_centre_at_or_after(yb).min(rows.end);
            if first < end {
                self.edges.push(RowEdge {
                    xa,
                    ya,
                    dx: xb - xa,
                    dy: yb - ya,
                    winding,
                    first,
                    end,
                });
            }
        }
        if n == 3 {
            return self.pair_triangle_crossings(cols, rows);
        }
        for j in rows {
            self.crossings.clear();
            let yc = j * ONE + HALF;
            for e in &self.edges {
                if e.first <= j && j < e.end {
                    insert_sorted(&mut self.crossings, (e.col(yc, &cols), e.winding));
                }
            }
            let mut winding = 0;
            let mut start = 0;
            for &(col, w) in &self.crossings {
                let before = winding;
                winding += w;
                if before == 0 {
                    start = col;
                } else if winding == 0 {
                    let (s, e) = (start.max(cols.start), col.min(cols.end));
                    if s < e {
                        // 0 ≤ j < height, 0 ≤ s < e ≤ width: all fit.
                        self.spans.push((j as u32, s as i32, e as i32));
                    }
                }
            }
        }
        self.edges.len()
    }
}

impl DirectSpans {
    /// The crossing walk of [`DirectSpans::convert`] for a triangle (of
    /// non-zero area), with its edges in `self.edges`. Every row centre
    /// inside it crosses exactly two edges, going opposite ways (the long
    /// edge from the top vertex to the bottom one, and one of the two short
    /// ones: rows are top-inclusive and bottom-exclusive), so the winding
    /// walk reduces to the span between the two crossings.
    fn pair_triangle_crossings(&mut self, cols: Range<i64>, rows: Range<i64>) -> usize {
        for j in rows {
            let yc = j * ONE + HALF;
            let (mut lo, mut hi, mut hits) = (i64::MAX, i64::MIN, 0);
            for e in &self.edges {
                if e.first <= j && j < e.end {
                    let col = e.col(yc, &cols);
                    lo = lo.min(col);
                    hi = hi.max(col);
                    hits += 1;
                }
            }
            debug_assert!(hits == 0 || hits == 2, "invariant: two crossings per row");
            if hits == 2 && lo < hi {
                // 0 ≤ j < height, 0 ≤ lo < hi ≤ width: all fit.
                self.spans.push((j as u32, lo as i32, hi as i32));
            }
        }
        self.edges.len()
    }
}

impl DirectSpans {
    /// [`DirectSpans::convert`] for a triangle (of non-zero area) on at
    /// least [`STEP_MIN_ROWS`] rows in a box wider than [`COUNT_MAX_COLS`]:
    /// the two crossings of each row (see
    /// [`DirectSpans::pair_triangle_crossings`]) are stepped from row to row
    /// by the exact DDA of module `edge`, the same columns `c(j)` gives.
    fn step_triangle(
        &mut self,
        points: [(Sub8, Sub8); 3],
        cols: Range<i64>,
        rows: Range<i64>,
    ) -> usize {
        // rows.end is at most the image height, a u32.
        let height = rows.end as u32;
        let mut edges = [None, None, None];
        let mut m = 0;
        for i in 0..3 {
            if let Some(e) = Edge::new(points[i], points[(i + 1) % 3], 0, height) {
                edges[m] = Some(e);
                m += 1;
            }
        }
        let edges = &mut edges[..m];
        for j in rows {
            let (mut lo, mut hi, mut hits) = (i64::MAX, i64::MIN, 0);
            for e in edges.iter_mut().flatten() {
                let (start, end) = (i64::from(e.row_start), i64::from(e.row_end));
                if start <= j && j < end {
                    let col = i64::from(e.col);
                    lo = lo.min(col);
                    hi = hi.max(col);
                    hits += 1;
                    if j + 1 < end {
                        e.step();
                    }
                }
            }
            debug_assert!(hits == 0 || hits == 2, "invariant: two crossings per row");
            let (s, e) = (lo.max(cols.start), hi.min(cols.end));
            if hits == 2 && s < e {
                // 0 ≤ j < height, 0 ≤ s < e ≤ width: all fit.
                self.spans.push((j as u32, s as i32, e as i32));
            }
        }
        m
    }
}

impl DirectSpans {
    /// [`DirectSpans::convert`] for a triangle whose box holds at most
    /// [`TEST_MAX_CENTRES`] centres: each centre is tested against the three
    /// edges by the crossing rule itself — an edge counts when
    /// `y_a ≤ y_c < y_b` and it crosses the row at or left of the centre,
    /// `(x_a − x_c)·Δy + Δx·(y_c − y_a) ≤ 0` — and is covered when the
    /// windings of the edges that count do not cancel. That is exactly
    /// `c(j) ≤ i` for the left crossing and `i < c(j)` for the right one, so
    /// the spans are those of the other paths, found without the per-row
    /// ceilings.
    fn test_triangle_centres(
        &mut self,
        points: [(Sub8, Sub8); 3],
        cols: Range<i64>,
        rows: Range<i64>,
    ) -> usize {
        let (xc0, yc0) = (cols.start * ONE + HALF, rows.start * ONE + HALF);
        // Per edge, oriented downward: its rows `y_a ≤ y_c < y_b`, winding,
        // and the left-of-centre test value
        // `t = (x_a − x_c)·Δy + Δx·(y_c − y_a)` at the box's first centre,
        // which changes by `−Δy·1 px` per column and `Δx·1 px` per row
        // (|t| < 2⁶⁰: see `crate::fixed::MAX_ABS`).
        let mut ya = [0; 3];
        let mut yb = [0; 3];
        let mut winding = [0; 3];
        let mut t_row = [0; 3];
        let mut per_col = [0; 3];
        let mut per_row = [0; 3];
        for k in 0..3 {
            let (p, q) = (points[k], points[if k == 2 { 0 } else { k + 1 }]);
            let (x0, y0, x1, y1) = (p.0.raw(), p.1.raw(), q.0.raw(), q.1.raw());
            let (xa, a, xb, b, w) = if y0 <= y1 {
                (x0, y0, x1, y1, 1)
            } else {
                (x1, y1, x0, y0, -1)
            };
            let (dx, dy) = (xb - xa, b - a);
            (ya[k], yb[k], winding[k]) = (a, b, w);
            t_row[k] = (xa - xc0) * dy + dx * (yc0 - a);
            per_col[k] = -dy * ONE;
            per_row[k] = dx * ONE;
        }
        let mut crossing = [false; 3];
        for j in rows {
            let yc = j * ONE + HALF;
            // A horizontal edge (Δy = 0) has no row with y_a ≤ y_c < y_b.
            let w: [i32; 3] = std::array::from_fn(|k| {
                let on_row = ya[k] <= yc && yc < yb[k];
                crossing[k] |= on_row;
                if on_row { winding[k] } else { 0 }
            });
            let mut t = t_row;
            let (mut first, mut end) = (cols.end, cols.start);
            for i in cols.clone() {
                let sum: i32 = (0..3).map(|k| if t[k] <= 0 { w[k] } else { 0 }).sum();
                if sum != 0 {
                    first = first.min(i);
                    end = i + 1;
                }
                for k in 0..3 {
                    t[k] += per_col[k];
                }
            }
            // A triangle's covered centres on a row are contiguous.
            if first < end {
                // 0 ≤ j < height, 0 ≤ first < end ≤ width: all fit.
                self.spans.push((j as u32, first as i32, end as i32));
            }
            for k in 0..3 {
                t_row[k] += per_row[k];
            }
        }
        crossing.iter().filter(|&&c| c).count()
    }
}

impl RowEdge {
    /// The column of the first pixel centre at or right of the crossing of
    /// row centre `yc`, `⌈num / den⌉` (module `edge`), clamped to `cols`
    /// (which holds every covered centre, so no covered pixel changes).
    fn col(&self, yc: i64, cols: &Range<i64>) -> i64 {
        let num = self.xa * self.dy + self.dx * (yc - self.ya) - HALF * self.dy;
        let den = self.dy * ONE;
        if cols.end - cols.start <= COUNT_MAX_COLS {
            // ⌈u / den⌉ ≥ m  ⇔  u > (m − 1)·den, counted for m = 1..=k: the
            // ceiling clamped to 0..=k.
            let u = num - cols.start * den;
            let (mut count, mut bound) = (0, 0);
            for _ in cols.clone() {
                count += i64::from(u > bound);
                bound += den;
            }
            cols.start + count
        } else {
            let (q, r) = floor_div_rem(num, den);
            let col = if r == 0 { q } else { q + 1 };
            col.clamp(cols.start, cols.end)
        }
    }
}

/// Inserts `c` into the column-sorted `crossings` (a handful of entries),
/// after any equal column.
fn insert_sorted(crossings: &mut Vec<(i64, i32)>, c: (i64, i32)) {
    crossings.push(c);
    let mut k = crossings.len() - 1;
    while k > 0 && crossings[k - 1].0 > c.0 {
        crossings[k] = crossings[k - 1];
        k -= 1;
    }
    crossings[k] = c;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Winding number of the snapped outline at the centre of pixel `(i, j)`
    /// under the half-open crossing rule (`y_a ≤ y_c < y_b`, crossing at or
    /// left of the centre counts), by exact integer cross-multiplication: no
    /// division, independent of the ceiling formula under test.
    fn winding_at(points: &[(Sub8, Sub8)], i: i64, j: i64) -> i32 {
        let (xc, yc) = (i * ONE + HALF, j * ONE + HALF);
        let n = points.len();
        let mut w = 0;
        for k in 0..n {
            let (p, q) = (points[k], points[(k + 1) % n]);
            let (mut a, mut b, mut s) = ((p.0.raw(), p.1.raw()), (q.0.raw(), q.1.raw()), 1);
            if a.1 > b.1 {
                std::mem::swap(&mut a, &mut b);
                s = -1;
            }
            if a.1 <= yc && yc < b.1 {
                // Crossing x ≤ xc  ⇔  (x_a − x_c)·Δy + Δx·(y_c − y_a) ≤ 0.
                if (a.0 - xc) * (b.1 - a.1) + (b.0 - a.0) * (yc - a.1) <= 0 {
                    w += s;
                }
            }
        }
        w
    }

    /// Small generator so the test needs no dependency.
    fn lcg(state: &mut u64) -> i64 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (*state >> 33) as i64
    }

    #[test]
    fn spans_are_exactly_the_centres_with_non_zero_winding() {
        let (width, height) = (24i64, 9i64);
        let mut state = 7u64;
        for case in 0..3000 {
            // 3 to 7 vertices within a few pixels (some off the image), on
            // the 1/256 grid, often exactly on centres or their rows; every
            // other case wider than COUNT_MAX_COLS columns (the division).
            let n = 3 + (case % 5) as usize;
            // Whole-pixel offsets (every other case) keep centre-aligned
            // coordinates on centres.
            let mut offset = |range: i64| {
                let o = lcg(&mut state) % range - 400;
                if case % 4 < 2 { o / ONE * ONE } else { o }
            };
            let (ox, oy) = (offset(7000), offset(3100));
            let spread_x = if case % 2 == 0 { 1100 } else { 3200 };
            let points: Vec<(Sub8, Sub8)> = (0..n)
                .map(|_| {
                    let mut c = |spread: i64| {
                        let v = lcg(&mut state) % spread;
                        if v % 3 == 0 { v / 256 * 256 + HALF } else { v }
                    };
                    let (x, y) = (ox + c(spread_x), oy + c(1100));
                    let px = |v: i64| Sub8::from_px(v as f64 / ONE as f64).unwrap();
                    (px(x), px(y))
                })
                .collect();
            let mut direct = DirectSpans::default();
            if let Some((cols, rows)) = centre_box(&points, width as u32, height as u32) {
                direct.convert(&points, cols, rows);
            }
            let mut got = vec![false; (width * height) as usize];
            for &(row, s, e) in &direct.spans {
                assert!(0 <= s && s < e && i64::from(e) <= width, "{points:?}");
                for i in s..e {
                    let cell = &mut got[row as usize * width as usize + i as usize];
                    assert!(!*cell, "pixel ({i}, {row}) in two spans: {points:?}");
                    *cell = true;
                }
            }
            for j in 0..height {
                for i in 0..width {
                    let expected = winding_at(&points, i, j) != 0;
                    assert_eq!(
                        got[(j * width + i) as usize],
                        expected,
                        "pixel ({i}, {j}) of {points:?}"
                    );
                }
            }
        }
    }
}
