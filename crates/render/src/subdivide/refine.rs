//! The refinement of one face: its fan triangles split 1→4 until the
//! sample tests (edge midpoints, centroid, kink crossings) pass, the shadow
//! classification per light settles, or the triangle is small on screen.

use rustc_hash::FxHashMap;
use scanlux_geom::DVec3;
use scanlux_visibility::{RegionShadow, RegionTest};

use super::{FaceWork, Shadows, SubdivParams, mid};
use crate::kink::KinkIndex;

/// The refinement test asks for this fraction of the tolerance at its sample
/// points, because linear interpolation's error peaks between them (for a
/// locally quadratic field, up to 4/3 of the largest midpoint error; kinks
/// such as penumbra boundaries can peak higher). 0.5 let the measured error
/// reach 1.06 × tolerance on the bench room at 640×480; 0.4 keeps it below.
pub const REFINE_SAFETY: f64 = 0.4;

/// A key angle of a table whose bend moves the illuminance by at most this
/// share of the refinement allowance anywhere on a triangle (bend / r²,
/// [`Kink::Cone`]) is left to the sample points, as the smooth curves and
/// C–γ tables are, instead of being tested where it crosses the triangle.
///
/// Reason: the kink probes exist for corners the four samples can step
/// over (a downlight's 10° keys bend by hundreds of cd). A densely tabulated
/// smooth curve (issue 16: 18,001 keys every 0.01°) has corners of 1e-6 cd
/// whose sum is its curvature, which the samples see; probing each made
/// refinement cost linear in the key count. A tenth keeps a lone corner's
/// own error an order below what the test flags.
///
/// [`Kink::Cone`]: crate::kink::Kink::Cone
pub const SMOOTH_BEND_SHARE: f64 = 0.1;

/// A triangle straddles a plane when its vertices lie farther than this
/// (relative to the triangle's longest edge) on both sides.
pub const STRADDLE_REL: f64 = 1e-9;

/// A triangle that may hold a shadow boundary is split until its longest
/// edge spans at most this many pixels on screen, then shaded exactly per
/// pixel. Splitting further costs classification, vertices and raster set-up
/// and only pays where the pieces come out unshadowed (hard edges of point
/// sources); in a penumbra every piece stays shadowed. Measured on the
/// shipped room at 640×480, tolerance 0.01 (`scanlux bench`, one thread):
/// 8 px gave 67.8k vertices and 1.27M evaluations, 32 px 36.5k and 1.17M,
/// 64 px no fewer evaluations; the error is the same (exact either way). In
/// the offices nearly every floor and desk triangle is partial for one of
/// the many lights, and splitting them below 128 px cost more than it saved:
/// medium office at 640×480, 32 → 128 px, subdivision 6.3 → 4.0 s and the
/// frame 13.4 → 11.4 s (276k → 284k pixels shaded exactly); small office
/// 2.24 → 1.75 s; the room within noise (0.65 → 0.59 s).
pub const PARTIAL_STOP_PIXELS: f64 = 128.0;

/// A triangle covering at most this many pixels on screen (estimated at
/// its vertex nearest to the eye) is shaded exactly per pixel as it is: no
/// shadow classification per light, no samples, no further splits.
///
/// Reason: interpolating needs its three vertices, three edge midpoints and
/// the centroid evaluated plus one shadow classification per light, more
/// than exact shading of a few pixels costs; and refinement that follows a
/// field's jumps would otherwise split to the depth limit. Measured
/// (release, this machine) when the subdivision still saw the indirect
/// light, which steps at the radiosity elements' edges (until 2026-12-22):
/// Fig 7.6 with interreflection at 160×120, 20,059 → 5,333 vertices and
/// 23.7 → 6.5 s (exact mode 5.2 s). Larger thresholds were
/// faster still (with [`PARTIAL_STOP_PIXELS`] at 128, `scanlux bench` at
/// 640×480, tolerance 0.01, Gouraud against exact 8 → 32 px: Fig 7.6 0.92 →
/// 1.17×, room 0.87 → 1.14×, small office 0.85 → 0.94×, medium office 0.88
/// → 0.98×) but at 320×240 and tolerance 0.002 left under a tenth of the
/// room interpolated: the tests of interpolation error would then need
/// 640×480 frames (CI time) to test anything. Left at 8 px.
pub const SMALL_ON_SCREEN_PIXELS: f64 = 8.0;

/// A light's narrowed list over a triangle ([`RegionTest::near`]), if any.
type Near = Option<Vec<u32>>;

struct Refiner<'a, const N: usize, F, S> {
    face: usize,
    params: &'a SubdivParams,
    kinks: &'a KinkIndex<'a>,
    eval: &'a F,
    shadows: &'a Shadows<'a, S>,
    work: FaceWork<N>,
}

impl<const N: usize, F, S> Refiner<'_, N, F, S>
where
    F: Fn(usize, DVec3, &[RegionShadow]) -> [f64; N],
    S: Fn(usize, u32, &[DVec3; 3], Option<&[u32]>) -> RegionTest,
{
    fn value(&mut self, p: DVec3, known: &[RegionShadow]) -> [f64; N] {
        self.work.value_with(self.face, self.eval, p, known)
    }

    fn error_exceeds(&self, exact: &[f64; N], interp: &[f64; N]) -> bool {
        let limit = REFINE_SAFETY * self.params.tolerance;
        (0..N).any(|c| {
            let scale = exact[c].abs().max(self.params.floor);
            (exact[c] - interp[c]).abs() > limit * scale
        })
    }

    /// An uncached evaluation at a test point.
    fn probe(&mut self, p: DVec3, known: &[RegionShadow]) -> [f64; N] {
        self.work.evaluations += 1;
        (self.eval)(self.face, p, known)
    }

    /// Whether interpolation misses the exact value where a kink surface
    /// crosses the triangle: at the two edge crossings and between them.
    fn kink_error(
        &mut self,
        t: [DVec3; 3],
        v: [[f64; N]; 3],
        eps: f64,
        known: &[RegionShadow],
    ) -> bool {
        let mut candidates = Vec::new();
        // The smallest error the test can flag anywhere on the triangle.
        let allowance = REFINE_SAFETY * self.params.tolerance * self.params.floor;
        self.kinks
            .candidates(&t, SMOOTH_BEND_SHARE * allowance, &mut candidates);
        for k in candidates {
            let kink = self.kinks.kinks[k];
            let d = t.map(|p| kink.side(p));
            if !(d.iter().any(|&x| x > eps) && d.iter().any(|&x| x < -eps)) {
                continue;
            }
            let mut crossings: Vec<(DVec3, [f64; N])> = Vec::with_capacity(2);
            for (i, j) in [(0, 1), (1, 2), (2, 0)] {
                if (d[i] > eps && d[j] < -eps) || (d[i] < -eps && d[j] > eps) {
                    let s = kink.crossing(t[i], t[j], d[i], d[j]);
                    let x = t[i] + s * (t[j] - t[i]);
                    let vx = std::array::from_fn(|c| v[i][c] + s * (v[j][c] - v[i][c]));
                    crossings.push((x, vx));
                }
            }
            if crossings.len() == 2 {
                let (x0, v0) = crossings[0];
                let (x1, v1) = crossings[1];
                crossings.push((mid(x0, x1), std::array::from_fn(|c| 0.5 * (v0[c] + v1[c]))));
            }
            for (x, vx) in crossings {
                let exact = self.probe(x, known);
                if self.error_exceeds(&exact, &vx) {
                    return true;
                }
            }
        }
        false
    }

    /// Splits 1→4; `known` holds for `t` and so for its parts (which can
    /// only narrow a `Partial`), and `near[l]`, when there, is light `l`'s
    /// narrowed list over `t` (see [`RegionTest::near`]), which holds every
    /// primitive that may shadow a part.
    fn split(&mut self, t: [DVec3; 3], depth: u32, known: &[RegionShadow], near: &[Near]) {
        let [a, b, c] = t;
        let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
        self.refine([a, ab, ca], depth + 1, known, near);
        self.refine([ab, b, bc], depth + 1, known, near);
        self.refine([ca, bc, c], depth + 1, known, near);
        self.refine([ab, bc, ca], depth + 1, known, near);
    }

    fn refine(&mut self, t: [DVec3; 3], depth: u32, known: &[RegionShadow], near: &[Near]) {
        let [a, b, c] = t;
        let longest = (b - a).length().max((c - b).length()).max((a - c).length());
        let can_split = depth < self.params.max_depth;
        if let Some(f) = self.params.footprint {
            let area = 0.5 * (b - a).cross(c - a).length();
            if f.area_pixels(&t, area) <= SMALL_ON_SCREEN_PIXELS {
                self.work.small_leaves += 1;
                self.work.leaves.push((t, true, known.into()));
                return;
            }
        }
        if longest > self.params.min_edge && can_split {
            self.split(t, depth, known, near);
            return;
        }
        let face = self.face;
        let classify = self.shadows.classify;
        let mut shadowed = false;
        // Filled (one entry per light) on the first narrowed list.
        let mut narrowed: Vec<Near> = Vec::new();
        let known: Box<[RegionShadow]> = known
            .iter()
            .enumerate()
            .map(|(l, &k)| {
                if k != RegionShadow::Partial {
                    return k;
                }
                self.work.shadow_tests += 1;
                let within = near.get(l).and_then(|n| n.as_deref());
                let now = classify(face, l as u32, &t, within);
                shadowed |= now.shadow == RegionShadow::Partial;
                if now.near.is_some() {
                    narrowed.resize(known.len(), None);
                    narrowed[l] = now.near;
                }
                now.shadow
            })
            .collect();
        if shadowed {
            let on_screen = self
                .params
                .footprint
                .map_or(f64::INFINITY, |f| f.pixels(&t, longest));
            if can_split && on_screen > PARTIAL_STOP_PIXELS {
                self.split(t, depth, &known, &narrowed);
            } else {
                self.work.shadowed_leaves += 1;
                self.work.leaves.push((t, true, known));
            }
            return;
        }
        let needs = {
            let (va, vb, vc) = (
                self.value(a, &known),
                self.value(b, &known),
                self.value(c, &known),
            );
            let mut bad = false;
            for (p, q, vp, vq) in [(a, b, va, vb), (b, c, vb, vc), (c, a, vc, va)] {
                let exact = self.value(mid(p, q), &known);
                let interp = std::array::from_fn(|k| 0.5 * (vp[k] + vq[k]));
                bad |= self.error_exceeds(&exact, &interp);
            }
            if !bad {
                // The centroid is only a test point: evaluate without caching.
                let g = (a + b + c) / 3.0;
                let exact = self.probe(g, &known);
                let interp = std::array::from_fn(|k| (va[k] + vb[k] + vc[k]) / 3.0);
                bad = self.error_exceeds(&exact, &interp);
            }
            if !bad {
                bad = self.kink_error(t, [va, vb, vc], STRADDLE_REL * longest, &known);
            }
            bad
        };
        if needs && can_split {
            self.split(t, depth, &known, &narrowed);
        } else {
            // `needs` here: at the depth limit and still off, too steep to
            // follow.
            self.work.leaves.push((t, needs, known));
        }
    }
}

/// Fans a convex polygon from its first vertex, dropping zero-area triangles.
fn fan(poly: &[DVec3]) -> Vec<[DVec3; 3]> {
    (1..poly.len().saturating_sub(1))
        .map(|i| [poly[0], poly[i], poly[i + 1]])
        .filter(|t| (t[1] - t[0]).cross(t[2] - t[0]).length_squared() > 0.0)
        .collect()
}

/// Refines face `face` (polygon `poly`) from its fan, with nothing known
/// about any light (`unknown`) at the start.
pub(super) fn refine_face<const N: usize, F, S>(
    face: usize,
    poly: &[DVec3],
    params: &SubdivParams,
    kinks: &KinkIndex<'_>,
    eval: &F,
    shadows: &Shadows<'_, S>,
    unknown: &[RegionShadow],
) -> FaceWork<N>
where
    F: Fn(usize, DVec3, &[RegionShadow]) -> [f64; N],
    S: Fn(usize, u32, &[DVec3; 3], Option<&[u32]>) -> RegionTest,
{
    let mut r = Refiner {
        face,
        params,
        kinks,
        eval,
        shadows,
        work: FaceWork {
            leaves: Vec::new(),
            cache: FxHashMap::default(),
            evaluations: 0,
            shadow_tests: 0,
            shadowed_leaves: 0,
            small_leaves: 0,
        },
    };
    for t in fan(poly) {
        r.refine(t, 0, unknown, &[]);
    }
    r.work
}
