//! One pass of the scanline rasteriser over world polygons.

use scanlux_geom::DVec3;
use scanlux_raster::{FaceDepthBuffer, Polygon, RasterStats, Rasterizer, Vertex};

use crate::camera::View;
use crate::shading::Irradiance;

/// A world-space polygon with a value per vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct RasterPoly {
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

/// Projects `polys` through `view` (clip planes `near`, `far` in metres) and
/// rasterises them with hidden-surface removal.
pub fn raster_pass(view: &View, near: f64, far: f64, polys: &[RasterPoly]) -> (Hits, RasterStats) {
    let m = view.clip_from_world(near, far);
    let verts: Vec<Vec<Vertex<4>>> = polys
        .iter()
        .map(|p| {
            p.world
                .iter()
                .zip(&p.attrs)
                .map(|(w, a)| Vertex::new(m * w.extend(1.0), *a))
                .collect()
        })
        .collect();
    let polygons: Vec<Polygon<'_, 4>> = verts
        .iter()
        .zip(polys)
        .map(|(v, p)| Polygon::new(v, p.id))
        .collect();
    let mut raster = Rasterizer::new(view.width, view.height);
    let mut sink = FaceDepthBuffer::<4>::new(view.width, view.height);
    let stats = raster.rasterize(&polygons, &mut sink);
    let hits = sink
        .samples()
        .iter()
        .map(|s| s.map(|s| (s.face_id, s.attributes)))
        .collect();
    (hits, stats)
}
