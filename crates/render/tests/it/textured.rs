//! Base-colour textures in images: ρ(uv) multiplies E per pixel sample, in
//! exact mode at the pixel's floor point and in Gouraud mode under the
//! interpolated E, without refining the mesh. The expected ρ of each pixel
//! is computed here from the texel bytes (the IEC 61966-2-1 decode written
//! out), the floor point of the design's pixel ray and the UV layout, not
//! by the renderer's texture code.

use std::f64::consts::PI;
use std::sync::Arc;

use scanlux_geom::DVec3;
use scanlux_photometry as ph;
use scanlux_render::pipeline::{RenderStats, render};
use scanlux_render::settings::Shading;
use scanlux_render::shading::Surface;
use scanlux_render::surface_texture::FaceTexture;
use scanlux_scene::texture::{Filter, Sampler, Texture, UvTransform};

use crate::exact_closed_forms::{H, HALF, Lights, W, floor_job, floor_point};

/// Agreement asked of a pixel: closed-form E and a table look-up of ρ in
/// f64 (texels are stored as f32, so ρ carries up to 6e-8 relative).
const PIXEL_REL_TOL: f64 = 1e-6;

/// Texels per side of the test texture.
const N: usize = 4;
/// Metres of floor per texture period.
const PERIOD_M: f64 = 0.75;
/// Pixels whose floor point lies within this many texels of a texel edge
/// are not compared for ρ (which side rounding puts them on is arbitrary).
const EDGE_MARGIN_TEXELS: f64 = 1e-6;

/// The texel bytes: sRGB (r, g, b) varying per texel.
fn texel_bytes() -> Vec<u8> {
    (0..N * N)
        .flat_map(|k| {
            [
                (k * 16 + 10) as u8,
                (250 - k * 13) as u8,
                (k * 7 + 90) as u8,
            ]
        })
        .collect()
}

/// IEC 61966-2-1 decode, written out independently of the loader.
fn srgb_decode(byte: u8) -> f64 {
    let c = f64::from(byte) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// UV of a floor point: u = x / period, v = −z / period (repeating).
fn uv_of(p: DVec3) -> [f64; 2] {
    [p.x / PERIOD_M, -p.z / PERIOD_M]
}

/// The expected ρ at floor point `p` (nearest filter, repeat wrap), or
/// `None` near a texel edge.
fn rho_oracle(p: DVec3) -> Option<[f64; 3]> {
    let [u, v] = uv_of(p);
    let (x, y) = (u.rem_euclid(1.0) * N as f64, v.rem_euclid(1.0) * N as f64);
    let near_edge = |c: f64| (c - c.round()).abs() < EDGE_MARGIN_TEXELS;
    if near_edge(x) || near_edge(y) {
        return None;
    }
    let k = (y.floor() as usize) * N + x.floor() as usize;
    let b = texel_bytes();
    Some([0, 1, 2].map(|c| srgb_decode(b[3 * k + c])))
}

fn floor_vertices() -> Vec<DVec3> {
    vec![
        DVec3::new(-HALF, 0.0, HALF),
        DVec3::new(HALF, 0.0, HALF),
        DVec3::new(HALF, 0.0, -HALF),
        DVec3::new(-HALF, 0.0, -HALF),
    ]
}

/// A texture of sRGB `bytes` (`size` texels), factor 1, nearest filter.
fn nearest_texture(size: (u32, u32), bytes: &[u8]) -> Texture {
    let sampler = Sampler {
        mag_filter: Filter::Nearest,
        min_filter: Filter::Nearest,
        ..Sampler::default()
    };
    Texture::from_srgb8(
        "test".into(),
        size,
        bytes,
        [1.0; 3],
        sampler,
        UvTransform::default(),
        0,
    )
    .unwrap()
}

fn textured_floor() -> Surface {
    let v = floor_vertices();
    let texture = nearest_texture((N as u32, N as u32), &texel_bytes());
    let uvs: Vec<[f64; 2]> = v.iter().map(|&p| uv_of(p)).collect();
    let mut s = Surface::new(v.clone(), [0.5; 3]).unwrap();
    s.texture = Some(FaceTexture::new(Arc::new(texture), &v, &uvs).unwrap());
    s
}

fn nishita() -> (ph::Light, impl Fn(DVec3) -> f64) {
    let s = DVec3::new(0.4, 2.5, -0.7);
    let axis = DVec3::new(0.2, -1.0, 0.1).normalize();
    let i0 = 800.0;
    let dist = ph::Distribution::Nishita(ph::Nishita::new(i0).unwrap());
    let light = ph::Light::Point(ph::PointSource::new(s, axis, None, dist).unwrap());
    // Eq. (7.6)–(7.8): I(θ) = I0 (1 + cos θ)/2, E = I(θ) d / r³.
    (light, move |p: DVec3| {
        let d = s - p;
        let r = d.length();
        i0 * (1.0 - axis.dot(d) / r) / 2.0 * d.y / (r * r * r)
    })
}

fn render_floor(surface: Surface, shading: Shading) -> (scanlux_render::frame::Frame, RenderStats) {
    let (light, _) = nishita();
    let lights = Lights(vec![light]);
    let surfaces = [surface];
    render(
        &floor_job(&surfaces, &lights, shading),
        &scanlux_render::progress::Quiet,
    )
}

fn assert_close(got: f64, want: f64, what: &str) {
    assert!(
        (got - want).abs() <= PIXEL_REL_TOL * want.abs().max(1e-12),
        "{what}: {got} vs {want}"
    );
}

#[test]
fn exact_mode_multiplies_the_exact_illuminance_by_the_texel_at_each_pixel() {
    let (_, e_oracle) = nishita();
    let (frame, _) = render_floor(textured_floor(), Shading::Exact);
    let mut compared = 0;
    let mut texels_seen = std::collections::BTreeSet::new();
    for j in 0..H {
        for i in 0..W {
            let k = (j * W + i) as usize;
            let p = floor_point(i, j).expect("every pixel sees the floor");
            let e = e_oracle(p);
            assert_close(frame.illuminance[k], e, &format!("E at ({i},{j})"));
            let Some(rho) = rho_oracle(p) else { continue };
            texels_seen.insert(format!("{rho:?}"));
            for c in 0..3 {
                assert_close(
                    frame.luminance[k][c],
                    rho[c] * e / PI,
                    &format!("L at ({i},{j}) channel {c}"),
                );
            }
            compared += 1;
        }
    }
    assert!(
        compared > (W * H) as usize * 9 / 10,
        "{compared} pixels compared"
    );
    assert_eq!(texels_seen.len(), N * N, "every texel shows somewhere");
}

#[test]
fn gouraud_interpolates_e_and_takes_rho_per_pixel_without_refining_for_texture() {
    let plain = Surface::new(floor_vertices(), [0.5; 3]).unwrap();
    let (f_plain, st_plain) = render_floor(plain, Shading::Gouraud);
    let (f_tex, st_tex) = render_floor(textured_floor(), Shading::Gouraud);
    // The texture changes neither the mesh nor the illuminance.
    let verts = |st: &RenderStats| st.subdivision.as_ref().map(|s| s.vertices);
    assert_eq!(verts(&st_plain), verts(&st_tex));
    assert!(verts(&st_tex).is_some_and(|v| v > 0));
    assert_eq!(f_plain.illuminance, f_tex.illuminance);
    let mut compared = 0;
    for j in 0..H {
        for i in 0..W {
            let k = (j * W + i) as usize;
            let p = floor_point(i, j).expect("every pixel sees the floor");
            let Some(rho) = rho_oracle(p) else { continue };
            // White light: L_c = ρ_c(uv) · E / π with E the interpolated lux.
            for c in 0..3 {
                assert_close(
                    f_tex.luminance[k][c],
                    rho[c] * f_tex.illuminance[k] / PI,
                    &format!("L at ({i},{j}) channel {c}"),
                );
            }
            compared += 1;
        }
    }
    assert!(
        compared > (W * H) as usize * 9 / 10,
        "{compared} pixels compared"
    );
}

/// The shipped example `assets/textured` end to end (glTF or OBJ + PNG
/// through the loader into the image): every floor pixel's luminance over
/// E/π is the sRGB-decoded checker under its floor point, with the floor
/// point from the design's pixel ray for the scene file's camera and the UV
/// layout generate.py writes (u = x / 4 m, v = z / 4 m from the image's top,
/// 8 × 8 texels, repeat): nearest texel for the glTF (its sampler says so),
/// bilinear between texel centres for the OBJ (MTL names no filter).
fn check_textured_example(scene_file: &str, bilinear: bool) {
    let path = format!(
        "{}/../../assets/textured/{scene_file}",
        env!("CARGO_MANIFEST_DIR")
    );
    // The scene file's camera and generate.py's layout and colours.
    let (eye, look, fov) = (DVec3::new(2.0, 2.6, 6.5), DVec3::new(2.0, 0.0, 1.6), 50.0);
    let (w, h) = (96u32, 72u32);
    let (side, n) = (4.0, 8.0);
    let colours = [[200u8, 90, 60], [235, 225, 200]];
    let texel = |i: f64, j: f64| {
        let k = (i.rem_euclid(n) as usize + j.rem_euclid(n) as usize) % 2;
        colours[k].map(srgb_decode)
    };

    let scene = crate::common::scene_at(&path, (w, h));
    assert!(scene.surfaces.iter().all(|s| s.texture.is_some()));
    let job = crate::common::scene_job(&scene, Shading::Exact, 0.01, 0.0);
    let (frame, _) = render(&job, &scanlux_render::progress::Quiet);

    let f = (look - eye).normalize();
    let r = f.cross(DVec3::Y).normalize();
    let u = r.cross(f);
    let t = (f64::to_radians(fov) / 2.0).tan();
    let mut compared = 0;
    for j in 0..h {
        for i in 0..w {
            let x =
                (2.0 * (f64::from(i) + 0.5) / f64::from(w) - 1.0) * t * f64::from(w) / f64::from(h);
            let y = (1.0 - 2.0 * (f64::from(j) + 0.5) / f64::from(h)) * t;
            let d = f + x * r + y * u;
            let s = -eye.y / d.y;
            let p = eye + s * d;
            let k = (j * w + i) as usize;
            let inside = s > 0.0 && (0.0..side).contains(&p.x) && (0.0..side).contains(&p.z);
            let (tu, tv) = (p.x / side * n, p.z / side * n);
            let near_edge = |c: f64| (c - c.round()).abs() < EDGE_MARGIN_TEXELS;
            if !inside || frame.illuminance[k] <= 0.0 {
                continue;
            }
            let rho = if bilinear {
                let (x, y) = (tu - 0.5, tv - 0.5);
                let (i0, j0) = (x.floor(), y.floor());
                let (fx, fy) = (x - i0, y - j0);
                let (a, b) = (texel(i0, j0), texel(i0 + 1.0, j0));
                let (c, e) = (texel(i0, j0 + 1.0), texel(i0 + 1.0, j0 + 1.0));
                [0, 1, 2].map(|q| {
                    (1.0 - fy) * ((1.0 - fx) * a[q] + fx * b[q])
                        + fy * ((1.0 - fx) * c[q] + fx * e[q])
                })
            } else if near_edge(tu) || near_edge(tv) {
                continue;
            } else {
                texel(tu.floor(), tv.floor())
            };
            for c in 0..3 {
                assert_close(
                    frame.luminance[k][c] * PI / frame.illuminance[k],
                    rho[c],
                    &format!("{scene_file}: ρ at ({i},{j}) channel {c}"),
                );
            }
            compared += 1;
        }
    }
    // The floor covers about a third of the image (2216 of 6912 pixels).
    assert!(
        compared > (w * h) as usize / 4,
        "{compared} pixels compared"
    );
}

#[test]
fn the_textured_gltf_example_shows_its_checker_texel_by_texel() {
    check_textured_example("scene.toml", false);
}

#[test]
fn the_textured_obj_example_shows_its_checker_bilinearly() {
    check_textured_example("scene_obj.toml", true);
}

/// The OBJ example converted by a real tool (obj2gltf 3.2.0, texture and
/// buffer embedded): the same texel-by-texel check, and the very same
/// frame as the OBJ (its f32 positions and UVs are exact here: 0, 1, 4).
#[test]
fn the_obj2gltf_conversion_renders_the_same_frame_as_the_obj() {
    check_textured_example("scene_obj2gltf.toml", true);
    let frame = |name: &str| {
        let path = format!(
            "{}/../../assets/textured/{name}",
            env!("CARGO_MANIFEST_DIR")
        );
        let scene = crate::common::scene_at(&path, (64, 48));
        let job = crate::common::scene_job(&scene, Shading::Exact, 0.01, 0.0);
        render(&job, &scanlux_render::progress::Quiet).0
    };
    let (obj, gltf) = (frame("scene_obj.toml"), frame("scene_obj2gltf.toml"));
    assert_eq!(obj.luminance, gltf.luminance);
    assert_eq!(obj.illuminance, gltf.illuminance);
}

/// Interreflection sees the texture element by element: a 4 × 3 × 5 m grey
/// box (ρ = 0.5) whose floor is one face textured with two texels (dark
/// for z < 2.5, bright beyond, nearest filter) against the same box with
/// the floor cut into two untextured faces of the two texels' ρ. The
/// indirect light on the end walls near the floor must agree within
/// `AGREE_REL` of the local total (both solves at their default tolerance,
/// 0.5 % each, through different hierarchies), and differ by more than
/// that from the box whose floor has the texture's mean alone.
#[test]
fn interreflection_takes_each_elements_own_texture_mean() {
    use scanlux_render::interreflection;
    const AGREE_REL: f64 = 0.01;
    let (dark, bright) = (40u8, 220u8);
    let quad = |a: DVec3, u: DVec3, v: DVec3| vec![a, a + u, a + u + v, a + v];
    let (x, y, z) = (DVec3::X * 4.0, DVec3::Y * 3.0, DVec3::Z * 5.0);
    let o = DVec3::ZERO;
    // Inner-facing walls after the floor: ceiling, x = 0, x = 4, z = 0, z = 5.
    let walls = [
        quad(y, x, z),
        quad(o, y, z),
        quad(x, z, y),
        quad(o, x, y),
        quad(z, y, x),
    ];
    let grey = |v: &Vec<DVec3>| Surface::new(v.clone(), [0.5; 3]).unwrap();
    let floor = quad(o, z, x);
    let texture = nearest_texture((2, 1), &[dark, dark, dark, bright, bright, bright]);
    // u = z / 5 (texel 0 for z < 2.5), v = x / 4.
    let uvs: Vec<[f64; 2]> = floor.iter().map(|p| [p.z / 5.0, p.x / 4.0]).collect();
    let (rho_dark, rho_bright) = (srgb_decode(dark), srgb_decode(bright));
    let mean = (rho_dark + rho_bright) / 2.0;
    let mut textured_floor = Surface::new(floor.clone(), [mean; 3]).unwrap();
    textured_floor.texture = Some(FaceTexture::new(Arc::new(texture), &floor, &uvs).unwrap());
    let half = DVec3::Z * 2.5;
    let cut_floor = [
        Surface::new(quad(o, half, x), [rho_dark; 3]).unwrap(),
        Surface::new(quad(half, half, x), [rho_bright; 3]).unwrap(),
    ];
    // A downward Nishita lamp under the ceiling's centre.
    let dist = ph::Distribution::Nishita(ph::Nishita::new(400.0).unwrap());
    let light = ph::PointSource::new(DVec3::new(2.0, 2.5, 2.5), -DVec3::Y, None, dist).unwrap();
    let lights = Lights(vec![ph::Light::Point(light)]);
    // Probes 0.3 m above the floor on the z = 0 and z = 5 walls.
    let probes = [
        (DVec3::new(2.0, 0.3, 0.0), DVec3::Z),
        (DVec3::new(2.0, 0.3, 5.0), -DVec3::Z),
    ];
    let indirect = |surfaces: Vec<Surface>| -> Vec<(f64, f64)> {
        let occ = scanlux_visibility::Occluders::new(
            surfaces.iter().map(|s| s.vertices.clone()).collect(),
        );
        let sol = interreflection::solve(
            &surfaces,
            &occ,
            &lights,
            None,
            &scanlux_render::progress::Quiet,
        )
        .unwrap();
        probes
            .iter()
            .map(|&(p, n)| {
                // The wall the probe is on, by its plane.
                let face = surfaces
                    .iter()
                    .position(|s| {
                        s.plane.normal.dot(n) > 0.99 && s.plane.signed_distance(p).abs() < 1e-12
                    })
                    .unwrap() as u32;
                let e = sol.indirect(face, p, n);
                let total = lights.0[0].illuminance(p, n) + e[1];
                (e[1], total)
            })
            .collect()
    };
    let with_floor = |floor: Vec<Surface>| {
        let mut s = floor;
        s.extend(walls.iter().map(grey));
        s
    };
    let textured = indirect(with_floor(vec![textured_floor.clone()]));
    let cut = indirect(with_floor(cut_floor.to_vec()));
    let mut uniform_floor = textured_floor;
    uniform_floor.texture = None;
    let uniform = indirect(with_floor(vec![uniform_floor]));
    for k in 0..probes.len() {
        let ((t, total), (c, _), (u, _)) = (textured[k], cut[k], uniform[k]);
        println!(
            "probe {k}: textured {t:.4}, cut floor {c:.4}, floor mean {u:.4} (total {total:.2})"
        );
        assert!((t - c).abs() <= AGREE_REL * total, "probe {k}: {t} vs {c}");
        assert!(
            (u - c).abs() > 3.0 * AGREE_REL * total,
            "probe {k}: {u} vs {c}"
        );
    }
}
