//! Exact shadows: the scene's lights seen through the visibility crate.
//!
//! Every surface is an occluder (sources are not geometry). For frames, each
//! light gets a culling plan over all faces with the normals the render
//! uses (turned toward the camera), so unlit faces, faces without candidate
//! occluders and faces in one occluder's umbra skip the shadow computation;
//! probes, which lie on no particular face, use the unplanned queries.

use scanlux_geom::DVec3;
use scanlux_visibility::{LightPlan, Occluders, PlanStats};

use crate::input::SceneLights;
use crate::kink::Kink;
use crate::shading::{LightField, RegionShadow, RegionTest};

/// The scene's lights with exact occlusion by its surfaces.
pub struct ShadowedLights<'a> {
    base: &'a SceneLights,
    occluders: &'a Occluders,
    plans: Vec<LightPlan<'a>>,
}

impl<'a> ShadowedLights<'a> {
    /// Lights with a culling plan per light; `face_normals[i]` is the lit
    /// side of face `i` (index = occluder face id = surface index).
    pub fn planned(
        base: &'a SceneLights,
        occluders: &'a Occluders,
        face_normals: &[DVec3],
    ) -> Self {
        // Faces are planned on their first query; the plans are identical
        // for any thread count.
        let plans = LightPlan::new_many(occluders, base.lights(), face_normals);
        ShadowedLights {
            base,
            occluders,
            plans,
        }
    }

    /// Lights with unplanned shadow queries (for probes).
    pub fn unplanned(base: &'a SceneLights, occluders: &'a Occluders) -> Self {
        ShadowedLights {
            base,
            occluders,
            plans: Vec::new(),
        }
    }

    /// What the plans decided and how their queries went, summed over
    /// lights in their order (empty for unplanned lights).
    pub fn stats(&self) -> Option<PlanStats> {
        (!self.plans.is_empty()).then(|| {
            self.plans
                .iter()
                .fold(PlanStats::default(), |acc, p| acc.merged(p.stats()))
        })
    }
}

impl LightField for ShadowedLights<'_> {
    fn len(&self) -> usize {
        self.base.len()
    }
    fn color(&self, light: usize) -> [f64; 3] {
        self.base.color(light)
    }
    fn illuminance(&self, light: usize, p: DVec3, n: DVec3, face: Option<u32>) -> f64 {
        match (face, self.plans.get(light)) {
            (Some(f), Some(plan)) => plan.illuminance(f, p, n),
            _ => self
                .occluders
                .visible_illuminance(p, n, &self.base.lights()[light], face),
        }
    }
    fn illuminance_region(
        &self,
        light: usize,
        face: u32,
        n: DVec3,
        points: &[DVec3],
        out: &mut Vec<f64>,
    ) {
        match self.plans.get(light) {
            Some(plan) => plan.illuminance_region(face, n, points, out),
            // Unplanned: each point as `illuminance` computes it.
            None => out.extend(
                points
                    .iter()
                    .map(|&p| self.illuminance(light, p, n, Some(face))),
            ),
        }
    }
    fn illuminance_region_bounded(
        &self,
        light: usize,
        face: u32,
        n: DVec3,
        points: &[DVec3],
        unshadowed: &[f64],
        out: &mut Vec<f64>,
    ) {
        match self.plans.get(light) {
            // The plan's light is `base`'s, whose `unshadowed` is its kernel.
            Some(plan) => plan.illuminance_region_bounded(face, n, points, unshadowed, out),
            None => self.illuminance_region(light, face, n, points, out),
        }
    }
    fn kinks(&self) -> Vec<Kink> {
        self.base.kinks()
    }
    fn region_shadow(
        &self,
        light: usize,
        face: u32,
        region: &[DVec3],
        within: Option<&[u32]>,
    ) -> RegionTest {
        match self.plans.get(light) {
            Some(p) => p.plan().region_test(face, region, within),
            // Unplanned lights (probes) cannot tell.
            None => RegionTest {
                shadow: RegionShadow::Partial,
                near: None,
            },
        }
    }
    fn unshadowed(&self, light: usize, p: DVec3, n: DVec3) -> f64 {
        self.base.unshadowed(light, p, n)
    }
}
