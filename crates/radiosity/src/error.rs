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
    /// The surfaces are too many for the link budget: with no clusters, the
    /// root links join every pair of sides that face each other, so the
    /// solve could need up to S(S − 1) of them for S = 2 × surfaces sides
    /// before any refinement (refused before any is made).
    #[error(
        "{surfaces} surfaces could need {root_links} root links (one per pair of their {sides} sides), more than the link budget of {max_links}: without clustering the solve grows with the square of the surface count and handles up to about {most} surfaces; render without interreflection, or simplify the geometry"
    )]
    TooManySurfaces {
        /// Surfaces given.
        surfaces: usize,
        /// Their sides (two per surface).
        sides: u64,
        /// S(S − 1): the root links they could need.
        root_links: u64,
        /// [`crate::Settings::max_links`].
        max_links: usize,
        /// The largest surface count within the budget.
        most: u64,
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
