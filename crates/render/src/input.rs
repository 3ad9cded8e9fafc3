//! The scene as the render pipeline takes it, built from a loaded scene.

use scanlux_geom::{DVec3, Plane};

use scanlux_photometry::Light;

use std::sync::Arc;

use scanlux_scene::texture::Texture;
use scanlux_scene::{Face, Loaded, Num, Scene};

use crate::kink::Kink;
use crate::settings::Exposure;
use crate::settings::Shading;
use crate::shading::{Emitter, LightField, RegionShadow, RegionTest, Surface};
use crate::surface_texture::FaceTexture;
use scanlux_scene::Camera;

/// A scene ready to render or probe.
pub struct SceneInput {
    /// Surfaces; index = face id.
    pub surfaces: Vec<Surface>,
    /// Area sources as drawn.
    pub emitters: Vec<Emitter>,
    /// The lights.
    pub lights: SceneLights,
    /// The camera.
    pub camera: Camera,
    /// The scene's shading mode.
    pub shading: Shading,
    /// The scene's Gouraud tolerance.
    pub tolerance: f64,
    /// The scene's exposure.
    pub exposure: Exposure,
    /// The scene's ambient illuminance, lux.
    pub ambient: f64,
    /// What the scene says of interreflection (`[render]
    /// interreflection`): `None` when it does not say, which means on
    /// where the solve takes the scene ([`SceneInput::interreflection_by_default`]).
    pub interreflection: Option<bool>,
    /// The interreflection tolerance the scene asks for, or `None` for the
    /// solver's default.
    pub indirect_tolerance: Option<f64>,
    /// The indirect light's interpolation tolerance the scene asks for, or
    /// `None` for [`crate::settings::DEFAULT_INDIRECT_INTERPOLATION`].
    pub indirect_interpolation: Option<f64>,
    /// Load warnings, to print.
    pub warnings: Vec<String>,
    /// Why interreflection cannot run on this scene, found at load: the
    /// first material whose reflectance (or its texture's mean over a face)
    /// has a channel outside [0, 1), which the radiosity solve refuses
    /// (ρ = 1 never lets the bounces converge). `None` when every surface
    /// qualifies; direct light does not care.
    pub interreflection_refusal: Option<String>,
}

impl SceneInput {
    /// The render's view of a loaded scene: faces in the scene's face-id
    /// order (so surface index = face id = occluder id), area lights also
    /// as emitters, the camera, the `[render]` settings and the warnings.
    pub(crate) fn from_scene(loaded: &Loaded<Scene>) -> Self {
        let scene = &loaded.value;
        let mut warnings: Vec<String> = loaded.warnings.iter().map(|w| w.to_string()).collect();
        let mut surfaces = Vec::with_capacity(scene.face_count());
        let textures: Vec<Arc<Texture>> = scene.textures.iter().cloned().map(Arc::new).collect();
        // The first face whose ρ the solve would refuse, and how many more.
        let mut refused: Option<(Face<'_>, [f64; 3])> = None;
        let mut more_refused = 0usize;
        for face in scene.faces() {
            let vertices = face.vertex_vec();
            let rho = scene.face_mean_rho(&face);
            if !rho.iter().all(|r| (0.0..1.0).contains(r)) {
                match refused {
                    None => refused = Some((face, rho)),
                    Some(_) => more_refused += 1,
                }
            }
            let texture = scene
                .face_texture_id(&face)
                .zip(scene.face_uvs(&face))
                .and_then(|(id, uvs)| {
                    FaceTexture::new(textures[id as usize].clone(), &vertices, &uvs)
                });
            // The loader has dropped degenerate faces; a plane always exists.
            match Plane::from_polygon(&vertices) {
                Some(plane) => surfaces.push(Surface {
                    vertices,
                    plane,
                    rho,
                    texture,
                }),
                None => warnings.push(format!("face {}: no plane, not drawn", face.id)),
            }
        }
        let emitters = scene
            .lights
            .iter()
            .filter_map(|l| match &l.light {
                Light::Area(a) => Some(Emitter {
                    vertices: a.vertices().to_vec(),
                    luminance: l.color.map(|c| c * a.luminance()),
                }),
                _ => None,
            })
            .collect();
        let lights = SceneLights::new(
            scene.lights.iter().map(|l| l.light.clone()).collect(),
            scene.lights.iter().map(|l| l.color).collect(),
        );
        let r = &scene.render;
        SceneInput {
            surfaces,
            emitters,
            lights,
            camera: scene.camera,
            shading: r.shading,
            tolerance: r.tolerance,
            exposure: r.exposure,
            ambient: r.ambient_lux,
            interreflection: r.interreflection,
            indirect_tolerance: r.indirect_tolerance,
            indirect_interpolation: r.indirect_interpolation,
            warnings,
            interreflection_refusal: refused
                .map(|(face, rho)| reflectance_refusal(scene, &face, rho, more_refused)),
        }
    }

    /// Whether a scene that does not say may have interreflection (on by
    /// default): `Err` with the reason when the solve would refuse it, its
    /// reflectances ([`SceneInput::interreflection_refusal`]) or its
    /// surface count (no clusters yet: the root links grow with its
    /// square, [`scanlux_radiosity::check_size`]). Decided before anything
    /// is solved.
    pub fn interreflection_by_default(&self) -> Result<(), String> {
        if let Some(why) = &self.interreflection_refusal {
            return Err(why.clone());
        }
        scanlux_radiosity::check_size(self.surfaces.len(), &scanlux_radiosity::Settings::default())
            .map_err(|e| e.to_string())
    }
}

/// The message refusing interreflection for face `face`, whose (mean)
/// reflectance `rho` has a channel outside [0, 1), with `more` other faces
/// like it.
fn reflectance_refusal(scene: &Scene, face: &Face<'_>, rho: [f64; 3], more: usize) -> String {
    let channel = ["red", "green", "blue"];
    let (c, value) = rho
        .iter()
        .enumerate()
        .find(|(_, r)| !(0.0..1.0).contains(*r))
        .map_or((0, rho[0]), |(c, &r)| (c, r));
    let textured = scene.face_texture(face).is_some();
    let others = match more {
        0 => String::new(),
        1 => ", and 1 more face".to_owned(),
        n => format!(", and {n} more faces"),
    };
    format!(
        "{}: material \"{}\" (face {} of mesh {}{others}) has reflectance {} in its {} channel{}; \
         interreflection needs every reflectance below 1 (a surface that reflects all the light \
         it gets never lets the bounces converge): lower the material's diffuse colour (Kd, or \
         the glTF base colour), or render with --interreflection off",
        scene.geometry_path.display(),
        face.material.name,
        face.id,
        face.mesh,
        Num(value),
        channel[c],
        if textured {
            " (its texture's mean over the face)"
        } else {
            ""
        },
    )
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

    /// The first `count` lights (all of them if there are fewer), with their
    /// colours: the lights axis of `bench --scaling`.
    pub fn first(&self, count: usize) -> SceneLights {
        let k = count.min(self.lights.len());
        SceneLights {
            lights: self.lights[..k].to_vec(),
            colors: self.colors[..k].to_vec(),
        }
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
    fn kinks(&self) -> Vec<Kink> {
        let mut out = Vec::new();
        for (light, color) in self.lights.iter().zip(&self.colors) {
            match light {
                Light::Area(a) => out.push(Kink::Plane(a.plane())),
                Light::Point(s) => {
                    // The image channels are the colour times E.
                    let tint = color.iter().fold(1.0f64, |m, &c| m.max(c));
                    for corner in s.distribution().corners() {
                        let (sin, cos) = corner.theta.sin_cos();
                        out.push(Kink::Cone {
                            apex: s.position(),
                            axis: s.axis(),
                            cos,
                            sin,
                            bend: corner.bend_cd * tint,
                        });
                    }
                }
                _ => {}
            }
        }
        out
    }
    /// Without occlusion nothing casts a shadow.
    fn region_shadow(
        &self,
        _light: usize,
        _face: u32,
        _region: &[DVec3],
        _within: Option<&[u32]>,
    ) -> RegionTest {
        RegionTest {
            shadow: RegionShadow::Unoccluded,
            near: None,
        }
    }
    fn unshadowed(&self, light: usize, p: DVec3, n: DVec3) -> f64 {
        self.lights[light].illuminance(p, n)
    }
}
