//! The indirect light of a block of exact pixels on one plane, gathered
//! where it must be and interpolated where it may.
//!
//! The gather (`scanlux-radiosity`'s `Solution::indirect`) costs about a
//! millisecond per point in a furnished room, a hundred times the direct
//! light's exact evaluation, while the indirect illuminance is smooth over
//! a plane except near contacts. So over a screen block (first the
//! bounding box of the exact pixels of one plane's faces in a strip's
//! block of columns) the indirect is gathered at a 3 × 3 grid of nodes
//! (corners, edge midpoints, centre) and at the centres of the block's
//! four quarters. When the nodes' tensor-product quadratic (Lagrange)
//! interpolation agrees with the four quarter centres within `tolerance` ×
//! the local total (direct + indirect, per RGB channel), every pixel of the
//! block takes the interpolation; otherwise each quarter is a block in turn
//! (its corners, centre and an edge midpoint already gathered). Nodes need
//! not be shown (another surface may hide them) but must lie on one of the
//! plane's polygons; a block with a node off them splits. Blocks of 2 × 2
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
//! The test is an estimate, not a bound: a feature of the indirect that
//! passes between the nodes and the test points is smoothed over. The
//! measured error is in the render crate's README. `tolerance` 0 gathers
//! every pixel.
//!
//! Everything runs in a fixed order over one block, so the values are the
//! same for any thread count.

use std::sync::atomic::{AtomicU64, Ordering};

use scanlux_geom::DVec3;

use crate::shading::Irradiance;

/// One exact pixel of the block on the plane.
#[derive(Debug, Clone, Copy)]
pub(super) struct Point {
    /// The face it shows.
    pub(super) face: u32,
    /// Sample pixel (column, row).
    pub(super) pixel: (u32, u32),
    /// Its point on that face (m).
    pub(super) p: DVec3,
    /// Its direct irradiance (RGB lux, lux).
    pub(super) direct: Irradiance,
}

/// How a block's indirect values were found, for `--stats`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(super) struct FillCount {
    /// Gathers (at pixels shown or at nodes hidden behind other surfaces).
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
/// (on one of the plane's polygons, shown or not) and the gather there.
pub(super) trait PlaneAccess {
    /// The face of the plane whose polygon sample pixel `(i, j)`'s ray
    /// meets, and the point, if any.
    fn locate(&self, pixel: (u32, u32)) -> Option<(u32, DVec3)>;
    /// The indirect illuminance (RGB lux) at `p` on face `face`, on the
    /// side the camera sees.
    fn gather(&self, face: u32, p: DVec3) -> [f64; 3];
}

/// The indirect (RGB lux) at each of `points` (in their order), gathered
/// or interpolated within `tolerance` (module docs).
pub(super) fn fill(
    points: &[Point],
    tolerance: f64,
    plane: &impl PlaneAccess,
) -> (Vec<[f64; 3]>, FillCount) {
    let Some(mut block) = Block::new(points, plane) else {
        return (Vec::new(), FillCount::default());
    };
    if tolerance > 0.0 && points.len() > 4 {
        let (i0, j0, i1, j1) = block.bounds;
        block.refine([i0, j0, i1, j1], tolerance);
    }
    let mut count = FillCount::default();
    let mut values = Vec::with_capacity(points.len());
    for (k, pt) in points.iter().enumerate() {
        let v = match block.interp[k] {
            Some(v) if block.node(pt.pixel).is_none() => {
                count.interpolated += 1;
                v
            }
            // A shown pixel's point is on its face: always Some.
            _ => block.value(pt.pixel).unwrap_or([0.0; 3]),
        };
        values.push(v);
    }
    count.gathers = block.gathers;
    (values, count)
}

/// The plane's exact pixels of one block, indexed by pixel.
struct Block<'a, F> {
    points: &'a [Point],
    plane: &'a F,
    /// (i0, j0, i1, j1): the pixels' bounding box, inclusive.
    bounds: (u32, u32, u32, u32),
    /// Point index at each pixel of the box (row-major), if shown.
    slot: Vec<Option<usize>>,
    /// Gathered value at each pixel of the box: not yet, off the plane's
    /// polygons, or
    /// the value.
    gathered: Vec<Option<Option<[f64; 3]>>>,
    /// Interpolated values of the shown points.
    interp: Vec<Option<[f64; 3]>>,
    /// Gathers done.
    gathers: u64,
}

impl<'a, F: PlaneAccess> Block<'a, F> {
    fn new(points: &'a [Point], plane: &'a F) -> Option<Self> {
        let i0 = points.iter().map(|p| p.pixel.0).min()?;
        let j0 = points.iter().map(|p| p.pixel.1).min()?;
        let i1 = points.iter().map(|p| p.pixel.0).max()?;
        let j1 = points.iter().map(|p| p.pixel.1).max()?;
        let cells = (i1 - i0 + 1) as usize * (j1 - j0 + 1) as usize;
        let mut b = Self {
            points,
            plane,
            bounds: (i0, j0, i1, j1),
            slot: vec![None; cells],
            gathered: vec![None; cells],
            interp: vec![None; points.len()],
            gathers: 0,
        };
        for (k, pt) in points.iter().enumerate() {
            let c = b.cell(pt.pixel);
            b.slot[c] = Some(k);
        }
        Some(b)
    }

    /// Index of pixel `(i, j)` of the box.
    fn cell(&self, (i, j): (u32, u32)) -> usize {
        let (i0, j0, i1, _) = self.bounds;
        (j - j0) as usize * (i1 - i0 + 1) as usize + (i - i0) as usize
    }

    /// The gathered value at `pixel` if one was gathered there.
    fn node(&self, pixel: (u32, u32)) -> Option<[f64; 3]> {
        self.gathered[self.cell(pixel)].flatten()
    }

    /// The indirect gathered at `pixel`'s point of the plane (gathered
    /// once), or None when its ray misses the plane's polygons.
    fn value(&mut self, pixel: (u32, u32)) -> Option<[f64; 3]> {
        let c = self.cell(pixel);
        if let Some(v) = self.gathered[c] {
            return v;
        }
        let at = match self.slot[c] {
            Some(k) => Some((self.points[k].face, self.points[k].p)),
            None => self.plane.locate(pixel),
        };
        let v = at.map(|(face, p)| {
            self.gathers += 1;
            self.plane.gather(face, p)
        });
        self.gathered[c] = Some(v);
        v
    }

    /// The smallest direct irradiance of the shown points in `[ia, ja, ib,
    /// jb]`, per channel (the test's scale where a test pixel is hidden).
    fn least_direct(&self, [ia, ja, ib, jb]: [u32; 4]) -> [f64; 3] {
        let mut least = [f64::INFINITY; 3];
        for j in ja..=jb {
            for i in ia..=ib {
                if let Some(k) = self.slot[self.cell((i, j))] {
                    for (c, l) in least.iter_mut().enumerate() {
                        *l = l.min(self.points[k].direct[c]);
                    }
                }
            }
        }
        least
    }

    /// Interpolates the block `[ia, ja, ib, jb]` (pixels, inclusive) if its
    /// quarter centres agree with its nodes' interpolation, else refines
    /// each quarter (module docs).
    fn refine(&mut self, [ia, ja, ib, jb]: [u32; 4], tolerance: f64) {
        if ib - ia < 2 && jb - ja < 2 {
            // Every pixel is a corner: gathered.
            return;
        }
        let (mi, mj) = ((ia + ib) / 2, (ja + jb) / 2);
        let xs = nodes(ia, mi, ib);
        let ys = nodes(ja, mj, jb);
        if let Some(fit) = self.fit(&xs, &ys) {
            let quarters = [(ia + mi) / 2, (mi + ib) / 2];
            let rows = [(ja + mj) / 2, (mj + jb) / 2];
            let mut least = None;
            let agrees = rows.iter().all(|&j| {
                quarters.iter().all(|&i| {
                    let Some(at) = self.value((i, j)) else {
                        return false;
                    };
                    let direct = match self.slot[self.cell((i, j))] {
                        Some(k) => {
                            let d = self.points[k].direct;
                            [d[0], d[1], d[2]]
                        }
                        None => *least.get_or_insert_with(|| self.least_direct([ia, ja, ib, jb])),
                    };
                    let guess = fit.at(i, j);
                    (0..3).all(|c| (at[c] - guess[c]).abs() <= tolerance * (direct[c] + at[c]))
                })
            });
            if agrees {
                for j in ja..=jb {
                    for i in ia..=ib {
                        if let Some(k) = self.slot[self.cell((i, j))] {
                            self.interp[k].get_or_insert(fit.at(i, j));
                        }
                    }
                }
                return;
            }
        }
        let halves_i: &[[u32; 2]] = if ib - ia >= 2 {
            &[[ia, mi], [mi, ib]]
        } else {
            &[[ia, ib]]
        };
        let halves_j: &[[u32; 2]] = if jb - ja >= 2 {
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

    /// The nodes' values on the grid `xs × ys`, if every node is on the
    /// plane's polygons.
    fn fit(&mut self, xs: &[u32], ys: &[u32]) -> Option<Fit> {
        let mut values = Vec::with_capacity(xs.len() * ys.len());
        for &j in ys {
            for &i in xs {
                values.push(self.value((i, j))?);
            }
        }
        Some(Fit {
            xs: xs.to_vec(),
            ys: ys.to_vec(),
            values,
        })
    }
}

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
