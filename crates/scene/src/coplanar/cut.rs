//! Larger coplanar faces cut into convex pieces around the smaller faces
//! lying on them, and the pieces added to their meshes.

use scanlux_geom::DVec3;

use super::{COPLANAR_DISTANCE_M, Flat, MAX_COPLANAR_PIECES, Overlaps, PlaneKey, padded};
use crate::mesh::Mesh;

/// Convex pieces to add: (mesh index, pieces' vertices, material).
pub(super) type Added = Vec<(usize, Vec<Vec<DVec3>>, u32)>;

/// Cuts each face of `found.cuts` around the faces it must leave
/// uncovered, marks it covered and counts what stays whole in
/// `found.partial`; returns the pieces, the faces cut and the pieces' count.
pub(super) fn cut_larger_faces(
    meshes: &[Mesh],
    faces: &[(PlaneKey, Flat)],
    found: &mut Overlaps,
) -> (Added, usize, usize) {
    // Cut each face around every face it must leave uncovered, in order.
    // Faces removed above take no part: the face that covers them is
    // compared with the rest itself. A face cut into pieces still cuts
    // others with its whole shape (each point keeps the least face, in the
    // order smaller area then later face, of those containing it).
    found.cuts.sort_unstable();
    let cuts = &found.cuts;
    let removed_here = found.covered.clone();
    let mut added: Added = Vec::new();
    let (mut cut_faces, mut pieces_added) = (0usize, 0usize);
    let mut k = 0;
    while k < cuts.len() {
        let face = cuts[k].0 as usize;
        let end = cuts[k..]
            .iter()
            .position(|c| c.0 as usize != face)
            .map_or(cuts.len(), |n| k + n);
        let f = &faces[face].1;
        if removed_here[f.mesh as usize][f.polygon as usize] {
            k = end;
            continue;
        }
        let cutters = end - k;
        let budget = MAX_COPLANAR_PIECES - pieces_added;
        let pieces = cut_face(meshes, faces, f, &cuts[k..end], &removed_here, budget);
        k = end;
        if pieces.len() > budget {
            found.partial += cutters;
            continue;
        }
        pieces_added += pieces.len();
        cut_faces += 1;
        found.covered[f.mesh as usize][f.polygon as usize] = true;
        added.push((f.mesh as usize, pieces, f.material));
    }
    (added, cut_faces, pieces_added)
}

/// The convex pieces of face `f` left by cutting it around each face of
/// `cuts` not in `removed`; stops once there are more than `budget`.
fn cut_face(
    meshes: &[Mesh],
    faces: &[(PlaneKey, Flat)],
    f: &Flat,
    cuts: &[(u32, u32)],
    removed: &[Vec<bool>],
    budget: usize,
) -> Vec<Vec<DVec3>> {
    let gone = |g: &Flat| removed[g.mesh as usize][g.polygon as usize];
    // In 3-D on the face's plane: each cutter is the intersection of the
    // half-spaces left of its edges (counter-clockwise about the face's
    // normal), and the pieces keep the face's vertices and winding.
    let vertices = |g: &Flat| -> Vec<DVec3> {
        let mesh = &meshes[g.mesh as usize];
        mesh.polygons[g.polygon as usize]
            .indices
            .iter()
            .map(|&i| mesh.positions[i as usize])
            .collect()
    };
    let own = vertices(f);
    let b = scanlux_geom::Bounds3::from_points(own.iter().copied());
    // Pieces thinner than COPLANAR_DISTANCE_M across the face go.
    let min_area = COPLANAR_DISTANCE_M * b.extent().max_element();
    let mut pieces = vec![own];
    let mut scratch = scanlux_geom::polygon::SubtractScratch::default();
    for &(_, around) in cuts {
        let cutter = &faces[around as usize].1;
        if gone(cutter) {
            continue;
        }
        let c = vertices(cutter);
        let spaces: Vec<(DVec3, DVec3)> = (0..c.len())
            .map(|i| (f.normal.cross(c[(i + 1) % c.len()] - c[i]), c[i]))
            .collect();
        // Only pieces whose bounds meet the cutter's are tested; the
        // others pass whole (a large face under many small ones).
        let cb = padded(scanlux_geom::Bounds3::from_points(c.iter().copied()));
        let mut next = Vec::with_capacity(pieces.len() + spaces.len());
        for piece in pieces {
            if !cb.overlaps(&scanlux_geom::Bounds3::from_points(piece.iter().copied())) {
                next.push(piece);
                continue;
            }
            scanlux_geom::polygon::subtract_convex(
                &piece,
                &spaces,
                min_area,
                &mut next,
                &mut scratch,
            );
        }
        pieces = next;
        if pieces.len() > budget {
            break;
        }
    }
    pieces
}

/// Appends each piece of `added` to its mesh as a new polygon with its own vertices.
pub(super) fn add_pieces(meshes: &mut [Mesh], added: Added) {
    for (m, pieces, material) in added {
        let mesh = &mut meshes[m];
        for piece in pieces {
            let start = mesh.positions.len() as u32;
            mesh.positions.extend_from_slice(&piece);
            mesh.polygons.push(crate::mesh::Polygon {
                indices: (start..start + piece.len() as u32).collect(),
                material,
            });
        }
    }
}
