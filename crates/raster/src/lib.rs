//! Polygon scanline rasterizer for scanlux.
//!
//! The classic half of scanlux, after Watkins' scanline algorithm as used by
//! Nishita, Okamura & Nakamae (1985): polygons are clipped and projected, their
//! edges go into an edge table bucketed by first scanline, an active edge list
//! is walked one scanline at a time, edges are paired into spans, hidden
//! surfaces are removed per scanline, and the visible spans are handed to a
//! [`SpanSink`]. It knows nothing about light or scenes.
//!
//! # Conventions
//! - Input positions are OpenGL-style clip coordinates `(x, y, z, w)`
//!   ([`Vertex::clip`]): `w > 0` in front of the eye; the visible volume is
//!   `−w ≤ x, y, z ≤ w`; NDC `y` points up.
//! - Pixel `(i, j)` covers `[i, i+1) × [j, j+1)` in continuous pixel
//!   coordinates and is sampled at its centre `(i + ½, j + ½)`; row `j = 0` is
//!   the top. NDC maps to pixels by `p_x = (X + 1)·W/2`, `p_y = (1 − Y)·H/2`.
//! - Attributes are `[f64; N]` per vertex, interpolated perspective-correctly;
//!   every polygon carries a caller's `face_id: u32`.
//! - Polygons are two-sided (no orientation culling).
//!
//! # Clipping
//! In homogeneous space, before dividing by `w` (module `clip`): against the
//! near plane `z = −w` and the far plane `z = w` exactly, and against side
//! planes [`GUARD_BAND_PX`] pixels outside the image (a guard band: ordinary
//! geometry is never side-clipped; the band only keeps projected coordinates
//! inside the fixed-point range). The two side planes of an axis imply
//! `w ≥ 0`, so a polygon crossing the eye plane is cut, never wrapped. Edge
//! crossings are computed from canonically ordered endpoints, so polygons
//! sharing an edge share its clipped vertices bit for bit.
//!
//! # Coverage and fill rule
//! Clipped vertices are snapped to 1/256 px (24.8 fixed point). From then on
//! everything is exact integer arithmetic (module `edge`):
//! - a row `j` belongs to an edge from `y_a` to `y_b > y_a` when
//!   `y_a ≤ j + ½ < y_b` (top inclusive, bottom exclusive);
//! - a pixel belongs to a span between crossings `x_l` and `x_r` when
//!   `x_l ≤ i + ½ < x_r` (left inclusive, right exclusive);
//! - spans are formed by the **non-zero winding rule**: pixel `i` is inside
//!   a polygon when the windings (+1 downward, −1 upward) of its edges crossing
//!   the row at or left of `i + ½` sum to non-zero. For simple polygons —
//!   convex or concave, either orientation — this is exactly the set of pixel
//!   centres inside; self-overlapping regions are filled once.
//!
//! This is the top-left rule at pixel centres: a centre exactly on an edge
//! shared by two polygons belongs to the polygon on its right (or, for a
//! horizontal edge, below), so it is drawn exactly once — no cracks, no double
//! hits — also after clipping.
//!
//! Polygons whose bounding box holds at most 16 row centres (module
//! `direct`) skip the active edge list: the same exact crossings are
//! evaluated row by row at set-up (for a triangle whose box holds at most
//! 16 centres, by testing each centre against its edges) and their spans
//! are bucketed by bands of 16 rows, so a sub-pixel triangle that covers no
//! centre is dropped before its planes are solved. Larger polygons go
//! through the edge table and the active edge list. Both paths give the
//! same pixels.
//!
//! # Hidden-surface removal
//! A one-row depth buffer ([`HiddenSurface::DepthRow`], the default): each
//! pixel of each span is depth-tested on NDC `z/w` (smaller is nearer; exact
//! ties go to the earlier polygon), then runs won by one polygon are emitted.
//! Chosen over span sorting because it is exact per pixel for interpenetrating
//! polygons without splitting spans at intersection lines, costs one compare
//! per covered pixel and one row of memory, and lets each visible pixel reach
//! the sink once (so shading never runs for hidden pixels). Removal acts
//! within one [`Rasterizer::rasterize`] call. [`HiddenSurface::Disabled`]
//! emits every polygon's spans (overdraw).
//!
//! # Interpolation
//! Depth `z/w`, `1/w` and `attribute/w` are affine in screen space for a
//! planar polygon; their planes are solved from the *unclipped* clip-space
//! vertices without dividing by `w` (`f_i = A·x_i + B·y_i + C·w_i`; Cramer's
//! rule for triangles, least squares for larger polygons — see the
//! module `plane`), and evaluated directly at every pixel centre:
//! `attribute = (attribute/w) / (1/w)`. Nothing is accumulated, so there is
//! no drift along long spans, clipping does not change the values, and the
//! result does not depend on the starting vertex. For polygons with more than
//! three vertices whose attributes are not linear over the surface, the
//! least-squares plane is a best fit; pass triangles to reproduce each
//! vertex's value.
//!
//! # Degenerate input
//! Fewer than 3 vertices, NaN/infinite coordinates or attributes, zero area
//! after snapping, polygons seen edge-on (singular planes, or planes that
//! would overflow on the image) and polygons that cover no pixel centre
//! (their bounding box holds none, or — for those converted at set-up, see
//! below — none inside) are dropped and counted in
//! [`RasterStats`]; nothing panics or overflows for any finite or non-finite
//! input. Clip coordinates of extreme magnitude (up to ±f64::MAX) are
//! rescaled by a power of two before the plane solve, so they rasterize like
//! their scaled-down equivalents.
//!
//! # Sinks
//! [`AttributeBuffer`] (attributes per pixel, e.g. a colour buffer),
//! [`FaceDepthBuffer`] (face id, depth, `1/w` and attributes per pixel, for
//! per-pixel exact shading: pass the world position as attributes) and
//! [`CountSink`] (hit counts, for tests).
//!
//! Written by hand: no Rust crate offers an exact fixed-point scanline
//! converter with an f64 attribute-plane span interface (tiny-skia fills 2D
//! paths without depth or attributes; euc rasterizes f32 triangles by
//! bounding-box barycentrics without clipping).

mod active;
mod clip;
mod direct;
mod edge;
mod edge_table;
mod error;
mod fixed;
mod hsr;
mod plane;
mod polygon;
mod rasterizer;
mod sink;
mod span;
mod stats;

pub use clip::GUARD_BAND_PX;
pub use error::RasterError;
pub use plane::ScreenPlane;
pub use polygon::{Polygon, Vertex};
pub use rasterizer::{HiddenSurface, MAX_DIMENSION, Rasterizer};
pub use sink::{AttributeBuffer, CountSink, FaceDepthBuffer, FaceSample, SpanSink};
pub use span::Span;
pub use stats::RasterStats;
