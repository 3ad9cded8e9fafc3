//! The occluder set: convex primitives, their BVH, and every query on it
//! (the whole inherent impl of [`Occluders`]): visibility of points,
//! directions, segments and polygons, and the illuminance through it.

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicU64, Ordering};

use scanlux_geom::{Bounds3, DVec3};
use scanlux_photometry::Light;

use crate::bvh::Bvh;
use crate::primitive::{Primitive, Primitives, convex_pieces};
use crate::source::{Seen, SourceGeometry, VisiblePart, source_geometry};
use crate::tolerance::{COINCIDENCE_REL, scale_of};
use crate::volume::ConvexVolume;
use crate::{area, linear, merge, segment};

/// How queries find the polygons to test.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Acceleration {
    /// Through the bounding volume hierarchy (the normal mode).
    Bvh,
    /// Every query tests every polygon: the reference path for benchmarks
    /// and for tests that check the BVH changes nothing.
    BruteForce,
}

/// The scene's opaque polygons, ready for shadow queries.
///
/// Polygon index = face id. Faces may be concave or slightly non-planar
/// (they are split into triangles); degenerate faces block nothing.
#[derive(Clone, Debug)]
pub struct Occluders {
    /// The occluding pieces: every face's convex pieces, coplanar
    /// neighbours merged ([`crate::merge`]).
    pub(crate) prims: Primitives,
    /// Every face's own convex pieces, unmerged, for "is this point on the
    /// face".
    face_pieces: Primitives,
    /// For each face, the indices of its pieces in `face_pieces`.
    pub(crate) face_prims: Vec<Vec<u32>>,
    /// The faces as given (for plans).
    pub(crate) faces: Vec<Vec<DVec3>>,
    bvh: Option<Bvh>,
    bounds: Bounds3,
    /// Coordinate scale of the scene in metres (largest |coordinate| or extent).
    scale: f64,
    /// Distinct for every set built in this process (a clone keeps it, as
    /// it keeps the geometry): what per-thread memos of answers about this
    /// set's faces are keyed by.
    id: u64,
}

/// The next [`Occluders`] id.
static NEXT_ID: AtomicU64 = AtomicU64::new(0);

impl Occluders {
    /// Builds the occluder set and its BVH from `polygons` (index = face id),
    /// vertices in metres.
    pub fn new(polygons: Vec<Vec<DVec3>>) -> Self {
        Self::with_acceleration(polygons, Acceleration::Bvh)
    }

    /// As [`Occluders::new`], choosing how queries find candidate polygons.
    pub fn with_acceleration(polygons: Vec<Vec<DVec3>>, acceleration: Acceleration) -> Self {
        let bounds =
            Bounds3::from_points(polygons.iter().flatten().copied().filter(|v| v.is_finite()));
        let scale = bounds.magnitude().max(bounds.extent().max_element());
        let tol = COINCIDENCE_REL * scale;
        let mut face_pieces = Primitives::default();
        for (face, poly) in polygons.iter().enumerate() {
            for piece in convex_pieces(poly) {
                face_pieces.push(&piece, face as u32);
            }
        }
        let built = merge::coplanar_neighbours(&face_pieces, scale);
        let (prims, bvh) = match acceleration {
            Acceleration::Bvh => {
                let boxes: Vec<Bounds3> =
                    (0..built.len() as u32).map(|i| built.bounds(i)).collect();
                let (bvh, order) = Bvh::build(&boxes, tol);
                (built.reordered(&order), Some(bvh))
            }
            Acceleration::BruteForce => (built, None),
        };
        let mut face_prims = vec![Vec::new(); polygons.len()];
        for i in 0..face_pieces.len() as u32 {
            face_prims[face_pieces.get(i).faces[0] as usize].push(i);
        }
        Self {
            prims,
            face_pieces,
            face_prims,
            faces: polygons,
            bvh,
            bounds,
            scale,
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
        }
    }

    /// This set's id, distinct from every other set's in this process.
    pub(crate) fn id(&self) -> u64 {
        self.id
    }

    /// Number of faces (polygons given to [`Occluders::new`]).
    pub fn face_count(&self) -> usize {
        self.faces.len()
    }

    /// Number of convex primitives after splitting concave faces.
    pub fn primitive_count(&self) -> usize {
        self.prims.len()
    }

    /// Bounding box of all finite vertices (metres).
    pub fn bounds(&self) -> Bounds3 {
        self.bounds
    }

    /// The coincidence tolerance (metres) for a query involving `points`.
    pub(crate) fn tolerance(&self, points: &[DVec3]) -> f64 {
        COINCIDENCE_REL * scale_of(points.iter().copied(), self.scale)
    }

    /// [`Occluders::tolerance`] of the receiver `p` and a source's points
    /// `source`, without gathering them into one list.
    pub(crate) fn tolerance_at(&self, p: DVec3, source: &[DVec3]) -> f64 {
        COINCIDENCE_REL * scale_of(std::iter::once(p).chain(source.iter().copied()), self.scale)
    }

    /// The coordinate scale of the scene (metres): its largest absolute
    /// coordinate or extent.
    pub(crate) fn scale(&self) -> f64 {
        self.scale
    }

    /// Primitive indices (ascending) that may meet the convex hull of
    /// `points`, never those of face `ignore`. Brute force: all of them.
    pub(crate) fn candidates(&self, points: &[DVec3], ignore: Option<u32>, tol: f64) -> Vec<u32> {
        let mut out = Vec::new();
        self.candidates_into(points, ignore, tol, &mut out, |_| true);
        out
    }

    /// As [`Occluders::candidates`], keeping only the primitives `keep`
    /// accepts, appended (ascending) to `out`: no list per call, and the
    /// filter runs before anything is stored.
    pub(crate) fn candidates_into(
        &self,
        points: &[DVec3],
        ignore: Option<u32>,
        tol: f64,
        out: &mut Vec<u32>,
        keep: impl FnMut(&Primitive<'_>) -> bool,
    ) {
        let volume = ConvexVolume::from_points(points, tol);
        self.candidates_in_volume_into(&volume, points, ignore, out, keep);
    }

    /// As [`Occluders::candidates_into`], with the convex volume of
    /// `points` given (built by the caller, e.g. with
    /// [`ConvexVolume::from_polygons`]).
    pub(crate) fn candidates_in_volume_into(
        &self,
        volume: &ConvexVolume,
        points: &[DVec3],
        ignore: Option<u32>,
        out: &mut Vec<u32>,
        mut keep: impl FnMut(&Primitive<'_>) -> bool,
    ) {
        let start = out.len();
        self.try_in_volume(volume, points, ignore, |i, prim| {
            if keep(prim) {
                out.push(i);
            }
            ControlFlow::Continue(())
        });
        out[start..].sort_unstable();
    }

    /// Calls `visit(i, prim)` for the primitives that may meet `volume`
    /// (the convex hull of `points`, as [`Occluders::candidates_in_volume_into`]
    /// finds them, `ignore`'s face left out) in the BVH's deterministic walk
    /// order, until it breaks.
    pub(crate) fn try_in_volume(
        &self,
        volume: &ConvexVolume,
        points: &[DVec3],
        ignore: Option<u32>,
        mut visit: impl FnMut(u32, &Primitive<'_>) -> ControlFlow<()>,
    ) {
        // Without a BVH every primitive is a candidate, as there.
        let walked = self.bvh.is_some();
        let mut look = |i: u32| {
            let prim = self.prims.get(i);
            if ignore.is_none_or(|f| !prim.of_face(f))
                && (!walked || volume.may_overlap_polygon(prim.vertices, prim.normal, points))
            {
                visit(i, &prim)
            } else {
                ControlFlow::Continue(())
            }
        };
        let _ = match &self.bvh {
            Some(bvh) => bvh.try_for_each_in_volume(volume, look),
            None => (0..self.prims.len() as u32).try_for_each(&mut look),
        };
    }

    /// The faces (ascending, each once) that may cut through the convex hull
    /// of `points` (metres), leaving out the faces listed in `ignore`.
    ///
    /// Conservative: every face with a convex piece that meets the hull and
    /// whose plane has hull points strictly on both sides (beyond the
    /// coincidence tolerance) is listed; a few that do not meet it may be
    /// (the same culling the exact queries use). A face whose plane only
    /// touches the hull (a wall meeting the floor at a room corner) is left
    /// out: it can block no segment between two hull points except segments
    /// lying in its own plane. With no face listed, no segment between two
    /// points of the hull is blocked, so a caller can skip exact visibility
    /// for a whole bundle of rays (between two patches, say).
    pub fn faces_crossing_hull(&self, points: &[DVec3], ignore: &[u32]) -> Vec<u32> {
        let tol = self.tolerance(points);
        let mut faces: Vec<u32> = self
            .candidates(points, None, tol)
            .into_iter()
            .filter_map(|i| {
                let prim = self.prims.get(i);
                let (lo, hi) = points.iter().fold((0.0f64, 0.0f64), |(lo, hi), &q| {
                    let d = prim.distance(q);
                    (lo.min(d), hi.max(d))
                });
                (lo < -tol && hi > tol && !prim.faces.iter().any(|f| ignore.contains(f)))
                    .then_some(prim.faces)
            })
            .flatten()
            .copied()
            .collect();
        faces.sort_unstable();
        faces.dedup();
        faces
    }

    /// Is the open segment from receiver `p` (normal `n`) to the point `s`
    /// free of every face except `ignore`?
    ///
    /// False when `s` is not strictly in front of the receiver plane. Hits
    /// within the coincidence tolerance of either end do not count (a
    /// receiver lying on a surface is not shadowed by it; a source touching
    /// a face is not hidden by it), nor do faces containing the segment
    /// (coplanar). Hits on a polygon's edge count, so light does not leak
    /// through the shared edges of a closed mesh.
    pub fn point_visible(&self, p: DVec3, n: DVec3, s: DVec3, ignore: Option<u32>) -> bool {
        if n.dot(s - p) <= 0.0 {
            return false;
        }
        !self.segment_blocked(p, s, ignore)
    }

    /// Is the ray from `p` toward `toward` (a direction to a light at
    /// infinity, any length) free of faces? False when `toward` is not in
    /// front of the receiver plane.
    pub fn direction_visible(
        &self,
        p: DVec3,
        n: DVec3,
        toward: DVec3,
        ignore: Option<u32>,
    ) -> bool {
        if n.dot(toward) <= 0.0 {
            return false;
        }
        let Some(far) = self.far_point(p, toward) else {
            return true;
        };
        !self.segment_blocked(p, far, ignore)
    }

    /// A point along `p + λ·dir` beyond every face (None for an empty scene).
    pub(crate) fn far_point(&self, p: DVec3, dir: DVec3) -> Option<DVec3> {
        if self.prims.is_empty() {
            return None;
        }
        let dir = dir.try_normalize()?;
        let reach = (self.bounds.union(Bounds3::from_points([p])))
            .extent()
            .length();
        Some(p + dir * (2.0 * reach + 1.0))
    }

    /// Is `p` on face `face` (within `tol` metres of one of its convex
    /// pieces, in its plane and inside its edges)?
    pub(crate) fn face_contains(&self, face: u32, p: DVec3, tol: f64) -> bool {
        self.face_prims.get(face as usize).is_some_and(|list| {
            list.iter().any(|&i| {
                let prim = self.face_pieces.get(i);
                prim.distance(p).abs() <= tol && segment::contains(&prim, p, tol)
            })
        })
    }

    /// Any primitive (not of face `ignore`) blocking the open segment p→s.
    pub(crate) fn segment_blocked(&self, p: DVec3, s: DVec3, ignore: Option<u32>) -> bool {
        let tol = self.tolerance(&[p, s]);
        let test = |i: u32| {
            let prim = self.prims.get(i);
            ignore.is_none_or(|f| !prim.of_face(f)) && segment::blocks(&prim, p, s, tol)
        };
        match &self.bvh {
            Some(bvh) => bvh.any_on_segment(p, s - p, test),
            None => (0..self.prims.len() as u32).any(test),
        }
    }

    /// The parameter intervals `[t0, t1] ⊆ [0, 1]` of the linear source
    /// `a + t·(b − a)` that receiver `p` (normal `n`) sees: in front of its
    /// plane and not hidden by any face except `ignore`. Sorted, disjoint.
    pub fn linear_visible_intervals(
        &self,
        p: DVec3,
        n: DVec3,
        a: DVec3,
        b: DVec3,
        ignore: Option<u32>,
    ) -> Vec<(f64, f64)> {
        match self.visible_part(p, n, &SourceGeometry::Linear { a, b }, ignore) {
            VisiblePart::Intervals(v) => v,
            _ => Vec::new(),
        }
    }

    /// The visible part of the area source `source` (planar convex polygon,
    /// counter-clockwise seen from its lit side) from receiver `p` (normal
    /// `n`): the source clipped to the receiver's front half-space minus the
    /// shadows of every face except `ignore`, as disjoint convex pieces in
    /// the source's plane, each with sign `+1.0` and the source's
    /// orientation, ready for a signed Lambert sum. Empty when `p` is behind
    /// or in the source's plane.
    pub fn area_visible_pieces(
        &self,
        p: DVec3,
        n: DVec3,
        source: &[DVec3],
        ignore: Option<u32>,
    ) -> Vec<(Vec<DVec3>, f64)> {
        match self.visible_part(p, n, &SourceGeometry::Area(source.to_vec()), ignore) {
            VisiblePart::Pieces(v) => v.into_iter().map(|piece| (piece, 1.0)).collect(),
            _ => Vec::new(),
        }
    }

    /// The part of `source` that receiver `p` (normal `n`) sees past every
    /// face except `ignore` (see [`VisiblePart`]).
    pub fn visible_part(
        &self,
        p: DVec3,
        n: DVec3,
        source: &SourceGeometry,
        ignore: Option<u32>,
    ) -> VisiblePart {
        self.seen_from(p, n, source, ignore, None)
            .0
            .into_part(p, n, source)
    }

    /// Illuminance (lux) at `p` (unit normal `n`) from `light`, with exact
    /// shadows of every face except `ignore` (the receiver's own).
    pub fn visible_illuminance(
        &self,
        p: DVec3,
        n: DVec3,
        light: &Light,
        ignore: Option<u32>,
    ) -> f64 {
        self.visible_part(p, n, &source_geometry(light), ignore)
            .illuminance(light, p, n)
    }

    /// As [`Occluders::visible_part`] (before the answer is spelled out,
    /// see [`Seen`]), testing only the primitives in `list` when given (they
    /// must include every primitive that can hide the source from `p`, and
    /// exclude face `ignore`); also says whether one occluder alone hid
    /// everything (umbra). A linear or area source that no candidate
    /// shadows is [`Seen::Unoccluded`]: its front part, which is what
    /// `source::unoccluded` builds from the same `p`, `n` and source.
    pub(crate) fn seen_from(
        &self,
        p: DVec3,
        n: DVec3,
        source: &SourceGeometry,
        ignore: Option<u32>,
        list: Option<&[u32]>,
    ) -> (Seen, bool) {
        match source {
            SourceGeometry::Point(s) => {
                let seen = n.dot(*s - p) > 0.0 && !self.blocked_by(p, *s, ignore, list);
                (Seen::Part(VisiblePart::Whole(seen)), false)
            }
            SourceGeometry::Directional(toward) => {
                let seen = n.dot(*toward) > 0.0
                    && self
                        .far_point(p, *toward)
                        .is_none_or(|far| !self.blocked_by(p, far, ignore, list));
                (Seen::Part(VisiblePart::Whole(seen)), false)
            }
            SourceGeometry::Linear { a, b } => {
                let (a, b) = (*a, *b);
                let Some(front) = linear::front_interval(p, n, a, b) else {
                    return (Seen::Dark, false);
                };
                let tol = self.tolerance(&[p, a, b]);
                let owned;
                let candidates = match list {
                    Some(l) => l,
                    None => {
                        let (fa, fb) = (a + (b - a) * front.0, a + (b - a) * front.1);
                        owned = self.candidates(&[p, fa, fb], ignore, tol);
                        &owned
                    }
                };
                let v = linear::visible_intervals(&self.prims, candidates, p, a, b, front, tol);
                if v.intervals == [front] {
                    return (Seen::Unoccluded, false);
                }
                (Seen::Part(VisiblePart::Intervals(v.intervals)), v.umbra)
            }
            SourceGeometry::Area(vertices) => {
                let tol = self.tolerance_at(p, vertices);
                let Some(front) = area::front_part(p, n, vertices) else {
                    return (Seen::Dark, false);
                };
                let owned;
                let candidates = match list {
                    Some(l) => l,
                    None => {
                        let mut hull = vec![p];
                        hull.extend_from_slice(&front);
                        owned = self.candidates(&hull, ignore, tol);
                        &owned
                    }
                };
                let v = area::visible_pieces(&self.prims, candidates, p, &front, tol);
                if v.unshadowed {
                    return (Seen::Unoccluded, false);
                }
                (Seen::Part(VisiblePart::Pieces(v.pieces)), v.umbra)
            }
        }
    }

    /// Is the open segment p→s blocked, testing `list` when given?
    fn blocked_by(&self, p: DVec3, s: DVec3, ignore: Option<u32>, list: Option<&[u32]>) -> bool {
        match list {
            None => self.segment_blocked(p, s, ignore),
            Some(list) => {
                let tol = self.tolerance(&[p, s]);
                list.iter()
                    .any(|&i| segment::blocks(&self.prims.get(i), p, s, tol))
            }
        }
    }
}
