//! Per-source plans: which faces a source can light, and which occluders
//! can shadow each of them.
//!
//! Built once per source (design §4 step 2), used for every receiver point
//! on a face:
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

use rayon::prelude::*;
use scanlux_geom::{Bounds3, DVec3, polygon};

use crate::area;
use crate::linear;
use crate::occluders::Occluders;
use crate::source::{LitCone, SourceGeometry, VisiblePart};
use crate::stats::{PlanStats, QueryCounters};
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

/// What the plan knows about one face, for receivers on it whose normal is
/// on the planned side.
#[derive(Clone, Debug)]
enum FacePlan {
    /// Degenerate face: every query takes the unplanned path.
    Unplanned,
    /// A planned face.
    Planned {
        /// The lit side's unit normal the plan assumed.
        normal: DVec3,
        /// Coincidence tolerance of the face's plan (metres).
        tol: f64,
        /// What was decided.
        status: Status,
    },
}

/// The decision for a planned face.
#[derive(Clone, Debug)]
enum Status {
    /// No part of the source can light the face.
    Unlit,
    /// One convex occluder hides the whole source from the whole face.
    Umbra,
    /// Lit; `candidates` may shadow it (empty: never shadowed).
    Lit {
        candidates: Vec<u32>,
        /// The source's extent as the candidates were found with it.
        reach: Reach,
    },
}

/// The far end of the rays from a face to its source, as the plan's hull
/// used it: the (front part of the) source's points, or for a directional
/// light the translation that carries a receiver to beyond the scene.
#[derive(Clone, Debug)]
enum Reach {
    Points(Vec<DVec3>),
    Translate(DVec3),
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
    faces: Vec<FacePlan>,
    built: PlanStats,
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
        // Faces are planned in parallel; results are collected in face
        // order and the counts summed in that order, so the plan does not
        // depend on the thread count.
        let planned: Vec<(FacePlan, PlanStats)> = (0..occluders.face_count())
            .into_par_iter()
            .map(|i| {
                let normal = face_normals
                    .get(i)
                    .copied()
                    .or_else(|| polygon::unit_normal(&occluders.faces[i]));
                let mut stats = PlanStats::default();
                let plan = plan_face(occluders, i as u32, normal, &source, lit_cone, &mut stats);
                (plan, stats)
            })
            .collect();
        let mut built = PlanStats::default();
        let mut faces = Vec::with_capacity(planned.len());
        for (plan, stats) in planned {
            built = built.merged(stats);
            faces.push(plan);
        }
        Self {
            occluders,
            source,
            faces,
            built,
            counters: QueryCounters::default(),
        }
    }

    /// The source this plan is for.
    pub fn source(&self) -> &SourceGeometry {
        &self.source
    }

    /// True when the plan found that no part of the source can light `face`
    /// (on its planned side).
    pub fn face_unlit(&self, face: u32) -> bool {
        matches!(
            self.faces.get(face as usize),
            Some(FacePlan::Planned {
                status: Status::Unlit,
                ..
            })
        )
    }

    /// The candidate occluders (convex primitives) of `face`, if it is lit.
    pub fn candidate_count(&self, face: u32) -> Option<usize> {
        match self.faces.get(face as usize) {
            Some(FacePlan::Planned {
                status: Status::Lit { candidates, .. },
                ..
            }) => Some(candidates.len()),
            _ => None,
        }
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
        let Some(FacePlan::Planned { tol, status, .. }) = self.faces.get(face as usize) else {
            return RegionShadow::Partial;
        };
        let occ = self.occluders;
        if region.len() < 3 || !region.iter().all(|&p| occ.face_contains(face, p, *tol)) {
            return RegionShadow::Partial;
        }
        let (candidates, reach) = match status {
            Status::Unlit | Status::Umbra => return RegionShadow::Dark,
            Status::Lit { candidates, reach } => (candidates, reach),
        };
        if candidates.is_empty() {
            return RegionShadow::Unoccluded;
        }
        let far: Vec<DVec3> = match reach {
            Reach::Points(p) => p.clone(),
            Reach::Translate(d) => region.iter().map(|&x| x + *d).collect(),
        };
        let mut hull = region.to_vec();
        hull.extend_from_slice(&far);
        // Cheap plane-side test first (see `straddles`), then the hull.
        let touch = occ.tolerance(&[]);
        let mut crossing = candidates
            .iter()
            .map(|&i| occ.prims.get(i))
            .filter(|prim| straddles(prim, &hull, touch))
            .peekable();
        if crossing.peek().is_none() {
            return RegionShadow::Unoccluded;
        }
        let b = Bounds3::from_points(hull.iter().copied());
        let bounds = Bounds3 {
            min: b.min - DVec3::splat(*tol),
            max: b.max + DVec3::splat(*tol),
        };
        let mut boxed = crossing
            .filter(|prim| bounds.overlaps(&Bounds3::from_points(prim.vertices.iter().copied())))
            .peekable();
        if boxed.peek().is_none() {
            return RegionShadow::Unoccluded;
        }
        let volume = ConvexVolume::from_points(&hull, *tol);
        let mut meets = boxed
            .filter(|prim| volume.may_overlap_polygon(prim.vertices, prim.normal, &hull))
            .peekable();
        if meets.peek().is_none() {
            return RegionShadow::Unoccluded;
        }
        // `hides_all` is for sources of finite extent (not directional).
        let finite = matches!(reach, Reach::Points(_));
        if finite && meets.any(|prim| hides_all(&prim, region, &far, *tol)) {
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
        QueryCounters::bump(&self.counters.queries);
        let occ = self.occluders;
        let fallback = || {
            QueryCounters::bump(&self.counters.fallback);
            occ.visible_part(p, n, &self.source, Some(face))
        };
        let Some(plan) = self.faces.get(face as usize) else {
            return fallback();
        };
        let FacePlan::Planned {
            normal,
            tol,
            status,
        } = plan
        else {
            return fallback();
        };
        if (*normal - n).length() > NORMAL_MATCH || !occ.face_contains(face, p, *tol) {
            return fallback();
        }
        match status {
            Status::Unlit => {
                QueryCounters::bump(&self.counters.unlit);
                dark(&self.source)
            }
            Status::Umbra => {
                QueryCounters::bump(&self.counters.umbra_face);
                dark(&self.source)
            }
            Status::Lit { candidates, .. } => {
                if candidates.is_empty() {
                    QueryCounters::bump(&self.counters.unoccluded);
                    return unoccluded(p, n, &self.source);
                }
                let list = (candidates.len() <= LIST_SCAN_MAX).then_some(candidates.as_slice());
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
            ..self.built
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

fn plan_face(
    occ: &Occluders,
    face: u32,
    normal: Option<DVec3>,
    source: &SourceGeometry,
    lit_cone: Option<LitCone>,
    stats: &mut PlanStats,
) -> FacePlan {
    stats.faces += 1;
    let verts = &occ.faces[face as usize];
    let Some(normal) = normal.and_then(|n| n.try_normalize()) else {
        return FacePlan::Unplanned;
    };
    if occ.face_prims[face as usize].is_empty() {
        return FacePlan::Unplanned;
    }
    let f0 = verts[0];
    let mut points: Vec<DVec3> = verts.clone();
    points.extend(source_points(source));
    let tol = occ.tolerance(&points);
    let planned = |status| FacePlan::Planned {
        normal,
        tol,
        status,
    };
    let face_dist = |x: DVec3| normal.dot(x - f0);
    let mut reach_translate = None;
    let hull_source: Vec<DVec3> = match source {
        SourceGeometry::Point(s) => {
            // Strict, like the kernel: a source a hair in front still lights.
            if face_dist(*s) <= 0.0 {
                stats.faces_source_behind += 1;
                return planned(Status::Unlit);
            }
            if let Some(cone) = lit_cone {
                if outside_cone(verts, *s, cone) {
                    stats.faces_outside_cone += 1;
                    return planned(Status::Unlit);
                }
            }
            vec![*s]
        }
        SourceGeometry::Linear { a, b } => {
            let (da, db) = (face_dist(*a), face_dist(*b));
            if da <= 0.0 && db <= 0.0 {
                stats.faces_source_behind += 1;
                return planned(Status::Unlit);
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
            let Some(ns) = polygon::unit_normal(v) else {
                return FacePlan::Unplanned;
            };
            if verts.iter().all(|&x| ns.dot(x - v[0]) <= 0.0) {
                stats.faces_behind_source += 1;
                return planned(Status::Unlit);
            }
            if v.iter().all(|&x| face_dist(x) <= 0.0) {
                stats.faces_source_behind += 1;
                return planned(Status::Unlit);
            }
            let front = polygon::clip_to_front(v, f0 - normal * tol, normal);
            if front.len() < v.len() || front != *v {
                stats.faces_source_split += 1;
            }
            if front.len() >= 3 { front } else { v.clone() }
        }
        SourceGeometry::Directional(d) => {
            let Some(dir) = d.try_normalize() else {
                return FacePlan::Unplanned;
            };
            if normal.dot(dir) <= 0.0 {
                stats.faces_source_behind += 1;
                return planned(Status::Unlit);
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
    let area_plane = match source {
        SourceGeometry::Area(v) => polygon::unit_normal(v).map(|ns| (ns, v[0])),
        _ => None,
    };
    let touch = occ.tolerance(&[]);
    let candidates: Vec<u32> = occ
        .candidates(&hull, Some(face), tol)
        .into_iter()
        .filter(|&i| {
            let prim = occ.prims.get(i);
            // On or behind the face's plane: cannot meet the open hull.
            let in_front = prim.vertices.iter().any(|&x| face_dist(x) > tol);
            // On or behind an area source's plane: beyond every ray.
            let before_source = area_plane
                .is_none_or(|(ns, s0)| prim.vertices.iter().any(|&x| ns.dot(x - s0) > tol));
            // Its plane with the whole hull on one side: no ray crosses it.
            in_front && before_source && straddles(&prim, &hull, touch)
        })
        .collect();
    stats.candidate_occluders += candidates.len() as u64;
    if candidates.is_empty() {
        stats.faces_without_occluders += 1;
    }
    if !matches!(source, SourceGeometry::Directional(_))
        && candidates
            .iter()
            .any(|&i| hides_all(&occ.prims.get(i), verts, &hull_source, tol))
    {
        stats.faces_in_umbra += 1;
        return planned(Status::Umbra);
    }
    let reach = match reach_translate {
        Some(d) => Reach::Translate(d),
        None => Reach::Points(hull_source),
    };
    planned(Status::Lit { candidates, reach })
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
    let df: Vec<f64> = face.iter().map(|&v| prim.distance(v)).collect();
    let ds: Vec<f64> = source.iter().map(|&v| prim.distance(v)).collect();
    let opposite = (df.iter().all(|&d| d > tol) && ds.iter().all(|&d| d < -tol))
        || (df.iter().all(|&d| d < -tol) && ds.iter().all(|&d| d > tol));
    if !opposite || source.is_empty() {
        return false;
    }
    face.iter().zip(&df).all(|(&f, &d_f)| {
        source.iter().zip(&ds).all(|(&s, &d_s)| {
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
