//! Per-source plans: which faces a source can light, and which occluders
//! can shadow each of them.
//!
//! Built per source (design §4 step 2) one face at a time, each on its
//! first query (so a frame plans only the faces it shows), and used for
//! every receiver point on a face:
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
//!
//! Here: the plan's storage and the per-receiver queries. `build` makes a
//! face's decision and candidate list; `region` answers for regions and
//! tiles of receivers of one face.

use std::sync::{Arc, OnceLock};

use scanlux_geom::{DVec3, polygon};
use scanlux_photometry::Light;

use crate::occluders::Occluders;
use crate::source::{LitCone, Seen, SourceGeometry, VisiblePart};
use crate::stats::{PlanStats, QueryCounters};
use crate::tolerance::{COINCIDENCE_REL, scale_of};

mod build;
mod region;

use build::{SourceContext, plan_face, planned_normals, source_points};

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

/// Faces per block: the unit in which a plan's storage is allocated.
///
/// Each face is planned on its own first query, from the face alone, so a
/// plan's contents do not depend on how many threads built it or in which
/// order, and a frame plans only the faces it asks about (exact mode: the
/// faces it shows; in the large office 4.3k of 96.8k). Planning by blocks
/// of 64 faces planned 5.4 times as many (a shown face brought its mesh
/// neighbours, mostly hidden) and cost a fifth more CPU on the medium
/// office. A block's slots are allocated on the first query of one of its
/// faces: 16 keeps the empty slots of a sparse frame few while the outer
/// table costs a byte per face.
const BLOCK_FACES: usize = 16;

/// Why a face is unlit (counted in [`PlanStats`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Dark {
    /// Outside a point source's lit cone.
    OutsideCone,
    /// The whole source behind (or in) the face's plane.
    SourceBehind,
    /// The face wholly behind an area source's plane.
    BehindSource,
}

/// What the plan decided for one face (8 bytes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Decision {
    /// Degenerate face (no usable normal, no primitive) or degenerate
    /// source: every query takes the unplanned path.
    Unplanned,
    /// No part of the source can light the face.
    Unlit(Dark),
    /// One convex occluder hides the whole source from the whole face;
    /// `found` candidates were looked at, `split`: the face's plane splits
    /// the source.
    Umbra { found: u32, split: bool },
    /// Lit; its `count` candidates (possibly none) may shadow it, or, when
    /// `count` is more than `LIST_SCAN_MAX`, it is crowded: the plan stopped
    /// looking there and keeps no list, since no query scans one that long.
    /// `split`: the face's plane splits the source (only its front part is
    /// kept).
    Lit { count: u32, split: bool },
}

/// One face's plan for one source.
#[derive(Debug)]
struct FacePlan {
    decision: Decision,
    /// A lit face's candidates (ascending primitive indices), delta-encoded
    /// (see `encode_candidates`): about a byte per candidate instead of
    /// four, since the BVH stores nearby primitives at nearby indices.
    bytes: Box<[u8]>,
    /// A lit face's reach when it is not the whole source (split sources,
    /// directional translations).
    reach: Option<Box<Reach>>,
}

impl FacePlan {
    fn decided(decision: Decision) -> Self {
        Self {
            decision,
            bytes: Box::default(),
            reach: None,
        }
    }

    /// This face's share of the plan counts of [`PlanStats`].
    fn counts(&self) -> PlanStats {
        let mut s = PlanStats {
            faces: 1,
            ..PlanStats::default()
        };
        match self.decision {
            Decision::Unplanned => {}
            Decision::Unlit(Dark::OutsideCone) => s.faces_outside_cone = 1,
            Decision::Unlit(Dark::SourceBehind) => s.faces_source_behind = 1,
            Decision::Unlit(Dark::BehindSource) => s.faces_behind_source = 1,
            Decision::Umbra { found, split } => {
                s.faces_in_umbra = 1;
                s.candidate_occluders = u64::from(found);
                s.faces_source_split = u64::from(split);
            }
            Decision::Lit { count, split } => {
                s.candidate_occluders = u64::from(count);
                s.faces_without_occluders = u64::from(count == 0);
                s.faces_source_split = u64::from(split);
            }
        }
        s
    }
}

/// The slots of [`BLOCK_FACES`] consecutive faces, each planned on its
/// first query.
type Block = Box<[OnceLock<FacePlan>]>;

/// The far end of the rays from a face to its source, as the plan's hull
/// used it: the (front part of the) source's points, or for a directional
/// light the translation that carries a receiver to beyond the scene.
#[derive(Clone, Debug)]
enum Reach {
    Points(Vec<DVec3>),
    Translate(DVec3),
}

/// One face's plan as a query sees it.
#[derive(Clone, Copy)]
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

/// A region test's answer ([`SourcePlan::region_test`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RegionTest {
    /// What holds over the whole region.
    pub shadow: RegionShadow,
    /// For a `Partial` answer that got as far as narrowing: the primitives
    /// (ascending indices) that may meet the convex hull of the region and
    /// the source, a list that holds every primitive that may shadow any
    /// point of the region (pass it as `within` when testing a smaller
    /// region inside this one). None for any other answer.
    pub near: Option<Vec<u32>>,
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
    /// An area source's unit normal when `area::front_part` can return the
    /// source whole (at least three vertices, positive area), for
    /// `receiver_sees_whole_source`.
    area_normal: Option<DVec3>,
    /// The blocks of [`BLOCK_FACES`] faces, each allocated on the first
    /// query of one of its faces.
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
        let area_normal = match &source {
            SourceGeometry::Area(v) if v.len() >= 3 && polygon::area(v) > 0.0 => {
                polygon::unit_normal(v)
            }
            _ => None,
        };
        Self {
            occluders,
            source,
            source_points,
            source_scale,
            normals,
            lit_cone,
            area_normal,
            blocks,
            counters: QueryCounters::default(),
        }
    }

    /// Face `i`'s plan, planned now if no query has planned it yet.
    fn face_plan(&self, i: usize) -> Option<&FacePlan> {
        let occ = self.occluders;
        let b = i / BLOCK_FACES;
        let block = self.blocks.get(b)?.get_or_init(|| {
            let n = BLOCK_FACES.min(occ.face_count() - b * BLOCK_FACES);
            (0..n).map(|_| OnceLock::new()).collect()
        });
        let slot = block.get(i % BLOCK_FACES)?;
        Some(slot.get_or_init(|| {
            let ctx = SourceContext::new(occ, &self.source, self.lit_cone);
            let normal = self.normals.get(i).copied().flatten();
            plan_face(occ, &ctx, i as u32, normal)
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
        let plan = self.face_plan(i)?;
        let decision = plan.decision;
        if decision == Decision::Unplanned {
            return None;
        }
        let normal = (*self.normals.get(i)?)?;
        let verts = self.occluders.faces.get(i)?;
        let tol = COINCIDENCE_REL * scale_of(verts.iter().copied(), self.source_scale);
        let count = match decision {
            Decision::Lit { count, .. } => count as usize,
            _ => 0,
        };
        let candidates = Candidates {
            bytes: &plan.bytes,
            count,
        };
        let reach = plan.reach.as_deref();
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
            .is_some_and(|f| matches!(f.decision, Decision::Unlit(_)))
    }

    /// The candidate occluders (convex primitives) of `face`, if it is lit.
    pub fn candidate_count(&self, face: u32) -> Option<usize> {
        self.face(face)
            .filter(|f| matches!(f.decision, Decision::Lit { .. }))
            .map(|f| f.candidates.len())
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

    /// [`SourcePlan::visible_part`], scanning `region` instead of the face's
    /// own list (or of asking the BVH, when that list is too long to scan).
    /// `region` must hold every primitive that may hide part of the source
    /// from `p`: a list from [`SourcePlan::region_candidates`] or the `near`
    /// list of a [`SourcePlan::region_test`], for points including `p`.
    pub fn visible_part_in(
        &self,
        face: u32,
        p: DVec3,
        n: DVec3,
        region: Option<&[u32]>,
    ) -> VisiblePart {
        self.seen_in(face, p, n, region, None)
            .into_part(p, n, &self.source)
    }

    /// [`SourcePlan::visible_part_in`] before the answer is spelled out as
    /// a [`VisiblePart`]. `checked`: the face's plan, when the caller has it
    /// and has found `n` within `NORMAL_MATCH` of the planned normal and `p`
    /// on the face within the plan's tolerance (`shares_region_tests`), so
    /// the look-up and those tests, which would pass, are not repeated per
    /// receiver and light.
    fn seen_in(
        &self,
        face: u32,
        p: DVec3,
        n: DVec3,
        region: Option<&[u32]>,
        checked: Option<&FaceView<'_>>,
    ) -> Seen {
        QueryCounters::bump(&self.counters.queries);
        let occ = self.occluders;
        let fallback = || {
            QueryCounters::bump(&self.counters.fallback);
            occ.seen_from(p, n, &self.source, Some(face), None).0
        };
        let plan = match checked {
            Some(plan) => *plan,
            None => {
                let Some(plan) = self.face(face) else {
                    return fallback();
                };
                if (plan.normal - n).length() > NORMAL_MATCH
                    || !occ.face_contains(face, p, plan.tol)
                {
                    return fallback();
                }
                plan
            }
        };
        match plan.decision {
            Decision::Unplanned => fallback(),
            Decision::Unlit(_) => {
                QueryCounters::bump(&self.counters.unlit);
                Seen::Dark
            }
            Decision::Umbra { .. } => {
                QueryCounters::bump(&self.counters.umbra_face);
                Seen::Dark
            }
            Decision::Lit { .. } => {
                let candidates = plan.candidates;
                if candidates.is_empty() {
                    QueryCounters::bump(&self.counters.unoccluded);
                    return Seen::Unoccluded;
                }
                // Short lists are decoded onto the stack and scanned.
                let mut buf = [0u32; LIST_SCAN_MAX];
                let list = match region {
                    Some(r) => Some(r),
                    None if candidates.len() <= LIST_SCAN_MAX => {
                        let mut k = 0;
                        for (slot, i) in buf.iter_mut().zip(candidates.iter()) {
                            *slot = i;
                            k += 1;
                        }
                        Some(&buf[..k])
                    }
                    None => None,
                };
                let (seen, umbra) = occ.seen_from(p, n, &self.source, Some(face), list);
                if umbra {
                    QueryCounters::bump(&self.counters.umbra);
                } else {
                    QueryCounters::bump(&self.counters.exact);
                }
                seen
            }
        }
    }

    /// Illuminance (lux) from `light` (this plan's source) at `p` with unit
    /// normal `n` through what the plan found seen, given `u`, the light's
    /// own unoccluded kernel there (`Light::illuminance(p, n)`): bit for bit
    /// `seen.into_part(p, n, source).illuminance(light, p, n)`, but an
    /// unoccluded receiver that has the whole source in front of its plane
    /// (its front part is the source itself, as `unoccluded` would build it)
    /// takes `u`, which is that very kernel, instead of building the part
    /// and evaluating the kernel again.
    pub(crate) fn seen_illuminance(
        &self,
        seen: Seen,
        light: &Light,
        p: DVec3,
        n: DVec3,
        u: f64,
    ) -> f64 {
        match seen {
            Seen::Part(VisiblePart::Whole(true)) => u,
            Seen::Part(part) => part.illuminance(light, p, n),
            // `u > 0`: the kernel's own height test passed too, so the
            // light's kernel and the part's are the same computation.
            Seen::Unoccluded if u > 0.0 && self.receiver_sees_whole_source(p, n) => u,
            other => other.into_part(p, n, &self.source).illuminance(light, p, n),
        }
    }

    /// Whether `unoccluded(p, n, source)` is the whole source, computed by
    /// the same comparisons it makes: a point or directional source in
    /// front of the receiver plane, both ends of a linear one, or every
    /// vertex of an area source (none clipped away) with `p` in front of
    /// the source's plane.
    fn receiver_sees_whole_source(&self, p: DVec3, n: DVec3) -> bool {
        match &self.source {
            SourceGeometry::Point(s) => n.dot(*s - p) > 0.0,
            SourceGeometry::Directional(d) => n.dot(*d) > 0.0,
            SourceGeometry::Linear { a, b } => n.dot(*a - p) > 0.0 && n.dot(*b - p) > 0.0,
            SourceGeometry::Area(v) => self
                .area_normal
                .is_some_and(|ns| ns.dot(p - v[0]) > 0.0 && v.iter().all(|&x| n.dot(x - p) >= 0.0)),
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
            region_tests: QueryCounters::read(&c.region_tests),
            region_splits: QueryCounters::read(&c.region_splits),
            // Only the faces queried so far are planned; their counts are
            // fixed once planned, and which faces a frame queries does not
            // depend on the thread count.
            ..self
                .blocks
                .iter()
                .filter_map(OnceLock::get)
                .flat_map(|b| b.iter().filter_map(OnceLock::get))
                .fold(PlanStats::default(), |acc, f| acc.merged(f.counts()))
        }
    }
}
