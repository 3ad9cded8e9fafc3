//! The unit-luminance polygon kernel G and form factors built on it.
//!
//! G(x, P) is the illuminance (lux) at x from the polygon P emitting a
//! uniform 1 cd/m² into the half-space its normal points to: Lambert's
//! contour formula (photometry's `polygon_illuminance_signed`, which clips P
//! to x's front half-space first). The point-to-polygon form factor is
//! F(x → P) = G / π; inside a closed room Σⱼ F(x → Pⱼ) = 1.

use scanlux_geom::DVec3;
use scanlux_photometry::polygon_illuminance_signed;
use scanlux_visibility::Occluders;

/// G(x, P), unoccluded: `poly` counter-clockwise about its unit normal
/// `normal` (the side it emits into), receiver at `x` with unit normal `n`.
/// Zero when x is in or behind P's plane (so a receiver on an edge where
/// two surfaces meet gets a finite value, never NaN).
#[inline]
pub fn unoccluded(x: DVec3, n: DVec3, poly: &[DVec3], normal: DVec3) -> f64 {
    let height = normal.dot(x - poly[0]);
    if height.is_nan() || height <= 0.0 {
        return 0.0;
    }
    polygon_illuminance_signed(poly, x, n, 1.0).max(0.0)
}

/// G(x, P) over the parts of P that x sees past every occluder face except
/// `ignore` (the receiver's own face), exactly: the sum of the kernel over
/// the visible convex pieces. P's own face cannot hide P (it is coplanar).
pub fn visible(
    occluders: &Occluders,
    x: DVec3,
    n: DVec3,
    poly: &[DVec3],
    ignore: Option<u32>,
) -> f64 {
    occluders
        .area_visible_pieces(x, n, poly, ignore)
        .iter()
        .map(|(piece, sign)| sign * polygon_illuminance_signed(piece, x, n, 1.0))
        .sum::<f64>()
        .max(0.0)
}

/// G(x, P) over the parts of P that x sees past the occluder primitives in
/// `list` (which must hold every primitive that can hide part of P from x,
/// and none of x's own face: a link's cached list), exactly, as [`visible`];
/// `unoccluded` is G(x, P) without occluders, returned as is when no
/// primitive of the list can hide anything of P from x (a few dot
/// products per primitive decide it, `Occluders::primitives_shadowing`);
/// otherwise the kernel of the hidden pieces is taken from it.
pub(crate) fn visible_among(
    occluders: &Occluders,
    x: DVec3,
    n: DVec3,
    poly: &[DVec3],
    list: &[u32],
    unoccluded: f64,
) -> f64 {
    let mut shadowing = Vec::new();
    occluders.primitives_shadowing(x, poly, list, &mut shadowing);
    if shadowing.is_empty() {
        return unoccluded;
    }
    if shadowing.len() > HIDDEN_PIECES_MAX {
        return occluders
            .area_visible_pieces_among(x, n, poly, &shadowing)
            .iter()
            .map(|piece| polygon_illuminance_signed(piece, x, n, 1.0))
            .sum::<f64>()
            .clamp(0.0, unoccluded);
    }
    // G(visible) = G(front) − G(hidden): the hidden part is one convex
    // piece per shadow, the visible part up to one per shadow edge.
    let hidden = occluders.area_hidden_pieces_among(x, n, poly, &shadowing);
    if hidden.umbra || hidden.front.is_none() {
        return 0.0;
    }
    let g: f64 = hidden
        .pieces
        .iter()
        .map(|piece| polygon_illuminance_signed(piece, x, n, 1.0))
        .sum();
    if g >= unoccluded * (1.0 - HIDDEN_ROUNDING_REL) {
        return 0.0;
    }
    (unoccluded - g).clamp(0.0, unoccluded)
}

/// With more shadowing primitives than this, the visible pieces are summed
/// instead of taking the hidden ones from the unoccluded kernel.
///
/// Reason: the hidden pieces are made disjoint by removing every earlier
/// shadow from each new one (k² subtractions for k shadows), while the
/// visible pieces shrink as shadows cover them. Under a table in the
/// shipped room a point sees a wall past dozens of leg and chair triangles,
/// and the hidden form spent minutes there; for one to three shadows (the
/// common case) it is the cheaper one.
pub const HIDDEN_PIECES_MAX: usize = 3;

/// A visible remainder G(front) − G(hidden) below this fraction of
/// G(front) is taken as 0 (all hidden).
///
/// Reason: when several shadows together cover the source, the kernels of
/// the hidden pieces add up to the front's only to rounding (about 1e-15
/// relative per piece), and the remainder would be noise, not light; a
/// visible part this small is far below any tolerance.
pub const HIDDEN_ROUNDING_REL: f64 = 1e-12;

/// The polygon-to-polygon form factor F(R → P) = (1/(π·A_R)) ∫_R G(x, P) dA:
/// the fraction of the Lambertian flux leaving R's front side that lands on
/// P's front side (both convex, counter-clockwise about the normal of the
/// side that faces the other).
///
/// The inner integral (over P) is exact; the outer one (over R) is a
/// Gauss–Legendre rule of `order` points per direction on each triangle of
/// a fan of R (collapsed square, exact for polynomials of degree 2·order − 1
/// in the triangle's coordinates). For R and P apart, the integrand is
/// analytic on R and the rule converges exponentially (order 8 gives about
/// 1e-12); where they share an edge the integrand's gradient is
/// logarithmically singular there and the error falls only algebraically —
/// subdivide R toward the edge.
///
/// With `occluders`, G counts only what each point sees past every face
/// except the given receiver face id.
pub fn form_factor(
    receiver: &[DVec3],
    emitter: &[DVec3],
    occluders: Option<(&Occluders, u32)>,
    order: usize,
) -> f64 {
    let (Some(nr), Some(ne)) = (
        scanlux_geom::unit_normal(receiver),
        scanlux_geom::unit_normal(emitter),
    ) else {
        return 0.0;
    };
    let area = scanlux_geom::area(receiver);
    let (nodes, weights) = gauss_legendre(order.max(1));
    let mut sum = 0.0;
    for k in 1..receiver.len().saturating_sub(1) {
        let (a, b, c) = (receiver[0], receiver[k], receiver[k + 1]);
        let tri_area = 0.5 * (b - a).cross(c - a).length();
        // Collapsed square: x = a + u(b − a) + uv(c − b), Jacobian 2·A·u.
        for (i, &u) in nodes.iter().enumerate() {
            for (j, &v) in nodes.iter().enumerate() {
                let x = a + (b - a) * u + (c - b) * (u * v);
                let g = match occluders {
                    None => unoccluded(x, nr, emitter, ne),
                    Some((occ, face)) => visible(occ, x, nr, emitter, Some(face)),
                };
                sum += weights[i] * weights[j] * 2.0 * tri_area * u * g;
            }
        }
    }
    if area > 0.0 {
        sum / (std::f64::consts::PI * area)
    } else {
        0.0
    }
}

/// Gauss–Legendre nodes and weights on [0, 1] (Newton on the Legendre
/// recurrence, converged to rounding).
pub(crate) fn gauss_legendre(order: usize) -> (Vec<f64>, Vec<f64>) {
    // Newton stops when a step is below this (nodes are in [−1, 1]).
    const NEWTON_STEP: f64 = 1e-15;
    let n = order;
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 1 { x } else { p1 };
            let pm = if n == 1 { 1.0 } else { p0 };
            dp = n as f64 * (x * pn - pm) / (x * x - 1.0);
            let step = pn / dp;
            x -= step;
            if step.abs() < NEWTON_STEP {
                break;
            }
        }
        nodes[i] = 0.5 * (1.0 - x);
        weights[i] = 1.0 / ((1.0 - x * x) * dp * dp);
    }
    (nodes, weights)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for order in 1..12 {
            let (x, w) = gauss_legendre(order);
            for degree in 0..(2 * order) {
                let s: f64 = x
                    .iter()
                    .zip(&w)
                    .map(|(x, w)| w * x.powi(degree as i32))
                    .sum();
                let exact = 1.0 / (degree as f64 + 1.0);
                assert!(
                    (s - exact).abs() < 1e-13,
                    "order {order} degree {degree}: {s}"
                );
            }
        }
    }

    #[test]
    fn kernel_is_zero_in_and_behind_the_emitter_plane() {
        let sq = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        // On the emitter's edge, in its plane, facing along the plane.
        assert_eq!(
            unoccluded(DVec3::new(1.0, 0.5, 0.0), -DVec3::X, &sq, DVec3::Z),
            0.0
        );
        assert_eq!(
            unoccluded(DVec3::new(0.5, 0.5, -1.0), DVec3::Z, &sq, DVec3::Z),
            0.0
        );
        // Right above the centre, very close: the whole hemisphere, π.
        let g = unoccluded(DVec3::new(0.5, 0.5, 1e-9), -DVec3::Z, &sq, DVec3::Z);
        assert!((g - std::f64::consts::PI).abs() < 1e-6, "{g}");
    }
}
