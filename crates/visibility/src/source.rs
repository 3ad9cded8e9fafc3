//! What a source is, geometrically, and what part of it a receiver sees.

use scanlux_geom::DVec3;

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
