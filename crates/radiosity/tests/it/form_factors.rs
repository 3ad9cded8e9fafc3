//! Form factors against closed forms: Hottel's perpendicular and parallel
//! unit squares, reciprocity and closure. The code under test is the
//! crate's kernel (Lambert's contour formula, exact over the emitter) and
//! `form_factor`'s Gauss rule over the receiver; the references are the
//! textbook closed forms, evaluated here.

use scanlux_geom::DVec3;
use scanlux_radiosity::{form_factor, kernel};
use std::f64::consts::PI;

fn quad(a: DVec3, u: DVec3, v: DVec3) -> Vec<DVec3> {
    vec![a, a + u, a + u + v, a + v]
}

/// Perpendicular rectangles sharing an edge of length L, widths W·L (emitter)
/// and H·L (receiver); Hottel's closed form for F(receiver → emitter)
/// (Howell's catalogue, C-14). For unit squares: 0.20004.
fn hottel_perpendicular(h: f64, w: f64) -> f64 {
    let a = (1.0 + w * w) * (1.0 + h * h) / (1.0 + w * w + h * h);
    let b = w * w * (1.0 + w * w + h * h) / ((1.0 + w * w) * (w * w + h * h));
    let c = h * h * (1.0 + h * h + w * w) / ((1.0 + h * h) * (h * h + w * w));
    let s = (h * h + w * w).sqrt();
    (w * (1.0 / w).atan() + h * (1.0 / h).atan() - s * (1.0 / s).atan()
        + 0.25 * (a.ln() + w * w * b.ln() + h * h * c.ln()))
        / (PI * w)
}

/// Directly opposite parallel rectangles a × b at distance c (Howell C-11).
fn hottel_parallel(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / c, b / c);
    let (x1, y1) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    2.0 / (PI * x * y)
        * ((x1 * x1 * y1 * y1 / (1.0 + x * x + y * y)).sqrt().ln()
            + x * y1 * (x / y1).atan()
            + y * x1 * (y / x1).atan()
            - x * x.atan()
            - y * y.atan())
}

#[test]
fn perpendicular_unit_squares_sharing_an_edge() {
    let exact = hottel_perpendicular(1.0, 1.0);
    assert!((exact - 0.20004).abs() < 5e-6, "closed form {exact}");
    // Receiver: the floor z ∈ [0, 1] × x ∈ [0, 1] (normal +y); emitter: the
    // wall x = 0 (normal +x); shared edge along z at x = y = 0. The
    // receiver's integrand has t·log t terms at the shared edge and at the
    // corners, so the receiver is cut into a tensor mesh graded
    // geometrically (widths halving) toward x = 0 and toward z = 0 and
    // z = 1, each cell integrated by the Gauss rule of order 6.
    let wall = quad(DVec3::ZERO, DVec3::Y, DVec3::Z);
    let graded = |levels: usize| {
        let mut g: Vec<f64> = (0..levels).map(|k| 0.5f64.powi(k as i32)).collect();
        g.push(0.0);
        g.reverse();
        g
    };
    let xs = graded(40);
    let half: Vec<f64> = graded(30).into_iter().map(|t| 0.5 * t).collect();
    let mut zs = half.clone();
    zs.extend(half.iter().rev().skip(1).map(|t| 1.0 - t));
    let mut sum = 0.0;
    for xw in xs.windows(2) {
        for zw in zs.windows(2) {
            let (dx, dz) = (xw[1] - xw[0], zw[1] - zw[0]);
            let cell = quad(DVec3::new(xw[0], 0.0, zw[0]), DVec3::Z * dz, DVec3::X * dx);
            sum += dx * dz * form_factor(&cell, &wall, None, 6);
        }
    }
    println!("F = {sum:.9}, closed form {exact:.9}");
    assert!((sum - exact).abs() < 1e-7, "{sum} vs {exact}");
}

#[test]
fn parallel_facing_unit_squares_at_distance_one() {
    let exact = hottel_parallel(1.0, 1.0, 1.0);
    assert!((exact - 0.1998).abs() < 5e-5, "closed form {exact}");
    let bottom = quad(DVec3::ZERO, DVec3::X, DVec3::Y); // normal +z
    let top = quad(DVec3::Z, DVec3::Y, DVec3::X); // normal −z
    let f = form_factor(&bottom, &top, None, 8);
    println!("F = {f:.12}, closed form {exact:.12}");
    assert!((f - exact).abs() < 1e-10);
    // A rectangle 2 × 0.5 at distance 0.7.
    let bottom = quad(DVec3::ZERO, DVec3::X * 2.0, DVec3::Y * 0.5);
    let top = quad(DVec3::Z * 0.7, DVec3::Y * 0.5, DVec3::X * 2.0);
    let f = form_factor(&bottom, &top, None, 16);
    let exact = hottel_parallel(2.0, 0.5, 0.7);
    println!("2 × 0.5 at 0.7: F = {f:.12}, closed form {exact:.12}");
    assert!((f - exact).abs() < 1e-9);
}

#[test]
fn reciprocity_of_separated_polygons() {
    // Pairs apart (the integrands are analytic): A_i F_ij = A_j F_ji.
    let pairs = [
        (
            quad(DVec3::new(0.2, 0.0, 0.0), DVec3::Z, DVec3::X),
            quad(DVec3::new(0.0, 0.3, 0.1), DVec3::Y * 0.8, DVec3::Z * 1.5),
        ),
        (
            quad(DVec3::ZERO, DVec3::X * 2.0, DVec3::Y),
            vec![
                DVec3::new(0.5, 0.2, 1.0),
                DVec3::new(1.5, 1.0, 1.6),
                DVec3::new(0.1, 0.9, 0.8),
            ],
        ),
    ];
    for (i, (a, b)) in pairs.iter().enumerate() {
        // Orient each to face the other.
        let (a, b) = (a.clone(), {
            let mut b = b.clone();
            let nb = scanlux_geom::unit_normal(&b).unwrap();
            if nb.dot(scanlux_geom::centroid(a) - scanlux_geom::centroid(&b)) < 0.0 {
                b.reverse();
            }
            b
        });
        let fab = form_factor(&a, &b, None, 24);
        let fba = form_factor(&b, &a, None, 24);
        let (aa, ab) = (scanlux_geom::area(&a), scanlux_geom::area(&b));
        println!(
            "pair {i}: A_a F_ab = {:.15}, A_b F_ba = {:.15}",
            aa * fab,
            ab * fba
        );
        assert!(fab > 0.01);
        assert!((aa * fab - ab * fba).abs() < 1e-9 * (aa * fab));
    }
}

#[test]
fn closure_inside_a_closed_box() {
    // Σ_j F(x → P_j) = 1 at every point inside a closed box (the solid
    // angle is partitioned), so the quadrature of the sum is 1 to rounding,
    // from any wall, even though walls share edges.
    let (x, y, z) = (DVec3::X * 4.0, DVec3::Y * 3.0, DVec3::Z * 5.0);
    let o = DVec3::ZERO;
    let walls = [
        quad(o, z, x),
        quad(y, x, z),
        quad(o, y, z),
        quad(x, z, y),
        quad(o, x, y),
        quad(z, y, x),
    ];
    for (i, r) in walls.iter().enumerate() {
        let sum: f64 = (0..6)
            .filter(|&j| j != i)
            .map(|j| form_factor(r, &walls[j], None, 8))
            .sum();
        assert!((sum - 1.0).abs() < 1e-9, "wall {i}: Σ F = {sum}");
        // Pointwise too, at a corner-adjacent point.
        let p = r[0] + (r[1] - r[0]) * 1e-7 + (r[3] - r[0]) * 0.3;
        let n = scanlux_geom::unit_normal(r).unwrap();
        let g: f64 = (0..6)
            .filter(|&j| j != i)
            .map(|j| {
                kernel::unoccluded(
                    p,
                    n,
                    &walls[j],
                    scanlux_geom::unit_normal(&walls[j]).unwrap(),
                )
            })
            .sum();
        assert!((g / PI - 1.0).abs() < 1e-12, "wall {i}: Σ G/π = {}", g / PI);
    }
}
