//! f64 geometry for scanlux.
//!
//! Everything here works in metres in a right-handed, y-up world frame, in
//! `f64` (glam's [`DVec3`]). The crate holds only what several scanlux crates
//! share:
//!
//! - [`Plane`]: the oriented plane `n·x = d` with a unit normal, and signed
//!   distances (positive on the side the normal points to).
//! - [`polygon`]: planar polygons as vertex lists — Newell's normal, area,
//!   centroid, and Sutherland–Hodgman clipping of a convex polygon against a
//!   half-space ([`clip_to_front`]).
//! - [`triangulate`]: the one home of the face tolerances
//!   ([`PLANARITY_TOLERANCE`] relative to the polygon's diameter, convexity,
//!   area), the planar/convex tests and the ear clipper that splits a simple,
//!   possibly concave polygon into triangles — shared by scene (what is drawn)
//!   and visibility (what casts shadows) so both split the same faces the same
//!   way.
//! - [`hull`]: the convex hull of points on a plane (Andrew's monotone chain),
//!   as a subset of the points.
//! - [`Bounds3`]: axis-aligned boxes that know when they are empty.
//! - [`angle`]: numerically stable angle forms (`atan2` of cross and dot, never
//!   `acos` near ±1).
//!
//! Conventions: a polygon's vertices are listed counter-clockwise when seen
//! from the side its normal points to (right-hand rule), so Newell's normal of
//! `[(0,0,0), (1,0,0), (0,1,0)]` is `+z`.
//!
//! Written by hand because it is small and scanlux-specific; glam supplies the
//! vector types and arithmetic.

pub mod angle;
mod bounds;
pub mod hull;
mod plane;
pub mod polygon;
pub mod triangulate;

pub use angle::angle_between;
pub use bounds::Bounds3;
pub use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};
pub use hull::convex_hull_in_plane;
pub use plane::Plane;
pub use polygon::{
    area, centroid, clip_to_front, in_convex, nearest_in_convex, newell_normal, unit_normal,
};
pub use triangulate::{
    AREA_TOLERANCE, CONVEXITY_TOLERANCE, PLANARITY_TOLERANCE, TURNING_TOLERANCE, diameter,
    ear_clip, is_convex, is_planar,
};
