//! The closed set of light kinds.

use scanlux_geom::DVec3;

use crate::area::AreaSource;
use crate::directional::DirectionalSource;
use crate::linear::LinearSource;
use crate::point::PointSource;

/// Any scanlux light source.
#[derive(Debug, Clone, PartialEq)]
pub enum Light {
    /// A point source with an intensity distribution.
    Point(PointSource),
    /// A Lambertian segment.
    Linear(LinearSource),
    /// A Lambertian convex polygon.
    Area(AreaSource),
    /// Parallel light.
    Directional(DirectionalSource),
}

impl Light {
    /// Unoccluded illuminance in lux at `p` (m) on a surface with unit
    /// normal `n`; only light arriving from the side `n` points to counts.
    #[inline]
    pub fn illuminance(&self, p: DVec3, n: DVec3) -> f64 {
        match self {
            Self::Point(s) => s.illuminance(p, n),
            Self::Linear(s) => s.illuminance(p, n),
            Self::Area(s) => s.illuminance(p, n),
            Self::Directional(s) => s.illuminance(n),
        }
    }

    /// Total flux in lm, closed form; `None` for directional light (its
    /// flux is unbounded).
    pub fn flux(&self) -> Option<f64> {
        match self {
            Self::Point(s) => Some(s.flux()),
            Self::Linear(s) => Some(s.flux()),
            Self::Area(s) => Some(s.flux()),
            Self::Directional(_) => None,
        }
    }
}

impl From<PointSource> for Light {
    fn from(s: PointSource) -> Self {
        Self::Point(s)
    }
}

impl From<LinearSource> for Light {
    fn from(s: LinearSource) -> Self {
        Self::Linear(s)
    }
}

impl From<AreaSource> for Light {
    fn from(s: AreaSource) -> Self {
        Self::Area(s)
    }
}

impl From<DirectionalSource> for Light {
    fn from(s: DirectionalSource) -> Self {
        Self::Directional(s)
    }
}
