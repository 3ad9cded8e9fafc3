//! Scenes and direct fields shared by the tests (not by the solver).

use scanlux_geom::DVec3;
use scanlux_radiosity::{DirectField, Surface};
use scanlux_visibility::Occluders;

/// A quad split into k×k quads: origin, edge vectors u and v (normal u × v).
pub fn grid(origin: DVec3, u: DVec3, v: DVec3, k: usize) -> Vec<Vec<DVec3>> {
    let mut out = Vec::new();
    for i in 0..k {
        for j in 0..k {
            let p =
                |a: usize, b: usize| origin + u * (a as f64 / k as f64) + v * (b as f64 / k as f64);
            out.push(vec![p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)]);
        }
    }
    out
}

/// The six walls of the box [0, size.x] × [0, size.y] × [0, size.z],
/// fronts facing inside, each split k×k.
pub fn box_walls(size: DVec3, k: usize) -> Vec<Vec<DVec3>> {
    let (x, y, z) = (DVec3::X * size.x, DVec3::Y * size.y, DVec3::Z * size.z);
    let o = DVec3::ZERO;
    let mut out = Vec::new();
    // Each (origin, u, v) with u × v pointing inside.
    let walls = [
        (o, z, x), // floor y = 0: z × x = +y
        (y, x, z), // ceiling y = Y: x × z = −y
        (o, y, z), // x = 0: y × z = +x
        (x, z, y), // x = X: z × y = −x
        (o, x, y), // z = 0: x × y = +z
        (z, y, x), // z = Z: y × x = −z
    ];
    for (origin, u, v) in walls {
        out.extend(grid(origin, u, v, k));
    }
    out
}

/// Surfaces over `polys` (face id = index) with one reflectance.
pub fn surfaces(polys: &[Vec<DVec3>], rho: [f64; 3]) -> Vec<Surface> {
    polys
        .iter()
        .enumerate()
        .map(|(i, p)| Surface {
            face: i as u32,
            vertices: p.clone(),
            rho,
            texture: None,
        })
        .collect()
}

/// An isotropic point light (cd per channel) with exact shadows from the
/// occluders.
pub struct PointLight<'a> {
    pub position: DVec3,
    pub intensity: [f64; 3],
    pub occluders: &'a Occluders,
}

impl DirectField for PointLight<'_> {
    fn direct(&self, face: u32, p: DVec3, n: DVec3) -> [f64; 3] {
        let d = self.position - p;
        let cos = n.dot(d);
        if cos <= 0.0
            || !self
                .occluders
                .point_visible(p, n, self.position, Some(face))
        {
            return [0.0; 3];
        }
        let r2 = d.length_squared();
        let k = cos / (r2 * r2.sqrt());
        self.intensity.map(|i| i * k)
    }
}

/// The area-weighted mean of `f` over the polygons (quads or triangles),
/// by an m×m midpoint rule on each fan triangle's collapsed square.
pub fn area_mean(polys: &[Vec<DVec3>], m: usize, mut f: impl FnMut(usize, DVec3) -> f64) -> f64 {
    let (mut sum, mut area) = (0.0, 0.0);
    for (i, p) in polys.iter().enumerate() {
        for t in 1..p.len() - 1 {
            let (a, b, c) = (p[0], p[t], p[t + 1]);
            let ta = 0.5 * (b - a).cross(c - a).length();
            area += ta;
            for iu in 0..m {
                for iv in 0..m {
                    let u = (iu as f64 + 0.5) / m as f64;
                    let v = (iv as f64 + 0.5) / m as f64;
                    let x = a + (b - a) * u + (c - b) * (u * v);
                    sum += f(i, x) * 2.0 * ta * u / (m * m) as f64;
                }
            }
        }
    }
    sum / area
}
