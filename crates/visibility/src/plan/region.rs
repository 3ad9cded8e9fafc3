//! Queries over a region of one face: whether shadows can fall on a convex
//! region at all (`region_shadow`), one candidate list shared by
//! neighbouring receivers (`region_candidates`), and the receivers of a
//! pixel tile settled together where one region test allows
//! (`visible_parts`).

use std::cell::RefCell;
use std::ops::ControlFlow;

use scanlux_geom::{Bounds3, DVec3};

use super::build::{SourceContext, hides_all, may_shadow, straddles};
use super::{
    Decision, FaceView, LIST_SCAN_MAX, NORMAL_MATCH, Reach, RegionShadow, RegionTest, SourcePlan,
};
use crate::occluders::Occluders;
use crate::source::{Seen, SourceGeometry, VisiblePart};
use crate::stats::QueryCounters;
use crate::tolerance::COINCIDENCE_REL;
use crate::volume::ConvexVolume;

/// Region lists ([`SourcePlan::region_candidates`]) longer than this are
/// not used: each receiver asks the BVH for its own (shorter) list instead.
/// Every receiver runs the exact computation over the whole list, so a
/// region whose hull is much larger than one receiver's light triangle or
/// pyramid (a pixel tile on a floor seen at a grazing angle spans metres)
/// costs more per receiver than the query it saves. Most list entries
/// leave the exact computation at its first plane test, while a receiver's
/// own BVH query cost about 77k instructions in the offices (clutter under
/// far area sources), so the break-even is hundreds of entries, not the 128
/// first chosen. Medium and large office, exact, 160 × 120, one thread
/// (callgrind, instructions, images identical): 128 → 9.169e9 / 30.85e9,
/// 384 → 8.876e9 / 28.14e9, 512 → 8.924e9 / 27.80e9, 1024 → 8.954e9 /
/// 27.80e9; medium at 320 × 240, 128 → 25.17e9, 512 → 24.42e9.
const REGION_LIST_MAX: usize = 512;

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

/// Receivers whose region test leaves a narrowed list longer than
/// `REGION_LIST_MAX` are split in two halves (each tested against that
/// list) while there are at least this many, so that each half has at least
/// `REGION_SHADOW_MIN_POINTS`.
const REGION_SPLIT_MIN_POINTS: usize = 2 * REGION_SHADOW_MIN_POINTS;

/// What a region test's scan or walk found near the hull of a region and
/// the source.
enum Near {
    /// A primitive that hides the whole source from the whole region.
    Hider,
    /// The primitives (ascending) that may meet the hull, none of which
    /// (when hiders were looked for) hides the whole source.
    List(Vec<u32>),
}

/// Receivers of one face sharing region tests ([`SourcePlan::visible_parts`]):
/// their face, their unit normal `n`, the face's planned normal and the
/// points (metres).
struct Receivers<'p> {
    face: u32,
    n: DVec3,
    /// The face's plan, whose normal is the planned one.
    plan: FaceView<'p>,
    points: &'p [DVec3],
}

/// What this thread last found about one set of receivers (matched bit for
/// bit): their hull in the plane of a normal, and the smallest tolerance
/// with which every one of them was found on a face. A frame asks about the
/// same receivers (one face's pixels in a tile) once per light, and neither
/// answer depends on the light: the hull cost a twentieth of an exact frame
/// and the point-on-face tests a thirtieth (medium office, 24 lights).
#[derive(Default)]
struct LastReceivers {
    points: Vec<[u64; 3]>,
    /// The planned normal's bits, the straightening reach's bits and the
    /// hull in the normal's plane.
    hull: Option<([u64; 3], u64, Vec<DVec3>)>,
    /// An occluder set's id, one of its faces and the smallest tolerance
    /// (metres) with which every point was found on that face.
    /// `Occluders::face_contains` only admits more with a larger tolerance,
    /// so the points are on it with any larger one too.
    on_face: Option<(u64, u32, f64)>,
}

thread_local! {
    static LAST_RECEIVERS: RefCell<LastReceivers> = RefCell::default();
}

fn bits(v: &DVec3) -> [u64; 3] {
    v.to_array().map(f64::to_bits)
}

/// Runs `f` on this thread's memo, emptied first unless it is about
/// `points`; None when the memo is in use (not reached: nothing here asks
/// again while it runs).
fn with_receivers<T>(points: &[DVec3], f: impl FnOnce(&mut LastReceivers) -> T) -> Option<T> {
    LAST_RECEIVERS.with(|cell| {
        let mut last = cell.try_borrow_mut().ok()?;
        let same = last.points.len() == points.len()
            && last.points.iter().zip(points).all(|(a, p)| *a == bits(p));
        if !same {
            last.points.clear();
            last.points.extend(points.iter().map(bits));
            last.hull = None;
            last.on_face = None;
        }
        Some(f(&mut last))
    })
}

/// A vertex of a tile's hull that lies within this distance (relative to the
/// scene's coordinate scale) of the chord between its kept neighbours is
/// dropped from it ([`straightened`]).
///
/// Reason: a tile's receivers are pixel rays met with a plane, so its hull
/// is the pixel square's corners, but rounding leaves the points along each
/// side about 1e-16 off the line and the hull keeps a third of them (a full
/// 8 × 8 tile of the medium office: 7–15 vertices, mostly 10, for 4), and
/// every region test's cost grows with the square of the hull's size. A
/// dropped vertex lies outside the smaller hull by at most this, a
/// thousandth of `COINCIDENCE_REL`, the tolerance by which every region
/// test's volume is padded and within which a receiver counts as on a
/// surface, so the tests' answers hold for it as before.
const HULL_STRAIGHT_REL: f64 = 1e-3 * COINCIDENCE_REL;

/// `hull` (a convex polygon) without the vertices that lie within `reach`
/// metres of the chord (the segment) between the vertices kept on either
/// side; every vertex dropped between two kept ones is within `reach` of
/// their chord, so of the polygon left.
fn straightened(hull: Vec<DVec3>, reach: f64) -> Vec<DVec3> {
    if hull.len() <= 3 {
        return hull;
    }
    // Distance of `x` from the segment from `a` to `c` (not its line: the
    // far end of a thin sliver lies near the line of its neighbours, beyond
    // the segment).
    let off = |x: DVec3, a: DVec3, c: DVec3| {
        let ac = c - a;
        let len2 = ac.length_squared();
        let t = if len2 > 0.0 {
            ((x - a).dot(ac) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (x - (a + ac * t)).length()
    };
    let n = hull.len();
    // Start at the sharpest corner (farthest from its neighbours' chord),
    // which is kept: the walk then closes on a vertex that stays.
    let start = (0..n)
        .map(|i| (off(hull[i], hull[(i + n - 1) % n], hull[(i + 1) % n]), i))
        .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a })
        .1;
    let hull: Vec<DVec3> = (0..n).map(|i| hull[(start + i) % n]).collect();
    let mut kept: Vec<DVec3> = Vec::with_capacity(n);
    // The vertices dropped since the last kept one.
    let mut skipped: Vec<DVec3> = Vec::new();
    kept.push(hull[0]);
    for i in 1..n {
        let (a, b, c) = (kept[kept.len() - 1], hull[i], hull[(i + 1) % n]);
        let straight = std::iter::once(b)
            .chain(skipped.iter().copied())
            .all(|x| off(x, a, c) <= reach);
        if straight && kept.len() + (n - i - 1) >= 3 {
            skipped.push(b);
        } else {
            kept.push(b);
            skipped.clear();
        }
    }
    kept
}

/// `convex_hull_in_plane(points, normal)` with its straight vertices
/// dropped (`straightened`, `reach` metres), remembered for the last points
/// asked on this thread (see [`LastReceivers`]). The hull is a function of
/// the points' and the normal's bits (and `reach`, one per scene), so a
/// repeat gives the hull that computing it again would.
fn receivers_hull(points: &[DVec3], normal: DVec3, reach: f64) -> Vec<DVec3> {
    let compute = || straightened(scanlux_geom::convex_hull_in_plane(points, normal), reach);
    with_receivers(points, |last| match &last.hull {
        Some((n, r, hull)) if *n == bits(&normal) && *r == reach.to_bits() => hull.clone(),
        _ => {
            let hull = compute();
            last.hull = Some((bits(&normal), reach.to_bits(), hull.clone()));
            hull
        }
    })
    .unwrap_or_else(compute)
}

/// Whether every one of `points` is on face `face` within `tol` metres
/// (`Occluders::face_contains`), remembered for the last points asked on
/// this thread (see [`LastReceivers`]).
fn receivers_on_face(occ: &Occluders, face: u32, points: &[DVec3], tol: f64) -> bool {
    let compute = || points.iter().all(|&p| occ.face_contains(face, p, tol));
    with_receivers(points, |last| match last.on_face {
        Some((set, f, t)) if set == occ.id() && f == face && t <= tol => true,
        _ => {
            let on = compute();
            if on {
                last.on_face = Some((occ.id(), face, tol));
            }
            on
        }
    })
    .unwrap_or_else(compute)
}

impl SourcePlan<'_> {
    /// Whether shadows of this source can fall on the convex polygon
    /// `region` (metres), a part of face `face`, for receivers with the
    /// face's planned normal: [`SourcePlan::region_test`]'s answer alone.
    pub fn region_shadow(&self, face: u32, region: &[DVec3]) -> RegionShadow {
        self.region_test(face, region, None).shadow
    }

    /// Whether shadows of this source can fall on the convex polygon
    /// `region` (metres), a part of face `face`, for receivers with the
    /// face's planned normal, and which primitives may cast them.
    ///
    /// The face's candidates (or `within`, see below) are narrowed to those
    /// that may meet the convex hull of the region and the source (every
    /// ray from a region point to a source point lies in it): none means
    /// [`RegionShadow::Unoccluded`]; one that hides every source point from
    /// every region vertex (see `hides_all`) means [`RegionShadow::Dark`];
    /// otherwise the answer is `Partial` and [`RegionTest::near`] holds the
    /// narrowed list. The tests are conservative, so an answer other than
    /// `Partial` is certain; a region not on the face within the plan's
    /// tolerance is `Partial` without a list.
    ///
    /// `within`, when given, must be the `near` list of a test of this face
    /// over a convex region that contains `region`: the hull of `region`
    /// and the source then lies in that region's hull, so every primitive
    /// that may meet it is on the list, and the narrowing scans the list
    /// instead of the face's candidates (or the BVH).
    pub fn region_test(&self, face: u32, region: &[DVec3], within: Option<&[u32]>) -> RegionTest {
        self.region_test_of(face, region, within, None)
    }

    /// [`SourcePlan::region_test`]; `checked`: the face's plan, when the
    /// region's vertices are receivers that passed `shares_region_tests`
    /// for this face, so they are on it within the plan's tolerance and
    /// neither the look-up nor that test is repeated.
    fn region_test_of(
        &self,
        face: u32,
        region: &[DVec3],
        within: Option<&[u32]>,
        checked: Option<&FaceView<'_>>,
    ) -> RegionTest {
        let partial = RegionTest {
            shadow: RegionShadow::Partial,
            near: None,
        };
        let settled = |shadow| RegionTest { shadow, near: None };
        let occ = self.occluders;
        let plan = match checked {
            Some(plan) => *plan,
            None => {
                let Some(plan) = self.face(face) else {
                    return partial;
                };
                if !region.iter().all(|&p| occ.face_contains(face, p, plan.tol)) {
                    return partial;
                }
                plan
            }
        };
        let tol = plan.tol;
        if region.len() < 3 {
            return partial;
        }
        let candidates = match plan.decision {
            Decision::Unplanned => return partial,
            Decision::Unlit(_) | Decision::Umbra { .. } => return settled(RegionShadow::Dark),
            Decision::Lit { .. } => plan.candidates,
        };
        if candidates.is_empty() {
            return settled(RegionShadow::Unoccluded);
        }
        // The source points the region's rays reach, borrowed from the plan
        // unless the source is directional (the region moved along it).
        let moved: Vec<DVec3>;
        let (far, finite): (&[DVec3], bool) = match plan.reach {
            None => (&self.source_points, true),
            Some(Reach::Points(p)) => (p, true),
            Some(Reach::Translate(d)) => {
                moved = region.iter().map(|&x| x + *d).collect();
                (&moved, false)
            }
        };
        let mut hull = region.to_vec();
        hull.extend_from_slice(far);
        // `hides_all` is for sources of finite extent (not directional). A
        // primitive that may meet the hull is tested for hiding the whole
        // source from the whole region as it is found, and the first one
        // that does settles the region dark: the rest of the scan or walk
        // (which a dark answer does not need) is not done. Every primitive
        // that may meet the hull is tested until then, as `any` over the
        // full list would test them, so the answer is the same.
        let near = match within {
            Some(list) => self.narrowed(list.iter().copied(), region, far, finite, &hull, tol),
            None if candidates.len() > LIST_SCAN_MAX => {
                // A long list (a big face under clutter) is not tested member
                // by member for every small region of the face: the BVH
                // finds the few primitives near this region's hull with the
                // plan's own tests (`may_shadow`). Every primitive of the
                // face's list that may cast a shadow into the region is among
                // them, so none means unoccluded; one that hides the whole
                // source from the whole region darkens it whether or not it
                // is on the list (the list holds every primitive that can
                // hide anything from the face, so such a one is on it). A
                // near primitive that is not on the list can only turn an
                // unoccluded answer into a partial one, which is still
                // certain. Walking the face's list (thousands of delta-coded
                // entries) to rule that out cost more than it saved: 8.9 s →
                // 7.4 s of Gouraud subdivision on the medium office at
                // 320 × 240, one thread, same image.
                let volume = ConvexVolume::from_polygons(region, far, tol);
                let hider = finite.then_some((region, far));
                let Some(near) = self.hull_candidates(face, &plan, &hull, &volume, hider) else {
                    return partial;
                };
                near
            }
            None => self.narrowed(candidates.iter(), region, far, finite, &hull, tol),
        };
        match near {
            Near::Hider => settled(RegionShadow::Dark),
            Near::List(meets) if meets.is_empty() => settled(RegionShadow::Unoccluded),
            Near::List(meets) => RegionTest {
                shadow: RegionShadow::Partial,
                near: Some(meets),
            },
        }
    }

    /// The primitives of `list` (ascending) that may meet `hull` (the
    /// region's points, then `far`, the source points its rays reach): the
    /// cheap plane-side test first (see `straddles`), then bounding boxes,
    /// then the convex volume of region and source. With `hide` (a source of
    /// finite extent), the first such primitive that hides every point of
    /// `far` from every point of `region` (`hides_all`) ends the scan as
    /// [`Near::Hider`].
    fn narrowed(
        &self,
        list: impl Iterator<Item = u32>,
        region: &[DVec3],
        far: &[DVec3],
        hide: bool,
        hull: &[DVec3],
        tol: f64,
    ) -> Near {
        let occ = self.occluders;
        let touch = occ.tolerance(&[]);
        let b = Bounds3::from_points(hull.iter().copied());
        let bounds = Bounds3 {
            min: b.min - DVec3::splat(tol),
            max: b.max + DVec3::splat(tol),
        };
        let mut volume: Option<ConvexVolume> = None;
        let mut out = Vec::new();
        for i in list {
            let prim = occ.prims.get(i);
            if !(straddles(&prim, hull, touch)
                && bounds.overlaps(&Bounds3::from_points(prim.vertices.iter().copied())))
            {
                continue;
            }
            let volume =
                volume.get_or_insert_with(|| ConvexVolume::from_polygons(region, far, tol));
            if !volume.may_overlap_polygon(prim.vertices, prim.normal, hull) {
                continue;
            }
            if hide && hides_all(&prim, region, far, tol) {
                return Near::Hider;
            }
            out.push(i);
        }
        Near::List(out)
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
    /// list would be longer than 512 entries (`REGION_LIST_MAX`).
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
        let volume = ConvexVolume::from_points(&hull, plan.tol);
        match self.hull_candidates(face, &plan, &hull, &volume, None)? {
            Near::List(out) => (out.len() <= REGION_LIST_MAX).then_some(out),
            Near::Hider => None,
        }
    }

    /// The primitives (ascending) that may shadow receivers of face `face`
    /// (planned as `plan`) inside the convex hull `hull` of receiver points
    /// and the source's points their rays reach: one BVH query with the
    /// plan's own tests ([`may_shadow`]), `volume` being the hull's convex
    /// volume at the plan's tolerance. With `hider` (the receivers' region
    /// and the source points, for a source of finite extent), the walk ends
    /// at the first such primitive that hides every source point from every
    /// region point (`hides_all`), as [`Near::Hider`]. None for a face
    /// without vertices (never planned).
    fn hull_candidates(
        &self,
        face: u32,
        plan: &FaceView<'_>,
        hull: &[DVec3],
        volume: &ConvexVolume,
        hider: Option<(&[DVec3], &[DVec3])>,
    ) -> Option<Near> {
        let occ = self.occluders;
        let f0 = *occ.faces.get(face as usize)?.first()?;
        let mut out = Vec::new();
        let mut hidden = false;
        let ctx = SourceContext::new(occ, &self.source, self.lit_cone);
        occ.try_in_volume(volume, hull, Some(face), |i, prim| {
            if !may_shadow(prim, &ctx, plan.normal, f0, plan.tol, hull) {
                return ControlFlow::Continue(());
            }
            if hider.is_some_and(|(region, far)| hides_all(prim, region, far, plan.tol)) {
                hidden = true;
                return ControlFlow::Break(());
            }
            out.push(i);
            ControlFlow::Continue(())
        });
        if hidden {
            return Some(Near::Hider);
        }
        out.sort_unstable();
        Some(Near::List(out))
    }

    /// [`SourcePlan::visible_part`] at each of `points` (on face `face`,
    /// unit normal `n`), in order and bit for bit, with the points sharing
    /// one region test and one candidate list where that saves work.
    ///
    /// First, one [`SourcePlan::region_test`] over the convex hull of the
    /// points (at least `REGION_SHADOW_MIN_POINTS`, all on a lit face that
    /// sees the whole source) may settle all of them: no occluder meets the
    /// hull of the region and the source (each point sees the source
    /// unoccluded, the same parts its own query finds) or one occluder hides
    /// the source from the whole region (each point's query would find it
    /// dark). Counted as "unoccluded region" and "umbra region". When it
    /// does not, its narrowed list (the primitives that may meet that hull,
    /// which holds every ray from each point to the source) is every point's
    /// candidate list, if it has at most `REGION_LIST_MAX` entries (a
    /// longer one splits the points in halves, each tested against it; see
    /// `settle`); the primitives the list leaves out cast no shadow on the
    /// source from any of the points, which the exact computations skip
    /// anyway, so the answers are the same bit for bit. Points that take no
    /// region test share [`SourcePlan::region_candidates`] where it applies.
    pub fn visible_parts(&self, face: u32, n: DVec3, points: &[DVec3]) -> Vec<VisiblePart> {
        self.seen_parts(face, n, points)
            .into_iter()
            .zip(points)
            .map(|(seen, &p)| seen.into_part(p, n, &self.source))
            .collect()
    }

    /// [`SourcePlan::visible_parts`] before the answers are spelled out as
    /// [`VisiblePart`]s.
    pub(crate) fn seen_parts(&self, face: u32, n: DVec3, points: &[DVec3]) -> Vec<Seen> {
        let Some(plan) = self.shares_region_tests(face, n, points) else {
            let region = self.region_candidates(face, points);
            return points
                .iter()
                .map(|&p| self.seen_in(face, p, n, region.as_deref(), None))
                .collect();
        };
        let at = Receivers {
            face,
            n,
            plan,
            points,
        };
        let mut out: Vec<Seen> = points.iter().map(|_| Seen::Dark).collect();
        let mut idx: Vec<usize> = (0..points.len()).collect();
        self.settle(&at, &mut idx, None, &mut out);
        out
    }

    /// Answers the receivers `at.points[i]` for `i` in `idx` (into
    /// `out[i]`) with one region test over their convex hull, narrowed from
    /// `within`: settled together when it says dark or unoccluded, else
    /// queried one by one with its narrowed list when that has at most
    /// `REGION_LIST_MAX` entries. A longer list (a tile whose hull reaches a
    /// far source through clutter) would send every receiver to the BVH, so
    /// while there are at least `REGION_SPLIT_MIN_POINTS` receivers they are
    /// split in two halves across their longest extent instead, each tested
    /// against the list. The receivers passed `shares_region_tests`, so
    /// their own queries skip its checks.
    fn settle(
        &self,
        at: &Receivers<'_>,
        idx: &mut [usize],
        within: Option<&[u32]>,
        out: &mut [Seen],
    ) {
        let sub: Vec<DVec3> = idx.iter().map(|&i| at.points[i]).collect();
        // Every point lies in the hull of its vertices, and so every ray
        // from a point to the source lies in the hull that `region_test`
        // tests.
        let reach = HULL_STRAIGHT_REL * self.occluders.scale();
        let hull = receivers_hull(&sub, at.plan.normal, reach);
        QueryCounters::bump(&self.counters.region_tests);
        // The hull's vertices are receivers, checked on the face.
        let test = self.region_test_of(at.face, &hull, within, Some(&at.plan));
        if test.shadow != RegionShadow::Partial {
            for &i in idx.iter() {
                out[i] = self.settled(test.shadow);
            }
            return;
        }
        match test.near {
            Some(near) if near.len() > REGION_LIST_MAX && idx.len() >= REGION_SPLIT_MIN_POINTS => {
                let b = Bounds3::from_points(sub.iter().copied());
                let e = b.max - b.min;
                let axis = if e.x >= e.y && e.x >= e.z {
                    0
                } else if e.y >= e.z {
                    1
                } else {
                    2
                };
                // Stable, so ties keep their order: the same halves for any
                // thread count.
                idx.sort_by(|&i, &j| at.points[i][axis].total_cmp(&at.points[j][axis]));
                QueryCounters::bump(&self.counters.region_splits);
                let (lo, hi) = idx.split_at_mut(idx.len() / 2);
                self.settle(at, lo, Some(&near), out);
                self.settle(at, hi, Some(&near), out);
            }
            near => {
                let list = near.filter(|l| l.len() <= REGION_LIST_MAX);
                for &i in idx.iter() {
                    out[i] =
                        self.seen_in(at.face, at.points[i], at.n, list.as_deref(), Some(&at.plan));
                }
            }
        }
    }

    /// A receiver dark or unoccluded, as a region test found (`shadow` is
    /// not `Partial`), counted as settled by it.
    fn settled(&self, shadow: RegionShadow) -> Seen {
        let c = &self.counters;
        QueryCounters::bump(&c.queries);
        if shadow == RegionShadow::Dark {
            QueryCounters::bump(&c.umbra_region);
            Seen::Dark
        } else {
            QueryCounters::bump(&c.unoccluded_region);
            Seen::Unoccluded
        }
    }

    /// The face's plan (with its planned normal) when receivers at `points`
    /// (on face `face`, unit normal `n`) can share region tests: a region
    /// test's answer, when not `Partial`, then holds for each as its own
    /// query would give it. None when they cannot: too few points, another normal than the
    /// planned one, a point off the face, a face that is not lit with
    /// candidates (its queries are cheap already) or does not see the whole
    /// source (`sees_whole_source`).
    fn shares_region_tests(&self, face: u32, n: DVec3, points: &[DVec3]) -> Option<FaceView<'_>> {
        if points.len() < REGION_SHADOW_MIN_POINTS {
            return None;
        }
        let plan = self.face(face)?;
        let ok = matches!(plan.decision, Decision::Lit { .. })
            && !plan.candidates.is_empty()
            && (plan.normal - n).length() <= NORMAL_MATCH
            && self.sees_whole_source(face, &plan)
            && receivers_on_face(self.occluders, face, points, plan.tol);
        ok.then_some(plan)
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
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit square in the plane y = 0 and the same square at y = 1.
    fn two_squares() -> Occluders {
        let square = |y: f64| {
            vec![
                DVec3::new(0.0, y, 0.0),
                DVec3::new(0.0, y, 1.0),
                DVec3::new(1.0, y, 1.0),
                DVec3::new(1.0, y, 0.0),
            ]
        };
        Occluders::new(vec![square(0.0), square(1.0)])
    }

    #[test]
    fn the_on_face_memo_answers_only_for_its_face_and_larger_tolerances() {
        let occ = two_squares();
        // One point 1e-3 m outside the first square's edge x = 1.
        let points = [DVec3::new(0.5, 0.0, 0.5), DVec3::new(1.001, 0.0, 0.5)];
        assert!(receivers_on_face(&occ, 0, &points, 1e-2));
        assert!(receivers_on_face(&occ, 0, &points, 2e-2));
        // A smaller tolerance is asked again, and refused…
        assert!(!receivers_on_face(&occ, 0, &points, 1e-4));
        // …and so is another face.
        assert!(!receivers_on_face(&occ, 1, &points, 1e-2));
        assert!(receivers_on_face(&occ, 0, &points, 1e-2));
        // Other points are asked afresh.
        let off = [DVec3::new(0.5, 0.0, 0.5), DVec3::new(1.1, 0.0, 0.5)];
        assert!(!receivers_on_face(&occ, 0, &off, 1e-2));
        // And so is another set whose face 0 is elsewhere.
        assert!(receivers_on_face(&occ, 0, &points, 1e-2));
        let moved = Occluders::new(vec![vec![
            DVec3::new(5.0, 0.0, 0.0),
            DVec3::new(5.0, 0.0, 1.0),
            DVec3::new(6.0, 0.0, 1.0),
            DVec3::new(6.0, 0.0, 0.0),
        ]]);
        assert!(!receivers_on_face(&moved, 0, &points, 1e-2));
    }

    #[test]
    fn the_hull_memo_answers_only_for_its_points_and_normal() {
        let points = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(0.2, 0.0, 0.2),
        ];
        let up = receivers_hull(&points, DVec3::Y, 0.0);
        assert_eq!(up, scanlux_geom::convex_hull_in_plane(&points, DVec3::Y));
        assert_eq!(up.len(), 3);
        // The other side winds the other way.
        let down = receivers_hull(&points, DVec3::NEG_Y, 0.0);
        assert_eq!(
            down,
            scanlux_geom::convex_hull_in_plane(&points, DVec3::NEG_Y)
        );
        assert_ne!(up, down);
        let moved = [points[0], points[1], points[2], DVec3::new(2.0, 0.0, 2.0)];
        assert_eq!(
            receivers_hull(&moved, DVec3::Y, 0.0),
            scanlux_geom::convex_hull_in_plane(&moved, DVec3::Y)
        );
        // Another reach is asked afresh: the bulge below is 1e-6 m.
        let bulge = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.5, 0.0, -1e-6),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.5, 0.0, 1.0),
        ];
        assert_eq!(receivers_hull(&bulge, DVec3::Y, 1e-9).len(), 4);
        assert_eq!(receivers_hull(&bulge, DVec3::Y, 1e-5).len(), 3);
    }

    /// Distance from `x` outside the convex polygon `poly` (0 inside), in
    /// its plane y = 0, `poly` counter-clockwise seen from +y.
    fn outside_by(x: DVec3, poly: &[DVec3]) -> f64 {
        let k = poly.len();
        (0..k)
            .map(|i| {
                let (a, b) = (poly[i], poly[(i + 1) % k]);
                let out = (b - a).cross(DVec3::Y).normalize();
                out.dot(x - a)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn straightening_drops_only_vertices_within_reach_of_their_chord() {
        // A pixel tile's hull: a square whose sides hold points 1e-15 off
        // the line, as rounding leaves them.
        let corners = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, -1.0),
            DVec3::new(0.0, 0.0, -1.0),
        ];
        let mut ring = Vec::new();
        for i in 0..4 {
            let (a, b) = (corners[i], corners[(i + 1) % 4]);
            let out = (b - a).cross(DVec3::Y).normalize();
            for k in 0..7 {
                let t = f64::from(k) / 7.0;
                let wobble = if k % 2 == 1 { 1e-15 } else { 0.0 };
                ring.push(a + (b - a) * t + out * wobble);
            }
        }
        let hull = scanlux_geom::convex_hull_in_plane(&ring, DVec3::Y);
        assert!(hull.len() > 4, "{}", hull.len());
        let reach = 1e-12;
        let straight = straightened(hull.clone(), reach);
        assert_eq!(straight.len(), 4, "{straight:?}");
        for &p in &ring {
            assert!(outside_by(p, &straight) <= reach, "{p:?}");
        }
        // A round polygon keeps every vertex.
        let octagon: Vec<DVec3> = (0..8)
            .map(|k| {
                let a = std::f64::consts::FRAC_PI_4 * f64::from(k);
                DVec3::new(a.cos(), 0.0, -a.sin())
            })
            .collect();
        let round = scanlux_geom::convex_hull_in_plane(&octagon, DVec3::Y);
        let kept = straightened(round.clone(), reach);
        assert_eq!(kept.len(), 8);
        assert!(round.iter().all(|v| kept.contains(v)));
        // Vertices each close to the chord of its neighbours but bending
        // together (an arc of radius 1 km sampled every millimetre) are not
        // all dropped: every dropped one stays within reach of the chord
        // that replaces it.
        let arc: Vec<DVec3> = (0..200)
            .map(|k| {
                let a = 1e-6 * f64::from(k);
                DVec3::new(1e3 * a.sin(), 0.0, 1e3 * a.cos() - 1e3)
            })
            .chain([DVec3::new(0.1, 0.0, -1.0)])
            .collect();
        // A sliver (a column of pixels on a narrow face): its far ends lie
        // near the line of their neighbours but not near their chord.
        // (One tile's receivers on a partition's 3 cm edge face in the
        // small office, 320 × 240.)
        let sliver: Vec<DVec3> = [
            (5.543153696872139, 1.6016331668818442),
            (5.556190127950688, 1.7740887658140925),
            (5.554036171163611, 1.7455946246222966),
            (5.551874753729449, 1.7170017884461266),
            (5.5475293813325735, 1.6595179729162797),
        ]
        .map(|(x, y)| DVec3::new(x, y, 0.019999999999999574))
        .to_vec();
        let reach = 7.6e-12;
        let thin = straightened(scanlux_geom::convex_hull_in_plane(&sliver, DVec3::Z), reach);
        for &p in &sliver {
            let gap = (0..thin.len())
                .map(|i| {
                    let (a, c) = (thin[i], thin[(i + 1) % thin.len()]);
                    let t = ((p - a).dot(c - a) / (c - a).length_squared()).clamp(0.0, 1.0);
                    (p - (a + (c - a) * t)).length()
                })
                .fold(f64::INFINITY, f64::min);
            assert!(gap <= reach, "{p:?} is {gap} m from {thin:?}");
        }
        let arc_hull = scanlux_geom::convex_hull_in_plane(&arc, DVec3::Y);
        let reach = 1e-8;
        let fewer = straightened(arc_hull.clone(), reach);
        assert!(
            fewer.len() < arc_hull.len() && fewer.len() > 3,
            "{} of {}",
            fewer.len(),
            arc_hull.len()
        );
        for &p in &arc {
            assert!(outside_by(p, &fewer) <= reach * (1.0 + 1e-6), "{p:?}");
        }
    }
}
