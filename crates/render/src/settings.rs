//! Render settings: the shading mode and exposure of the scene file
//! (`scanlux-scene`'s types, the one definition of each) and the settings a
//! render runs with after the command line has overridden the scene's.

pub use scanlux_scene::{Exposure, Shading};

/// Default [`Settings::indirect_interpolation`]: 0.005 of the local total.
/// On the shipped room's exact frame (crate README) it gathers a quarter of
/// the pixels at 320×240 (a seventh at 640×480) and stays within 0.083 %
/// rms (worst pixel 1.3 %) of gathering at every pixel; 0.01 and 0.02
/// gather 13 % and 23 % less but smooth over contact lines (worst pixels 7 %
/// and 320 %).
pub const DEFAULT_INDIRECT_INTERPOLATION: f64 = 0.005;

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
    /// With interreflection: the relative error (of the local total, per
    /// RGB channel) within which pixels interpolate the indirect
    /// light between gathered ones; 0 gathers it at every pixel
    /// (`crate::pipeline`'s `indirect_fill`).
    pub indirect_interpolation: f64,
}
