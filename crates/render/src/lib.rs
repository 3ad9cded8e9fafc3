//! scanlux: the frame pipeline, probes, tone mapping and outputs behind the
//! `scanlux` command-line tool.
//!
//! Units are those of design §2: metres, cd, lux, cd/m²; y up; linear light
//! throughout, with exposure and the sRGB transfer applied once, on output
//! ([`tonemap`]).
//!
//! - [`frame::Frame`]: per-pixel linear luminance (cd/m², RGB) and
//!   illuminance (lux).
//! - [`tonemap`]: `auto` or fixed exposure, the sRGB transfer.
//! - [`output`]: PNG, EXR and PFM writers that never leave partial files.
//! - [`diff`]: RMSE, PSNR, max difference, pixels over a threshold, FLIP.

pub mod camera;
pub mod diff;
mod error;
pub mod falsecolor;
pub mod frame;
pub mod output;
pub mod probes;
pub mod shading;
pub mod subdivide;
pub mod tonemap;

pub use error::RenderError;
