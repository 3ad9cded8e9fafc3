//! Lights over culled visibility: a [`LightPlan`] is a light with the
//! [`SourcePlan`] of its shadow geometry and its lit cone, answering
//! illuminance per face. The unplanned answer is
//! [`Occluders::visible_illuminance`]; both multiply visibility with the
//! kernels through `VisiblePart::illuminance`.

use scanlux_geom::DVec3;
use scanlux_photometry::{Light, PointSource};

use crate::occluders::Occluders;
use crate::plan::SourcePlan;
use crate::source::{LitCone, source_geometry};
use crate::stats::PlanStats;

/// Margin (radians) added to a lit cone's angle before a face is culled.
///
/// Reason: the plan measures angles with `atan2`, photometry's tables find
/// them through a cosine look-up with a series remainder below 1e-17 rad;
/// 1e-9 rad keeps the two routes from ever disagreeing about a face.
pub const CONE_MARGIN_RAD: f64 = 1e-9;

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
        part.illuminance(self.light, p, n)
    }

    /// Illuminance (lux) at each of `points` on face `face` with unit
    /// normal `n`, appended to `out` in order: the values of
    /// [`LightPlan::illuminance`] at each point, bit for bit, with the
    /// points' candidate occluders found once for all of them where that
    /// saves work ([`SourcePlan::visible_parts`]).
    pub fn illuminance_region(&self, face: u32, n: DVec3, points: &[DVec3], out: &mut Vec<f64>) {
        let parts = self.plan.visible_parts(face, n, points);
        out.extend(
            parts
                .iter()
                .zip(points)
                .map(|(part, &p)| part.illuminance(self.light, p, n)),
        );
    }

    /// [`LightPlan::illuminance_region`] given `unshadowed[i]`, the light's
    /// own unoccluded illuminance at `points[i]` (`Light::illuminance`, the
    /// very value a wholly seen source of any kind gives): the same values
    /// bit for bit, without building the visible part or evaluating that
    /// kernel again where nothing occludes the source and the receiver's
    /// plane clips none of it (`SourcePlan::seen_illuminance`).
    pub fn illuminance_region_bounded(
        &self,
        face: u32,
        n: DVec3,
        points: &[DVec3],
        unshadowed: &[f64],
        out: &mut Vec<f64>,
    ) {
        let seen = self.plan.seen_parts(face, n, points);
        out.extend(
            seen.into_iter()
                .zip(points)
                .zip(unshadowed)
                .map(|((seen, &p), &u)| self.plan.seen_illuminance(seen, self.light, p, n, u)),
        );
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
