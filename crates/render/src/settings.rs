//! Render settings: the shading mode and exposure of the scene file
//! (`scanlux-scene`'s types, the one definition of each) and the settings a
//! render runs with after the command line has overridden the scene's.

pub use scanlux_scene::{Exposure, Shading};

/// Render settings (after the command line has overridden the scene's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Shading mode.
    pub shading: Shading,
    /// Relative illuminance error Gouraud refinement aims for.
    pub tolerance: f64,
    /// Lux added everywhere (Nishita-style constant ambient).
    pub ambient: f64,
    /// Supersampling: `samples × samples` per pixel, box filter (1 = off).
    pub samples: u32,
    /// Whether shading leaves out the lights that cannot matter within its
    /// budget ([`crate::light_skip`]); off, every light is evaluated at
    /// every point.
    pub light_skip: bool,
}
