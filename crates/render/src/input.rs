//! The scene as the render pipeline takes it, built from a loaded scene.

use scanlux_geom::{DVec3, Plane};
use scanlux_photometry::Light;

use crate::camera::View;
use crate::pipeline::Shading;
use crate::shading::{Emitter, LightField, Surface};
use crate::tonemap::Exposure;

/// A scene ready to render or probe.
pub struct SceneInput {
    /// Surfaces; index = face id.
    pub surfaces: Vec<Surface>,
    /// Area sources as drawn.
    pub emitters: Vec<Emitter>,
    /// The lights.
    pub lights: SceneLights,
    /// The camera.
    pub view: View,
    /// The scene's shading mode.
    pub shading: Shading,
    /// The scene's Gouraud tolerance.
    pub tolerance: f64,
    /// The scene's exposure.
    pub exposure: Exposure,
    /// The scene's ambient illuminance, lux.
    pub ambient: f64,
    /// Load warnings, to print.
    pub warnings: Vec<String>,
}

/// Photometric lights with their image tints.
pub struct SceneLights {
    lights: Vec<Light>,
    colors: Vec<[f64; 3]>,
}

impl SceneLights {
    /// Lights and their colours (same length).
    pub fn new(lights: Vec<Light>, colors: Vec<[f64; 3]>) -> Self {
        assert_eq!(lights.len(), colors.len(), "one colour per light");
        SceneLights { lights, colors }
    }

    /// The lights.
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }
}

impl LightField for SceneLights {
    fn len(&self) -> usize {
        self.lights.len()
    }
    fn color(&self, light: usize) -> [f64; 3] {
        self.colors[light]
    }
    fn illuminance(&self, light: usize, p: DVec3, n: DVec3, _face: Option<u32>) -> f64 {
        self.lights[light].illuminance(p, n)
    }
    fn kink_planes(&self) -> Vec<Plane> {
        self.lights
            .iter()
            .filter_map(|l| match l {
                Light::Area(a) => Some(a.plane()),
                _ => None,
            })
            .collect()
    }
}
