//! Links: the kernel from an emitter element to a receiver element.
//!
//! A link r ← s stores ḡ, the unit-luminance kernel G(x, s) averaged over
//! r, computed on the quadrature points of the smaller of the two
//! (reciprocity), the difference from a cruder rule (the estimate of ḡ's
//! quadrature error), the kernel's relative variation over s (which turns
//! the emitter's non-uniformity into an error) and how s is seen from r:
//! the occluder primitives that may cut the convex hull of r and s (its
//! visibility cache, interned by the solve; found within the parent
//! link's list when refining). With none the link is *clear* (no segment
//! between them is blocked and the unoccluded kernel is exact everywhere,
//! in the solve and in the gather), else *partial*.

use scanlux_geom::DVec3;
use scanlux_visibility::Occluders;

use crate::element::Element;
use crate::kernel;

/// Everything a link needs to know about a side.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SideInfo {
    /// Occluder face id.
    pub face: u32,
    /// Unit normal of the side (the half-space it receives from and emits
    /// into).
    pub normal: DVec3,
}

/// One link into a receiver element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Link {
    /// Emitter element.
    pub emitter: u32,
    /// Mean of G over the receiver's samples (lux per cd/m²).
    pub g: f64,
    /// Max of G over the samples.
    pub g_max: f64,
    /// |ḡ − G(centre)|: the fan rule against the one-point rule at r's
    /// vertex average, the estimate of ḡ's quadrature error.
    pub quadrature: f64,
    /// The occluder primitives that may cut the convex hull of the two
    /// elements: an index into the hierarchy's table of interned lists
    /// ([`CLEAR`] when none can, so no segment between them is blocked).
    pub occluders: u32,
    /// The factor (≤ 1, dimensionless) that turns the emitter's
    /// non-uniformity ΔL_s into its error estimate ḡ·ΔL_s·factor:
    /// min(1, 2ϱ/d), with ϱ the radius of s about its centroid and d the
    /// distance from that centroid to the nearest point of r. At a
    /// receiver point x the error of taking s as uniform is
    /// ∫(L − L̄)K = ∫(L − m)(K − K̄) for any constant m; with m the
    /// mid-range of L, |L − m| ≤ ΔL_s/2 and the mean of |K − K̄| over s is
    /// at most half the range of K, so the error is at most G(x, s)·ΔL_s·κ/4
    /// with κ the range of K over s relative to its mean, and never more
    /// than G(x, s)·ΔL_s (mean |K − K̄| ≤ 2K̄). The 1/|x − y|² factor of K
    /// alone gives κ ≤ 4dϱ/(d − ϱ)² ≈ 4ϱ/d; 2ϱ/d leaves a factor 2 for the
    /// cosines, whose variation is not bounded here (an estimate). 1 when s
    /// lies partly behind r's plane (even a linear variation of L no longer
    /// cancels).
    pub kernel_variation: f64,
    /// One element lies partly behind the other's plane.
    pub straddle: bool,
}

/// The index of the empty occluder list: a link with it is clear.
pub(crate) const CLEAR: u32 = 0;

impl Link {
    /// No occluder can block any segment between the two elements.
    #[inline]
    pub fn clear(&self) -> bool {
        self.occluders == CLEAR
    }
}

/// The link r ← s and the occluder primitives that may cut the hull of r
/// and s (its `occluders` field is left for the caller to set), or None when
/// they cannot exchange light (neither is strictly in front of the other)
/// or the kernel vanishes at every sample and cannot be non-zero elsewhere.
///
/// `within` is the list of a link whose elements contain r and s (the
/// parent link being refined): the candidates are a subset of it (module
/// docs of `scanlux_visibility`'s `primitives_crossing_hull`), so no BVH
/// query is needed, and a clear parent has clear children.
pub(crate) fn evaluate(
    occluders: &Occluders,
    r: &Element,
    rs: SideInfo,
    s: &Element,
    ss: SideInfo,
    tol: f64,
    within: Option<&[u32]>,
) -> Option<(Link, Vec<u32>)> {
    let (s_behind, straddle) = facing(r, rs, s, ss, tol)?;
    let list = hull_occluders(occluders, r, rs, s, ss, within);
    let clear = list.is_empty();
    // Reciprocity: ∫_r G(x, s) dA_x = ∫_s G(y, r) dA_y, so the average over
    // r can be taken on the smaller of the two, where the kernel varies
    // least (a small bright emitter near a large receiver is a peak the
    // receiver's few points would miss).
    let on_emitter = s.area < r.area;
    let (from, from_side, to, to_side, scale) = if on_emitter {
        (s, ss, &r.poly, rs, s.area / r.area)
    } else {
        (r, rs, &s.poly, ss, 1.0)
    };
    let kernel = PairKernel {
        occluders,
        from_normal: from_side.normal,
        to,
        to_normal: to_side.normal,
        list: &list,
        clear,
    };
    let (mean, g_max) = kernel.fan_rule(&from.samples);
    // Nothing at any sample: dropped. (A pair that straddles each other's
    // planes could still exchange light between the samples; the samples
    // of the smaller element decide, a documented limit.)
    if g_max == 0.0 {
        return None;
    }
    let (rc, sc) = (
        scanlux_geom::centroid(&r.poly),
        scanlux_geom::centroid(&s.poly),
    );
    let near = rc.distance(sc) <= radius(&r.poly, rc) + radius(&s.poly, sc);
    let (mean, error) = kernel.estimate_error(&from.poly, near, mean);
    let g = scale * mean;
    let g_max = if on_emitter { g } else { g_max };
    Some((
        Link {
            emitter: 0, // set by the caller
            g,
            g_max,
            quadrature: scale * error,
            kernel_variation: kernel_variation(r, rs, s, sc, s_behind),
            occluders: CLEAR, // set by the caller
            straddle,
        },
        list,
    ))
}

/// Whether r and s can exchange light: None unless each has a vertex
/// strictly in front of the other's plane (and never between coplanar
/// pieces of one face); else whether s lies partly behind r's plane and
/// whether either lies partly behind the other's. `tol`: the coincidence
/// tolerance (m).
fn facing(r: &Element, rs: SideInfo, s: &Element, ss: SideInfo, tol: f64) -> Option<(bool, bool)> {
    if rs.face == ss.face && rs.normal.dot(ss.normal) > 0.0 {
        return None; // coplanar pieces of one face (or the same element)
    }
    let (s_front, s_behind) = heights(&s.poly, r.poly[0], rs.normal, tol);
    let (r_front, r_behind) = heights(&r.poly, s.poly[0], ss.normal, tol);
    if !s_front || !r_front {
        return None;
    }
    Some((s_behind, s_behind || r_behind))
}

/// The occluder primitives (ascending ids) that may cut the convex hull of
/// r and s, the two faces themselves excluded; found within `within` (the
/// parent link's list) when given.
fn hull_occluders(
    occluders: &Occluders,
    r: &Element,
    rs: SideInfo,
    s: &Element,
    ss: SideInfo,
    within: Option<&[u32]>,
) -> Vec<u32> {
    let mut hull = Vec::with_capacity(r.poly.len() + s.poly.len());
    hull.extend_from_slice(&r.poly);
    hull.extend_from_slice(&s.poly);
    occluders.primitives_crossing_hull(&hull, &[rs.face, ss.face], within)
}

/// The factor (≤ 1) that turns the emitter's non-uniformity into its error
/// estimate ([`Link::kernel_variation`]): min(1, 2ϱ/d), with ϱ the radius
/// of s about its centroid `sc` and d (m) the distance from `sc` to the
/// nearest point of r.
fn kernel_variation(r: &Element, rs: SideInfo, s: &Element, sc: DVec3, s_behind: bool) -> f64 {
    // An emitter partly behind the receiver's plane is seen only in part,
    // so even a linear variation of its luminance no longer cancels: no
    // reduction then.
    if s_behind {
        return 1.0;
    }
    let d = distance_to_polygon(sc, &r.poly, rs.normal);
    let rad = radius(&s.poly, sc);
    if d > 0.0 {
        (2.0 * rad / d).min(1.0)
    } else {
        1.0
    }
}

/// The unit-luminance kernel from points of the sampled element (the
/// smaller of a link's two) to the other element `to`.
struct PairKernel<'a> {
    occluders: &'a Occluders,
    /// Unit normal of the sampled element's side.
    from_normal: DVec3,
    /// The other element's polygon.
    to: &'a [DVec3],
    /// Unit normal of the other element's side.
    to_normal: DVec3,
    /// The occluder primitives that may cut the hull of the two.
    list: &'a [u32],
    /// `list` is empty.
    clear: bool,
}

impl PairKernel<'_> {
    /// The visible kernel at `x` (lux per cd/m²).
    #[inline]
    fn at(&self, x: DVec3) -> f64 {
        let gu = kernel::unoccluded(x, self.from_normal, self.to, self.to_normal);
        if self.clear || gu == 0.0 {
            gu
        } else {
            kernel::visible_among(self.occluders, x, self.from_normal, self.to, self.list, gu)
        }
    }

    /// The fan rule on the element's `samples` (point, weight): the mean of
    /// the visible kernel and its max (lux per cd/m²).
    fn fan_rule(&self, samples: &[(DVec3, f64)]) -> (f64, f64) {
        let (mut mean, mut g_max) = (0.0, 0.0f64);
        for &(x, w) in samples {
            let gv = self.at(x);
            mean += w * gv;
            g_max = g_max.max(gv);
        }
        (mean, g_max)
    }

    /// The quadrature error estimate of the kernel's mean over `poly` (the
    /// sampled element), with the visible mean `mean` of the fan rule;
    /// returns the mean to use and the estimate (lux per cd/m²).
    ///
    /// The estimate compares the fan rule with a cruder rule (the vertex
    /// average) when the elements are apart, where the integrand is smooth;
    /// when their bounding spheres meet (`near`: a shared edge, a corner)
    /// the integrand's gradient may be singular at the contact and the fan
    /// rule is biased, so a Gauss rule ([`NEAR_ORDER`]² points per fan
    /// triangle) replaces it, and its difference from the rule of half the
    /// order is the estimate (conservative: the perpendicular unit squares
    /// give 2e-5 true error against an estimate of about 1e-3).
    fn estimate_error(&self, poly: &[DVec3], near: bool, mean: f64) -> (f64, f64) {
        if !near {
            let gc = self.at(scanlux_geom::centroid(poly));
            return (mean, (mean - gc).abs());
        }
        let rich: f64 = gauss_samples(poly, NEAR_ORDER)
            .into_iter()
            .map(|(x, w)| w * self.at(x))
            .sum();
        let coarse: f64 = gauss_samples(poly, NEAR_ORDER / 2)
            .into_iter()
            .map(|(x, w)| w * self.at(x))
            .sum();
        (rich, (rich - coarse).abs())
    }
}

/// Gauss–Legendre points per direction on each fan triangle of a near
/// pair's sampled element.
///
/// Reason: 4 × 4 points integrate the t·log t behaviour of the kernel next
/// to a shared edge to about 1e-4 relative on the first level, and the
/// error estimate (its difference from the fan rule) drives the split
/// where that is not enough.
pub(crate) const NEAR_ORDER: usize = 4;

/// The largest distance from `c` to a vertex.
fn radius(poly: &[DVec3], c: DVec3) -> f64 {
    poly.iter().map(|&v| v.distance(c)).fold(0.0, f64::max)
}

/// The distance (m) from `c` to the nearest point of the convex polygon
/// `poly` (counter-clockwise about the unit `normal`): the height over its
/// plane when `c` projects inside it, else the distance to the nearest edge.
fn distance_to_polygon(c: DVec3, poly: &[DVec3], normal: DVec3) -> f64 {
    let k = poly.len();
    let inside = (0..k).all(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % k]);
        (b - a).cross(c - a).dot(normal) >= 0.0
    });
    if inside {
        return normal.dot(c - poly[0]).abs();
    }
    (0..k)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % k]);
            let ab = b - a;
            let t = (ab.dot(c - a) / ab.length_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
            c.distance(a + ab * t)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Gauss points (weights summing to 1) over a convex polygon: a fan from
/// vertex 0, each triangle on its collapsed square.
fn gauss_samples(poly: &[DVec3], order: usize) -> Vec<(DVec3, f64)> {
    static RULES: std::sync::OnceLock<Vec<(Vec<f64>, Vec<f64>)>> = std::sync::OnceLock::new();
    let rules = RULES.get_or_init(|| {
        (0..=NEAR_ORDER)
            .map(|n| kernel::gauss_legendre(n.max(1)))
            .collect()
    });
    let (nodes, weights) = &rules[order.min(NEAR_ORDER)];
    let area = scanlux_geom::area(poly);
    let mut out = Vec::with_capacity(order * order * poly.len());
    if area <= 0.0 {
        return out;
    }
    for k in 1..poly.len().saturating_sub(1) {
        let (a, b, c) = (poly[0], poly[k], poly[k + 1]);
        let t = 0.5 * (b - a).cross(c - a).length();
        for (i, &u) in nodes.iter().enumerate() {
            for (j, &v) in nodes.iter().enumerate() {
                let x = a + (b - a) * u + (c - b) * (u * v);
                out.push((x, weights[i] * weights[j] * 2.0 * t * u / area));
            }
        }
    }
    out
}

/// Whether some vertex of `poly` is strictly in front of (and some strictly
/// behind) the plane through `at` with unit normal `normal`.
fn heights(poly: &[DVec3], at: DVec3, normal: DVec3, tol: f64) -> (bool, bool) {
    let mut front = false;
    let mut behind = false;
    for &v in poly {
        let h = normal.dot(v - at);
        front |= h > tol;
        behind |= h < -tol;
    }
    (front, behind)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hottel's closed form for perpendicular unit squares sharing an edge.
    const F_PERP: f64 = 0.200_043_776;

    #[test]
    fn near_rule_on_perpendicular_squares() {
        let floor = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(1.0, 0.0, 0.0),
        ];
        let wall = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 1.0),
            DVec3::new(0.0, 0.0, 1.0),
        ];
        let occ = Occluders::new(vec![floor.clone(), wall.clone()]);
        let r = Element::new(0, floor, 0);
        let s = Element::new(1, wall, 0);
        let ri = SideInfo {
            face: 0,
            normal: DVec3::Y,
        };
        let si = SideInfo {
            face: 1,
            normal: DVec3::X,
        };
        let (l, _) = evaluate(&occ, &r, ri, &s, si, 1e-12, None).unwrap();
        let f = l.g / std::f64::consts::PI;
        println!(
            "F = {f}, error estimate {}",
            l.quadrature / std::f64::consts::PI
        );
        assert!((f - F_PERP).abs() < 0.2 * F_PERP);
    }
}

#[cfg(test)]
mod reciprocity_tests {
    use super::*;

    #[test]
    fn sampling_on_the_smaller_element_matches_a_fine_rule() {
        // Floor 4×5 (normal +y) and a small ceiling patch at y = 3 (normal −y),
        // and a small wall patch near the floor's edge (x = 0, normal +x).
        let floor = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, 5.0),
            DVec3::new(4.0, 0.0, 5.0),
            DVec3::new(4.0, 0.0, 0.0),
        ];
        let ceil = vec![
            DVec3::new(1.0, 3.0, 3.0),
            DVec3::new(1.0, 3.0, 3.5),
            DVec3::new(1.5, 3.0, 3.5),
            DVec3::new(1.5, 3.0, 3.0),
        ];
        let mut ceil_ccw = ceil.clone();
        ceil_ccw.reverse();
        let wall = vec![
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(0.0, 0.5, 1.0),
            DVec3::new(0.0, 0.5, 1.5),
            DVec3::new(0.0, 0.0, 1.5),
        ];
        assert_eq!(scanlux_geom::unit_normal(&ceil_ccw), Some(-DVec3::Y));
        assert_eq!(scanlux_geom::unit_normal(&wall), Some(DVec3::X));
        let occ = Occluders::new(vec![floor.clone(), ceil_ccw.clone(), wall.clone()]);
        let r = Element::new(0, floor.clone(), 0);
        let ri = SideInfo {
            face: 0,
            normal: DVec3::Y,
        };
        for (s_poly, n, face) in [(ceil_ccw, -DVec3::Y, 1), (wall, DVec3::X, 2)] {
            let s = Element::new(1, s_poly.clone(), 0);
            let si = SideInfo { face, normal: n };
            let (l, _) = evaluate(&occ, &r, ri, &s, si, 1e-12, None).unwrap();
            // The reference from the small side, by reciprocity (the floor's
            // integrand is singular at the contact).
            let a = scanlux_geom::area(&s_poly) / scanlux_geom::area(&floor);
            let reference =
                a * std::f64::consts::PI * crate::kernel::form_factor(&s_poly, &floor, None, 32);
            println!(
                "g {} reference {} rel {}",
                l.g,
                reference,
                l.g / reference - 1.0
            );
            assert!((l.g / reference - 1.0).abs() < 1e-3);
        }
    }
}
