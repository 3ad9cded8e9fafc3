//! Exact mode against closed forms, pixel by pixel: an unoccluded floor under
//! a Nishita point source, a tube and a rectangle. Each pixel's expected
//! luminance is computed here, independently of the renderer, from the
//! formula at the pixel's ray–floor intersection (design §2 pixel rays).

use std::f64::consts::PI;

use scanlux_geom::DVec3;
use scanlux_photometry as ph;
use scanlux_render::pipeline::{Job, render};
use scanlux_render::settings::{Settings, Shading};
use scanlux_render::shading::{LightField, RegionShadow, RegionTest, Surface};
use scanlux_scene::Camera;

/// Agreement asked of every pixel: the kernels are closed forms in f64, the
/// oracles are closed forms or converged quadrature, so only rounding and
/// the quadrature's own error (< 1e-12 relative here) separate them.
const PIXEL_REL_TOL: f64 = 1e-9;

pub(crate) const W: u32 = 48;
pub(crate) const H: u32 = 36;
const RHO: [f64; 3] = [0.5, 0.6, 0.7];

pub(crate) struct Lights(pub(crate) Vec<ph::Light>);

impl LightField for Lights {
    fn len(&self) -> usize {
        self.0.len()
    }
    fn color(&self, _: usize) -> [f64; 3] {
        [1.0; 3]
    }
    fn illuminance(&self, l: usize, p: DVec3, n: DVec3, _: Option<u32>) -> f64 {
        self.0[l].illuminance(p, n)
    }
    fn region_shadow(&self, _: usize, _: u32, _: &[DVec3], _: Option<&[u32]>) -> RegionTest {
        RegionTest {
            shadow: RegionShadow::Unoccluded,
            near: None,
        }
    }
    fn unshadowed(&self, l: usize, p: DVec3, n: DVec3) -> f64 {
        self.0[l].illuminance(p, n)
    }
}

fn floor() -> Surface {
    let v = vec![
        DVec3::new(-HALF, 0.0, HALF),
        DVec3::new(HALF, 0.0, HALF),
        DVec3::new(HALF, 0.0, -HALF),
        DVec3::new(-HALF, 0.0, -HALF),
    ];
    Surface::new(v, RHO).unwrap()
}

/// Half the floor's side: large enough that every pixel sees the floor.
pub(crate) const HALF: f64 = 100.0;
pub(crate) const EYE: DVec3 = DVec3::new(0.3, 4.0, 5.0);
pub(crate) const LOOK: DVec3 = DVec3::new(0.0, 0.0, 0.0);
pub(crate) const FOV: f64 = 70.0;

/// Ray–floor intersection through pixel (i, j) from the design's formula.
pub(crate) fn floor_point(i: u32, j: u32) -> Option<DVec3> {
    let f = (LOOK - EYE).normalize();
    let r = f.cross(DVec3::Y).normalize();
    let u = r.cross(f);
    let t = (FOV.to_radians() / 2.0).tan();
    let x = (2.0 * (f64::from(i) + 0.5) / f64::from(W) - 1.0) * t * f64::from(W) / f64::from(H);
    let y = (1.0 - 2.0 * (f64::from(j) + 0.5) / f64::from(H)) * t;
    let d = f + x * r + y * u;
    let s = -EYE.y / d.y;
    let p = EYE + s * d;
    (s > 0.0 && p.x.abs() < HALF && p.z.abs() < HALF).then_some(p)
}

/// `surfaces` under `lights` seen by the floor camera (EYE, LOOK, FOV, W × H),
/// tolerance 0.01, no ambient, one sample per pixel.
pub(crate) fn floor_job<'a>(
    surfaces: &'a [Surface],
    lights: &'a Lights,
    shading: Shading,
) -> Job<'a> {
    Job {
        surfaces,
        emitters: &[],
        lights,
        indirect: None,
        camera: Camera::new(EYE, LOOK, DVec3::Y, FOV, (W, H)).unwrap(),
        settings: Settings {
            shading,
            tolerance: 0.01,
            ambient: 0.0,
            samples: 1,
            light_skip: true,
            indirect_interpolation: 0.0,
        },
    }
}

fn check(lights: Vec<ph::Light>, oracle: impl Fn(DVec3) -> f64) {
    let surfaces = [floor()];
    let lights = Lights(lights);
    let job = floor_job(&surfaces, &lights, Shading::Exact);
    let (frame, _) = render(&job, &scanlux_render::progress::Quiet);
    let mut checked = 0;
    for j in 0..H {
        for i in 0..W {
            let k = (j * W + i) as usize;
            let Some(p) = floor_point(i, j) else { continue };
            assert_eq!(frame.face[k], Some(0), "pixel ({i},{j})");
            let e = oracle(p);
            let got_e = frame.illuminance[k];
            assert!(
                (got_e - e).abs() <= PIXEL_REL_TOL * e.abs().max(1e-12),
                "pixel ({i},{j}) at {p}: E {got_e} vs {e}"
            );
            for c in 0..3 {
                let l = RHO[c] * e / PI;
                let got = frame.luminance[k][c];
                assert!(
                    (got - l).abs() <= PIXEL_REL_TOL * l.abs().max(1e-12),
                    "pixel ({i},{j}) channel {c}: L {got} vs {l}"
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, (W * H) as usize, "every pixel sees the floor");
}

#[test]
fn nishita_point_source_over_a_floor() {
    let s = DVec3::new(0.4, 2.5, -0.7);
    let axis = DVec3::new(0.2, -1.0, 0.1).normalize();
    let i0 = 800.0;
    let dist = ph::Distribution::Nishita(ph::Nishita::new(i0).unwrap());
    let light = ph::Light::Point(ph::PointSource::new(s, axis, None, dist).unwrap());
    check(vec![light], |p| {
        // Eq. (7.6)–(7.8): I(θ) = I0 (1 + cos θ)/2, E = I(θ) d / r³.
        let d = s - p;
        let r = d.length();
        let cos_theta = -axis.dot(d) / r;
        i0 * (1.0 + cos_theta) / 2.0 * d.y / (r * r * r)
    });
}

/// Composite Gauss–Legendre (8 points on each of 256 panels) of eq. (7.9):
/// E = I ∫ sin θ cos β / r² dl along A→B.
fn tube_oracle(a: DVec3, b: DVec3, i: f64, p: DVec3, n: DVec3) -> f64 {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const WT: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let len = (b - a).length();
    let u = (b - a) / len;
    let panels = 256;
    let h = len / f64::from(panels);
    let mut sum = 0.0;
    for k in 0..panels {
        let c = (f64::from(k) + 0.5) * h;
        for (x, w) in X.iter().zip(WT) {
            for s in [-1.0, 1.0] {
                let l = c + s * x * h / 2.0;
                let q = a + l * u;
                let d = q - p;
                let r = d.length();
                let cos_beta = n.dot(d) / r;
                let sin_theta = u.cross(d).length() / r;
                if cos_beta > 0.0 {
                    sum += w * h / 2.0 * sin_theta * cos_beta / (r * r);
                }
            }
        }
    }
    i * sum
}

#[test]
fn tube_over_a_floor() {
    let (a, b) = (DVec3::new(-1.0, 2.0, -0.5), DVec3::new(1.5, 2.2, 0.3));
    let i = 150.0;
    let light = ph::Light::Linear(ph::LinearSource::new(a, b, i).unwrap());
    check(vec![light], |p| tube_oracle(a, b, i, p, DVec3::Y));
}

/// The parallel-plane corner form factor (literature §3.2).
fn f_par(x: f64, y: f64, h: f64) -> f64 {
    let (x, y) = (x / h, y / h);
    let sx = (1.0 + x * x).sqrt();
    let sy = (1.0 + y * y).sqrt();
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

#[test]
fn rectangle_over_a_floor() {
    // A horizontal 1.2 m × 0.8 m panel at y = 2.8, lit side down
    // (counter-clockwise seen from below).
    let (x0, x1, z0, z1, h) = (-0.5, 0.7, -1.0, -0.2, 2.8);
    let verts = vec![
        DVec3::new(x0, h, z0),
        DVec3::new(x1, h, z0),
        DVec3::new(x1, h, z1),
        DVec3::new(x0, h, z1),
    ];
    let ls = 3000.0;
    let light = ph::Light::Area(ph::AreaSource::new(verts, ls).unwrap());
    check(vec![light], |p| {
        // Signed corner decomposition: F = G(x1,z1) − G(x0,z1) − G(x1,z0) + G(x0,z0),
        // G(x, z) = sgn(x) sgn(z) F_par(|x|, |z|) relative to the foot of P.
        let g = |x: f64, z: f64| {
            let (dx, dz) = (x - p.x, z - p.z);
            dx.signum() * dz.signum() * f_par(dx.abs(), dz.abs(), h)
        };
        ls * PI * (g(x1, z1) - g(x0, z1) - g(x1, z0) + g(x0, z0))
    });
}

#[test]
fn the_oracles_agree_with_textbook_values() {
    // a = b = h = 1: F_par = 0.1385316060 (literature §3.2).
    assert!((f_par(1.0, 1.0, 1.0) - 0.138_531_606_0).abs() < 1e-10);
    // An infinitely long tube parallel to the floor at height h gives
    // E = π I / (2 h) directly below; a long finite one comes close.
    let e = tube_oracle(
        DVec3::new(-200.0, 2.0, 0.0),
        DVec3::new(200.0, 2.0, 0.0),
        100.0,
        DVec3::ZERO,
        DVec3::Y,
    );
    assert!((e - PI * 100.0 / 4.0).abs() / e < 1e-5, "{e}");
}

/// Supersampled frames are rendered in bands of output rows
/// (`limits::BAND_SAMPLES`): 16 × 16 samples on a 128 × 96 image make
/// bands of ⌊2²¹ / (128·16·16)⌋ = 64 rows, so the frame is two bands (64,
/// 32). Each pixel is the box filter of its 256 samples, checked against the
/// closed form at every sample's floor point, and a window whose rows
/// straddle the band boundary of the whole frame (rows 48..80, one band of
/// its own) has the same bits as those rows of the whole frame.
#[test]
fn supersampled_frames_render_in_bands_with_the_same_bits() {
    const BW: u32 = 128;
    const BH: u32 = 96;
    const S: u32 = 16;
    assert_eq!(scanlux_render::limits::band_rows(BW * S, S), 64);
    let s = DVec3::new(0.4, 2.5, -0.7);
    let axis = DVec3::new(0.2, -1.0, 0.1).normalize();
    let i0 = 800.0;
    let dist = ph::Distribution::Nishita(ph::Nishita::new(i0).unwrap());
    let lights = Lights(vec![ph::Light::Point(
        ph::PointSource::new(s, axis, None, dist).unwrap(),
    )]);
    let surfaces = [floor()];
    let camera = Camera::new(EYE, LOOK, DVec3::Y, FOV, (BW, BH)).unwrap();
    let job = Job {
        surfaces: &surfaces,
        emitters: &[],
        lights: &lights,
        indirect: None,
        camera,
        settings: Settings {
            shading: Shading::Exact,
            tolerance: 0.01,
            ambient: 0.0,
            samples: S,
            light_skip: true,
            indirect_interpolation: 0.0,
        },
    };
    let quiet = &scanlux_render::progress::Quiet;
    let (frame, _) = render(&job, quiet);
    // The oracle: the design's pixel ray through each sample centre of the
    // 16× image, met with the floor, Eq. (7.6)–(7.8) there, box-filtered.
    let (ws, hs) = (BW * S, BH * S);
    let f = (LOOK - EYE).normalize();
    let r = f.cross(DVec3::Y).normalize();
    let u = r.cross(f);
    let t = (FOV.to_radians() / 2.0).tan();
    let e_at = |i: u32, j: u32| {
        let x =
            (2.0 * (f64::from(i) + 0.5) / f64::from(ws) - 1.0) * t * f64::from(ws) / f64::from(hs);
        let y = (1.0 - 2.0 * (f64::from(j) + 0.5) / f64::from(hs)) * t;
        let d = f + x * r + y * u;
        let p = EYE + (-EYE.y / d.y) * d;
        assert!(
            d.y < 0.0 && p.x.abs() < HALF && p.z.abs() < HALF,
            "every sample sees the floor"
        );
        let d = s - p;
        let rr = d.length();
        i0 * (1.0 + (-axis.dot(d) / rr)) / 2.0 * d.y / (rr * rr * rr)
    };
    for (j, i) in [(0, 0), (63, 127), (64, 5), (95, 64), (30, 100)] {
        let mut sum = 0.0;
        for sj in 0..S {
            for si in 0..S {
                sum += e_at(i * S + si, j * S + sj);
            }
        }
        let e = sum / f64::from(S * S);
        let got = frame.illuminance[(j * BW + i) as usize];
        assert!(
            (got - e).abs() <= PIXEL_REL_TOL * e,
            "pixel ({i},{j}): {got} vs {e}"
        );
    }
    let window = scanlux_render::window::PixelBounds {
        x0: 0,
        x1: BW,
        y0: 48,
        y1: 80,
    };
    let (part, _) = scanlux_render::pipeline::render_window(&job, window, quiet);
    let rows = 48 * BW as usize..80 * BW as usize;
    assert_eq!(part.luminance, frame.luminance[rows.clone()]);
    assert_eq!(part.illuminance, frame.illuminance[rows.clone()]);
    assert_eq!(part.face, frame.face[rows]);
}
