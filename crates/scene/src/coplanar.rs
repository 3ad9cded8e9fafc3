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
//! - of two faces whose interiors overlap otherwise (the separating-axis
//!   test finds no axis with a gap wider than [`COPLANAR_DISTANCE_M`]), the
//!   smaller stays whole and the larger is cut around it into convex pieces
//!   (a rug on a floor, a decal on a wall: the overlay is the smaller face;
//!   equal areas keep the later face). Every point of the plane is then
//!   covered by one face, the one a depth test could not have chosen
//!   deterministically, and no area is counted twice by the
//!   interreflection. The cut is made in 3-D on the larger face's plane
//!   (`scanlux_geom::polygon::subtract_convex`), so the pieces keep its
//!   vertices and winding; pieces thinner than [`COPLANAR_DISTANCE_M`]
//!   across the face are dropped. Faces of meshes with texture coordinates are not cut (their
//!   overlaps are counted), nor beyond [`MAX_COPLANAR_PIECES`] new pieces.
//!
//! All of it goes into one warning. Faces that only share an edge or a corner are
//! not overlaps. The sweep tests at most [`MAX_COPLANAR_PAIR_TESTS`] pairs
//! of overlapping boxes (the warning says when it stopped), so a plane of
//! thousands of mutually overlapping faces costs bounded time.

use std::path::Path;

use scanlux_geom::{DVec2, DVec3};

use crate::error::{LoadWarning, WarningKind};
use crate::mesh::{Mesh, remove_polygons};

mod cut;

use cut::{add_pieces, cut_larger_faces};

/// Offset (and vertex-inside margin) within which faces count as coplanar,
/// metres: 1 µm is above the f32 rounding of coordinates in a room-sized
/// export (6e-7 m at 10 m) and far below the offsets modellers give decals
/// on purpose (a millimetre or more), which do not z-fight.
pub(crate) const COPLANAR_DISTANCE_M: f64 = 1e-6;

/// Normal components within which faces count as coplanar (about 0.06°):
/// far above the rounding of normals of faces read from files, far below
/// a fold anyone models on purpose.
pub(crate) const COPLANAR_NORMAL_TOLERANCE: f64 = 1e-6;

/// Most pairs of coplanar faces with overlapping boxes the check compares;
/// 10⁷ is a few seconds at worst and far more than any real export needs.
pub(crate) const MAX_COPLANAR_PAIR_TESTS: u64 = 10_000_000;

/// Most convex pieces the cutting of larger coplanar faces around smaller
/// ones may add in one load; overlaps beyond are counted only.
///
/// Reason: a piece per edge of every overlay bounds real exports far below
/// this; crafted planes of thousands of mutually overlapping faces must
/// not multiply the face count without bound.
pub const MAX_COPLANAR_PIECES: usize = 1_000_000;

/// A plane's quantised unit-normal components and offset (see [`flatten`]).
type PlaneKey = (i64, i64, i64, i64);

/// One face on its plane, in 2-D.
struct Flat {
    mesh: u32,
    polygon: u32,
    material: u32,
    /// Vertices projected on the plane's dominant axes, counter-clockwise.
    pts: Vec<DVec2>,
    min: DVec2,
    max: DVec2,
    /// Area, m² (of the projection: the same order for faces of one plane).
    area: f64,
    /// The face's own unit normal.
    normal: DVec3,
}

/// The plane key and the 2-D face of polygon `p` of `mesh`.
fn flatten(mesh: &Mesh, m: usize, p: usize) -> Option<(PlaneKey, Flat)> {
    let poly = &mesh.polygons[p];
    let v: Vec<DVec3> = poly
        .indices
        .iter()
        .map(|&i| mesh.positions[i as usize])
        .collect();
    let n = scanlux_geom::unit_normal(&v)?;
    let centroid = v.iter().copied().sum::<DVec3>() / v.len() as f64;
    let d = n.dot(centroid);
    let q = |x: f64, step: f64| (x / step).round() as i64;
    let key = (
        q(n.x, COPLANAR_NORMAL_TOLERANCE),
        q(n.y, COPLANAR_NORMAL_TOLERANCE),
        q(n.z, COPLANAR_NORMAL_TOLERANCE),
        q(d, COPLANAR_DISTANCE_M),
    );
    // The dominant axis of the quantised normal, so every face of a plane
    // group drops the same one (the faces' own normals can tie-break apart
    // on a plane like x + y + z = 1, and 2-D shapes on different axes do
    // not compare).
    let a = (
        key.0.unsigned_abs(),
        key.1.unsigned_abs(),
        key.2.unsigned_abs(),
    );
    let axis = if a.0 >= a.1 && a.0 >= a.2 {
        0
    } else if a.1 >= a.2 {
        1
    } else {
        2
    };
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
    let area = signed_area(&pts);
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
            area,
            normal: n,
        },
    ))
}

/// `b` grown by [`COPLANAR_DISTANCE_M`] on every side.
fn padded(b: scanlux_geom::Bounds3) -> scanlux_geom::Bounds3 {
    let pad = DVec3::splat(COPLANAR_DISTANCE_M);
    scanlux_geom::Bounds3 {
        min: b.min - pad,
        max: b.max + pad,
    }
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
    let faces = plane_faces(meshes);
    let mut found = find_overlaps(meshes, &faces);
    if found.removed == 0 && found.partial == 0 && found.cuts.is_empty() && !found.stopped {
        return;
    }
    let (added, cut_faces, pieces_added) = cut_larger_faces(meshes, &faces, &mut found);
    remove_polygons(meshes, &found.covered);
    add_pieces(meshes, added);
    warnings.push(coplanar_warning(file, &found, cut_faces, pieces_added));
}

/// Faces sorted into plane groups; within one, by box start (then face order).
fn plane_faces(meshes: &[Mesh]) -> Vec<(PlaneKey, Flat)> {
    let mut faces: Vec<(PlaneKey, Flat)> = Vec::new();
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
    faces
}

/// What the pairwise comparison of coplanar faces found.
struct Overlaps {
    /// Per mesh, per polygon: removed (as covered, or later as cut into pieces).
    covered: Vec<Vec<bool>>,
    /// Faces removed as inside a coplanar face of the same material.
    removed: usize,
    /// Overlapping pairs left as they are.
    partial: usize,
    /// (face index in `faces` to cut, index of the face it is cut around).
    /// u32: faces are fewer than 2³² (the load's face cap), and the pair
    /// budget allows 10⁷ entries.
    cuts: Vec<(u32, u32)>,
    /// Whether the sweep stopped at [`MAX_COPLANAR_PAIR_TESTS`].
    stopped: bool,
}

/// Sweeps each plane group of `faces` (from [`plane_faces`]) for pairs
/// whose boxes and interiors overlap, and sorts each pair out.
fn find_overlaps(meshes: &[Mesh], faces: &[(PlaneKey, Flat)]) -> Overlaps {
    let mut found = Overlaps {
        covered: meshes
            .iter()
            .map(|m| vec![false; m.polygons.len()])
            .collect(),
        removed: 0,
        partial: 0,
        cuts: Vec::new(),
        stopped: false,
    };
    let mut tests = 0u64;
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
                    found.stopped = true;
                    break 'groups;
                }
                found.compare(meshes, faces, i, j);
            }
        }
        start = end;
    }
    found
}

impl Overlaps {
    /// Sorts out faces `i` and `j` of one plane, whose boxes overlap: the
    /// covered one is removed, or the larger is marked to be cut (or counted).
    fn compare(&mut self, meshes: &[Mesh], faces: &[(PlaneKey, Flat)], i: usize, j: usize) {
        let (a, b) = (&faces[i].1, &faces[j].1);
        let is_covered = |f: &Flat| self.covered[f.mesh as usize][f.polygon as usize];
        if is_covered(a) || is_covered(b) || !overlap(&a.pts, &b.pts, COPLANAR_DISTANCE_M) {
            return;
        }
        // The later face (higher id) goes when both contain each other.
        let ((first, fi), (second, si)) = if (a.mesh, a.polygon) < (b.mesh, b.polygon) {
            ((a, i), (b, j))
        } else {
            ((b, j), (a, i))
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
                self.covered[f.mesh as usize][f.polygon as usize] = true;
                self.removed += 1;
            }
            None => {
                // The smaller stays whole; equal areas keep the later.
                let (cut, around) = if second.area <= first.area {
                    (fi, si)
                } else {
                    (si, fi)
                };
                let f = &faces[cut].1;
                if meshes[f.mesh as usize].uvs.is_some() {
                    self.partial += 1;
                } else {
                    self.cuts.push((cut as u32, around as u32));
                }
            }
        }
    }
}

/// The one warning for `file` saying what was removed, cut and left.
fn coplanar_warning(
    file: &Path,
    found: &Overlaps,
    cut_faces: usize,
    pieces_added: usize,
) -> LoadWarning {
    let (removed, partial, stopped) = (found.removed, found.partial, found.stopped);
    LoadWarning::new(
        WarningKind::CoplanarFaces,
        file.display().to_string(),
        format!(
            "{removed} face(s) inside a coplanar face of the same material removed; {cut_faces} face(s) cut into {pieces_added} piece(s) around smaller coplanar faces lying on them (which stay whole; a depth test would show them alternately); {partial} overlapping pair(s) left as they are (textured meshes, or beyond MAX_COPLANAR_PIECES){}",
            if stopped {
                format!(
                    "; checking stopped after {MAX_COPLANAR_PAIR_TESTS} pairs (MAX_COPLANAR_PAIR_TESTS), so there may be more"
                )
            } else {
                String::new()
            }
        ),
    )
}

#[cfg(test)]
mod tests;
