//! The crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong when drawing or writing a chart.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// A polar plot was asked for with no curve.
    #[error("no intensity curve to draw: pass at least one light or photometric file")]
    NoCurves,
    /// An error plot was asked for with no point.
    #[error("no (time, error) point to draw: the report needs at least one gouraud run")]
    NoPoints,
    /// The image is larger than a chart needs (a typo guard on memory).
    #[error("image {width}×{height} px is too large for a chart; use at most {max}×{max} px")]
    ImageTooLarge {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// Largest accepted side in pixels.
        max: u32,
    },
    /// The image is too small for the chart's text and legend.
    #[error(
        "image {width}×{height} px is too small for the chart; use at least {min_width}×{min_height} px"
    )]
    ImageSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
        /// Smallest accepted width in pixels.
        min_width: u32,
        /// Smallest accepted height in pixels.
        min_height: u32,
    },
    /// Every drawn plane of every curve is zero (or negative), so the
    /// radial candela scale has nothing to fit.
    #[error(
        "every curve is 0 cd in the drawn planes (C0–C180, C90–C270); nothing to scale the plot by"
    )]
    ZeroIntensity,
    /// A curve gave a value that is not a finite number ≥ 0.
    #[error(
        "curve `{label}` gives {value} cd at θ = {theta_deg}°, C = {c_deg}°; intensities must be finite and ≥ 0"
    )]
    BadIntensity {
        /// The curve's legend label.
        label: String,
        /// Polar angle from the axis in degrees.
        theta_deg: f64,
        /// C plane in degrees (the curve's own convention).
        c_deg: f64,
        /// The offending value.
        value: f64,
    },
    /// A value on a logarithmic axis is not a finite number > 0.
    #[error(
        "point {index} (`{label}`): {field} = {value} cannot go on a log axis; give finite values > 0 (leave out the exact reference run, whose error is 0, and pass its time as the reference line instead)"
    )]
    NotPositive {
        /// Index of the point in the input slice (or `usize::MAX` for the
        /// reference time).
        index: usize,
        /// The point's label.
        label: String,
        /// Which field: `seconds`, `max_rel_error`, `rms_rel_error` or
        /// `reference_seconds`.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A scene light without an intensity distribution was asked for.
    #[error("light `{name}` is of kind {kind}; only point lights have an intensity curve")]
    NotAPointLight {
        /// The light's name.
        name: String,
        /// `linear`, `area` or `directional`.
        kind: &'static str,
    },
    /// A light index beyond the scene's lights.
    #[error(
        "the scene has {count} light(s), numbered from 0; there is no light {index} (see `scanlux info`)"
    )]
    LightIndex {
        /// The index asked for.
        index: usize,
        /// How many lights the scene has.
        count: usize,
    },
    /// A photometric file's table is not a valid distribution (the message
    /// names the file).
    #[error("{message}")]
    Photometric {
        /// The file and the photometry crate's message.
        message: String,
    },
    /// The plotting library failed to draw (including font problems).
    #[error("drawing the chart failed: {message}")]
    Draw {
        /// The plotting library's message.
        message: String,
    },
    /// PNG encoding failed.
    #[error("encoding the PNG failed: {message}")]
    Encode {
        /// The encoder's message.
        message: String,
    },
    /// Writing the output file failed (nothing is left at `path`).
    #[error("cannot write {}: {source}; check that the folder exists and is writable", path.display())]
    Io {
        /// The output path.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// Wraps any plotting-library error as [`PlotError::Draw`].
pub(crate) fn draw_error<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw {
        message: e.to_string(),
    }
}
