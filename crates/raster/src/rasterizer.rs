//! The scan converter: clip, snap, build the edge table, walk the scanlines.

use std::ops::Range;

use scanlux_geom::DVec4;

use crate::active::ActiveEdges;
use crate::clip::{ClipOutcome, ClipVolume};
use crate::direct::{DIRECT_MAX_ROWS, DirectSpans, centre_box};
use crate::edge::Edge;
use crate::edge_table::{EdgeTable, SetUpSpan};
use crate::error::RasterError;
use crate::fixed::Sub8;
use crate::hsr::DepthRow;
use crate::plane::{DEPTH, FIRST_ATTRIBUTE, PlaneScratch, ScreenPlane, push_planes};
use crate::polygon::{Polygon, Vertex};
use crate::sink::SpanSink;
use crate::span::Span;
use crate::stats::RasterStats;

/// Visible spans whose planes are loaded before any of them is handed to
/// the sink (see `Rasterizer::scan`). Measured: 1M triangles at 640×480
/// took 0.95× the time of loading each span's planes as it is emitted; 16
/// and 32 gave the same.
const EMIT_BATCH: usize = 16;

/// Largest image side in pixels. With the guard band it keeps every snapped
/// coordinate inside the fixed-point range (2²⁰ px).
pub const MAX_DIMENSION: u32 = 1 << 19;

/// How overlapping polygons are resolved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum HiddenSurface {
    /// Per-scanline depth buffer: the nearest polygon (smallest NDC `z/w`)
    /// wins each pixel; each pixel reaches the sink at most once per call.
    #[default]
    DepthRow,
    /// No removal: every polygon's spans reach the sink (overdraw; used to
    /// test coverage itself). Rows arrive top to bottom; the order of spans
    /// within a row is deterministic but unspecified.
    Disabled,
}

/// A reusable polygon scanline rasterizer for one image size.
///
/// ```
/// use scanlux_geom::DVec4;
/// use scanlux_raster::{CountSink, Polygon, Rasterizer, Vertex};
///
/// // A square covering the middle of an 8×8 image, at w = 1.
/// let v = |x, y| Vertex::new(DVec4::new(x, y, 0.0, 1.0), []);
/// let square = [v(-0.5, -0.5), v(0.5, -0.5), v(0.5, 0.5), v(-0.5, 0.5)];
/// let mut sink = CountSink::new(8, 8);
/// let stats = Rasterizer::new(8, 8).rasterize(&[Polygon::new(&square, 7)], &mut sink);
/// assert_eq!(sink.covered(), 16); // columns 2..6 × rows 2..6
/// assert_eq!(stats.rasterized, 1);
/// ```
#[derive(Debug)]
pub struct Rasterizer {
    width: u32,
    height: u32,
    hidden_surface: HiddenSurface,
    clip: ClipVolume,
    unclipped: Vec<DVec4>,
    clipped: Vec<DVec4>,
    clip_scratch: Vec<DVec4>,
    snapped: Vec<(Sub8, Sub8)>,
    /// Edges of the polygon being set up, before it is accepted.
    new_edges: Vec<Edge>,
    /// Scratch and spans of a polygon converted at set-up.
    direct: DirectSpans,
    table: EdgeTable,
    active: ActiveEdges,
    depth_row: DepthRow,
    plane_scratch: PlaneScratch,
    /// Planes of the polygons that reached the scan converter, `N + 2` per
    /// polygon in submission order (kept between calls so large frames do
    /// not re-fault memory).
    planes: Vec<ScreenPlane>,
    /// Their face ids (submission order).
    face_ids: Vec<u32>,
}

impl Rasterizer {
    /// A rasterizer for a `width`×`height` image.
    ///
    /// # Panics
    /// If a side exceeds [`MAX_DIMENSION`]; use [`Rasterizer::try_new`] for
    /// sizes that come from user input.
    pub fn new(width: u32, height: u32) -> Self {
        match Self::try_new(width, height) {
            Ok(r) => r,
            Err(e) => panic!("{e}"),
        }
    }

    /// A rasterizer for a `width`×`height` image, or an error when a side
    /// exceeds [`MAX_DIMENSION`]. A zero side is allowed and draws nothing.
    pub fn try_new(width: u32, height: u32) -> Result<Self, RasterError> {
        if width > MAX_DIMENSION || height > MAX_DIMENSION {
            return Err(RasterError::ImageTooLarge {
                width,
                height,
                max: MAX_DIMENSION,
            });
        }
        Ok(Self {
            width,
            height,
            hidden_surface: HiddenSurface::default(),
            clip: ClipVolume::new(width, height),
            unclipped: Vec::new(),
            clipped: Vec::new(),
            clip_scratch: Vec::new(),
            snapped: Vec::new(),
            new_edges: Vec::new(),
            direct: DirectSpans::default(),
            table: EdgeTable::default(),
            active: ActiveEdges::default(),
            depth_row: DepthRow::default(),
            plane_scratch: PlaneScratch::default(),
            planes: Vec::new(),
            face_ids: Vec::new(),
        })
    }

    /// The same rasterizer with hidden-surface mode `mode`.
    pub fn with_hidden_surface(mut self, mode: HiddenSurface) -> Self {
        self.hidden_surface = mode;
        self
    }

    /// Sets the hidden-surface mode.
    pub fn set_hidden_surface(&mut self, mode: HiddenSurface) {
        self.hidden_surface = mode;
    }

    /// The hidden-surface mode.
    pub fn hidden_surface(&self) -> HiddenSurface {
        self.hidden_surface
    }

    /// Image width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Rasterizes `polygons` into `sink` and reports what happened.
    ///
    /// Hidden surfaces are removed among the polygons of this call; the
    /// output depends only on the input (same bytes on every run).
    pub fn rasterize<const N: usize, S: SpanSink<N> + ?Sized>(
        &mut self,
        polygons: &[Polygon<'_, N>],
        sink: &mut S,
    ) -> RasterStats {
        self.rasterize_iter(polygons.iter().copied(), sink)
    }

    /// [`Rasterizer::rasterize`] for polygons produced by an iterator (no
    /// intermediate `Vec` of polygons needed).
    pub fn rasterize_iter<'a, const N: usize, I, S>(
        &mut self,
        polygons: I,
        sink: &mut S,
    ) -> RasterStats
    where
        I: IntoIterator<Item = Polygon<'a, N>>,
        S: SpanSink<N> + ?Sized,
    {
        let mut stats = RasterStats::default();
        self.table.reset(self.height);
        self.planes.clear();
        self.face_ids.clear();
        for polygon in polygons {
            stats.polygons += 1;
            self.set_up(polygon, &mut stats);
        }
        if self.width > 0 && self.height > 0 {
            self.table.sort_buckets();
            self.scan::<N, S>(sink, &mut stats);
        }
        stats
    }

    /// Clips, snaps and enters one polygon's edges, or counts why not.
    fn set_up<const N: usize>(&mut self, polygon: Polygon<'_, N>, stats: &mut RasterStats) {
        let vertices = polygon.vertices;
        let Some(index) = self.next_index(vertices, stats) else {
            return;
        };
        if !self.clip_and_snap(vertices, stats) {
            return;
        }
        let Some((cols, rows)) = centre_box(&self.snapped, self.width, self.height) else {
            stats.no_pixel_centres += 1;
            return;
        };
        let edges = if rows.end - rows.start <= DIRECT_MAX_ROWS {
            self.enter_direct(vertices, index, cols, rows, stats)
        } else {
            self.enter_edges(vertices, index, stats)
        };
        let Some(edges) = edges else {
            return;
        };
        self.face_ids.push(polygon.face_id);
        stats.rasterized += 1;
        stats.edges += edges as u64;
    }

    /// The index the polygon will have (its position among those reaching
    /// the scan converter), or None, counted, when it has fewer than three
    /// vertices, a non-finite coordinate or attribute, or no index is left.
    fn next_index<const N: usize>(
        &self,
        vertices: &[Vertex<N>],
        stats: &mut RasterStats,
    ) -> Option<u32> {
        if vertices.len() < 3 {
            stats.dropped_too_few_vertices += 1;
            return None;
        }
        if !vertices
            .iter()
            .all(|v| v.clip.is_finite() && v.attributes.iter().all(|a| a.is_finite()))
        {
            stats.dropped_non_finite += 1;
            return None;
        }
        let Ok(index) = u32::try_from(self.face_ids.len()) else {
            stats.dropped_capacity += 1;
            return None;
        };
        if index == u32::MAX {
            stats.dropped_capacity += 1;
            return None;
        }
        Some(index)
    }

    /// Clips `vertices` to the clip volume (only when some vertex lies
    /// outside it) and snaps the outline to fixed-point pixel coordinates in
    /// `snapped`; false, counted, when nothing is left, a point does not
    /// snap or the snapped outline has zero area.
    fn clip_and_snap<const N: usize>(
        &mut self,
        vertices: &[Vertex<N>],
        stats: &mut RasterStats,
    ) -> bool {
        let (hw, hh) = (0.5 * f64::from(self.width), 0.5 * f64::from(self.height));
        let snapped_ok = if vertices.iter().all(|v| self.clip.contains(v.clip)) {
            snap(vertices.iter().map(|v| v.clip), hw, hh, &mut self.snapped)
        } else {
            self.unclipped.clear();
            self.unclipped.extend(vertices.iter().map(|v| v.clip));
            match self
                .clip
                .clip(&self.unclipped, &mut self.clipped, &mut self.clip_scratch)
            {
                ClipOutcome::Outside => {
                    stats.culled += 1;
                    return false;
                }
                ClipOutcome::Clipped => {
                    stats.clipped += 1;
                    if self.clipped.len() < 3 {
                        stats.culled += 1;
                        return false;
                    }
                }
                ClipOutcome::Inside => {}
            }
            snap(self.clipped.iter().copied(), hw, hh, &mut self.snapped)
        };
        if !snapped_ok {
            stats.dropped_non_finite += 1;
            return false;
        }
        if twice_area(&self.snapped) == 0 {
            stats.dropped_zero_area += 1;
            return false;
        }
        true
    }

    /// Converts the snapped outline of a polygon a few rows tall straight
    /// to spans (pixel columns `cols`, rows `rows`) and enters them with
    /// its planes; returns its edge count, or None, counted, when no pixel
    /// centre is covered or its planes are singular.
    fn enter_direct<const N: usize>(
        &mut self,
        vertices: &[Vertex<N>],
        index: u32,
        cols: Range<i64>,
        rows: Range<i64>,
        stats: &mut RasterStats,
    ) -> Option<usize> {
        let edges = self.direct.convert(&self.snapped, cols, rows);
        if self.direct.spans.is_empty() {
            stats.no_pixel_centres += 1;
            return None;
        }
        if !self.push_planes(vertices, stats) {
            return None;
        }
        let own = self.planes.len() - (N + FIRST_ATTRIBUTE);
        let d = self.planes[own + DEPTH];
        for &(row, start, end) in &self.direct.spans {
            self.table.push_span(SetUpSpan {
                poly: index,
                row,
                start,
                end,
                depth_per_pixel: d.a,
                depth_at_origin: row_depth(&d, row),
            });
        }
        Some(edges)
    }

    /// Enters the edges of the snapped outline into the edge table, with
    /// the polygon's planes; returns the edge count, or None, counted, when
    /// no edge crosses a row of pixel centres or its planes are singular.
    fn enter_edges<const N: usize>(
        &mut self,
        vertices: &[Vertex<N>],
        index: u32,
        stats: &mut RasterStats,
    ) -> Option<usize> {
        self.new_edges.clear();
        let n = self.snapped.len();
        for i in 0..n {
            let q = self.snapped[if i + 1 == n { 0 } else { i + 1 }];
            if let Some(edge) = Edge::new(self.snapped[i], q, index, self.height) {
                self.new_edges.push(edge);
            }
        }
        let Some(first_row) = self.new_edges.iter().map(|e| e.row_start).min() else {
            stats.no_pixel_centres += 1;
            return None;
        };
        if !self.push_planes(vertices, stats) {
            return None;
        }
        for e in &mut self.new_edges {
            // Active edges are ordered by polygon first row, then
            // submission, so new polygons join the list at its end.
            e.poly_first_row = first_row;
            self.table.push(*e);
        }
        Some(self.new_edges.len())
    }

    /// Appends the plane equations of `vertices` to `planes`, or counts the
    /// polygon as singular and returns false.
    fn push_planes<const N: usize>(
        &mut self,
        vertices: &[Vertex<N>],
        stats: &mut RasterStats,
    ) -> bool {
        let ok = push_planes(
            vertices,
            self.width,
            self.height,
            &mut self.plane_scratch,
            &mut self.planes,
        );
        if !ok {
            stats.dropped_singular += 1;
        }
        ok
    }

    /// Walks the scanlines top to bottom.
    fn scan<const N: usize, S: SpanSink<N> + ?Sized>(
        &mut self,
        sink: &mut S,
        stats: &mut RasterStats,
    ) {
        let out = Submitted {
            planes: &self.planes,
            face_ids: &self.face_ids,
            stride: N + FIRST_ATTRIBUTE,
        };
        let width = i64::from(self.width);
        self.active.clear();
        self.depth_row.reset(self.width);
        let mut runs = Vec::new();
        let mut row = 0;
        while row < self.height {
            if self.active.is_empty() {
                match self.table.next_start_at_or_after(row) {
                    Some(next) => row = next,
                    None => break,
                }
            }
            self.active.enter(self.table.starting_on(row));
            let edges = self.active.edges();
            // `depth`: the polygon's depth along this row (per pixel, at
            // column 0's left edge).
            let mut emit = |poly: u32, start: i64, end: i64, depth: (f64, f64)| {
                let (x0, x1) = (start.clamp(0, width), end.clamp(0, width));
                if x0 >= x1 {
                    return;
                }
                // Clamped to 0..=width, itself a u32.
                let (x0, x1) = (x0 as u32, x1 as u32);
                match self.hidden_surface {
                    HiddenSurface::Disabled => out.emit(row, poly, x0, x1, sink, stats),
                    HiddenSurface::DepthRow => {
                        self.depth_row
                            .test(poly, x0 as usize, x1 as usize, depth.0, depth.1);
                    }
                }
            };
            for s in self.table.spans_on(row) {
                let depth = (s.depth_per_pixel, s.depth_at_origin);
                emit(s.poly, i64::from(s.start), i64::from(s.end), depth);
            }
            walk_spans(edges, &mut |poly, start, end| {
                // Set-up spans carry their depth; an active-list polygon
                // spans many rows, so its planes stay in cache meanwhile.
                let d = &out.planes[poly as usize * out.stride + DEPTH];
                emit(poly, start, end, (d.a, row_depth(d, row)));
            });
            if self.hidden_surface == HiddenSurface::DepthRow {
                runs.clear();
                self.depth_row
                    .resolve(|poly, x0, x1| runs.push((poly, x0, x1)));
                out.emit_winners(row, &runs, sink, stats);
            }
            self.active.advance(row);
            row += 1;
        }
    }
}

/// The planes and face ids of the polygons that reached the scan
/// converter (submission order), as a scan hands their spans to the sink.
struct Submitted<'a> {
    /// `stride` planes per polygon.
    planes: &'a [ScreenPlane],
    /// One face id per polygon.
    face_ids: &'a [u32],
    /// Planes per polygon: `N + FIRST_ATTRIBUTE`.
    stride: usize,
}

impl Submitted<'_> {
    /// Hands polygon `poly`'s span on `row`, columns `x0..x1` (pixels), to
    /// the sink and counts it.
    #[inline]
    fn emit<const N: usize, S: SpanSink<N> + ?Sized>(
        &self,
        row: u32,
        poly: u32,
        x0: u32,
        x1: u32,
        sink: &mut S,
        stats: &mut RasterStats,
    ) {
        let p = poly as usize;
        stats.spans += 1;
        stats.pixels += u64::from(x1 - x0);
        let own = &self.planes[p * self.stride..(p + 1) * self.stride];
        sink.span(&Span::new(row, x0, x1, self.face_ids[p], own));
    }

    /// Hands a row's depth-test winners `runs` (polygon, first column, end
    /// column) to the sink in batches of [`EMIT_BATCH`].
    fn emit_winners<const N: usize, S: SpanSink<N> + ?Sized>(
        &self,
        row: u32,
        runs: &[(u32, u32, u32)],
        sink: &mut S,
        stats: &mut RasterStats,
    ) {
        let stride = self.stride;
        // The planes of a row's winners lie anywhere in `planes`
        // (submission order): loading a few spans' planes before any is
        // used lets their cache misses overlap (a loop that loads each
        // span's planes as it emits it waits for one miss at a time). Safe
        // Rust has no prefetch instruction; `black_box` keeps the loads from
        // being optimised away.
        for chunk in runs.chunks(EMIT_BATCH) {
            let mut touch = 0.0;
            for &(poly, _, _) in chunk {
                let p = poly as usize * stride;
                touch += self.planes[p].a
                    + self.planes[p + stride / 2].a
                    + self.planes[p + stride - 1].c;
            }
            std::hint::black_box(touch);
            for &(poly, x0, x1) in chunk {
                self.emit(row, poly, x0, x1, sink, stats);
            }
        }
    }
}

/// Projects clip-space points (inside the clip volume) to fixed-point pixel
/// coordinates in `out`; false when a point is at `w ≤ 0` or out of range.
/// `hw`, `hh`: half the image width and height in pixels.
fn snap(
    points: impl Iterator<Item = DVec4>,
    hw: f64,
    hh: f64,
    out: &mut Vec<(Sub8, Sub8)>,
) -> bool {
    out.clear();
    for v in points {
        if v.w.is_nan() || v.w <= 0.0 {
            return false;
        }
        let inv_w = 1.0 / v.w;
        let px = (v.x * inv_w + 1.0) * hw;
        let py = (1.0 - v.y * inv_w) * hh;
        match (Sub8::from_px(px), Sub8::from_px(py)) {
            (Some(x), Some(y)) => out.push((x, y)),
            _ => return false,
        }
    }
    true
}

/// Pairs the active edges of each polygon into spans by the non-zero winding
/// rule: a pixel is inside when the windings of the polygon's edges at or left
/// of its centre do not sum to zero. Calls `emit(poly, start, end)` with
/// unclamped column ranges.
fn walk_spans(edges: &[Edge], emit: &mut impl FnMut(u32, i64, i64)) {
    let mut k = 0;
    while k < edges.len() {
        let poly = edges[k].poly;
        let mut winding = 0;
        let mut start = 0;
        while k < edges.len() && edges[k].poly == poly {
            let e = &edges[k];
            let before = winding;
            winding += e.winding;
            if before == 0 {
                start = i64::from(e.col);
            } else if winding == 0 {
                emit(poly, start, i64::from(e.col));
            }
            k += 1;
        }
    }
}

/// The depth plane `d` on row `row` at `p_x = 0` (the same expression for
/// every path, so depth tests compare bit-identical values).
fn row_depth(d: &ScreenPlane, row: u32) -> f64 {
    d.b * (f64::from(row) + 0.5) + d.c
}

/// Twice the signed area of a snapped outline, in (1/256 px)², exact.
fn twice_area(points: &[(Sub8, Sub8)]) -> i128 {
    if let [a, b, c] = points {
        // One cross product of edge vectors: |Δ| ≤ 2²⁹ (coordinates within
        // ±MAX_ABS = 2²⁸), so each product is below 2⁵⁸ and i64 is exact.
        let (ux, uy) = (b.0.raw() - a.0.raw(), b.1.raw() - a.1.raw());
        let (vx, vy) = (c.0.raw() - a.0.raw(), c.1.raw() - a.1.raw());
        return i128::from(ux * vy - vx * uy);
    }
    let n = points.len();
    (0..n)
        .map(|i| {
            let (p, q) = (points[i], points[if i + 1 == n { 0 } else { i + 1 }]);
            i128::from(p.0.raw()) * i128::from(q.1.raw())
                - i128::from(q.0.raw()) * i128::from(p.1.raw())
        })
        .sum()
}
