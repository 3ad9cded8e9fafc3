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
//! Every candidate's shadow on the whole source is found first, and the
//! shadows are subtracted largest first (ties in candidate order). The
//! visible region does not depend on the order, but its cutting does: a
//! small shadow taken first cuts the source along its edges, and every piece
//! of that grid is cut again by the shadows around it, where a large one
//! taken first leaves little for the small ones to reach. (Coplanar pieces
//! of a split face, or the triangles of a mesh, each cast a shadow; measured
//! on the small office with every face split 64×, 640×480 exact, one thread:
//! 58.5 s in candidate order, 18.8 s largest first.)
//!
//! Why not a polygon-boolean crate: `i_overlay` (the best-kept one) snaps
//! f64 input to an integer grid; exact half-space clipping in the source's
//! own 3-D plane needs neither a 2-D projection nor a grid.

use std::borrow::Cow;
use std::cell::RefCell;

use scanlux_geom::polygon::{PieceSink, SubtractScratch};
use scanlux_geom::{Bounds3, DVec3, polygon};

use crate::primitive::{Primitive, Primitives};
use crate::tolerance::SLIVER_AREA_REL;

/// The visible pieces and how they were found.
#[derive(Clone, Debug, Default)]
pub(crate) struct AreaVisibility {
    /// Disjoint convex pieces, counter-clockwise like the source; empty
    /// when `unshadowed` (see [`AreaVisibility::into_pieces`]).
    pub pieces: Vec<Vec<DVec3>>,
    /// True when one occluder alone hid the whole source (umbra).
    pub umbra: bool,
    /// True when no candidate cast a shadow on the front part: it is seen
    /// whole, as the one piece `front` (not copied into `pieces`).
    pub unshadowed: bool,
}

impl AreaVisibility {
    /// The visible pieces, given the `front` part the query was asked for.
    pub(crate) fn into_pieces(self, front: &[DVec3]) -> Vec<Vec<DVec3>> {
        if self.unshadowed {
            vec![front.to_vec()]
        } else {
            self.pieces
        }
    }
}

/// The part of the source in front of the receiver plane, or None when `p`
/// is not strictly on the lit side of the source or nothing is in front.
/// Borrowed when the plane clips nothing away: then it is the source, the
/// vertices `polygon::clip_to_front` would copy.
pub(crate) fn front_part(p: DVec3, n: DVec3, source: &[DVec3]) -> Option<Cow<'_, [DVec3]>> {
    let ns = polygon::unit_normal(source)?;
    // The kernel's own convention: no light in or behind the source plane.
    if ns.dot(p - source[0]) <= 0.0 {
        return None;
    }
    let front = if source.iter().all(|&v| n.dot(v - p) >= 0.0) {
        Cow::Borrowed(source)
    } else {
        Cow::Owned(polygon::clip_to_front(source, p, n))
    };
    (front.len() >= 3 && polygon::area(&front) > 0.0).then_some(front)
}

/// Half-space `m·(y − q) ≥ 0`.
type HalfSpace = (DVec3, DVec3);

/// Buffers of one thread's area queries: they grow to the largest query and
/// stay, so a query allocates only its answer.
#[derive(Default)]
struct Buffers {
    pieces: Pieces,
    spaces: Vec<HalfSpace>,
    shadow: Vec<DVec3>,
    clipped: Vec<DVec3>,
    distances: Vec<f64>,
    subtract: SubtractScratch,
    /// Every casting primitive's half-spaces, one after another.
    casting: Vec<HalfSpace>,
    /// Per casting primitive: its range of `casting` and its shadow's
    /// padded box.
    shadows: Vec<(usize, usize, Bounds3)>,
    /// (shadow area, index into `shadows`), put in subtraction order.
    order: Vec<(f64, usize)>,
}

thread_local! {
    static BUFFERS: RefCell<Buffers> = RefCell::default();
}

/// The source minus the shadows of the candidate primitives.
pub(crate) fn visible_pieces(
    prims: &Primitives,
    candidates: &[u32],
    p: DVec3,
    front: &[DVec3],
    tol: f64,
) -> AreaVisibility {
    BUFFERS.with(|buffers| match buffers.try_borrow_mut() {
        Ok(mut b) => visible_pieces_in(&mut b, prims, candidates, p, front, tol),
        // Not reached (a query does not start another), but a fresh set
        // gives the same answer.
        Err(_) => visible_pieces_in(&mut Buffers::default(), prims, candidates, p, front, tol),
    })
}

fn visible_pieces_in(
    b: &mut Buffers,
    prims: &Primitives,
    candidates: &[u32],
    p: DVec3,
    front: &[DVec3],
    tol: f64,
) -> AreaVisibility {
    let source_unit = polygon::newell_normal(front).normalize();
    let min_area = SLIVER_AREA_REL * polygon::area(front);
    let Buffers {
        pieces,
        spaces,
        shadow,
        clipped,
        distances,
        subtract,
        casting,
        shadows,
        order,
    } = b;
    casting.clear();
    shadows.clear();
    order.clear();
    for &i in candidates {
        let prim = &prims.get(i);
        let centroid = prims.centroid(i);
        if !shadow_half_spaces(prim, centroid, p, front, source_unit, tol, spaces) {
            continue;
        }
        // The shadow on the whole source; skip occluders that cast none.
        shadow.clear();
        shadow.extend_from_slice(front);
        for &(m, q) in spaces.iter() {
            distances.clear();
            distances.extend(shadow.iter().map(|&v| m.dot(v - q)));
            polygon::clip_by_distances_into(shadow, distances, clipped);
            std::mem::swap(shadow, clipped);
            if shadow.len() < 3 {
                break;
            }
        }
        if shadow.len() < 3 {
            continue;
        }
        let area = polygon::area(shadow);
        if area <= min_area {
            continue;
        }
        if spaces
            .iter()
            .all(|&(m, q)| front.iter().all(|&v| m.dot(v - q) >= 0.0))
        {
            return AreaVisibility {
                pieces: Vec::new(),
                umbra: true,
                unshadowed: false,
            };
        }
        let start = casting.len();
        casting.extend_from_slice(spaces);
        order.push((area, shadows.len()));
        shadows.push((start, casting.len(), padded_bounds(shadow, tol)));
    }
    if order.is_empty() {
        return AreaVisibility {
            pieces: Vec::new(),
            umbra: false,
            unshadowed: true,
        };
    }
    // Largest shadows first: they remove most of the source while it is
    // still one piece, so smaller ones find fewer pieces to cut. Ties keep
    // the candidates' order (a total order: the same pieces on any thread).
    order.sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    pieces.clear();
    pieces.add(front);
    for &(_, k) in order.iter() {
        let (start, end, sb) = shadows[k];
        let spaces = &casting[start..end];
        pieces.subtract(&sb, |piece, out| {
            polygon::subtract_convex(piece, spaces, min_area, out, subtract);
        });
        if pieces.is_empty() {
            break;
        }
    }
    AreaVisibility {
        pieces: pieces.to_vecs(),
        umbra: false,
        unshadowed: false,
    }
}

/// Disjoint convex pieces stored flat, so that the subtraction's many
/// short-lived pieces cost no allocation each and a piece a shadow misses
/// is not copied: each piece is a range of `vertices` with its bounding
/// box, and the pieces a subtraction makes are appended (the vertices of
/// pieces it removed stay behind until the query ends).
#[derive(Default)]
struct Pieces {
    vertices: Vec<DVec3>,
    /// (start, end, bounds) of each piece, in order.
    ranges: Vec<(usize, usize, Bounds3)>,
    /// The ranges being made by [`Pieces::subtract`].
    next: Vec<(usize, usize, Bounds3)>,
    /// The piece being cut, copied out of `vertices` (which the cut
    /// appends to).
    cutting: Vec<DVec3>,
    /// Where [`Pieces::compact`] gathers the live vertices.
    spare: Vec<DVec3>,
}

/// The vertices of removed pieces are dropped ([`Pieces::compact`]) once
/// they outnumber the live ones by this factor…
const DEAD_VERTICES_FACTOR: usize = 2;
/// …and there are at least this many of them: a query keeps at most
/// 3 × its live vertices plus 4096 (96 KiB), however many shadows cut its
/// pieces, while the common query (a few dozen pieces) never compacts.
const DEAD_VERTICES_MIN: usize = 4096;

/// [`Pieces`] taking the pieces a subtraction makes.
struct Appender<'a> {
    vertices: &'a mut Vec<DVec3>,
    ranges: &'a mut Vec<(usize, usize, Bounds3)>,
}

impl PieceSink for Appender<'_> {
    fn add(&mut self, piece: &[DVec3]) {
        let start = self.vertices.len();
        self.vertices.extend_from_slice(piece);
        let bounds = Bounds3::from_points(piece.iter().copied());
        self.ranges.push((start, self.vertices.len(), bounds));
    }
}

impl Pieces {
    fn add(&mut self, piece: &[DVec3]) {
        Appender {
            vertices: &mut self.vertices,
            ranges: &mut self.ranges,
        }
        .add(piece);
    }

    fn clear(&mut self) {
        self.vertices.clear();
        self.ranges.clear();
    }

    fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }

    /// Replaces every piece whose box meets `shadow` (a padded box) by what
    /// `cut(piece, out)` adds to `out`, keeping the order of the pieces.
    fn subtract(&mut self, shadow: &Bounds3, mut cut: impl FnMut(&[DVec3], &mut Appender<'_>)) {
        self.next.clear();
        for &(start, end, bounds) in &self.ranges {
            if !shadow.overlaps(&bounds) {
                self.next.push((start, end, bounds));
                continue;
            }
            self.cutting.clear();
            self.cutting.extend_from_slice(&self.vertices[start..end]);
            cut(
                &self.cutting,
                &mut Appender {
                    vertices: &mut self.vertices,
                    ranges: &mut self.next,
                },
            );
        }
        std::mem::swap(&mut self.ranges, &mut self.next);
        let live: usize = self.ranges.iter().map(|&(start, end, _)| end - start).sum();
        let dead = self.vertices.len() - live;
        if dead > DEAD_VERTICES_FACTOR * live && dead >= DEAD_VERTICES_MIN {
            self.compact();
        }
    }

    /// Moves the live pieces' vertices to a fresh buffer, in order (the
    /// same vertices, so the same answer).
    fn compact(&mut self) {
        self.spare.clear();
        for range in &mut self.ranges {
            let start = self.spare.len();
            self.spare
                .extend_from_slice(&self.vertices[range.0..range.1]);
            (range.0, range.1) = (start, self.spare.len());
        }
        std::mem::swap(&mut self.vertices, &mut self.spare);
    }

    /// The pieces, one vector each, in order.
    fn to_vecs(&self) -> Vec<Vec<DVec3>> {
        let mut out = Vec::with_capacity(self.ranges.len());
        out.extend(
            self.ranges
                .iter()
                .map(|&(start, end, _)| self.vertices[start..end].to_vec()),
        );
        out
    }
}

/// Fills `out` with the half-spaces whose intersection, within the source's
/// plane, is the shadow of `prim`; false when it casts none on `front`: P in
/// its plane, the primitive not between P and the source plane (unit normal
/// `ns`), or one half-space with the whole of `front` strictly outside (the
/// clip would come out empty; checked as each is made, so most primitives
/// beside the pyramid from P stop after one or two). `centroid` is the
/// primitive's vertex average, a point inside it that orients the cone.
fn shadow_half_spaces(
    prim: &Primitive<'_>,
    centroid: DVec3,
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
    let inside = centroid - p;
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

    /// The half-spaces (inward normals) of the box [x0, x1] × [y0, y1], and
    /// its bounds.
    fn strip(x0: f64, x1: f64, y0: f64, y1: f64) -> (Vec<HalfSpace>, Bounds3) {
        let (lo, hi) = (DVec3::new(x0, y0, 0.0), DVec3::new(x1, y1, 0.0));
        let spaces = vec![
            (DVec3::X, lo),
            (DVec3::Y, lo),
            (-DVec3::X, hi),
            (-DVec3::Y, hi),
        ];
        (spaces, Bounds3::from_points([lo, hi]))
    }

    /// The rectangle [x0, x1] × [y0, y1] at height z.
    fn rect(x0: f64, x1: f64, y0: f64, y1: f64, z: f64) -> [DVec3; 4] {
        [
            DVec3::new(x0, y0, z),
            DVec3::new(x1, y0, z),
            DVec3::new(x1, y1, z),
            DVec3::new(x0, y1, z),
        ]
    }

    #[test]
    fn a_small_shadow_inside_a_large_one_does_not_cut_what_stays_visible() {
        // Seen from the origin, occluders at z = 1 cast twice their size on
        // the unit-square source at z = 2 (wound to face the origin). The
        // large plate hides all but the band y > 0.9; the small square's
        // shadow lies inside the plate's. Subtracted first, the small one
        // would cut the source into four, and the plate would leave three
        // pieces of the band; the largest first leaves the band whole.
        /// The coincidence tolerance of a scene of unit size (metres).
        const TOL: f64 = 1e-9;
        /// A band of 0.1 m² cut from exact binary fractions, to rounding.
        const AREA_ROUNDING: f64 = 1e-12;
        let mut source = rect(0.0, 1.0, 0.0, 1.0, 2.0);
        source.reverse();
        let mut prims = Primitives::default();
        prims.push(&rect(0.2, 0.3, 0.2, 0.3, 1.0), 0);
        prims.push(&rect(-0.1, 0.6, -0.1, 0.45, 1.0), 1);
        let seen = visible_pieces(&prims, &[0, 1], DVec3::ZERO, &source, TOL);
        assert!(!seen.umbra);
        assert_eq!(seen.pieces.len(), 1, "{:?}", seen.pieces);
        let area = polygon::area(&seen.pieces[0]);
        assert!((area - 0.1).abs() < AREA_ROUNDING, "band area {area}");
    }

    #[test]
    fn flat_pieces_match_one_vector_per_piece_and_stay_compact() {
        let square = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        let mut pieces = Pieces::default();
        pieces.add(&square);
        let mut reference: Vec<Vec<DVec3>> = vec![square.to_vec()];
        let mut scratch = SubtractScratch::default();
        let mut compacted = false;
        // 30 vertical and 30 horizontal strips cut a 31 × 31 grid; then the
        // vertical ones again, twice: every piece beside a strip is cut
        // (and added whole) once more, so most stored vertices die.
        let at = |i: usize| (i % 30) as f64 / 30.0 + 0.01;
        let cuts = (0..60).chain(0..30).chain(0..30).map(|k| {
            if k < 30 {
                strip(at(k), at(k) + 0.005, -1.0, 2.0)
            } else {
                strip(-1.0, 2.0, at(k), at(k) + 0.005)
            }
        });
        for (k, (spaces, b)) in cuts.enumerate() {
            let before = pieces.vertices.len();
            pieces.subtract(&b, |piece, out| {
                polygon::subtract_convex(piece, &spaces, 0.0, out, &mut scratch);
            });
            compacted |= pieces.vertices.len() < before;
            let mut next = Vec::new();
            for piece in reference {
                if !b.overlaps(&Bounds3::from_points(piece.iter().copied())) {
                    next.push(piece);
                    continue;
                }
                polygon::subtract_convex(&piece, &spaces, 0.0, &mut next, &mut scratch);
            }
            reference = next;
            assert_eq!(pieces.to_vecs(), reference, "after cut {k}");
            let live: usize = reference.iter().map(Vec::len).sum();
            assert!(
                pieces.vertices.len() <= 3 * live + DEAD_VERTICES_MIN,
                "after cut {k}"
            );
        }
        assert_eq!(reference.len(), 31 * 31);
        assert!(compacted, "the test never made the store compact");
    }
}
