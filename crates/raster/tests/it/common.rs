//! Shared test helpers: a perspective camera and independent oracles
//! (ray casting and point-in-polygon in f64 at pixel centres).

use scanlux_geom::{DMat4, DVec2, DVec3, DVec4, newell_normal};
use scanlux_raster::{Polygon, Vertex};

/// A perspective camera at the eye-space origin looking down −z.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    pub width: u32,
    pub height: u32,
    pub fov_y: f64,
    pub near: f64,
    pub far: f64,
}

impl Camera {
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            fov_y: 60f64.to_radians(),
            near: 0.1,
            far: 100.0,
        }
    }

    /// The OpenGL perspective matrix (gluPerspective).
    pub fn clip_from_eye(&self) -> DMat4 {
        let f = 1.0 / (0.5 * self.fov_y).tan();
        let aspect = f64::from(self.width) / f64::from(self.height);
        let (n, fa) = (self.near, self.far);
        DMat4::from_cols(
            DVec4::new(f / aspect, 0.0, 0.0, 0.0),
            DVec4::new(0.0, f, 0.0, 0.0),
            DVec4::new(0.0, 0.0, (fa + n) / (n - fa), -1.0),
            DVec4::new(0.0, 0.0, 2.0 * fa * n / (n - fa), 0.0),
        )
    }

    /// Eye-space direction through continuous pixel position `(px, py)`.
    pub fn ray(&self, px: f64, py: f64) -> DVec3 {
        let t = (0.5 * self.fov_y).tan();
        let aspect = f64::from(self.width) / f64::from(self.height);
        DVec3::new(
            (2.0 * px / f64::from(self.width) - 1.0) * t * aspect,
            (1.0 - 2.0 * py / f64::from(self.height)) * t,
            -1.0,
        )
    }

    /// Vertices of an eye-space polygon, with attributes from `attr`.
    pub fn vertices<const N: usize>(
        &self,
        eye: &[DVec3],
        attr: impl Fn(DVec3) -> [f64; N],
    ) -> Vec<Vertex<N>> {
        let m = self.clip_from_eye();
        eye.iter()
            .map(|&p| Vertex::new(m * DVec4::new(p.x, p.y, p.z, 1.0), attr(p)))
            .collect()
    }

    /// Where the ray through `(px, py)` hits the polygon's plane, if the hit
    /// lies in front of the eye between the near and far planes and inside
    /// the polygon (non-zero winding).
    pub fn hit(&self, eye: &[DVec3], px: f64, py: f64) -> Option<DVec3> {
        let d = self.ray(px, py);
        let n = newell_normal(eye);
        let denom = n.dot(d);
        if denom == 0.0 {
            return None;
        }
        let t = n.dot(eye[0]) / denom;
        let p = d * t;
        let depth = -p.z;
        if !(t > 0.0 && depth >= self.near && depth <= self.far) {
            return None;
        }
        // Project along the dominant axis of the normal.
        let a = n.abs();
        let to2 = |v: DVec3| {
            if a.x >= a.y && a.x >= a.z {
                DVec2::new(v.y, v.z)
            } else if a.y >= a.z {
                DVec2::new(v.z, v.x)
            } else {
                DVec2::new(v.x, v.y)
            }
        };
        let outline: Vec<DVec2> = eye.iter().map(|&v| to2(v)).collect();
        (winding_number(&outline, to2(p)) != 0).then_some(p)
    }
}

/// Winding number of a closed 2D outline around `p`.
pub fn winding_number(outline: &[DVec2], p: DVec2) -> i32 {
    let n = outline.len();
    let mut w = 0;
    for i in 0..n {
        let (a, b) = (outline[i], outline[(i + 1) % n]);
        let side = (b - a).perp_dot(p - a);
        if a.y <= p.y {
            if b.y > p.y && side > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && side < 0.0 {
            w -= 1;
        }
    }
    w
}

/// Half-width of the band around a polygon outline where the 1/256 px
/// vertex snap (error ≤ 1/512 px per coordinate) may legitimately flip a
/// pixel centre: 0.01 px is five times that error. Pixels whose oracle
/// answer changes within this distance are not compared (and are counted,
/// so a test can bound how many were skipped).
pub const SNAP_MARGIN_PX: f64 = 0.01;

/// The oracle's answer at pixel `(i, j)`: `Some(inside)` when it is the same
/// at the centre and at the four points [`SNAP_MARGIN_PX`] away, `None` when
/// the centre is ambiguously close to an edge.
pub fn robust_inside(inside: impl Fn(f64, f64) -> bool, i: u32, j: u32) -> Option<bool> {
    let (x, y) = (f64::from(i) + 0.5, f64::from(j) + 0.5);
    let m = SNAP_MARGIN_PX;
    let c = inside(x, y);
    let same = [(m, 0.0), (-m, 0.0), (0.0, m), (0.0, -m)]
        .iter()
        .all(|&(dx, dy)| inside(x + dx, y + dy) == c);
    same.then_some(c)
}

/// Polygons referring to vertex lists, with face ids 0, 1, 2, …
pub fn polygons<const N: usize>(lists: &[Vec<Vertex<N>>]) -> Vec<Polygon<'_, N>> {
    lists
        .iter()
        .enumerate()
        .map(|(k, v)| Polygon::new(v, k as u32))
        .collect()
}

/// A vertex at pixel position `(px, py)` of a `w`×`h` image, at clip `w = 1`.
pub fn px_vertex<const N: usize>(px: f64, py: f64, w: u32, h: u32, attr: [f64; N]) -> Vertex<N> {
    Vertex::new(
        DVec4::new(
            2.0 * px / f64::from(w) - 1.0,
            1.0 - 2.0 * py / f64::from(h),
            0.0,
            1.0,
        ),
        attr,
    )
}
