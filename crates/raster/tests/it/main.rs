//! Integration tests of scanlux-raster (one binary, one module per area).

mod clipping;
mod common;
mod coverage;
mod depth;
mod golden;
mod interpolation;
mod oracle;
mod properties;
mod robustness;
