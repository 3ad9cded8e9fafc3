//! The indirect light of the pixels of one plane in one screen block,
//! gathered where it must be and interpolated where it may.
//!
//! The gather (`scanlux-radiosity`'s `Solution::indirect`) costs about a
//! millisecond per point in a furnished room, a hundred times the direct
//! light's exact evaluation, while the indirect illuminance is smooth over
//! a plane except near contacts. So over a screen block (first a square of
//! the image's fixed grid, then its quarters) the indirect is gathered at a
//! 3 × 3 grid of nodes (corners, edge midpoints, centre) and at the centres
//! of the block's four quarters. When the nodes' tensor-product quadratic
//! (Lagrange) interpolation agrees with the four quarter centres within
//! `tolerance` × the local total there (direct + indirect, per RGB
//! channel), every pixel of the block takes the interpolation; otherwise
//! each quarter is a block in turn (its corners, centre and an edge
//! midpoint already gathered), or, when the misfit at the quarter centres
//! is the same along one axis and differs along the other (a feature along
//! a straight edge, such as the corner of two walls, where the indirect
//! curves like d·ln d across the edge), each half across the other axis
//! only, so that blocks along the edge keep their length ([`ANISOTROPY`];
//! 640 × 480 on the shipped room: 34 455 → 30 207 gathers, the error
//! against gathering every pixel unchanged). Nodes and tests are the points of the
//! plane's polygons on the pixels' rays, shown or hidden by other surfaces.
//! Where the polygons end inside a block (a floor meeting a wall, a table
//! top's edge), nodes beyond the edge are off them and are not gathered:
//! the fit is the tensor-product Lagrange interpolation through the
//! largest sub-grid of nodes on them (at least 2 × 2; bilinear or
//! quadratic × linear, extrapolating toward the edge), and the tests are
//! the quarter centres and the nodes left out, each one off the polygons
//! replaced by the first pixel on them toward the block's centre, where
//! the extrapolation is least sure; at least [`MIN_TESTS`] of them. (Before
//! this, every block with a node off the polygons split, and bands of
//! gathered pixels lined every polygon edge in view: at 640 × 480 on the
//! shipped room, 48 888 gathers against 34 455 now.) Blocks of 2 × 2
//! pixels or less are gathered whole, and gathered pixels keep their own
//! values.
//!
//! One plane, not one face: exports split a wall into many triangles, and
//! E_indirect (incident light) is continuous across the edges between
//! coplanar faces whatever their materials; each pixel still takes its own
//! face's ρ. (The gather itself steps a little at the edges of the
//! solution's elements, which differ between faces; interpolation smooths
//! those steps.)
//!
//! A pixel's value depends only on the block grid, the plane and the
//! tolerance, never on which other pixels are asked for: nodes and tests
//! are located from the pixel rays and their direct light evaluated there,
//! and blocks without a pixel asked for are skipped. So a tile (or band)
//! of a frame gets the bytes the whole frame has, and the values are the
//! same for any thread count.
//!
//! The test is an estimate, not a bound: a feature of the indirect that
//! passes between the nodes and the test points is smoothed over. The
//! measured error is in the render crate's README. `tolerance` 0 gathers
//! every pixel.

use std::sync::atomic::{AtomicU64, Ordering};

use scanlux_geom::DVec3;

use scanlux_photometry::luminance as lux;

use crate::shading::Irradiance;

/// One pixel asked for, on the plane.
#[derive(Debug, Clone, Copy)]
pub(super) struct Point {
    /// The face it shows.
    pub(super) face: u32,
    /// Sample pixel (column, row).
    pub(super) pixel: (u32, u32),
    /// Its point on that face (m).
    pub(super) p: DVec3,
    /// Its direct irradiance (RGB lux, lux), for the caller's shading (the
    /// fill's tests evaluate their own at their points, so that nothing
    /// depends on which pixels are asked for).
    pub(super) direct: Irradiance,
}

/// How a block's indirect values were found, for `--stats`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(super) struct FillCount {
    /// Gathers (at pixels asked for, or at nodes and tests).
    pub(super) gathers: u64,
    /// Pixels interpolated.
    pub(super) interpolated: u64,
}

/// [`FillCount`]s summed over blocks (any order: sums of integers).
#[derive(Debug, Default)]
pub(super) struct FillCounter {
    gathers: AtomicU64,
    interpolated: AtomicU64,
}

impl FillCounter {
    /// Adds one block's counts.
    pub(super) fn add(&self, c: FillCount) {
        self.gathers.fetch_add(c.gathers, Ordering::Relaxed);
        self.interpolated
            .fetch_add(c.interpolated, Ordering::Relaxed);
    }

    /// The counts so far.
    pub(super) fn get(&self) -> FillCount {
        FillCount {
            gathers: self.gathers.load(Ordering::Relaxed),
            interpolated: self.interpolated.load(Ordering::Relaxed),
        }
    }
}

/// How the fill reaches the plane: the face and point seen through a pixel
/// (on one of the plane's polygons, shown or not), and the light there.
pub(super) trait PlaneAccess {
    /// The face of the plane whose polygon sample pixel `(i, j)`'s ray
    /// meets, and the point, if any.
    fn locate(&self, pixel: (u32, u32)) -> Option<(u32, DVec3)>;
    /// The indirect illuminance (RGB lux) at `p` on face `face`, on the
    /// side the camera sees.
    fn gather(&self, face: u32, p: DVec3) -> [f64; 3];
    /// The direct irradiance (RGB lux) at `p` on face `face`, on that side.
    fn direct(&self, face: u32, p: DVec3) -> [f64; 3];
}

/// The indirect (RGB lux) at each of `points` (in their order, all in the
/// block `[i0, j0, i1, j1]` of sample pixels, inclusive), gathered or
/// interpolated within `tolerance` (module docs).
pub(super) fn fill(
    points: &[Point],
    block: [u32; 4],
    tolerance: f64,
    plane: &impl PlaneAccess,
) -> (Vec<[f64; 3]>, FillCount) {
    let mut b = Block::new(points, block, plane);
    if tolerance > 0.0 {
        b.refine(block, tolerance);
    }
    let mut count = FillCount::default();
    let mut values = Vec::with_capacity(points.len());
    for pt in points {
        let c = b.cell(pt.pixel);
        let v = match (b.gathered[c], b.interp[c]) {
            (Some(Some(v)), _) => v,
            (_, Some(v)) => {
                count.interpolated += 1;
                v
            }
            // Not a node and in no accepted block: gathered at the point it
            // shows, on its own face (as every pixel was before the fill;
            // tolerance 0 gives those bytes).
            _ => {
                b.gathers += 1;
                plane.gather(pt.face, pt.p)
            }
        };
        values.push(v);
    }
    count.gathers = b.gathers;
    (values, count)
}

/// Fewest test gathers a block needs to be interpolated. All four quarter
/// centres are tests, except where one falls on a node (blocks under 4
/// pixels a side): two keep a check on each side of the centre in one
/// direction at least.
const MIN_TESTS: usize = 2;

/// The plane's pixels of one block of the grid, indexed by pixel.
struct Block<'a, F> {
    plane: &'a F,
    /// (i0, j0, i1, j1), inclusive.
    bounds: [u32; 4],
    /// Whether each pixel of the block (row-major) is asked for.
    asked: Vec<bool>,
    /// Face and point at each pixel: not yet, off the plane's polygons,
    /// or found.
    placed: Vec<Option<Option<(u32, DVec3)>>>,
    /// Gathered value at each pixel: not yet, off the polygons, or the
    /// value.
    gathered: Vec<Option<Option<[f64; 3]>>>,
    /// Interpolated values.
    interp: Vec<Option<[f64; 3]>>,
    /// Gathers done.
    gathers: u64,
}

impl<'a, F: PlaneAccess> Block<'a, F> {
    fn new(points: &[Point], bounds: [u32; 4], plane: &'a F) -> Self {
        let [i0, j0, i1, j1] = bounds;
        let cells = (i1 - i0 + 1) as usize * (j1 - j0 + 1) as usize;
        let mut b = Self {
            plane,
            bounds,
            asked: vec![false; cells],
            placed: vec![None; cells],
            gathered: vec![None; cells],
            interp: vec![None; cells],
            gathers: 0,
        };
        for pt in points {
            let c = b.cell(pt.pixel);
            b.asked[c] = true;
        }
        b
    }

    /// Index of pixel `(i, j)` of the block.
    fn cell(&self, (i, j): (u32, u32)) -> usize {
        let [i0, j0, i1, _] = self.bounds;
        (j - j0) as usize * (i1 - i0 + 1) as usize + (i - i0) as usize
    }

    /// The face and point of the plane's polygons on `pixel`'s ray (found
    /// once), if any.
    fn place(&mut self, pixel: (u32, u32)) -> Option<(u32, DVec3)> {
        let c = self.cell(pixel);
        if let Some(at) = self.placed[c] {
            return at;
        }
        let at = self.plane.locate(pixel);
        self.placed[c] = Some(at);
        at
    }

    /// The indirect gathered at `pixel`'s point of the plane (gathered
    /// once), or None when its ray misses the plane's polygons.
    fn value(&mut self, pixel: (u32, u32)) -> Option<[f64; 3]> {
        let c = self.cell(pixel);
        if let Some(v) = self.gathered[c] {
            return v;
        }
        let v = self.place(pixel).map(|(face, p)| {
            self.gathers += 1;
            self.plane.gather(face, p)
        });
        self.gathered[c] = Some(v);
        v
    }

    /// Is any pixel of `[ia, ja, ib, jb]` asked for?
    fn any_asked(&self, [ia, ja, ib, jb]: [u32; 4]) -> bool {
        (ja..=jb).any(|j| (ia..=ib).any(|i| self.asked[self.cell((i, j))]))
    }

    /// Interpolates the block `[ia, ja, ib, jb]` (pixels, inclusive) if its
    /// quarter centres agree with its nodes' interpolation, else refines
    /// each quarter (module docs). Blocks with no pixel asked for are left.
    fn refine(&mut self, [ia, ja, ib, jb]: [u32; 4], tolerance: f64) {
        if (ib - ia < 2 && jb - ja < 2) || !self.any_asked([ia, ja, ib, jb]) {
            // Every pixel a corner (gathered when asked for), or nothing
            // asked for.
            return;
        }
        let (mi, mj) = ((ia + ib) / 2, (ja + jb) / 2);
        let xs = nodes(ia, mi, ib);
        let ys = nodes(ja, mj, jb);
        let mut split = (true, true);
        let fit = self.fit(&xs, &ys);
        if let Some(fit) = fit {
            match self.check(&fit, [ia, ja, ib, jb], tolerance) {
                Check::Fails(axes) => split = axes,
                Check::Agrees => {
                    self.interpolate(&fit, [ia, ja, ib, jb]);
                    return;
                }
            }
        }
        // Cut across where the misfit varies (both ways unless it varies
        // along one axis only, or when an axis cannot be cut).
        let (can_i, can_j) = (ib - ia >= 2, jb - ja >= 2);
        let (mut cut_i, mut cut_j) = (split.0 && can_i, split.1 && can_j);
        if !cut_i && !cut_j {
            (cut_i, cut_j) = (can_i, can_j);
        }
        let halves_i: &[[u32; 2]] = if cut_i {
            &[[ia, mi], [mi, ib]]
        } else {
            &[[ia, ib]]
        };
        let halves_j: &[[u32; 2]] = if cut_j {
            &[[ja, mj], [mj, jb]]
        } else {
            &[[ja, jb]]
        };
        for &[a, b] in halves_j {
            for &[c, d] in halves_i {
                self.refine([c, a, d, b], tolerance);
            }
        }
    }

    /// Every asked pixel of `[ia, ja, ib, jb]` not yet interpolated takes
    /// `fit`'s value.
    fn interpolate(&mut self, fit: &Fit, [ia, ja, ib, jb]: [u32; 4]) {
        for j in ja..=jb {
            for i in ia..=ib {
                let c = self.cell((i, j));
                if self.asked[c] && self.interp[c].is_none() {
                    // Light is never negative; an extrapolation toward an
                    // edge could overshoot below zero.
                    self.interp[c] = Some(fit.at(i, j).map(|v| v.max(0.0)));
                }
            }
        }
    }

    /// Whether `fit` agrees within `tolerance` with the gathers at its
    /// block's test points, at least [`MIN_TESTS`] of them, and if not,
    /// which axes to cut the block across. The tests: the four quarter
    /// centres and the grid nodes the fit leaves out, each replaced, when
    /// off the plane's polygons, by the first pixel on them on the way
    /// from it to the block's centre (where an extrapolated fit is least
    /// sure). Every test is gathered (the quartered block's children reuse
    /// them as nodes), so the misfit's pattern can choose the cut.
    fn check(&mut self, fit: &Fit, [ia, ja, ib, jb]: [u32; 4], tolerance: f64) -> Check {
        let (mi, mj) = ((ia + ib) / 2, (ja + jb) / 2);
        let is_node = |fit: &Fit, (i, j): (u32, u32)| fit.xs.contains(&i) && fit.ys.contains(&j);
        let mut tests = Vec::with_capacity(12);
        for j in [(ja + mj) / 2, (mj + jb) / 2] {
            for i in [(ia + mi) / 2, (mi + ib) / 2] {
                tests.push((i, j));
            }
        }
        for j in nodes(ja, mj, jb) {
            for i in nodes(ia, mi, ib) {
                tests.push((i, j));
            }
        }
        // Points off the polygons are replaced by the first on them toward
        // the centre; the fit's own nodes check nothing.
        let mut checks = Vec::with_capacity(tests.len());
        for t in tests {
            let at = match self.place(t) {
                Some(_) => Some(t),
                None => self.first_on_toward(t, (mi, mj)),
            };
            if let Some(q) = at
                && !is_node(fit, q)
            {
                checks.push(q);
            }
        }
        let mut tests = checks;
        tests.sort_unstable();
        tests.dedup();
        if tests.len() < MIN_TESTS {
            return Check::Fails((true, true));
        }
        let quarters =
            [(ia + mi) / 2, (mi + ib) / 2].map(|i| [(ja + mj) / 2, (mj + jb) / 2].map(|j| (i, j)));
        // Signed misfit in lux (relative to the local total) at the four
        // quarter centres, where each is a test on the polygons.
        let mut misfit = [[None::<f64>; 2]; 2];
        let mut agrees = true;
        for (i, j) in tests {
            let (Some((face, p)), Some(at)) = (self.place((i, j)), self.value((i, j))) else {
                return Check::Fails((true, true));
            };
            let direct = self.plane.direct(face, p);
            let guess = fit.at(i, j);
            agrees &= (0..3).all(|c| (at[c] - guess[c]).abs() <= tolerance * (direct[c] + at[c]));
            for (a, column) in quarters.iter().enumerate() {
                for (b, &q) in column.iter().enumerate() {
                    if q == (i, j) {
                        let total = (lux(direct) + lux(at)).max(f64::MIN_POSITIVE);
                        misfit[a][b] = Some((lux(guess) - lux(at)) / total);
                    }
                }
            }
        }
        if agrees {
            return Check::Agrees;
        }
        // A misfit the same down each column (not varying with j) means a
        // feature running along j: cut across i only; and vice versa.
        let [[Some(a0), Some(a1)], [Some(b0), Some(b1)]] = misfit else {
            return Check::Fails((true, true));
        };
        let along_j = (a0 - a1).abs() + (b0 - b1).abs();
        let along_i = (a0 - b0).abs() + (a1 - b1).abs();
        if along_j <= ANISOTROPY * along_i {
            Check::Fails((true, false))
        } else if along_i <= ANISOTROPY * along_j {
            Check::Fails((false, true))
        } else {
            Check::Fails((true, true))
        }
    }

    /// The first pixel on the plane's polygons on the integer line from
    /// `from` (excluded) to `to` (included), if any.
    fn first_on_toward(&mut self, from: (u32, u32), to: (u32, u32)) -> Option<(u32, u32)> {
        let (di, dj) = (
            i64::from(to.0) - i64::from(from.0),
            i64::from(to.1) - i64::from(from.1),
        );
        let n = di.abs().max(dj.abs());
        (1..=n)
            .map(|s| {
                (
                    (i64::from(from.0) + di * s / n) as u32,
                    (i64::from(from.1) + dj * s / n) as u32,
                )
            })
            .find(|&q| self.place(q).is_some())
    }

    /// The interpolation through the nodes of `xs × ys` on the plane's
    /// polygons: all of them when every node is on them (tensor-product
    /// quadratic), else the largest sub-grid of at least 2 × 2 nodes that
    /// is (it extrapolates toward the polygons' edge; [`Block::check`]
    /// tests it there). Nodes are located before any is gathered.
    fn fit(&mut self, xs: &[u32], ys: &[u32]) -> Option<Fit> {
        let mut on = Vec::with_capacity(xs.len() * ys.len());
        for &j in ys {
            for &i in xs {
                on.push(self.place((i, j)).is_some());
            }
        }
        let (sx, sy) = largest_sub_grid(xs.len(), ys.len(), &on)?;
        let xs: Vec<u32> = sx.iter().map(|&a| xs[a]).collect();
        let ys: Vec<u32> = sy.iter().map(|&b| ys[b]).collect();
        let mut values = Vec::with_capacity(xs.len() * ys.len());
        for &j in &ys {
            for &i in &xs {
                values.push(self.value((i, j))?);
            }
        }
        Some(Fit { xs, ys, values })
    }
}

/// The index subsets of `0..nx` and `0..ny` (each the whole axis or, of
/// three nodes, two of them; a block one pixel wide has one node on that
/// axis) whose grid is all `on` (row-major over `ny × nx`) with the most
/// nodes; among equals, the first in the order tried (whole, then leaving
/// out the last, the first, the middle index). None when no such grid is
/// all on.
fn largest_sub_grid(nx: usize, ny: usize, on: &[bool]) -> Option<(Vec<usize>, Vec<usize>)> {
    let subsets = |n: usize| -> Vec<Vec<usize>> {
        let all: Vec<usize> = (0..n).collect();
        let mut v = vec![all.clone()];
        if n == 3 {
            v.extend([vec![0, 1], vec![1, 2], vec![0, 2]]);
        }
        v
    };
    let mut best: Option<(Vec<usize>, Vec<usize>)> = None;
    for sy in subsets(ny) {
        for sx in &subsets(nx) {
            let all_on = sy.iter().all(|&b| sx.iter().all(|&a| on[b * nx + a]));
            let size = sx.len() * sy.len();
            if all_on
                && best
                    .as_ref()
                    .is_none_or(|(bx, by)| size > bx.len() * by.len())
            {
                best = Some((sx.clone(), sy.clone()));
            }
        }
    }
    best
}

/// What a block's tests say of its fit.
enum Check {
    /// Every test agrees.
    Agrees,
    /// Some disagree: cut across i, across j (one or both).
    Fails((bool, bool)),
}

/// A block is cut across one axis only when its quarter centres' misfit
/// varies along the other at most this fraction as much.
///
/// Reason: a feature along a straight edge (two walls' corner) leaves the
/// same misfit all along it; cutting across it alone keeps the halves'
/// full length along it, where the field is smooth.
const ANISOTROPY: f64 = 0.25;

/// The distinct values of `a ≤ m ≤ b`, in order.
fn nodes(a: u32, m: u32, b: u32) -> Vec<u32> {
    let mut v = vec![a, m, b];
    v.dedup();
    v
}

/// Tensor-product Lagrange interpolation through values on a grid of at
/// most 3 × 3 pixel nodes.
struct Fit {
    xs: Vec<u32>,
    ys: Vec<u32>,
    /// Row-major over (ys, xs).
    values: Vec<[f64; 3]>,
}

impl Fit {
    /// The interpolation at pixel `(i, j)`.
    fn at(&self, i: u32, j: u32) -> [f64; 3] {
        let wx = lagrange(&self.xs, i);
        let wy = lagrange(&self.ys, j);
        let mut out = [0.0; 3];
        for (b, wb) in wy.iter().enumerate() {
            for (a, wa) in wx.iter().enumerate() {
                let v = self.values[b * self.xs.len() + a];
                for c in 0..3 {
                    out[c] += wa * wb * v[c];
                }
            }
        }
        out
    }
}

/// Lagrange basis weights of distinct `nodes` at `x`.
fn lagrange(nodes: &[u32], x: u32) -> Vec<f64> {
    let x = f64::from(x);
    nodes
        .iter()
        .enumerate()
        .map(|(a, &xa)| {
            nodes
                .iter()
                .enumerate()
                .filter(|&(c, _)| c != a)
                .map(|(_, &xc)| (x - f64::from(xc)) / (f64::from(xa) - f64::from(xc)))
                .product()
        })
        .collect()
}

#[cfg(test)]
mod tests;
