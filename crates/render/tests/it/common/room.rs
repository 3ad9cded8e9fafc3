//! The test and bench room: 6 × 3 × 5 m with a box and a table top, lit by
//! a tube, three point sources (Nishita, glTF spot, 10° table) and a ceiling
//! panel. Built in code so the bench needs no scene file.

use scanlux_geom::DVec3;
use scanlux_photometry as ph;
use scanlux_render::frame::Frame;
use scanlux_render::input::SceneLights;
use scanlux_render::pipeline::{Job, RenderStats, render};
use scanlux_render::settings::{Settings, Shading};
use scanlux_render::shading::{Emitter, Surface, normal_toward};
use scanlux_render::shadows::ShadowedLights;
use scanlux_scene::Camera;
use scanlux_visibility::Occluders;

fn quad(a: DVec3, u: DVec3, v: DVec3, rho: [f64; 3]) -> Surface {
    let vertices = vec![a, a + u, a + u + v, a + v];
    Surface::new(vertices, rho).unwrap()
}

/// Six faces of an axis-aligned box, outward.
fn block(lo: DVec3, hi: DVec3, rho: [f64; 3], out: &mut Vec<Surface>) {
    let d = hi - lo;
    let (x, y, z) = (DVec3::X * d.x, DVec3::Y * d.y, DVec3::Z * d.z);
    out.push(quad(lo, z, x, rho)); // bottom
    out.push(quad(lo + y, x, z, rho)); // top
    out.push(quad(lo, x, y, rho)); // back (−z)
    out.push(quad(lo + z, y, x, rho)); // front (+z)
    out.push(quad(lo, y, z, rho)); // left (−x)
    out.push(quad(lo + x, z, y, rho)); // right (+x)
}

/// The room: surfaces, the panel as drawn, and the lights.
pub fn room() -> (Vec<Surface>, Vec<Emitter>, SceneLights) {
    let (w, h, d) = (6.0, 3.0, 5.0);
    let wall = [0.75; 3];
    let mut s = vec![
        quad(
            DVec3::new(0.0, 0.0, d),
            DVec3::X * w,
            DVec3::NEG_Z * d,
            [0.45, 0.4, 0.35],
        ),
        quad(
            DVec3::new(0.0, h, 0.0),
            DVec3::X * w,
            DVec3::Z * d,
            [0.85; 3],
        ),
        quad(DVec3::ZERO, DVec3::X * w, DVec3::Y * h, wall),
        quad(
            DVec3::new(0.0, 0.0, d),
            DVec3::NEG_Z * d,
            DVec3::Y * h,
            wall,
        ),
        quad(DVec3::new(w, 0.0, 0.0), DVec3::Z * d, DVec3::Y * h, wall),
    ];
    block(
        DVec3::new(1.0, 0.0, 1.0),
        DVec3::new(2.0, 0.8, 2.0),
        [0.6, 0.3, 0.2],
        &mut s,
    );
    block(
        DVec3::new(3.5, 0.7, 2.0),
        DVec3::new(5.0, 0.75, 3.0),
        [0.5; 3],
        &mut s,
    );
    let panel = vec![
        DVec3::new(2.5, 2.99, 2.0),
        DVec3::new(3.5, 2.99, 2.0),
        DVec3::new(3.5, 2.99, 3.0),
        DVec3::new(2.5, 2.99, 3.0),
    ];
    let ls = 800.0;
    let point = |x: f64, z: f64, dist: ph::Distribution| {
        ph::Light::Point(
            ph::PointSource::new(DVec3::new(x, 2.7, z), DVec3::NEG_Y, None, dist).unwrap(),
        )
    };
    let lights = vec![
        ph::Light::Linear(
            ph::LinearSource::new(DVec3::new(1.0, 2.9, 1.0), DVec3::new(5.0, 2.9, 1.0), 60.0)
                .unwrap(),
        ),
        point(
            1.0,
            3.5,
            ph::Distribution::Nishita(ph::Nishita::new(300.0).unwrap()),
        ),
        point(
            3.0,
            0.5,
            ph::Distribution::Spot(
                ph::Spot::new(900.0, 20f64.to_radians(), 35f64.to_radians()).unwrap(),
            ),
        ),
        point(
            5.0,
            3.5,
            ph::Distribution::Tabulated(
                ph::Tabulated::uniform(10.0, vec![400.0, 380.0, 300.0, 150.0, 40.0, 0.0]).unwrap(),
            ),
        ),
        ph::Light::Area(ph::AreaSource::new(panel.clone(), ls).unwrap()),
    ];
    let emitters = vec![Emitter {
        vertices: panel,
        luminance: [ls; 3],
    }];
    let colors = vec![[1.0; 3]; lights.len()];
    (s, emitters, SceneLights::new(lights, colors))
}

/// Renders the room at `width`×`height` with exact shadows (every surface
/// occludes; one culling plan per light) and no ambient, on the calling
/// thread pool.
pub fn render_room(
    shading: Shading,
    tolerance: f64,
    width: u32,
    height: u32,
) -> (Frame, RenderStats) {
    let settings = Settings {
        shading,
        tolerance,
        ambient: 0.0,
        samples: 1,
        light_skip: true,
        indirect_interpolation: 0.0,
    };
    render_room_with(settings, width, height)
}

/// [`render_room`] with any `settings`.
pub fn render_room_with(settings: Settings, width: u32, height: u32) -> (Frame, RenderStats) {
    let (s, e, l) = room();
    let occluders = Occluders::new(s.iter().map(|f| f.vertices.clone()).collect());
    let eye = DVec3::new(3.0, 1.6, 4.9);
    let normals: Vec<DVec3> = s.iter().map(|f| normal_toward(f, eye)).collect();
    let lights = ShadowedLights::planned(&l, &occluders, &normals);
    let job = Job {
        surfaces: &s,
        emitters: &e,
        lights: &lights,
        indirect: None,
        camera: Camera::new(
            eye,
            DVec3::new(3.0, 1.0, 0.0),
            DVec3::Y,
            65.0,
            (width, height),
        )
        .unwrap(),
        settings,
    };
    render(&job, &scanlux_render::progress::Quiet)
}
