//! Exact shadows and per-source culling for scanlux.
//!
//! For a receiver point P with normal n and a source, this crate answers
//! which part of the source P sees, exactly (up to f64 rounding):
//!
//! - **Point source S**: is the open segment P→S blocked?
//!   ([`Occluders::point_visible`]).
//! - **Linear source A→B**: the visible parameter intervals of
//!   `A + t·(B − A)`, from the light triangle (P, A, B): every convex
//!   occluder meets its plane in a chord, the part of the chord inside the
//!   triangle maps through P to a hidden interval `[t0, t1]`
//!   (`t = β/(α+β)` for `X − P = α(A−P) + β(B−P)`), the intervals are merged,
//!   and the complement within the receiver's front interval is returned
//!   ([`Occluders::linear_visible_intervals`]).
//! - **Area source**: the horizon-clipped source minus the occluders' shadows
//!   from P, as disjoint convex pieces with sign +1
//!   ([`Occluders::area_visible_pieces`]).
//!
//! Conventions: metres, f64; polygon index = face id; polygons may be concave
//! (split into convex pieces at build time), and coplanar pieces that share
//! an edge are merged while their union stays convex (the same point set,
//! fewer shadows to subtract: a triangulated quad casts one). Coincidences (receiver on a
//! surface, source touching an occluder, coplanar faces) are decided with
//! [`tolerance::COINCIDENCE_REL`] times the coordinate scale, never a fixed
//! offset: a face through the receiver or containing the ray does not block
//! it; a ray through an edge shared by two faces is blocked.
//!
//! Illuminance: [`Occluders::visible_illuminance`] and [`LightPlan`] multiply
//! this visibility with the exact kernels of `scanlux-photometry` — the point
//! kernel when P→S is free, `LinearSource::illuminance_interval` summed over
//! the visible intervals, `polygon_illuminance_signed` summed over the
//! visible pieces (wound like the source, so each term is positive), and
//! `E⊥·cos α` for a directional light whose ray is free.
//!
//! Acceleration: an SAH bounding volume hierarchy ([`Acceleration::Bvh`]) with
//! segment any-hit and convex-volume overlap queries; a brute-force mode
//! ([`Acceleration::BruteForce`]) exists as the reference for benches.
//!
//! Culling: a [`SourcePlan`] per source decides once which faces the source
//! cannot light at all and which occluders can shadow each face (those
//! meeting the convex hull of the face and the source); a face without
//! candidates never runs a shadow test. A region of a face (a Gouraud
//! triangle, the points of a pixel tile) is tested at once
//! ([`SourcePlan::region_test`]): dark, unoccluded, or partial with the
//! occluders that may meet the hull of region and source ([`RegionTest`]),
//! a list smaller regions inside it and the region's receivers scan instead
//! of the face's. [`PlanStats`] counts every
//! saving for a `--stats` report. Plans are `Sync`: query them from many
//! threads; results do not depend on the thread count (candidates are
//! processed in ascending primitive order).

mod area;
mod bvh;
mod illuminance;
mod linear;
pub mod listed;
mod merge;
mod occluders;
mod plan;
mod primitive;
mod segment;
mod source;
mod stats;
pub mod tolerance;
mod volume;

pub use illuminance::{CONE_MARGIN_RAD, LightPlan, lit_cone};
pub use occluders::{Acceleration, Occluders};
pub use plan::{RegionShadow, RegionTest, SourcePlan};
pub use source::{LitCone, SourceGeometry, VisiblePart, source_geometry};
pub use stats::PlanStats;
