//! Diffuse interreflection for scanlux: hierarchical radiosity with exact
//! point-to-polygon form factors.
//!
//! # Equation
//! Surfaces are opaque, two-sided Lambertian, with reflectance ρ per RGB
//! channel. The luminance leaving a point is L(x) = ρ(x)(E_d(x) + E_i(x))/π
//! and the indirect illuminance is
//!
//! ```text
//! E_i(x) = ∫_S L(y) cos θ_x cos θ_y V(x, y) / |x − y|² dA_y.
//! ```
//!
//! # Discretisation
//! Each surface has two *sides* (front: the side its counter-clockwise
//! winding's normal points to; back: the other), each with its own
//! radiosity: a side receives from and emits into its own half-space only.
//! A side is a binary tree of convex *elements* (module `element`). An
//! element s of constant luminance L_s contributes L_s·G(x, s) at x, where
//! G is the unit-luminance polygon kernel (Lambert's contour formula,
//! [`kernel`]) over the parts of s that x sees. The point-to-polygon form
//! factor is F(x → s) = G/π. An element reflects with its surface's ρ, or,
//! on a surface with a [`Reflectance`] (a texture), with the texture's mean
//! over the element's own area (capped at
//! [`settings::MAX_ELEMENT_RHO`]): L_s = ρ_s(E_d + E_i)/π with E averaged
//! over s: it differs from the mean of ρE over s by their covariance, at
//! most a quarter of the product of the two spreads over s.
//!
//! # Hierarchy
//! Links (Hanrahan, Salzman & Aupperle 1991) join a receiver element r and
//! an emitter element s at any levels. A link stores ḡ, G averaged over
//! the smaller of the two elements' quadrature points (by reciprocity,
//! ∫_r G(x, s) dA = ∫_s G(y, r) dA), a Gauss rule when the two touch, and
//! its *visibility cache*: the occluder primitives that may cut the convex
//! hull of r and s (`Occluders::primitives_crossing_hull`; if none, the
//! link is clear and the unoccluded kernel is exact for every pair of
//! points). A child link's hull lies inside its parent's, so its list is
//! found among the parent's (no BVH query; a clear parent has clear
//! children), and the lists are interned (children mostly share one).
//! Exact visibility at a sample or gather point tests only that list,
//! after dropping the primitives a plane separates from the point's
//! pyramid over the emitter; with one to three left, the hidden pieces'
//! kernel is taken from the unoccluded one (one convex piece per shadow).
//! Each link has two error estimates:
//! quadrature, L_s·|ḡ − ḡ'| with ḡ' a cruder rule, and emitter
//! non-uniformity, ḡ·ΔL_s·min(1, 2ϱ/d) (ΔL_s: ρ times the spread of the
//! direct light over s's samples plus the spread of a texture's ρ over
//! them times s's illuminance, or the difference of its children's
//! luminances; ϱ: s's radius; d: the distance from s's centroid to the
//! nearest point of r; the factor is the kernel's relative variation over
//! s, see `link::Link::kernel_variation`). A link
//! whose larger estimate exceeds `tolerance × (1 − ρ_max) × L_s·ḡ` (at least
//! [`settings::LINK_FLOOR_REL`] of `tolerance × local total illuminance`,
//! itself at least the dark floor) is replaced by links to the two halves
//! of the element responsible (for a quadrature excess the receiver, or,
//! when it cannot be split, the emitter only if the rule would then sample
//! it: halves that leave the samples where they were carry the same total
//! error and are not made; the link is kept, its estimate over the
//! allowance, as at any element too small to split). Links start between the root elements of
//! every pair of sides that face each other, only from sides that carry
//! light (a side that gets no light costs nothing), and refinement runs in
//! rounds, one level per round, re-solving in between (links are refined
//! by the current luminances, "BF refinement"). There are no clusters: the
//! root links are all pairs of facing lit sides, O(S²) in the number of
//! sides S; below the roots links grow about linearly with the patches.
//!
//! # Solver
//! Jacobi sweeps: every element gathers Σ L_s·ḡ over its links (in
//! parallel, each sum in link order: bit-identical for any thread count),
//! then push–pull moves each element's gathered illuminance down to its
//! leaves and area-averages luminances back up. The operator has norm at
//! most ρ_max (closure: Σ G/π ≤ 1), so after a change δ the remaining
//! iteration error is at most ρ_max/(1 − ρ_max)·δ; sweeps stop when that is
//! below [`settings::ITERATION_SHARE`] of the tolerance times the dark
//! floor.
//!
//! # Gather
//! [`Solution::indirect`] evaluates, at a point, the sum over the links of
//! the leaf holding it and of the leaf's ancestors of L_s·G(x, s) with the
//! exact kernel at x (Hanrahan's final gather): the receiver-side error of
//! the solve disappears and only the emitter-side one (s taken as uniform)
//! remains; [`SolveStats::estimated_error`] sums those bounds along each
//! leaf's path. For a partly occluded link, the shadow cone from x of each
//! occluder on the link's list (built once per point) settles most links
//! exactly with a few dot products: s outside every cone is seen whole,
//! s inside one is hidden; only the rest clip (exact visible pieces among
//! the occluders whose cones cut s). Points on no
//! surface (probes in mid-air) are gathered by [`PointGather`]: every lit
//! side's tree walked down to elements whose luminance is uniform enough
//! for the tolerance, each with its exact visible kernel ([`free`]).
//!
//! # Cost
//! Measured in the crate README. The gather costs one polygon kernel per
//! link on the point's path, and a large receiver is linked to the fine
//! pieces of a bright emitter (about 1 500 links on a floor's root under
//! point lights near the ceiling, most of them partly occluded and under
//! the link floor), so the gather is far from tens of microseconds per
//! point; and without clusters the root links are O(S²).
//!
//! # Conventions
//! Metres, lux, cd/m², RGB `[f64; 3]`, f64 throughout. A receiver on a
//! surface is not shadowed by it (its face is ignored). The kernel is 0 in
//! and behind an emitter's plane; gather points are nudged into their
//! surface ([`solution::GATHER_NUDGE_REL`]) so points on the edge where two
//! surfaces meet take the finite limit from inside. Every tolerance is a
//! named constant with its reason ([`settings`]). Illuminance in lux for
//! decisions is the luminance-weighted sum [`LUX_WEIGHTS`] of the RGB
//! channels.
//!
//! # Modules
//! | module | holds |
//! |---|---|
//! | [`surface`] | input: [`Surface`], the [`DirectField`] and [`Reflectance`] traits |
//! | [`settings`] | [`Settings`] and the named tolerances |
//! | [`kernel`] | G unoccluded and visible, [`form_factor`] (polygon to polygon by quadrature) |
//! | `element` | elements, their subdivision and quadrature points |
//! | `link` | link evaluation (kernel average by reciprocity, error estimates, occluder list) |
//! | `solve` | [`solve`]: sides and root elements, root links, the rounds |
//! | `refine` | refinement: keep or split each link by its error bounds |
//! | `jacobi` | Jacobi sweeps with push–pull |
//! | [`solution`] | [`Solution`] (the final gather) and [`SolveStats`] |
//! | [`free`] | [`PointGather`]: the indirect at free points (probes off the surfaces) |
//! | [`error`] | [`RadiosityError`] |

mod element;
pub mod error;
pub mod free;
mod jacobi;
pub mod kernel;
mod link;
mod refine;
pub mod settings;
pub mod solution;
mod solve;
pub mod surface;

pub use error::RadiosityError;
pub use free::PointGather;
pub use kernel::form_factor;
pub use settings::Settings;
pub use solution::{Patch, Solution, SolveStats};
pub use solve::{check_size, solve};
pub use surface::{DirectField, Reflectance, Surface};

/// Weights of linear sRGB R, G, B in luminance (lux from RGB lux).
pub use scanlux_photometry::LUMINANCE_WEIGHTS as LUX_WEIGHTS;

/// Lux of an RGB illuminance (or cd/m² of an RGB luminance).
pub use scanlux_photometry::luminance as lux;
