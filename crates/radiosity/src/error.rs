//! Errors of the solve's input.

use thiserror::Error;

/// Why a radiosity solve could not start.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RadiosityError {
    /// A surface has fewer than three vertices.
    #[error("surface {surface}: {count} vertices, at least 3 are needed")]
    TooFewVertices {
        /// Index into the surfaces.
        surface: usize,
        /// Vertices given.
        count: usize,
    },
    /// A vertex is NaN or infinite.
    #[error("surface {surface}: vertex {index} is not finite")]
    NonFiniteVertex {
        /// Index into the surfaces.
        surface: usize,
        /// Vertex index.
        index: usize,
    },
    /// The polygon has no area (collinear or coincident vertices).
    #[error("surface {surface}: the polygon has zero area")]
    ZeroArea {
        /// Index into the surfaces.
        surface: usize,
    },
    /// The polygon is not convex (split concave faces into convex pieces
    /// that share the face id).
    #[error("surface {surface}: the polygon is not convex")]
    NonConvex {
        /// Index into the surfaces.
        surface: usize,
    },
    /// A reflectance is outside [0, 1) or not finite (ρ = 1 would make the
    /// closed-room series diverge).
    #[error("surface {surface}: reflectance {rho} is outside [0, 1)")]
    Reflectance {
        /// Index into the surfaces.
        surface: usize,
        /// The offending channel value.
        rho: f64,
    },
    /// A surface names a face the occluder set does not have.
    #[error("surface {surface}: face {face} is not an occluder face (there are {faces})")]
    UnknownFace {
        /// Index into the surfaces.
        surface: usize,
        /// The face id given.
        face: u32,
        /// Number of occluder faces.
        faces: usize,
    },
    /// A setting is out of range.
    #[error("setting {name} = {value} is out of range ({expected})")]
    Setting {
        /// The setting's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
}
