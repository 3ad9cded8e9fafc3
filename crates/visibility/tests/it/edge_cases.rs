//! Analytic scenes for the edge cases of the issue, and occluder fusion.
//!
//! Receiver P at the origin with normal +y, tube from (−1, 2, 0) to
//! (1, 2, 0) (t = (x + 1)/2), area source the square y = 2, |x|, |z| ≤ 1
//! (area 4), lit side down. Expected values are worked out by hand in each
//! test's comment.

use scanlux_geom::{DVec3, polygon};
use scanlux_photometry::{Light, LinearSource};
use scanlux_visibility::{Occluders, SourceGeometry, SourcePlan};

const P: DVec3 = DVec3::ZERO;
const N: DVec3 = DVec3::Y;
const A: DVec3 = DVec3::new(-1.0, 2.0, 0.0);
const B: DVec3 = DVec3::new(1.0, 2.0, 0.0);
/// Exact answers survive only rounding.
const EXACT: f64 = 1e-12;

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

fn area_source() -> Vec<DVec3> {
    // Counter-clockwise seen from below (normal −y).
    vec![
        v(-1.0, 2.0, -1.0),
        v(1.0, 2.0, -1.0),
        v(1.0, 2.0, 1.0),
        v(-1.0, 2.0, 1.0),
    ]
}

/// The six faces of the box [lo, hi], outward counter-clockwise.
fn box_faces(lo: DVec3, hi: DVec3) -> Vec<Vec<DVec3>> {
    let c = |i: usize| {
        v(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    [
        [0, 4, 6, 2], // x = lo
        [1, 3, 7, 5], // x = hi
        [0, 1, 5, 4], // y = lo
        [2, 6, 7, 3], // y = hi
        [0, 2, 3, 1], // z = lo
        [4, 5, 7, 6], // z = hi
    ]
    .iter()
    .map(|f| f.iter().map(|&i| c(i)).collect())
    .collect()
}

fn visible_area(occ: &Occluders, p: DVec3, n: DVec3) -> f64 {
    occ.area_visible_pieces(p, n, &area_source(), None)
        .iter()
        .map(|(piece, sign)| sign * polygon::area(piece))
        .sum()
}

fn assert_intervals(got: &[(f64, f64)], want: &[(f64, f64)]) {
    assert_eq!(got.len(), want.len(), "got {got:?}, want {want:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() <= EXACT && (g.1 - w.1).abs() <= EXACT,
            "got {got:?}, want {want:?}"
        );
    }
}

#[test]
fn occluder_touching_the_source() {
    // Plate x = 0.5, y ∈ [1, 2]: its top edge touches the tube at x = 0.5.
    // Rays to (x, 2, 0) cross x = 0.5 at y = 1/x ∈ [1, 2) for x ∈ (0.5, 1]:
    // hidden t ∈ [0.75, 1]. Area: hidden x ∈ [0.5, 1], visible 1.5 × 2 = 3.
    let plate = vec![
        v(0.5, 1.0, -1.0),
        v(0.5, 2.0, -1.0),
        v(0.5, 2.0, 1.0),
        v(0.5, 1.0, 1.0),
    ];
    let occ = Occluders::new(vec![plate]);
    assert_intervals(
        &occ.linear_visible_intervals(P, N, A, B, None),
        &[(0.0, 0.75)],
    );
    assert!((visible_area(&occ, P, N) - 3.0).abs() <= EXACT);
    // A plate lying in the tube's own plane y = 2 and touching it: the rays
    // end on it, so it hides nothing.
    let level = vec![
        v(0.0, 2.0, -0.5),
        v(2.0, 2.0, -0.5),
        v(2.0, 2.0, 0.5),
        v(0.0, 2.0, 0.5),
    ];
    let occ = Occluders::new(vec![level]);
    assert_intervals(
        &occ.linear_visible_intervals(P, N, A, B, None),
        &[(0.0, 1.0)],
    );
    assert!((visible_area(&occ, P, N) - 4.0).abs() <= EXACT);
    assert!(occ.point_visible(P, N, v(0.5, 2.0, 0.0), None));
}

#[test]
fn occluder_behind_the_source() {
    let plate = vec![
        v(-3.0, 3.0, -3.0),
        v(-3.0, 3.0, 3.0),
        v(3.0, 3.0, 3.0),
        v(3.0, 3.0, -3.0),
    ];
    let occ = Occluders::new(vec![plate]);
    assert_intervals(
        &occ.linear_visible_intervals(P, N, A, B, None),
        &[(0.0, 1.0)],
    );
    assert!((visible_area(&occ, P, N) - 4.0).abs() <= EXACT);
    assert!(occ.point_visible(P, N, v(0.0, 2.0, 0.0), None));
}

#[test]
fn occluder_crossing_the_receiver_plane() {
    // Plate x = 0.5, y ∈ [−1, 1.5]: rays to (x, 2, 0) cross it at y = 1/x,
    // ≤ 1.5 for x ≥ 2/3: hidden t ∈ [5/6, 1]. Area: hidden x ∈ [2/3, 1] for
    // every z (crossing z·0.5/x within the plate): visible (5/3)·2 = 10/3.
    let plate = vec![
        v(0.5, -1.0, -1.0),
        v(0.5, 1.5, -1.0),
        v(0.5, 1.5, 1.0),
        v(0.5, -1.0, 1.0),
    ];
    let occ = Occluders::new(vec![plate]);
    assert_intervals(
        &occ.linear_visible_intervals(P, N, A, B, None),
        &[(0.0, 5.0 / 6.0)],
    );
    assert!((visible_area(&occ, P, N) - 10.0 / 3.0).abs() <= EXACT);
}

#[test]
fn receiver_on_the_occluders_edge_and_coplanar_with_its_base() {
    // Box [0,1]×[0,1]×[−1,1] on the floor; P is on the bottom edge of its
    // wall x = 0, and in the plane of its bottom face. Rays to (x, 2, z),
    // x > 0, run inside the box at once and leave through its top: hidden
    // t ∈ [0.5, 1]; area: visible x ∈ [−1, 0], i.e. 2.
    let faces = box_faces(v(0.0, 0.0, -1.0), v(1.0, 1.0, 1.0));
    let occ = Occluders::new(faces.clone());
    assert_intervals(
        &occ.linear_visible_intervals(P, N, A, B, None),
        &[(0.0, 0.5)],
    );
    assert!((visible_area(&occ, P, N) - 2.0).abs() <= EXACT);
    assert!(occ.point_visible(P, N, v(-0.5, 2.0, 0.0), None));
    assert!(!occ.point_visible(P, N, v(0.5, 2.0, 0.0), None));
    // The same a rounding error away from the edge gives the same answer.
    for offset in [
        v(1e-15, 0.0, 0.0),
        v(-1e-15, 1e-16, 0.0),
        v(0.0, 1e-15, 1e-15),
    ] {
        let p = P + offset;
        assert_intervals(
            &occ.linear_visible_intervals(p, N, A, B, None),
            &[(0.0, 0.5)],
        );
        assert!((visible_area(&occ, p, N) - 2.0).abs() <= EXACT);
    }
    // A plate through P (its edge at P, tilted): a plane through the
    // receiver can only hold rays, never cross them, so it hides nothing.
    let tilted = vec![
        v(0.0, 0.0, -1.0),
        v(0.0, 0.0, 1.0),
        v(1.0, 1.0, 1.0),
        v(1.0, 1.0, -1.0),
    ];
    let occ = Occluders::new(vec![tilted]);
    assert_intervals(
        &occ.linear_visible_intervals(P, N, A, B, None),
        &[(0.0, 1.0)],
    );
    assert!((visible_area(&occ, P, N) - 4.0).abs() <= EXACT);
}

#[test]
fn coplanar_receiver_and_occluder() {
    // A floor quad under the receiver (another face) and a plate lying in
    // the light triangle's plane z = 0: neither shadows.
    let floor = vec![
        v(-5.0, 0.0, -5.0),
        v(-5.0, 0.0, 5.0),
        v(5.0, 0.0, 5.0),
        v(5.0, 0.0, -5.0),
    ];
    let in_light_plane = vec![
        v(-0.5, 0.5, 0.0),
        v(0.5, 0.5, 0.0),
        v(0.5, 1.0, 0.0),
        v(-0.5, 1.0, 0.0),
    ];
    let occ = Occluders::new(vec![floor, in_light_plane]);
    assert_intervals(
        &occ.linear_visible_intervals(P, N, A, B, None),
        &[(0.0, 1.0)],
    );
    assert!((visible_area(&occ, P, N) - 4.0).abs() <= EXACT);
    assert!(occ.point_visible(P, N, v(0.0, 2.0, 0.0), None));
    // The in-plane plate contains the segment to (0, 2, 0): coplanar, no hit.
    assert!(occ.point_visible(P, N, v(0.0, 0.75, 0.0) * 2.0, None));
}

#[test]
fn shared_edges_do_not_leak() {
    // Two triangles sharing the diagonal of a square over P: the ray through
    // the diagonal is blocked, as are rays through the square's interior.
    let a = vec![v(-1.0, 1.0, -1.0), v(1.0, 1.0, -1.0), v(1.0, 1.0, 1.0)];
    let b = vec![v(-1.0, 1.0, -1.0), v(1.0, 1.0, 1.0), v(-1.0, 1.0, 1.0)];
    let occ = Occluders::new(vec![a, b]);
    assert!(!occ.point_visible(P, N, v(0.0, 2.0, 0.0), None));
    assert!(!occ.point_visible(P, N, v(0.6, 2.0, 0.6), None));
    assert!(!occ.point_visible(P, N, v(0.3, 2.0, -0.7), None));
    // The tube is hidden wholly: the two halves' intervals meet at t = 0.5.
    assert!(occ.linear_visible_intervals(P, N, A, B, None).is_empty());
    assert!(visible_area(&occ, P, N).abs() <= EXACT);
    // Ignoring one face re-opens its half.
    assert!(occ.point_visible(P, N, v(0.6, 2.0, -0.6), Some(0)));
}

#[test]
fn occluder_fusion_two_boxes_hide_a_tube_neither_hides_alone() {
    // Box L hides rays to x ∈ [−1, 0.1], box R rays to x ∈ [−0.1, 1]; at
    // y ∈ [1, 1.2] a ray to (x, 2, 0) is at x/2 … 0.6x.
    let left = box_faces(v(-0.62, 1.0, -0.2), v(0.06, 1.2, 0.2));
    let right = box_faces(v(-0.06, 1.0, -0.2), v(0.62, 1.2, 0.2));
    let only_left = Occluders::new(left.clone());
    let only_right = Occluders::new(right.clone());
    assert!(
        !only_left
            .linear_visible_intervals(P, N, A, B, None)
            .is_empty()
    );
    assert!(
        !only_right
            .linear_visible_intervals(P, N, A, B, None)
            .is_empty()
    );
    let both = Occluders::new(left.into_iter().chain(right).collect());
    assert!(both.linear_visible_intervals(P, N, A, B, None).is_empty());
    // And in lux: each box alone lets light through, together none.
    let tube = Light::Linear(LinearSource::new(A, B, 100.0).unwrap());
    assert!(only_left.visible_illuminance(P, N, &tube, None) > 0.0);
    assert!(only_right.visible_illuminance(P, N, &tube, None) > 0.0);
    assert_eq!(both.visible_illuminance(P, N, &tube, None), 0.0);
    // With a plan (the receiver is a floor face, id 12).
    let mut faces: Vec<Vec<DVec3>> = box_faces(v(-0.62, 1.0, -0.2), v(0.06, 1.2, 0.2));
    faces.extend(box_faces(v(-0.06, 1.0, -0.2), v(0.62, 1.2, 0.2)));
    faces.push(vec![
        v(-1.0, 0.0, -1.0),
        v(-1.0, 0.0, 1.0),
        v(1.0, 0.0, 1.0),
        v(1.0, 0.0, -1.0),
    ]);
    let occ = Occluders::new(faces);
    let plan = SourcePlan::new(&occ, SourceGeometry::Linear { a: A, b: B }, &[], None);
    let normals: Vec<DVec3> = (0..13).map(|_| DVec3::Y).collect();
    let plan_up = SourcePlan::new(&occ, SourceGeometry::Linear { a: A, b: B }, &normals, None);
    for plan in [&plan, &plan_up] {
        let part = plan.visible_part(12, P, N);
        assert!(part.is_dark(), "{part:?}");
    }
    // The area source is not hidden by the thin boxes: fusion of their
    // shadows still leaves the parts beyond |z| > 0.4.
    let area = visible_area(&both, P, N);
    assert!(area > 0.0 && area < 4.0);
}

#[test]
fn receiver_on_the_source_line_and_in_the_source_plane() {
    let plate = vec![
        v(0.5, 1.0, -1.0),
        v(0.5, 2.0, -1.0),
        v(0.5, 2.0, 1.0),
        v(0.5, 1.0, 1.0),
    ];
    let occ = Occluders::new(vec![plate]);
    // On the tube's axis beyond B: degenerate light triangle; the answer is
    // well formed (the kernel gives E = 0 there anyway).
    let p = v(3.0, 2.0, 0.0);
    for n in [DVec3::NEG_X, DVec3::Y, v(-1.0, 1.0, 0.3).normalize()] {
        let iv = occ.linear_visible_intervals(p, n, A, B, None);
        assert!(
            iv.iter()
                .all(|&(a, b)| (0.0..=1.0).contains(&a) && a <= b && b <= 1.0)
        );
    }
    // In the area source's plane, and behind it: nothing is seen.
    assert!(
        occ.area_visible_pieces(v(3.0, 2.0, 0.0), DVec3::NEG_X, &area_source(), None)
            .is_empty()
    );
    assert!(
        occ.area_visible_pieces(v(0.0, 3.0, 0.0), DVec3::NEG_Y, &area_source(), None)
            .is_empty()
    );
    // Receiver plane cutting the source: only the front part is seen.
    let iv = occ.linear_visible_intervals(v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), A, B, None);
    assert_intervals(&iv, &[(0.5, 0.75)]);
    let half: f64 = occ
        .area_visible_pieces(P, DVec3::X, &area_source(), None)
        .iter()
        .map(|(piece, s)| s * polygon::area(piece))
        .sum();
    assert!((half - 1.0).abs() <= EXACT, "{half}");
}

#[test]
fn degenerate_receivers_never_give_nan() {
    use scanlux_photometry::AreaSource;
    let plate = vec![
        v(0.5, 1.0, -1.0),
        v(0.5, 2.0, -1.0),
        v(0.5, 2.0, 1.0),
        v(0.5, 1.0, 1.0),
    ];
    let occ = Occluders::new(vec![
        plate.clone(),
        box_faces(v(-0.3, 0.5, -0.3), v(0.0, 0.8, 0.3))[3].clone(),
    ]);
    let tube = Light::Linear(LinearSource::new(A, B, 100.0).unwrap());
    let panel = Light::Area(AreaSource::new(area_source(), 500.0).unwrap());
    let mut receivers = vec![A, B, (A + B) * 0.5, v(3.0, 2.0, 0.0), P];
    receivers.extend(area_source());
    receivers.extend(plate.iter().copied());
    receivers.push(v(0.0, 2.0, 1.0));
    receivers.push(v(0.0, 2.0 - 1e-300, 0.0));
    for p in receivers {
        for n in [
            DVec3::Y,
            DVec3::NEG_Y,
            DVec3::X,
            v(1.0, 1.0, 1.0).normalize(),
        ] {
            for light in [&tube, &panel] {
                let e = occ.visible_illuminance(p, n, light, None);
                assert!(e.is_finite() && e >= 0.0, "{p} {n}: {e}");
            }
            for iv in occ.linear_visible_intervals(p, n, A, B, None) {
                assert!(iv.0.is_finite() && iv.1.is_finite() && iv.0 <= iv.1);
            }
        }
    }
}

/// The plate y = 1, x ∈ [x0, x1], z ∈ [−3, 3], as `k`×`k` quads each split
/// into two triangles (a mesh with many shared edges).
fn tessellated_plate(x0: f64, x1: f64, k: usize) -> Vec<Vec<DVec3>> {
    let mut out = Vec::new();
    for i in 0..k {
        for j in 0..k {
            let (xa, xb) = (
                x0 + (x1 - x0) * i as f64 / k as f64,
                x0 + (x1 - x0) * (i + 1) as f64 / k as f64,
            );
            let (za, zb) = (
                -3.0 + 6.0 * j as f64 / k as f64,
                -3.0 + 6.0 * (j + 1) as f64 / k as f64,
            );
            out.push(vec![v(xa, 1.0, za), v(xb, 1.0, za), v(xb, 1.0, zb)]);
            out.push(vec![v(xa, 1.0, za), v(xb, 1.0, zb), v(xa, 1.0, zb)]);
        }
    }
    out
}

#[test]
fn tessellated_occluders_leave_no_cracks() {
    // Whole plate: every ray to the tube and the panel passes through the
    // mesh, many of them near its 288 shared edges.
    let occ = Occluders::new(tessellated_plate(-3.0, 3.0, 12));
    assert!(occ.linear_visible_intervals(P, N, A, B, None).is_empty());
    assert!(visible_area(&occ, P, N).abs() <= EXACT);
    for x in [-0.9, -0.5, 0.0, 0.5, 0.9] {
        // Points whose rays cross the mesh exactly on shared edges or
        // vertices (x/2 on the 0.5 grid).
        assert!(
            !occ.point_visible(P, N, v(x, 2.0, 0.0), None),
            "leak at x = {x}"
        );
        assert!(
            !occ.point_visible(P, N, v(x, 2.0, x), None),
            "leak at x = z = {x}"
        );
    }
    // Half plate up to x = 0.25: rays to (x, 2, z) cross y = 1 at x/2, so
    // the tube is seen for x ≥ 0.5 (t ≥ 0.75) and the panel for x ≥ 0.5.
    let occ = Occluders::new(tessellated_plate(-3.0, 0.25, 12));
    assert_intervals(
        &occ.linear_visible_intervals(P, N, A, B, None),
        &[(0.75, 1.0)],
    );
    assert!((visible_area(&occ, P, N) - 1.0).abs() <= EXACT);
}

#[test]
fn occluder_touching_the_light_triangle_plane_hides_the_same_from_either_side() {
    // The light triangle (P, A, B) lies in z = 0. A box standing on that
    // plane (z ∈ [0, 1]) and its mirror image (z ∈ [−1, 0]) touch it along
    // the edges of their faces; the rays through those edges are blocked
    // (as point queries say), so both hide the same interval: the rays
    // through the box's footprint x ∈ ±0.25, y ∈ [0.9, 1.1] reach the source
    // (y = 2) at |x| ≤ 0.25·2/0.9, i.e. t = 0.5 ± 0.25/0.9.
    let half = 0.25 / 0.9;
    for (lo, hi) in [(0.0, 1.0), (-1.0, 0.0)] {
        let occ = Occluders::new(box_faces(v(-0.25, 0.9, lo), v(0.25, 1.1, hi)));
        assert_intervals(
            &occ.linear_visible_intervals(P, N, A, B, None),
            &[(0.0, 0.5 - half), (0.5 + half, 1.0)],
        );
        assert!(!occ.point_visible(P, N, v(0.0, 2.0, 0.0), None));
    }
}
