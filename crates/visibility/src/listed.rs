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
use crate::tolerance::{COINCIDENCE_REL, scale_of};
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
            if ignore.contains(&prim.face) {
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
            return vec![front];
        }
        let tol = COINCIDENCE_REL
            * scale_of(
                std::iter::once(p).chain(source.iter().copied()),
                self.scale(),
            );
        area::visible_pieces(&self.prims, list, p, &front, tol).pieces
    }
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
    }
}
