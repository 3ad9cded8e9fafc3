//! Coplanar neighbours merged into one occluder.
//!
//! Exported meshes are triangles: a desk top's face is two of them, a
//! floor may be a grid of hundreds, a scene file may split a face further.
//! Each convex piece casts its own shadow, and an area query cuts the source
//! along every piece's edges, shared ones included. So before the BVH is
//! built, two pieces that share an edge (the same two vertices, bit for
//! bit, in opposite order), lie in one plane (every vertex of each within
//! [`MERGE_PLANE_REL`] × the scene scale of the other's plane) and whose
//! union is convex are replaced by that union, repeatedly, up to
//! [`MERGE_MAX_VERTICES`] vertices. The union is the same point set, so the
//! same rays are blocked; vertices the merge leaves on a straight edge are
//! dropped ([`STRAIGHT_TURN_REL`]).
//!
//! A merged piece remembers every face it covers, so "ignore the receiver's
//! face" still ignores it for a receiver on any of them (a receiver in its
//! plane is ignored by every query anyway). Points are tested for lying on
//! a face against the face's own pieces, not the merged ones.

use rustc_hash::FxHashMap;
use scanlux_geom::DVec3;

use crate::primitive::Primitives;
use crate::tolerance::COINCIDENCE_REL;

/// Two pieces are coplanar when every vertex of each lies within this
/// fraction of the scene scale of the other's plane: a thousandth of the
/// coincidence tolerance ([`COINCIDENCE_REL`]), so the union is flat far
/// below what any query resolves, while the two halves of a planar quad
/// (rounding, ~1e-16) always qualify.
pub const MERGE_PLANE_REL: f64 = 1e-3 * COINCIDENCE_REL;

/// A merged piece has at most this many vertices: each is a half-space of
/// its shadow, so a long outline costs every query that meets it.
pub const MERGE_MAX_VERTICES: usize = 16;

/// Scenes with more convex pieces than this are not merged: while it runs
/// the merge holds about 400 bytes per triangle (its ring, normal and face
/// list, ~190 bytes, and three edge-map entries of 48-byte keys, ~200), so
/// about 400 MB here, and a file at the loader's face limit (2²² faces)
/// would add 1.6 GB at load.
pub const MERGE_MAX_PIECES: usize = 1 << 20;

/// A vertex whose turn (|e1 × e2| against |e1|·|e2|) is below this is on a
/// straight edge of the union and is dropped; a turn below minus this is
/// concave and stops the merge. 1e-12 is far above the rounding of
/// vertices shared bit for bit (~1e-16) and moves an edge by at most that
/// fraction of its length.
pub const STRAIGHT_TURN_REL: f64 = 1e-12;

/// An edge's key: its two endpoints, bit for bit, in order.
type EdgeKey = [u64; 6];

fn key(a: DVec3, b: DVec3) -> EdgeKey {
    [
        a.x.to_bits(),
        a.y.to_bits(),
        a.z.to_bits(),
        b.x.to_bits(),
        b.y.to_bits(),
        b.z.to_bits(),
    ]
}

/// One piece while merging.
struct Piece {
    vertices: Vec<DVec3>,
    normal: DVec3,
    faces: Vec<u32>,
    alive: bool,
}

/// The pieces of `prims` with coplanar neighbours merged (see the module
/// docs); `scale` is the scene's coordinate scale (metres). Deterministic:
/// pieces are visited in order and each absorbs its neighbours, first edge
/// first, until none fits. More than [`MERGE_MAX_PIECES`] pieces are
/// returned as they are.
pub(crate) fn coplanar_neighbours(prims: &Primitives, scale: f64) -> Primitives {
    if prims.len() > MERGE_MAX_PIECES {
        return prims.clone();
    }
    let plane_tol = MERGE_PLANE_REL * scale;
    let mut pieces: Vec<Piece> = (0..prims.len() as u32)
        .map(|i| {
            let p = prims.get(i);
            Piece {
                vertices: p.vertices.to_vec(),
                normal: p.normal,
                faces: p.faces.to_vec(),
                alive: true,
            }
        })
        .collect();
    let mut edges: FxHashMap<EdgeKey, u32> = FxHashMap::default();
    for (i, p) in pieces.iter().enumerate() {
        insert_edges(&mut edges, &p.vertices, i as u32);
    }
    for i in 0..pieces.len() {
        if !pieces[i].alive {
            continue; // absorbed by an earlier piece
        }
        'grow: loop {
            let n = pieces[i].vertices.len();
            for k in 0..n {
                let (a, b) = (pieces[i].vertices[k], pieces[i].vertices[(k + 1) % n]);
                let Some(&j) = edges.get(&key(b, a)) else {
                    continue;
                };
                let j = j as usize;
                if j == i || !pieces[j].alive {
                    continue;
                }
                let Some(union) = union_of(&pieces[i], k, &pieces[j], plane_tol) else {
                    continue;
                };
                remove_edges(&mut edges, &pieces[i].vertices, i as u32);
                remove_edges(&mut edges, &pieces[j].vertices, j as u32);
                let mut faces = std::mem::take(&mut pieces[j].faces);
                pieces[j].alive = false;
                faces.extend_from_slice(&pieces[i].faces);
                faces.sort_unstable();
                faces.dedup();
                pieces[i].faces = faces;
                pieces[i].vertices = union;
                insert_edges(&mut edges, &pieces[i].vertices, i as u32);
                continue 'grow;
            }
            break;
        }
    }
    let mut out = Primitives::default();
    for p in pieces.iter().filter(|p| p.alive) {
        out.push_covering(&p.vertices, &p.faces);
    }
    out
}

fn insert_edges(edges: &mut FxHashMap<EdgeKey, u32>, v: &[DVec3], owner: u32) {
    for k in 0..v.len() {
        // A repeated directed edge (a duplicate face) keeps its first owner.
        edges
            .entry(key(v[k], v[(k + 1) % v.len()]))
            .or_insert(owner);
    }
}

fn remove_edges(edges: &mut FxHashMap<EdgeKey, u32>, v: &[DVec3], owner: u32) {
    for k in 0..v.len() {
        let e = key(v[k], v[(k + 1) % v.len()]);
        if edges.get(&e) == Some(&owner) {
            edges.remove(&e);
        }
    }
}

/// The union of `p` and `q`, which share `p`'s edge `k` (a → b) as their
/// edge b → a, when they are coplanar, the union is convex and it has at
/// most [`MERGE_MAX_VERTICES`] vertices after straight ones are dropped.
fn union_of(p: &Piece, k: usize, q: &Piece, plane_tol: f64) -> Option<Vec<DVec3>> {
    let flat = |of: &Piece, to: &Piece| {
        of.vertices
            .iter()
            .all(|&v| to.normal.dot(v - to.vertices[0]).abs() <= plane_tol)
    };
    if p.normal.dot(q.normal) <= 0.0 || !flat(p, q) || !flat(q, p) {
        return None;
    }
    let (np, nq) = (p.vertices.len(), q.vertices.len());
    // The ring has np + nq − 2 vertices; beyond the two where the pieces
    // join, straight ones are rare, so a longer ring is not built.
    if np + nq > MERGE_MAX_VERTICES + 4 {
        return None;
    }
    let a = p.vertices[k];
    let m = q.vertices.iter().position(|&v| v == a)?;
    if q.vertices[(m + nq - 1) % nq] != p.vertices[(k + 1) % np] {
        return None; // a repeated vertex: not the shared edge b → a
    }
    // p from b round to a, then q's vertices after a up to (not) b.
    let mut ring: Vec<DVec3> = (1..=np).map(|s| p.vertices[(k + s) % np]).collect();
    ring.extend((1..nq - 1).map(|s| q.vertices[(m + s) % nq]));
    let n = p.normal;
    let mut out: Vec<DVec3> = Vec::with_capacity(ring.len());
    let len = ring.len();
    for i in 0..len {
        let (prev, v, next) = (ring[(i + len - 1) % len], ring[i], ring[(i + 1) % len]);
        let (e1, e2) = (v - prev, next - v);
        let turn = e1.cross(e2).dot(n);
        let size = e1.length() * e2.length();
        if turn < -STRAIGHT_TURN_REL * size {
            return None; // concave
        }
        if turn > STRAIGHT_TURN_REL * size {
            out.push(v);
        }
    }
    (out.len() >= 3 && out.len() <= MERGE_MAX_VERTICES).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use scanlux_geom::polygon;

    /// Unit square [x, x + 1] × [z, z + 1] at height 0, facing +y, as two
    /// triangles (faces `f` and `f + 1`).
    fn square(prims: &mut Primitives, x: f64, z: f64, f: u32) {
        let v = |dx: f64, dz: f64| DVec3::new(x + dx, 0.0, z + dz);
        prims.push(&[v(0.0, 0.0), v(0.0, 1.0), v(1.0, 1.0)], f);
        prims.push(&[v(0.0, 0.0), v(1.0, 1.0), v(1.0, 0.0)], f + 1);
    }

    /// Sums of a few dozen unit-size areas agree to this (rounding).
    const AREA_ROUNDING: f64 = 1e-12;

    /// Checks what a merge must keep: every face in exactly one piece, the
    /// total area, convex pieces; returns the pieces' vertex counts.
    fn check(prims: &Primitives, merged: &Primitives) -> Vec<usize> {
        let area = |p: &Primitives| -> f64 {
            (0..p.len() as u32)
                .map(|i| polygon::area(p.get(i).vertices))
                .sum()
        };
        assert!((area(prims) - area(merged)).abs() < AREA_ROUNDING);
        let mut faces: Vec<u32> = (0..merged.len() as u32)
            .flat_map(|i| merged.get(i).faces.to_vec())
            .collect();
        faces.sort_unstable();
        let want: Vec<u32> = (0..prims.len() as u32)
            .flat_map(|i| prims.get(i).faces.to_vec())
            .collect();
        assert_eq!(faces, want, "every face in exactly one merged piece");
        (0..merged.len() as u32)
            .map(|i| {
                let p = merged.get(i);
                assert!(
                    scanlux_geom::is_convex(p.vertices, p.normal),
                    "{:?}",
                    p.vertices
                );
                p.vertices.len()
            })
            .collect()
    }

    #[test]
    fn a_triangulated_grid_merges_back_to_its_rectangle() {
        let mut prims = Primitives::default();
        for k in 0..16 {
            square(&mut prims, f64::from(k % 4), f64::from(k / 4), 2 * k);
        }
        let merged = coplanar_neighbours(&prims, 4.0);
        assert_eq!(check(&prims, &merged), vec![4]);
    }

    #[test]
    fn an_l_shape_stays_convex_pieces_and_keeps_every_face() {
        // Squares at (0, 0), (1, 0), (0, 1), (0, 2), (2, 0): an L whose
        // union is concave, so at least two pieces remain.
        let mut prims = Primitives::default();
        for (k, (x, z)) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.0, 2.0), (2.0, 0.0)]
            .into_iter()
            .enumerate()
        {
            square(&mut prims, x, z, 2 * k as u32);
        }
        let merged = coplanar_neighbours(&prims, 3.0);
        let counts = check(&prims, &merged);
        assert!(counts.len() >= 2 && counts.len() < 10, "{counts:?}");
    }

    #[test]
    fn pieces_at_an_angle_or_facing_away_are_not_merged() {
        // Bent by 1e-6 m over 1 m: a million times the merge's plane
        // tolerance at this scale.
        let (a, b) = (DVec3::ZERO, DVec3::Z);
        let mut bent = Primitives::default();
        bent.push(&[a, b, DVec3::new(1.0, 0.0, 0.5)], 0);
        bent.push(&[b, a, DVec3::new(-1.0, 1e-6, 0.5)], 1);
        assert_eq!(coplanar_neighbours(&bent, 1.0).len(), 2);
        // The same plane, but the second triangle wound the other way
        // (its edge b → a is a → b in it, so no shared edge matches).
        let mut flipped = Primitives::default();
        flipped.push(&[a, b, DVec3::new(1.0, 0.0, 0.5)], 0);
        flipped.push(&[a, b, DVec3::new(-1.0, 0.0, 0.5)], 1);
        assert_eq!(coplanar_neighbours(&flipped, 1.0).len(), 2);
    }
}
