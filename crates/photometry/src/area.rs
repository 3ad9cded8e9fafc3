//! Lambertian planar polygon (area) sources: Lambert's formula after
//! horizon clipping.
//!
//! For a polygon of uniform luminance Ls (cd/m²) and a receiver at P with
//! unit normal n, with qᵢ = Vᵢ − P of the polygon clipped to the receiver's
//! front half-space n·(X − P) ≥ 0:
//!
//! ```text
//! E = −(Ls/2) · Σᵢ γᵢ·(n·ĉᵢ),  γᵢ = atan2(|qᵢ × qᵢ₊₁|, qᵢ·qᵢ₊₁),  ĉᵢ = unit(qᵢ × qᵢ₊₁)
//! ```
//!
//! The sign convention: a polygon wound counter-clockwise as seen from P
//! gives a positive E (the raw sum is negative for it). The clipping is done
//! on the fly edge by edge (no allocation): an edge leaving the half-space
//! ends at its crossing point, and the horizon edge from each exit point to
//! the next entry point is added, exactly as Sutherland–Hodgman would emit
//! it, so the formula also holds for non-convex pieces.

use scanlux_geom::{CONVEXITY_TOLERANCE, DVec3, PLANARITY_TOLERANCE, Plane, polygon};

use crate::error::{PhotometryError, check_finite_vec, check_non_negative};

/// A uniform Lambertian planar convex polygon, emitting on its front side
/// (vertices counter-clockwise seen from the lit side).
#[derive(Debug, Clone, PartialEq)]
pub struct AreaSource {
    vertices: Vec<DVec3>,
    plane: Plane,
    luminance: f64,
    area: f64,
}

impl AreaSource {
    /// A polygon source from `vertices` (m; at least three, planar, convex,
    /// counter-clockwise seen from the lit side) with luminance
    /// `luminance_cd_m2` (cd/m²).
    pub fn new(vertices: Vec<DVec3>, luminance_cd_m2: f64) -> Result<Self, PhotometryError> {
        let luminance = check_non_negative("area source luminance (cd/m²)", luminance_cd_m2)?;
        if vertices.len() < 3 {
            return Err(PhotometryError::TooFewVertices {
                count: vertices.len(),
            });
        }
        for (i, &v) in vertices.iter().enumerate() {
            check_finite_vec(&format!("area source vertex {i}"), v)?;
        }
        let plane = Plane::from_polygon(&vertices).ok_or(PhotometryError::ZeroArea)?;
        // The same planarity and convexity rules as every other polygon of a
        // scene (scanlux-geom's), reported with the offending vertex.
        let tolerance = PLANARITY_TOLERANCE * scanlux_geom::diameter(&vertices);
        let average = vertices.iter().copied().sum::<DVec3>() / vertices.len() as f64;
        for (i, &v) in vertices.iter().enumerate() {
            let distance = plane.normal.dot(v - average).abs();
            if distance > tolerance {
                return Err(PhotometryError::NonPlanar {
                    index: i,
                    distance,
                    tolerance,
                });
            }
        }
        if !scanlux_geom::is_convex(&vertices, plane.normal) {
            // The first clockwise turn, or vertex 0 for an outline that
            // turns only one way but more than once around (a pentagram).
            let m = vertices.len();
            let index = (0..m)
                .find(|&i| {
                    let (a, b, c) = (vertices[i], vertices[(i + 1) % m], vertices[(i + 2) % m]);
                    let (e1, e2) = (b - a, c - b);
                    e1.cross(e2).dot(plane.normal)
                        < -CONVEXITY_TOLERANCE * e1.length() * e2.length()
                })
                .map_or(0, |i| (i + 1) % m);
            return Err(PhotometryError::NonConvex { index });
        }
        let area = polygon::area(&vertices);
        Ok(Self {
            vertices,
            plane,
            luminance,
            area,
        })
    }

    /// The vertices (m), as given.
    pub fn vertices(&self) -> &[DVec3] {
        &self.vertices
    }

    /// The polygon's plane; its normal points to the lit side.
    pub fn plane(&self) -> Plane {
        self.plane
    }

    /// Luminance, cd/m².
    pub fn luminance(&self) -> f64 {
        self.luminance
    }

    /// Area, m².
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Flux in lm: π·Ls·A (one-sided Lambertian emitter).
    pub fn flux(&self) -> f64 {
        std::f64::consts::PI * self.luminance * self.area
    }

    /// Illuminance in lux at `p` (unit normal `n`), unoccluded. Zero when P
    /// is in the source's plane or behind it (the source emits on its front
    /// side only).
    #[inline]
    pub fn illuminance(&self, p: DVec3, n: DVec3) -> f64 {
        let height = self.plane.signed_distance_from(self.vertices[0], p);
        if height.is_nan() || height <= 0.0 {
            return 0.0;
        }
        polygon_illuminance_signed(&self.vertices, p, n, self.luminance).max(0.0)
    }
}

/// Lambert's formula over `vertices` after horizon clipping, WITHOUT the
/// absolute value: positive (lux) when the polygon runs counter-clockwise
/// as seen from `p`, negative when clockwise. Signed pieces (a source minus
/// the shadows of its occluders, each piece wound accordingly) can be
/// summed. `n` is the receiver's unit normal; fewer than three vertices give
/// 0. Degenerate edges (coincident points, or P on an edge's line) add 0.
///
/// Each edge's cross product is formed as qᵢ × eᵢ with the edge vector
/// eᵢ = Vᵢ₊₁ − Vᵢ taken from the vertices themselves, not as qᵢ × qᵢ₊₁: the
/// latter cancels when the edge subtends a small angle (a far or small
/// source, a sliver left by the horizon clip), and Lambert's sum then
/// cancels again.
pub fn polygon_illuminance_signed(vertices: &[DVec3], p: DVec3, n: DVec3, luminance: f64) -> f64 {
    let m = vertices.len();
    if m < 3 {
        return 0.0;
    }
    let mut sum = 0.0;
    let mut prev_v = vertices[m - 1];
    let mut prev_q = prev_v - p;
    let mut prev_d = n.dot(prev_q);
    // The pending exit point of the horizon clip, and the first entry if it
    // came before any exit.
    let mut exit: Option<Crossing> = None;
    let mut first_entry: Option<Crossing> = None;
    for &v in vertices {
        let q = v - p;
        let d = n.dot(q);
        let e = v - prev_v;
        match (prev_d >= 0.0, d >= 0.0) {
            (true, true) => sum += edge_term(prev_q.cross(e), prev_q.dot(q), n),
            (true, false) => {
                // Leaving: x = a + t·e, t measured from the vertex in front.
                let t = prev_d / (prev_d - d);
                let offset = e * t;
                let x = prev_q + offset;
                sum += edge_term(prev_q.cross(e) * t, prev_q.dot(x), n);
                exit = Some(Crossing {
                    point: x,
                    base: prev_v,
                    offset,
                });
            }
            (false, true) => {
                // Entering: y = b − s·e, s measured from the vertex in front.
                let s = d / (d - prev_d);
                let offset = e * -s;
                let y = q + offset;
                sum += edge_term(q.cross(e) * s, y.dot(q), n);
                let entry = Crossing {
                    point: y,
                    base: v,
                    offset,
                };
                match exit.take() {
                    Some(x) => sum += horizon_term(&x, &entry, n),
                    None => first_entry = Some(entry),
                }
            }
            (false, false) => {}
        }
        prev_v = v;
        prev_q = q;
        prev_d = d;
    }
    if let (Some(x), Some(y)) = (exit, first_entry) {
        sum += horizon_term(&x, &y, n);
    }
    -0.5 * luminance * sum
}

/// Where an edge crosses the receiver's horizon: `point` (relative to P)
/// is `base` (the edge's vertex in front, absolute) plus `offset` along
/// the edge.
struct Crossing {
    point: DVec3,
    base: DVec3,
    offset: DVec3,
}

/// The edge along the horizon from exit `x` to entry `y`, its direction
/// taken from vertex differences and offsets measured from the vertices in
/// front: y − x = (y.base − x.base) + y.offset − x.offset, which cancels
/// nothing when a single vertex is in front (a sliver).
#[inline]
fn horizon_term(x: &Crossing, y: &Crossing, n: DVec3) -> f64 {
    let chord = (y.base - x.base) + y.offset - x.offset;
    edge_term(x.point.cross(chord), x.point.dot(y.point), n)
}

/// γ·(n·ĉ) for an edge with cross product `c` = a × b and dot product
/// `dot` = a·b of its end points seen from the receiver.
#[inline]
fn edge_term(c: DVec3, dot: f64, n: DVec3) -> f64 {
    let len = c.length();
    if len > 0.0 {
        len.atan2(dot) * n.dot(c) / len
    } else {
        0.0
    }
}
