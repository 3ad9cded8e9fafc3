//! Shared test fixtures.

use std::path::Path;

use scanlux_render::input::SceneInput;
use scanlux_render::interreflection::{self, Solution};
use scanlux_render::pipeline::Job;
use scanlux_render::settings::{Settings, Shading};
use scanlux_render::shadows::ShadowedLights;
use scanlux_visibility::Occluders;

pub mod room;

/// The scene file at `path`, its camera resized to `w` × `h`.
pub fn scene_at(path: &str, (w, h): (u32, u32)) -> SceneInput {
    let mut scene = scanlux_render::load_scene(Path::new(path)).unwrap();
    scene.camera = scene.camera.with_size(w, h).unwrap();
    scene
}

/// `scene`'s lights with shadows over `occluders`, planned for the sides
/// its camera sees (as `scanlux render` has them).
pub fn camera_lights<'a>(scene: &'a SceneInput, occluders: &'a Occluders) -> ShadowedLights<'a> {
    let normals: Vec<_> = scene
        .surfaces
        .iter()
        .map(|s| scanlux_render::shading::normal_toward(s, scene.camera.eye()))
        .collect();
    ShadowedLights::planned(&scene.lights, occluders, &normals)
}

/// A job for `scene` as loaded (its lights unplanned, direct light only, one
/// sample per pixel).
pub fn scene_job(scene: &SceneInput, shading: Shading, tolerance: f64, ambient: f64) -> Job<'_> {
    Job {
        surfaces: &scene.surfaces,
        emitters: &scene.emitters,
        lights: &scene.lights,
        indirect: None,
        camera: scene.camera,
        settings: Settings {
            shading,
            tolerance,
            ambient,
            samples: 1,
            light_skip: true,
            indirect_interpolation: 0.0,
        },
    }
}

/// `scene`'s interreflection solved to `tolerance` over `occluders` (the
/// scene's faces), its direct light unplanned (both sides of every
/// surface), without progress output.
pub fn solve_indirect<'o>(
    scene: &SceneInput,
    occluders: &'o Occluders,
    tolerance: f64,
) -> Solution<'o> {
    let unplanned = ShadowedLights::unplanned(&scene.lights, occluders);
    interreflection::solve(
        &scene.surfaces,
        occluders,
        &unplanned,
        Some(tolerance),
        &scanlux_render::progress::Quiet,
    )
    .unwrap()
}
