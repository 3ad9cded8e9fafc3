//! Solve settings and the named constants behind them.

use crate::RadiosityError;

/// Default [`Settings::tolerance`].
///
/// Reason: measured (crate README): at 0.005 the closed boxes balance
/// energy to 0.01 %, the uniformly lit box is uniform to 1e-4, and the
/// Monte-Carlo probes of the shadowed room agree within their 3σ plus 1 %
/// of the local total except the two documented limits; at 0.01 and 0.02
/// the partly refined hierarchy left interior errors of 2 % in the
/// uniformly lit box.
pub const DEFAULT_TOLERANCE: f64 = 0.005;

/// Illuminance below this fraction of the area-mean total illuminance (over
/// the sides that receive light) counts as dark: tolerances relative to the
/// local total use at least this floor.
///
/// Reason: a purely relative bound would refine without end in corners
/// that get almost nothing; 5 % of the mean keeps dark regions within 1 %
/// of the mean's scale while costing no links there.
pub const DARK_FLOOR_REL: f64 = 0.05;

/// A link's quadrature bound is allowed the tolerance times the link's own
/// illuminance, but never less than this fraction of the receiver's
/// allowance (tolerance × local total).
///
/// Reason: links carrying under 1 % of the receiver's light need not be
/// accurate to the tolerance of their own value; a hundred of them still
/// add at most the tolerance. That is not a bound on their sum: a floor
/// point of the furnished bench rooms has over a thousand links on its
/// path, most of them under this floor (crate README, second round).
pub const LINK_FLOOR_REL: f64 = 0.01;

/// Share of the tolerance given to stopping the iteration: the iteration
/// stops once its remaining error (bounded by the geometric series,
/// ρ_max/(1 − ρ_max) times the last change) is below this share of the
/// tolerance times the dark floor.
///
/// Reason: sweeps are cheap (a multiply-add per link), so the iteration
/// error is made negligible next to the discretisation error.
pub const ITERATION_SHARE: f64 = 0.05;

/// Elements are never split below this fraction of the scene's bounding
/// diameter (as the square root of their area).
///
/// Reason: 1/512 of a 10 m room is 2 cm, below what an illuminance
/// calculation resolves, and bounds the element count near the edges where
/// surfaces meet (where the kernel's gradient is logarithmically singular).
pub(crate) const MIN_ELEMENT_REL: f64 = 1.0 / 512.0;

/// Deepest level of an element's binary subdivision tree.
///
/// Reason: 2²⁰ leaves per side is far beyond any sensible budget; the
/// bound only guards the recursion.
pub(crate) const MAX_DEPTH: u16 = 20;

/// Largest reflectance an element of a textured surface takes (per
/// channel): its texture mean is capped here.
///
/// Reason: white texels (sRGB 255 × a base-colour factor of 1) decode to
/// ρ = 1, which no real surface has and for which the iteration's error
/// bound ρ/(1 − ρ) is infinite; only an element lying wholly in such
/// texels reaches the cap (the next 8-bit level, 254, decodes to 0.9911).
/// A surface's own mean must still be below 1 ([`crate::Surface::rho`]).
pub const MAX_ELEMENT_RHO: f64 = 0.99;

/// How the solve trades time for accuracy.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Relative accuracy asked of each link: its error estimates must stay
    /// below tolerance × (1 − ρ_max) × the link's own illuminance, or
    /// [`LINK_FLOOR_REL`] × tolerance × the receiver's total illuminance
    /// (at least the dark floor, [`DARK_FLOOR_REL`]) if that is larger. In
    /// (0, 1). The default is measured to give gathered values within about
    /// 1 % of converged away from the documented limits (crate README).
    pub tolerance: f64,
    /// Refinement rounds (each splits elements one level where a link's
    /// bound exceeds the tolerance, then re-solves).
    pub max_rounds: u32,
    /// Jacobi sweeps per solve (the residual stop usually ends it sooner).
    pub max_iterations: u32,
    /// Refinement stops (reported in the stats) when the link count
    /// reaches this.
    pub max_links: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            tolerance: DEFAULT_TOLERANCE,
            max_rounds: 40,
            max_iterations: 500,
            max_links: 4_000_000,
        }
    }
}

impl Settings {
    /// Settings with the given tolerance and defaults for the rest.
    pub fn with_tolerance(tolerance: f64) -> Self {
        Self {
            tolerance,
            ..Self::default()
        }
    }

    pub(crate) fn check(&self) -> Result<(), RadiosityError> {
        if !(self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(RadiosityError::Setting {
                name: "tolerance",
                value: self.tolerance,
                expected: "0 < tolerance < 1",
            });
        }
        if self.max_iterations == 0 {
            return Err(RadiosityError::Setting {
                name: "max_iterations",
                value: 0.0,
                expected: "at least 1",
            });
        }
        Ok(())
    }
}
