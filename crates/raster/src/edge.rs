//! Polygon edges stepped exactly from scanline to scanline.
//!
//! An edge from fixed-point `(x_a, y_a)` to `(x_b, y_b)`, `y_a < y_b`, covers
//! the rows `j` whose centre `y_c = j + ½` satisfies `y_a ≤ y_c < y_b` (top
//! inclusive, bottom exclusive). On such a row it crosses at the exact
//! rational `x(y_c) = x_a + Δx·(y_c − y_a)/Δy`, and what the span logic needs
//! is the first column whose centre is at or right of that crossing,
//!
//! ```text
//! c(j) = ⌈(x(y_c) − ½) / 1 px⌉ = ⌈N_j / D⌉,   N_j = x_a·Δy + Δx·(y_c − y_a) − ½·Δy,  D = Δy·1 px
//! ```
//!
//! (all in 1/256 px). `N` grows by `Δx·1 px` per row, so `c` and the
//! remainder `r = c·D − N ∈ [0, D)` are stepped by integer addition only —
//! a Bresenham-style exact DDA with no rounding and no drift. Every product
//! stays below 2⁶⁰ (see [`crate::fixed::MAX_ABS`]).

use crate::fixed::{HALF, ONE, Sub8, first_centre_at_or_after, floor_div_rem};

/// One edge, active on rows `row_start..row_end`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge {
    /// Index of the owning polygon in this frame's polygon records
    /// (submission order).
    pub(crate) poly: u32,
    /// First row of the owning polygon (set when the polygon is entered; 0
    /// before): with `poly`, the active list's sort key.
    pub(crate) poly_first_row: u32,
    /// +1 for an edge going down the screen (increasing `y`), −1 going up.
    pub(crate) winding: i32,
    /// First row (clamped to the image).
    pub(crate) row_start: u32,
    /// One past the last row (clamped to the image).
    pub(crate) row_end: u32,
    /// First column at or right of the crossing on the current row (within
    /// ±2²¹: the crossing lies inside the guard band).
    pub(crate) col: i32,
    /// `col·denom − N ∈ [0, denom)`.
    rem: i64,
    /// `⌊Δx·ONE / denom⌋ = ⌊Δx/Δy⌋`: whole columns per row (|Δx| < 2²⁹).
    step_col: i32,
    /// `(Δx·ONE) mod denom`.
    step_rem: i64,
    /// `Δy·ONE` (> 0).
    denom: i64,
}

impl Edge {
    /// The edge from `p` to `q` clipped to rows `0..height`, or `None` when it
    /// crosses no row centre there (horizontal, or between two centres).
    pub(crate) fn new(p: (Sub8, Sub8), q: (Sub8, Sub8), poly: u32, height: u32) -> Option<Edge> {
        let (x0, y0, x1, y1) = (p.0.raw(), p.1.raw(), q.0.raw(), q.1.raw());
        let (winding, xa, ya, xb, yb) = match y0.cmp(&y1) {
            std::cmp::Ordering::Equal => return None,
            std::cmp::Ordering::Less => (1, x0, y0, x1, y1),
            std::cmp::Ordering::Greater => (-1, x1, y1, x0, y0),
        };
        let first = first_centre_at_or_after(ya).max(0);
        let end = first_centre_at_or_after(yb).min(i64::from(height));
        if first >= end {
            return None;
        }
        let dx = xb - xa;
        let dy = yb - ya;
        let yc = first * ONE + HALF;
        let n = xa * dy + dx * (yc - ya) - HALF * dy;
        let denom = dy * ONE;
        let (q, r) = floor_div_rem(n, denom);
        // ⌈n/denom⌉ and the remainder col·denom − n ∈ [0, denom).
        let (col, rem) = if r == 0 { (q, 0) } else { (q + 1, denom - r) };
        // An edge active on one row only is never stepped.
        let (step_col, step_rem) = if end - first > 1 {
            floor_div_rem(dx * ONE, denom)
        } else {
            (0, 0)
        };
        // Both are bounded by the fixed-point range (see the field docs).
        let (col, step_col) = (col as i32, step_col as i32);
        Some(Edge {
            poly,
            poly_first_row: 0,
            winding,
            // 0 ≤ first < end ≤ height, so both fit in u32.
            row_start: first as u32,
            row_end: end as u32,
            col,
            rem,
            step_col,
            step_rem,
            denom,
        })
    }

    /// Advances to the next row.
    pub(crate) fn step(&mut self) {
        self.col += self.step_col;
        self.rem -= self.step_rem;
        if self.rem < 0 {
            self.rem += self.denom;
            self.col += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(px: f64) -> Sub8 {
        Sub8::from_px(px).unwrap()
    }

    /// Brute force: the first column whose centre is ≥ the exact crossing of
    /// the snapped edge (float is exact enough for these small values).
    fn expected_col(p: (f64, f64), q: (f64, f64), row: u32) -> i64 {
        let g = |v: f64| (v * 256.0).round() / 256.0;
        let (p, q) = ((g(p.0), g(p.1)), (g(q.0), g(q.1)));
        let yc = f64::from(row) + 0.5;
        let x = p.0 + (q.0 - p.0) * (yc - p.1) / (q.1 - p.1);
        (x - 0.5).ceil() as i64
    }

    #[test]
    fn stepping_matches_direct_evaluation() {
        let cases = [
            ((0.25, 0.0), (13.75, 40.0)),
            ((30.0, -5.5), (2.0, 33.25)),
            ((5.0, 3.5), (5.0, 20.5)),
            ((-100.0, 0.1), (300.0, 7.9)),
        ];
        for (p, q) in cases {
            let mut e = Edge::new((s(p.0), s(p.1)), (s(q.0), s(q.1)), 0, 64).unwrap();
            for row in e.row_start..e.row_end {
                assert_eq!(
                    i64::from(e.col),
                    expected_col(p, q, row),
                    "{p:?}-{q:?} row {row}"
                );
                e.step();
            }
        }
    }

    #[test]
    fn row_range_is_top_inclusive_bottom_exclusive() {
        // From the centre of row 2 to the centre of row 5: rows 2, 3, 4.
        let e = Edge::new((s(1.0), s(2.5)), (s(1.0), s(5.5)), 0, 64).unwrap();
        assert_eq!((e.row_start, e.row_end, e.winding), (2, 5, 1));
        let up = Edge::new((s(1.0), s(5.5)), (s(1.0), s(2.5)), 0, 64).unwrap();
        assert_eq!((up.row_start, up.row_end, up.winding), (2, 5, -1));
        assert!(Edge::new((s(1.0), s(2.6)), (s(9.0), s(3.4)), 0, 64).is_none());
        assert!(Edge::new((s(1.0), s(2.0)), (s(9.0), s(2.0)), 0, 64).is_none());
    }
}
