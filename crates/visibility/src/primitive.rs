//! Convex primitives: the scene's faces, split where they are not convex.
//!
//! Every query in the crate works on convex planar polygons, so a concave or
//! non-planar face is split into triangles by ear clipping when the
//! [`Occluders`](crate::Occluders) are built. Planarity (within
//! [`scanlux_geom::PLANARITY_TOLERANCE`] × the face's diameter), convexity
//! and the triangulation are `scanlux_geom::triangulate`'s, shared with the
//! scene, so every face the scene keeps whole is kept whole here too. The split is exact (the pieces
//! tile the face), and pieces keep their face id, so "ignore the receiver's
//! own face" ignores all of them. Degenerate faces (fewer than three
//! vertices, zero area, non-finite coordinates) block nothing and get no
//! primitive.

use scanlux_geom::{Bounds3, DVec3, ear_clip, is_convex, is_planar, polygon};

/// One convex planar polygon of the occluder set: a view into
/// [`Primitives`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Primitive<'a> {
    /// Vertices, counter-clockwise about `normal`.
    pub vertices: &'a [DVec3],
    /// Unit normal (Newell).
    pub normal: DVec3,
    /// The faces this piece covers parts of, ascending: one, or several
    /// coplanar ones whose pieces were merged ([`crate::merge`]).
    pub faces: &'a [u32],
}

impl Primitive<'_> {
    /// Signed distance of `p` from the primitive's plane (metres).
    #[inline]
    pub fn distance(&self, p: DVec3) -> f64 {
        self.normal.dot(p - self.vertices[0])
    }

    /// Whether the piece covers part of face `face`.
    #[inline]
    pub fn of_face(&self, face: u32) -> bool {
        self.faces.contains(&face)
    }
}

/// Where one primitive's data lives.
#[derive(Clone, Copy, Debug)]
struct Record {
    normal: DVec3,
    start: u32,
    len: u32,
    /// Range of [`Primitives::faces`].
    faces_start: u32,
    faces_len: u32,
}

/// All primitives, stored flat: one vertex array, records in BVH leaf order
/// so that a leaf's primitives and their vertices are contiguous in memory.
#[derive(Clone, Debug, Default)]
pub(crate) struct Primitives {
    records: Vec<Record>,
    vertices: Vec<DVec3>,
    /// Vertex averages ([`polygon::centroid`]), apart from the records:
    /// only an area shadow's cone orientation reads them, so the records
    /// every candidate test reads stay small.
    centroids: Vec<DVec3>,
    /// Every record's face ids, one run after another.
    faces: Vec<u32>,
}

impl Primitives {
    /// Primitive `i`.
    #[inline]
    pub fn get(&self, i: u32) -> Primitive<'_> {
        let r = &self.records[i as usize];
        Primitive {
            vertices: &self.vertices[r.start as usize..(r.start + r.len) as usize],
            normal: r.normal,
            faces: &self.faces[r.faces_start as usize..(r.faces_start + r.faces_len) as usize],
        }
    }

    /// The vertex average of primitive `i` (metres): a point inside it.
    #[inline]
    pub fn centroid(&self, i: u32) -> DVec3 {
        self.centroids[i as usize]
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
        self.push_covering(vertices, &[face]);
    }

    /// Adds a convex planar piece covering parts of `faces` (ascending;
    /// ignored when degenerate).
    pub fn push_covering(&mut self, vertices: &[DVec3], faces: &[u32]) {
        let Some(normal) = polygon::unit_normal(vertices) else {
            return;
        };
        self.records.push(Record {
            normal,
            start: self.vertices.len() as u32,
            len: vertices.len() as u32,
            faces_start: self.faces.len() as u32,
            faces_len: faces.len() as u32,
        });
        self.vertices.extend_from_slice(vertices);
        self.centroids.push(polygon::centroid(vertices));
        self.faces.extend_from_slice(faces);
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
            out.push_covering(p.vertices, p.faces);
        }
        out
    }
}

/// Splits a face into convex planar pieces: itself when already planar and
/// convex by [`scanlux_geom::is_planar`] and [`scanlux_geom::is_convex`], else
/// the triangles of [`scanlux_geom::ear_clip`] — the same tests, tolerances
/// and triangulation the scene uses, so a face casts its shadow from exactly
/// the pieces that are drawn. None when degenerate.
pub(crate) fn convex_pieces(vertices: &[DVec3]) -> Vec<Vec<DVec3>> {
    let vertices = without_repeats(vertices);
    if vertices.len() < 3 || vertices.iter().any(|v| !v.is_finite()) {
        return Vec::new();
    }
    let Some(normal) = polygon::unit_normal(&vertices) else {
        return Vec::new();
    };
    if is_planar(&vertices, normal) && is_convex(&vertices, normal) {
        return vec![vertices];
    }
    ear_clip(&vertices, normal)
        .into_iter()
        .map(|t| t.map(|i| vertices[i]))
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
        let pieces = convex_pieces(&l);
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
        assert_eq!(convex_pieces(&sq).len(), 1);
        let line = [DVec3::ZERO, DVec3::X, 2.0 * DVec3::X];
        assert!(convex_pieces(&line).is_empty());
        assert!(convex_pieces(&sq[..2]).is_empty());
    }

    #[test]
    fn slightly_warped_face_kept_by_the_scene_is_kept_whole() {
        // One corner lifted by 1e-7 of the diameter: planar for the scene
        // (within 1e-6 × diameter), so it must not be re-split here; lifted by
        // 1e-5 it is non-planar for both and split into two triangles.
        let d = 2f64.sqrt();
        let quad = |lift: f64| {
            [
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(1.0, 1.0, lift * d),
                DVec3::new(0.0, 1.0, 0.0),
            ]
        };
        assert!(scanlux_geom::is_planar(&quad(1e-7), DVec3::Z));
        assert_eq!(convex_pieces(&quad(1e-7)).len(), 1);
        assert_eq!(convex_pieces(&quad(1e-5)).len(), 2);
    }
}
