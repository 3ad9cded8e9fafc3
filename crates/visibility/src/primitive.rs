//! Convex primitives: the scene's faces, split where they are not convex.
//!
//! Every query in the crate works on convex planar polygons, so a concave or
//! non-planar face is split into triangles by ear clipping when the
//! [`Occluders`](crate::Occluders) are built. The split is exact (the pieces
//! tile the face), and pieces keep their face id, so "ignore the receiver's
//! own face" ignores all of them. Degenerate faces (fewer than three
//! vertices, zero area, non-finite coordinates) block nothing and get no
//! primitive.

use scanlux_geom::{Bounds3, DVec2, DVec3, polygon};

/// One convex planar polygon of the occluder set: a view into
/// [`Primitives`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Primitive<'a> {
    /// Vertices, counter-clockwise about `normal`.
    pub vertices: &'a [DVec3],
    /// Unit normal (Newell).
    pub normal: DVec3,
    /// Index of the face this piece came from.
    pub face: u32,
}

impl Primitive<'_> {
    /// Signed distance of `p` from the primitive's plane (metres).
    #[inline]
    pub fn distance(&self, p: DVec3) -> f64 {
        self.normal.dot(p - self.vertices[0])
    }
}

/// Where one primitive's data lives.
#[derive(Clone, Copy, Debug)]
struct Record {
    normal: DVec3,
    start: u32,
    len: u32,
    face: u32,
}

/// All primitives, stored flat: one vertex array, records in BVH leaf order
/// so that a leaf's primitives and their vertices are contiguous in memory.
#[derive(Clone, Debug, Default)]
pub(crate) struct Primitives {
    records: Vec<Record>,
    vertices: Vec<DVec3>,
}

impl Primitives {
    /// Primitive `i`.
    #[inline]
    pub fn get(&self, i: u32) -> Primitive<'_> {
        let r = &self.records[i as usize];
        Primitive {
            vertices: &self.vertices[r.start as usize..(r.start + r.len) as usize],
            normal: r.normal,
            face: r.face,
        }
    }

    /// Number of primitives.
    pub fn len(&self) -> usize {
        self.records.len()
    }

    /// True when there is no primitive.
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// Adds a convex planar piece of face `face` (ignored when degenerate).
    pub fn push(&mut self, vertices: &[DVec3], face: u32) {
        let Some(normal) = polygon::unit_normal(vertices) else {
            return;
        };
        self.records.push(Record {
            normal,
            start: self.vertices.len() as u32,
            len: vertices.len() as u32,
            face,
        });
        self.vertices.extend_from_slice(vertices);
    }

    /// Bounding box of primitive `i`.
    pub fn bounds(&self, i: u32) -> Bounds3 {
        Bounds3::from_points(self.get(i).vertices.iter().copied())
    }

    /// The same primitives in the order `order` (a permutation).
    pub fn reordered(&self, order: &[u32]) -> Self {
        let mut out = Self::default();
        for &i in order {
            let p = self.get(i);
            out.push(p.vertices, p.face);
        }
        out
    }
}

/// Splits a face into convex planar pieces (itself when already convex and
/// planar within `tol` metres); none when degenerate.
pub(crate) fn convex_pieces(vertices: &[DVec3], tol: f64) -> Vec<Vec<DVec3>> {
    let vertices = without_repeats(vertices);
    if vertices.len() < 3 || vertices.iter().any(|v| !v.is_finite()) {
        return Vec::new();
    }
    let Some(normal) = polygon::unit_normal(&vertices) else {
        return Vec::new();
    };
    if is_convex_and_planar(&vertices, normal, tol) {
        return vec![vertices];
    }
    ear_clip(&vertices, normal)
        .into_iter()
        .filter(|tri| polygon::unit_normal(tri).is_some())
        .map(|tri| tri.to_vec())
        .collect()
}

/// The polygon without consecutive duplicate vertices (including last = first).
fn without_repeats(vertices: &[DVec3]) -> Vec<DVec3> {
    let mut out: Vec<DVec3> = Vec::with_capacity(vertices.len());
    for &v in vertices {
        if out.last() != Some(&v) {
            out.push(v);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    out
}

/// True when every vertex lies on the polygon's plane within `tol` and every
/// corner turns the same way as `normal` (collinear corners allowed).
fn is_convex_and_planar(vertices: &[DVec3], normal: DVec3, tol: f64) -> bool {
    let n = vertices.len();
    let origin = vertices[0];
    if vertices.iter().any(|&v| normal.dot(v - origin).abs() > tol) {
        return false;
    }
    for i in 0..n {
        let (a, b, c) = (vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]);
        let e1 = b - a;
        let e2 = c - b;
        let turn = normal.dot(e1.cross(e2));
        if turn < -tol * (e1.length() + e2.length()) {
            return false;
        }
    }
    true
}

/// Ear clipping of a simple polygon in the plane perpendicular to `normal`
/// (vertices counter-clockwise about it). Returns triangles with the same
/// orientation. O(n²), fine for the face sizes scenes have.
fn ear_clip(vertices: &[DVec3], normal: DVec3) -> Vec<[DVec3; 3]> {
    // 2-D frame in the plane; counter-clockwise about `normal` stays CCW.
    let u = normal.any_orthonormal_vector();
    let w = normal.cross(u);
    let origin = vertices[0];
    let pts: Vec<DVec2> = vertices
        .iter()
        .map(|&v| DVec2::new(u.dot(v - origin), w.dot(v - origin)))
        .collect();
    let cross = |a: DVec2, b: DVec2, c: DVec2| (b - a).perp_dot(c - a);
    let mut idx: Vec<usize> = (0..vertices.len()).collect();
    let mut out = Vec::with_capacity(vertices.len().saturating_sub(2));
    let mut guard = 0;
    while idx.len() > 3 && guard < 4 * vertices.len() * vertices.len() {
        guard += 1;
        let m = idx.len();
        let mut clipped = false;
        for k in 0..m {
            let (ia, ib, ic) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            let (a, b, c) = (pts[ia], pts[ib], pts[ic]);
            if cross(a, b, c) <= 0.0 {
                continue; // reflex or flat corner: not an ear
            }
            let contains_other = idx.iter().any(|&j| {
                j != ia
                    && j != ib
                    && j != ic
                    && cross(a, b, pts[j]) >= 0.0
                    && cross(b, c, pts[j]) >= 0.0
                    && cross(c, a, pts[j]) >= 0.0
            });
            if !contains_other {
                out.push([vertices[ia], vertices[ib], vertices[ic]]);
                idx.remove(k);
                clipped = true;
                break;
            }
        }
        if !clipped {
            // Self-intersecting or degenerate input: fall back to a fan of
            // what is left (keeps every remaining vertex).
            break;
        }
    }
    for k in 1..idx.len().saturating_sub(1) {
        out.push([vertices[idx[0]], vertices[idx[k]], vertices[idx[k + 1]]]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concave_l_shape_is_split_into_triangles_of_equal_total_area() {
        let l = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(1.0, 2.0, 0.0),
            DVec3::new(0.0, 2.0, 0.0),
        ];
        let pieces = convex_pieces(&l, 1e-12);
        assert_eq!(pieces.len(), 4);
        let total: f64 = pieces.iter().map(|p| polygon::area(p)).sum();
        assert!((total - 3.0).abs() < 1e-12);
        assert!(
            pieces
                .iter()
                .all(|p| polygon::unit_normal(p) == Some(DVec3::Z))
        );
    }

    #[test]
    fn convex_face_stays_whole_and_degenerate_face_vanishes() {
        let sq = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        assert_eq!(convex_pieces(&sq, 1e-12).len(), 1);
        let line = [DVec3::ZERO, DVec3::X, 2.0 * DVec3::X];
        assert!(convex_pieces(&line, 1e-12).is_empty());
        assert!(convex_pieces(&sq[..2], 1e-12).is_empty());
    }
}
