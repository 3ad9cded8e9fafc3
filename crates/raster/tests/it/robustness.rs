//! Degenerate and hostile input: dropped or clipped, counted, never a panic
//! and never a non-finite output.

use proptest::prelude::*;
use scanlux_geom::DVec4;
use scanlux_raster::{FaceDepthBuffer, HiddenSurface, Polygon, Rasterizer, Vertex};

use crate::common::px_vertex;

/// Coordinates from everywhere: ordinary, tiny, huge, zero, NaN, infinite.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -2.0f64..2.0,
        1 => -1.0e-300f64..1.0e-300,
        1 => prop_oneof![Just(1.0e300), Just(-1.0e300), Just(1.0e150), Just(-3.0e10)],
        1 => Just(0.0),
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(f64::MAX), Just(f64::MIN_POSITIVE)],
    ]
}

fn wild_vertex() -> impl Strategy<Value = Vertex<2>> {
    (wild(), wild(), wild(), wild(), wild())
        .prop_map(|(x, y, z, w, a)| Vertex::new(DVec4::new(x, y, z, w), [a, 1.0]))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn hostile_input_never_panics_and_output_is_finite(
        polys in prop::collection::vec(prop::collection::vec(wild_vertex(), 0..7), 1..6),
        disabled in any::<bool>(),
    ) {
        let list: Vec<_> = polys.iter().enumerate().map(|(k, v)| Polygon::new(v, k as u32)).collect();
        let mode = if disabled { HiddenSurface::Disabled } else { HiddenSurface::DepthRow };
        let mut buf = FaceDepthBuffer::<2>::new(24, 16);
        let stats = Rasterizer::new(24, 16).with_hidden_surface(mode).rasterize(&list, &mut buf);
        prop_assert!(stats.accounted(), "{:?}", stats);
        for s in buf.samples().iter().flatten() {
            prop_assert!(s.depth.is_finite() && s.inv_w.is_finite());
            // Attribute 1 is constant 1 and finite input attributes stay finite.
            prop_assert!(s.attributes[1].is_finite());
        }
    }
}

#[test]
fn degenerate_polygons_are_dropped_and_counted() {
    let (w, h) = (16, 16);
    let v = |x, y| px_vertex(x, y, w, h, []);
    let collinear = [v(1.0, 1.0), v(5.0, 5.0), v(9.0, 9.0)];
    let two = [v(1.0, 1.0), v(5.0, 5.0)];
    let coincident = [v(3.0, 3.0), v(3.0, 3.0), v(3.0, 3.0)];
    let sub_pixel = [v(3.6, 3.6), v(3.9, 3.6), v(3.6, 3.9)];
    let nan = [v(1.0, 1.0), v(f64::NAN, 5.0), v(9.0, 1.0)];
    // Edge-on: every vertex on the plane x = 0 through the eye (w varies).
    let edge_on = [
        Vertex::new(DVec4::new(0.0, -0.5, 0.0, 1.0), []),
        Vertex::new(DVec4::new(0.0, 0.5, 0.0, 2.0), []),
        Vertex::new(DVec4::new(0.0, 0.2, 0.0, 3.0), []),
    ];
    let good = [v(2.0, 2.0), v(12.0, 2.0), v(2.0, 12.0)];
    let polys = [
        Polygon::new(&collinear, 0),
        Polygon::new(&two, 1),
        Polygon::new(&coincident, 2),
        Polygon::new(&sub_pixel, 3),
        Polygon::new(&nan, 4),
        Polygon::new(&edge_on, 5),
        Polygon::new(&good, 6),
    ];
    let mut buf = FaceDepthBuffer::<0>::new(w, h);
    let stats = Rasterizer::new(w, h).rasterize(&polys, &mut buf);
    assert_eq!(stats.polygons, 7);
    assert_eq!(stats.dropped_zero_area, 3, "{stats:?}"); // collinear, coincident, edge-on
    assert_eq!(stats.dropped_too_few_vertices, 1);
    assert_eq!(stats.no_pixel_centres, 1);
    assert_eq!(stats.dropped_non_finite, 1);
    assert_eq!(stats.rasterized, 1);
    assert!(stats.accounted());
    assert!(buf.samples().iter().flatten().all(|s| s.face_id == 6));
}

#[test]
fn oversized_image_is_an_error_not_a_panic() {
    assert!(Rasterizer::try_new(scanlux_raster::MAX_DIMENSION + 1, 4).is_err());
    assert!(Rasterizer::try_new(0, 0).is_ok());
}

#[test]
fn extreme_homogeneous_scale_rasterizes_like_unit_scale() {
    use scanlux_raster::FaceSample;
    // Scaling all four clip coordinates by a positive factor leaves the
    // projected polygon unchanged; at 1e±300 the plane solve would overflow
    // or underflow without rescaling.
    let base = [
        DVec4::new(-0.7, -0.6, 0.1, 1.0),
        DVec4::new(0.8, -0.4, 0.5, 2.0),
        DVec4::new(0.1, 1.2, -0.2, 1.5),
        DVec4::new(-0.9, 0.9, 0.0, 1.2),
    ];
    let render = |scale: f64| {
        let verts: Vec<Vertex<2>> = base
            .iter()
            .enumerate()
            .map(|(k, &c)| Vertex::new(c * scale, [k as f64, 1.0]))
            .collect();
        let mut buf = FaceDepthBuffer::<2>::new(32, 24);
        let stats = Rasterizer::new(32, 24).rasterize(&[Polygon::new(&verts, 1)], &mut buf);
        assert_eq!(stats.rasterized, 1, "scale {scale}: {stats:?}");
        buf
    };
    let unit = render(1.0);
    for scale in [1.0e300, 1.0e-300, 1.0e200] {
        let other = render(scale);
        for (a, b) in unit.samples().iter().zip(other.samples()) {
            match (a, b) {
                (None, None) => {}
                (Some(a), Some(b)) => {
                    let FaceSample {
                        depth, attributes, ..
                    } = *b;
                    assert!((a.depth - depth).abs() < 1e-12, "scale {scale}");
                    for k in 0..2 {
                        assert!(
                            (a.attributes[k] - attributes[k]).abs() < 1e-9,
                            "scale {scale}"
                        );
                    }
                }
                _ => panic!("coverage differs at scale {scale}"),
            }
        }
    }
}

#[test]
fn overflowing_planes_are_dropped_not_drawn_with_infinite_depth() {
    // Found by `hostile_input_never_panics_and_output_is_finite`: a vertex
    // at w = 0 with z = f64::MAX gives finite plane coefficients whose depth
    // overflows to +∞ inside the image (it used to panic in the depth tie
    // rule, or reach the sink as +∞ with removal disabled).
    let v = |x, y, z, w| Vertex::new(DVec4::new(x, y, z, w), [0.0, 1.0]);
    let outline = [
        v(0.0, 1.0162394858654713, f64::MAX, 0.0),
        v(0.0, 0.0, 0.0, 1.7298634553730379),
        v(0.8756752699516361, 0.0, 0.0, -0.6215856868275509),
        v(-1.4312494919232526, 1.8932158638629564, 0.0, 0.0),
    ];
    for mode in [HiddenSurface::DepthRow, HiddenSurface::Disabled] {
        let mut buf = FaceDepthBuffer::<2>::new(24, 16);
        let stats = Rasterizer::new(24, 16)
            .with_hidden_surface(mode)
            .rasterize(&[Polygon::new(&outline, 0)], &mut buf);
        assert_eq!(stats.dropped_singular, 1, "{stats:?}");
        assert!(stats.accounted());
        assert!(buf.samples().iter().all(Option::is_none));
    }
}

#[test]
fn attributes_stay_finite_where_a_non_planar_outline_has_negative_inverse_w() {
    // Found by `hostile_input_never_panics_and_output_is_finite`: the
    // least-squares 1/w plane of this non-planar outline is negative on some
    // covered centres, where the attributes used to overflow to −∞.
    let v = |x, y, w| Vertex::new(DVec4::new(x, y, 0.0, w), [0.0, 1.0]);
    let outline = [
        v(0.0, 0.0, 1.9624119134398856),
        v(-0.5099818231007638, 0.0, 0.0),
        v(-1.7381802371025026, 0.0, 0.1060615987256657),
        v(-3.0e10, -3.0e10, 0.0),
    ];
    let mut buf = FaceDepthBuffer::<2>::new(24, 16);
    let stats = Rasterizer::new(24, 16).rasterize(&[Polygon::new(&outline, 0)], &mut buf);
    assert!(stats.accounted());
    let covered: Vec<_> = buf.samples().iter().flatten().collect();
    assert!(!covered.is_empty(), "{stats:?}");
    for s in covered {
        assert!(s.depth.is_finite() && s.inv_w.is_finite());
        assert!(s.attributes.iter().all(|a| a.is_finite()), "{s:?}");
    }
}
