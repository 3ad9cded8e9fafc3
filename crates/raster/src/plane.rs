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

use scanlux_geom::DVec3;

use crate::polygon::Vertex;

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

/// Planes stored per polygon in a flat buffer: depth `z/w`, then `1/w`,
/// then `attribute_k / w` for each attribute.
pub(crate) const DEPTH: usize = 0;
/// Index of the `1/w` plane within a polygon's planes.
pub(crate) const INV_W: usize = 1;
/// Index of the first attribute plane within a polygon's planes.
pub(crate) const FIRST_ATTRIBUTE: usize = 2;

/// Clip coordinates whose largest magnitude lies outside
/// `EXTREME_LOW..=EXTREME_HIGH` are rescaled before solving: the 3×3
/// determinant is a product of three coordinates, which overflows f64 beyond
/// about 1e102 and underflows below about 1e-102.
const EXTREME_HIGH: f64 = 1.0e100;
/// See [`EXTREME_HIGH`].
const EXTREME_LOW: f64 = 1.0e-100;

/// Largest `|a|·W + |b|·H + |c|` a plane may have on a `W`×`H` image. It
/// bounds every partial sum of an evaluation anywhere on the image
/// (`0 ≤ p_x ≤ W`, `0 ≤ p_y ≤ H`), with a factor 2 of margin for rounding,
/// so span values are always finite. Only polygons whose numbers overflow
/// exceed it (a vertex at `w ≈ 0` with `z` near `f64::MAX`, say); they are
/// dropped as singular.
const MAX_PLANE_BOUND: f64 = f64::MAX / 2.0;

/// Whether every plane stays finite over a `width`×`height` image (see
/// [`MAX_PLANE_BOUND`]); false for NaN.
fn bounded_on_image(planes: &[ScreenPlane], width: u32, height: u32) -> bool {
    let (w, h) = (f64::from(width), f64::from(height));
    planes
        .iter()
        .all(|p| p.a.abs() * w + p.b.abs() * h + p.c.abs() <= MAX_PLANE_BOUND)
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
    fn new(rows: &mut [DVec3], width: u32, height: u32, weights: Vec<DVec3>) -> Option<Self> {
        let mut weights = weights;
        weights.clear();
        // `f_i = k·r_i` is unchanged when row i and f_i are scaled alike, so
        // extreme coordinates are brought near 1 by a power of two (exact),
        // folded back into the weights below: no overflow in the cross
        // products for clip coordinates up to f64::MAX.
        let largest = rows
            .iter()
            .fold(0.0f64, |m, r| m.max(r.abs().max_element()));
        let scale = if (EXTREME_LOW..=EXTREME_HIGH).contains(&largest) {
            1.0
        } else if largest > 0.0 && largest.is_finite() {
            (2.0f64).powi(-(largest.log2().floor() as i32))
        } else {
            return None;
        };
        if scale != 1.0 {
            for r in &mut *rows {
                *r *= scale;
            }
        }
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
            for r in &*rows {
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
        if scale != 1.0 {
            for w in &mut weights {
                *w *= scale;
            }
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

/// Appends the planes of a polygon (see [`DEPTH`], [`INV_W`],
/// [`FIRST_ATTRIBUTE`]) given its unclipped clip-space positions and
/// per-vertex attributes to `out`; false (and `out` unchanged) when the
/// polygon is seen edge-on or its numbers overflow (a plane not bounded on
/// the image, see [`MAX_PLANE_BOUND`]).
pub(crate) fn push_planes<const N: usize>(
    vertices: &[Vertex<N>],
    width: u32,
    height: u32,
    scratch: &mut PlaneScratch,
    out: &mut Vec<ScreenPlane>,
) -> bool {
    if let [v0, v1, v2] = vertices
        && push_triangle_planes([v0, v1, v2], width, height, out)
    {
        return true;
    }
    // Larger polygons, and triangles whose direct solve failed (extreme
    // magnitudes get rescaled there; truly singular ones fail again).
    scratch.rows.clear();
    scratch.rows.extend(
        vertices
            .iter()
            .map(|v| DVec3::new(v.clip.x, v.clip.y, v.clip.w)),
    );
    let weights = std::mem::take(&mut scratch.weights);
    let Some(solver) = Solver::new(&mut scratch.rows, width, height, weights) else {
        return false;
    };
    let before = out.len();
    out.push(solver.plane(vertices.iter().map(|v| v.clip.z)));
    out.push(solver.plane(std::iter::repeat_n(1.0, vertices.len())));
    for k in 0..N {
        out.push(solver.plane(vertices.iter().map(|v| v.attributes[k])));
    }
    let bounded = bounded_on_image(&out[before..], width, height);
    scratch.weights = solver.into_buffer();
    if !bounded {
        out.truncate(before);
    }
    bounded
}

/// The triangle case of [`push_planes`] without scratch buffers: Cramer's
/// rule with the pixel-space conversion folded into the three vertex
/// weights, so each plane is `Σ_i f_i·W_i`. False (and `out` unchanged)
/// when the determinant is zero or not finite, or a plane is not bounded
/// on the image.
fn push_triangle_planes<const N: usize>(
    v: [&Vertex<N>; 3],
    width: u32,
    height: u32,
    out: &mut Vec<ScreenPlane>,
) -> bool {
    let row = |v: &Vertex<N>| DVec3::new(v.clip.x, v.clip.y, v.clip.w);
    let (r0, r1, r2) = (row(v[0]), row(v[1]), row(v[2]));
    let c0 = r1.cross(r2);
    let det = r0.dot(c0);
    if det == 0.0 || !det.is_finite() {
        return false;
    }
    let inv = 1.0 / det;
    let (sx, sy) = (2.0 / f64::from(width), -2.0 / f64::from(height));
    // k = Σ f_i·w_i; a = k.x·sx, b = k.y·sy, c = k.z − k.x + k.y.
    let fold = |w: DVec3| {
        let w = w * inv;
        DVec3::new(w.x * sx, w.y * sy, w.z - w.x + w.y)
    };
    let weights = [fold(c0), fold(r2.cross(r0)), fold(r0.cross(r1))];
    let plane = |f: [f64; 3]| {
        let k = weights[0] * f[0] + weights[1] * f[1] + weights[2] * f[2];
        ScreenPlane {
            a: k.x,
            b: k.y,
            c: k.z,
        }
    };
    let before = out.len();
    out.push(plane([v[0].clip.z, v[1].clip.z, v[2].clip.z]));
    out.push(plane([1.0; 3]));
    for k in 0..N {
        out.push(plane([
            v[0].attributes[k],
            v[1].attributes[k],
            v[2].attributes[k],
        ]));
    }
    if bounded_on_image(&out[before..], width, height) {
        true
    } else {
        out.truncate(before);
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scanlux_geom::DVec4;

    /// A triangle at depth w = 2 filling part of a 100×50 image; its planes
    /// must reproduce an attribute linear in NDC exactly.
    #[test]
    fn triangle_planes_reproduce_vertex_values() {
        let w = 2.0;
        let ndc = [(-0.5, -0.5), (0.5, -0.25), (0.0, 0.75)];
        let attr = [1.0, 2.0, 4.0];
        let verts: Vec<Vertex<1>> = ndc
            .iter()
            .zip(attr)
            .map(|(&(x, y), a)| Vertex::new(DVec4::new(x * w, y * w, 0.3 * w, w), [a]))
            .collect();
        for scale in [1.0, 1.0e300, 1.0e-300] {
            let scaled: Vec<Vertex<1>> = verts
                .iter()
                .map(|v| Vertex::new(v.clip * scale, v.attributes))
                .collect();
            let mut s = PlaneScratch::default();
            let mut p = Vec::new();
            assert!(push_planes(&scaled, 100, 50, &mut s, &mut p));
            for (i, &(x, y)) in ndc.iter().enumerate() {
                let (px, py) = ((x + 1.0) * 50.0, (1.0 - y) * 25.0);
                let inv_w = p[INV_W].at(px, py) * scale;
                assert!((inv_w - 0.5).abs() < 1e-14, "scale {scale}");
                assert!((p[DEPTH].at(px, py) - 0.3).abs() < 1e-14, "scale {scale}");
                let a = p[FIRST_ATTRIBUTE].at(px, py) * scale / inv_w;
                assert!((a - attr[i]).abs() < 1e-13, "scale {scale}");
            }
        }
    }

    #[test]
    fn edge_on_polygon_has_no_planes() {
        // All three vertices on the plane x = 0 through the eye.
        let pos: Vec<Vertex<0>> = [
            DVec4::new(0.0, 0.0, 0.0, 1.0),
            DVec4::new(0.0, 1.0, 0.0, 2.0),
            DVec4::new(0.0, -1.0, 0.0, 3.0),
        ]
        .map(|c| Vertex::new(c, []))
        .to_vec();
        let mut s = PlaneScratch::default();
        let mut out = Vec::new();
        assert!(!push_planes(&pos, 10, 10, &mut s, &mut out));
        assert!(out.is_empty());
    }
}
