//! Hidden-surface removal with a one-row depth buffer.
//!
//! Each scanline's spans are depth-tested pixel by pixel against a buffer one
//! row long; when the row is done, runs of pixels won by the same polygon are
//! handed to the sink as spans and the row is reset. Why a depth row and not
//! span sorting: it is exact per pixel for interpenetrating polygons (span
//! sorting must split spans where polygons intersect, which needs robust
//! segment intersection), it costs one compare per covered pixel, its memory
//! is one row, and each visible pixel is emitted once, so a shading sink never
//! pays for hidden pixels.

/// No polygon owns this pixel yet.
const NONE: u32 = u32::MAX;

/// Depth and owner for one row.
#[derive(Debug, Default)]
pub(crate) struct DepthRow {
    depth: Vec<f64>,
    owner: Vec<u32>,
    /// Touched columns `lo..hi` since the last [`DepthRow::resolve`].
    lo: usize,
    hi: usize,
}

impl DepthRow {
    /// Resets the row for an image `width` pixels wide.
    pub(crate) fn reset(&mut self, width: u32) {
        self.depth.clear();
        self.depth.resize(width as usize, f64::INFINITY);
        self.owner.clear();
        self.owner.resize(width as usize, NONE);
        self.lo = usize::MAX;
        self.hi = 0;
    }

    /// Depth-tests columns `x0..x1` of polygon `poly`, whose depth at the
    /// centre of column `x` is `per_pixel·(x + ½) + at_origin`. Nearer wins;
    /// on exact ties the earlier submitted polygon (smaller index) wins,
    /// whatever order a row's spans are tested in.
    pub(crate) fn test(&mut self, poly: u32, x0: usize, x1: usize, per_pixel: f64, at_origin: f64) {
        debug_assert!(
            poly != NONE,
            "invariant: polygon indices stay below u32::MAX"
        );
        for ((d, o), x) in self.depth[x0..x1]
            .iter_mut()
            .zip(&mut self.owner[x0..x1])
            .zip(x0..)
        {
            let z = per_pixel * (x as f64 + 0.5) + at_origin;
            // An untouched pixel has depth +∞, so `*o` is a polygon on a tie.
            if z < *d || (z == *d && poly < *o) {
                *d = z;
                *o = poly;
            }
        }
        self.lo = self.lo.min(x0);
        self.hi = self.hi.max(x1);
    }

    /// Calls `emit(poly, x0, x1)` for each run of pixels won by one polygon,
    /// left to right, and resets the touched part of the row.
    pub(crate) fn resolve(&mut self, mut emit: impl FnMut(u32, u32, u32)) {
        let (lo, hi) = (self.lo, self.hi);
        let mut x = lo;
        while x < hi {
            let o = self.owner[x];
            if o == NONE {
                x += 1;
                continue;
            }
            let start = x;
            while x < hi && self.owner[x] == o {
                self.owner[x] = NONE;
                self.depth[x] = f64::INFINITY;
                x += 1;
            }
            // Columns are below the image width, itself a u32.
            emit(o, start as u32, x as u32);
        }
        self.lo = usize::MAX;
        self.hi = 0;
    }
}
