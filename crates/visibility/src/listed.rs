//! Queries against a candidate list the caller keeps: the primitives that
//! cut the convex hull of two patches, found once and reused for every ray
//! and every smaller pair of patches inside that hull (a visibility cache,
//! as in hierarchical radiosity, where a link's children and its final
//! gather see only what can cut the parent link's hull).
//!
//! Why a list is enough: a primitive hides part of a segment between two
//! points of a convex set only if it meets the set and has points of it
//! strictly on both sides of its plane; for a subset of the set, both hold
//! only for primitives that already passed for the set. So the list of a
//! hull is a complete candidate list for any hull inside it and for any
//! segment between its points (up to the coincidence tolerance, as for
//! [`Occluders::faces_crossing_hull`]).

use scanlux_geom::{Bounds3, DVec3};

use crate::area;
use crate::occluders::Occluders;
use crate::primitive::Primitive;
use crate::tolerance::{COINCIDENCE_REL, SLIVER_AREA_REL, scale_of};
use crate::volume::ConvexVolume;

impl Occluders {
    /// The primitives (ascending ids, the convex pieces faces are split
    /// into) that may cut through the convex hull of `points` (metres),
    /// never those of the faces in `ignore`: the per-primitive form of
    /// [`Occluders::faces_crossing_hull`], with the same test.
    ///
    /// With `within`, only the primitives listed there are tested (no BVH
    /// query): pass the list found for a hull that contains this one (a
    /// parent pair of patches); the answer is then a subset of `within`.
    /// An empty `within` answers empty without any work.
    pub fn primitives_crossing_hull(
        &self,
        points: &[DVec3],
        ignore: &[u32],
        within: Option<&[u32]>,
    ) -> Vec<u32> {
        let tol = self.tolerance(points);
        let straddles = |i: u32| {
            let prim = self.prims.get(i);
            if prim.faces.iter().any(|f| ignore.contains(f)) {
                return false;
            }
            let (lo, hi) = points.iter().fold((0.0f64, 0.0f64), |(lo, hi), &q| {
                let d = prim.distance(q);
                (lo.min(d), hi.max(d))
            });
            lo < -tol && hi > tol
        };
        match within {
            None => {
                let mut out = self.candidates(points, None, tol);
                out.retain(|&i| straddles(i));
                out
            }
            Some(list) => {
                // Cheap tests first (plane straddles the set, boxes meet);
                // the supporting-plane volume only when something is left.
                let b = Bounds3::from_points(points.iter().copied());
                let padded = Bounds3 {
                    min: b.min - DVec3::splat(tol),
                    max: b.max + DVec3::splat(tol),
                };
                let mut out: Vec<u32> = list
                    .iter()
                    .copied()
                    .filter(|&i| {
                        straddles(i)
                            && padded.overlaps(&Bounds3::from_points(
                                self.prims.get(i).vertices.iter().copied(),
                            ))
                    })
                    .collect();
                if !out.is_empty() {
                    let volume = ConvexVolume::from_points(points, tol);
                    out.retain(|&i| {
                        let prim = self.prims.get(i);
                        volume.may_overlap_polygon(prim.vertices, prim.normal, points)
                    });
                }
                out
            }
        }
    }

    /// Appends to `out` the primitives of `list` (in their order) that may
    /// hide part of the convex polygon `source` from the point `p`: a
    /// primitive is left out when a plane separates it from the pyramid of
    /// `p` over the source (a side plane through `p` and a source edge, or
    /// the source's plane), when `p` lies in its plane (seen edge-on; the
    /// exact query skips it too), when no source vertex lies beyond its
    /// plane as seen from `p`, or when the source lies outside a side
    /// plane of its own cone from `p`. Every test keeps what is within the
    /// coincidence tolerance, so what is left out hides nothing (or a
    /// sliver of that width). Costs a few dot products per primitive; an
    /// empty answer means `p` sees all of the source.
    pub fn primitives_shadowing(
        &self,
        p: DVec3,
        source: &[DVec3],
        list: &[u32],
        out: &mut Vec<u32>,
    ) {
        if list.is_empty() || source.len() < 3 {
            return;
        }
        let tol = self.tolerance_at(p, source);
        let k = source.len();
        let centre = source.iter().copied().sum::<DVec3>() / k as f64;
        let source_normal = scanlux_geom::polygon::newell_normal(source);
        // Outward unit side planes of the pyramid (p over the source); a
        // degenerate one (p on an edge's line) is skipped.
        let side_planes: Vec<DVec3> = (0..k)
            .filter_map(|i| {
                let m = (source[i] - p)
                    .cross(source[(i + 1) % k] - p)
                    .try_normalize()?;
                Some(if m.dot(centre - p) > 0.0 { -m } else { m })
            })
            .collect();
        let ns = source_normal
            .try_normalize()
            .filter(|ns| ns.dot(p - source[0]) > tol);
        for &i in list {
            let prim = self.prims.get(i);
            let dp = prim.distance(p);
            if dp.abs() <= tol {
                continue;
            }
            let sign = dp.signum();
            // No source vertex strictly beyond the primitive's plane.
            if source.iter().all(|&v| sign * prim.distance(v) >= -tol) {
                continue;
            }
            // Nothing of the primitive strictly between p's side and the
            // source's plane.
            if ns.is_some_and(|ns| prim.vertices.iter().all(|&v| ns.dot(v - source[0]) <= tol)) {
                continue;
            }
            // Outside a side plane of the pyramid.
            if side_planes
                .iter()
                .any(|&m| prim.vertices.iter().all(|&v| m.dot(v - p) > tol))
            {
                continue;
            }
            // The source outside a side plane of the primitive's cone.
            let v = prim.vertices;
            let c = v.iter().copied().sum::<DVec3>() / v.len() as f64;
            let outside_cone = (0..v.len()).any(|j| {
                let Some(m) = (v[j] - p).cross(v[(j + 1) % v.len()] - p).try_normalize() else {
                    return false;
                };
                let m = if m.dot(c - p) > 0.0 { -m } else { m };
                source.iter().all(|&y| m.dot(y - p) > tol)
            });
            if outside_cone {
                continue;
            }
            out.push(i);
        }
    }

    /// The hidden part of the area source `source` (planar convex polygon,
    /// counter-clockwise seen from its lit side) from receiver `p` (normal
    /// `n`), testing only the primitives in `list` (complete as for
    /// [`Occluders::area_visible_pieces_among`]): returns the source clipped
    /// to `p`'s front half-space (None when `p` sees none of it, as there)
    /// and disjoint convex pieces of it, wound like it, whose union is what
    /// the primitives hide. The complement of the visible pieces: the same
    /// exact half-space clipping (the shadow of a convex primitive is the
    /// front part clipped by the planes through `p` and its edges and by its
    /// own plane), but a shadow is one convex piece where the visible part
    /// around it takes up to one piece per half-space, so a kernel summed
    /// over the pieces costs a fraction (`G(visible) = G(front) −
    /// G(hidden)`, the kernel being additive over disjoint regions).
    /// `umbra` in the answer: one primitive hides all of the front part
    /// (then the pieces are just that part).
    pub fn area_hidden_pieces_among(
        &self,
        p: DVec3,
        n: DVec3,
        source: &[DVec3],
        list: &[u32],
    ) -> HiddenPieces {
        let Some(front) = area::front_part(p, n, source).map(std::borrow::Cow::into_owned) else {
            return HiddenPieces::default();
        };
        let tol = self.tolerance_at(p, source);
        let min_area = SLIVER_AREA_REL * scanlux_geom::polygon::area(&front);
        let mut pieces: Vec<Vec<DVec3>> = Vec::new();
        let mut earlier: Vec<Vec<(DVec3, DVec3)>> = Vec::new();
        let mut scratch = scanlux_geom::polygon::SubtractScratch::default();
        for &i in list {
            let Some(spaces) = shadow_spaces(&self.prims.get(i), p, tol) else {
                continue;
            };
            if spaces
                .iter()
                .all(|&(m, q)| front.iter().all(|&v| m.dot(v - q) >= 0.0))
            {
                return HiddenPieces {
                    pieces: vec![front.clone()],
                    front: Some(front),
                    umbra: true,
                };
            }
            let mut shadow = front.clone();
            for &(m, q) in &spaces {
                shadow = clip(&shadow, m, q);
                if shadow.len() < 3 {
                    break;
                }
            }
            if shadow.len() < 3 || scanlux_geom::polygon::area(&shadow) <= min_area {
                continue;
            }
            // Disjoint from the earlier shadows: remove each from it.
            let mut new = vec![shadow];
            for h in &earlier {
                let mut next = Vec::with_capacity(new.len());
                for piece in new {
                    scanlux_geom::polygon::subtract_convex(
                        &piece,
                        h,
                        min_area,
                        &mut next,
                        &mut scratch,
                    );
                }
                new = next;
                if new.is_empty() {
                    break;
                }
            }
            pieces.extend(new);
            earlier.push(spaces);
        }
        HiddenPieces {
            front: Some(front),
            pieces,
            umbra: false,
        }
    }

    /// The visible part of the area source `source` (planar convex polygon,
    /// counter-clockwise seen from its lit side) from receiver `p` (normal
    /// `n`), as [`Occluders::area_visible_pieces`] (pieces all of sign +1),
    /// testing only the primitives in `list`: they must include every
    /// primitive that can hide part of the source from `p` (for instance
    /// [`Occluders::primitives_crossing_hull`] of a set holding `p` and the
    /// source) and none of the receiver's own face.
    pub fn area_visible_pieces_among(
        &self,
        p: DVec3,
        n: DVec3,
        source: &[DVec3],
        list: &[u32],
    ) -> Vec<Vec<DVec3>> {
        let Some(front) = area::front_part(p, n, source) else {
            return Vec::new();
        };
        if list.is_empty() {
            return vec![front.into_owned()];
        }
        let tol = self.tolerance_at(p, source);
        area::visible_pieces(&self.prims, list, p, &front, tol).into_pieces(&front)
    }
}

impl Occluders {
    /// The shadow cone of primitive `prim` from the point `p`: the points y
    /// for which the segment p → y crosses the primitive, as half-spaces,
    /// built once per point and tested against many sources
    /// ([`ShadowCone::classify`]). None when `p` lies in the primitive's
    /// plane (seen edge-on, it hides nothing) or the cone is degenerate.
    pub fn shadow_cone(&self, prim: u32, p: DVec3) -> Option<ShadowCone> {
        let tol = COINCIDENCE_REL * scale_of([p], self.scale());
        shadow_spaces(&self.prims.get(prim), p, tol).map(|spaces| ShadowCone {
            spaces: spaces
                .into_iter()
                .filter_map(|(m, q)| m.try_normalize().map(|m| (m, q)))
                .collect(),
            tol,
        })
    }
}

/// How a source polygon lies against a [`ShadowCone`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConeSide {
    /// No point of the source is hidden by the primitive (some half-space
    /// has every source vertex outside it by more than the coincidence
    /// tolerance).
    Outside,
    /// The whole source is hidden by the primitive (every vertex inside
    /// every half-space).
    Inside,
    /// Neither could be shown: part may be hidden.
    Partial,
}

/// The shadow cone of one primitive from one point (see
/// [`Occluders::shadow_cone`]).
#[derive(Clone, Debug)]
pub struct ShadowCone {
    /// Unit inward normals and points: y is hidden when inside all.
    spaces: Vec<(DVec3, DVec3)>,
    tol: f64,
}

impl ShadowCone {
    /// Where the convex polygon `source` lies against the cone (a few dot
    /// products per vertex and half-space).
    pub fn classify(&self, source: &[DVec3]) -> ConeSide {
        let mut inside = true;
        for &(m, q) in &self.spaces {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for &v in source {
                let d = m.dot(v - q);
                lo = lo.min(d);
                hi = hi.max(d);
            }
            if hi < -self.tol {
                return ConeSide::Outside;
            }
            inside &= lo >= 0.0;
        }
        if inside {
            ConeSide::Inside
        } else {
            ConeSide::Partial
        }
    }
}

/// The answer of [`Occluders::area_hidden_pieces_among`].
#[derive(Clone, Debug, Default)]
pub struct HiddenPieces {
    /// The source clipped to the receiver's front half-space (None when the
    /// receiver sees none of it).
    pub front: Option<Vec<DVec3>>,
    /// Disjoint convex pieces of `front`, wound like it: the hidden part.
    pub pieces: Vec<Vec<DVec3>>,
    /// One primitive hides all of `front`.
    pub umbra: bool,
}

/// Half-space `m·(y − q) ≥ 0`.
type HalfSpace = (DVec3, DVec3);

/// The half-spaces whose intersection holds exactly the points y for which
/// the segment p → y crosses the convex primitive (the cone from `p` over
/// it, beyond its plane); None when `p` is in its plane (seen edge-on,
/// hides nothing) or the cone is degenerate.
fn shadow_spaces(prim: &Primitive<'_>, p: DVec3, tol: f64) -> Option<Vec<HalfSpace>> {
    let dp = prim.distance(p);
    if dp.abs() <= tol {
        return None;
    }
    let v = prim.vertices;
    let k = v.len();
    let inside = v.iter().copied().sum::<DVec3>() / k as f64 - p;
    let mut out = Vec::with_capacity(k + 1);
    for i in 0..k {
        let m = (v[i] - p).cross(v[(i + 1) % k] - p);
        let s = m.dot(inside);
        if s == 0.0 {
            return None;
        }
        out.push((if s > 0.0 { m } else { -m }, p));
    }
    out.push((if dp > 0.0 { -prim.normal } else { prim.normal }, v[0]));
    Some(out)
}

/// Sutherland–Hodgman: the part of the convex polygon with `m·(y − q) ≥ 0`.
fn clip(poly: &[DVec3], m: DVec3, q: DVec3) -> Vec<DVec3> {
    let d: Vec<f64> = poly.iter().map(|&v| m.dot(v - q)).collect();
    scanlux_geom::polygon::clip_by_distances(poly, &d)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad(y: f64, x0: f64, x1: f64) -> Vec<DVec3> {
        vec![
            DVec3::new(x0, y, x0),
            DVec3::new(x0, y, x1),
            DVec3::new(x1, y, x1),
            DVec3::new(x1, y, x0),
        ]
    }

    #[test]
    fn lists_shrink_to_subsets_and_agree_with_the_bvh() {
        // Floor, ceiling, and a blocker in between covering part of them.
        let floor = quad(0.0, 0.0, 4.0);
        let mut ceiling = quad(3.0, 0.0, 4.0);
        ceiling.reverse();
        let blocker = quad(1.5, 0.5, 1.5);
        let occ = Occluders::new(vec![floor.clone(), ceiling.clone(), blocker]);
        let mut hull = floor.clone();
        hull.extend_from_slice(&ceiling);
        let all = occ.primitives_crossing_hull(&hull, &[0, 1], None);
        assert_eq!(all.len(), 1);
        // Same answer from the list.
        assert_eq!(
            occ.primitives_crossing_hull(&hull, &[0, 1], Some(&all)),
            all
        );
        // A corner pair far from the blocker: nothing.
        let mut far = quad(0.0, 3.0, 4.0);
        let mut far_c = quad(3.0, 3.0, 4.0);
        far_c.reverse();
        far.extend_from_slice(&far_c);
        assert!(
            occ.primitives_crossing_hull(&far, &[0, 1], Some(&all))
                .is_empty()
        );
        assert!(occ.primitives_crossing_hull(&far, &[0, 1], None).is_empty());
        assert!(
            occ.primitives_crossing_hull(&far, &[0, 1], Some(&[]))
                .is_empty()
        );
        // Visible pieces with the list equal the BVH query's, piece for piece.
        let p = DVec3::new(1.0, 1e-9, 1.0);
        let a = occ.area_visible_pieces(p, DVec3::Y, &ceiling, Some(0));
        let b = occ.area_visible_pieces_among(p, DVec3::Y, &ceiling, &all);
        assert_eq!(a.len(), b.len());
        for ((pa, sa), pb) in a.iter().zip(&b) {
            assert_eq!(*sa, 1.0);
            assert_eq!(pa, pb);
        }
        assert!(b.len() > 1);
        // The hidden pieces are the complement: same area in total.
        let h = occ.area_hidden_pieces_among(p, DVec3::Y, &ceiling, &all);
        let front = scanlux_geom::polygon::area(h.front.as_ref().unwrap());
        let seen: f64 = b.iter().map(|q| scanlux_geom::polygon::area(q)).sum();
        let hidden: f64 = h
            .pieces
            .iter()
            .map(|q| scanlux_geom::polygon::area(q))
            .sum();
        assert!(!h.umbra && h.pieces.len() == 1);
        assert!(
            (seen + hidden - front).abs() < 1e-12 * front,
            "{seen} {hidden} {front}"
        );
        // Right under the blocker: umbra for a small ceiling patch above it.
        let mut small = quad(3.0, 0.9, 1.1);
        small.reverse();
        let u = occ.area_hidden_pieces_among(DVec3::new(1.0, 0.0, 1.0), DVec3::Y, &small, &all);
        assert!(u.umbra);
        // The same from the shadow cone, per point.
        let cone = occ.shadow_cone(all[0], DVec3::new(1.0, 0.0, 1.0)).unwrap();
        assert_eq!(cone.classify(&small), ConeSide::Inside);
        assert_eq!(cone.classify(&ceiling), ConeSide::Partial);
        let mut corner = quad(3.0, 3.5, 4.0);
        corner.reverse();
        assert_eq!(cone.classify(&corner), ConeSide::Outside);
        // Pruning per point: the blocker shadows the ceiling from p, and
        // nothing of a ceiling corner patch far from it.
        let mut out = Vec::new();
        occ.primitives_shadowing(p, &ceiling, &all, &mut out);
        assert_eq!(out, all);
        out.clear();
        let mut corner = quad(3.0, 3.5, 4.0);
        corner.reverse();
        occ.primitives_shadowing(DVec3::new(3.8, 0.0, 0.2), &corner, &all, &mut out);
        assert!(out.is_empty());
        // Behind the receiver: the blocker seen from above it.
        occ.primitives_shadowing(DVec3::new(1.0, 2.0, 1.0), &ceiling, &all, &mut out);
        assert!(out.is_empty());
    }
}
