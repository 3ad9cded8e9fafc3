//! Base-colour textures on surfaces: ρ at a point of a face.
//!
//! A textured face carries its texture ([`scanlux_scene::texture::Texture`],
//! linear ρ per texel, sampler and KHR_texture_transform applied by
//! [`Texture::sample`]) and the affine map from the face's plane to texture
//! coordinates fixed by three of its vertices and their UVs: for q = p − v0,
//! uv(p) = uv0 + s·(uv1 − uv0) + t·(uv2 − uv0) with (s, t) the barycentric
//! coordinates of p along e1 = v1 − v0, e2 = v2 − v0:
//! s = g1·q, t = g2·q, g1 = ((e2·e2) e1 − (e1·e2) e2) / |e1 × e2|²,
//! g2 = ((e1·e1) e2 − (e1·e2) e1) / |e1 × e2|².
//! The denominator is the squared cross product, not a difference of
//! products. Triangles (every glTF face) map exactly; a polygon with more
//! vertices uses the three spanning the largest triangle, which is exact
//! when its UVs are affine in position (a planar unwrap), as exporters write
//! them.
//!
//! Images multiply ρ(uv) per pixel sample (exact mode at the pixel's
//! ray–face point, Gouraud at the same point with the interpolated E), so
//! texture detail never refines the mesh. Interreflection gives each
//! radiosity element the texture's mean ρ over the element's own area
//! ([`FaceTexture::mean_over`]: the element fanned into triangles, each
//! averaged exactly over the texel grid by
//! [`Texture::mean_over_triangle`] and weighted by its area); the face's
//! own mean is [`scanlux_scene::Scene::face_mean_rho`]. Textures are sampled with their magnification filter at every
//! distance (no mipmaps): far, minified textures alias unless the image is
//! supersampled.

use std::sync::Arc;

use scanlux_geom::DVec3;
use scanlux_scene::texture::Texture;

/// A face's texture and its plane → UV map.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceTexture {
    texture: Arc<Texture>,
    origin: DVec3,
    uv0: [f64; 2],
    /// Gradient of u over the plane, per metre.
    du: DVec3,
    /// Gradient of v over the plane, per metre.
    dv: DVec3,
}

impl FaceTexture {
    /// The texture of the face with world `vertices` (metres, winding order)
    /// and their `uvs`; `None` when the lists differ in length, have fewer
    /// than three entries, or every vertex triple is collinear.
    pub fn new(texture: Arc<Texture>, vertices: &[DVec3], uvs: &[[f64; 2]]) -> Option<Self> {
        if vertices.len() != uvs.len() || vertices.len() < 3 {
            return None;
        }
        // The vertex pair that spans the largest triangle with vertex 0.
        let v0 = vertices[0];
        let mut best = (0.0, 1, 2);
        for a in 1..vertices.len() {
            for b in a + 1..vertices.len() {
                let area2 = (vertices[a] - v0).cross(vertices[b] - v0).length_squared();
                if area2 > best.0 {
                    best = (area2, a, b);
                }
            }
        }
        let (det, a, b) = best;
        if !(det > 0.0 && det.is_finite()) {
            return None;
        }
        let (e1, e2) = (vertices[a] - v0, vertices[b] - v0);
        let (e11, e12, e22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let g1 = (e22 * e1 - e12 * e2) / det;
        let g2 = (e11 * e2 - e12 * e1) / det;
        let d1 = [uvs[a][0] - uvs[0][0], uvs[a][1] - uvs[0][1]];
        let d2 = [uvs[b][0] - uvs[0][0], uvs[b][1] - uvs[0][1]];
        Some(Self {
            texture,
            origin: v0,
            uv0: uvs[0],
            du: g1 * d1[0] + g2 * d2[0],
            dv: g1 * d1[1] + g2 * d2[1],
        })
    }

    /// Texture coordinates (before the texture's transform) at `p`, a point
    /// of the face's plane (metres).
    pub(crate) fn uv_at(&self, p: DVec3) -> [f64; 2] {
        let q = p - self.origin;
        [self.uv0[0] + self.du.dot(q), self.uv0[1] + self.dv.dot(q)]
    }

    /// ρ (linear RGB) at `p` on the face.
    pub(crate) fn rho_at(&self, p: DVec3) -> [f64; 3] {
        self.texture.sample(self.uv_at(p))
    }

    /// The area-weighted mean ρ (linear RGB) over `poly`, a convex polygon
    /// in the face's plane (metres), exact for the texel grid
    /// ([`Texture::mean_over_polygon`] with the UVs of its vertices); a
    /// polygon of no area gives ρ at its first vertex.
    pub fn mean_over(&self, poly: &[DVec3]) -> [f64; 3] {
        let uvs: Vec<[f64; 2]> = poly.iter().map(|&p| self.uv_at(p)).collect();
        self.texture
            .mean_over_polygon(poly, &uvs)
            .unwrap_or_else(|| poly.first().map_or([0.0; 3], |&p| self.rho_at(p)))
    }
}

/// The texture as the interreflection solve's varying reflectance: each
/// element's mean over its area.
impl scanlux_radiosity::Reflectance for FaceTexture {
    fn mean_over(&self, poly: &[DVec3]) -> [f64; 3] {
        FaceTexture::mean_over(self, poly)
    }
    fn at(&self, p: DVec3) -> [f64; 3] {
        self.rho_at(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use scanlux_scene::texture::{Filter, Sampler, UvTransform};

    /// Round-off of the affine map: a few products of metre-sized values.
    const UV_TOLERANCE: f64 = 1e-12;

    fn checker() -> Arc<Texture> {
        // 2×2 texels: white, black / black, white (sRGB 255 and 0 decode to
        // exactly 1 and 0).
        let rgb = [255, 255, 255, 0, 0, 0, 0, 0, 0, 255, 255, 255];
        Arc::new(
            Texture::from_srgb8(
                "checker".into(),
                (2, 2),
                &rgb,
                [1.0; 3],
                Sampler {
                    mag_filter: Filter::Nearest,
                    min_filter: Filter::Nearest,
                    ..Sampler::default()
                },
                UvTransform::default(),
                0,
            )
            .unwrap(),
        )
    }

    #[test]
    fn the_map_reproduces_every_vertex_uv_and_is_affine() {
        let v = [
            DVec3::new(1.0, 0.5, 2.0),
            DVec3::new(3.0, 0.5, 2.5),
            DVec3::new(2.0, 1.5, 4.0),
        ];
        let uv = [[0.1, 0.9], [0.8, 0.7], [0.3, 0.2]];
        let t = FaceTexture::new(checker(), &v, &uv).unwrap();
        for k in 0..3 {
            let got = t.uv_at(v[k]);
            assert!((got[0] - uv[k][0]).abs() < UV_TOLERANCE, "{got:?}");
            assert!((got[1] - uv[k][1]).abs() < UV_TOLERANCE, "{got:?}");
        }
        let c = (v[0] + v[1] + v[2]) / 3.0;
        let got = t.uv_at(c);
        let want = [0.4, 0.6];
        assert!((got[0] - want[0]).abs() < UV_TOLERANCE && (got[1] - want[1]).abs() < UV_TOLERANCE);
    }

    /// The unit square of the y = 0 plane (x, z in [0, 1]) mapped onto the
    /// whole checker: u = x, v = z.
    fn unit_square() -> ([DVec3; 4], FaceTexture) {
        let v = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(0.0, 0.0, 1.0),
        ];
        let uv = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        (v, FaceTexture::new(checker(), &v, &uv).unwrap())
    }

    #[test]
    fn a_quad_maps_through_its_widest_triangle() {
        let (_, t) = unit_square();
        // Nearest filter: the texel (1, 0) quadrant is black, (1, 1) white.
        assert_eq!(t.rho_at(DVec3::new(0.75, 0.0, 0.25)), [0.0; 3]);
        assert_eq!(t.rho_at(DVec3::new(0.75, 0.0, 0.75)), [1.0; 3]);
    }

    /// Means over parts of the unit square mapped onto the 2×2 checker
    /// (white texels at (0, 0) and (1, 1)), against the texel areas they
    /// cover, counted by hand.
    #[test]
    fn element_means_are_the_covered_texels_average() {
        let (v, t) = unit_square();
        let close = |got: [f64; 3], want: f64| {
            assert!(
                got.iter().all(|g| (g - want).abs() < UV_TOLERANCE),
                "{got:?} vs {want}"
            );
        };
        // The whole face: half white.
        close(t.mean_over(&v), 0.5);
        // One quadrant: the white texel alone (u, v < 1/2).
        let q = |x0: f64, z0: f64| {
            [
                DVec3::new(x0, 0.0, z0),
                DVec3::new(x0 + 0.5, 0.0, z0),
                DVec3::new(x0 + 0.5, 0.0, z0 + 0.5),
                DVec3::new(x0, 0.0, z0 + 0.5),
            ]
        };
        close(t.mean_over(&q(0.0, 0.0)), 1.0);
        close(t.mean_over(&q(0.5, 0.0)), 0.0);
        // A strip x in [0.25, 0.75], z in [0, 0.5]: half in each texel.
        let strip = [
            DVec3::new(0.25, 0.0, 0.0),
            DVec3::new(0.75, 0.0, 0.0),
            DVec3::new(0.75, 0.0, 0.5),
            DVec3::new(0.25, 0.0, 0.5),
        ];
        close(t.mean_over(&strip), 0.5);
        // The triangle (0,0), (1,0), (0,1/2) in uv (area 1/4): the part
        // with u < 1/2 lies in the white texel (area 3/16), the rest in the
        // black one (1/16), so its mean is 3/4.
        let tri = [v[0], v[1], DVec3::new(0.0, 0.0, 0.5)];
        close(t.mean_over(&tri), 0.75);
        // A zero-area polygon takes ρ at its first vertex.
        close(t.mean_over(&[v[0], v[0], v[0]]), 1.0);
    }

    #[test]
    fn degenerate_faces_have_no_map() {
        let line = [DVec3::ZERO, DVec3::X, 2.0 * DVec3::X];
        let uv = [[0.0; 2], [1.0, 0.0], [2.0, 0.0]];
        assert!(FaceTexture::new(checker(), &line, &uv).is_none());
        assert!(FaceTexture::new(checker(), &line[..2], &uv[..2]).is_none());
        assert!(FaceTexture::new(checker(), &line, &uv[..2]).is_none());
    }
}
