//! Exact visible region of an area source: convex subtraction.
//!
//! The shadow that a convex occluder O casts on the source, seen from P, is
//! the set of source points Y whose segment P→Y crosses O: the source
//! clipped by the planes through P and each edge of O (the cone from P over
//! O) and by O's own plane (Y beyond O). All of these are half-spaces, so
//! every step is Sutherland–Hodgman clipping of a convex polygon — no
//! projection to infinity when O passes near P, and shadows of occluders that
//! share an edge split the source along exactly the same plane (the two
//! cross products are exact negations), leaving no cracks.
//!
//! Subtraction keeps a list of disjoint convex pieces (initially the
//! horizon-clipped source). Removing a convex shadow H = ∩ h_k from a piece
//! emits, for each half-space in turn, the part of the remainder outside it
//! and continues with the part inside; what is left at the end lies in H
//! and is dropped. The pieces stay disjoint and convex, keep the source's
//! orientation, and all have sign +1, so Lambert's signed formula summed
//! over them is the illuminance from the visible part.
//!
//! Why not a polygon-boolean crate: `i_overlay` (the best-kept one) snaps
//! f64 input to an integer grid; exact half-space clipping in the source's
//! own 3-D plane needs neither a 2-D projection nor a grid.

use scanlux_geom::{Bounds3, DVec3, polygon};

use crate::primitive::{Primitive, Primitives};
use crate::tolerance::SLIVER_AREA_REL;

/// The visible pieces and how they were found.
#[derive(Clone, Debug, Default)]
pub(crate) struct AreaVisibility {
    /// Disjoint convex pieces, counter-clockwise like the source.
    pub pieces: Vec<Vec<DVec3>>,
    /// True when one occluder alone hid the whole source (umbra).
    pub umbra: bool,
}

/// The part of the source in front of the receiver plane, or None when `p`
/// is not strictly on the lit side of the source or nothing is in front.
pub(crate) fn front_part(p: DVec3, n: DVec3, source: &[DVec3]) -> Option<Vec<DVec3>> {
    let ns = polygon::unit_normal(source)?;
    // The kernel's own convention: no light in or behind the source plane.
    if ns.dot(p - source[0]) <= 0.0 {
        return None;
    }
    let front = polygon::clip_to_front(source, p, n);
    (front.len() >= 3 && polygon::area(&front) > 0.0).then_some(front)
}

/// Half-space `m·(y − q) ≥ 0`.
type HalfSpace = (DVec3, DVec3);

/// The source minus the shadows of the candidate primitives.
pub(crate) fn visible_pieces(
    prims: &Primitives,
    candidates: &[u32],
    p: DVec3,
    front: &[DVec3],
    tol: f64,
) -> AreaVisibility {
    let source_unit = polygon::newell_normal(front).normalize();
    let min_area = SLIVER_AREA_REL * polygon::area(front);
    let pyramid = Pyramid::new(p, front, tol);
    let mut pieces = vec![front.to_vec()];
    let mut cast = Shadow::default();
    let mut negated = Vec::new();
    for &i in candidates {
        let prim = &prims.get(i);
        if pyramid.misses(prim.vertices) || !cast.of(prim, p, front, source_unit, tol, min_area) {
            continue;
        }
        let (spaces, shadow) = (&cast.spaces, &cast.shadow);
        if spaces
            .iter()
            .all(|&(m, q)| front.iter().all(|&v| m.dot(v - q) >= 0.0))
        {
            return AreaVisibility {
                pieces: Vec::new(),
                umbra: true,
            };
        }
        let sb = padded_bounds(shadow, tol);
        let mut next = Vec::with_capacity(pieces.len() + spaces.len());
        for piece in pieces {
            if !sb.overlaps(&Bounds3::from_points(piece.iter().copied())) {
                next.push(piece);
                continue;
            }
            polygon::subtract_convex(
                piece,
                spaces,
                min_area,
                &mut next,
                (&mut cast.distances, &mut negated),
            );
        }
        pieces = next;
        if pieces.is_empty() {
            break;
        }
    }
    AreaVisibility {
        pieces,
        umbra: false,
    }
}

/// The shadow one primitive casts on the source's front part, in buffers
/// reused over the candidates.
#[derive(Default)]
struct Shadow {
    /// The half-spaces whose intersection (in the source's plane) is it.
    spaces: Vec<HalfSpace>,
    /// Its polygon on the front part.
    shadow: Vec<DVec3>,
    clipped: Vec<DVec3>,
    distances: Vec<f64>,
}

impl Shadow {
    /// Fills the buffers with the shadow of `prim` seen from `p` on `front`
    /// (unit normal `ns`); false when it casts none or only a sliver of at
    /// most `min_area` m².
    fn of(
        &mut self,
        prim: &Primitive<'_>,
        p: DVec3,
        front: &[DVec3],
        ns: DVec3,
        tol: f64,
        min_area: f64,
    ) -> bool {
        if !shadow_half_spaces(prim, p, front, ns, tol, &mut self.spaces) {
            return false;
        }
        self.shadow.clear();
        self.shadow.extend_from_slice(front);
        for &(m, q) in &self.spaces {
            self.distances.clear();
            self.distances
                .extend(self.shadow.iter().map(|&v| m.dot(v - q)));
            polygon::clip_by_distances_into(&self.shadow, &self.distances, &mut self.clipped);
            std::mem::swap(&mut self.shadow, &mut self.clipped);
            if self.shadow.len() < 3 {
                return false;
            }
        }
        polygon::area(&self.shadow) > min_area
    }
}

/// The side planes of the pyramid from P over the source's front part, as
/// inward half-spaces `m·(y − P) ≥ 0` with a margin of `tol` metres: a
/// primitive with every vertex beyond one of them by more than the margin
/// casts no shadow on the front part (every segment from P to the source
/// stays inside the pyramid, and the part of the cone from P over the
/// primitive that lies beyond the primitive stays at least `tol` outside).
/// Tested before [`shadow_half_spaces`] because most candidates of a shared
/// list are of this kind and the test costs one dot product per vertex and
/// side, against a cross product and a pass over the source per edge there.
/// The margin is far above the rounding of either computation (≈ 1e-16 of
/// the coordinates against `tol`'s 1e-9), so a primitive left out here is
/// one whose shadow comes out empty, and the result is the same to the bit.
struct Pyramid {
    apex: DVec3,
    /// (inward normal, margin `tol·|normal|`) per side of the front part.
    sides: Vec<(DVec3, f64)>,
}

impl Pyramid {
    fn new(apex: DVec3, front: &[DVec3], tol: f64) -> Self {
        let inside = polygon::centroid(front) - apex;
        let k = front.len();
        let sides = (0..k)
            .filter_map(|j| {
                let m = (front[j] - apex).cross(front[(j + 1) % k] - apex);
                let s = m.dot(inside);
                // A side seen edge-on from P orients nothing: not used.
                (s != 0.0).then(|| {
                    let m = if s > 0.0 { m } else { -m };
                    (m, tol * m.length())
                })
            })
            .collect();
        Self { apex, sides }
    }

    /// True when every vertex lies more than the margin outside one side.
    fn misses(&self, vertices: &[DVec3]) -> bool {
        self.sides
            .iter()
            .any(|&(m, margin)| vertices.iter().all(|&v| m.dot(v - self.apex) < -margin))
    }
}

/// Fills `out` with the half-spaces whose intersection, within the source's
/// plane, is the shadow of `prim`; false when it casts none on `front`: P in
/// its plane, the primitive not between P and the source plane (unit normal
/// `ns`), or one half-space with the whole of `front` strictly outside (the
/// clip would come out empty; checked as each is made, so most primitives
/// beside the pyramid from P stop after one or two).
fn shadow_half_spaces(
    prim: &Primitive<'_>,
    p: DVec3,
    front: &[DVec3],
    ns: DVec3,
    tol: f64,
    out: &mut Vec<HalfSpace>,
) -> bool {
    out.clear();
    let dp = prim.distance(p);
    if dp.abs() <= tol {
        return false; // receiver in the occluder's plane: seen edge-on
    }
    // Nothing of the primitive strictly on P's side of the source plane.
    if prim.vertices.iter().all(|&v| ns.dot(v - front[0]) <= tol) {
        return false;
    }
    let v = &prim.vertices;
    let k = v.len();
    let inside = polygon::centroid(v) - p;
    for i in 0..k {
        let m = (v[i] - p).cross(v[(i + 1) % k] - p);
        let s = m.dot(inside);
        if s == 0.0 {
            return false; // degenerate cone (P on an edge's line within the plane)
        }
        let space = (if s > 0.0 { m } else { -m }, p);
        if outside(front, space) {
            return false;
        }
        out.push(space);
    }
    // Beyond the occluder: the side of its plane away from P.
    let away = if dp > 0.0 { -prim.normal } else { prim.normal };
    let space = (away, v[0]);
    if outside(front, space) {
        return false;
    }
    out.push(space);
    true
}

/// True when every vertex of `poly` is strictly outside the half-space.
fn outside(poly: &[DVec3], (m, q): HalfSpace) -> bool {
    poly.iter().all(|&v| m.dot(v - q) < 0.0)
}

/// Sutherland–Hodgman: the part of the convex polygon with `m·(y − q) ≥ 0`.
fn padded_bounds(poly: &[DVec3], pad: f64) -> Bounds3 {
    let b = Bounds3::from_points(poly.iter().copied());
    Bounds3 {
        min: b.min - DVec3::splat(pad),
        max: b.max + DVec3::splat(pad),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v3() -> impl Strategy<Value = DVec3> {
        (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
    }

    /// The coincidence tolerance of a query in the ±2 m box (scale 2 m).
    const TOL: f64 = crate::tolerance::COINCIDENCE_REL * 2.0;

    /// A horizontal rectangular source at height 2 m facing down, seen from
    /// `p` below it by a receiver facing up: its front part.
    fn front_seen_from(p: DVec3, (w, d): (f64, f64)) -> Option<Vec<DVec3>> {
        let source = [
            DVec3::new(-w, -d, 2.0),
            DVec3::new(-w, d, 2.0),
            DVec3::new(w, d, 2.0),
            DVec3::new(w, -d, 2.0),
        ];
        front_part(p, DVec3::Z, &source)
    }

    /// What the loop in `visible_pieces` asks of one primitive, with the
    /// pyramid test first: a primitive it leaves out must cast no shadow.
    fn check_left_out_casts_nothing(p: DVec3, front: &[DVec3], vertices: &[DVec3]) {
        let Some(normal) = polygon::unit_normal(vertices) else {
            return;
        };
        let prim = Primitive {
            vertices,
            normal,
            face: 0,
        };
        if Pyramid::new(p, front, TOL).misses(vertices) {
            let ns = polygon::newell_normal(front).normalize();
            let min_area = SLIVER_AREA_REL * polygon::area(front);
            let mut shadow = Shadow::default();
            assert!(
                !shadow.of(&prim, p, front, ns, TOL, min_area),
                "left out but casts {:?}",
                shadow.shadow
            );
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4000))]

        /// Random triangles between a receiver and a source.
        #[test]
        fn pyramid_test_leaves_out_only_primitives_that_cast_no_shadow(
            p in v3(), size in (0.05..1.5f64, 0.05..1.5f64), t in [v3(), v3(), v3()],
        ) {
            if let Some(front) = front_seen_from(p, size) {
                check_left_out_casts_nothing(p, &front, &t);
            }
        }

        /// Triangles whose vertices are within 4 tolerances of one side of
        /// the pyramid, on either side of it (where the margin decides),
        /// between P and past the source and beyond the side's ends: those
        /// wholly more than a tolerance outside are always left out, and
        /// whatever is left out casts no shadow.
        #[test]
        fn pyramid_test_is_exact_at_its_margin(
            p in v3(), size in (0.05..1.5f64, 0.05..1.5f64),
            side in 0usize..4,
            depth in [0.05..1.5f64, 0.05..1.5f64, 0.05..1.5f64],
            along in [-0.5..1.5f64, -0.5..1.5f64, -0.5..1.5f64],
            beyond in [-4.0..4.0f64, -4.0..4.0f64, -4.0..4.0f64],
        ) {
            let Some(front) = front_seen_from(p, size) else {
                return Ok(());
            };
            let pyramid = Pyramid::new(p, &front, TOL);
            let j = side % front.len();
            let (f0, f1) = (front[j], front[(j + 1) % front.len()]);
            let Some(&(m, _)) = pyramid.sides.iter().find(|&&(m, _)| {
                m.dot(f0 - p).abs() <= 1e-12 && m.dot(f1 - p).abs() <= 1e-12
            }) else {
                return Ok(());
            };
            let out = -m.normalize();
            let t: Vec<DVec3> = (0..3)
                .map(|k| {
                    let on_side = f0 + (f1 - f0) * along[k];
                    p + (on_side - p) * depth[k] + out * (beyond[k] * TOL)
                })
                .collect();
            if beyond.iter().all(|&x| x >= 1.01) {
                prop_assert!(pyramid.misses(&t));
            }
            check_left_out_casts_nothing(p, &front, &t);
        }
    }
}
