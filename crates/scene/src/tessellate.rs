//! Face preparation: keep planar convex polygons as they are, split the rest.
//!
//! The downstream renderer (design §8) and the area-light kernels want planar
//! convex polygons. A face from a file is checked once, at load:
//! 1. repeated consecutive vertices (same index or same position) are removed;
//! 2. a face with (near) zero area is dropped;
//! 3. a planar convex face is kept as it is (collinear vertices allowed);
//! 4. anything else — non-planar, or planar but not convex (including
//!    self-intersecting outlines) — is split into triangles by ear clipping
//!    in the plane of Newell's normal. Triangles keep the face's winding.

//!
//! The tolerances, the planar/convex tests and the ear clipper are
//! `scanlux_geom::triangulate`'s, shared with visibility so that shadows are
//! cast by exactly the triangles drawn here.

use scanlux_geom::{
    AREA_TOLERANCE, DVec3, diameter, ear_clip, is_convex, is_planar, newell_normal,
};

/// Why a face was split.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SplitReason {
    /// The vertices do not lie in one plane.
    NonPlanar,
    /// The face is planar but not convex (or its outline crosses itself).
    NonConvex,
}

/// The outcome of preparing one face.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Prepared {
    /// Kept as one planar convex polygon (indices after removing repeats).
    Kept(Vec<u32>),
    /// Split into triangles.
    Split(SplitReason, Vec<[u32; 3]>),
    /// Dropped: (near) zero area.
    Degenerate,
}

/// The prepared face and whether repeated vertices were removed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PreparedFace {
    pub(crate) outcome: Prepared,
    pub(crate) removed_repeats: bool,
}

/// Prepares one face whose indices are all valid for `positions`.
pub(crate) fn prepare_face(positions: &[DVec3], indices: &[u32]) -> PreparedFace {
    let mut clean: Vec<u32> = Vec::with_capacity(indices.len());
    for &i in indices {
        let p = positions[i as usize];
        if clean.last().is_some_and(|&l| positions[l as usize] == p) {
            continue;
        }
        clean.push(i);
    }
    while clean.len() > 1
        && positions[clean[0] as usize] == positions[*clean.last().unwrap_or(&0) as usize]
    {
        clean.pop();
    }
    let removed_repeats = clean.len() != indices.len();
    let outcome = classify(positions, clean);
    PreparedFace {
        outcome,
        removed_repeats,
    }
}

fn classify(positions: &[DVec3], clean: Vec<u32>) -> Prepared {
    if clean.len() < 3 {
        return Prepared::Degenerate;
    }
    let pts: Vec<DVec3> = clean.iter().map(|&i| positions[i as usize]).collect();
    let diameter = diameter(&pts);
    let newell = newell_normal(&pts);
    let area = 0.5 * newell.length();
    if !(area > AREA_TOLERANCE * diameter * diameter) {
        return Prepared::Degenerate;
    }
    let n = newell / newell.length();
    let planar = is_planar(&pts, n);
    if planar && is_convex(&pts, n) {
        return Prepared::Kept(clean);
    }
    let reason = if planar {
        SplitReason::NonConvex
    } else {
        SplitReason::NonPlanar
    };
    let triangles = ear_clip(&pts, n)
        .into_iter()
        .map(|[a, b, c]| [clean[a], clean[b], clean[c]])
        .collect::<Vec<_>>();
    if triangles.is_empty() {
        Prepared::Degenerate
    } else {
        Prepared::Split(reason, triangles)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> DVec3 {
        DVec3::new(x, y, z)
    }

    #[test]
    fn convex_quad_is_kept() {
        let p = [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)];
        let f = prepare_face(&p, &[0, 1, 2, 3]);
        assert_eq!(f.outcome, Prepared::Kept(vec![0, 1, 2, 3]));
        assert!(!f.removed_repeats);
    }

    #[test]
    fn collinear_vertex_is_kept_in_convex_face() {
        let p = [
            v(0., 0., 0.),
            v(0.5, 0., 0.),
            v(1., 0., 0.),
            v(1., 1., 0.),
            v(0., 1., 0.),
        ];
        assert_eq!(
            prepare_face(&p, &[0, 1, 2, 3, 4]).outcome,
            Prepared::Kept(vec![0, 1, 2, 3, 4])
        );
    }

    #[test]
    fn l_shape_is_split_into_four_ccw_triangles_of_same_area() {
        let p = [
            v(0., 0., 0.),
            v(2., 0., 0.),
            v(2., 1., 0.),
            v(1., 1., 0.),
            v(1., 2., 0.),
            v(0., 2., 0.),
        ];
        let PreparedFace {
            outcome: Prepared::Split(SplitReason::NonConvex, tris),
            ..
        } = prepare_face(&p, &[0, 1, 2, 3, 4, 5])
        else {
            panic!("L shape must be split as non-convex")
        };
        assert_eq!(tris.len(), 4);
        let mut total = 0.0;
        for t in &tris {
            let [a, b, c] = t.map(|i| p[i as usize]);
            let z = (b - a).cross(c - a).z;
            assert!(z > 0.0, "triangle {t:?} lost the face's winding");
            total += 0.5 * z;
        }
        assert!((total - 3.0).abs() < 1e-12, "area {total} != 3");
    }

    #[test]
    fn twisted_quad_is_split_as_non_planar() {
        let p = [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.3), v(0., 1., 0.)];
        let f = prepare_face(&p, &[0, 1, 2, 3]);
        assert!(
            matches!(f.outcome, Prepared::Split(SplitReason::NonPlanar, ref t) if t.len() == 2)
        );
    }

    #[test]
    fn bow_tie_is_not_kept_as_convex() {
        // Self-intersecting outline: its Newell area is zero, so it is dropped.
        let p = [v(0., 0., 0.), v(1., 1., 0.), v(1., 0., 0.), v(0., 1., 0.)];
        assert_eq!(
            prepare_face(&p, &[0, 1, 2, 3]).outcome,
            Prepared::Degenerate
        );
    }

    #[test]
    fn pentagram_is_split_not_kept() {
        let star: Vec<DVec3> = (0..5)
            .map(|k| {
                let a = std::f64::consts::TAU * (2 * k) as f64 / 5.0;
                v(a.cos(), a.sin(), 0.0)
            })
            .collect();
        let f = prepare_face(&star, &[0, 1, 2, 3, 4]);
        assert!(
            matches!(f.outcome, Prepared::Split(SplitReason::NonConvex, _)),
            "{f:?}"
        );
    }

    #[test]
    fn repeats_removed_and_zero_area_dropped() {
        let p = [v(0., 0., 0.), v(1., 0., 0.), v(1., 0., 0.), v(0., 1., 0.)];
        let f = prepare_face(&p, &[0, 1, 2, 3, 0]);
        assert_eq!(f.outcome, Prepared::Kept(vec![0, 1, 3]));
        assert!(f.removed_repeats);
        let line = [v(0., 0., 0.), v(1., 0., 0.), v(2., 0., 0.)];
        assert_eq!(
            prepare_face(&line, &[0, 1, 2]).outcome,
            Prepared::Degenerate
        );
    }
}
