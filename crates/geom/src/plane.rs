//! Oriented planes.

use glam::DVec3;

/// The oriented plane `normal·x = offset`, with a unit `normal` (metres).
///
/// The front (positive) side is the one `normal` points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// Unit normal.
    pub normal: DVec3,
    /// `normal·x` for every point `x` on the plane, in metres.
    pub offset: f64,
}

impl Plane {
    /// The plane through `point` with normal direction `normal` (any length).
    ///
    /// Returns `None` when `normal` is zero or not finite.
    pub fn from_point_normal(point: DVec3, normal: DVec3) -> Option<Self> {
        let normal = normal.try_normalize()?;
        Some(Self {
            normal,
            offset: normal.dot(point),
        })
    }

    /// The plane of a polygon (Newell's normal, through its centroid), front
    /// side counter-clockwise. `None` for fewer than three vertices or zero area.
    pub fn from_polygon(vertices: &[DVec3]) -> Option<Self> {
        let n = crate::polygon::unit_normal(vertices)?;
        Self::from_point_normal(crate::polygon::centroid(vertices), n)
    }

    /// Signed distance of `p` from the plane in metres, positive in front.
    ///
    /// Evaluated as `n·(p − p0)` relative to the plane's closest point to the
    /// origin would lose digits far from the origin just the same, so callers
    /// needing accuracy at large offsets should use
    /// [`Plane::signed_distance_from`] with a point known to lie on the plane.
    #[inline]
    pub fn signed_distance(&self, p: DVec3) -> f64 {
        self.normal.dot(p) - self.offset
    }

    /// Signed distance of `p`, computed as `n·(p − on_plane)` where
    /// `on_plane` is a point of the plane near `p` (such as a polygon vertex):
    /// this keeps full relative accuracy at coordinates far from the origin.
    #[inline]
    pub fn signed_distance_from(&self, on_plane: DVec3, p: DVec3) -> f64 {
        self.normal.dot(p - on_plane)
    }

    /// The same plane with its front and back swapped.
    #[must_use]
    pub fn flipped(self) -> Self {
        Self {
            normal: -self.normal,
            offset: -self.offset,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_signed_distance_sign_follows_normal() {
        let p =
            Plane::from_point_normal(DVec3::new(0.0, 2.0, 0.0), DVec3::new(0.0, 3.0, 0.0)).unwrap();
        assert_eq!(p.signed_distance(DVec3::new(5.0, 3.0, -1.0)), 1.0);
        assert_eq!(
            p.flipped().signed_distance(DVec3::new(5.0, 3.0, -1.0)),
            -1.0
        );
        assert!(Plane::from_point_normal(DVec3::ZERO, DVec3::ZERO).is_none());
    }
}
