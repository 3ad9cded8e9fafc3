//! Named tolerances, all relative to the coordinates' magnitude.
//!
//! Every "is this point on that plane / edge" decision in the crate compares a
//! signed distance (metres) with `COINCIDENCE_REL × scale`, where `scale` is
//! the largest absolute coordinate (or extent) of the scene and the query. A
//! bare absolute epsilon such as 1e-4 m would be far too coarse for a 1 mm
//! detail and far too fine at coordinates of 1e5 m.

/// Relative tolerance for coincidence (point on plane, point on edge,
/// receiver on a surface), as a fraction of the coordinate scale.
///
/// Reason: the points scanlux asks about come out of interpolation and
/// clipping with rounding errors of a few ulps (≈ 1e-16 relative) times a
/// handful of operations; 1e-9 of the coordinate magnitude is six orders above
/// that noise and still far below any modelled detail (0.1 µm in a 100 m scene).
pub const COINCIDENCE_REL: f64 = 1e-9;

/// Pieces of a visible area-source region whose area is below this fraction
/// of the source's area are dropped.
///
/// Reason: convex subtraction leaves zero-width slivers along shared occluder
/// edges (area ≈ rounding); their Lambert contribution is below 1e-20 of the
/// source's and they only slow later subtractions.
pub(crate) const SLIVER_AREA_REL: f64 = 1e-20;

/// Point sets larger than this use only their bounding box as the convex
/// volume of a culling query (the supporting-plane search is cubic in the
/// number of points). Conservative: a box contains the hull.
pub(crate) const MAX_HULL_POINTS: usize = 16;

/// Two convex polygons with more points than this together use the
/// generic search ([`MAX_HULL_POINTS`]: their box) for their hull's
/// volume: the bridge planes of `ConvexVolume::from_polygons` cost
/// 2·|a|·|b| tests of every point, cubic in the count as well, and 64
/// points (a pixel tile's hull and a source) stay well under a BVH query.
pub(crate) const MAX_BRIDGE_HULL_POINTS: usize = 64;

/// The coordinate scale of a set of points: the largest absolute coordinate,
/// at least `floor`.
pub(crate) fn scale_of(points: impl IntoIterator<Item = scanlux_geom::DVec3>, floor: f64) -> f64 {
    points
        .into_iter()
        .fold(floor, |s, p| s.max(p.abs().max_element()))
}
