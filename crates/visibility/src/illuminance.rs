//! Visible illuminance: exact visibility times the exact kernels.
//!
//! - Point source: `E` of the kernel when the open segment P→S is free.
//! - Linear source: Σ over visible intervals of
//!   `LinearSource::illuminance_interval(p, n, t0, t1)`.
//! - Area source: Σ over visible pieces of `polygon_illuminance_signed`
//!   (pieces keep the source's winding, counter-clockwise seen from P on the
//!   lit side, so each term is positive).
//! - Directional: `E⊥·cos α` when the ray toward the light is free.

use scanlux_geom::DVec3;
use scanlux_photometry::{Light, PointSource, polygon_illuminance_signed};

use crate::occluders::Occluders;
use crate::plan::SourcePlan;
use crate::source::{LitCone, SourceGeometry, VisiblePart};
use crate::stats::PlanStats;

/// Margin (radians) added to a lit cone's angle before a face is culled.
///
/// Reason: the plan measures angles with `atan2`, photometry's tables find
/// them through a cosine look-up with a series remainder below 1e-17 rad;
/// 1e-9 rad keeps the two routes from ever disagreeing about a face.
pub const CONE_MARGIN_RAD: f64 = 1e-9;

/// The shadow geometry of a light.
pub fn source_geometry(light: &Light) -> SourceGeometry {
    match light {
        Light::Point(s) => SourceGeometry::Point(s.position()),
        Light::Linear(s) => SourceGeometry::Linear { a: s.a(), b: s.b() },
        Light::Area(s) => SourceGeometry::Area(s.vertices().to_vec()),
        Light::Directional(s) => SourceGeometry::Directional(-s.direction()),
    }
}

/// The cone outside which a point source's intensity is zero, if it has one
/// narrower than the whole sphere (the distribution's
/// [`scanlux_photometry::Distribution::cutoff_angle`] plus [`CONE_MARGIN_RAD`]).
pub fn lit_cone(source: &PointSource) -> Option<LitCone> {
    let half_angle = source.distribution().cutoff_angle()? + CONE_MARGIN_RAD;
    (half_angle < std::f64::consts::PI).then(|| LitCone {
        axis: source.axis(),
        half_angle,
    })
}

/// The lit cone of a point light (None for other kinds).
fn cone_of(light: &Light) -> Option<LitCone> {
    match light {
        Light::Point(s) => lit_cone(s),
        _ => None,
    }
}

/// Illuminance (lux) from `light` through the visible part `part` at `p`
/// with unit normal `n`.
pub(crate) fn illuminance_of(light: &Light, part: &VisiblePart, p: DVec3, n: DVec3) -> f64 {
    match (light, part) {
        (_, VisiblePart::Whole(false)) => 0.0,
        (Light::Point(_) | Light::Directional(_), VisiblePart::Whole(true)) => {
            light.illuminance(p, n)
        }
        (Light::Linear(s), VisiblePart::Intervals(iv)) => iv
            .iter()
            .map(|&(t0, t1)| s.illuminance_interval(p, n, t0, t1))
            .sum(),
        (Light::Area(s), VisiblePart::Pieces(pieces)) => pieces
            .iter()
            .map(|piece| polygon_illuminance_signed(piece, p, n, s.luminance()))
            .sum::<f64>()
            .max(0.0),
        // A part of another shape than the light cannot arise (the part is
        // computed from the light's own geometry); nothing is lit.
        _ => 0.0,
    }
}

impl Occluders {
    /// Illuminance (lux) at `p` (unit normal `n`) from `light`, with exact
    /// shadows of every face except `ignore` (the receiver's own).
    pub fn visible_illuminance(
        &self,
        p: DVec3,
        n: DVec3,
        light: &Light,
        ignore: Option<u32>,
    ) -> f64 {
        let part = self.visible_part(p, n, &source_geometry(light), ignore);
        illuminance_of(light, &part, p, n)
    }
}

/// A light with its culling plan over every face of an occluder set.
#[derive(Debug)]
pub struct LightPlan<'a> {
    light: &'a Light,
    plan: SourcePlan<'a>,
}

impl<'a> LightPlan<'a> {
    /// Plans `light` over the faces of `occluders`; `face_normals[i]` is the
    /// lit side of face `i` (see [`SourcePlan::new`]).
    pub fn new(occluders: &'a Occluders, light: &'a Light, face_normals: &[DVec3]) -> Self {
        Self {
            light,
            plan: SourcePlan::new(
                occluders,
                source_geometry(light),
                face_normals,
                cone_of(light),
            ),
        }
    }

    /// Plans every light of `lights` over the faces of `occluders` in one
    /// parallel pass (see [`SourcePlan::new_many`]); the plans come back in
    /// the order of `lights`, each equal to [`LightPlan::new`]'s.
    pub fn new_many(
        occluders: &'a Occluders,
        lights: &'a [Light],
        face_normals: &[DVec3],
    ) -> Vec<Self> {
        let sources = lights
            .iter()
            .map(|light| (source_geometry(light), cone_of(light)))
            .collect();
        lights
            .iter()
            .zip(SourcePlan::new_many(occluders, sources, face_normals))
            .map(|(light, plan)| Self { light, plan })
            .collect()
    }

    /// Illuminance (lux) at `p` on face `face` with unit normal `n`: equal
    /// to [`Occluders::visible_illuminance`] with `ignore = Some(face)`.
    pub fn illuminance(&self, face: u32, p: DVec3, n: DVec3) -> f64 {
        let part = self.plan.visible_part(face, p, n);
        illuminance_of(self.light, &part, p, n)
    }

    /// The light.
    pub fn light(&self) -> &Light {
        self.light
    }

    /// The underlying visibility plan.
    pub fn plan(&self) -> &SourcePlan<'a> {
        &self.plan
    }

    /// The plan's counters.
    pub fn stats(&self) -> PlanStats {
        self.plan.stats()
    }
}
