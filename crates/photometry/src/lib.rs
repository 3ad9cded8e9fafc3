//! Photometry for scanlux: luminous intensity distributions and exact,
//! closed-form direct illuminance from point, linear, area and directional
//! sources, all in `f64`.
//!
//! # Units and conventions
//! Metres, candela (cd), cd/m for linear sources (intensity per metre of
//! length, perpendicular to the axis), cd/m² (luminance), lux (lx), lumen
//! (lm). Receiver normals passed to the kernels must be **unit** vectors;
//! only light arriving from the side the normal points to counts. Kernels
//! never fail and never return NaN or a negative value for finite input
//! (coordinates below about 1e150 m); constructors validate their input
//! once and return [`PhotometryError`].
//!
//! # Formulas
//! - **Point** ([`PointSource`]): E = I(θ)·cos α / r², with cos θ = −a·d/r
//!   (d = S − P), cos α = n·d/r, zero when cos α ≤ 0.
//! - **Linear** ([`LinearSource`]): the segment is first clipped to the
//!   receiver's front half-space (n·(Q − P) is linear along it), then
//!   E = I/(2h)·[(n·ŵ)(γ + sin γ cos S) + (n·u) sin γ sin S] — Nishita's
//!   parallel, perpendicular and oblique cases in one closed form, with the
//!   stable forms of [`linear`]'s docs. Any sub-interval [t0, t1] of the
//!   source can be integrated (shadows hand over visible intervals).
//! - **Area** ([`AreaSource`]): horizon clipping, then Lambert's formula
//!   E = −(Ls/2) Σ γᵢ (n·ĉᵢ); [`polygon_illuminance_signed`] keeps the sign
//!   so that visible pieces can be summed.
//! - **Directional** ([`DirectionalSource`]): E = E⊥·max(0, −n·dir).
//! - **Flux** in closed form: isotropic 4πI, Nishita 2πI₀, cosⁿ 2πI₀/(n+1),
//!   spot 2πI₀[(1 − cos θᵢ) + (cos θᵢ − cos θₒ)/3], tables exactly per
//!   linear piece, linear π²IL, area πLsA.
//!
//! # Defined answers for degenerate integrals
//! E = 0 for a receiver in an area source's plane or behind it, and on a
//! linear source's axis beyond its ends. A receiver closer than
//! [`TUBE_RADIUS`] to a linear source's axis (foot on the source) is
//! evaluated at that distance; one closer than [`POINT_MIN_DISTANCE`] to a
//! point source at that distance.
//!
//! # Example
//! ```
//! use scanlux_geom::DVec3;
//! use scanlux_photometry::{AreaSource, CosinePower, Distribution, Light, LinearSource, PointSource};
//!
//! // CIE 171:2006 case 5.2: I(γ) = 1000 cos γ cd, 3 m above the floor.
//! let lamp = PointSource::new(
//!     DVec3::new(0.0, 3.0, 0.0),
//!     DVec3::NEG_Y, // θ = 0 points down
//!     None,
//!     Distribution::CosinePower(CosinePower::new(1000.0, 1.0)?),
//! )?;
//! let e = lamp.illuminance(DVec3::ZERO, DVec3::Y);
//! assert!((e - 1000.0 / 9.0).abs() < 1e-12);
//!
//! // A 1.2 m, 253 cd/m tube 2 m above a desk, and a 1 m² ceiling panel.
//! let tube = LinearSource::new(DVec3::new(-0.6, 2.0, 0.0), DVec3::new(0.6, 2.0, 0.0), 253.0)?;
//! let panel = AreaSource::new(
//!     vec![
//!         DVec3::new(1.0, 2.5, 0.0),
//!         DVec3::new(2.0, 2.5, 0.0),
//!         DVec3::new(2.0, 2.5, 1.0),
//!         DVec3::new(1.0, 2.5, 1.0),
//!     ], // right-hand normal −y: it lights the room below
//!     1000.0,
//! )?;
//! let desk = DVec3::new(0.5, 0.75, 0.5);
//! assert!(panel.illuminance(desk, DVec3::Y) > 0.0);
//! let lights: Vec<Light> = vec![lamp.into(), tube.into(), panel.into()];
//! let total: f64 = lights.iter().map(|l| l.illuminance(desk, DVec3::Y)).sum();
//! let flux: f64 = lights.iter().filter_map(Light::flux).sum();
//! println!("E = {total:.2} lx, total flux {flux:.0} lm");
//! assert!(total > 0.0 && flux > 0.0);
//! # Ok::<(), scanlux_photometry::PhotometryError>(())
//! ```
//!
//! Written by hand: the kernels are the product, and no crate offers these
//! closed forms with the stability and clipping scanlux needs.

mod area;
mod cgamma;
mod colour;
mod directional;
mod distribution;
mod error;
mod light;
pub mod linear;
mod point;
mod tabulated;

pub use area::{AreaSource, polygon_illuminance_signed};
pub use cgamma::CGammaTable;
pub use colour::{LUMINANCE_WEIGHTS, luminance};
pub use directional::DirectionalSource;
pub use distribution::{
    Corner, CosinePower, Distribution, Isotropic, Nishita, SPOT_MIN_COS_GAP, Spot,
};
pub use error::PhotometryError;
pub use light::Light;
pub use linear::{LinearSource, TUBE_RADIUS};
pub use point::{POINT_MIN_DISTANCE, PointSource};
/// The polygon rules area sources are checked with (shared with scene faces).
pub use scanlux_geom::{CONVEXITY_TOLERANCE, PLANARITY_TOLERANCE};
pub use tabulated::{CosLut, LUT_BINS, LUT_DEVIATION_BOUND, LUT_NODES, Tabulated};
