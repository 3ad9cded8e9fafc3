//! Convex hulls of points on a plane.
//!
//! Andrew's monotone chain in the plane's own 2-D coordinates (an
//! orthonormal pair perpendicular to the normal, measured from the first
//! point, so that points far from the origin keep their accuracy). The hull
//! is returned as a subset of the input points, never as new coordinates:
//! a caller that knows every input point lies on a surface knows the same of
//! every hull vertex.

use glam::{DVec2, DVec3};

/// The convex hull of `points` (metres, on or near a plane with normal `n`,
/// any length), as input points in counter-clockwise order seen from the
/// side `n` points to, collinear points left out.
///
/// Fewer than three points come back for fewer than three distinct points
/// or for collinear ones; an empty list when a point is not finite or `n` is
/// zero. Points are projected onto the plane along `n`, so a point off the
/// plane is hulled by its projection. Ties in the sort are broken by input
/// order: the same input gives the same hull.
pub fn convex_hull_in_plane(points: &[DVec3], n: DVec3) -> Vec<DVec3> {
    let Some(n) = n.try_normalize() else {
        return Vec::new();
    };
    if points.iter().any(|p| !p.is_finite()) {
        return Vec::new();
    }
    let Some(&origin) = points.first() else {
        return Vec::new();
    };
    let u = n.any_orthonormal_vector();
    let v = n.cross(u);
    let flat: Vec<DVec2> = points
        .iter()
        .map(|&p| {
            let d = p - origin;
            DVec2::new(u.dot(d), v.dot(d))
        })
        .collect();
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| {
        flat[a]
            .x
            .total_cmp(&flat[b].x)
            .then(flat[a].y.total_cmp(&flat[b].y))
            .then(a.cmp(&b))
    });
    order.dedup_by(|a, b| flat[*a] == flat[*b]);
    if order.len() < 3 {
        return order.into_iter().map(|i| points[i]).collect();
    }
    // Turn of o→a→b: positive for a left (counter-clockwise) turn.
    let turn = |o: usize, a: usize, b: usize| (flat[a] - flat[o]).perp_dot(flat[b] - flat[o]);
    let mut hull: Vec<usize> = Vec::with_capacity(2 * order.len());
    // Lower chain left to right, then upper chain right to left.
    for pass in [false, true] {
        let floor = hull.len() + 1;
        let chain = |i: usize, hull: &mut Vec<usize>| {
            while hull.len() > floor && turn(hull[hull.len() - 2], hull[hull.len() - 1], i) <= 0.0 {
                hull.pop();
            }
            hull.push(i);
        };
        if pass {
            order.iter().rev().for_each(|&i| chain(i, &mut hull));
        } else {
            order.iter().for_each(|&i| chain(i, &mut hull));
        }
        // The last point of each chain is the first of the next.
        hull.pop();
    }
    hull.into_iter().map(|i| points[i]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, at: DVec3, a: DVec3, b: DVec3) -> Vec<DVec3> {
        let mut out = Vec::new();
        for i in 0..n {
            for j in 0..n {
                out.push(at + a * i as f64 + b * j as f64);
            }
        }
        out
    }

    #[test]
    fn a_grid_hulls_to_its_four_corners_counter_clockwise() {
        let (a, b) = (DVec3::new(0.1, 0.0, 0.0), DVec3::new(0.0, 0.1, 0.05));
        let at = DVec3::new(1e5, -3.0, 2.0);
        let pts = grid(8, at, a, b);
        let n = a.cross(b);
        let hull = convex_hull_in_plane(&pts, n);
        assert_eq!(hull.len(), 4);
        for c in [at, at + a * 7.0, at + b * 7.0, at + a * 7.0 + b * 7.0] {
            assert!(hull.contains(&c), "{c} missing from {hull:?}");
        }
        // Counter-clockwise seen from n: the hull's Newell normal agrees.
        assert!(crate::polygon::newell_normal(&hull).dot(n) > 0.0);
        // Seen from the other side, the order flips.
        let back = convex_hull_in_plane(&pts, -n);
        assert!(crate::polygon::newell_normal(&back).dot(n) < 0.0);
    }

    #[test]
    fn every_point_lies_inside_the_hull() {
        // A ragged set: a disc of points with a notch, in a tilted plane.
        let n = DVec3::new(0.3, -0.2, 1.0).normalize();
        let u = n.any_orthonormal_vector();
        let v = n.cross(u);
        let pts: Vec<DVec3> = (0..97)
            .map(|k| {
                let t = k as f64 * 2.399_963;
                let r = 0.2 + 0.8 * ((k * 37 % 97) as f64 / 97.0);
                DVec3::new(4.0, 5.0, 6.0) + u * (r * t.cos()) + v * (r * t.sin())
            })
            .collect();
        let hull = convex_hull_in_plane(&pts, n);
        assert!(hull.len() >= 3);
        for &p in &pts {
            for (i, &a) in hull.iter().enumerate() {
                let b = hull[(i + 1) % hull.len()];
                // Inside or on every edge (left of it, seen from n).
                assert!(
                    (b - a).cross(p - a).dot(n) >= -1e-12,
                    "{p} outside edge {i}"
                );
            }
        }
    }

    #[test]
    fn degenerate_sets_give_short_or_empty_hulls() {
        let n = DVec3::Z;
        let line: Vec<DVec3> = (0..5).map(|k| DVec3::new(k as f64, 0.0, 0.0)).collect();
        assert_eq!(convex_hull_in_plane(&line, n).len(), 2);
        let same = vec![DVec3::ONE; 4];
        assert_eq!(convex_hull_in_plane(&same, n), vec![DVec3::ONE]);
        assert!(convex_hull_in_plane(&[], n).is_empty());
        assert!(convex_hull_in_plane(&line, DVec3::ZERO).is_empty());
        let bad = [DVec3::ZERO, DVec3::X, DVec3::new(f64::NAN, 1.0, 0.0)];
        assert!(convex_hull_in_plane(&bad, n).is_empty());
    }
}
