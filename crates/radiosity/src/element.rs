//! Elements: the pieces of a surface side, in a binary subdivision tree.
//!
//! An element is a convex polygon counter-clockwise about its side's normal.
//! It is split in two by the plane through its vertex average
//! perpendicular to its longest edge (a rectangle halves across its long
//! side, so squares go to half-squares and back to squares); child 0 is in
//! front of the split plane. A gather point finds its leaf by the split
//! planes, one test per level.
//!
//! Each element carries the quadrature points of its own area (a fan of
//! triangles from the vertex average, one point at each triangle's
//! centroid, weighted by area: exact for functions linear over each
//! triangle), where the direct light is sampled and the link kernels are
//! averaged, and its reflectance: its side's, or on a textured surface the
//! texture's mean over the element and the spread of ρ over its samples.

use scanlux_geom::{DVec3, polygon};

use crate::settings::MAX_ELEMENT_RHO;
use crate::surface::Reflectance;

/// One element of a side's tree.
#[derive(Clone, Debug)]
pub(crate) struct Element {
    /// Index of the side it belongs to.
    pub side: u32,
    /// Vertices (m), counter-clockwise about the side's normal.
    pub poly: Vec<DVec3>,
    /// Area, m².
    pub area: f64,
    /// Quadrature points and weights (summing to 1).
    pub samples: Vec<(DVec3, f64)>,
    /// Mean direct illuminance over the samples, RGB lux.
    pub direct: [f64; 3],
    /// Max − min of the direct illuminance over the samples, RGB lux.
    pub direct_spread: [f64; 3],
    /// Reflectance, RGB: the side's, or on a textured surface the
    /// texture's mean over the element (at most
    /// [`crate::settings::MAX_ELEMENT_RHO`]).
    pub rho: [f64; 3],
    /// Max − min of the texture's ρ over the samples (0 when uniform).
    pub rho_spread: [f64; 3],
    /// Children, if split.
    pub children: Option<[u32; 2]>,
    /// The split plane (unit normal, point): child 0 on its front.
    pub split: (DVec3, DVec3),
    /// Level in the tree (root 0).
    pub depth: u16,
    /// Set when a split was tried and gave a degenerate piece.
    pub unsplittable: bool,
}

impl Element {
    /// A leaf over `poly` (direct light not yet sampled, reflectance not
    /// yet set: see [`Element::set_reflectance`]).
    pub fn new(side: u32, poly: Vec<DVec3>, depth: u16) -> Self {
        let area = polygon::area(&poly);
        let samples = samples(&poly);
        Self {
            side,
            poly,
            area,
            samples,
            direct: [0.0; 3],
            direct_spread: [0.0; 3],
            rho: [0.0; 3],
            rho_spread: [0.0; 3],
            children: None,
            split: (DVec3::ZERO, DVec3::ZERO),
            depth,
            unsplittable: false,
        }
    }

    /// Sets the element's reflectance: `rho` (the side's), or with a
    /// `texture` its mean over the element, capped at
    /// [`MAX_ELEMENT_RHO`], and its spread over the samples.
    pub fn set_reflectance(&mut self, rho: [f64; 3], texture: Option<&dyn Reflectance>) {
        let Some(t) = texture else {
            self.rho = rho;
            return;
        };
        self.rho = t
            .mean_over(&self.poly)
            .map(|r| r.clamp(0.0, MAX_ELEMENT_RHO));
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for &(x, _) in &self.samples {
            let r = t.at(x);
            for c in 0..3 {
                lo[c] = lo[c].min(r[c]);
                hi[c] = hi[c].max(r[c]);
            }
        }
        self.rho_spread = [0, 1, 2].map(|c| (hi[c] - lo[c]).max(0.0));
    }
}

/// The fan quadrature of a convex polygon (see the module docs). Zero-area
/// fan triangles (repeated vertices after clipping) get no point.
pub(crate) fn samples(poly: &[DVec3]) -> Vec<(DVec3, f64)> {
    let c = polygon::centroid(poly);
    let k = poly.len();
    let mut out = Vec::with_capacity(k);
    let mut total = 0.0;
    for i in 0..k {
        let (a, b) = (poly[i], poly[(i + 1) % k]);
        let w = 0.5 * (a - c).cross(b - c).length();
        if w > 0.0 {
            out.push((c + ((a - c) + (b - c)) / 3.0, w));
            total += w;
        }
    }
    if total > 0.0 {
        for s in &mut out {
            s.1 /= total;
        }
    } else {
        out.push((c, 1.0));
    }
    out
}

/// The two halves of `poly` and the split plane, or None when a half would
/// be degenerate (below `min_area` m²).
pub(crate) fn split(
    poly: &[DVec3],
    min_area: f64,
) -> Option<(Vec<DVec3>, Vec<DVec3>, DVec3, DVec3)> {
    let k = poly.len();
    let longest = (0..k)
        .map(|i| poly[(i + 1) % k] - poly[i])
        .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))?;
    let normal = longest.try_normalize()?;
    let origin = polygon::centroid(poly);
    let front = polygon::clip_to_front(poly, origin, normal);
    let back = polygon::clip_to_front(poly, origin, -normal);
    let ok = |p: &[DVec3]| p.len() >= 3 && polygon::area(p) > min_area;
    (ok(&front) && ok(&back)).then_some((front, back, normal, origin))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_are_exact_for_linear_functions() {
        let poly = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(2.5, 1.0, 0.0),
            DVec3::new(0.0, 1.5, 0.0),
        ];
        let s = samples(&poly);
        let w: f64 = s.iter().map(|s| s.1).sum();
        assert!((w - 1.0).abs() < 1e-15);
        // The mean of x is the area centroid's x: compare with a fine grid.
        let mean: f64 = s.iter().map(|(p, w)| p.x * w).sum();
        let a = polygon::area(&poly);
        let (n, mut acc) = (400, 0.0);
        for i in 0..n {
            for j in 0..n {
                let p = DVec3::new(
                    2.5 * (i as f64 + 0.5) / n as f64,
                    1.5 * (j as f64 + 0.5) / n as f64,
                    0.0,
                );
                let inside = (0..4).all(|e| {
                    let (u, v) = (poly[e], poly[(e + 1) % 4]);
                    (v - u).cross(p - u).z >= 0.0
                });
                if inside {
                    acc += p.x * (2.5 * 1.5) / (n * n) as f64;
                }
            }
        }
        assert!((mean - acc / a).abs() < 1e-3, "{mean} vs {}", acc / a);
    }

    #[test]
    fn split_halves_a_rectangle_across_its_long_side() {
        let poly = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(2.0, 0.0, 0.0),
            DVec3::new(2.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        let (a, b, n, _) = split(&poly, 0.0).unwrap();
        assert!((polygon::area(&a) - 1.0).abs() < 1e-15);
        assert!((polygon::area(&b) - 1.0).abs() < 1e-15);
        assert!(n.x.abs() == 1.0);
        assert_eq!(polygon::unit_normal(&a), Some(DVec3::Z));
    }
}
