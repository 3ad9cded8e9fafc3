//! Brute-force oracles and random scenes, written independently of the
//! crate: they share no code with it (their own ray–polygon test with an
//! even-odd point-in-polygon rule, their own sampling).

#![allow(dead_code)]

use scanlux_geom::{DVec2, DVec3};

/// SplitMix64: a tiny deterministic generator, so tests need no dependency.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f()
    }
    pub fn vec_in(&mut self, lo: DVec3, hi: DVec3) -> DVec3 {
        DVec3::new(
            self.range(lo.x, hi.x),
            self.range(lo.y, hi.y),
            self.range(lo.z, hi.z),
        )
    }
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let v = self.vec_in(DVec3::splat(-1.0), DVec3::splat(1.0));
            let l = v.length();
            if l > 0.1 && l <= 1.0 {
                return v / l;
            }
        }
    }
}

/// Does the ray `p + u·(q − p)`, `u ∈ (U_EPS, 1 − U_EPS)`, cross the planar
/// polygon (concave allowed)? Plane intersection, then even-odd crossing
/// count in the plane's dominant-axis projection.
pub fn ray_hits_polygon(p: DVec3, q: DVec3, poly: &[DVec3]) -> bool {
    /// Ends of the oracle's open segment, as a fraction of its length.
    const U_EPS: f64 = 1e-13;
    let mut normal = DVec3::ZERO;
    for i in 1..poly.len() - 1 {
        normal += (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]);
    }
    let d = q - p;
    let denom = normal.dot(d);
    if denom == 0.0 {
        return false;
    }
    let u = normal.dot(poly[0] - p) / denom;
    if u <= U_EPS || u >= 1.0 - U_EPS {
        return false;
    }
    let x = p + d * u;
    let axis = normal.abs().max_position();
    let proj = |v: DVec3| match axis {
        0 => DVec2::new(v.y, v.z),
        1 => DVec2::new(v.z, v.x),
        _ => DVec2::new(v.x, v.y),
    };
    let xp = proj(x);
    let mut inside = false;
    let k = poly.len();
    for i in 0..k {
        let a = proj(poly[i]);
        let b = proj(poly[(i + 1) % k]);
        if (a.y > xp.y) != (b.y > xp.y) {
            let xi = a.x + (xp.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if xp.x < xi {
                inside = !inside;
            }
        }
    }
    inside
}

/// Brute-force visibility of point `q` from receiver `p` with normal `n`.
pub fn sees(p: DVec3, n: DVec3, q: DVec3, polys: &[Vec<DVec3>], ignore: Option<usize>) -> bool {
    if n.dot(q - p) <= 0.0 {
        return false;
    }
    !polys
        .iter()
        .enumerate()
        .any(|(i, poly)| Some(i) != ignore && ray_hits_polygon(p, q, poly))
}

/// The oracle's visible intervals of `a + t(b − a)`: `samples + 1` equally
/// spaced samples, every change of visibility between neighbours located by
/// bisection to 1e-14.
pub fn oracle_intervals(
    p: DVec3,
    n: DVec3,
    a: DVec3,
    b: DVec3,
    polys: &[Vec<DVec3>],
    samples: usize,
) -> Vec<(f64, f64)> {
    let vis = |t: f64| sees(p, n, a + (b - a) * t, polys, None);
    let mut out = Vec::new();
    let mut prev = vis(0.0);
    let mut start = if prev { Some(0.0) } else { None };
    for k in 1..=samples {
        let t = k as f64 / samples as f64;
        let now = vis(t);
        if now != prev {
            let (mut lo, mut hi) = ((k - 1) as f64 / samples as f64, t);
            while hi - lo > 1e-14 {
                let mid = 0.5 * (lo + hi);
                if vis(mid) == prev {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let edge = 0.5 * (lo + hi);
            if now {
                start = Some(edge);
            } else if let Some(s) = start.take() {
                out.push((s, edge));
            }
            prev = now;
        }
    }
    if let Some(s) = start {
        out.push((s, 1.0));
    }
    out
}

pub fn total_length(iv: &[(f64, f64)]) -> f64 {
    iv.iter().map(|(a, b)| b - a).sum()
}

/// Shortest interval or gap of a sorted interval list within [0, 1].
pub fn shortest_feature(iv: &[(f64, f64)]) -> f64 {
    let mut m = f64::INFINITY;
    for (i, &(a, b)) in iv.iter().enumerate() {
        m = m.min(b - a);
        if i > 0 {
            m = m.min(a - iv[i - 1].1);
        }
    }
    m
}

/// A random triangle with centre in the box and size in [smin, smax].
pub fn random_triangle(rng: &mut Rng, lo: DVec3, hi: DVec3, smin: f64, smax: f64) -> Vec<DVec3> {
    let c = rng.vec_in(lo, hi);
    let s = rng.range(smin, smax);
    (0..3).map(|_| c + rng.unit() * s).collect()
}

/// The parallelogram `o + u·e1 + v·e2`, u, v ∈ [0, 1].
#[derive(Clone, Copy, Debug)]
pub struct Parallelogram {
    pub o: DVec3,
    pub e1: DVec3,
    pub e2: DVec3,
}

impl Parallelogram {
    /// Its vertices in the order o, o+e1, o+e1+e2, o+e2.
    pub fn vertices(&self) -> Vec<DVec3> {
        vec![
            self.o,
            self.o + self.e1,
            self.o + self.e1 + self.e2,
            self.o + self.e2,
        ]
    }
}

/// The oracle's visible area of the parallelogram `o + u·e1 + v·e2`
/// (u, v ∈ [0, 1]) seen from `p` (normal `n`), by adaptive 2-D sampling:
/// a `base`×`base` grid, cells split while their five samples (corners and
/// centre) disagree, to `depth` levels. Returns (area, bound): cells still
/// mixed at the last level count their sampled fraction and add their area
/// to the error bound. `weight(cell)` turns a cell (4 corners) into the
/// quantity integrated (its area for geometry, its exact kernel for light).
pub fn oracle_area(
    p: DVec3,
    n: DVec3,
    source: &Parallelogram,
    polys: &[Vec<DVec3>],
    base: usize,
    depth: u32,
    weight: &dyn Fn(&[DVec3; 4]) -> f64,
) -> (f64, f64) {
    let Parallelogram { o, e1, e2 } = *source;
    let at = |u: f64, v: f64| o + e1 * u + e2 * v;
    let vis = |u: f64, v: f64| sees(p, n, at(u, v), polys, None);
    let mut total = 0.0;
    let mut bound = 0.0;
    let h = 1.0 / base as f64;
    let mut stack: Vec<(f64, f64, f64, u32)> = Vec::new();
    for i in 0..base {
        for j in 0..base {
            stack.push((i as f64 * h, j as f64 * h, h, 0));
        }
    }
    while let Some((u, v, s, d)) = stack.pop() {
        let samples = [
            vis(u, v),
            vis(u + s, v),
            vis(u + s, v + s),
            vis(u, v + s),
            vis(u + 0.5 * s, v + 0.5 * s),
        ];
        let seen = samples.iter().filter(|&&x| x).count();
        let cell = [at(u, v), at(u + s, v), at(u + s, v + s), at(u, v + s)];
        if seen == 5 {
            total += weight(&cell);
        } else if seen == 0 {
        } else if d < depth {
            let hs = 0.5 * s;
            stack.push((u, v, hs, d + 1));
            stack.push((u + hs, v, hs, d + 1));
            stack.push((u, v + hs, hs, d + 1));
            stack.push((u + hs, v + hs, hs, d + 1));
        } else {
            let w = weight(&cell);
            total += w * seen as f64 / 5.0;
            bound += w.abs();
        }
    }
    (total, bound)
}

pub fn poly_area(poly: &[DVec3]) -> f64 {
    let mut s = DVec3::ZERO;
    for i in 1..poly.len().saturating_sub(1) {
        s += (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]);
    }
    0.5 * s.length()
}

/// The six faces of the box [lo, hi], outward counter-clockwise.
pub fn box_faces(lo: DVec3, hi: DVec3) -> Vec<Vec<DVec3>> {
    let c = |i: usize| {
        DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    [
        [0, 4, 6, 2],
        [1, 3, 7, 5],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 2, 3, 1],
        [4, 5, 7, 6],
    ]
    .iter()
    .map(|f| f.iter().map(|&i| c(i)).collect())
    .collect()
}

/// A room `size` (x, y up, z) with inward-facing walls, floor and ceiling
/// tiled in `tile`-metre quads, and `clutter` random boxes (tables, cabinets,
/// shelves) standing on the floor or hanging on walls.
pub fn room(rng: &mut Rng, size: DVec3, tile: f64, clutter: usize) -> Vec<Vec<DVec3>> {
    let mut faces = Vec::new();
    // A tiled rectangle: origin, two edge vectors (the normal is e1 × e2).
    let mut tiled = |o: DVec3, e1: DVec3, e2: DVec3| {
        let n1 = (e1.length() / tile).ceil().max(1.0) as usize;
        let n2 = (e2.length() / tile).ceil().max(1.0) as usize;
        for i in 0..n1 {
            for j in 0..n2 {
                let (u0, u1) = (i as f64 / n1 as f64, (i + 1) as f64 / n1 as f64);
                let (v0, v1) = (j as f64 / n2 as f64, (j + 1) as f64 / n2 as f64);
                faces.push(vec![
                    o + e1 * u0 + e2 * v0,
                    o + e1 * u1 + e2 * v0,
                    o + e1 * u1 + e2 * v1,
                    o + e1 * u0 + e2 * v1,
                ]);
            }
        }
    };
    let (x, y, z) = (size.x, size.y, size.z);
    let ex = DVec3::new(x, 0.0, 0.0);
    let ey = DVec3::new(0.0, y, 0.0);
    let ez = DVec3::new(0.0, 0.0, z);
    tiled(DVec3::ZERO, ez, ex); // floor, normal +y
    tiled(ey, ex, ez); // ceiling, normal −y
    tiled(DVec3::ZERO, ex, ey); // wall z = 0, normal +z
    tiled(ez, ey, ex); // wall z = z, normal −z
    tiled(DVec3::ZERO, ey, ez); // wall x = 0, normal +x
    tiled(ex, ez, ey); // wall x = x, normal −x
    for _ in 0..clutter {
        let w = rng.range(0.2, 1.2);
        let d = rng.range(0.2, 1.0);
        let h = rng.range(0.3, 1.8);
        let cx = rng.range(0.2, x - 0.2 - w);
        let cz = rng.range(0.2, z - 0.2 - d);
        let base = if rng.f() < 0.3 {
            rng.range(0.5, 1.5)
        } else {
            0.0
        };
        faces.extend(box_faces(
            DVec3::new(cx, base, cz),
            DVec3::new(cx + w, (base + h).min(y - 0.3), cz + d),
        ));
    }
    faces
}

/// A point strictly inside face `poly` (convex), from random barycentrics.
pub fn point_on(rng: &mut Rng, poly: &[DVec3]) -> DVec3 {
    let k = 1 + (rng.next_u64() as usize) % (poly.len() - 2);
    let (a, b, c) = (poly[0], poly[k], poly[k + 1]);
    let (mut u, mut v) = (rng.range(0.01, 0.99), rng.range(0.01, 0.99));
    if u + v > 0.98 {
        u = 0.98 - u * 0.5;
        v = 0.98 - u - 0.005;
        v = v.max(0.005);
    }
    a + (b - a) * u + (c - a) * v
}

/// Newell unit normal of a polygon.
pub fn normal_of(poly: &[DVec3]) -> DVec3 {
    let mut s = DVec3::ZERO;
    for i in 1..poly.len() - 1 {
        s += (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]);
    }
    s.normalize()
}

/// Gauss–Legendre nodes and weights on [−1, 1], 8 points.
const GL8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_2, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_2, 0.101_228_536_290_376_26),
];

/// Illuminance (lux) at `p` (normal `n`) from the parts `intervals` of the
/// linear source a→b of intensity `i_cd_per_m` (cd/m, perpendicular to the
/// axis), by composite Gauss–Legendre quadrature of the defining integral
/// dE = I·sin θ·max(0, n·(Q − P))/r³ dl: independent of the kernels.
pub fn linear_quadrature(
    p: DVec3,
    n: DVec3,
    a: DVec3,
    b: DVec3,
    i_cd_per_m: f64,
    intervals: &[(f64, f64)],
) -> f64 {
    const PANELS: usize = 64;
    let len = (b - a).length();
    let u = (b - a) / len;
    let f = |t: f64| {
        let q = a + (b - a) * t;
        let d = q - p;
        let r = d.length();
        let sin_theta = u.cross(d).length() / r;
        i_cd_per_m * sin_theta * n.dot(d).max(0.0) / (r * r * r)
    };
    let mut total = 0.0;
    for &(t0, t1) in intervals {
        let h = (t1 - t0) / PANELS as f64;
        for k in 0..PANELS {
            let c = t0 + (k as f64 + 0.5) * h;
            for (x, w) in GL8 {
                total += w * 0.5 * h * f(c + 0.5 * h * x);
            }
        }
    }
    total * len
}

/// Illuminance (lux) at `p` (normal `n`) from the planar cell `cell` (four
/// corners of a parallelogram) of luminance `ls` (cd/m²) with lit-side
/// normal `ns`, by 8×8 Gauss–Legendre quadrature of
/// Ls·cos θ·cos θ'/r² dA: independent of the kernels.
pub fn cell_quadrature(p: DVec3, n: DVec3, cell: &[DVec3; 4], ns: DVec3, ls: f64) -> f64 {
    let o = cell[0];
    let e1 = cell[1] - cell[0];
    let e2 = cell[3] - cell[0];
    let jac = e1.cross(e2).length();
    let mut total = 0.0;
    for (x, wx) in GL8 {
        for (y, wy) in GL8 {
            let q = o + e1 * (0.5 + 0.5 * x) + e2 * (0.5 + 0.5 * y);
            let d = q - p;
            let r2 = d.length_squared();
            let r = r2.sqrt();
            let cos_r = n.dot(d).max(0.0) / r;
            let cos_s = (-ns.dot(d)).max(0.0) / r;
            total += 0.25 * wx * wy * ls * cos_r * cos_s / r2;
        }
    }
    total * jac
}
