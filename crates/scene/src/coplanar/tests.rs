//! Tests of the coplanar-face check: covered faces removed, larger faces
//! cut around smaller ones, and what is left alone.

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

/// The polygons of `m` as vertex lists, with their materials.
fn polygons(m: &Mesh) -> Vec<(Vec<DVec3>, u32)> {
    m.polygons
        .iter()
        .map(|p| {
            let v = p.indices.iter().map(|&i| m.positions[i as usize]).collect();
            (v, p.material)
        })
        .collect()
}

/// Areas (m²) of the polygons of `m`, and of those of `material`.
fn areas(m: &Mesh, material: u32) -> (f64, f64) {
    polygons(m).iter().fold((0.0, 0.0), |(all, mat), (v, k)| {
        let a = scanlux_geom::polygon::area(v);
        (all + a, mat + if *k == material { a } else { 0.0 })
    })
}

#[test]
fn covered_faces_go_and_larger_faces_are_cut_around_smaller_ones() {
    // 0: a 2 m square; 1: inside it (same material): removed; 2: inside
    // it but another material (a rug): 0 is cut around it; 3: half over
    // 0's edge: the larger 0 is cut around it.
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
    assert_eq!(w.len(), 1);
    assert_eq!(w[0].kind, WarningKind::CoplanarFaces);
    assert!(
        w[0].message.starts_with("1 face(s) inside")
            && w[0].message.contains("; 1 face(s) cut into")
            && w[0].message.contains("; 0 overlapping pair(s) left"),
        "{}",
        w[0].message
    );
    // Every point is covered once: the faces' areas add up to the union,
    // 2 × 2 plus the part of square 3 beyond x = 2 (0.5 × 1).
    let (all, rug) = areas(&m[0], 1);
    assert!((all - 4.5).abs() < 1e-12, "{all}");
    assert!((rug - 0.25).abs() < 1e-12, "the rug stays whole: {rug}");
    // Faces 2 and 3 are untouched, first in order; the pieces of 0 follow.
    assert_eq!(m[0].polygons[0].material, 1);
    assert_eq!(m[0].polygons[1].indices, vec![12, 13, 14, 15]);
    for (v, _) in polygons(&m[0]) {
        let n = scanlux_geom::unit_normal(&v).unwrap();
        assert!((n - DVec3::Z).length() < 1e-12, "winding kept: {n:?}");
        assert!(v.iter().all(|q| q.z == 0.0), "on the plane: {v:?}");
    }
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
fn many_mutually_overlapping_faces_are_cut_to_one_cover() {
    // 1000 unit squares shifted by 0.5 mm each: every pair overlaps, so
    // all but the one that wins every comparison (smallest area as
    // rounded, then latest) are cut, and what is left covers the union
    // once.
    let sq: Vec<_> = (0..1000)
        .map(|k| (f64::from(k) * 5e-4, 0.0, 1.0, 0))
        .collect();
    let mut m = [squares(0.0, false, &sq)];
    let w = run(&mut m);
    assert!(
        w[0].message.contains("; 999 face(s) cut into"),
        "{}",
        w[0].message
    );
    assert!(!w[0].message.contains("stopped"), "{}", w[0].message);
    let (all, _) = areas(&m[0], 0);
    assert!((all - (999.0 * 5e-4 + 1.0)).abs() < 1e-9, "{all}");
}

#[test]
fn cut_pieces_stay_on_a_tilted_plane_in_the_face_winding() {
    // A 2 m square and a 1 m square half over its corner, on the plane
    // x + y + z = 1 (basis e1, e2; normal (1, 1, 1)/√3), two materials.
    let (e1, e2) = (
        DVec3::new(1.0, -1.0, 0.0) / 2f64.sqrt(),
        DVec3::new(1.0, 1.0, -2.0) / 6f64.sqrt(),
    );
    let o = DVec3::splat(1.0 / 3.0);
    let at = |s: f64, t: f64| o + s * e1 + t * e2;
    let quad = |s: f64, t: f64, side: f64| {
        vec![
            at(s, t),
            at(s + side, t),
            at(s + side, t + side),
            at(s, t + side),
        ]
    };
    let mut positions = quad(0.0, 0.0, 2.0);
    positions.extend(quad(1.5, 1.5, 1.0));
    let mut m = [Mesh {
        name: "tilted".into(),
        positions,
        polygons: vec![
            Polygon {
                indices: vec![0, 1, 2, 3],
                material: 0,
            },
            Polygon {
                indices: vec![4, 5, 6, 7],
                material: 1,
            },
        ],
        uvs: None,
    }];
    let normal = scanlux_geom::unit_normal(&quad(0.0, 0.0, 2.0)).unwrap();
    let w = run(&mut m);
    assert!(
        w[0].message.contains("; 1 face(s) cut into 2 piece(s)"),
        "{}",
        w[0].message
    );
    // Union: 4 + 1 − 0.25 of overlap.
    let (all, small) = areas(&m[0], 1);
    assert!(
        (all - 4.75).abs() < 1e-12 && (small - 1.0).abs() < 1e-12,
        "{all} {small}"
    );
    for (v, _) in polygons(&m[0]) {
        assert!(
            v.iter()
                .all(|q| (q.dot(normal) - o.dot(normal)).abs() < 1e-12),
            "{v:?}"
        );
        let n = scanlux_geom::unit_normal(&v).unwrap();
        assert!((n - normal).length() < 1e-12, "winding kept: {n:?}");
    }
}

#[test]
fn a_face_removed_as_covered_cuts_nothing() {
    // X (0, 1, side 1.5) lies inside Z (0, 0, side 4), the same
    // material, and goes; before it went, Y (0, 2, side 2, another
    // material) was to be cut around it. Y stays whole and Z is cut
    // around Y: the union, Z's 16 m², is covered once, with no hole
    // where X was.
    let mut m = [squares(
        0.0,
        false,
        &[(0.0, 1.0, 1.5, 0), (0.0, 2.0, 2.0, 1), (0.0, 0.0, 4.0, 0)],
    )];
    let w = run(&mut m);
    assert!(
        w[0].message.starts_with("1 face(s) inside"),
        "{}",
        w[0].message
    );
    let (all, y) = areas(&m[0], 1);
    assert!((all - 16.0).abs() < 1e-12, "{all}");
    assert!((y - 4.0).abs() < 1e-12, "Y whole: {y}");
}

#[test]
fn many_small_faces_on_a_large_one_cut_it_into_few_pieces() {
    // A 10 m square under a 20 × 20 grid of 0.2 m tiles of another
    // material (0.5 m apart): the square becomes at most 3 more pieces
    // per tile (821 here), covering the rest once.
    let mut sq = vec![(0.0, 0.0, 10.0, 0)];
    for i in 0..20 {
        for j in 0..20 {
            sq.push((0.15 + 0.5 * f64::from(i), 0.15 + 0.5 * f64::from(j), 0.2, 1));
        }
    }
    let mut m = [squares(0.0, false, &sq)];
    let w = run(&mut m);
    assert!(
        w[0].message.contains("; 1 face(s) cut into"),
        "{}",
        w[0].message
    );
    let pieces = m[0].polygons.iter().filter(|p| p.material == 0).count();
    assert!(pieces <= 4 * 400 + 1, "{pieces} pieces");
    let (all, tiles) = areas(&m[0], 1);
    assert!(
        (all - 100.0).abs() < 1e-9 && (tiles - 16.0).abs() < 1e-9,
        "{all} {tiles}"
    );
}
