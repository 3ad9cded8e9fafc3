//! Numerically stable angle forms.
//!
//! `acos(a·b / |a||b|)` loses half its digits near 0 and π (the derivative of
//! `acos` is infinite at ±1). `atan2(|a×b|, a·b)` keeps full relative accuracy
//! over the whole range, so scanlux uses it everywhere an angle between
//! vectors is needed.

use glam::DVec3;

/// The angle between `a` and `b`, in radians in `[0, π]`.
///
/// Neither vector needs to be normalised. Returns 0 when either is zero.
#[inline]
pub fn angle_between(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_between_is_accurate_near_zero_and_pi() {
        let a = DVec3::X;
        let tiny = 1e-12;
        let b = DVec3::new(1.0, tiny, 0.0);
        assert!((angle_between(a, b) - tiny).abs() < 1e-24);
        let c = DVec3::new(-1.0, tiny, 0.0);
        assert!((angle_between(a, c) - (std::f64::consts::PI - tiny)).abs() < 1e-15);
        assert_eq!(angle_between(a, DVec3::ZERO), 0.0);
    }
}
