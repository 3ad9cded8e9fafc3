//! Merged emissive sources joined with their neighbours along whole shared
//! outline chains, where their union is convex.
//!
//! Face-by-face growth (module `merge`) stops where a single face would
//! make the outline concave: a fine grid merges into one strip per row, as
//! no single triangle can sit on a strip's long side. Two strips, though,
//! share their whole long side, and their union is a rectangle. Here each
//! source, in order, takes in neighbouring sources across a shared chain
//! of edges (the same positions in opposite directions; the chain's inner
//! vertices leave the outline) while the union stays planar and convex
//! (the area-source rules, `merge::is_source_outline`) and
//! within [`MAX_FACE_VERTICES`]. Exact for the same reason as `merge`:
//! the kernel is additive over a tiling.

use super::merge::{self, Merged};
use crate::limits::MAX_FACE_VERTICES;
use crate::mesh::Mesh;

/// `groups` (of one material of `mesh`, outlines in the shared vertex
/// naming of `merge::merge_coplanar`) with neighbours joined, in the order
/// of their first faces.
pub(super) fn join_neighbours(mesh: &Mesh, groups: Vec<Merged>) -> Vec<Merged> {
    if groups.len() < 2 {
        return groups;
    }
    let points = |ring: &[u32]| merge::points(mesh, ring);
    let (mut rings, mut faces): (Vec<Vec<u32>>, Vec<Vec<usize>>) =
        groups.into_iter().map(|g| (g.indices, g.faces)).unzip();
    // Directed edge → the sources that held it at the start.
    let by_edge = merge::edge_map(&rings);
    // Which source each one has joined (itself while it stands alone).
    let mut owner: Vec<usize> = (0..rings.len()).collect();
    let find = |owner: &[usize], mut g: usize| {
        while owner[g] != g {
            g = owner[g];
        }
        g
    };
    for g in 0..rings.len() {
        if owner[g] != g {
            continue;
        }
        let Some(normal) = scanlux_geom::unit_normal(&points(&rings[g])) else {
            continue;
        };
        let mut i = 0;
        while i < rings[g].len() {
            let ring = &rings[g];
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            let joined = by_edge.get(&(b, a)).and_then(|across| {
                across.iter().find_map(|&h| {
                    let h = find(&owner, h);
                    if h == g {
                        return None;
                    }
                    let union = union_along(ring, i, &rings[h])?;
                    let p = points(&union);
                    (union.len() <= MAX_FACE_VERTICES && merge::is_source_outline(&p, normal))
                        .then_some((h, union))
                })
            });
            match joined {
                Some((h, union)) => {
                    owner[h] = g;
                    let taken = std::mem::take(&mut faces[h]);
                    faces[g].extend(taken);
                    rings[g] = union;
                    rings[h] = Vec::new();
                    i = 0;
                }
                None => i += 1,
            }
        }
    }
    let mut out: Vec<Merged> = (0..rings.len())
        .filter(|&g| owner[g] == g)
        .map(|g| {
            let mut covered = std::mem::take(&mut faces[g]);
            covered.sort_unstable();
            Merged {
                faces: covered,
                indices: std::mem::take(&mut rings[g]),
            }
        })
        .collect();
    out.sort_by_key(|g| g.faces[0]);
    out
}

/// The outline of `a` and `b` joined along the longest chain through `a`'s
/// edge `i` that `b` holds reversed, the chain's inner vertices left out;
/// None when `b` does not hold the edge, when the chain is all of either
/// outline, or when the result would repeat a vertex.
fn union_along(a: &[u32], i: usize, b: &[u32]) -> Option<Vec<u32>> {
    let (na, nb) = (a.len(), b.len());
    let (p, q) = (a[i], a[(i + 1) % na]);
    // b holds q → p: q at jq, p right after it.
    let jq = (0..nb).find(|&j| b[j] == q && b[(j + 1) % nb] == p)?;
    // The chain runs s..=e along a (forward) and e..=s along b; grow it at
    // both ends while the next edges match.
    let (mut s, mut e) = (i, (i + 1) % na);
    let (mut bs, mut be) = ((jq + 1) % nb, jq); // b's index of a[s] and of a[e]
    let mut len = 1;
    while len + 2 < na.min(nb) && a[(s + na - 1) % na] == b[(bs + 1) % nb] {
        s = (s + na - 1) % na;
        bs = (bs + 1) % nb;
        len += 1;
    }
    while len + 2 < na.min(nb) && a[(e + 1) % na] == b[(be + nb - 1) % nb] {
        e = (e + 1) % na;
        be = (be + nb - 1) % nb;
        len += 1;
    }
    // a from a[e] forward to a[s], then b strictly after a[s] (b[bs]) up
    // to strictly before a[e] (b[be]).
    let mut out: Vec<u32> = Vec::with_capacity(na + nb - 2 * len);
    let mut k = e;
    loop {
        out.push(a[k]);
        if k == s {
            break;
        }
        k = (k + 1) % na;
    }
    let mut k = (bs + 1) % nb;
    while k != be {
        out.push(b[k]);
        k = (k + 1) % nb;
    }
    let mut sorted = out.clone();
    sorted.sort_unstable();
    sorted.dedup();
    (sorted.len() == out.len() && out.len() >= 3).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_chain_of_collinear_edges_is_shared_whole() {
        // Two 2 × 1 strips stacked: a = 0 1 2 5 4 3 (bottom), b = 3 4 5 8 7 6.
        let a = [0, 1, 2, 5, 4, 3];
        let b = [3, 4, 5, 8, 7, 6];
        // a's edge 5 → 4 (index 3) is b's 4 → 5; the chain is 5 → 4 → 3.
        let u = union_along(&a, 3, &b).unwrap();
        assert_eq!(u, [3, 0, 1, 2, 5, 8, 7, 6]);
        // The same union from the chain's other edge.
        assert_eq!(union_along(&a, 4, &b).unwrap(), u);
        // Not an edge of b reversed.
        assert!(union_along(&a, 0, &b).is_none());
    }
}
