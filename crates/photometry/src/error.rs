//! The crate's one error type.

use thiserror::Error;

/// Why a light source or distribution could not be built.
///
/// Every constructor of this crate validates its input once and returns one
/// of these; the kernels themselves never fail. Each variant names the
/// offending quantity (`what`), where it sits (`index`) and its value, and
/// its message says what to change.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PhotometryError {
    /// A value that must be a finite number is NaN or infinite.
    #[error("{what} must be a finite number, got {value}; give a finite value")]
    NonFinite {
        /// The quantity, e.g. "intensity (cd)" or "vertex 2 of area source".
        what: String,
        /// The offending value (or the first non-finite component).
        value: f64,
    },
    /// A value that must be ≥ 0 is negative.
    #[error(
        "{what} must be >= 0, got {value}; intensities, luminances and illuminances cannot be negative"
    )]
    Negative {
        /// The quantity.
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A table has too few entries to interpolate.
    #[error("{what} has {len} entries; at least {min} are needed")]
    TableTooShort {
        /// The table.
        what: String,
        /// Its length.
        len: usize,
        /// The minimum length.
        min: usize,
    },
    /// A uniform table's step does not divide 180°.
    #[error(
        "table step {step_deg}° does not divide 180°; use a step such as 1, 2.5, 5 or 10 degrees, or give explicit angles"
    )]
    StepDoesNotDivide180 {
        /// The step in degrees.
        step_deg: f64,
    },
    /// A uniform table lists more values than fit between 0° and 180°.
    #[error("a table with step {step_deg}° can hold at most {max} values (0° to 180°), got {len}")]
    TableTooLong {
        /// The step in degrees.
        step_deg: f64,
        /// The number of values given.
        len: usize,
        /// The number that fit.
        max: usize,
    },
    /// An angle list is not strictly increasing.
    #[error(
        "{what}: angle {index} ({value}°) is not greater than the previous one ({previous}°); angles must increase strictly"
    )]
    AnglesNotIncreasing {
        /// The angle list.
        what: String,
        /// Index of the offending angle.
        index: usize,
        /// The previous angle in degrees.
        previous: f64,
        /// The offending angle in degrees.
        value: f64,
    },
    /// An angle lies outside its allowed range.
    #[error("{what}: angle {index} is {value}°, outside [{min}°, {max}°]")]
    AngleOutOfRange {
        /// The angle list.
        what: String,
        /// Index of the offending angle.
        index: usize,
        /// The angle in degrees.
        value: f64,
        /// Lower bound in degrees.
        min: f64,
        /// Upper bound in degrees.
        max: f64,
    },
    /// A table's value count does not match its angle count.
    #[error("{what} has {found} values but {expected} angles; give one value per angle")]
    LengthMismatch {
        /// The table (for C–γ tables, the C plane).
        what: String,
        /// The number of angles.
        expected: usize,
        /// The number of values.
        found: usize,
    },
    /// Spot cone angles are out of order or out of range.
    #[error(
        "spot cone angles must satisfy 0 <= inner <= outer <= pi/2 rad, got inner {inner_rad} rad, outer {outer_rad} rad"
    )]
    ConeAngles {
        /// The inner cone angle in radians.
        inner_rad: f64,
        /// The outer cone angle in radians.
        outer_rad: f64,
    },
    /// A direction vector (axis, direction of travel) has zero length.
    #[error("{what} has zero length; give a non-zero direction")]
    ZeroDirection {
        /// The vector.
        what: String,
    },
    /// The C0 hint of a point source is parallel to its axis.
    #[error(
        "the C0 direction hint is parallel to the axis; give a direction perpendicular to the axis (it fixes where C = 0 lies)"
    )]
    C0HintParallelToAxis,
    /// A linear source's end points coincide.
    #[error(
        "linear source end points coincide at ({x}, {y}, {z}); give two distinct points or use a point source"
    )]
    ZeroLength {
        /// x of the common point (m).
        x: f64,
        /// y of the common point (m).
        y: f64,
        /// z of the common point (m).
        z: f64,
    },
    /// An area source has fewer than three vertices.
    #[error("area source has {count} vertices; a polygon needs at least 3")]
    TooFewVertices {
        /// The number of vertices.
        count: usize,
    },
    /// An area source's vertices enclose no area.
    #[error("area source has zero area (collinear or coincident vertices)")]
    ZeroArea,
    /// An area source's vertex lies off the polygon's plane.
    #[error(
        "area source vertex {index} lies {distance} m off the polygon's plane (tolerance {tolerance} m); area sources must be planar"
    )]
    NonPlanar {
        /// Index of the vertex.
        index: usize,
        /// Its distance from the plane (m).
        distance: f64,
        /// The allowed distance (m).
        tolerance: f64,
    },
    /// An area source's polygon is not convex (or not wound consistently).
    #[error(
        "area source is not convex at vertex {index}; split it into convex polygons (vertices counter-clockwise seen from the lit side)"
    )]
    NonConvex {
        /// Index of the vertex where the turn direction flips.
        index: usize,
    },
}

/// Checks that `value` is finite and ≥ 0.
pub(crate) fn check_non_negative(what: &str, value: f64) -> Result<f64, PhotometryError> {
    if !value.is_finite() {
        return Err(PhotometryError::NonFinite {
            what: what.to_owned(),
            value,
        });
    }
    if value < 0.0 {
        return Err(PhotometryError::Negative {
            what: what.to_owned(),
            value,
        });
    }
    Ok(value)
}

/// Checks that every component of `v` is finite.
pub(crate) fn check_finite_vec(
    what: &str,
    v: scanlux_geom::DVec3,
) -> Result<scanlux_geom::DVec3, PhotometryError> {
    for c in v.to_array() {
        if !c.is_finite() {
            return Err(PhotometryError::NonFinite {
                what: what.to_owned(),
                value: c,
            });
        }
    }
    Ok(v)
}

/// A finite, non-zero direction, normalised.
pub(crate) fn check_direction(
    what: &str,
    v: scanlux_geom::DVec3,
) -> Result<scanlux_geom::DVec3, PhotometryError> {
    let v = check_finite_vec(what, v)?;
    // Scale first so that tiny or huge (but finite) vectors normalise cleanly.
    let m = v.abs().max_element();
    if m == 0.0 {
        return Err(PhotometryError::ZeroDirection {
            what: what.to_owned(),
        });
    }
    Ok((v / m).normalize())
}
