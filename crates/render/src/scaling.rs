//! Faces split into coplanar pieces: the polygon-count sweep of
//! `scanlux bench --scaling` renders the same surfaces, under the same
//! lights, to the same image, with ×4, ×16, ×64 as many polygons.
//!
//! One level splits
//! - a triangle (a, b, c) 1→4 at its edge midpoints m_ab, m_bc, m_ca into
//!   (a, m_ab, m_ca), (m_ab, b, m_bc), (m_ca, m_bc, c), (m_ab, m_bc, m_ca);
//! - a quadrilateral (a, b, c, d) 1→4 along the two lines that join the
//!   midpoints of opposite edges, which cross at o = (m_ab + m_cd)/2, into
//!   (a, m_ab, o, m_da), (m_ab, b, m_bc, o), (o, m_bc, c, m_cd),
//!   (m_da, o, m_cd, d); each piece is the face cut by two lines through o,
//!   so it is convex when the face is;
//! - a convex polygon with n ≥ 5 vertices into the 2n triangles
//!   (g, m_{i−1,i}, v_i) and (g, v_i, m_{i,i+1}) about its vertex mean g
//!   (so such a face gives 2n pieces, then ×4 per further level).
//!
//! Pieces keep the winding of their face, and each piece's [`Surface`]
//! keeps its face's plane (normal and offset, bit for bit) and reflectance,
//! so exact shading of a point on a piece is that of the same point on the
//! face.
//!
//! **Conforming edges.** Every level puts on every edge (a, b) its midpoint
//! (a + b)·½, which is the same bits whichever side computes it (IEEE
//! addition commutes and halving is exact). So faces that shared an edge
//! vertex for vertex before splitting still do after it, and pieces of one
//! face meet edge to edge: the split adds no T-junction, and the Gouraud
//! subdivision's crack-free matching ([`crate::subdivide`]) holds as for the
//! input mesh.

use scanlux_geom::DVec3;

use crate::shading::Surface;

/// A split scene: the pieces and the face each came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Split {
    /// The pieces, face by face in input order, each face's pieces in a
    /// fixed order.
    pub surfaces: Vec<Surface>,
    /// For each piece, the index of the input surface it is part of.
    pub parent: Vec<u32>,
}

/// The midpoint of an edge, the same bits from either end.
fn mid(a: DVec3, b: DVec3) -> DVec3 {
    (a + b) * 0.5
}

/// One level of splitting of a convex polygon (see the module docs).
fn split_once(v: &[DVec3]) -> Vec<Vec<DVec3>> {
    match *v {
        [a, b, c] => {
            let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
            vec![
                vec![a, ab, ca],
                vec![ab, b, bc],
                vec![ca, bc, c],
                vec![ab, bc, ca],
            ]
        }
        [a, b, c, d] => {
            let (ab, bc, cd, da) = (mid(a, b), mid(b, c), mid(c, d), mid(d, a));
            let o = mid(ab, cd);
            vec![
                vec![a, ab, o, da],
                vec![ab, b, bc, o],
                vec![o, bc, c, cd],
                vec![da, o, cd, d],
            ]
        }
        _ => {
            let n = v.len();
            let g = v.iter().copied().sum::<DVec3>() / n as f64;
            let mut out = Vec::with_capacity(2 * n);
            for i in 0..n {
                let (prev, next) = (v[(i + n - 1) % n], v[(i + 1) % n]);
                out.push(vec![g, mid(prev, v[i]), v[i]]);
                out.push(vec![g, v[i], mid(v[i], next)]);
            }
            out
        }
    }
}

/// The pieces of a convex polygon after `levels` levels of splitting
/// (`levels` = 0: the polygon itself). A triangle or quadrilateral gives
/// 4^levels pieces.
pub(crate) fn split_polygon(vertices: &[DVec3], levels: u32) -> Vec<Vec<DVec3>> {
    let mut pieces = vec![vertices.to_vec()];
    for _ in 0..levels {
        pieces = pieces.iter().flat_map(|p| split_once(p)).collect();
    }
    pieces
}

/// Every surface split `levels` levels deep, keeping its plane and
/// reflectance; pieces of a face are consecutive, faces in input order.
pub(crate) fn split_surfaces(surfaces: &[Surface], levels: u32) -> Split {
    let mut out = Split {
        surfaces: Vec::new(),
        parent: Vec::new(),
    };
    for (f, s) in surfaces.iter().enumerate() {
        for piece in split_polygon(&s.vertices, levels) {
            out.surfaces.push(Surface {
                vertices: piece,
                plane: s.plane,
                rho: s.rho,
                texture: s.texture.clone(),
            });
            out.parent.push(f as u32);
        }
    }
    out
}

#[cfg(test)]
mod tests;
