//! A mesh's emissive faces of one material merged into convex coplanar
//! polygons, so that a triangulated panel becomes one source instead of
//! one per triangle.
//!
//! Exact: Lambert's contour integral is additive over polygons that tile a
//! region (their shared edges cancel), and so is visibility, so a merged
//! source lights every point as its faces together do (up to rounding).
//! It is cheaper: every source costs a kernel and a shadow query per
//! shaded point, and a scene may hold at most `MAX_LIGHTS` of them.
//!
//! Greedy and deterministic: faces are taken in their order; each group
//! grows from its first face, edge by edge around its outline, by taking
//! in a face not yet used across a shared edge (the same two positions,
//! bit for bit, in opposite directions: unindexed exports repeat positions
//! instead of sharing vertices) when the union stays planar and convex
//! (`scanlux_geom::is_planar`, `is_convex`, the load's own rules) and
//! within [`MAX_FACE_VERTICES`].

use std::collections::{HashMap, HashSet};

use scanlux_geom::DVec3;
use scanlux_geom::triangulate::{CONVEXITY_TOLERANCE, PLANARITY_TOLERANCE, is_convex, is_planar};

use crate::limits::MAX_FACE_VERTICES;
use crate::mesh::Mesh;

/// One merged source: the faces it covers (ascending from its first) and
/// its outline as indices into the mesh's positions, in the faces' winding
/// (of a position held by several indices, the first).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Merged {
    pub(super) faces: Vec<usize>,
    pub(super) indices: Vec<u32>,
}

/// The faces `faces` (indices into `mesh.polygons`, ascending, all of one
/// material) as merged groups, in the order of their first faces.
pub(super) fn merge_coplanar(mesh: &Mesh, faces: &[usize]) -> Vec<Merged> {
    let rings = Rings::new(mesh, faces);
    let mut used = vec![false; faces.len()];
    let mut out = Vec::new();
    for start in 0..faces.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let Some(normal) = scanlux_geom::unit_normal(&points(mesh, &rings.rings[start])) else {
            out.push(Merged {
                faces: vec![faces[start]],
                indices: rings.rings[start].clone(),
            });
            continue;
        };
        let (group, ring) = rings.grow(mesh, &mut used, start, normal);
        out.extend(rings.merged(mesh, faces, &group, ring, normal));
    }
    out.sort_by_key(|g| g.faces[0]);
    out
}

/// The positions of `ring`'s vertices (indices into `mesh.positions`).
pub(super) fn points(mesh: &Mesh, ring: &[u32]) -> Vec<DVec3> {
    ring.iter().map(|&k| mesh.positions[k as usize]).collect()
}

/// Whether outline `p` passes the area-source rules as
/// `scanlux_photometry::AreaSource::new` applies them (planar and convex
/// about its own Newell normal, with the load's tolerances) and faces the
/// side of unit normal `normal` (its faces'). A merged outline that passes
/// cannot be refused as a source where its faces would not have been.
pub(super) fn is_source_outline(p: &[DVec3], normal: DVec3) -> bool {
    scanlux_geom::unit_normal(p)
        .is_some_and(|n| n.dot(normal) > 0.0 && is_planar(p, n) && is_convex(p, n))
}

/// Directed edge (a, b) of any of `rings` → the rings (by index) that hold
/// it, in ring order.
pub(super) fn edge_map(rings: &[Vec<u32>]) -> HashMap<(u32, u32), Vec<usize>> {
    let mut by_edge: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (slot, ring) in rings.iter().enumerate() {
        for i in 0..ring.len() {
            by_edge
                .entry((ring[i], ring[(i + 1) % ring.len()]))
                .or_default()
                .push(slot);
        }
    }
    by_edge
}

/// The faces to merge as rings of vertex indices, and which faces hold
/// each directed edge.
struct Rings {
    /// Each face's ring (by slot in `faces`) with every vertex named by the
    /// first index of its position (so repeated positions are one vertex).
    rings: Vec<Vec<u32>>,
    /// Directed edge → the faces (slots in `faces`) that hold it.
    by_edge: HashMap<(u32, u32), Vec<usize>>,
}

impl Rings {
    /// The rings and edges of `faces` (indices into `mesh.polygons`).
    fn new(mesh: &Mesh, faces: &[usize]) -> Self {
        let mut first: HashMap<[u64; 3], u32> = HashMap::new();
        let rings: Vec<Vec<u32>> = faces
            .iter()
            .map(|&f| {
                mesh.polygons[f]
                    .indices
                    .iter()
                    .map(|&k| {
                        let p = mesh.positions[k as usize];
                        *first
                            .entry([p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                            .or_insert(k)
                    })
                    .collect()
            })
            .collect();
        let by_edge = edge_map(&rings);
        Self { rings, by_edge }
    }

    /// Grows a group from face slot `start` (of unit normal `normal`) by
    /// taking in unused faces across its outline's edges (module docs),
    /// marking them in `used`. Returns the group's slots (`start` first)
    /// and its outline.
    fn grow(
        &self,
        mesh: &Mesh,
        used: &mut [bool],
        start: usize,
        normal: DVec3,
    ) -> (Vec<usize>, Vec<u32>) {
        let rings = &self.rings;
        let mut group = vec![start];
        let mut ring = rings[start].clone();
        let mut on_ring: HashSet<u32> = ring.iter().copied().collect();
        // Edge i of the ring (ring[i] → ring[i + 1]); after a merge the
        // same i is the first edge of the taken face's path, tried next.
        let mut i = 0;
        while i < ring.len() {
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            let taken = self.by_edge.get(&(b, a)).and_then(|across| {
                across.iter().copied().find(|&slot| {
                    !used[slot]
                        && ring.len() + rings[slot].len() - 2 <= MAX_FACE_VERTICES
                        && joins(mesh, &ring, i, &rings[slot], normal, &on_ring)
                })
            });
            match taken {
                Some(slot) => {
                    used[slot] = true;
                    group.push(slot);
                    let path = path_after(&rings[slot], a);
                    on_ring.extend(path.iter().copied());
                    ring.splice(i + 1..i + 1, path);
                }
                None => i += 1,
            }
        }
        (group, ring)
    }

    /// The sources of a grown `group` (slots in `faces`) of outline `ring`:
    /// one merged source, or, when the union fails the load's planarity
    /// and convexity checks about `normal`, one source per face.
    fn merged(
        &self,
        mesh: &Mesh,
        faces: &[usize],
        group: &[usize],
        ring: Vec<u32>,
        normal: DVec3,
    ) -> Vec<Merged> {
        // The local tests keep every junction convex and every vertex near
        // the plane; the union is checked once more as the load checks a
        // face, and left unmerged if it fails.
        let p = points(mesh, &ring);
        if group.len() > 1 && !is_source_outline(&p, normal) {
            return group
                .iter()
                .map(|&slot| Merged {
                    faces: vec![faces[slot]],
                    indices: self.rings[slot].clone(),
                })
                .collect();
        }
        let mut covered: Vec<usize> = group.iter().map(|&slot| faces[slot]).collect();
        covered.sort_unstable();
        vec![Merged {
            faces: covered,
            indices: ring,
        }]
    }
}

/// Whether face ring `other`, which should hold the edge b → a of `ring`'s
/// edge `i` (a → b), can be taken in: it does, its other vertices are new
/// to the ring (`on_ring`) and lie in the plane of unit normal `normal`
/// through a (within [`PLANARITY_TOLERANCE`] of their distance to a), and
/// the two junction turns stay convex ([`CONVEXITY_TOLERANCE`], no
/// reversal). Both being convex, the union is then convex.
fn joins(
    mesh: &Mesh,
    ring: &[u32],
    i: usize,
    other: &[u32],
    normal: DVec3,
    on_ring: &HashSet<u32>,
) -> bool {
    let k = ring.len();
    let at = |j: usize| mesh.positions[ring[j % k] as usize];
    let x = |v: u32| mesh.positions[v as usize];
    let (a, b) = (ring[i], ring[(i + 1) % k]);
    let m = other.len();
    let Some(pos) = other.iter().position(|&v| v == a) else {
        return false;
    };
    if other[(pos + m - 1) % m] != b {
        return false;
    }
    let path = path_after(other, a);
    let (Some(&first), Some(&last)) = (path.first(), path.last()) else {
        return false;
    };
    let (pa, pb) = (at(i), at(i + 1));
    let in_plane = |v: u32| {
        let d = x(v) - pa;
        normal.dot(d).abs() <= PLANARITY_TOLERANCE * d.length()
    };
    let convex = |p: DVec3, q: DVec3, r: DVec3| {
        let (e1, e2) = (q - p, r - q);
        let s = e1.cross(e2).dot(normal);
        s >= -CONVEXITY_TOLERANCE * e1.length() * e2.length() && (s > 0.0 || e1.dot(e2) > 0.0)
    };
    path.iter().all(|&v| !on_ring.contains(&v) && in_plane(v))
        && convex(at(i + k - 1), pa, x(first))
        && convex(x(last), pb, at(i + 2))
}

/// The vertices of face ring `other` strictly between `a` and the vertex
/// before it, going forward from `a` (the x's of …, b, a, x₁, …, x_m).
fn path_after(other: &[u32], a: u32) -> Vec<u32> {
    let m = other.len();
    let pos = other.iter().position(|&v| v == a).unwrap_or(0);
    (1..m - 1).map(|s| other[(pos + s) % m]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Polygon;

    fn mesh(positions: &[[f64; 3]], polys: &[&[u32]]) -> Mesh {
        Mesh {
            name: "m".to_owned(),
            positions: positions
                .iter()
                .map(|p| DVec3::new(p[0], p[1], p[2]))
                .collect(),
            polygons: polys
                .iter()
                .map(|ix| Polygon {
                    indices: ix.to_vec(),
                    material: 0,
                })
                .collect(),
            uvs: None,
        }
    }

    const GRID: [[f64; 3]; 6] = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
        [2.0, 1.0, 0.0],
    ];

    /// The unit square of [`GRID`]'s first cell as one source of faces 0
    /// and 1, from vertex 0.
    fn first_cell() -> [Merged; 1] {
        [Merged {
            faces: vec![0, 1],
            indices: vec![0, 1, 4, 3],
        }]
    }

    #[test]
    fn two_triangles_of_a_quad_become_the_quad() {
        let m = mesh(&GRID, &[&[0, 1, 4], &[0, 4, 3]]);
        assert_eq!(merge_coplanar(&m, &[0, 1]), first_cell());
    }

    #[test]
    fn a_strip_of_triangles_becomes_one_rectangle_with_its_collinear_vertices() {
        // 2 × 1 strip: four triangles; the union is convex with the
        // midpoints of its long sides as collinear vertices.
        let m = mesh(&GRID, &[&[0, 1, 4], &[0, 4, 3], &[1, 2, 5], &[1, 5, 4]]);
        let merged = merge_coplanar(&m, &[0, 1, 2, 3]);
        assert_eq!(merged.len(), 1, "{merged:?}");
        assert_eq!(merged[0].faces, [0, 1, 2, 3]);
        let mut ix = merged[0].indices.clone();
        ix.sort_unstable();
        assert_eq!(ix, [0, 1, 2, 3, 4, 5]);
    }

    #[test]
    fn faces_that_repeat_positions_instead_of_sharing_vertices_merge_too() {
        let mut pos = GRID.to_vec();
        pos.extend([GRID[0], GRID[4]]);
        // The second triangle names copies 6 and 7 of positions 0 and 4.
        let m = mesh(&pos, &[&[0, 1, 4], &[6, 7, 3]]);
        assert_eq!(merge_coplanar(&m, &[0, 1]), first_cell());
    }

    #[test]
    fn an_l_shape_stays_in_convex_pieces_and_folds_and_flips_are_not_merged() {
        // Three unit squares in an L: the union is concave, so two groups.
        let mut pos = GRID.to_vec();
        pos.extend([[0.0, 2.0, 0.0], [1.0, 2.0, 0.0]]);
        let m = mesh(&pos, &[&[0, 1, 4, 3], &[1, 2, 5, 4], &[3, 4, 7, 6]]);
        let merged = merge_coplanar(&m, &[0, 1, 2]);
        let groups: Vec<&[usize]> = merged.iter().map(|g| g.faces.as_slice()).collect();
        assert_eq!(groups, [&[0, 1][..], &[2][..]]);
        // A fold along the shared edge (the second square tilted up).
        let mut folded = pos.clone();
        folded[2][2] = 0.5;
        folded[5][2] = 0.5;
        let m = mesh(&folded, &[&[0, 1, 4, 3], &[1, 2, 5, 4]]);
        assert_eq!(merge_coplanar(&m, &[0, 1]).len(), 2);
        // The second square wound the other way (it emits downward).
        let m = mesh(&pos, &[&[0, 1, 4, 3], &[1, 4, 5, 2]]);
        assert_eq!(merge_coplanar(&m, &[0, 1]).len(), 2);
    }

    use proptest::prelude::*;

    /// A grid of `cells` (0 empty, 1 a quad, 2 or 3 two triangles on either
    /// diagonal; +4 wound the other way) over `w` × `h` unit cells, corners
    /// moved within the plane by `jitter` (< 0.2 of a cell: quads stay
    /// convex), the whole rotated by `angle` about an oblique axis.
    fn grid_mesh(w: usize, h: usize, cells: &[u8], jitter: &[(f64, f64)], angle: f64) -> Mesh {
        let axis = DVec3::new(1.0, 2.0, 3.0).normalize();
        let rot = scanlux_geom::DMat3::from_axis_angle(axis, angle);
        let mut positions = Vec::new();
        for j in 0..=h {
            for i in 0..=w {
                let (dx, dy) = jitter[(j * (w + 1) + i) % jitter.len()];
                let p = DVec3::new(i as f64 + dx, j as f64 + dy, 0.0);
                positions.push(rot * p + DVec3::new(3.0, -2.0, 7.0));
            }
        }
        let at = |i: usize, j: usize| (j * (w + 1) + i) as u32;
        let mut polygons = Vec::new();
        for j in 0..h {
            for i in 0..w {
                let c = cells[(j * w + i) % cells.len()];
                let (a, b, cc, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                let faces: Vec<Vec<u32>> = match c % 4 {
                    0 => vec![],
                    1 => vec![vec![a, b, cc, d]],
                    2 => vec![vec![a, b, cc], vec![a, cc, d]],
                    _ => vec![vec![a, b, d], vec![b, cc, d]],
                };
                for mut f in faces {
                    if c >= 4 {
                        f.reverse();
                    }
                    polygons.push(Polygon {
                        indices: f,
                        material: 0,
                    });
                }
            }
        }
        Mesh {
            name: "grid".to_owned(),
            positions,
            polygons,
            uvs: None,
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn merged_sources_tile_their_faces_and_are_convex(
            w in 1usize..7,
            h in 1usize..7,
            cells in proptest::collection::vec(0u8..8, 1..49),
            jitter in proptest::collection::vec((-0.15f64..0.15, -0.15f64..0.15), 1..64),
            angle in 0.0f64..6.3,
        ) {
            let m = grid_mesh(w, h, &cells, &jitter, angle);
            let faces: Vec<usize> = (0..m.polygons.len()).collect();
            let pts = |ix: &[u32]| -> Vec<DVec3> {
                ix.iter().map(|&k| m.positions[k as usize]).collect()
            };
            let grown = merge_coplanar(&m, &faces);
            let joined = super::super::join::join_neighbours(&m, grown.clone());
            prop_assert!(joined.len() <= grown.len());
            for merged in [grown, joined] {
            // Every face in exactly one source, sources in first-face order.
            let mut seen: Vec<usize> = merged.iter().flat_map(|g| g.faces.clone()).collect();
            seen.sort_unstable();
            prop_assert_eq!(&seen, &faces);
            prop_assert!(merged.windows(2).all(|g| g[0].faces[0] < g[1].faces[0]));
            for g in &merged {
                let first = pts(&m.polygons[g.faces[0]].indices);
                let n = scanlux_geom::unit_normal(&first).unwrap();
                let ring = pts(&g.indices);
                prop_assert!(is_planar(&ring, n) && is_convex(&ring, n), "{:?}", g);
                // The source the load makes of it is accepted.
                prop_assert!(
                    scanlux_photometry::AreaSource::new(ring.clone(), 1.0).is_ok(),
                    "{:?}",
                    g
                );
                // The outline tiles its faces: same area, same side.
                let sum: f64 = g
                    .faces
                    .iter()
                    .map(|&f| scanlux_geom::area(&pts(&m.polygons[f].indices)))
                    .sum();
                let area = scanlux_geom::area(&ring);
                prop_assert!((area - sum).abs() <= 1e-9 * sum, "{} vs {}", area, sum);
                for &f in &g.faces {
                    let nf = scanlux_geom::unit_normal(&pts(&m.polygons[f].indices)).unwrap();
                    prop_assert!(nf.dot(n) > 0.0);
                }
            }
            }
        }
    }
}
