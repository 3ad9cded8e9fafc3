//! Closing T-junctions: the vertices of finer neighbours found along each
//! leaf edge by recursive midpoints, and leaves that carry them re-fanned
//! about their centroid.

use rustc_hash::FxHashSet;

use scanlux_geom::DVec3;
use scanlux_visibility::RegionShadow;

use super::{FaceWork, Key, Tri, key, mid};

/// Extra levels allowed when walking an edge for the vertices of a finer
/// neighbour; a neighbour is at most `max_depth` levels finer, so this only
/// guards against malformed input.
pub(super) const EDGE_WALK_SLACK: u32 = 4;

/// Points strictly between `a` and `b` that are vertices of the mesh (found
/// by recursive midpoints), in order from `a` to `b`.
fn edge_vertices(a: DVec3, b: DVec3, all: &FxHashSet<Key>, budget: u32, out: &mut Vec<DVec3>) {
    if budget == 0 {
        return;
    }
    let m = mid(a, b);
    if m != a && m != b && all.contains(&key(m)) {
        edge_vertices(a, m, all, budget - 1, out);
        out.push(m);
        edge_vertices(m, b, all, budget - 1, out);
    }
}

/// Face `face`'s leaves as output triangles, each leaf whose edges carry
/// vertices of `all` re-fanned through them; also the face's work (its value
/// cache grown by the new vertices) and how many leaves were re-fanned.
pub(super) fn conform<const N: usize, F>(
    face: usize,
    mut w: FaceWork<N>,
    eval: &F,
    all: &FxHashSet<Key>,
    budget: u32,
) -> (Vec<Tri<N>>, FaceWork<N>, usize)
where
    F: Fn(usize, DVec3, &[RegionShadow]) -> [f64; N],
{
    let mut tris = Vec::with_capacity(w.leaves.len());
    let mut conformed = 0;
    let leaves = std::mem::take(&mut w.leaves);
    for ([a, b, c], exact, known) in leaves {
        let mut ring = Vec::with_capacity(6);
        for (p, q) in [(a, b), (b, c), (c, a)] {
            ring.push(p);
            edge_vertices(p, q, all, budget, &mut ring);
        }
        let shapes: Vec<[DVec3; 3]> = if ring.len() == 3 {
            vec![[a, b, c]]
        } else {
            conformed += 1;
            let g = (a + b + c) / 3.0;
            (0..ring.len())
                .map(|i| [g, ring[i], ring[(i + 1) % ring.len()]])
                .collect()
        };
        for p in shapes {
            // Exact triangles are shaded per pixel: their vertex
            // values would never be used.
            let v = if exact {
                [[0.0; N]; 3]
            } else {
                p.map(|q| w.value_with(face, eval, q, &known))
            };
            tris.push(Tri {
                face: face as u32,
                p,
                v,
                exact,
                known: known.clone(),
            });
        }
    }
    (tris, w, conformed)
}
