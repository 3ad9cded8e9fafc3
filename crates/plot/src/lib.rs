//! Charts for scanlux, as PNG: the polar luminous intensity curve of one or
//! several light distributions (the excerpt's Fig 7.5, drawn the way
//! lighting catalogues draw it), and the log–log error-against-time chart
//! of the time-against-error report.
//!
//! # Polar curves
//! The source sits at the centre; θ is measured from the illumination axis
//! (the local `+z` of a [`scanlux_photometry::Distribution`]), θ = 0
//! pointing **down**, θ = 90° horizontal, θ = 180° up. The radius is the
//! intensity in cd, linear: a point of intensity I at angle θ lies at
//!
//! ```text
//! x = ± I(θ)/I_ring · R · sin θ,   y_down = I(θ)/I_ring · R · cos θ
//! ```
//!
//! from the centre, where R is the outer ring's radius in pixels and
//! I_ring the outer ring's candela (a round number ≥ the largest drawn
//! value, see [`ring_scale`]). The right half (+) is the C0 plane, the left
//! (−) the C180 plane; when the C90–C270 pair differs (a non-symmetric C–γ
//! table) it is drawn as a second, dashed curve of the same colour.
//! Directions are `(sin θ cos φ, sin θ sin φ, cos θ)` in the local frame,
//! φ = C for [`CConvention::Local`] and φ = −C for
//! [`CConvention::Luminaire`] (IES/LDT naming; `scanlux_scene` stores file
//! C angles mirrored). Curves are sampled every [`THETA_STEP_DEG`].
//!
//! # Error against time
//! Log–log, time in seconds on x, relative error on y; per run a circle
//! (max) and a triangle (RMS), each series joined in order of time, run
//! labels beside the max markers, an optional dashed vertical line at the
//! exact reference's time. Log axes need values > 0: zero, negative or
//! non-finite values are refused with [`PlotError::NotPositive`].
//!
//! # Text, determinism, files
//! Charts are drawn with `plotters` (bitmap backend) and text with its
//! `ab_glyph` backend using DejaVu Sans from the `dejavu` crate, so no
//! system font library is needed. The same input gives the same bytes.
//! Files are written with `scanlux_scene::write_atomic` (a temporary file in
//! the same folder and a rename), so a failure leaves no partial PNG.

mod bitmap;
mod error;
mod error_time;
mod font;
mod label_layout;
mod log_axis;
mod palette;
mod polar;
mod source;

pub use bitmap::Bitmap;
pub use error::PlotError;
pub use error_time::{
    ErrorPlotOptions, ErrorPoint, error_time_png, render_error_time, validate, write_error_time_png,
};
pub use log_axis::AXIS_PAD_FACTOR;
pub use palette::colours;
pub use polar::{
    CConvention, Curve, MAX_SIDE, MIN_SIZE, PolarLayout, PolarOptions, SAME_PLANE_TOLERANCE,
    THETA_STEP_DEG, Trace, polar_png, render_polar, ring_scale, traces, write_polar_png,
};
pub use source::{curve_from_photometric, curve_from_scene, curve_from_scene_light};
