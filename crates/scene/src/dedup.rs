//! Removal of coincident duplicate faces.
//!
//! Exporters and model merges repeat faces (one wall quad 10 … 20,000
//! times); each copy costs the renderer shading work and memory but adds
//! nothing (materials are opaque and two-sided). After all meshes are
//! built, faces are compared across the whole geometry file by their
//! world-space vertex positions as a cyclic sequence, up to rotation and
//! reversal (either winding): bit-equal positions (−0 and +0 equal), no
//! tolerance, because copies are exact. The first face (lowest face id) is
//! kept with its material; the rest are removed and counted in one warning.
//!
//! Each face gets a canonical key (start at its smallest vertex, in the
//! direction whose second vertex is smaller), the keys' 64-bit hashes are
//! sorted with the face ids, and faces of equal hash are compared exactly:
//! O(n log n) in the face count, 24 bytes per face of extra memory.
//!
//! Coplanar faces that overlap without being copies are the next pass's
//! ([`crate::coplanar`]).

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::path::Path;

use scanlux_geom::DVec3;

use crate::error::{LoadWarning, WarningKind};
use crate::mesh::{Mesh, remove_polygons};

/// Bit pattern of a position with −0 folded into +0.
fn bits(p: DVec3) -> [u64; 3] {
    [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits())
}

/// The face's vertices in canonical cyclic order (see the module docs),
/// written into `out`; `pts` is scratch space.
fn canonical(mesh: &Mesh, polygon: usize, pts: &mut Vec<[u64; 3]>, out: &mut Vec<[u64; 3]>) {
    pts.clear();
    pts.extend(
        mesh.polygons[polygon]
            .indices
            .iter()
            .map(|&i| bits(mesh.positions[i as usize])),
    );
    out.clear();
    let n = pts.len();
    let Some(start) = (0..n).min_by_key(|&k| pts[k]) else {
        return;
    };
    let forward = |k: usize| pts[(start + k) % n];
    let backward = |k: usize| pts[(start + n - k) % n];
    let reverse = (1..n)
        .map(|k| backward(k).cmp(&forward(k)))
        .find(|o| o.is_ne())
        .is_some_and(|o| o.is_lt());
    out.extend((0..n).map(|k| if reverse { backward(k) } else { forward(k) }));
}

/// A face (mesh index, polygon index) and its canonical key.
type Keyed = ((u32, u32), Vec<[u64; 3]>);

fn hash(key: &[[u64; 3]]) -> u64 {
    let mut h = DefaultHasher::new();
    key.hash(&mut h);
    h.finish()
}

/// Removes faces that repeat an earlier face of `meshes` (see the module
/// docs) and warns once with the count.
pub(crate) fn remove_duplicate_faces(
    file: &Path,
    meshes: &mut [Mesh],
    warnings: &mut Vec<LoadWarning>,
) {
    let (mut pts, mut key) = (Vec::new(), Vec::new());
    let mut entries: Vec<(u64, u32, u32)> = Vec::new();
    for (m, mesh) in meshes.iter().enumerate() {
        for p in 0..mesh.polygons.len() {
            canonical(mesh, p, &mut pts, &mut key);
            entries.push((hash(&key), m as u32, p as u32));
        }
    }
    entries.sort_unstable();
    let mut duplicate: Vec<Vec<bool>> = meshes
        .iter()
        .map(|m| vec![false; m.polygons.len()])
        .collect();
    let mut removed = 0usize;
    let mut example = None;
    let mut run_start = 0;
    while run_start < entries.len() {
        let h = entries[run_start].0;
        let run_end = entries[run_start..]
            .iter()
            .position(|e| e.0 != h)
            .map_or(entries.len(), |k| run_start + k);
        // Faces of one hash, in face-id order; almost always one (nothing to
        // compare) or a group of true copies.
        let mut kept: Vec<Keyed> = Vec::new();
        for &(_, m, p) in &entries[run_start..run_end] {
            if run_end - run_start == 1 {
                break;
            }
            canonical(&meshes[m as usize], p as usize, &mut pts, &mut key);
            if let Some((first, _)) = kept.iter().find(|(_, k)| *k == key) {
                duplicate[m as usize][p as usize] = true;
                removed += 1;
                example.get_or_insert((*first, (m, p)));
            } else {
                kept.push(((m, p), key.clone()));
            }
        }
        run_start = run_end;
    }
    if removed == 0 {
        return;
    }
    remove_polygons(meshes, &duplicate);
    let detail = example.map_or(String::new(), |((m0, p0), (m1, p1))| {
        format!(
            "; e.g. face {} of mesh \"{}\" repeats face {} of mesh \"{}\"",
            p1 + 1,
            meshes[m1 as usize].name,
            p0 + 1,
            meshes[m0 as usize].name
        )
    });
    warnings.push(LoadWarning::new(
        WarningKind::DuplicateFacesRemoved,
        file.display().to_string(),
        format!(
            "{removed} duplicate face(s) removed (same vertices as an earlier face, any rotation or winding; the first is kept with its material){detail}"
        ),
    ));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Polygon;

    fn quad_mesh(name: &str, faces: &[&[u32]]) -> Mesh {
        Mesh {
            name: name.into(),
            positions: vec![
                DVec3::new(0.0, 0.0, 0.0),
                DVec3::new(1.0, 0.0, 0.0),
                DVec3::new(1.0, 1.0, -0.0),
                DVec3::new(0.0, 1.0, 0.0),
                DVec3::new(0.0, 1.0, 0.0),
            ],
            uvs: None,
            polygons: faces
                .iter()
                .map(|f| Polygon {
                    indices: f.to_vec(),
                    material: 0,
                })
                .collect(),
        }
    }

    #[test]
    fn rotations_reversals_and_copies_across_meshes_are_removed() {
        let mut meshes = vec![
            quad_mesh(
                "a",
                &[&[0, 1, 2, 3], &[1, 2, 3, 0], &[3, 2, 1, 0], &[0, 1, 2]],
            ),
            quad_mesh("b", &[&[2, 4, 0, 1], &[0, 1, 3]]),
        ];
        let mut w = Vec::new();
        remove_duplicate_faces(Path::new("r.obj"), &mut meshes, &mut w);
        assert_eq!(meshes[0].polygons.len(), 2);
        assert_eq!(meshes[0].polygons[0].indices, vec![0, 1, 2, 3]);
        assert_eq!(meshes[0].polygons[1].indices, vec![0, 1, 2]);
        assert_eq!(meshes[1].polygons.len(), 1);
        assert_eq!(meshes[1].polygons[0].indices, vec![0, 1, 3]);
        assert_eq!(w.len(), 1);
        assert_eq!(w[0].kind, WarningKind::DuplicateFacesRemoved);
        assert!(w[0].message.starts_with("3 duplicate"), "{}", w[0]);
    }

    #[test]
    fn distinct_faces_give_no_warning() {
        let mut meshes = vec![quad_mesh("a", &[&[0, 1, 2], &[0, 2, 3]])];
        let mut w = Vec::new();
        remove_duplicate_faces(Path::new("r.obj"), &mut meshes, &mut w);
        assert!(w.is_empty());
        assert_eq!(meshes[0].polygons.len(), 2);
    }
}
