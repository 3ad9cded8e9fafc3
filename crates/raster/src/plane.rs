//! Screen-space plane equations of a polygon's interpolated quantities.
//!
//! For a planar polygon and any quantity `f` that is linear over its surface
//! (depth, world position, Gouraud colour on a triangle), `f/w` and `1/w` are
//! affine functions of the NDC position `(X, Y) = (x/w, y/w)`. Writing
//! `f/w = A·X + B·Y + C` and multiplying by `w` gives, at every vertex `i`,
//!
//! ```text
//! f_i = A·x_i + B·y_i + C·w_i          (clip coordinates, no divide)
//! ```
//!
//! so `(A, B, C)` solves a 3×3 linear system in the *unclipped* clip-space
//! vertices (Olano & Greer's 2D homogeneous rasterization). No vertex is
//! divided by `w`, so this is exact for polygons crossing the eye plane, and
//! clipping never changes the planes: clipped pieces of one polygon, and any
//! vertex order, interpolate the same function.
//!
//! - Triangles: `(A, B, C) = Σ_i f_i · (r_{i+1} × r_{i+2}) / det`, with
//!   `r_i = (x_i, y_i, w_i)` and `det = r_0 · (r_1 × r_2)` (Cramer's rule).
//! - More vertices: the least-squares solution of the over-determined system
//!   (normal equations `Σ r_i r_iᵀ k = Σ r_i f_i`). It is exact when the data
//!   are planar and linear, as for a planar polygon's depth and world
//!   position; for per-vertex values that are not linear over the polygon
//!   (Gouraud colours on a quad) it is the order-independent best fit, and a
//!   caller wanting each vertex's value reproduced must pass triangles.
//!
//! The NDC plane is then rewritten in continuous pixel coordinates `(p_x, p_y)`,
//! where `X = 2·p_x/W − 1` and `Y = 1 − 2·p_y/H` (rows downward), and is
//! evaluated directly at each pixel centre: nothing is accumulated along
//! spans or rows, so values do not drift.

use scanlux_geom::{DVec3, DVec4};

/// An affine function of continuous pixel coordinates: `a·p_x + b·p_y + c`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ScreenPlane {
    /// Change per pixel to the right.
    pub a: f64,
    /// Change per pixel downward.
    pub b: f64,
    /// Value at the image's top-left corner `(0, 0)`.
    pub c: f64,
}

impl ScreenPlane {
    /// The value at continuous pixel position `(px, py)`; pixel `(i, j)` has
    /// its centre at `(i + ½, j + ½)`.
    pub fn at(&self, px: f64, py: f64) -> f64 {
        self.a * px + self.b * py + self.c
    }
}

/// The planes of everything interpolated over one polygon.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PolygonPlanes<const N: usize> {
    /// NDC depth `z/w`.
    pub(crate) depth: ScreenPlane,
    /// `1/w`.
    pub(crate) inv_w: ScreenPlane,
    /// `attribute_k / w` for each attribute.
    pub(crate) attr_w: [ScreenPlane; N],
}

/// Solves `f_i = k·r_i` for the vertices of one polygon, in NDC, and converts
/// the solution to pixel coordinates.
struct Solver {
    /// Maps the vertex values `f_i` (via [`Solver::weights`]) to `(A, B, C)`.
    weights: Vec<DVec3>,
    /// Pixel-space conversion factors `2/W` and `−2/H`.
    sx: f64,
    sy: f64,
}

impl Solver {
    /// `None` when the system is singular (the polygon's plane passes through
    /// the eye: it is seen edge-on) or not finite.
    fn new(rows: &[DVec3], width: u32, height: u32, weights: Vec<DVec3>) -> Option<Self> {
        let mut weights = weights;
        weights.clear();
        if rows.len() == 3 {
            let (r0, r1, r2) = (rows[0], rows[1], rows[2]);
            let c0 = r1.cross(r2);
            let det = r0.dot(c0);
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            let inv = 1.0 / det;
            weights.extend([c0 * inv, r2.cross(r0) * inv, r0.cross(r1) * inv]);
        } else {
            // Normal equations G k = Σ r_i f_i with G = Σ r_i r_iᵀ; the weight
            // of vertex i is G⁻¹ r_i.
            let mut g = [DVec3::ZERO; 3];
            for r in rows {
                g[0] += *r * r.x;
                g[1] += *r * r.y;
                g[2] += *r * r.z;
            }
            let c0 = g[1].cross(g[2]);
            let det = g[0].dot(c0);
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            let inv = 1.0 / det;
            // G is symmetric, so its inverse's columns are its cofactor rows.
            let ginv = [c0 * inv, g[2].cross(g[0]) * inv, g[0].cross(g[1]) * inv];
            weights.extend(
                rows.iter()
                    .map(|r| ginv[0] * r.x + ginv[1] * r.y + ginv[2] * r.z),
            );
        }
        if !weights.iter().all(|w| w.is_finite()) {
            return None;
        }
        Some(Self {
            weights,
            sx: 2.0 / f64::from(width),
            sy: -2.0 / f64::from(height),
        })
    }

    /// The pixel-space plane of the quantity whose vertex values are `f`.
    fn plane(&self, f: impl Iterator<Item = f64>) -> ScreenPlane {
        let k = self
            .weights
            .iter()
            .zip(f)
            .fold(DVec3::ZERO, |acc, (w, fi)| acc + *w * fi);
        // f/w = A·X + B·Y + C with X = sx·px − 1, Y = 1 + sy·py.
        ScreenPlane {
            a: k.x * self.sx,
            b: k.y * self.sy,
            c: k.z - k.x + k.y,
        }
    }

    fn into_buffer(self) -> Vec<DVec3> {
        self.weights
    }
}

/// Reusable storage for [`planes`].
#[derive(Debug, Default)]
pub(crate) struct PlaneScratch {
    rows: Vec<DVec3>,
    weights: Vec<DVec3>,
}

/// The planes of a polygon given its unclipped clip-space positions and
/// per-vertex attributes; `None` when the polygon is seen edge-on or its
/// numbers overflow.
pub(crate) fn planes<const N: usize>(
    positions: impl ExactSizeIterator<Item = DVec4> + Clone,
    attributes: impl Fn(usize) -> [f64; N],
    width: u32,
    height: u32,
    scratch: &mut PlaneScratch,
) -> Option<PolygonPlanes<N>> {
    scratch.rows.clear();
    scratch
        .rows
        .extend(positions.clone().map(|p| DVec3::new(p.x, p.y, p.w)));
    let weights = std::mem::take(&mut scratch.weights);
    let solver = Solver::new(&scratch.rows, width, height, weights)?;
    let n = scratch.rows.len();
    let depth = solver.plane(positions.map(|p| p.z));
    let inv_w = solver.plane(std::iter::repeat_n(1.0, n));
    let attr_w = std::array::from_fn(|k| solver.plane((0..n).map(|i| attributes(i)[k])));
    let all_finite = [depth, inv_w]
        .iter()
        .chain(attr_w.iter())
        .all(|p| p.a.is_finite() && p.b.is_finite() && p.c.is_finite());
    scratch.weights = solver.into_buffer();
    all_finite.then_some(PolygonPlanes {
        depth,
        inv_w,
        attr_w,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A triangle at depth w = 2 filling part of a 100×50 image; its planes
    /// must reproduce an attribute linear in NDC exactly.
    #[test]
    fn triangle_planes_reproduce_vertex_values() {
        let w = 2.0;
        let ndc = [(-0.5, -0.5), (0.5, -0.25), (0.0, 0.75)];
        let pos: Vec<DVec4> = ndc
            .iter()
            .map(|&(x, y)| DVec4::new(x * w, y * w, 0.3 * w, w))
            .collect();
        let attr = [[1.0], [2.0], [4.0]];
        let mut s = PlaneScratch::default();
        let p = planes::<1>(pos.iter().copied(), |i| attr[i], 100, 50, &mut s).unwrap();
        for (i, &(x, y)) in ndc.iter().enumerate() {
            let (px, py) = ((x + 1.0) * 50.0, (1.0 - y) * 25.0);
            let inv_w = p.inv_w.at(px, py);
            assert!((inv_w - 0.5).abs() < 1e-14);
            assert!((p.depth.at(px, py) - 0.3).abs() < 1e-14);
            assert!((p.attr_w[0].at(px, py) / inv_w - attr[i][0]).abs() < 1e-13);
        }
    }

    #[test]
    fn edge_on_polygon_has_no_planes() {
        // All three vertices on the plane x = 0 through the eye.
        let pos = [
            DVec4::new(0.0, 0.0, 0.0, 1.0),
            DVec4::new(0.0, 1.0, 0.0, 2.0),
            DVec4::new(0.0, -1.0, 0.0, 3.0),
        ];
        let mut s = PlaneScratch::default();
        assert!(planes::<0>(pos.iter().copied(), |_| [], 10, 10, &mut s).is_none());
    }
}
