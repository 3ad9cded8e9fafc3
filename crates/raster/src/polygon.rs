//! The rasterizer's input: polygons of clip-space vertices with attributes.

use scanlux_geom::DVec4;

/// One polygon vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex<const N: usize> {
    /// Clip-space position (OpenGL convention: `w > 0` in front of the eye,
    /// visible NDC `x/w, y/w, z/w ∈ [−1, 1]`, `y` up).
    pub clip: DVec4,
    /// Attributes interpolated perspective-correctly over the polygon (for
    /// example illuminance RGB, or a world position).
    pub attributes: [f64; N],
}

impl<const N: usize> Vertex<N> {
    /// A vertex at clip position `clip` carrying `attributes`.
    pub fn new(clip: DVec4, attributes: [f64; N]) -> Self {
        Self { clip, attributes }
    }
}

/// A planar polygon (3 or more vertices, convex or concave, either
/// orientation) borrowed from the caller's vertex storage.
///
/// Polygons are two-sided: no face is culled for its orientation.
#[derive(Clone, Copy, Debug)]
pub struct Polygon<'a, const N: usize> {
    /// The outline in order; the last vertex connects back to the first.
    pub vertices: &'a [Vertex<N>],
    /// Caller's identifier, handed back with every span of this polygon.
    pub face_id: u32,
}

impl<'a, const N: usize> Polygon<'a, N> {
    /// The polygon with outline `vertices` and identifier `face_id`.
    pub fn new(vertices: &'a [Vertex<N>], face_id: u32) -> Self {
        Self { vertices, face_id }
    }
}
