//! The camera as the subdivision sees it: a triangle's size on screen.

use scanlux_geom::DVec3;

/// The camera as the subdivision needs it: screen size of a triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Footprint {
    /// Eye position, metres.
    pub eye: DVec3,
    /// Size of one pixel at unit distance in front of the eye (metres per
    /// metre: 2·tan(fov_y/2) / height).
    pub pixel_at_unit_distance: f64,
}

impl Footprint {
    /// The size of one pixel (metres) at the distance of `t`'s vertex
    /// nearest to the eye: an upper estimate of the triangle's sizes on
    /// screen divides by it. Zero when a vertex is at the eye.
    fn pixel_size(&self, t: &[DVec3; 3]) -> f64 {
        let d = t
            .iter()
            .map(|p| (*p - self.eye).length())
            .fold(f64::INFINITY, f64::min);
        d * self.pixel_at_unit_distance
    }

    /// An upper estimate of triangle `t`'s area in pixels (`area` in m²).
    pub(super) fn area_pixels(&self, t: &[DVec3; 3], area: f64) -> f64 {
        let pixel = self.pixel_size(t);
        if pixel > 0.0 {
            area / (pixel * pixel)
        } else {
            f64::INFINITY
        }
    }

    /// An upper estimate of triangle `t`'s longest edge in pixels.
    pub(super) fn pixels(&self, t: &[DVec3; 3], longest: f64) -> f64 {
        let pixel = self.pixel_size(t);
        if pixel > 0.0 {
            longest / pixel
        } else {
            f64::INFINITY
        }
    }
}
