//! Property tests (proptest) of coverage, shifting, depth order and
//! interpolation.

use proptest::prelude::*;
use scanlux_geom::{DVec3, DVec4};
use scanlux_raster::{CountSink, FaceDepthBuffer, HiddenSurface, Polygon, Rasterizer, Vertex};

use crate::common::{Camera, robust_inside};
use crate::oracle::{self, ONE, Outline};

const W: u32 = 48;
const H: u32 = 40;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: 64,
        ..ProptestConfig::default()
    }
}

/// A vertex at grid position `(x, y)` (1/256 px) of a `W`×`H` image, `w = 1`.
fn grid_vertex(p: (i64, i64), z: f64) -> Vertex<0> {
    let (px, py) = (p.0 as f64 / ONE as f64, p.1 as f64 / ONE as f64);
    Vertex::new(
        DVec4::new(
            2.0 * px / f64::from(W) - 1.0,
            1.0 - 2.0 * py / f64::from(H),
            z,
            1.0,
        ),
        [],
    )
}

fn to_vertices(outline: &[(i64, i64)]) -> Vec<Vertex<0>> {
    outline.iter().map(|&p| grid_vertex(p, 0.0)).collect()
}

/// A grid coordinate in `lo..hi` pixels: half the time on the 1/256 grid,
/// half the time on whole and half pixels, so that vertices and edges often
/// pass exactly through pixel centres and the tie rules are exercised.
fn coord(lo: i64, hi: i64) -> impl Strategy<Value = i64> {
    prop_oneof![
        lo * ONE..hi * ONE,
        (lo * 2..hi * 2).prop_map(|v| v * ONE / 2)
    ]
}

/// Rectangles (x0, y0, x1, y1) in grid units, partly outside the image.
fn rectangle() -> impl Strategy<Value = (i64, i64, i64, i64)> {
    (coord(-6, 40), coord(-6, 32), coord(2, 30), coord(2, 26))
        .prop_map(|(x0, y0, dx, dy)| (x0, y0, x0 + dx, y0 + dy))
}

/// Sorted distinct cut positions strictly inside `lo..hi`.
fn cuts(lo: i64, hi: i64, n: usize, raw: &[u32]) -> Vec<i64> {
    let mut c: Vec<i64> = raw
        .iter()
        .take(n)
        .map(|&r| {
            let v = lo + 1 + i64::from(r >> 1) % (hi - lo - 1).max(1);
            // Odd draws snap to a half pixel (through pixel centres or between them).
            if r & 1 == 1 {
                v - v.rem_euclid(ONE / 2)
            } else {
                v
            }
        })
        .filter(|&v| v > lo && v < hi)
        .collect();
    c.sort_unstable();
    c.dedup();
    c
}

/// A tessellation of the rectangle into polygons sharing edges exactly.
#[derive(Clone, Debug)]
enum Tiling {
    /// Triangles from an interior point to consecutive boundary points.
    Fan,
    /// A zig-zag strip of triangles between the top and bottom sides.
    Strip,
    /// A grid of quads, each possibly split along a diagonal.
    Grid,
}

fn tessellate(r: (i64, i64, i64, i64), tiling: &Tiling, raw: &[u32]) -> Vec<Outline> {
    let (x0, y0, x1, y1) = r;
    match tiling {
        Tiling::Fan => {
            let cx = x0 + 1 + i64::from(raw[0]) % (x1 - x0 - 1);
            let cy = y0 + 1 + i64::from(raw[1]) % (y1 - y0 - 1);
            let mut ring = vec![(x0, y0)];
            ring.extend(cuts(x0, x1, 3, &raw[2..]).into_iter().map(|x| (x, y0)));
            ring.push((x1, y0));
            ring.extend(cuts(y0, y1, 3, &raw[5..]).into_iter().map(|y| (x1, y)));
            ring.push((x1, y1));
            ring.extend(
                cuts(x0, x1, 3, &raw[8..])
                    .into_iter()
                    .rev()
                    .map(|x| (x, y1)),
            );
            ring.push((x0, y1));
            ring.extend(
                cuts(y0, y1, 3, &raw[11..])
                    .into_iter()
                    .rev()
                    .map(|y| (x0, y)),
            );
            (0..ring.len())
                .map(|k| vec![(cx, cy), ring[k], ring[(k + 1) % ring.len()]])
                .collect()
        }
        Tiling::Strip => {
            let mut top = vec![x0];
            top.extend(cuts(x0, x1, 5, &raw[0..]));
            top.push(x1);
            let mut bottom = vec![x0];
            bottom.extend(cuts(x0, x1, 5, &raw[5..]));
            bottom.push(x1);
            let mut tris = Vec::new();
            let (mut a, mut b) = (0, 0);
            while a + 1 < top.len() || b + 1 < bottom.len() {
                let advance_top = b + 1 >= bottom.len()
                    || (a + 1 < top.len() && raw[(a + b) % raw.len()].is_multiple_of(2));
                if advance_top {
                    tris.push(vec![(top[a], y0), (top[a + 1], y0), (bottom[b], y1)]);
                    a += 1;
                } else {
                    tris.push(vec![(top[a], y0), (bottom[b + 1], y1), (bottom[b], y1)]);
                    b += 1;
                }
            }
            tris
        }
        Tiling::Grid => {
            let mut xs = vec![x0];
            xs.extend(cuts(x0, x1, 4, &raw[0..]));
            xs.push(x1);
            let mut ys = vec![y0];
            ys.extend(cuts(y0, y1, 4, &raw[4..]));
            ys.push(y1);
            let mut polys = Vec::new();
            for (jy, yw) in ys.windows(2).enumerate() {
                for (ix, xw) in xs.windows(2).enumerate() {
                    let c = [
                        (xw[0], yw[0]),
                        (xw[1], yw[0]),
                        (xw[1], yw[1]),
                        (xw[0], yw[1]),
                    ];
                    match raw[(ix + 3 * jy) % raw.len()] % 3 {
                        0 => polys.push(c.to_vec()),
                        1 => {
                            polys.push(vec![c[0], c[1], c[2]]);
                            polys.push(vec![c[0], c[2], c[3]]);
                        }
                        _ => {
                            polys.push(vec![c[0], c[1], c[3]]);
                            polys.push(vec![c[1], c[2], c[3]]);
                        }
                    }
                }
            }
            polys
        }
    }
}

fn tiling() -> impl Strategy<Value = Tiling> {
    prop_oneof![Just(Tiling::Fan), Just(Tiling::Strip), Just(Tiling::Grid)]
}

/// A star-shaped (possibly concave) simple polygon on the grid: vertices at
/// increasing angles around a centre with random radii.
fn star_polygon() -> impl Strategy<Value = Outline> {
    (
        coord(4, 44),
        coord(4, 36),
        prop::collection::vec((0.2f64..1.0, 1.0f64..20.0), 3..12),
    )
        .prop_map(|(cx, cy, spokes)| {
            let total: f64 = spokes.iter().map(|s| s.0).sum();
            let mut angle = 0.0;
            spokes
                .iter()
                .map(|&(da, r)| {
                    angle += da / total * std::f64::consts::TAU;
                    let g = |v: f64| (v * ONE as f64).round() as i64;
                    (cx + g(r * angle.cos()), cy + g(r * angle.sin()))
                })
                .collect()
        })
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn tessellated_rectangle_covers_each_centre_inside_exactly_once(
        r in rectangle(), t in tiling(), raw in prop::collection::vec(any::<u32>(), 16),
    ) {
        let outlines = tessellate(r, &t, &raw);
        let verts: Vec<_> = outlines.iter().map(|o| to_vertices(o)).collect();
        let polys: Vec<_> = verts.iter().enumerate().map(|(k, v)| Polygon::new(v, k as u32)).collect();
        let mut sink = CountSink::new(W, H);
        let stats = Rasterizer::new(W, H)
            .with_hidden_surface(HiddenSurface::Disabled)
            .rasterize(&polys, &mut sink);
        prop_assert!(stats.accounted());
        let (x0, y0, x1, y1) = r;
        for j in 0..H {
            for i in 0..W {
                let (xc, yc) = (i64::from(i) * ONE + ONE / 2, i64::from(j) * ONE + ONE / 2);
                let inside = x0 <= xc && xc < x1 && y0 <= yc && yc < y1;
                prop_assert_eq!(sink.hits(i, j), u32::from(inside), "pixel ({}, {}) of {:?} {:?}", i, j, r, t);
            }
        }
    }

    #[test]
    fn covered_count_equals_brute_force_count_of_centres_inside(outline in star_polygon()) {
        let verts = to_vertices(&outline);
        let mut sink = CountSink::new(W, H);
        let stats = Rasterizer::new(W, H).rasterize(&[Polygon::new(&verts, 0)], &mut sink);
        prop_assert!(stats.accounted());
        let expected = oracle::coverage(&outline, W, H);
        let count = expected.iter().filter(|&&c| c).count() as u64;
        prop_assert_eq!(sink.covered(), count);
        prop_assert_eq!(stats.pixels, count);
        for (k, &e) in expected.iter().enumerate() {
            prop_assert_eq!(sink.hit_counts()[k], u32::from(e), "pixel {}", k);
        }
    }

    /// Pixel-sized triangles (most cross one row centre only, which takes
    /// the rasterizer's single-row path) against the brute-force oracle.
    #[test]
    fn tiny_triangles_cover_exactly_the_brute_force_centres(
        tris in prop::collection::vec((coord(0, 48), coord(0, 40), -600i64..600, -600i64..600, -600i64..600, -600i64..600), 1..40),
    ) {
        let outlines: Vec<Outline> = tris.iter()
            .map(|&(x, y, a, b, c, d)| vec![(x, y), (x + a, y + b), (x + c, y + d)])
            .collect();
        let verts: Vec<_> = outlines.iter().map(|o| to_vertices(o)).collect();
        let polys: Vec<_> = verts.iter().enumerate().map(|(k, v)| Polygon::new(v, k as u32)).collect();
        let mut sink = CountSink::new(W, H);
        let stats = Rasterizer::new(W, H)
            .with_hidden_surface(HiddenSurface::Disabled)
            .rasterize(&polys, &mut sink);
        prop_assert!(stats.accounted());
        let mut expected = vec![0u32; (W * H) as usize];
        for o in &outlines {
            for (k, c) in oracle::coverage(o, W, H).into_iter().enumerate() {
                expected[k] += u32::from(c);
            }
        }
        prop_assert_eq!(sink.hit_counts(), &expected[..]);
    }

    #[test]
    fn shifting_by_whole_pixels_shifts_output_exactly(
        outline in star_polygon(), dx in -8i64..8, dy in -8i64..8, tilt in -0.02f64..0.02,
    ) {
        // A depth plane tilted in x so the face-depth values move with the shift.
        let make = |sx: i64, sy: i64| -> Vec<Vertex<0>> {
            outline.iter().map(|&(x, y)| {
                let p = (x + sx * ONE, y + sy * ONE);
                grid_vertex(p, tilt * (p.0 as f64 / ONE as f64 - 24.0))
            }).collect()
        };
        let (a, b) = (make(0, 0), make(dx, dy));
        let mut fa = FaceDepthBuffer::<0>::new(W, H);
        let mut fb = FaceDepthBuffer::<0>::new(W, H);
        let mut r = Rasterizer::new(W, H);
        r.rasterize(&[Polygon::new(&a, 0)], &mut fa);
        r.rasterize(&[Polygon::new(&b, 0)], &mut fb);
        for j in 0..H as i64 {
            for i in 0..W as i64 {
                let (si, sj) = (i + dx, j + dy);
                if !(0..W as i64).contains(&si) || !(0..H as i64).contains(&sj) {
                    continue;
                }
                let pa = fa.get(i as u32, j as u32);
                let pb = fb.get(si as u32, sj as u32);
                prop_assert_eq!(pa.is_some(), pb.is_some(), "pixel ({}, {})", i, j);
                if let (Some(pa), Some(pb)) = (pa, pb) {
                    prop_assert!((pa.depth - (pb.depth - tilt * dx as f64)).abs() < 1e-12);
                }
            }
        }
    }
}

/// Eye-space quads for the depth-order property: centred near the view axis
/// at depths 2..8, tilted randomly, so they overlap and often interpenetrate.
fn eye_quad() -> impl Strategy<Value = Vec<DVec3>> {
    (
        -0.6f64..0.6,
        -0.5f64..0.5,
        -8.0f64..-2.0,
        0.3f64..1.2,
        0.3f64..1.2,
        -1.5f64..1.5,
        -1.5f64..1.5,
    )
        .prop_map(|(cx, cy, cz, hx, hy, gx, gy)| {
            [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
                .iter()
                .map(|&(x, y)| DVec3::new(cx + x, cy + y, cz + gx * x + gy * y))
                .collect()
        })
}

/// Depth difference (m) below which two surfaces under a pixel count as tied
/// near their intersection line: the rasterizer compares NDC depth from
/// snapped-coverage spans, so the winner there is not pinned down; 1e-6 m is
/// far above f64 rounding at these distances and far below any real gap.
const DEPTH_TIE_M: f64 = 1e-6;

proptest! {
    #![proptest_config(config())]

    #[test]
    fn depth_order_is_right_for_stacked_and_interpenetrating_quads(
        quads in prop::collection::vec(eye_quad(), 2..5),
    ) {
        let cam = Camera::new(W, H);
        let verts: Vec<_> = quads.iter().map(|q| cam.vertices(q, |_| [])).collect();
        let polys: Vec<_> = verts.iter().enumerate().map(|(k, v)| Polygon::new(v, k as u32)).collect();
        let mut buf = FaceDepthBuffer::<0>::new(W, H);
        Rasterizer::new(W, H).rasterize(&polys, &mut buf);
        for j in 0..H {
            for i in 0..W {
                // Skip pixels whose centre is within the snap margin of any outline.
                if quads.iter().any(|q| robust_inside(|x, y| cam.hit(q, x, y).is_some(), i, j).is_none()) {
                    continue;
                }
                let (x, y) = (f64::from(i) + 0.5, f64::from(j) + 0.5);
                let hits: Vec<(usize, f64)> = quads.iter().enumerate()
                    .filter_map(|(k, q)| cam.hit(q, x, y).map(|p| (k, -p.z)))
                    .collect();
                let got = buf.get(i, j).map(|s| s.face_id as usize);
                match hits.iter().min_by(|a, b| a.1.total_cmp(&b.1)) {
                    None => prop_assert_eq!(got, None, "pixel ({}, {})", i, j),
                    Some(&(k, d)) => {
                        let got = got.expect("covered pixel");
                        let tied = hits.iter().any(|&(k2, d2)| k2 != k && (d2 - d).abs() < DEPTH_TIE_M);
                        if !tied {
                            prop_assert_eq!(got, k, "pixel ({}, {}): hits {:?}", i, j, hits);
                        }
                    }
                }
            }
        }
    }
}
