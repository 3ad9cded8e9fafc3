//! Segment–polygon blocking test for point visibility.

use scanlux_geom::DVec3;

use crate::primitive::Primitive;

/// Does the convex primitive block the open segment `p → s`?
///
/// Both ends must lie strictly (by more than `tol` metres) on opposite sides
/// of the primitive's plane: a receiver on the surface, a source touching
/// it, or a segment lying in its plane is not blocked. The crossing point is
/// inside when it is within `tol` of the polygon (edges and vertices count).
pub(crate) fn blocks(prim: &Primitive<'_>, p: DVec3, s: DVec3, tol: f64) -> bool {
    let dp = prim.distance(p);
    let ds = prim.distance(s);
    if !((dp > tol && ds < -tol) || (dp < -tol && ds > tol)) {
        return false;
    }
    let x = p + (s - p) * (dp / (dp - ds));
    contains(prim, x, tol)
}

/// Is `x` (on the primitive's plane) inside the convex primitive, within
/// `tol` metres of its boundary counting as inside?
pub(crate) fn contains(prim: &Primitive<'_>, x: DVec3, tol: f64) -> bool {
    let v = &prim.vertices;
    let k = v.len();
    (0..k).all(|i| {
        let (a, b) = (v[i], v[(i + 1) % k]);
        let e = b - a;
        // Distance of x from the edge line (times the edge's length),
        // positive inside (CCW about normal). The length (a square root) is
        // needed only when x is outside the line.
        let side = prim.normal.dot(e.cross(x - a));
        side >= 0.0 || {
            let len = e.length();
            len == 0.0 || side >= -tol * len
        }
    })
}
