//! A bounding volume hierarchy over the convex primitives.
//!
//! Written here rather than taken from a crate: the `bvh` crate (svenstaro)
//! is built on nalgebra points and answers ray queries, while scanlux needs
//! f64 glam geometry and three queries: segment any-hit, and "every primitive
//! that may overlap a convex volume" (the light triangle P–A–B, the pyramid
//! from P to an area source, the hull of a face and a source). A hundred
//! lines of traversal do all three.
//!
//! Build: binned surface-area heuristic (SAH) over primitive centroids,
//! [`BINS`] bins per axis, leaves of at most [`MAX_LEAF`] primitives, cost
//! model `C_trav = 1`, `C_isect = 1`. Nodes are compact (32 bytes: an f32 box
//! rounded outward, and two `u32`s) and stored depth-first in one array; an
//! inner node's left child
//! directly follows it and `first` names the right child; a leaf's `first`
//! and `count` index the reordered primitive list. Traversal is iterative
//! with a fixed stack.

use std::ops::ControlFlow;

use scanlux_geom::{Bounds3, DVec3};

use crate::volume::ConvexVolume;

/// SAH bins per axis.
const BINS: usize = 16;
/// Largest leaf.
const MAX_LEAF: usize = 4;
/// Traversal stack depth (an inner node pushes one entry beyond its depth).
const STACK: usize = 96;
/// Below this depth the build stops using SAH and splits at the centroid
/// median, so the tree is at most `SAH_MAX_DEPTH + log2(n)` deep whatever
/// the geometry: at most 48 + 32 < [`STACK`] for up to 2³² primitives.
/// (Binned SAH alone peels a few primitives per level off geometrically
/// spaced clutter and grew 131 levels deep on 2000 boxes at 1.2^i.)
const SAH_MAX_DEPTH: usize = 48;

/// One node, 32 bytes: its box in f32 rounded outward (so it still holds
/// everything the f64 box holds), and either (right child, 0) or (first
/// primitive, count).
#[derive(Clone, Copy, Debug)]
struct Node {
    min: [f32; 3],
    max: [f32; 3],
    first: u32,
    count: u32,
}

impl Node {
    fn new(b: &Bounds3) -> Self {
        Self {
            min: [down(b.min.x), down(b.min.y), down(b.min.z)],
            max: [up(b.max.x), up(b.max.y), up(b.max.z)],
            first: 0,
            count: 0,
        }
    }

    #[inline]
    fn bounds(&self) -> Bounds3 {
        Bounds3 {
            min: DVec3::new(self.min[0].into(), self.min[1].into(), self.min[2].into()),
            max: DVec3::new(self.max[0].into(), self.max[1].into(), self.max[2].into()),
        }
    }
}

/// The largest f32 not above `x` (−∞ stays −∞).
fn down(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) <= x {
        f
    } else {
        next_toward_neg_inf(f)
    }
}

/// The smallest f32 not below `x`.
fn up(x: f64) -> f32 {
    -down(-x)
}

/// The f32 just below `f` (finite `f`; rounding to f32 of a finite f64 that
/// overflows gives ±∞, which needs no adjustment in the outward direction).
fn next_toward_neg_inf(f: f32) -> f32 {
    if f.is_nan() || f == f32::NEG_INFINITY {
        f
    } else if f == 0.0 {
        -f32::from_bits(1)
    } else if f > 0.0 {
        f32::from_bits(f.to_bits() - 1)
    } else {
        f32::from_bits(f.to_bits() + 1)
    }
}

/// The hierarchy. Leaves index the primitives in the order returned by
/// [`Bvh::build`] (the caller stores them in that order).
#[derive(Clone, Debug, Default)]
pub(crate) struct Bvh {
    nodes: Vec<Node>,
}

struct BuildItem {
    bounds: Bounds3,
    centroid: DVec3,
    index: u32,
}

impl Bvh {
    /// Builds over the boxes `bounds[i]` of primitives `i`, each grown by `pad`
    /// metres so that coincidence-tolerant primitive tests are not cut off.
    /// Returns the hierarchy and the leaf order: leaf entries `k` refer to
    /// primitive `order[k]`, so the caller must store primitives reordered.
    pub fn build(bounds: &[Bounds3], pad: f64) -> (Self, Vec<u32>) {
        let mut items: Vec<BuildItem> = bounds
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let b = Bounds3 {
                    min: b.min - DVec3::splat(pad),
                    max: b.max + DVec3::splat(pad),
                };
                BuildItem {
                    bounds: b,
                    centroid: b.center(),
                    index: i as u32,
                }
            })
            .collect();
        let mut bvh = Self {
            nodes: Vec::with_capacity(2 * items.len().max(1)),
        };
        let mut order = Vec::with_capacity(items.len());
        if !items.is_empty() {
            bvh.build_node(&mut items, &mut order, 0);
        }
        (bvh, order)
    }

    fn build_node(&mut self, items: &mut [BuildItem], order: &mut Vec<u32>, depth: usize) -> usize {
        let bounds = items
            .iter()
            .fold(Bounds3::EMPTY, |b, it| b.union(it.bounds));
        let node = self.nodes.len();
        self.nodes.push(Node::new(&bounds));
        let split = if items.len() <= MAX_LEAF {
            None
        } else if depth >= SAH_MAX_DEPTH {
            Some(median_split(items))
        } else {
            sah_split(items, &bounds)
        };
        match split {
            None => {
                self.nodes[node].first = order.len() as u32;
                self.nodes[node].count = items.len() as u32;
                order.extend(items.iter().map(|it| it.index));
            }
            Some(mid) => {
                let (left, right) = items.split_at_mut(mid);
                self.build_node(left, order, depth + 1);
                let r = self.build_node(right, order, depth + 1);
                self.nodes[node].first = r as u32;
            }
        }
        node
    }

    /// True when `hit(i)` is true for some primitive `i` whose box meets the
    /// segment `p + t·d`, `t ∈ [0, 1]`; stops at the first such primitive.
    pub fn any_on_segment(&self, p: DVec3, d: DVec3, mut hit: impl FnMut(u32) -> bool) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let inv = d.recip();
        let mut stack = [0u32; STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let index = stack[top] as usize;
            let node = &self.nodes[index];
            if !segment_meets_box(p, inv, &node.bounds()) {
                continue;
            }
            if node.count > 0 {
                if (node.first..node.first + node.count).any(&mut hit) {
                    return true;
                }
            } else {
                // Near child on top: a blocking hit, if any, is found sooner.
                let (left, right) = ((index + 1) as u32, node.first);
                let lc = self.nodes[left as usize].bounds().center();
                let rc = self.nodes[right as usize].bounds().center();
                let (near, far) = if (rc - lc).dot(d) >= 0.0 {
                    (left, right)
                } else {
                    (right, left)
                };
                stack[top] = far;
                stack[top + 1] = near;
                top += 2;
            }
        }
        false
    }

    /// Calls `f(i)` for every primitive `i` whose box may meet `volume`, in
    /// depth-first order (deterministic), until `f` breaks; the primitives
    /// after that one are not visited.
    pub fn try_for_each_in_volume(
        &self,
        volume: &ConvexVolume,
        mut f: impl FnMut(u32) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        if self.nodes.is_empty() {
            return ControlFlow::Continue(());
        }
        let mut stack = [0u32; STACK];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let index = stack[top] as usize;
            let node = &self.nodes[index];
            if !volume.may_overlap_box(&node.bounds()) {
                continue;
            }
            if node.count > 0 {
                (node.first..node.first + node.count).try_for_each(&mut f)?;
            } else {
                stack[top] = node.first;
                stack[top + 1] = (index + 1) as u32;
                top += 2;
            }
        }
        ControlFlow::Continue(())
    }

    /// Number of nodes.
    #[cfg(test)]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Depth of the tree (1 for a lone leaf).
    #[cfg(test)]
    pub fn depth(&self) -> usize {
        fn walk(nodes: &[Node], i: usize) -> usize {
            let n = &nodes[i];
            if n.count > 0 {
                1
            } else {
                1 + walk(nodes, i + 1).max(walk(nodes, n.first as usize))
            }
        }
        if self.nodes.is_empty() {
            0
        } else {
            walk(&self.nodes, 0)
        }
    }
}

/// Slab test of the segment `p + t·d`, `t ∈ [0, 1]`, given `inv = 1/d`
/// (infinite components for axis-parallel segments are handled by IEEE rules;
/// a zero-times-infinity NaN is treated as "inside the slab").
#[inline]
fn segment_meets_box(p: DVec3, inv: DVec3, b: &Bounds3) -> bool {
    let t1 = (b.min - p) * inv;
    let t2 = (b.max - p) * inv;
    let lo = t1.min(t2);
    let hi = t1.max(t2);
    let mut t0 = 0.0f64;
    let mut t_end = 1.0f64;
    for k in 0..3 {
        let (l, h) = (lo[k], hi[k]);
        if l.is_nan() || h.is_nan() {
            // d[k] == 0 and p[k] on a slab boundary: inside iff within slab.
            if p[k] < b.min[k] || p[k] > b.max[k] {
                return false;
            }
            continue;
        }
        t0 = t0.max(l);
        t_end = t_end.min(h);
    }
    t0 <= t_end
}

/// Splits `items` in halves at the centroid median along the centroids'
/// widest axis (reorders them); returns the size of the first half.
fn median_split(items: &mut [BuildItem]) -> usize {
    let cb = items
        .iter()
        .fold(Bounds3::EMPTY, |b, it| b.include(it.centroid));
    let axis = cb.extent().max_position();
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
    mid
}

/// Binned SAH split of `items` (reorders them); `None` when a leaf is cheaper.
fn sah_split(items: &mut [BuildItem], bounds: &Bounds3) -> Option<usize> {
    let cb = items
        .iter()
        .fold(Bounds3::EMPTY, |b, it| b.include(it.centroid));
    let extent = cb.extent();
    let parent_area = bounds.surface_area();
    let n = items.len();
    let mut best: Option<(f64, usize, usize)> = None; // (cost, axis, bin boundary)
    for axis in 0..3 {
        if extent[axis] <= 0.0 {
            continue;
        }
        let scale = BINS as f64 / extent[axis];
        let bin_of = |c: DVec3| (((c[axis] - cb.min[axis]) * scale) as usize).min(BINS - 1);
        let mut counts = [0usize; BINS];
        let mut boxes = [Bounds3::EMPTY; BINS];
        for it in items.iter() {
            let b = bin_of(it.centroid);
            counts[b] += 1;
            boxes[b] = boxes[b].union(it.bounds);
        }
        // Sweep from the right to get suffix areas and counts.
        let mut right_area = [0.0; BINS];
        let mut right_count = [0usize; BINS];
        let mut acc = Bounds3::EMPTY;
        let mut cnt = 0;
        for b in (1..BINS).rev() {
            acc = acc.union(boxes[b]);
            cnt += counts[b];
            right_area[b] = acc.surface_area();
            right_count[b] = cnt;
        }
        let mut acc = Bounds3::EMPTY;
        let mut cnt = 0;
        for b in 0..BINS - 1 {
            acc = acc.union(boxes[b]);
            cnt += counts[b];
            if cnt == 0 || right_count[b + 1] == 0 {
                continue;
            }
            let cost = 1.0
                + (acc.surface_area() * cnt as f64 + right_area[b + 1] * right_count[b + 1] as f64)
                    / parent_area.max(f64::MIN_POSITIVE);
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b + 1));
            }
        }
    }
    let leaf_cost = n as f64;
    match best {
        Some((cost, axis, boundary)) if cost < leaf_cost || n > 4 * MAX_LEAF => {
            let scale = BINS as f64 / extent[axis];
            let mut mid = 0;
            for i in 0..n {
                let b = (((items[i].centroid[axis] - cb.min[axis]) * scale) as usize).min(BINS - 1);
                if b < boundary {
                    items.swap(i, mid);
                    mid += 1;
                }
            }
            (mid > 0 && mid < n).then_some(mid)
        }
        Some(_) => None,
        None if n > 4 * MAX_LEAF => {
            // Every centroid coincides: split the list in halves anyway so
            // leaves stay small and traversal depth bounded.
            Some(n / 2)
        }
        None => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f32_boxes_round_outward() {
        for x in [0.1f64, -0.1, 1e5 + 1e-9, -3.3e-30, 0.0, 7.0] {
            assert!(f64::from(down(x)) <= x && f64::from(up(x)) >= x, "{x}");
        }
        assert_eq!(down(f64::NEG_INFINITY), f32::NEG_INFINITY);
        assert_eq!(up(f64::INFINITY), f32::INFINITY);
        assert_eq!(std::mem::size_of::<Node>(), 32);
    }

    #[test]
    fn segment_box_slab_test() {
        let b = Bounds3::from_points([DVec3::ZERO, DVec3::ONE]);
        let p = DVec3::new(-1.0, 0.5, 0.5);
        assert!(segment_meets_box(p, DVec3::new(3.0, 0.0, 0.0).recip(), &b));
        assert!(!segment_meets_box(p, DVec3::new(0.5, 0.0, 0.0).recip(), &b));
        let q = DVec3::new(-1.0, 2.0, 0.5);
        assert!(!segment_meets_box(q, DVec3::new(3.0, 0.0, 0.0).recip(), &b));
    }

    #[test]
    fn geometric_spacing_keeps_the_tree_within_the_traversal_stack() {
        // Centroids at 1.2^i: every binned SAH split peels off only the few
        // largest, so without a depth bound the tree is ~n/3 deep and
        // traversal overran its fixed stack (an index panic).
        let boxes: Vec<Bounds3> = (0..2000)
            .map(|i| {
                let x = 1.2f64.powi(i);
                Bounds3::from_points([DVec3::new(x, 0.0, 0.0), DVec3::new(x, 1.0, 1.0)])
            })
            .collect();
        let (bvh, order) = Bvh::build(&boxes, 0.0);
        assert!(bvh.depth() < STACK, "depth {}", bvh.depth());
        let mut seen = vec![false; boxes.len()];
        let end = 1.2f64.powi(2000);
        bvh.any_on_segment(DVec3::new(-1.0, 0.5, 0.5), DVec3::new(end, 0.0, 0.0), |k| {
            seen[order[k as usize] as usize] = true;
            false
        });
        assert!(seen.iter().all(|&s| s));
        let volume = ConvexVolume::from_points(
            &[
                DVec3::new(-1.0, -1.0, -1.0),
                DVec3::new(2.0 * end, 2.0, 2.0),
            ],
            0.0,
        );
        let mut count = 0;
        let _ = bvh.try_for_each_in_volume(&volume, |_| {
            count += 1;
            ControlFlow::Continue(())
        });
        assert_eq!(count, boxes.len());
    }

    #[test]
    fn every_box_on_a_segment_is_visited() {
        // 1000 unit boxes on a line; a segment through all of them must be
        // able to reach each one.
        let boxes: Vec<Bounds3> = (0..1000)
            .map(|i| {
                let x = i as f64 * 2.0;
                Bounds3::from_points([DVec3::new(x, 0.0, 0.0), DVec3::new(x + 1.0, 1.0, 1.0)])
            })
            .collect();
        let (bvh, order) = Bvh::build(&boxes, 0.0);
        assert!(bvh.node_count() > 1);
        let mut seen = vec![false; boxes.len()];
        let found = bvh.any_on_segment(
            DVec3::new(-1.0, 0.5, 0.5),
            DVec3::new(2002.0, 0.0, 0.0),
            |k| {
                seen[order[k as usize] as usize] = true;
                false
            },
        );
        assert!(!found);
        assert!(seen.iter().all(|&s| s));
    }
}
