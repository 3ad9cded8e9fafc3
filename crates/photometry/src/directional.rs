//! Directional (parallel) sources, as glTF's directional lights.

use scanlux_geom::DVec3;

use crate::error::{PhotometryError, check_direction, check_non_negative};

/// Parallel light travelling along a fixed direction, with illuminance E⊥
/// (lux) on a surface facing it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionalSource {
    direction: DVec3,
    illuminance: f64,
}

impl DirectionalSource {
    /// Light travelling along `direction_of_travel` (any non-zero length)
    /// giving `illuminance_lux` on a surface perpendicular to it.
    pub fn new(direction_of_travel: DVec3, illuminance_lux: f64) -> Result<Self, PhotometryError> {
        Ok(Self {
            direction: check_direction("directional light direction", direction_of_travel)?,
            illuminance: check_non_negative("directional illuminance (lx)", illuminance_lux)?,
        })
    }

    /// Unit direction of travel.
    pub fn direction(&self) -> DVec3 {
        self.direction
    }

    /// Illuminance on a surface facing the light, lux.
    pub fn normal_illuminance(&self) -> f64 {
        self.illuminance
    }

    /// E = E⊥·cos α with cos α = −n·direction, zero for surfaces facing away.
    #[inline]
    pub fn illuminance(&self, n: DVec3) -> f64 {
        self.illuminance * (-n.dot(self.direction)).max(0.0)
    }
}
