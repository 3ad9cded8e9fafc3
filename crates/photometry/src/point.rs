//! Point sources with an intensity distribution.

use scanlux_geom::DVec3;

use crate::distribution::Distribution;
use crate::error::{PhotometryError, check_direction, check_finite_vec};

/// Receivers closer than this to a point source (m) are evaluated at this
/// distance: the inverse-square law has no finite value at r = 0, and a
/// real lamp has a size. At 1e-9 m the clamp never touches a physical scene.
pub const POINT_MIN_DISTANCE: f64 = 1e-9;

/// A point source at `position` whose distribution is expressed in the
/// frame (`c0`, `c90`, `axis`).
#[derive(Debug, Clone, PartialEq)]
pub struct PointSource {
    position: DVec3,
    axis: DVec3,
    c0: DVec3,
    c90: DVec3,
    distribution: Distribution,
}

impl PointSource {
    /// A point source at `position` (m) with the distribution's θ = 0 along
    /// `axis` (any length, not zero). `c0_hint` fixes where C = 0 lies for
    /// non-symmetric tables: its component perpendicular to the axis is
    /// used; `None` picks a deterministic perpendicular.
    pub fn new(
        position: DVec3,
        axis: DVec3,
        c0_hint: Option<DVec3>,
        distribution: Distribution,
    ) -> Result<Self, PhotometryError> {
        let position = check_finite_vec("point source position", position)?;
        let axis = check_direction("point source axis", axis)?;
        let c0 = match c0_hint {
            None => axis.any_orthonormal_vector(),
            Some(h) => {
                let h = check_direction("point source C0 hint", h)?;
                let perp = h - axis * axis.dot(h);
                // |perp| = sin(angle between hint and axis): below 1e-9 the
                // C0 direction would be mostly rounding noise.
                if perp.length() < 1e-9 {
                    return Err(PhotometryError::C0HintParallelToAxis);
                }
                perp.normalize()
            }
        };
        Ok(Self {
            position,
            axis,
            c0,
            c90: axis.cross(c0),
            distribution,
        })
    }

    /// Position in metres.
    pub fn position(&self) -> DVec3 {
        self.position
    }

    /// Unit axis (θ = 0).
    pub fn axis(&self) -> DVec3 {
        self.axis
    }

    /// Unit C0 direction, perpendicular to the axis.
    pub fn c0(&self) -> DVec3 {
        self.c0
    }

    /// The intensity distribution.
    pub fn distribution(&self) -> &Distribution {
        &self.distribution
    }

    /// Luminous intensity in cd toward the world direction `dir` (unit,
    /// from the source outward).
    // Forced inline (also `illuminance`): as an out-of-line call, passing
    // the direction through memory cost ~10 ns per evaluation on the
    // benchmark machine, more than the rest of the Nishita kernel.
    #[inline(always)]
    pub fn intensity_toward(&self, dir: DVec3) -> f64 {
        // Only what each distribution needs: θ-only curves take cos θ, the
        // table also sin θ, the C–γ table the whole local direction.
        match &self.distribution {
            Distribution::Isotropic(d) => d.intensity(),
            Distribution::Nishita(d) => d.intensity_cos(self.axis.dot(dir)),
            Distribution::CosinePower(d) => d.intensity_cos(self.axis.dot(dir)),
            Distribution::Spot(d) => d.intensity_cos(self.axis.dot(dir)),
            Distribution::Tabulated(d) => {
                d.intensity_cos_sin(self.axis.dot(dir), self.axis.cross(dir).length())
            }
            Distribution::CGamma(d) => d.intensity_dir(DVec3::new(
                self.c0.dot(dir),
                self.c90.dot(dir),
                self.axis.dot(dir),
            )),
        }
    }

    /// Illuminance in lux at `p` on a surface with unit normal `n`:
    /// E = I(θ)·cos α / r², zero when the source is behind the surface
    /// (cos α ≤ 0). Unoccluded.
    #[inline(always)]
    pub fn illuminance(&self, p: DVec3, n: DVec3) -> f64 {
        let d = self.position - p;
        let nd = n.dot(d);
        if nd.is_nan() || nd <= 0.0 {
            return 0.0;
        }
        let r2 = d.length_squared();
        if r2 >= POINT_MIN_DISTANCE * POINT_MIN_DISTANCE {
            let inv_r = 1.0 / r2.sqrt();
            self.intensity_toward(-d * inv_r) * nd * (inv_r * inv_r * inv_r)
        } else {
            // Scale before normalising: d may be so small that |d|² underflows.
            let dir = (d / d.abs().max_element()).normalize();
            self.intensity_toward(-dir) * n.dot(dir).max(0.0)
                / (POINT_MIN_DISTANCE * POINT_MIN_DISTANCE)
        }
    }

    /// Total flux in lm (the distribution's closed form).
    pub fn flux(&self) -> f64 {
        self.distribution.flux()
    }
}
