//! Tests of the scaling split: pieces tile their face and keep its plane
//! and reflectance, shared edges stay conforming, and a split scene renders
//! the same exact image and a crack-free Gouraud one.

use super::*;
use crate::frame::Frame;
use crate::input::SceneLights;
use crate::pipeline::{Job, RenderStats, render};
use crate::report::relative_error;
use crate::settings::{Settings, Shading};
use crate::shading::{Emitter, normal_toward};
use crate::shadows::ShadowedLights;
use scanlux_geom::{Plane, area, newell_normal};
use scanlux_photometry as ph;
use scanlux_scene::Camera;
use scanlux_visibility::Occluders;

/// Relative tolerance on sums of piece areas and on lengths: a few
/// roundings per level of midpoint arithmetic, far below any real gap.
const GEOM_REL: f64 = 1e-12;

/// Exact mode evaluates E at the pixel ray's point on the plane; a piece
/// computes that point from its own first vertex instead of the face's,
/// which moves it by rounding only (~1e-16 m), so E agrees to far better
/// than this (measured: 7.7e-16).
const SAME_IMAGE_REL: f64 = 1e-12;

/// Pixels that must show the same input face split and unsplit: the
/// rasteriser meets the same outlines, but a pixel centre on a
/// silhouette may fall either side of an edge computed from other
/// vertices (measured: all of them).
const SAME_FACE_FRACTION: f64 = 0.99;

fn surface(vertices: Vec<DVec3>, rho: [f64; 3]) -> Surface {
    Surface::new(vertices, rho).unwrap()
}

/// A triangle, a convex quadrilateral that is no parallelogram and a
/// pentagon, in tilted planes away from the origin.
fn faces() -> Vec<Vec<DVec3>> {
    let (u, v, o) = (
        DVec3::new(0.8, 0.1, -0.3).normalize(),
        DVec3::new(0.2, 0.7, 0.9).normalize(),
        DVec3::new(3.0, -1.0, 2.0),
    );
    let p = |x: f64, y: f64| o + x * u + y * (v - v.dot(u) * u).normalize();
    vec![
        vec![p(0.0, 0.0), p(2.0, 0.3), p(0.7, 1.9)],
        vec![p(0.0, 0.0), p(3.0, 0.0), p(2.2, 1.4), p(0.4, 1.0)],
        vec![
            p(0.0, 0.0),
            p(1.0, -0.5),
            p(2.0, 0.4),
            p(1.5, 1.6),
            p(0.2, 1.2),
        ],
    ]
}

/// (edge-function) signed distances of `q` from the edges of convex
/// `poly` in the plane of normal `n`, positive inside.
fn edge_distances(poly: &[DVec3], n: DVec3, q: DVec3) -> Vec<f64> {
    (0..poly.len())
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            (b - a).cross(q - a).dot(n) / (b - a).length()
        })
        .collect()
}

#[test]
fn pieces_tile_the_face_exactly() {
    for face in faces() {
        let n = newell_normal(&face).normalize();
        let plane = Plane::from_polygon(&face).unwrap();
        let size = face
            .iter()
            .map(|p| (*p - face[0]).length())
            .fold(0.0, f64::max);
        for levels in 0..=3u32 {
            let pieces = split_polygon(&face, levels);
            let want = match (face.len(), levels) {
                (_, 0) => 1,
                (3 | 4, k) => 4usize.pow(k),
                (m, k) => 2 * m * 4usize.pow(k - 1),
            };
            assert_eq!(pieces.len(), want, "{}-gon, {levels} levels", face.len());
            // Areas add up to the face's.
            let sum: f64 = pieces.iter().map(|p| area(p)).sum();
            assert!(
                (sum - area(&face)).abs() <= GEOM_REL * area(&face),
                "area {sum} vs {}",
                area(&face)
            );
            for p in &pieces {
                // Coplanar, same winding, convex.
                for q in p {
                    assert!(plane.signed_distance(*q).abs() <= GEOM_REL * size);
                }
                assert!(newell_normal(p).dot(n) > 0.0);
                for i in 0..p.len() {
                    let (a, b, c) = (p[i], p[(i + 1) % p.len()], p[(i + 2) % p.len()]);
                    let turn = (b - a).cross(c - b).dot(n);
                    assert!(turn >= -GEOM_REL * size * size, "reflex corner {turn}");
                }
            }
            // Every sample point of the face lies strictly inside exactly
            // one piece (samples within `eps` of a piece edge are skipped):
            // no gap, no overlap.
            let eps = 1e-9 * size;
            let (mut checked, mut total) = (0, 0);
            for t in 1..face.len() - 1 {
                let (a, b, c) = (face[0], face[t], face[t + 1]);
                for i in 0..40 {
                    for j in 0..40 {
                        let s = (f64::from(i) + 0.379_1) / 40.0;
                        let r = (f64::from(j) + 0.617_3) / 40.0;
                        if s + r >= 1.0 {
                            continue;
                        }
                        total += 1;
                        let q = a + s * (b - a) + r * (c - a);
                        let d: Vec<Vec<f64>> =
                            pieces.iter().map(|p| edge_distances(p, n, q)).collect();
                        if d.iter().flatten().any(|x| x.abs() <= eps) {
                            continue;
                        }
                        let inside = d.iter().filter(|e| e.iter().all(|x| *x > 0.0)).count();
                        assert_eq!(inside, 1, "sample {q} in {inside} pieces");
                        checked += 1;
                    }
                }
            }
            assert!(checked * 10 > total * 9, "{checked} of {total} samples");
        }
    }
}

#[test]
fn pieces_keep_the_plane_and_reflectance_of_their_face() {
    let surfaces: Vec<Surface> = faces()
        .into_iter()
        .enumerate()
        .map(|(k, f)| surface(f, [0.1 * k as f64, 0.5, 0.9]))
        .collect();
    let split = split_surfaces(&surfaces, 2);
    assert_eq!(split.surfaces.len(), 16 + 16 + 40);
    assert_eq!(split.parent.len(), split.surfaces.len());
    for (piece, &f) in split.surfaces.iter().zip(&split.parent) {
        let face = &surfaces[f as usize];
        assert_eq!(piece.plane, face.plane);
        assert_eq!(piece.rho, face.rho);
    }
    // Pieces of a face are consecutive, faces in input order.
    assert!(split.parent.windows(2).all(|w| w[0] <= w[1]));
    let unsplit = split_surfaces(&surfaces, 0);
    assert_eq!(unsplit.surfaces, surfaces);
}

/// No vertex of any piece lies inside an edge of another, and the two
/// sides of an edge the input faces share carry the same vertices, bit
/// for bit (what the Gouraud subdivision's T-junction matching keys on).
#[test]
fn shared_edges_stay_conforming() {
    // A quadrilateral, a triangle on its edge (b, c) and a pentagon on
    // the triangle's other edge (c, e), the shared edges in opposite
    // directions as in a consistently wound mesh.
    let (a, b, c, d) = (
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(2.0, 0.1, 0.0),
        DVec3::new(2.3, 1.7, 0.2),
        DVec3::new(-0.2, 1.2, 0.1),
    );
    let e = DVec3::new(3.9, 0.4, 1.1);
    let pentagon = vec![
        c,
        e,
        DVec3::new(4.5, 2.0, 1.5),
        DVec3::new(3.6, 3.0, 1.2),
        DVec3::new(2.6, 2.6, 0.6),
    ];
    let input = [vec![a, b, c, d], vec![b, e, c], pentagon];
    let levels = 3;
    let pieces: Vec<Vec<DVec3>> = input
        .iter()
        .flat_map(|f| split_polygon(f, levels))
        .collect();
    let vertices: Vec<DVec3> = pieces.iter().flatten().copied().collect();
    for p in &pieces {
        for i in 0..p.len() {
            let (s, t) = (p[i], p[(i + 1) % p.len()]);
            let len = (t - s).length();
            for &q in &vertices {
                let along = (q - s).dot(t - s) / (len * len);
                let off = (q - s).cross(t - s).length() / len;
                let inside = along > GEOM_REL && along < 1.0 - GEOM_REL;
                assert!(
                    !(inside && off <= GEOM_REL * len),
                    "T-junction: {q} inside edge {s}–{t}"
                );
            }
        }
    }
    // The shared edges, seen from both faces.
    let on_edge = |face: usize, s: DVec3, t: DVec3| {
        let mut pts: Vec<[u64; 3]> = split_polygon(&input[face], levels)
            .into_iter()
            .flatten()
            .filter(|&q| {
                let len = (t - s).length();
                (q - s).cross(t - s).length() <= GEOM_REL * len * len
                    && (q - s).dot(t - s) >= 0.0
                    && (q - t).dot(s - t) >= 0.0
            })
            .map(|q| q.to_array().map(f64::to_bits))
            .collect();
        pts.sort_unstable();
        pts.dedup();
        pts
    };
    let bc = on_edge(0, b, c);
    assert_eq!(bc.len(), (1 << levels) + 1);
    assert_eq!(bc, on_edge(1, c, b));
    let ce = on_edge(1, c, e);
    assert_eq!(ce.len(), (1 << levels) + 1);
    assert_eq!(ce, on_edge(2, e, c));
}

/// A closed 4 × 3 × 4 m room (quadrilaterals meeting edge to edge), a
/// box and a pyramid of triangles on the floor; a spot (hard shadows),
/// a tube and a ceiling panel (soft shadows).
fn room() -> (Vec<Surface>, Vec<Emitter>, SceneLights) {
    let p = DVec3::new;
    let corner = |x: f64, y: f64, z: f64| p(4.0 * x, 3.0 * y, 4.0 * z);
    let (c000, c100, c110, c010) = (
        corner(0., 0., 0.),
        corner(1., 0., 0.),
        corner(1., 1., 0.),
        corner(0., 1., 0.),
    );
    let (c001, c101, c111, c011) = (
        corner(0., 0., 1.),
        corner(1., 0., 1.),
        corner(1., 1., 1.),
        corner(0., 1., 1.),
    );
    let wall = [0.7; 3];
    let mut s = vec![
        surface(vec![c000, c001, c101, c100], [0.4, 0.35, 0.3]), // floor
        surface(vec![c010, c110, c111, c011], [0.85; 3]),        // ceiling
        surface(vec![c000, c100, c110, c010], wall),             // back
        surface(vec![c001, c011, c111, c101], wall),             // front
        surface(vec![c000, c010, c011, c001], wall),             // left
        surface(vec![c100, c101, c111, c110], wall),             // right
    ];
    let (lo, hi) = (p(0.8, 0.0, 0.8), p(1.6, 0.9, 1.5));
    let b = |x: bool, y: bool, z: bool| {
        p(
            if x { hi.x } else { lo.x },
            if y { hi.y } else { lo.y },
            if z { hi.z } else { lo.z },
        )
    };
    let (f, t) = (false, true);
    let red = [0.6, 0.3, 0.2];
    for q in [
        [b(f, t, f), b(t, t, f), b(t, t, t), b(f, t, t)],
        [b(f, f, f), b(f, t, f), b(t, t, f), b(t, f, f)],
        [b(f, f, t), b(t, f, t), b(t, t, t), b(f, t, t)],
        [b(f, f, f), b(f, f, t), b(f, t, t), b(f, t, f)],
        [b(t, f, f), b(t, t, f), b(t, t, t), b(t, f, t)],
    ] {
        s.push(surface(q.to_vec(), red));
    }
    let apex = p(2.8, 1.2, 1.6);
    let base = [
        p(2.3, 0.0, 1.1),
        p(3.3, 0.0, 1.1),
        p(3.3, 0.0, 2.1),
        p(2.3, 0.0, 2.1),
    ];
    for i in 0..4 {
        s.push(surface(vec![base[i], base[(i + 1) % 4], apex], [0.5; 3]));
    }
    let panel = vec![
        p(1.5, 2.95, 2.5),
        p(2.5, 2.95, 2.5),
        p(2.5, 2.95, 3.3),
        p(1.5, 2.95, 3.3),
    ];
    let lights = vec![
        ph::Light::Point(
            ph::PointSource::new(
                p(2.0, 2.8, 1.2),
                DVec3::NEG_Y,
                None,
                ph::Distribution::Spot(
                    ph::Spot::new(600.0, 25f64.to_radians(), 40f64.to_radians()).unwrap(),
                ),
            )
            .unwrap(),
        ),
        ph::Light::Linear(ph::LinearSource::new(p(0.5, 2.8, 3.0), p(3.5, 2.8, 3.0), 80.0).unwrap()),
        ph::Light::Area(ph::AreaSource::new(panel.clone(), 1500.0).unwrap()),
    ];
    let emitters = vec![Emitter {
        vertices: panel,
        luminance: [1500.0; 3],
    }];
    let colors = vec![[1.0; 3]; lights.len()];
    (s, emitters, SceneLights::new(lights, colors))
}

/// Renders `surfaces` of the room with exact shadows at 64 × 48.
fn render_room(surfaces: &[Surface], shading: Shading) -> (Frame, RenderStats) {
    let (_, emitters, lights) = room();
    let occluders = Occluders::new(surfaces.iter().map(|f| f.vertices.clone()).collect());
    let eye = DVec3::new(3.6, 2.2, 3.8);
    let normals: Vec<DVec3> = surfaces.iter().map(|f| normal_toward(f, eye)).collect();
    let lights = ShadowedLights::planned(&lights, &occluders, &normals);
    let job = Job {
        surfaces,
        emitters: &emitters,
        lights: &lights,
        indirect: None,
        camera: Camera::new(eye, DVec3::new(1.5, 0.6, 0.8), DVec3::Y, 75.0, (64, 48)).unwrap(),
        settings: Settings {
            shading,
            tolerance: 0.01,
            ambient: 0.0,
            samples: 1,
            light_skip: true,
            indirect_interpolation: 0.0,
        },
    };
    render(&job, &crate::progress::Quiet)
}

#[test]
fn split_scene_renders_the_same_exact_image() {
    let (surfaces, _, _) = room();
    let (reference, _) = render_room(&surfaces, Shading::Exact);
    let split = split_surfaces(&surfaces, 2);
    assert_eq!(split.surfaces.len(), 16 * surfaces.len());
    let (mut frame, _) = render_room(&split.surfaces, Shading::Exact);
    // Name the face each pixel shows by its input face (sources keep
    // their ids, shifted past the surfaces).
    let (n_in, n_split) = (surfaces.len() as u32, split.surfaces.len() as u32);
    for id in frame.face.iter_mut().flatten() {
        *id = if *id < n_split {
            split.parent[*id as usize]
        } else {
            *id - n_split + n_in
        };
    }
    let same_face = (0..frame.face.len())
        .filter(|&k| frame.face[k] == reference.face[k])
        .count();
    assert!(
        same_face as f64 >= SAME_FACE_FRACTION * frame.face.len() as f64,
        "{same_face} of {} pixels show the same face",
        frame.face.len()
    );
    let err = relative_error(&reference, &frame, 0.0);
    assert!(
        err.pixels * 2 > frame.face.len(),
        "{} pixels compared",
        err.pixels
    );
    assert!(
        err.max_rel <= SAME_IMAGE_REL,
        "max relative difference {}",
        err.max_rel
    );
    // The scene is lit where it is compared (the check is not of zeros).
    let lit = (0..frame.illuminance.len())
        .filter(|&k| reference.illuminance[k] > 1.0)
        .count();
    assert!(lit * 2 > frame.face.len(), "{lit} lit pixels");
}

#[test]
fn split_closed_room_renders_without_cracks_in_gouraud_mode() {
    let (surfaces, _, _) = room();
    let split = split_surfaces(&surfaces, 2);
    let (frame, stats) = render_room(&split.surfaces, Shading::Gouraud);
    assert!(stats.subdivision.is_some());
    // The eye is inside a closed room: every pixel shows a surface.
    let holes = frame.face.iter().filter(|f| f.is_none()).count();
    assert_eq!(holes, 0, "{holes} pixels see through a crack");
}
