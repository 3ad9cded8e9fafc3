//! Counters of what one `rasterize` call did.

/// What happened to the polygons of one [`rasterize`](crate::Rasterizer::rasterize)
/// call. Every submitted polygon is counted in exactly one of `culled`,
/// the `dropped_*` fields, `no_pixel_centres` or `rasterized`
/// ([`RasterStats::accounted`] checks this).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct RasterStats {
    /// Polygons submitted.
    pub polygons: u64,
    /// Entirely outside the clip volume (behind the eye, beyond near or far,
    /// far off-screen), including those clipping leaves with no area.
    pub culled: u64,
    /// Polygons that crossed a clip plane and were cut (they are also counted
    /// in one of the other outcomes).
    pub clipped: u64,
    /// Fewer than 3 vertices.
    pub dropped_too_few_vertices: u64,
    /// A coordinate or attribute was NaN or infinite, or a coordinate
    /// overflowed while clipping or projecting.
    pub dropped_non_finite: u64,
    /// Zero area after snapping to the sub-pixel grid (collinear or
    /// coincident vertices).
    pub dropped_zero_area: u64,
    /// Depth and attributes undefined: the polygon's plane passes through the
    /// eye, or its plane equations overflow.
    pub dropped_singular: u64,
    /// More polygons in one call than face indices (2³² − 1).
    pub dropped_capacity: u64,
    /// Valid, but covers no pixel centre of the image: its bounding box
    /// holds none (sub-pixel, or in the guard band off-screen), or it spans
    /// few rows, is converted at set-up, and none of the centres in its box
    /// is inside. Taller slivers whose box holds a centre they do not cover
    /// reach the scan converter and emit no span.
    pub no_pixel_centres: u64,
    /// Polygons that reached the scan converter.
    pub rasterized: u64,
    /// Edges of rasterized polygons crossing a row centre of the image
    /// (entered in the edge table, or converted at set-up).
    pub edges: u64,
    /// Spans handed to the sink.
    pub spans: u64,
    /// Pixels handed to the sink (sum of span lengths).
    pub pixels: u64,
}

impl RasterStats {
    /// All dropped polygons (degenerate or unusable input).
    pub fn dropped(&self) -> u64 {
        self.dropped_too_few_vertices
            + self.dropped_non_finite
            + self.dropped_zero_area
            + self.dropped_singular
            + self.dropped_capacity
    }

    /// True when every submitted polygon has exactly one outcome.
    pub fn accounted(&self) -> bool {
        self.culled + self.dropped() + self.no_pixel_centres + self.rasterized == self.polygons
    }
}
