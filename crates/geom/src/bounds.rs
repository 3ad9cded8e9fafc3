//! Axis-aligned bounding boxes.

use glam::DVec3;

/// An axis-aligned box in metres. The default value is empty (min > max), so
/// that [`Bounds3::include`] can start from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds3 {
    /// Smallest corner.
    pub min: DVec3,
    /// Largest corner.
    pub max: DVec3,
}

impl Default for Bounds3 {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl Bounds3 {
    /// The empty box: contains nothing, and is the identity of [`Bounds3::union`].
    pub const EMPTY: Self = Self {
        min: DVec3::splat(f64::INFINITY),
        max: DVec3::splat(f64::NEG_INFINITY),
    };

    /// The smallest box holding every point of `points` (empty for none).
    pub fn from_points<I: IntoIterator<Item = DVec3>>(points: I) -> Self {
        points.into_iter().fold(Self::EMPTY, Self::include)
    }

    /// True when the box holds no point.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }

    /// This box grown to hold `p`.
    #[must_use]
    #[inline]
    pub fn include(self, p: DVec3) -> Self {
        Self {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The smallest box holding both boxes.
    #[must_use]
    #[inline]
    pub fn union(self, other: Self) -> Self {
        Self {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The common part of both boxes (possibly empty).
    #[must_use]
    #[inline]
    pub fn intersection(self, other: Self) -> Self {
        Self {
            min: self.min.max(other.min),
            max: self.max.min(other.max),
        }
    }

    /// True when the boxes share at least one point (touching counts).
    #[inline]
    pub fn overlaps(&self, other: &Self) -> bool {
        !self.intersection(*other).is_empty()
    }

    /// Box centre (meaningless for an empty box).
    #[inline]
    pub fn center(&self) -> DVec3 {
        0.5 * (self.min + self.max)
    }

    /// Edge lengths (zero for an empty box).
    pub fn extent(&self) -> DVec3 {
        if self.is_empty() {
            DVec3::ZERO
        } else {
            self.max - self.min
        }
    }

    /// Surface area in m² (zero for an empty box); the SAH cost of a BVH node.
    pub fn surface_area(&self) -> f64 {
        let e = self.extent();
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }

    /// The largest absolute coordinate of the box, in metres (0 for empty).
    ///
    /// Offsets and tolerances that must survive large coordinates are scaled
    /// by this, never fixed in metres.
    pub fn magnitude(&self) -> f64 {
        if self.is_empty() {
            0.0
        } else {
            self.min.abs().max(self.max.abs()).max_element()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_empty_union_and_overlap() {
        let a = Bounds3::from_points([DVec3::ZERO, DVec3::ONE]);
        let b = Bounds3::from_points([DVec3::splat(1.0), DVec3::splat(2.0)]);
        let c = Bounds3::from_points([DVec3::splat(3.0)]);
        assert!(Bounds3::EMPTY.is_empty());
        assert!(!a.is_empty());
        assert!(a.overlaps(&b));
        assert!(!a.overlaps(&c));
        assert_eq!(a.union(c).max, DVec3::splat(3.0));
        assert_eq!(a.surface_area(), 6.0);
        assert_eq!(Bounds3::EMPTY.surface_area(), 0.0);
        assert_eq!(c.magnitude(), 3.0);
    }
}
