//! Per-source plans: which faces a source can light, and which occluders
//! can shadow each of them.
//!
//! Built per source (design §4 step 2) in blocks of faces, each block on
//! the first query of one of its faces (so a frame plans only the faces it
//! shows), and used for every receiver point on a face:
//!
//! - a face no part of the source can light is *unlit*: outside a point
//!   source's lit cone (I(θ) = 0; tested with the face's bounding sphere),
//!   the whole source behind or in the face's plane (for a linear source:
//!   both endpoints), or the face wholly behind an area source's plane;
//! - a source crossed by the face's plane keeps only its front part for
//!   that face (the linear source's front parameter interval, the area
//!   source clipped to the face's front half-space);
//! - the candidate occluders of a lit face are the primitives that may meet
//!   the convex hull of the face and the (front part of the) source — every
//!   ray from a point of the face to a point of the source lies in that
//!   hull — minus the face's own, those on or behind the face's plane and
//!   (area sources) those on or behind the source's plane. A face with none
//!   never runs a shadow test.
//!
//! A query whose receiver is not on its face's plan (a normal other than the
//! planned one, point not on the face within the tolerance) falls back to
//! the unplanned path, so a plan can never change an answer, only skip work.

use std::sync::{Arc, OnceLock};

use scanlux_geom::{Bounds3, DVec3, polygon};

use crate::area;
use crate::linear;
use crate::occluders::Occluders;
use crate::source::{LitCone, SourceGeometry, VisiblePart};
use crate::stats::{PlanStats, QueryCounters};
use crate::tolerance::{COINCIDENCE_REL, scale_of};
use crate::volume::ConvexVolume;

/// Largest distance between a query's unit normal and the face's planned
/// unit normal for the plan to answer it.
///
/// Reason: the plan's decisions (source behind the face, the front part of a
/// crossed source, the hull that bounds the candidates) hold for the planned
/// receiver plane only; a receiver normal tilted by θ moves that plane by
/// θ·r at distance r, and lights sources the plan found unlit. 1e-12 admits
/// the same normal renormalized or recomputed (a few ulps) and keeps the
/// tilt's effect (1e-12·r) below the plan's coincidence tolerance (1e-9 of
/// the coordinate scale); any other normal takes the unplanned path.
const NORMAL_MATCH: f64 = 1e-12;

/// Candidate lists longer than this are not scanned per query; the query
/// asks the BVH for the primitives near its own light triangle or pyramid
/// instead (same answer, fewer primitives for big faces under clutter).
const LIST_SCAN_MAX: usize = 48;

/// Region lists ([`SourcePlan::region_candidates`]) longer than this are
/// not used: each receiver asks the BVH for its own (shorter) list instead.
/// Every receiver runs the exact computation over the whole list, so a
/// region whose hull is much larger than one receiver's light triangle or
/// pyramid (a pixel tile on a floor seen at a grazing angle spans metres)
/// costs more per receiver than the query it saves; 128 primitives is
/// about the cost of one BVH volume query at the offices' depth.
const REGION_LIST_MAX: usize = 128;

/// Region lists are shared only over faces whose plane has every source
/// point more than this many times the face's tolerance in front of it: a
/// receiver counts as on the face within one tolerance of its plane, so it
/// then has the whole source strictly in front (its front part is the
/// source, bit for bit), with a tolerance to spare for rounding.
const REGION_FRONT_TOLERANCES: f64 = 2.0;

/// Receivers of one face in one pixel tile are settled by one region test
/// ([`SourcePlan::visible_parts`]) only when there are at least this many:
/// the test costs about what a few receivers' own queries do (a convex hull,
/// one scan or BVH query over the hull of region and source), so for one to
/// three receivers it is not worth trying.
const REGION_SHADOW_MIN_POINTS: usize = 4;

/// Faces per block: the unit of (lazy) planning and of storage of a plan.
///
/// Blocks are cut at fixed face indices (never by thread count) and each is
/// built, by whichever thread first queries one of its faces, from the
/// block's faces alone, so a plan's contents do not depend on how many
/// threads built it or in which order. A frame queries only the faces it
/// shows (exact mode) and a block is planned only when one of its faces is
/// asked about: 64 faces keep that granularity fine (a 100k-face office
/// shows a fraction of its faces) while a block's work (tens of
/// microseconds to milliseconds) stays above the cost of its lock.
const BLOCK_FACES: usize = 64;

/// A lit face's reach that is the whole source (see [`Reach`]).
const WHOLE_SOURCE: u32 = u32::MAX;

/// What the plan decided for one face (8 bytes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Decision {
    /// Degenerate face (no usable normal, no primitive) or degenerate
    /// source: every query takes the unplanned path.
    Unplanned,
    /// No part of the source can light the face.
    Unlit,
    /// One convex occluder hides the whole source from the whole face.
    Umbra,
    /// Lit; its `count` candidates (possibly none) may shadow it. `reach`
    /// indexes the block's reaches, or is [`WHOLE_SOURCE`].
    Lit { reach: u32, count: u32 },
}

/// The plans of [`BLOCK_FACES`] consecutive faces for one source.
#[derive(Debug)]
struct Block {
    decisions: Vec<Decision>,
    /// Face k of the block has its candidates (ascending primitive indices)
    /// in `bytes[offsets[k]..offsets[k + 1]]`, delta-encoded (see
    /// `encode_candidates`): one allocation per block instead of one per
    /// face, and about a byte per candidate instead of four, since the BVH
    /// stores nearby primitives at nearby indices.
    offsets: Vec<usize>,
    bytes: Vec<u8>,
    /// Reaches of lit faces that are not the whole source (split sources,
    /// directional translations).
    reaches: Vec<Reach>,
    stats: PlanStats,
}

/// The far end of the rays from a face to its source, as the plan's hull
/// used it: the (front part of the) source's points, or for a directional
/// light the translation that carries a receiver to beyond the scene.
#[derive(Clone, Debug)]
enum Reach {
    Points(Vec<DVec3>),
    Translate(DVec3),
}

/// One face's plan as a query sees it.
struct FaceView<'p> {
    normal: DVec3,
    tol: f64,
    decision: Decision,
    candidates: Candidates<'p>,
    reach: Option<&'p Reach>,
}

/// A face's delta-encoded candidate list.
#[derive(Clone, Copy)]
struct Candidates<'p> {
    bytes: &'p [u8],
    count: usize,
}

impl<'p> Candidates<'p> {
    fn len(&self) -> usize {
        self.count
    }

    fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The primitive indices, ascending.
    fn iter(&self) -> impl Iterator<Item = u32> + 'p {
        let mut bytes = self.bytes.iter();
        let mut last: Option<u32> = None;
        std::iter::from_fn(move || {
            let mut value: u32 = 0;
            let mut shift = 0;
            loop {
                let b = *bytes.next()?;
                value |= u32::from(b & 0x7f).checked_shl(shift)?;
                if b & 0x80 == 0 {
                    break;
                }
                shift += 7;
            }
            let next = match last {
                None => value,
                Some(l) => l.checked_add(value)?,
            };
            last = Some(next);
            Some(next)
        })
    }
}

/// Appends ascending `list` to `out`: the first index, then each gap to the
/// previous one, as LEB128 (7 bits a byte, high bit = more bytes follow).
fn encode_candidates(list: &[u32], out: &mut Vec<u8>) {
    let mut last = None;
    for &i in list {
        let mut v = match last {
            None => i,
            Some(l) => i - l,
        };
        last = Some(i);
        loop {
            let low = (v & 0x7f) as u8;
            v >>= 7;
            if v == 0 {
                out.push(low);
                break;
            }
            out.push(low | 0x80);
        }
    }
}

/// What a plan can say about a convex region of a face toward its source
/// ([`SourcePlan::region_shadow`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RegionShadow {
    /// No light from the source reaches any point of the region: the face
    /// is unlit, or one convex occluder hides the whole source from the
    /// whole region.
    Dark,
    /// No occluder meets the convex hull of the region and the source, so
    /// every point of the region sees the source as if nothing else were
    /// there: E is the unshadowed kernel throughout.
    Unoccluded,
    /// Some occluder may cast a shadow (or penumbra) boundary across the
    /// region, or the plan cannot tell (unplanned face, region off the face).
    Partial,
}

/// The culling plan of one source over every face of an [`Occluders`] set.
#[derive(Debug)]
pub struct SourcePlan<'a> {
    occluders: &'a Occluders,
    source: SourceGeometry,
    /// The source's defining points (see `source_points`).
    source_points: Vec<DVec3>,
    /// `scale_of(source_points, occluders.scale)`: a face's tolerance is
    /// `COINCIDENCE_REL × scale_of(face vertices, source_scale)`, the same
    /// number as the tolerance of the face and source points together (a
    /// maximum), recomputed per query instead of stored per face.
    source_scale: f64,
    /// Unit planned normal per face, shared by every plan built together
    /// (None: no usable normal).
    normals: Arc<[Option<DVec3>]>,
    /// Bounds where I(θ) > 0 (point sources).
    lit_cone: Option<LitCone>,
    /// The blocks of [`BLOCK_FACES`] faces, each planned on its first query.
    blocks: Vec<OnceLock<Block>>,
    counters: QueryCounters,
}

impl<'a> SourcePlan<'a> {
    /// Plans `source` for every face of `occluders`. `face_normals[i]` is
    /// the unit normal of the side of face `i` to be lit (the render turns it
    /// toward the camera); faces without an entry use their own (Newell)
    /// normal. `lit_cone`, for point sources, bounds where I(θ) > 0.
    pub fn new(
        occluders: &'a Occluders,
        source: SourceGeometry,
        face_normals: &[DVec3],
        lit_cone: Option<LitCone>,
    ) -> Self {
        let normals = planned_normals(occluders, face_normals);
        Self::assemble(occluders, source, normals, lit_cone)
    }

    /// Plans every `(source, lit_cone)` of `sources` (see [`SourcePlan::new`]),
    /// sharing the planned normals. Plans come back in the order of
    /// `sources`; each equals what [`SourcePlan::new`] builds for it.
    pub fn new_many(
        occluders: &'a Occluders,
        sources: Vec<(SourceGeometry, Option<LitCone>)>,
        face_normals: &[DVec3],
    ) -> Vec<Self> {
        let normals = planned_normals(occluders, face_normals);
        sources
            .into_iter()
            .map(|(source, cone)| Self::assemble(occluders, source, Arc::clone(&normals), cone))
            .collect()
    }

    fn assemble(
        occluders: &'a Occluders,
        source: SourceGeometry,
        normals: Arc<[Option<DVec3>]>,
        lit_cone: Option<LitCone>,
    ) -> Self {
        let source_points = source_points(&source);
        let source_scale = scale_of(source_points.iter().copied(), occluders.scale());
        let blocks = (0..occluders.face_count().div_ceil(BLOCK_FACES))
            .map(|_| OnceLock::new())
            .collect();
        Self {
            occluders,
            source,
            source_points,
            source_scale,
            normals,
            lit_cone,
            blocks,
            counters: QueryCounters::default(),
        }
    }

    /// Block `b`, planned now if no query has planned it yet.
    fn block(&self, b: usize) -> Option<&Block> {
        let cell = self.blocks.get(b)?;
        Some(cell.get_or_init(|| {
            let occ = self.occluders;
            let ctx = SourceContext::new(occ, &self.source, self.lit_cone);
            let faces = b * BLOCK_FACES..((b + 1) * BLOCK_FACES).min(occ.face_count());
            build_block(occ, &ctx, &self.normals, faces)
        }))
    }

    /// The source this plan is for.
    pub fn source(&self) -> &SourceGeometry {
        &self.source
    }

    /// Face `face`'s plan, None for a face out of range, an unplanned face
    /// or one without a usable normal.
    fn face(&self, face: u32) -> Option<FaceView<'_>> {
        let i = face as usize;
        let block = self.block(i / BLOCK_FACES)?;
        let k = i % BLOCK_FACES;
        let decision = *block.decisions.get(k)?;
        if decision == Decision::Unplanned {
            return None;
        }
        let normal = (*self.normals.get(i)?)?;
        let verts = self.occluders.faces.get(i)?;
        let tol = COINCIDENCE_REL * scale_of(verts.iter().copied(), self.source_scale);
        let range = *block.offsets.get(k)?..*block.offsets.get(k + 1)?;
        let count = match decision {
            Decision::Lit { count, .. } => count as usize,
            _ => 0,
        };
        let candidates = Candidates {
            bytes: block.bytes.get(range)?,
            count,
        };
        let reach = match decision {
            Decision::Lit { reach, .. } if reach != WHOLE_SOURCE => {
                Some(block.reaches.get(reach as usize)?)
            }
            _ => None,
        };
        Some(FaceView {
            normal,
            tol,
            decision,
            candidates,
            reach,
        })
    }

    /// True when the plan found that no part of the source can light `face`
    /// (on its planned side).
    pub fn face_unlit(&self, face: u32) -> bool {
        self.face(face)
            .is_some_and(|f| f.decision == Decision::Unlit)
    }

    /// The candidate occluders (convex primitives) of `face`, if it is lit.
    pub fn candidate_count(&self, face: u32) -> Option<usize> {
        self.face(face)
            .filter(|f| matches!(f.decision, Decision::Lit { .. }))
            .map(|f| f.candidates.len())
    }

    /// Whether shadows of this source can fall on the convex polygon
    /// `region` (metres), a part of face `face`, for receivers with the
    /// face's planned normal.
    ///
    /// The face's candidates are narrowed to those that may meet the convex
    /// hull of the region and the source (every ray from a region point to a
    /// source point lies in it): none means [`RegionShadow::Unoccluded`];
    /// one that hides every source point from every region vertex (see
    /// `hides_all`) means [`RegionShadow::Dark`]. The tests are
    /// conservative, so an answer other than `Partial` is certain; a region
    /// not on the face within the plan's tolerance is `Partial`.
    pub fn region_shadow(&self, face: u32, region: &[DVec3]) -> RegionShadow {
        let Some(plan) = self.face(face) else {
            return RegionShadow::Partial;
        };
        let tol = plan.tol;
        let occ = self.occluders;
        if region.len() < 3 || !region.iter().all(|&p| occ.face_contains(face, p, tol)) {
            return RegionShadow::Partial;
        }
        let candidates = match plan.decision {
            Decision::Unplanned => return RegionShadow::Partial,
            Decision::Unlit | Decision::Umbra => return RegionShadow::Dark,
            Decision::Lit { .. } => plan.candidates,
        };
        if candidates.is_empty() {
            return RegionShadow::Unoccluded;
        }
        let (far, finite): (Vec<DVec3>, bool) = match plan.reach {
            None => (self.source_points.clone(), true),
            Some(Reach::Points(p)) => (p.clone(), true),
            Some(Reach::Translate(d)) => (region.iter().map(|&x| x + *d).collect(), false),
        };
        let mut hull = region.to_vec();
        hull.extend_from_slice(&far);
        if candidates.len() > LIST_SCAN_MAX {
            // A long list (a big face under clutter) is not tested member by
            // member for every small region of the face: the BVH finds the
            // few primitives near this region's hull with the plan's own
            // tests (`may_shadow`). Every primitive of the face's list that
            // may cast a shadow into the region is among them, so none means
            // unoccluded; one that hides the whole source from the whole
            // region darkens it whether or not it is on the list (the list
            // holds every primitive that can hide anything from the face, so
            // such a one is on it). A near primitive that is not on the list
            // can only turn an unoccluded answer into a partial one, which
            // is still certain. Walking the face's list (thousands of
            // delta-coded entries) to rule that out cost more than it saved:
            // 8.9 s → 7.4 s of Gouraud subdivision on the medium office at
            // 320 × 240, one thread, same image.
            let Some(meets) = self.hull_candidates(face, &plan, &hull) else {
                return RegionShadow::Partial;
            };
            if meets.is_empty() {
                return RegionShadow::Unoccluded;
            }
            let hides = |&i: &u32| hides_all(&occ.prims.get(i), region, &far, tol);
            return if finite && meets.iter().any(hides) {
                RegionShadow::Dark
            } else {
                RegionShadow::Partial
            };
        }
        // Cheap plane-side test first (see `straddles`), then the hull.
        let touch = occ.tolerance(&[]);
        let mut crossing = candidates
            .iter()
            .map(|i| occ.prims.get(i))
            .filter(|prim| straddles(prim, &hull, touch))
            .peekable();
        if crossing.peek().is_none() {
            return RegionShadow::Unoccluded;
        }
        let b = Bounds3::from_points(hull.iter().copied());
        let bounds = Bounds3 {
            min: b.min - DVec3::splat(tol),
            max: b.max + DVec3::splat(tol),
        };
        let mut boxed = crossing
            .filter(|prim| bounds.overlaps(&Bounds3::from_points(prim.vertices.iter().copied())))
            .peekable();
        if boxed.peek().is_none() {
            return RegionShadow::Unoccluded;
        }
        let volume = ConvexVolume::from_points(&hull, tol);
        let mut meets = boxed
            .filter(|prim| volume.may_overlap_polygon(prim.vertices, prim.normal, &hull))
            .peekable();
        if meets.peek().is_none() {
            return RegionShadow::Unoccluded;
        }
        // `hides_all` is for sources of finite extent (not directional).
        if finite && meets.any(|prim| hides_all(&prim, region, &far, tol)) {
            RegionShadow::Dark
        } else {
            RegionShadow::Partial
        }
    }

    /// The part of the source seen from `p` on face `face` with unit normal
    /// `n` (the face's planned normal; any other normal, e.g. the other side
    /// or a tilted probe, is answered by the unplanned path). Same answer as
    /// [`Occluders::visible_part`] with `ignore = Some(face)`, except that
    /// a face outside a point source's lit cone is reported dark (no light
    /// arrives there, whatever the geometry).
    pub fn visible_part(&self, face: u32, p: DVec3, n: DVec3) -> VisiblePart {
        self.visible_part_in(face, p, n, None)
    }

    /// The candidate occluders shared by receivers at `points` (metres, on
    /// face `face`, more than one): the primitives that may shadow the convex
    /// hull of the points' bounding box and the face's (front part of the)
    /// source, found with one BVH query instead of one per receiver. Each
    /// receiver's own light triangle or pyramid lies in that hull, so the
    /// list holds every primitive its per-receiver query would find (and a
    /// few more, which hide nothing from it: the same answer, as for a
    /// face's own list). None when receivers of this face do not ask the BVH
    /// (short face lists, unlit or umbra faces, point and directional
    /// sources, whose segment queries stop at the first hit), for faces
    /// whose plane cuts the source or passes within two of the face's
    /// tolerances of it (`REGION_FRONT_TOLERANCES`), and when the region's
    /// list would be longer than 128 entries (`REGION_LIST_MAX`).
    pub fn region_candidates(&self, face: u32, points: &[DVec3]) -> Option<Vec<u32>> {
        if points.len() < 2
            || !matches!(
                self.source,
                SourceGeometry::Linear { .. } | SourceGeometry::Area(_)
            )
        {
            return None;
        }
        let plan = self.face(face)?;
        match plan.decision {
            Decision::Lit { count, .. } if count as usize > LIST_SCAN_MAX => {}
            _ => return None,
        }
        if !self.sees_whole_source(face, &plan) {
            return None;
        }
        let far: &[DVec3] = &self.source_points;
        let b = Bounds3::from_points(points.iter().copied());
        if !(b.min.is_finite() && b.max.is_finite()) {
            return None;
        }
        let mut hull: Vec<DVec3> = Vec::with_capacity(8 + far.len());
        for k in 0..8 {
            let pick = |bit: usize, lo: f64, hi: f64| if k & bit == 0 { lo } else { hi };
            let corner = DVec3::new(
                pick(1, b.min.x, b.max.x),
                pick(2, b.min.y, b.max.y),
                pick(4, b.min.z, b.max.z),
            );
            if !hull.contains(&corner) {
                hull.push(corner);
            }
        }
        hull.extend_from_slice(far);
        let out = self.hull_candidates(face, &plan, &hull)?;
        (out.len() <= REGION_LIST_MAX).then_some(out)
    }

    /// The primitives (ascending) that may shadow receivers of face `face`
    /// (planned as `plan`) inside the convex hull `hull` of receiver points
    /// and the source's points their rays reach: one BVH query with the
    /// plan's own tests ([`may_shadow`]). None for a face without vertices
    /// (never planned).
    fn hull_candidates(&self, face: u32, plan: &FaceView<'_>, hull: &[DVec3]) -> Option<Vec<u32>> {
        let occ = self.occluders;
        let f0 = *occ.faces.get(face as usize)?.first()?;
        let mut out = Vec::new();
        let ctx = SourceContext::new(occ, &self.source, self.lit_cone);
        occ.candidates_into(hull, Some(face), plan.tol, &mut out, |prim| {
            may_shadow(prim, &ctx, plan.normal, f0, plan.tol, hull)
        });
        Some(out)
    }

    /// [`SourcePlan::visible_part`] at each of `points` (on face `face`,
    /// unit normal `n`), in order and bit for bit, with the points sharing
    /// one candidate list ([`SourcePlan::region_candidates`]) where that
    /// saves work.
    ///
    /// First, one [`SourcePlan::region_shadow`] test over the convex hull of
    /// the points (at least `REGION_SHADOW_MIN_POINTS`, all on a lit face
    /// that sees the whole source) may settle all of them: no occluder meets
    /// the hull of the region and the source (each point sees the source
    /// unoccluded, the same parts its own query finds) or one occluder hides
    /// the source from the whole region (each point's query would find it
    /// dark). Counted as "unoccluded region" and "umbra region".
    pub fn visible_parts(&self, face: u32, n: DVec3, points: &[DVec3]) -> Vec<VisiblePart> {
        if let Some(shared) = self.shared_shadow(face, n, points) {
            let c = &self.counters;
            return points
                .iter()
                .map(|&p| {
                    QueryCounters::bump(&c.queries);
                    if shared == RegionShadow::Dark {
                        QueryCounters::bump(&c.umbra_region);
                        dark(&self.source)
                    } else {
                        QueryCounters::bump(&c.unoccluded_region);
                        unoccluded(p, n, &self.source)
                    }
                })
                .collect();
        }
        let region = self.region_candidates(face, points);
        points
            .iter()
            .map(|&p| self.visible_part_in(face, p, n, region.as_deref()))
            .collect()
    }

    /// [`RegionShadow::Dark`] or [`RegionShadow::Unoccluded`] when one
    /// region test settles every receiver at `points` (on face `face`, unit
    /// normal `n`) as its own query would; None when it does not or cannot:
    /// too few points, another normal than the planned one, a point off the
    /// face, a face that is not lit with candidates (its queries are cheap
    /// already) or does not see the whole source (`sees_whole_source`).
    fn shared_shadow(&self, face: u32, n: DVec3, points: &[DVec3]) -> Option<RegionShadow> {
        if points.len() < REGION_SHADOW_MIN_POINTS {
            return None;
        }
        let plan = self.face(face)?;
        if !matches!(plan.decision, Decision::Lit { .. })
            || plan.candidates.is_empty()
            || (plan.normal - n).length() > NORMAL_MATCH
            || !self.sees_whole_source(face, &plan)
            || !points
                .iter()
                .all(|&p| self.occluders.face_contains(face, p, plan.tol))
        {
            return None;
        }
        // Every point lies in the hull of its vertices, and so every ray
        // from a point to the source lies in the hull that `region_shadow`
        // tests.
        let hull = scanlux_geom::convex_hull_in_plane(points, plan.normal);
        match self.region_shadow(face, &hull) {
            RegionShadow::Partial => None,
            settled => Some(settled),
        }
    }

    /// Whether every receiver on `face` (planned as `plan`) has the whole
    /// source strictly in front of its own plane: the face's plan keeps the
    /// whole source and every source point lies more than
    /// `REGION_FRONT_TOLERANCES` face tolerances in front of the face. Then
    /// each receiver's front part is the source itself and its light
    /// triangle or pyramid reaches the source's own points, so what holds
    /// for the hull of receivers and source holds for each receiver. Where
    /// the face's plane cuts the source, a receiver's front part ends at its
    /// own cut, and a primitive just beyond the face's cut (which the region
    /// test leaves out) can hide a sliver of an ulp from it.
    fn sees_whole_source(&self, face: u32, plan: &FaceView<'_>) -> bool {
        if plan.reach.is_some() {
            return false;
        }
        let Some(&f0) = self
            .occluders
            .faces
            .get(face as usize)
            .and_then(|f| f.first())
        else {
            return false;
        };
        let margin = REGION_FRONT_TOLERANCES * plan.tol;
        self.source_points
            .iter()
            .all(|&x| plan.normal.dot(x - f0) > margin)
    }

    /// [`SourcePlan::visible_part`], scanning `region` (from
    /// [`SourcePlan::region_candidates`] for points including `p`) instead
    /// of asking the BVH when the face's own list is too long to scan.
    pub fn visible_part_in(
        &self,
        face: u32,
        p: DVec3,
        n: DVec3,
        region: Option<&[u32]>,
    ) -> VisiblePart {
        QueryCounters::bump(&self.counters.queries);
        let occ = self.occluders;
        let fallback = || {
            QueryCounters::bump(&self.counters.fallback);
            occ.visible_part(p, n, &self.source, Some(face))
        };
        let Some(plan) = self.face(face) else {
            return fallback();
        };
        if (plan.normal - n).length() > NORMAL_MATCH || !occ.face_contains(face, p, plan.tol) {
            return fallback();
        }
        match plan.decision {
            Decision::Unplanned => fallback(),
            Decision::Unlit => {
                QueryCounters::bump(&self.counters.unlit);
                dark(&self.source)
            }
            Decision::Umbra => {
                QueryCounters::bump(&self.counters.umbra_face);
                dark(&self.source)
            }
            Decision::Lit { .. } => {
                let candidates = plan.candidates;
                if candidates.is_empty() {
                    QueryCounters::bump(&self.counters.unoccluded);
                    return unoccluded(p, n, &self.source);
                }
                // Short lists are decoded onto the stack and scanned.
                let mut buf = [0u32; LIST_SCAN_MAX];
                let list = if candidates.len() <= LIST_SCAN_MAX {
                    let mut k = 0;
                    for (slot, i) in buf.iter_mut().zip(candidates.iter()) {
                        *slot = i;
                        k += 1;
                    }
                    Some(&buf[..k])
                } else {
                    region
                };
                let (part, umbra) = occ.visible_part_from(p, n, &self.source, Some(face), list);
                if umbra {
                    QueryCounters::bump(&self.counters.umbra);
                } else {
                    QueryCounters::bump(&self.counters.exact);
                }
                part
            }
        }
    }

    /// The counts so far (face decisions and queries).
    pub fn stats(&self) -> PlanStats {
        let c = &self.counters;
        PlanStats {
            queries: QueryCounters::read(&c.queries),
            queries_unlit: QueryCounters::read(&c.unlit),
            queries_unoccluded: QueryCounters::read(&c.unoccluded),
            queries_umbra: QueryCounters::read(&c.umbra),
            queries_exact: QueryCounters::read(&c.exact),
            queries_fallback: QueryCounters::read(&c.fallback),
            queries_umbra_face: QueryCounters::read(&c.umbra_face),
            queries_unoccluded_region: QueryCounters::read(&c.unoccluded_region),
            queries_umbra_region: QueryCounters::read(&c.umbra_region),
            // Only the blocks queried so far are planned; their counts are
            // fixed once built, and which blocks a frame queries does not
            // depend on the thread count.
            ..self
                .blocks
                .iter()
                .filter_map(OnceLock::get)
                .fold(PlanStats::default(), |acc, b| acc.merged(b.stats))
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
        SourceGeometry::Area(v) => {
            VisiblePart::Pieces(area::front_part(p, n, v).into_iter().collect())
        }
    }
}

/// What every face's plan of one source shares, computed once per source.
struct SourceContext<'s> {
    source: &'s SourceGeometry,
    lit_cone: Option<LitCone>,
    /// The source's defining points (see `source_points`).
    points: Vec<DVec3>,
    /// `scale_of(points, occluders.scale)` (see `SourcePlan::source_scale`).
    scale: f64,
    /// An area source's unit normal and a point of its plane.
    area_plane: Option<(DVec3, DVec3)>,
    /// A directional source's unit direction.
    direction: Option<DVec3>,
    /// The smallest tolerance any query uses (`straddles`).
    touch: f64,
}

impl<'s> SourceContext<'s> {
    fn new(occ: &Occluders, source: &'s SourceGeometry, lit_cone: Option<LitCone>) -> Self {
        let points = source_points(source);
        let scale = scale_of(points.iter().copied(), occ.scale());
        let area_plane = match source {
            SourceGeometry::Area(v) => polygon::unit_normal(v).map(|ns| (ns, v[0])),
            _ => None,
        };
        let direction = match source {
            SourceGeometry::Directional(d) => d.try_normalize(),
            _ => None,
        };
        Self {
            source,
            lit_cone,
            points,
            scale,
            area_plane,
            direction,
            touch: occ.tolerance(&[]),
        }
    }
}

/// The unit planned normal of every face, shared by the plans of a frame:
/// `face_normals[i]` when given, else the face's own (Newell) normal.
fn planned_normals(occ: &Occluders, face_normals: &[DVec3]) -> Arc<[Option<DVec3>]> {
    (0..occ.face_count())
        .map(|i| {
            face_normals
                .get(i)
                .copied()
                .or_else(|| polygon::unit_normal(&occ.faces[i]))
                .and_then(|n| n.try_normalize())
        })
        .collect()
}

/// Plans the faces `faces` (one block) of one source.
fn build_block(
    occ: &Occluders,
    ctx: &SourceContext<'_>,
    normals: &[Option<DVec3>],
    faces: std::ops::Range<usize>,
) -> Block {
    let mut block = Block {
        decisions: Vec::with_capacity(faces.len()),
        offsets: Vec::with_capacity(faces.len() + 1),
        bytes: Vec::new(),
        reaches: Vec::new(),
        stats: PlanStats::default(),
    };
    block.offsets.push(0);
    let mut scratch = Vec::new();
    for i in faces {
        let normal = normals.get(i).copied().flatten();
        let decision = plan_face(occ, ctx, i as u32, normal, &mut block, &mut scratch);
        block.decisions.push(decision);
        block.offsets.push(block.bytes.len());
    }
    block.bytes.shrink_to_fit();
    block
}

/// Plans one face: returns its decision; a lit face's candidates are
/// appended to `block.bytes` (nothing is appended otherwise) and a
/// reach other than the whole source to `block.reaches`.
fn plan_face(
    occ: &Occluders,
    ctx: &SourceContext<'_>,
    face: u32,
    normal: Option<DVec3>,
    block: &mut Block,
    scratch: &mut Vec<u32>,
) -> Decision {
    let stats = &mut block.stats;
    stats.faces += 1;
    let verts = &occ.faces[face as usize];
    let Some(normal) = normal else {
        return Decision::Unplanned;
    };
    if occ.face_prims[face as usize].is_empty() {
        return Decision::Unplanned;
    }
    let f0 = verts[0];
    let tol = COINCIDENCE_REL * scale_of(verts.iter().copied(), ctx.scale);
    let face_dist = |x: DVec3| normal.dot(x - f0);
    let mut reach_translate = None;
    let hull_source: Vec<DVec3> = match ctx.source {
        SourceGeometry::Point(s) => {
            // Strict, like the kernel: a source a hair in front still lights.
            if face_dist(*s) <= 0.0 {
                stats.faces_source_behind += 1;
                return Decision::Unlit;
            }
            if let Some(cone) = ctx.lit_cone {
                if outside_cone(verts, *s, cone) {
                    stats.faces_outside_cone += 1;
                    return Decision::Unlit;
                }
            }
            vec![*s]
        }
        SourceGeometry::Linear { a, b } => {
            let (da, db) = (face_dist(*a), face_dist(*b));
            if da <= 0.0 && db <= 0.0 {
                stats.faces_source_behind += 1;
                return Decision::Unlit;
            }
            if (da > 0.0) != (db > 0.0) {
                stats.faces_source_split += 1;
            }
            // The front part, widened to the tolerance so the hull holds it
            // for every point of a face that is planar only within tol.
            match linear::front_interval(f0 - normal * tol, normal, *a, *b) {
                Some((t0, t1)) => vec![*a + (*b - *a) * t0, *a + (*b - *a) * t1],
                None => vec![*a, *b],
            }
        }
        SourceGeometry::Area(v) => {
            let Some((ns, _)) = ctx.area_plane else {
                return Decision::Unplanned;
            };
            if verts.iter().all(|&x| ns.dot(x - v[0]) <= 0.0) {
                stats.faces_behind_source += 1;
                return Decision::Unlit;
            }
            if v.iter().all(|&x| face_dist(x) <= 0.0) {
                stats.faces_source_behind += 1;
                return Decision::Unlit;
            }
            let front = polygon::clip_to_front(v, f0 - normal * tol, normal);
            if front.len() < v.len() || front != *v {
                stats.faces_source_split += 1;
            }
            if front.len() >= 3 { front } else { v.clone() }
        }
        SourceGeometry::Directional(_) => {
            let Some(dir) = ctx.direction else {
                return Decision::Unplanned;
            };
            if normal.dot(dir) <= 0.0 {
                stats.faces_source_behind += 1;
                return Decision::Unlit;
            }
            match occ.far_point(f0, dir) {
                Some(far) => {
                    reach_translate = Some(far - f0);
                    verts.iter().map(|&x| x + (far - f0)).collect()
                }
                None => Vec::new(),
            }
        }
    };
    let mut hull = verts.clone();
    hull.extend_from_slice(&hull_source);
    scratch.clear();
    occ.candidates_into(&hull, Some(face), tol, scratch, |prim| {
        may_shadow(prim, ctx, normal, f0, tol, &hull)
    });
    let found = scratch.as_slice();
    stats.candidate_occluders += found.len() as u64;
    if found.is_empty() {
        stats.faces_without_occluders += 1;
    }
    if !matches!(ctx.source, SourceGeometry::Directional(_))
        && found
            .iter()
            .any(|&i| hides_all(&occ.prims.get(i), verts, &hull_source, tol))
    {
        stats.faces_in_umbra += 1;
        return Decision::Umbra;
    }
    let reach = match reach_translate {
        Some(d) => Some(Reach::Translate(d)),
        None if same_points(&hull_source, &ctx.points) => None,
        None => Some(Reach::Points(hull_source)),
    };
    // A count beyond u32 cannot happen (primitive indices are u32 and
    // distinct), nor a block with u32::MAX reaches (it has BLOCK_FACES
    // faces); such a face would take the unplanned path, which gives the
    // same answers.
    let Ok(count) = u32::try_from(found.len()) else {
        return Decision::Unplanned;
    };
    let reach = match reach {
        None => WHOLE_SOURCE,
        Some(r) => match u32::try_from(block.reaches.len()) {
            Ok(k) if k != WHOLE_SOURCE => {
                block.reaches.push(r);
                k
            }
            _ => return Decision::Unplanned,
        },
    };
    encode_candidates(found, &mut block.bytes);
    Decision::Lit { reach, count }
}

/// Whether a primitive the BVH found near `hull` (receivers on the face
/// through `f0` with unit normal `normal`, and the rays from them to the
/// source) may shadow any of those receivers: it must reach in front of
/// the face's plane (beyond `tol`), in front of an area source's plane, and
/// its own plane must cut the hull (see [`straddles`]).
fn may_shadow(
    prim: &crate::primitive::Primitive<'_>,
    ctx: &SourceContext<'_>,
    normal: DVec3,
    f0: DVec3,
    tol: f64,
    hull: &[DVec3],
) -> bool {
    // On or behind the face's plane: cannot meet the open hull.
    let in_front = prim.vertices.iter().any(|&x| normal.dot(x - f0) > tol);
    // On or behind an area source's plane: beyond every ray.
    let before_source = ctx
        .area_plane
        .is_none_or(|(ns, s0)| prim.vertices.iter().any(|&x| ns.dot(x - s0) > tol));
    // Its plane with the whole hull on one side: no ray crosses it.
    in_front && before_source && straddles(prim, hull, ctx.touch)
}

/// Bit-identical point lists (so a stored reach may be replaced by the
/// source's own points without changing any later arithmetic).
fn same_points(a: &[DVec3], b: &[DVec3]) -> bool {
    let bits = |v: &DVec3| v.to_array().map(f64::to_bits);
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| bits(x) == bits(y))
}

/// Whether the primitive's plane has points of `hull` strictly on both
/// sides (beyond `touch`, the smallest tolerance any query uses). If not,
/// no segment between two hull points can be blocked by it:
/// `segment::blocks` needs the ends strictly on opposite sides, and the
/// linear and area paths meet it only in a point or an edge of the hull
/// (zero measure, no light removed). This drops the faces that share an
/// edge with the receiver's face, and coplanar neighbours.
fn straddles(prim: &crate::primitive::Primitive<'_>, hull: &[DVec3], touch: f64) -> bool {
    let front = hull.iter().any(|&x| prim.distance(x) > touch);
    let back = hull.iter().any(|&x| prim.distance(x) < -touch);
    front && back
}

/// The points that define a source's extent (none for a directional one).
fn source_points(source: &SourceGeometry) -> Vec<DVec3> {
    match source {
        SourceGeometry::Point(s) => vec![*s],
        SourceGeometry::Linear { a, b } => vec![*a, *b],
        SourceGeometry::Area(v) => v.clone(),
        SourceGeometry::Directional(_) => Vec::new(),
    }
}

/// Does the convex primitive hide every point of `source` (vertices of a
/// point, segment or convex polygon) from every point of the face?
///
/// Every segment from the face's convex hull to the source's lies in the
/// convex hull of both vertex sets. When the two sets are strictly on
/// opposite sides of the primitive's plane, that hull meets the plane in the
/// convex hull of the crossings of the vertex-to-vertex segments; so if all
/// of those crossings are strictly inside the convex primitive, so is every
/// crossing, and the face is in the primitive's umbra.
fn hides_all(
    prim: &crate::primitive::Primitive<'_>,
    face: &[DVec3],
    source: &[DVec3],
    tol: f64,
) -> bool {
    // Distances are recomputed where needed rather than collected: this runs
    // for every candidate of every (face, source) pair of a plan, and most
    // candidates fail the first test.
    let side = |pts: &[DVec3], above: bool| {
        pts.iter().all(|&v| {
            let d = prim.distance(v);
            if above { d > tol } else { d < -tol }
        })
    };
    let Some(&f0) = face.first() else {
        return false;
    };
    let face_above = prim.distance(f0) > tol;
    let opposite = side(face, face_above) && side(source, !face_above);
    if !opposite || source.is_empty() {
        return false;
    }
    face.iter().all(|&f| {
        let d_f = prim.distance(f);
        source.iter().all(|&s| {
            let d_s = prim.distance(s);
            let x = f + (s - f) * (d_f / (d_f - d_s));
            crate::segment::contains(prim, x, -tol)
        })
    })
}

/// True when no point of the face (convex hull of `verts`) lies inside the
/// lit cone of a point source at `s`, so I(θ) = 0 toward all of it.
///
/// For cones of 90° or more the dark region {θ ≥ θc} is itself a convex
/// cone, so the face is dark exactly when its vertices are. Narrower cones
/// have a non-convex dark region: the face is dark when it lies behind the
/// source's plane, or when its bounding sphere misses the cone.
fn outside_cone(verts: &[DVec3], s: DVec3, cone: LitCone) -> bool {
    let angle_to = |v: DVec3| scanlux_geom::angle_between(cone.axis, v - s);
    if cone.half_angle >= std::f64::consts::FRAC_PI_2 {
        return verts.iter().all(|&v| angle_to(v) >= cone.half_angle);
    }
    if verts.iter().all(|&v| cone.axis.dot(v - s) <= 0.0) {
        return true;
    }
    let c = polygon::centroid(verts);
    let r = verts.iter().map(|&v| (v - c).length()).fold(0.0, f64::max);
    let d = c - s;
    let dist = d.length();
    if dist <= r {
        return false; // the source is inside the sphere
    }
    angle_to(c) - (r / dist).asin() >= cone.half_angle
}
