//! STOP-GAP scene loader, to be replaced by `scanlux-scene` when it lands.
//!
//! Reads the issue-3 TOML scene format (the subset the shipped fig7_6 scene
//! uses: point, linear and area lights with every distribution form but
//! photometric files) and an OBJ through tobj, and builds a
//! [`crate::input::SceneInput`]. Unknown keys are errors.

use std::path::{Path, PathBuf};

use scanlux_geom::{DVec3, Plane};
use scanlux_photometry as ph;
use serde::Deserialize;

use crate::camera::View;
use crate::input::{SceneInput, SceneLights};
use crate::pipeline::Shading;
use crate::shading::{Emitter, Surface};
use crate::tonemap::Exposure;

type V3 = [f64; 3];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileToml {
    scene: SceneToml,
    camera: Option<CameraToml>,
    render: Option<RenderToml>,
    #[serde(default)]
    light: Vec<LightToml>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneToml {
    geometry: PathBuf,
    #[serde(default = "one")]
    scale: f64,
}

fn one() -> f64 {
    1.0
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraToml {
    eye: V3,
    look_at: V3,
    #[serde(default = "y_up")]
    up: V3,
    #[serde(default = "default_fov")]
    fov_y_deg: f64,
    #[serde(default = "default_width")]
    width: u32,
    #[serde(default = "default_height")]
    height: u32,
}

fn y_up() -> V3 {
    [0.0, 1.0, 0.0]
}
fn default_fov() -> f64 {
    50.0
}
fn default_width() -> u32 {
    640
}
fn default_height() -> u32 {
    480
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RenderToml {
    shading: Option<String>,
    tolerance: Option<f64>,
    exposure: Option<ExposureToml>,
    ambient: Option<f64>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum ExposureToml {
    Word(String),
    Luminance(f64),
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
enum LightToml {
    Point {
        position: V3,
        #[serde(default = "down")]
        axis: V3,
        intensity: f64,
        #[serde(default)]
        distribution: Option<DistToml>,
        color: Option<V3>,
    },
    Linear {
        from: V3,
        to: V3,
        intensity: f64,
        color: Option<V3>,
    },
    Area {
        vertices: Vec<V3>,
        luminance: f64,
        color: Option<V3>,
    },
}

fn down() -> V3 {
    [0.0, -1.0, 0.0]
}

#[derive(Deserialize)]
#[serde(untagged)]
enum DistToml {
    Word(String),
    CosinePower {
        cosine_power: f64,
    },
    Step {
        step_deg: f64,
        relative: Vec<f64>,
    },
    Angles {
        angles_deg: Vec<f64>,
        relative: Vec<f64>,
    },
    Spot {
        spot: SpotToml,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpotToml {
    inner_deg: f64,
    outer_deg: f64,
}

fn v(a: V3) -> DVec3 {
    DVec3::from_array(a)
}

fn err(path: &Path, m: impl std::fmt::Display) -> String {
    format!("{}: {m}", path.display())
}

/// Loads a scene file (stop-gap; see the module docs).
pub fn load(path: &Path) -> Result<SceneInput, String> {
    let text = std::fs::read_to_string(path).map_err(|e| err(path, e))?;
    let file: FileToml = toml::from_str(&text).map_err(|e| err(path, e))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let obj_path = dir.join(&file.scene.geometry);
    let opts = tobj::LoadOptions {
        single_index: true,
        triangulate: false,
        ..Default::default()
    };
    let (models, materials) = tobj::load_obj(&obj_path, &opts).map_err(|e| err(&obj_path, e))?;
    let mut warnings = Vec::new();
    let materials = materials.unwrap_or_else(|e| {
        warnings.push(format!(
            "{}: materials: {e}; using ρ = 0.8",
            obj_path.display()
        ));
        Vec::new()
    });
    let scale = file.scene.scale;
    let mut surfaces = Vec::new();
    for m in &models {
        let mesh = &m.mesh;
        let rho = mesh
            .material_id
            .and_then(|id| materials.get(id))
            .and_then(|mat| mat.diffuse)
            .map_or([0.8; 3], |d| d.map(f64::from));
        let pos = |i: u32| {
            let k = 3 * i as usize;
            DVec3::new(
                f64::from(mesh.positions[k]),
                f64::from(mesh.positions[k + 1]),
                f64::from(mesh.positions[k + 2]),
            ) * scale
        };
        let arities: Vec<u32> = if mesh.face_arities.is_empty() {
            vec![3; mesh.indices.len() / 3]
        } else {
            mesh.face_arities.clone()
        };
        let mut start = 0usize;
        for a in arities {
            let idx = &mesh.indices[start..start + a as usize];
            start += a as usize;
            let vertices: Vec<DVec3> = idx.iter().map(|&i| pos(i)).collect();
            match Plane::from_polygon(&vertices) {
                Some(plane) => surfaces.push(Surface {
                    vertices,
                    plane,
                    rho,
                }),
                None => warnings.push(format!("{}: dropped a zero-area face", obj_path.display())),
            }
        }
    }

    let mut lights = Vec::new();
    let mut colors = Vec::new();
    let mut emitters = Vec::new();
    for (k, l) in file.light.iter().enumerate() {
        let lerr = |e: &dyn std::fmt::Display| err(path, format!("light {k}: {e}"));
        let (light, color) = match l {
            LightToml::Point {
                position,
                axis,
                intensity,
                distribution,
                color,
            } => {
                let i0 = *intensity;
                let dist = match distribution {
                    None => {
                        ph::Distribution::Isotropic(ph::Isotropic::new(i0).map_err(|e| lerr(&e))?)
                    }
                    Some(DistToml::Word(w)) if w == "isotropic" => {
                        ph::Distribution::Isotropic(ph::Isotropic::new(i0).map_err(|e| lerr(&e))?)
                    }
                    Some(DistToml::Word(w)) if w == "nishita" => {
                        ph::Distribution::Nishita(ph::Nishita::new(i0).map_err(|e| lerr(&e))?)
                    }
                    Some(DistToml::Word(w)) => {
                        return Err(lerr(&format!(
                            "unknown distribution {w:?}; write \"nishita\", \"isotropic\" or a table"
                        )));
                    }
                    Some(DistToml::CosinePower { cosine_power }) => ph::Distribution::CosinePower(
                        ph::CosinePower::new(i0, *cosine_power).map_err(|e| lerr(&e))?,
                    ),
                    Some(DistToml::Step { step_deg, relative }) => {
                        let cd: Vec<f64> = relative.iter().map(|r| r * i0).collect();
                        ph::Distribution::Tabulated(
                            ph::Tabulated::uniform(*step_deg, cd).map_err(|e| lerr(&e))?,
                        )
                    }
                    Some(DistToml::Angles {
                        angles_deg,
                        relative,
                    }) => {
                        let cd: Vec<f64> = relative.iter().map(|r| r * i0).collect();
                        ph::Distribution::Tabulated(
                            ph::Tabulated::from_angles(angles_deg.clone(), cd)
                                .map_err(|e| lerr(&e))?,
                        )
                    }
                    Some(DistToml::Spot { spot }) => ph::Distribution::Spot(
                        ph::Spot::new(i0, spot.inner_deg.to_radians(), spot.outer_deg.to_radians())
                            .map_err(|e| lerr(&e))?,
                    ),
                };
                let src = ph::PointSource::new(v(*position), v(*axis), None, dist)
                    .map_err(|e| lerr(&e))?;
                (ph::Light::Point(src), color.unwrap_or([1.0; 3]))
            }
            LightToml::Linear {
                from,
                to,
                intensity,
                color,
            } => (
                ph::Light::Linear(
                    ph::LinearSource::new(v(*from), v(*to), *intensity).map_err(|e| lerr(&e))?,
                ),
                color.unwrap_or([1.0; 3]),
            ),
            LightToml::Area {
                vertices,
                luminance,
                color,
            } => {
                let verts: Vec<DVec3> = vertices.iter().map(|p| v(*p)).collect();
                let c = color.unwrap_or([1.0; 3]);
                emitters.push(Emitter {
                    vertices: verts.clone(),
                    luminance: c.map(|x| x * luminance),
                });
                (
                    ph::Light::Area(ph::AreaSource::new(verts, *luminance).map_err(|e| lerr(&e))?),
                    c,
                )
            }
        };
        lights.push(light);
        colors.push(color);
    }
    if lights.is_empty() {
        return Err(err(path, "a scene needs at least one [[light]]"));
    }

    let cam = file
        .camera
        .ok_or_else(|| err(path, "the stop-gap loader needs a [camera] section"))?;
    let view = View::new(
        v(cam.eye),
        v(cam.look_at),
        v(cam.up),
        cam.fov_y_deg,
        cam.width,
        cam.height,
    );
    let r = file.render;
    let shading = match r.as_ref().and_then(|r| r.shading.as_deref()) {
        None | Some("gouraud") => Shading::Gouraud,
        Some("exact") => Shading::Exact,
        Some(o) => {
            return Err(err(
                path,
                format!("shading {o:?}: write \"gouraud\" or \"exact\""),
            ));
        }
    };
    let exposure = match r.as_ref().and_then(|r| r.exposure.as_ref()) {
        None => Exposure::Auto,
        Some(ExposureToml::Word(w)) if w == "auto" => Exposure::Auto,
        Some(ExposureToml::Luminance(l)) if *l > 0.0 => Exposure::Fixed(*l),
        Some(_) => {
            return Err(err(
                path,
                "exposure: write \"auto\" or a luminance in cd/m² > 0",
            ));
        }
    };
    Ok(SceneInput {
        surfaces,
        emitters,
        lights: SceneLights::new(lights, colors),
        view,
        shading,
        tolerance: r.as_ref().and_then(|r| r.tolerance).unwrap_or(0.01),
        exposure,
        ambient: r.as_ref().and_then(|r| r.ambient).unwrap_or(0.0),
        warnings,
    })
}
