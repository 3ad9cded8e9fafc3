//! Building a plan: one face at a time, its decision
//! (unlit, umbra, or lit with its reach and candidate occluders) from the
//! source's shared context.

use std::ops::ControlFlow;
use std::sync::Arc;

use scanlux_geom::{DVec3, polygon};

use super::{Dark, Decision, FacePlan, LIST_SCAN_MAX, Reach, encode_candidates};
use crate::linear;
use crate::occluders::Occluders;
use crate::source::{LitCone, SourceGeometry};
use crate::tolerance::{COINCIDENCE_REL, scale_of};
use crate::volume::ConvexVolume;

/// What every face's plan of one source shares, computed once per source.
pub(super) struct SourceContext<'s> {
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
    pub(super) fn new(
        occ: &Occluders,
        source: &'s SourceGeometry,
        lit_cone: Option<LitCone>,
    ) -> Self {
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
pub(super) fn planned_normals(occ: &Occluders, face_normals: &[DVec3]) -> Arc<[Option<DVec3>]> {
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

/// The candidate count a crowded face's plan records: one more than any
/// list that is scanned, so every query takes the BVH.
const CROWDED_COUNT: u32 = LIST_SCAN_MAX as u32 + 1;

/// Plans face `face` (planned unit normal `normal`) of one source.
pub(super) fn plan_face(
    occ: &Occluders,
    ctx: &SourceContext<'_>,
    face: u32,
    normal: Option<DVec3>,
) -> FacePlan {
    let verts = &occ.faces[face as usize];
    let Some(normal) = normal else {
        return FacePlan::decided(Decision::Unplanned);
    };
    if occ.face_prims[face as usize].is_empty() {
        return FacePlan::decided(Decision::Unplanned);
    }
    let tol = COINCIDENCE_REL * scale_of(verts.iter().copied(), ctx.scale);
    let seen = match source_seen(occ, ctx, verts, normal, tol) {
        Ok(seen) => seen,
        Err(decision) => return FacePlan::decided(decision),
    };
    let split = seen.split;
    let finite = !matches!(ctx.source, SourceGeometry::Directional(_));
    // A crowded face keeps no list: its queries never scan one that long.
    let (found, count) = match face_candidates(occ, ctx, face, normal, tol, &seen.points, finite) {
        Found::Umbra { found } => return FacePlan::decided(Decision::Umbra { found, split }),
        // At most LIST_SCAN_MAX entries.
        Found::All(list) => {
            let count = list.len() as u32;
            (list, count)
        }
        Found::Crowded => (Vec::new(), CROWDED_COUNT),
    };
    let reach = match seen.translate {
        Some(d) => Some(Reach::Translate(d)),
        None if same_points(&seen.points, &ctx.points) => None,
        None => Some(Reach::Points(seen.points)),
    };
    let mut bytes = Vec::new();
    encode_candidates(&found, &mut bytes);
    FacePlan {
        decision: Decision::Lit { count, split },
        bytes: bytes.into_boxed_slice(),
        reach: reach.map(Box::new),
    }
}

/// What of a source a face's receivers can see (see [`source_seen`]).
struct SeenSource {
    /// The source points the face's rays reach: the source, its part in
    /// front of the face's plane (widened by the tolerance), or for a
    /// directional source the face moved along the light to the far side
    /// of the scene (empty when nothing lies beyond).
    points: Vec<DVec3>,
    /// The face's plane cuts the source.
    split: bool,
    /// For a directional source: the translation from the face to its far
    /// copy.
    translate: Option<DVec3>,
}

/// The part of the source that receivers on the face `verts` (unit normal
/// `normal`, tolerance `tol` metres) can see, or the decision when the
/// face is certainly unlit (or cannot be planned).
fn source_seen(
    occ: &Occluders,
    ctx: &SourceContext<'_>,
    verts: &[DVec3],
    normal: DVec3,
    tol: f64,
) -> Result<SeenSource, Decision> {
    let f0 = verts[0];
    let face_dist = |x: DVec3| normal.dot(x - f0);
    let seen = |points, split| SeenSource {
        points,
        split,
        translate: None,
    };
    match ctx.source {
        SourceGeometry::Point(s) => {
            // Strict, like the kernel: a source a hair in front still lights.
            if face_dist(*s) <= 0.0 {
                return Err(Decision::Unlit(Dark::SourceBehind));
            }
            if let Some(cone) = ctx.lit_cone
                && outside_cone(verts, *s, cone)
            {
                return Err(Decision::Unlit(Dark::OutsideCone));
            }
            Ok(seen(vec![*s], false))
        }
        SourceGeometry::Linear { a, b } => {
            let (da, db) = (face_dist(*a), face_dist(*b));
            if da <= 0.0 && db <= 0.0 {
                return Err(Decision::Unlit(Dark::SourceBehind));
            }
            let split = (da > 0.0) != (db > 0.0);
            // The front part, widened to the tolerance so the hull holds it
            // for every point of a face that is planar only within tol.
            let points = match linear::front_interval(f0 - normal * tol, normal, *a, *b) {
                Some((t0, t1)) => vec![*a + (*b - *a) * t0, *a + (*b - *a) * t1],
                None => vec![*a, *b],
            };
            Ok(seen(points, split))
        }
        SourceGeometry::Area(v) => {
            let Some((ns, _)) = ctx.area_plane else {
                return Err(Decision::Unplanned);
            };
            if verts.iter().all(|&x| ns.dot(x - v[0]) <= 0.0) {
                return Err(Decision::Unlit(Dark::BehindSource));
            }
            if v.iter().all(|&x| face_dist(x) <= 0.0) {
                return Err(Decision::Unlit(Dark::SourceBehind));
            }
            let front = polygon::clip_to_front(v, f0 - normal * tol, normal);
            let split = front.len() < v.len() || front != *v;
            Ok(seen(
                if front.len() >= 3 { front } else { v.clone() },
                split,
            ))
        }
        SourceGeometry::Directional(_) => {
            let Some(dir) = ctx.direction else {
                return Err(Decision::Unplanned);
            };
            if normal.dot(dir) <= 0.0 {
                return Err(Decision::Unlit(Dark::SourceBehind));
            }
            Ok(match occ.far_point(f0, dir) {
                Some(far) => SeenSource {
                    points: verts.iter().map(|&x| x + (far - f0)).collect(),
                    split: false,
                    translate: Some(far - f0),
                },
                None => seen(Vec::new(), false),
            })
        }
    }
}

/// What the BVH walk over the hull of a face and the source found.
enum Found {
    /// Every candidate, ascending, at most `LIST_SCAN_MAX` of them, none
    /// hiding the whole source from the whole face.
    All(Vec<u32>),
    /// More than `LIST_SCAN_MAX` candidates, none of the first
    /// `LIST_SCAN_MAX + 1` hiding everything. The walk stops there: queries
    /// on a face with a list that long ask the BVH for their own and never
    /// scan it, so finding and storing the rest was work for nothing (in the
    /// large office the plans were 29 % of an exact frame's instructions).
    /// A hider further on goes unnoticed; the face's queries then find it
    /// themselves (the same dark answers, later).
    Crowded,
    /// A candidate hides the whole source from the whole face (tested for
    /// finite sources), after `found` candidates.
    Umbra { found: u32 },
}

/// The candidate occluders of face `face`: the primitives that may shadow
/// some receiver on it (`may_shadow`) among those the BVH finds near the
/// hull of the face and `seen` (the source points its rays reach), each
/// tested as it is found for hiding everything when `finite`.
fn face_candidates(
    occ: &Occluders,
    ctx: &SourceContext<'_>,
    face: u32,
    normal: DVec3,
    tol: f64,
    seen: &[DVec3],
    finite: bool,
) -> Found {
    let verts = &occ.faces[face as usize];
    let mut hull = verts.clone();
    hull.extend_from_slice(seen);
    // A convex face (either winding about its planned normal) and the
    // source are two convex polygons: their hull's planes are found from
    // edges and vertices (`from_polygons`); any other face takes the search
    // over every triple of points.
    let volume =
        if scanlux_geom::is_convex(verts, normal) || scanlux_geom::is_convex(verts, -normal) {
            ConvexVolume::from_polygons(verts, seen, tol)
        } else {
            ConvexVolume::from_points(&hull, tol)
        };
    let mut list = Vec::new();
    let mut outcome = None;
    occ.try_in_volume(&volume, &hull, Some(face), |i, prim| {
        if !may_shadow(prim, ctx, normal, verts[0], tol, &hull) {
            return ControlFlow::Continue(());
        }
        list.push(i);
        if finite && hides_all(prim, verts, seen, tol) {
            outcome = Some(Found::Umbra {
                found: list.len() as u32,
            });
            return ControlFlow::Break(());
        }
        if list.len() > LIST_SCAN_MAX {
            outcome = Some(Found::Crowded);
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    });
    outcome.unwrap_or_else(|| {
        list.sort_unstable();
        Found::All(list)
    })
}

/// Whether a primitive the BVH found near `hull` (receivers on the face
/// through `f0` with unit normal `normal`, and the rays from them to the
/// source) may shadow any of those receivers: it must reach in front of
/// the face's plane (beyond `tol`), in front of an area source's plane, and
/// its own plane must cut the hull (see [`straddles`]).
pub(super) fn may_shadow(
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
pub(super) fn straddles(
    prim: &crate::primitive::Primitive<'_>,
    hull: &[DVec3],
    touch: f64,
) -> bool {
    let front = hull.iter().any(|&x| prim.distance(x) > touch);
    let back = hull.iter().any(|&x| prim.distance(x) < -touch);
    front && back
}

/// The points that define a source's extent (none for a directional one).
pub(super) fn source_points(source: &SourceGeometry) -> Vec<DVec3> {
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
pub(super) fn hides_all(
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
