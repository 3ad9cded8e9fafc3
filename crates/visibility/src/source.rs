//! What a source is, geometrically, what part of it a receiver sees, and
//! the illuminance through that part: exact visibility times the exact
//! kernels (`VisiblePart::illuminance`).
//!
//! - Point source: `E` of the kernel when the open segment P→S is free.
//! - Linear source: Σ over visible intervals of
//!   `LinearSource::illuminance_interval(p, n, t0, t1)`.
//! - Area source: Σ over visible pieces of `polygon_illuminance_signed`
//!   (pieces keep the source's winding, counter-clockwise seen from P on the
//!   lit side, so each term is positive).
//! - Directional: `E⊥·cos α` when the ray toward the light is free.

use std::borrow::Cow;

use scanlux_geom::DVec3;
use scanlux_photometry::{Light, polygon_illuminance_signed};

use crate::{area, linear};

/// The shape of a light source as far as shadows are concerned (metres).
#[derive(Clone, Debug, PartialEq)]
pub enum SourceGeometry {
    /// A point source at this position.
    Point(DVec3),
    /// A linear source from `a` to `b`; parameters `t ∈ [0, 1]` run a → b.
    Linear {
        /// Start.
        a: DVec3,
        /// End.
        b: DVec3,
    },
    /// A planar convex polygon, counter-clockwise seen from its lit side.
    Area(Vec<DVec3>),
    /// A light at infinity in this direction (from the receiver toward the
    /// light; any length).
    Directional(DVec3),
}

/// The shadow geometry of a light.
pub fn source_geometry(light: &Light) -> SourceGeometry {
    match light {
        Light::Point(s) => SourceGeometry::Point(s.position()),
        Light::Linear(s) => SourceGeometry::Linear { a: s.a(), b: s.b() },
        Light::Area(s) => SourceGeometry::Area(s.vertices().to_vec()),
        Light::Directional(s) => SourceGeometry::Directional(-s.direction()),
    }
}

/// The part of a source a receiver sees.
#[derive(Clone, Debug, PartialEq)]
pub enum VisiblePart {
    /// Point or directional source: seen (true) or not.
    Whole(bool),
    /// Linear source: sorted disjoint visible parameter intervals.
    Intervals(Vec<(f64, f64)>),
    /// Area source: disjoint convex visible pieces, each with sign +1 and
    /// the source's orientation.
    Pieces(Vec<Vec<DVec3>>),
}

impl VisiblePart {
    /// True when nothing of the source is seen.
    pub fn is_dark(&self) -> bool {
        match self {
            Self::Whole(seen) => !seen,
            Self::Intervals(v) => v.is_empty(),
            Self::Pieces(v) => v.is_empty(),
        }
    }

    /// Illuminance (lux) from `light` through this part of it (computed
    /// from [`source_geometry`]`(light)`) at `p` with unit normal `n`.
    pub(crate) fn illuminance(&self, light: &Light, p: DVec3, n: DVec3) -> f64 {
        match (light, self) {
            (_, VisiblePart::Whole(false)) => 0.0,
            (Light::Point(_) | Light::Directional(_), VisiblePart::Whole(true)) => {
                light.illuminance(p, n)
            }
            (Light::Linear(s), VisiblePart::Intervals(iv)) => iv
                .iter()
                .map(|&(t0, t1)| s.illuminance_interval(p, n, t0, t1))
                .sum(),
            (Light::Area(s), VisiblePart::Pieces(pieces)) => pieces
                .iter()
                .map(|piece| polygon_illuminance_signed(piece, p, n, s.luminance()))
                .sum::<f64>()
                .max(0.0),
            // A part of another shape than the light cannot arise (the part is
            // computed from the light's own geometry); nothing is lit.
            _ => 0.0,
        }
    }
}

/// A query's answer for one receiver before it is spelled out as a
/// [`VisiblePart`]: the answers that are the source's dark or unoccluded
/// shape carry no geometry, so a caller that wants only the illuminance and
/// holds the unoccluded kernel already (`SourcePlan::seen_illuminance`)
/// builds none.
#[derive(Debug)]
pub(crate) enum Seen {
    /// Nothing of the source (`dark`).
    Dark,
    /// Nothing occludes: what the receiver plane leaves of the source
    /// (`unoccluded`), found by a plan or by an exact computation in
    /// which no candidate cast a shadow.
    Unoccluded,
    /// What the exact computation found.
    Part(VisiblePart),
}

impl Seen {
    /// The answer as a [`VisiblePart`] of `source` at `p` (normal `n`).
    pub(crate) fn into_part(self, p: DVec3, n: DVec3, source: &SourceGeometry) -> VisiblePart {
        match self {
            Seen::Dark => dark(source),
            Seen::Unoccluded => unoccluded(p, n, source),
            Seen::Part(part) => part,
        }
    }
}

/// "Nothing seen", in the source's shape.
fn dark(source: &SourceGeometry) -> VisiblePart {
    match source {
        SourceGeometry::Point(_) | SourceGeometry::Directional(_) => VisiblePart::Whole(false),
        SourceGeometry::Linear { .. } => VisiblePart::Intervals(Vec::new()),
        SourceGeometry::Area(_) => VisiblePart::Pieces(Vec::new()),
    }
}

/// What `p` sees with no occluder at all (the receiver plane still clips).
fn unoccluded(p: DVec3, n: DVec3, source: &SourceGeometry) -> VisiblePart {
    match source {
        SourceGeometry::Point(s) => VisiblePart::Whole(n.dot(*s - p) > 0.0),
        SourceGeometry::Directional(d) => VisiblePart::Whole(n.dot(*d) > 0.0),
        SourceGeometry::Linear { a, b } => {
            VisiblePart::Intervals(linear::front_interval(p, n, *a, *b).into_iter().collect())
        }
        SourceGeometry::Area(v) => VisiblePart::Pieces(
            area::front_part(p, n, v)
                .map(Cow::into_owned)
                .into_iter()
                .collect(),
        ),
    }
}

/// Where a point source's distribution is non-zero: the cone of directions
/// within `half_angle` (radians) of `axis` (unit) about the source.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LitCone {
    /// Unit axis (θ = 0).
    pub axis: DVec3,
    /// I(θ) = 0 for every θ ≥ this angle (radians, in (0, π)).
    pub half_angle: f64,
}
