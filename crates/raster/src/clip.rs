//! Homogeneous-space Sutherland–Hodgman clipping of polygon outlines.
//!
//! Clipping happens before the divide by `w`, against six planes:
//!
//! | plane | kept half-space |
//! | --- | --- |
//! | near | `z + w ≥ 0` |
//! | far | `w − z ≥ 0` |
//! | left / right guard | `g_x·w ± x ≥ 0` |
//! | bottom / top guard | `g_y·w ± y ≥ 0` |
//!
//! The guard factors `g = 1 + 2·GUARD_BAND_PX / size` put the side planes
//! [`GUARD_BAND_PX`] pixels outside the image, so that only polygons reaching
//! far off-screen are clipped at the sides, and every clipped vertex projects
//! to a pixel coordinate the fixed-point grid holds. Adding the two guard
//! planes of one axis gives `w ≥ 0`, so nothing behind the eye survives: a
//! polygon crossing the eye plane is cut, never wrapped around infinity.
//!
//! Only the planes some vertex violates are applied, always in the fixed
//! order above. Where an edge crosses a plane the new vertex is computed from
//! the edge's endpoints in a canonical order (lexicographic on the bits of
//! the clip coordinates), so two polygons sharing an edge get bit-identical
//! clipped vertices on it — the shared-edge rule then holds after clipping.

use std::cmp::Ordering;

use scanlux_geom::DVec4;

/// Distance of the side clip planes outside the image, in pixels.
///
/// Large enough that ordinary geometry is never side-clipped (side clipping
/// costs time and adds vertices), small enough that a clipped vertex stays
/// far inside the 24.8 fixed-point range for any image up to
/// [`crate::MAX_DIMENSION`] px.
pub const GUARD_BAND_PX: f64 = 16384.0;

/// Number of clip planes.
const PLANES: usize = 6;

/// Result of testing a polygon against the clip volume.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ClipOutcome {
    /// Every vertex inside: nothing to clip.
    Inside,
    /// All vertices outside one plane: nothing visible.
    Outside,
    /// Clipped; the result (possibly fewer than 3 vertices) is in the output.
    Clipped,
}

/// The six clip planes for one image size.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ClipVolume {
    guard_x: f64,
    guard_y: f64,
}

impl ClipVolume {
    /// Clip planes for an image of `width`×`height` px (both ≥ 1).
    pub(crate) fn new(width: u32, height: u32) -> Self {
        Self {
            guard_x: 1.0 + 2.0 * GUARD_BAND_PX / f64::from(width.max(1)),
            guard_y: 1.0 + 2.0 * GUARD_BAND_PX / f64::from(height.max(1)),
        }
    }

    /// Signed distance (in clip units) of `v` from plane `plane`; ≥ 0 inside.
    fn distance(&self, plane: usize, v: DVec4) -> f64 {
        match plane {
            0 => v.z + v.w,
            1 => v.w - v.z,
            2 => self.guard_x * v.w + v.x,
            3 => self.guard_x * v.w - v.x,
            4 => self.guard_y * v.w + v.y,
            _ => self.guard_y * v.w - v.y,
        }
    }

    /// Whether `v` is inside all six planes; the same test as
    /// [`ClipVolume::outcode`]` == 0` (IEEE addition keeps the sign of a
    /// non-zero exact sum), written as three magnitude comparisons. False
    /// for NaN.
    pub(crate) fn contains(&self, v: DVec4) -> bool {
        v.z.abs() <= v.w && v.x.abs() <= self.guard_x * v.w && v.y.abs() <= self.guard_y * v.w
    }

    /// Bit `p` set when `v` is outside plane `p`. NaN counts as outside.
    fn outcode(&self, v: DVec4) -> u8 {
        let mut code = 0;
        for p in 0..PLANES {
            let inside = self.distance(p, v) >= 0.0;
            if !inside {
                code |= 1 << p;
            }
        }
        code
    }

    /// Clips the outline `input` into `out` (cleared first), using `scratch`
    /// as a second buffer. On [`ClipOutcome::Inside`] `out` is a copy of
    /// `input`.
    pub(crate) fn clip(
        &self,
        input: &[DVec4],
        out: &mut Vec<DVec4>,
        scratch: &mut Vec<DVec4>,
    ) -> ClipOutcome {
        out.clear();
        let mut any = 0u8;
        let mut all = u8::MAX;
        for &v in input {
            let c = self.outcode(v);
            any |= c;
            all &= c;
        }
        if all != 0 {
            return ClipOutcome::Outside;
        }
        out.extend_from_slice(input);
        if any == 0 {
            return ClipOutcome::Inside;
        }
        for p in 0..PLANES {
            if any & (1 << p) == 0 {
                continue;
            }
            std::mem::swap(out, scratch);
            out.clear();
            self.clip_plane(p, scratch, out);
            if out.len() < 3 {
                break;
            }
        }
        ClipOutcome::Clipped
    }

    /// One Sutherland–Hodgman pass: the part of `input` inside plane `p`.
    fn clip_plane(&self, p: usize, input: &[DVec4], out: &mut Vec<DVec4>) {
        let n = input.len();
        for i in 0..n {
            let a = input[i];
            let b = input[if i + 1 == n { 0 } else { i + 1 }];
            let da = self.distance(p, a);
            let db = self.distance(p, b);
            let a_in = da >= 0.0;
            if a_in {
                out.push(a);
            }
            if a_in != (db >= 0.0) {
                out.push(crossing(a, da, b, db));
            }
        }
    }
}

/// Lexicographic total order on the coordinates, used to orient an edge
/// canonically before interpolating along it.
fn canonical_order(a: DVec4, b: DVec4) -> Ordering {
    a.x.total_cmp(&b.x)
        .then(a.y.total_cmp(&b.y))
        .then(a.z.total_cmp(&b.z))
        .then(a.w.total_cmp(&b.w))
}

/// The point where edge `a`–`b` crosses the plane, given signed distances of
/// opposite sides. Symmetric: `crossing(a, da, b, db) == crossing(b, db, a, da)`
/// bit for bit.
fn crossing(a: DVec4, da: f64, b: DVec4, db: f64) -> DVec4 {
    let (p, dp, q, dq) = if canonical_order(a, b) == Ordering::Greater {
        (b, db, a, da)
    } else {
        (a, da, b, db)
    };
    // dp and dq have opposite signs, so |dp − dq| ≥ |dp| and t ∈ [0, 1].
    let t = dp / (dp - dq);
    p + (q - p) * t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64, w: f64) -> DVec4 {
        DVec4::new(x, y, z, w)
    }

    #[test]
    fn crossing_is_symmetric() {
        let a = v(0.3, -0.7, -3.0, 1.0);
        let b = v(0.1, 0.9, 2.0, 2.5);
        let vol = ClipVolume::new(64, 64);
        let (da, db) = (vol.distance(0, a), vol.distance(0, b));
        assert!(da < 0.0 && db > 0.0);
        assert_eq!(crossing(a, da, b, db), crossing(b, db, a, da));
        let c = crossing(a, da, b, db);
        assert!(vol.distance(0, c).abs() < 1e-12);
    }

    #[test]
    fn triangle_behind_eye_is_outside() {
        let vol = ClipVolume::new(64, 64);
        let tri = [
            v(0.0, 0.0, 1.0, -1.0),
            v(1.0, 0.0, 1.0, -1.0),
            v(0.0, 1.0, 1.0, -2.0),
        ];
        let (mut out, mut s) = (Vec::new(), Vec::new());
        assert_eq!(vol.clip(&tri, &mut out, &mut s), ClipOutcome::Outside);
    }

    #[test]
    fn crossing_near_plane_keeps_front_part_with_positive_w() {
        let vol = ClipVolume::new(64, 64);
        // One vertex behind the eye (w < 0), two in front.
        let tri = [
            v(0.0, 0.0, 0.0, 1.0),
            v(0.5, 0.0, 0.0, 1.0),
            v(0.0, 0.5, 2.0, -1.0),
        ];
        let (mut out, mut s) = (Vec::new(), Vec::new());
        assert_eq!(vol.clip(&tri, &mut out, &mut s), ClipOutcome::Clipped);
        assert!(out.len() >= 3);
        for p in &out {
            assert!(p.w > 0.0);
            for plane in 0..PLANES {
                assert!(
                    vol.distance(plane, *p) >= -1e-12,
                    "{p:?} outside plane {plane}"
                );
            }
        }
    }
}
