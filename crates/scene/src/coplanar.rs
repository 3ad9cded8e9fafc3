//! Coplanar faces that cover one another.
//!
//! Real exports hold faces lying on the same plane as others: a decal or a
//! patch on a wall, a floor exported twice with different triangulations,
//! merges of overlapping parts. Where two coplanar faces overlap, the depth
//! test shows one of them per pixel (z-fighting), and every face still
//! costs shading and shadow work. After duplicate removal
//! ([`crate::dedup`]), faces are grouped by oriented plane (unit normal and
//! offset, each quantised: normals equal to [`COPLANAR_NORMAL_TOLERANCE`]
//! and offsets to [`COPLANAR_DISTANCE_M`]; planes that straddle a
//! quantisation step can fall in two groups, so some coplanar pairs may go
//! unseen) and, within a plane, compared in 2-D by a sweep over their
//! bounding boxes. Faces facing opposite ways on one plane are left alone:
//! they are solids touching back to back (a chair leg's foot on the floor,
//! a leg's top under a table), which every furnished room has.
//! - a face lying inside a coplanar face of the same material (every vertex
//!   within [`COPLANAR_DISTANCE_M`] of it) is removed: it can only show the
//!   same material the covering face shows, and the covering face occludes
//!   everything it occluded;
//! - faces whose interiors overlap otherwise (the separating-axis test finds
//!   no axis with a gap wider than [`COPLANAR_DISTANCE_M`]) are counted.
//!
//! Both go into one warning. Faces that only share an edge or a corner are
//! not overlaps. The sweep tests at most [`MAX_COPLANAR_PAIR_TESTS`] pairs
//! of overlapping boxes (the warning says when it stopped), so a plane of
//! thousands of mutually overlapping faces costs bounded time.

use std::path::Path;

use scanlux_geom::{DVec2, DVec3};

use crate::error::{LoadWarning, WarningKind};
use crate::mesh::{Mesh, remove_polygons};

/// Offset (and vertex-inside margin) within which faces count as coplanar,
/// metres: 1 µm is above the f32 rounding of coordinates in a room-sized
/// export (6e-7 m at 10 m) and far below the offsets modellers give decals
/// on purpose (a millimetre or more), which do not z-fight.
pub const COPLANAR_DISTANCE_M: f64 = 1e-6;

/// Normal components within which faces count as coplanar (about 0.06°):
/// far above the rounding of normals of faces read from files, far below
/// a fold anyone models on purpose.
pub const COPLANAR_NORMAL_TOLERANCE: f64 = 1e-6;

/// Most pairs of coplanar faces with overlapping boxes the check compares;
/// 10⁷ is a few seconds at worst and far more than any real export needs.
pub const MAX_COPLANAR_PAIR_TESTS: u64 = 10_000_000;

/// One face on its plane, in 2-D.
struct Flat {
    mesh: u32,
    polygon: u32,
    material: u32,
    /// Vertices projected on the plane's dominant axes, counter-clockwise.
    pts: Vec<DVec2>,
    min: DVec2,
    max: DVec2,
}

/// The plane key and the 2-D face of polygon `p` of `mesh`.
fn flatten(mesh: &Mesh, m: usize, p: usize) -> Option<((i64, i64, i64, i64), Flat)> {
    let poly = &mesh.polygons[p];
    let v: Vec<DVec3> = poly
        .indices
        .iter()
        .map(|&i| mesh.positions[i as usize])
        .collect();
    let n = scanlux_geom::unit_normal(&v)?;
    let a = n.abs();
    let axis = if a.x >= a.y && a.x >= a.z {
        0
    } else if a.y >= a.z {
        1
    } else {
        2
    };
    let centroid = v.iter().copied().sum::<DVec3>() / v.len() as f64;
    let d = n.dot(centroid);
    let q = |x: f64, step: f64| (x / step).round() as i64;
    let key = (
        q(n.x, COPLANAR_NORMAL_TOLERANCE),
        q(n.y, COPLANAR_NORMAL_TOLERANCE),
        q(n.z, COPLANAR_NORMAL_TOLERANCE),
        q(d, COPLANAR_DISTANCE_M),
    );
    // Drop the dominant axis (the winding is made counter-clockwise below).
    let (u, w) = match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    let mut pts: Vec<DVec2> = v.iter().map(|p| DVec2::new(p[u], p[w])).collect();
    if signed_area(&pts) < 0.0 {
        pts.reverse();
    }
    let (min, max) = pts.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    Some((
        key,
        Flat {
            mesh: m as u32,
            polygon: p as u32,
            material: poly.material,
            pts,
            min,
            max,
        },
    ))
}

fn signed_area(p: &[DVec2]) -> f64 {
    (0..p.len())
        .map(|k| p[k].perp_dot(p[(k + 1) % p.len()]))
        .sum::<f64>()
        / 2.0
}

/// Whether every vertex of `inner` lies inside the convex counter-clockwise
/// `outer` or within `margin` of it.
fn inside(inner: &[DVec2], outer: &[DVec2], margin: f64) -> bool {
    (0..outer.len()).all(|k| {
        let (a, b) = (outer[k], outer[(k + 1) % outer.len()]);
        let e = b - a;
        let len = e.length();
        inner.iter().all(|&p| e.perp_dot(p - a) >= -margin * len)
    })
}

/// Whether the interiors of two convex polygons overlap: no edge normal of
/// either separates them with a gap or touch (projections overlapping by
/// more than `margin`).
fn overlap(a: &[DVec2], b: &[DVec2], margin: f64) -> bool {
    for (p, q) in [(a, b), (b, a)] {
        for k in 0..p.len() {
            let e = p[(k + 1) % p.len()] - p[k];
            let len = e.length();
            if len == 0.0 {
                continue;
            }
            let axis = e.perp() / len;
            let span = |s: &[DVec2]| {
                s.iter()
                    .map(|&x| axis.dot(x))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
                        (lo.min(t), hi.max(t))
                    })
            };
            let ((p0, p1), (q0, q1)) = (span(p), span(q));
            if p1.min(q1) - p0.max(q0) <= margin {
                return false;
            }
        }
    }
    true
}

/// Removes faces covered by a coplanar face of the same material and
/// counts partial coplanar overlaps (see the module docs); one warning.
pub(crate) fn remove_covered_faces(
    file: &Path,
    meshes: &mut [Mesh],
    warnings: &mut Vec<LoadWarning>,
) {
    let mut faces: Vec<((i64, i64, i64, i64), Flat)> = Vec::new();
    for (m, mesh) in meshes.iter().enumerate() {
        for p in 0..mesh.polygons.len() {
            faces.extend(flatten(mesh, m, p));
        }
    }
    // Plane groups; within one, faces by box start (then face order).
    faces.sort_by(|a, b| {
        a.0.cmp(&b.0)
            .then(a.1.min.x.total_cmp(&b.1.min.x))
            .then((a.1.mesh, a.1.polygon).cmp(&(b.1.mesh, b.1.polygon)))
    });
    let mut covered: Vec<Vec<bool>> = meshes
        .iter()
        .map(|m| vec![false; m.polygons.len()])
        .collect();
    let (mut removed, mut partial, mut tests) = (0usize, 0usize, 0u64);
    let mut stopped = false;
    let mut start = 0;
    'groups: while start < faces.len() {
        let end = faces[start..]
            .iter()
            .position(|f| f.0 != faces[start].0)
            .map_or(faces.len(), |k| start + k);
        for i in start..end {
            for j in i + 1..end {
                let (a, b) = (&faces[i].1, &faces[j].1);
                if b.min.x >= a.max.x - COPLANAR_DISTANCE_M {
                    break;
                }
                if b.min.y >= a.max.y - COPLANAR_DISTANCE_M
                    || a.min.y >= b.max.y - COPLANAR_DISTANCE_M
                {
                    continue;
                }
                tests += 1;
                if tests > MAX_COPLANAR_PAIR_TESTS {
                    stopped = true;
                    break 'groups;
                }
                let is_covered = |f: &Flat| covered[f.mesh as usize][f.polygon as usize];
                if is_covered(a) || is_covered(b) || !overlap(&a.pts, &b.pts, COPLANAR_DISTANCE_M) {
                    continue;
                }
                // The later face (higher id) goes when both contain each other.
                let (first, second) = if (a.mesh, a.polygon) < (b.mesh, b.polygon) {
                    (a, b)
                } else {
                    (b, a)
                };
                let gone = if a.material != b.material {
                    None
                } else if inside(&second.pts, &first.pts, COPLANAR_DISTANCE_M) {
                    Some(second)
                } else if inside(&first.pts, &second.pts, COPLANAR_DISTANCE_M) {
                    Some(first)
                } else {
                    None
                };
                match gone {
                    Some(f) => {
                        covered[f.mesh as usize][f.polygon as usize] = true;
                        removed += 1;
                    }
                    None => partial += 1,
                }
            }
        }
        start = end;
    }
    if removed == 0 && partial == 0 && !stopped {
        return;
    }
    remove_polygons(meshes, &covered);
    warnings.push(LoadWarning::new(
        WarningKind::CoplanarFaces,
        file.display().to_string(),
        format!(
            "{removed} face(s) inside a coplanar face of the same material removed; {partial} pair(s) of coplanar faces overlap partly or differ in material (the depth test shows one per pixel){}",
            if stopped {
                format!("; checking stopped after {MAX_COPLANAR_PAIR_TESTS} pairs (MAX_COPLANAR_PAIR_TESTS), so there may be more")
            } else {
                String::new()
            }
        ),
    ));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Polygon;

    /// A mesh of axis-aligned squares on the plane z = `z` (counter-clockwise
    /// seen from +z unless `down`): (x0, y0, side, material).
    fn squares(z: f64, down: bool, sq: &[(f64, f64, f64, u32)]) -> Mesh {
        let mut positions = Vec::new();
        let mut polygons = Vec::new();
        for &(x, y, s, material) in sq {
            let k = positions.len() as u32;
            positions.extend([
                DVec3::new(x, y, z),
                DVec3::new(x + s, y, z),
                DVec3::new(x + s, y + s, z),
                DVec3::new(x, y + s, z),
            ]);
            let mut indices = vec![k, k + 1, k + 2, k + 3];
            if down {
                indices.reverse();
            }
            polygons.push(Polygon { indices, material });
        }
        Mesh {
            name: "m".into(),
            positions,
            polygons,
            uvs: None,
        }
    }

    fn run(meshes: &mut [Mesh]) -> Vec<LoadWarning> {
        let mut w = Vec::new();
        remove_covered_faces(Path::new("f.obj"), meshes, &mut w);
        w
    }

    #[test]
    fn a_covered_face_of_the_same_material_goes_and_partial_overlaps_are_counted() {
        // 0: a 2 m square; 1: inside it (same material): removed; 2: inside
        // it but another material: counted; 3: half over its edge: counted.
        let mut m = [squares(
            0.0,
            false,
            &[
                (0.0, 0.0, 2.0, 0),
                (0.5, 0.5, 1.0, 0),
                (0.2, 0.2, 0.5, 1),
                (1.5, 0.0, 1.0, 0),
            ],
        )];
        let w = run(&mut m);
        assert_eq!(m[0].polygons.len(), 3);
        assert_eq!(m[0].polygons[1].material, 1, "the covered face 1 went");
        assert_eq!(w.len(), 1);
        assert_eq!(w[0].kind, WarningKind::CoplanarFaces);
        assert!(
            w[0].message.starts_with("1 face(s) inside"),
            "{}",
            w[0].message
        );
        // 0–2 (material) and 0–3 (partial); 1–2 overlap, but 1 is gone by
        // then; 2–3 do not meet.
        assert!(w[0].message.contains("; 2 pair(s)"), "{}", w[0].message);
    }

    #[test]
    fn tiles_sharing_edges_faces_back_to_back_and_parallel_planes_are_left_alone() {
        let mut m = [
            // A 3 × 3 grid of touching tiles.
            squares(
                0.0,
                false,
                &(0..9)
                    .map(|k| (f64::from(k % 3), f64::from(k / 3), 1.0, 0))
                    .collect::<Vec<_>>(),
            ),
            // The same square facing down on the same plane (a solid resting
            // on it), and one 2 µm above (beyond COPLANAR_DISTANCE_M).
            squares(0.0, true, &[(0.5, 0.5, 1.0, 0)]),
            squares(2e-6, false, &[(0.5, 0.5, 1.0, 0)]),
        ];
        assert!(run(&mut m).is_empty());
        assert_eq!(m.iter().map(|m| m.polygons.len()).sum::<usize>(), 11);
    }

    #[test]
    fn many_mutually_overlapping_faces_are_all_counted() {
        // 1000 unit squares shifted by 0.5 mm each: every pair overlaps.
        let sq: Vec<_> = (0..1000)
            .map(|k| (f64::from(k) * 5e-4, 0.0, 1.0, 0))
            .collect();
        let mut m = [squares(0.0, false, &sq)];
        let w = run(&mut m);
        assert_eq!(m[0].polygons.len(), 1000);
        assert!(
            w[0].message.contains("; 499500 pair(s)"),
            "{}",
            w[0].message
        );
        assert!(!w[0].message.contains("stopped"), "{}", w[0].message);
    }
}
