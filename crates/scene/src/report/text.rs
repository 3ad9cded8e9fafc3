//! The text form of a [`SceneReport`], what `scanlux info` prints without
//! `--json`: the scene file, then one section each for the geometry,
//! materials, lights, camera, render settings and warnings.

use std::fmt;

use super::{
    CameraReport, GeometryReport, LightReport, MaterialReport, PbrReport, SceneReport,
    TextureReport,
};
use crate::error::LoadWarning;
use crate::light::{LightOrigin, PhotometricSummary};
use crate::num::{Fixed, Num};
use crate::render_settings::{Exposure, RenderSettings};

/// A 3-vector as `(x, y, z)` with three decimals.
struct V3([f64; 3]);

impl fmt::Display for V3 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `+ 0.0` turns −0 into +0, so an axis prints as (0.000, -1.000, 0.000).
        let [x, y, z] = self.0.map(|c| c + 0.0);
        write!(f, "({}, {}, {})", Fixed(x, 3), Fixed(y, 3), Fixed(z, 3))
    }
}

impl fmt::Display for SceneReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "scene     {}", self.scene)?;
        write_geometry(f, &self.geometry)?;
        writeln!(f, "materials {}", self.materials.len())?;
        for m in &self.materials {
            write_material(f, m)?;
        }
        writeln!(
            f,
            "lights    {} (total flux {} lm)",
            self.lights.len(),
            Fixed(self.total_flux_lm, 1)
        )?;
        for l in &self.lights {
            write_light(f, l)?;
        }
        write_camera(f, &self.camera)?;
        write_render(f, &self.render)?;
        write_warnings(f, &self.warnings)
    }
}

/// The `geometry` lines: file and scale, counts and area (m²), bounds and
/// size (m).
fn write_geometry(f: &mut fmt::Formatter<'_>, g: &GeometryReport) -> fmt::Result {
    writeln!(
        f,
        "geometry  {} (scale {} m per unit)",
        g.file,
        Num(g.scale)
    )?;
    writeln!(
        f,
        "          {} meshes, {} faces, {} vertices, {} m² of surface",
        g.meshes,
        g.faces,
        g.vertices,
        Fixed(g.area_m2, 3)
    )?;
    match (g.bounds_min, g.bounds_max) {
        (Some(lo), Some(hi)) => {
            let size = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
            writeln!(
                f,
                "          bounds {} .. {} m, size {} × {} × {} m",
                V3(lo),
                V3(hi),
                Fixed(size[0], 3),
                Fixed(size[1], 3),
                Fixed(size[2], 3)
            )
        }
        _ => writeln!(f, "          bounds: empty (no faces)"),
    }
}

/// One material's line: id, name, ρ and face count, then its glTF
/// parameters if it has them.
fn write_material(f: &mut fmt::Formatter<'_>, m: &MaterialReport) -> fmt::Result {
    writeln!(
        f,
        "  [{}] {:<20} ρ = {}  {} faces",
        m.id,
        m.name,
        V3(m.rho),
        m.faces
    )?;
    match &m.pbr {
        Some(p) => write_pbr(f, p),
        None => Ok(()),
    }
}

/// A glTF material's metallic-roughness line (with its emission, if any)
/// and its texture line.
fn write_pbr(f: &mut fmt::Formatter<'_>, p: &PbrReport) -> fmt::Result {
    write!(
        f,
        "      baseColor {}, metallic {:.3}, roughness {:.3} (ρ = baseColor·(1 − metallic))",
        V3(p.base_color),
        p.metallic,
        p.roughness
    )?;
    if p.emissive.iter().any(|&e| e > 0.0) {
        write!(f, ", emissive {}", V3(p.emissive))?;
        match p.source_luminance {
            Some(l) => write!(f, " (faces are area sources of {} cd/m²)", Fixed(l, 1))?,
            None => write!(f, " (not a light source)")?,
        }
    }
    writeln!(f)?;
    match &p.texture {
        Some(t) => write_texture(f, t),
        None => Ok(()),
    }
}

/// A base-colour texture's line: name, size, TEXCOORD set, mean ρ, wrap
/// and filter.
fn write_texture(f: &mut fmt::Formatter<'_>, t: &TextureReport) -> fmt::Result {
    writeln!(
        f,
        "      texture {} {}×{} TEXCOORD_{}, mean ρ {}, wrap {:?}/{:?}, filter {:?}",
        t.name,
        t.width,
        t.height,
        t.tex_coord,
        V3(t.mean_rho),
        t.sampler.wrap_s,
        t.sampler.wrap_t,
        t.sampler.mag_filter
    )
}

/// One light's line (name, kind, place, flux or illuminance, origin), then
/// its distribution, photometric file and colour lines where it has them.
fn write_light(f: &mut fmt::Formatter<'_>, l: &LightReport) -> fmt::Result {
    write!(f, "  {:<12} {:<11}", l.name, l.kind)?;
    if let Some(p) = l.position {
        write!(f, " at {}", V3(p))?;
    }
    match (l.kind.as_str(), l.direction) {
        ("directional", Some(d)) => write!(f, " travelling {}", V3(d))?,
        (_, Some(d)) => write!(f, " axis {}", V3(d))?,
        _ => {}
    }
    match (l.flux_lm, l.illuminance_lux) {
        (Some(flux), _) => write!(f, "  {} lm", Fixed(flux, 1))?,
        (None, Some(e)) => write!(f, "  {} lx", Fixed(e, 1))?,
        _ => {}
    }
    writeln!(f, "  [{}]", origin(&l.origin))?;
    if let Some(d) = &l.distribution {
        writeln!(f, "               distribution {d}")?;
    }
    if let Some(p) = &l.photometric {
        write_photometric(f, p)?;
    }
    if l.color != [1.0; 3] {
        writeln!(f, "               color {}", V3(l.color))?;
    }
    Ok(())
}

/// Where a light was defined, as the report names it.
fn origin(origin: &LightOrigin) -> String {
    match origin {
        LightOrigin::SceneFile { line, .. } => format!("scene file line {line}"),
        LightOrigin::Gltf { node, .. } => format!("glTF node {node}"),
        LightOrigin::Emissive {
            mesh, face, merged, ..
        } => match merged {
            0 => format!("emissive face {face} of mesh \"{mesh}\""),
            1 => format!("emissive face {face} (+1 coplanar face merged) of mesh \"{mesh}\""),
            n => format!("emissive face {face} (+{n} coplanar faces merged) of mesh \"{mesh}\""),
        },
    }
}

/// A light's photometric-file line: file, version and type, the header's
/// lumens (lm), the table's flux (lm) and the factors applied.
fn write_photometric(f: &mut fmt::Formatter<'_>, p: &PhotometricSummary) -> fmt::Result {
    let lamps = p
        .header_lumens
        .map_or("absolute photometry".to_owned(), |h| {
            format!("{} lm lamps", Fixed(h, 1))
        });
    write!(
        f,
        "               file {} ({}, type {:?}): header {lamps}",
        p.file.display(),
        p.version,
        p.photometric_type
    )?;
    if let Some(lum) = p.header_luminaire_lumens {
        write!(f, ", {} lm luminaire", Fixed(lum, 1))?;
    }
    write!(f, "; table flux {} lm", Fixed(p.table_flux_lm, 1))?;
    if p.multiplier != 1.0 {
        write!(f, ", × {} (intensity)", Num(p.multiplier))?;
    }
    if let Some(t) = p.tilt_factor {
        write!(f, ", × {} (tilt)", Fixed(t, 3))?;
    }
    writeln!(f)
}

/// The `camera` lines: eye, look-at point and up (m), field of view (°),
/// size (px) and clip range (m).
fn write_camera(f: &mut fmt::Formatter<'_>, c: &CameraReport) -> fmt::Result {
    writeln!(
        f,
        "camera    eye {} looking at {} up {}",
        V3(c.eye),
        V3(c.look_at),
        V3(c.up)
    )?;
    writeln!(
        f,
        "          fov_y {}°, {}×{} px, clip {:.3e}..{} m",
        Num(c.fov_y_deg),
        c.width,
        c.height,
        c.near,
        Fixed(c.far, 3)
    )
}

/// The `render` line: shading, tolerance, exposure and ambient (lx), and
/// what the file says of interreflection (with its tolerance when given).
fn write_render(f: &mut fmt::Formatter<'_>, r: &RenderSettings) -> fmt::Result {
    writeln!(
        f,
        "render    shading {:?}, tolerance {}, exposure {}, ambient {} lx",
        r.shading,
        Num(r.tolerance),
        match r.exposure {
            Exposure::Auto => "Auto".to_owned(),
            Exposure::Luminance(l) => format!("Luminance({})", Num(l)),
        },
        Num(r.ambient_lux)
    )?;
    let tolerance = r.indirect_tolerance.map_or(String::new(), |t| {
        format!(", indirect_tolerance {}", Num(t))
    });
    match r.interreflection {
        Some(true) => writeln!(f, "          interreflection on{tolerance}"),
        Some(false) => writeln!(f, "          interreflection off"),
        None => writeln!(
            f,
            "          interreflection not said: on where the solve takes the scene (a render warns where it does not){tolerance}"
        ),
    }
}

/// The `warnings` line (`none`, or their count) and one line per warning.
fn write_warnings(f: &mut fmt::Formatter<'_>, warnings: &[LoadWarning]) -> fmt::Result {
    if warnings.is_empty() {
        return writeln!(f, "warnings  none");
    }
    writeln!(f, "warnings  {}", warnings.len())?;
    for w in warnings {
        writeln!(f, "  warning: {w}")?;
    }
    Ok(())
}
