//! Spans: the rasterizer's only output.

use crate::plane::{DEPTH, FIRST_ATTRIBUTE, INV_W, ScreenPlane};

/// A quantity along one row: `value(x) = at_origin + per_pixel·(x + ½)` at the
/// centre of pixel column `x`, evaluated directly (never accumulated).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct RowFunction {
    at_origin: f64,
    per_pixel: f64,
}

impl RowFunction {
    fn new(plane: &ScreenPlane, yc: f64) -> Self {
        Self {
            at_origin: plane.b * yc + plane.c,
            per_pixel: plane.a,
        }
    }

    fn at(&self, x: u32) -> f64 {
        self.per_pixel * (f64::from(x) + 0.5) + self.at_origin
    }
}

/// The pixels `x_start..x_end` of row `y` that one polygon covers, with what
/// is needed to evaluate depth and perspective-correct attributes at any of
/// their centres.
///
/// Guarantees: `x_start < x_end ≤ width`, `y < height` of the rasterizer that
/// produced it.
#[derive(Clone, Copy, Debug)]
pub struct Span<const N: usize> {
    /// Row, 0 at the top.
    pub y: u32,
    /// First covered column.
    pub x_start: u32,
    /// One past the last covered column.
    pub x_end: u32,
    /// The `face_id` of the polygon this span belongs to.
    pub face_id: u32,
    depth: RowFunction,
    inv_w: RowFunction,
    attr_w: [RowFunction; N],
}

/// Smallest `1/w` used when dividing attributes: only reached at pixel
/// centres the fixed-point snap (≤ 1/512 px) pushes past a near plane that is
/// itself at `w ≈ 0`, or inside non-planar outlines whose least-squares `1/w`
/// plane turns negative; it keeps the division finite instead of NaN (the
/// attribute there is meaningless and is clamped to the finite range).
const MIN_INV_W: f64 = f64::MIN_POSITIVE;

impl<const N: usize> Span<N> {
    /// `planes` holds depth, `1/w` and the `N` attribute planes (see
    /// `crate::plane::DEPTH`).
    pub(crate) fn new(
        y: u32,
        x_start: u32,
        x_end: u32,
        face_id: u32,
        planes: &[ScreenPlane],
    ) -> Self {
        let yc = f64::from(y) + 0.5;
        Self {
            y,
            x_start,
            x_end,
            face_id,
            depth: RowFunction::new(&planes[DEPTH], yc),
            inv_w: RowFunction::new(&planes[INV_W], yc),
            attr_w: std::array::from_fn(|k| RowFunction::new(&planes[FIRST_ATTRIBUTE + k], yc)),
        }
    }

    /// Number of pixels.
    pub fn len(&self) -> u32 {
        self.x_end - self.x_start
    }

    /// Always false for spans the rasterizer emits; present for symmetry with
    /// [`Span::len`].
    pub fn is_empty(&self) -> bool {
        self.x_end <= self.x_start
    }

    /// NDC depth `z/w` ∈ [−1, 1] (−1 at the near plane) at the centre of
    /// column `x`; affine in screen space.
    pub fn depth(&self, x: u32) -> f64 {
        self.depth.at(x)
    }

    /// `1/w` at the centre of column `x` (w is the clip-space `w`, the eye
    /// depth for an OpenGL perspective projection).
    pub fn inv_w(&self, x: u32) -> f64 {
        self.inv_w.at(x)
    }

    /// The perspective-correct attributes at the centre of column `x`:
    /// `(attr/w)(x) / (1/w)(x)`, both evaluated from the polygon's plane
    /// equations.
    pub fn attributes(&self, x: u32) -> [f64; N] {
        let w = 1.0 / self.inv_w.at(x).max(MIN_INV_W);
        let xc = f64::from(x) + 0.5;
        std::array::from_fn(|k| {
            let f = &self.attr_w[k];
            // `attr/w` is bounded on the image (module `plane`) and `w` is
            // finite, so the product is finite or ±∞, never NaN; ±∞ only
            // where `1/w` fell to [`MIN_INV_W`] (see there) and is clamped.
            ((f.per_pixel * xc + f.at_origin) * w).clamp(-f64::MAX, f64::MAX)
        })
    }
}
