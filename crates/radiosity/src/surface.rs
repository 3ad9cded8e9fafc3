//! The solve's input: reflecting surfaces and the direct light on them.

use std::sync::Arc;

use scanlux_geom::{DVec3, Plane};

use crate::RadiosityError;

/// A reflecting planar convex polygon, two-sided Lambertian.
///
/// `face` is the occluder face it belongs to (the index into the polygons
/// given to `Occluders::new`): a receiver on it is not shadowed by that
/// face. Several surfaces may share a face (the convex pieces of a concave
/// one). The front side is the one the vertices run counter-clockwise
/// around (Newell's normal); both sides reflect with the same `rho`.
#[derive(Clone, Debug)]
pub struct Surface {
    /// Occluder face id.
    pub face: u32,
    /// Vertices in metres, planar and convex.
    pub vertices: Vec<DVec3>,
    /// Diffuse reflectance per RGB channel, each in [0, 1): the surface's
    /// mean when `texture` is given.
    pub rho: [f64; 3],
    /// Reflectance that varies over the surface (a base-colour texture), if
    /// any: each element then reflects with the texture's mean over its
    /// own area ([`Reflectance::mean_over`]) instead of `rho`.
    pub texture: Option<Arc<dyn Reflectance>>,
}

/// Reflectance that varies over a surface, owned by the caller (the
/// renderer: a base-colour texture and the face's plane → UV map).
pub trait Reflectance: Send + Sync + std::fmt::Debug {
    /// The area-weighted mean ρ (RGB) over `poly`, a convex part of the
    /// surface (metres, in the surface's plane).
    fn mean_over(&self, poly: &[DVec3]) -> [f64; 3];
    /// ρ (RGB) at the point `p` of the surface's plane (metres).
    fn at(&self, p: DVec3) -> [f64; 3];
}

/// The direct light, owned by the caller (the renderer: lights, colours,
/// exact shadows).
pub trait DirectField: Sync {
    /// RGB illuminance (lux, already multiplied by the lights' colours) of
    /// all lights at `p` on the side of unit normal `n` of occluder face
    /// `face`, with exact shadows.
    fn direct(&self, face: u32, p: DVec3, n: DVec3) -> [f64; 3];
}

/// No direct light at all.
impl DirectField for () {
    fn direct(&self, _face: u32, _p: DVec3, _n: DVec3) -> [f64; 3] {
        [0.0; 3]
    }
}

/// Checks a surface and returns its plane (unit normal to the front side).
pub(crate) fn check(index: usize, s: &Surface, faces: usize) -> Result<Plane, RadiosityError> {
    if s.vertices.len() < 3 {
        return Err(RadiosityError::TooFewVertices {
            surface: index,
            count: s.vertices.len(),
        });
    }
    if let Some(i) = s.vertices.iter().position(|v| !v.is_finite()) {
        return Err(RadiosityError::NonFiniteVertex {
            surface: index,
            index: i,
        });
    }
    if let Some(&rho) = s.rho.iter().find(|r| !(**r >= 0.0 && **r < 1.0)) {
        return Err(RadiosityError::Reflectance {
            surface: index,
            rho,
        });
    }
    if s.face as usize >= faces {
        return Err(RadiosityError::UnknownFace {
            surface: index,
            face: s.face,
            faces,
        });
    }
    let plane =
        Plane::from_polygon(&s.vertices).ok_or(RadiosityError::ZeroArea { surface: index })?;
    if scanlux_geom::area(&s.vertices)
        <= scanlux_geom::AREA_TOLERANCE * scanlux_geom::diameter(&s.vertices).powi(2)
    {
        return Err(RadiosityError::ZeroArea { surface: index });
    }
    if !scanlux_geom::is_convex(&s.vertices, plane.normal) {
        return Err(RadiosityError::NonConvex { surface: index });
    }
    Ok(plane)
}
