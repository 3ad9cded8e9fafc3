//! One pass of the scanline rasteriser over world polygons.

use scanlux_geom::DVec3;
use std::ops::Range;

use scanlux_raster::{FaceDepthBuffer, Polygon, RasterStats, Rasterizer, Span, SpanSink, Vertex};

use crate::shading::Irradiance;
use scanlux_scene::Camera;

/// A world-space polygon with a value per vertex.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RasterPoly {
    /// World vertices, metres.
    pub world: Vec<DVec3>,
    /// Face id reported per pixel.
    pub id: u32,
    /// Values per vertex, interpolated perspective-correctly.
    pub attrs: Vec<Irradiance>,
}

/// What each pixel saw: the id and interpolated values of the nearest
/// polygon, row by row from the top.
pub type Hits = Vec<Option<(u32, Irradiance)>>;

/// Keeps the spans of rows `rows` and moves them up by `rows.start`, so a
/// buffer of the window's rows (full width) stores them. Spans carry their
/// row functions evaluated at their own row, so moving them changes where
/// they are stored, not their values.
struct RowWindow<'a, S> {
    inner: &'a mut S,
    rows: Range<u32>,
}

impl<const N: usize, S: SpanSink<N>> SpanSink<N> for RowWindow<'_, S> {
    fn span(&mut self, span: &Span<N>) {
        if self.rows.contains(&span.y) {
            let mut moved = *span;
            moved.y -= self.rows.start;
            self.inner.span(&moved);
        }
    }
}

/// Projects `polys` through `view` (clip planes `near`, `far` in metres) and
/// rasterises them with hidden-surface removal over the whole image; returns
/// the hits of rows `rows` only (`(rows.len() × width)` entries, the first
/// for row `rows.start`).
pub fn raster_pass(
    view: &Camera,
    near: f64,
    far: f64,
    polys: &[RasterPoly],
    rows: Range<u32>,
) -> (Hits, RasterStats) {
    let (sink, stats) = nearest(view, (near, far), polys, rows, |a| *a);
    let hits = sink
        .samples()
        .iter()
        .map(|s| s.map(|s| (s.face_id, s.attributes)))
        .collect();
    (hits, stats)
}

/// As [`raster_pass`], the face id alone: no attributes are interpolated
/// or stored (a third of the buffer's bytes), and visibility is the same,
/// since depth comes from the clip coordinates only.
pub fn face_ids_pass(
    view: &Camera,
    near: f64,
    far: f64,
    polys: &[RasterPoly],
    rows: Range<u32>,
) -> Vec<Option<u32>> {
    let (sink, _) = nearest(view, (near, far), polys, rows, |_| []);
    sink.samples()
        .iter()
        .map(|s| s.map(|s| s.face_id))
        .collect()
}

/// The nearest polygon's sample at each pixel of rows `rows` (the buffer's
/// row 0 is `rows.start`), each vertex carrying `attrs` of its value.
fn nearest<const N: usize>(
    view: &Camera,
    (near, far): (f64, f64),
    polys: &[RasterPoly],
    rows: Range<u32>,
    attrs: impl Fn(&Irradiance) -> [f64; N],
) -> (FaceDepthBuffer<N>, RasterStats) {
    let m = view.clip_from_world(near, far);
    let verts: Vec<Vec<Vertex<N>>> = polys
        .iter()
        .map(|p| {
            p.world
                .iter()
                .zip(&p.attrs)
                .map(|(w, a)| Vertex::new(m * w.extend(1.0), attrs(a)))
                .collect()
        })
        .collect();
    let polygons: Vec<Polygon<'_, N>> = verts
        .iter()
        .zip(polys)
        .map(|(v, p)| Polygon::new(v, p.id))
        .collect();
    let mut raster = Rasterizer::new(view.width(), view.height());
    let mut sink = FaceDepthBuffer::<N>::new(view.width(), rows.end - rows.start);
    let stats = raster.rasterize(
        &polygons,
        &mut RowWindow {
            inner: &mut sink,
            rows,
        },
    );
    (sink, stats)
}
