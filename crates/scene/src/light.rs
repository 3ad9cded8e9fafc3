//! Scene lights: `[[light]]` tables and glTF KHR_lights_punctual lights turned
//! into validated `photometry` lights, with colour, name and origin.
//!
//! Orientation of photometric files (pinned by tests with an asymmetric
//! file): the scene's `axis` is γ = 0, `up` is the C0 direction (its part
//! perpendicular to the axis). File C angles run counter-clockwise seen from
//! *above* a downward luminaire, i.e. from C0 toward `axis × C0`'s opposite;
//! photometry's C runs from C0 toward `axis × C0`, so a file's C becomes
//! 360° − C. Without `up`, C0 is world +x (or +z when the axis is along x).

use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::Serialize;

use scanlux_geom::DVec3;
use scanlux_photometry::{
    AreaSource, CGammaTable, CosinePower, DirectionalSource, Distribution, Isotropic, Light,
    LinearSource, Nishita, PointSource, Spot, Tabulated,
};

use crate::error::{LoadWarning, SceneError, WarningKind};
use crate::file::{DistributionEntry, LightEntry, Source, Vec3};
use crate::geometry::{PunctualKind, PunctualLight};
use crate::ies::parse_ies;
use crate::ldt::parse_ldt;
use crate::photometric::{PhotometricFile, PhotometricFormat, PhotometricType};

/// Relative disagreement between a photometric file's table flux and the
/// luminaire lumens its header implies (EULUMDAT: lamp flux × LOR) above
/// which a warning is given. Manufacturers integrate the same table with
/// zonal sums that differ from the exact piecewise-linear integral by well
/// under 1 % on 5° grids; 3 % flags wrong units or multipliers, not quadrature.
pub const FLUX_MISMATCH_TOLERANCE: f64 = 0.03;

/// Default light axis (θ = 0): straight down.
pub const DEFAULT_AXIS: DVec3 = DVec3::NEG_Y;

/// Where a light was defined.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "source", rename_all = "snake_case")]
pub enum LightOrigin {
    /// The `index`-th (0-based) `[[light]]` of the scene file, at `line`.
    SceneFile {
        /// 0-based position among the `[[light]]` tables.
        index: usize,
        /// 1-based line of the table.
        line: usize,
    },
    /// A KHR_lights_punctual light attached to glTF node `node`.
    Gltf {
        /// The glTF file.
        file: PathBuf,
        /// The node index.
        node: usize,
    },
}

/// What a photometric file said and what scanlux computed from it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhotometricSummary {
    /// The file (as resolved from the scene file).
    pub file: PathBuf,
    /// IES or EULUMDAT.
    pub format: PhotometricFormat,
    /// Version tag.
    pub version: String,
    /// Type C or B.
    pub photometric_type: PhotometricType,
    /// Number of C planes after unfolding (1 = rotationally symmetric).
    pub c_planes: usize,
    /// Number of γ angles.
    pub gamma_angles: usize,
    /// Lamp lumens in the header (None: IES absolute photometry).
    pub header_lumens: Option<f64>,
    /// Luminaire lumens the header implies (EULUMDAT: × LOR), if any.
    pub header_luminaire_lumens: Option<f64>,
    /// Flux of the file's table as read (file multipliers applied, before the
    /// scene's `intensity` multiplier and the tilt factor), lm.
    pub table_flux_lm: f64,
    /// The scene's `intensity` multiplier.
    pub multiplier: f64,
    /// The TILT=INCLUDE factor applied at the light's tilt, if any.
    pub tilt_factor: Option<f64>,
}

/// One light of the scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneLight {
    /// The validated photometric light.
    pub light: Light,
    /// Linear RGB tint for images only (cd, lm, lux ignore it).
    pub color: [f64; 3],
    /// A label: the `name` key, the glTF light/node name, or `light N`.
    pub name: String,
    /// Where it was defined.
    pub origin: LightOrigin,
    /// A short description of the distribution (point lights), e.g.
    /// `nishita`, `cosine_power 2`, `ies (C–γ 24×19)`.
    pub distribution: Option<String>,
    /// For lights from IES or EULUMDAT files: header and table flux.
    pub photometric: Option<PhotometricSummary>,
}

impl SceneLight {
    /// A position to show for the light: the point, the segment's midpoint,
    /// the polygon's centroid; None for directional light.
    pub fn position(&self) -> Option<DVec3> {
        match &self.light {
            Light::Point(p) => Some(p.position()),
            Light::Linear(l) => Some(0.5 * (l.a() + l.b())),
            Light::Area(a) => Some(scanlux_geom::centroid(a.vertices())),
            Light::Directional(_) => None,
        }
    }

    /// `point`, `linear`, `area` or `directional`.
    pub fn kind(&self) -> &'static str {
        match &self.light {
            Light::Point(_) => "point",
            Light::Linear(_) => "linear",
            Light::Area(_) => "area",
            Light::Directional(_) => "directional",
        }
    }
}

/// Builds the scene file's lights.
pub(crate) fn lights_from_file(
    src: &Source<'_>,
    entries: &[toml::Spanned<LightEntry>],
    warnings: &mut Vec<LoadWarning>,
) -> Result<Vec<SceneLight>, SceneError> {
    entries
        .iter()
        .enumerate()
        .map(|(i, e)| light_from_entry(src, i, e.get_ref(), e.span(), warnings))
        .collect()
}

fn vec3(v: &toml::Spanned<Vec3>) -> DVec3 {
    DVec3::from_array(*v.get_ref())
}

fn finite(src: &Source<'_>, v: &toml::Spanned<Vec3>, what: &str) -> Result<DVec3, SceneError> {
    let d = vec3(v);
    if d.is_finite() {
        Ok(d)
    } else {
        Err(src.invalid(
            v.span(),
            format!("{what} {d} is not finite"),
            "write three finite numbers",
        ))
    }
}

fn light_from_entry(
    src: &Source<'_>,
    index: usize,
    e: &LightEntry,
    span: Range<usize>,
    warnings: &mut Vec<LoadWarning>,
) -> Result<SceneLight, SceneError> {
    let kind = e.kind.get_ref().as_str();
    let allowed: &[&str] = match kind {
        "point" => &["position", "axis", "up", "distribution", "intensity"],
        "linear" => &["from", "to", "intensity"],
        "area" => &["vertices", "luminance"],
        "directional" => &["direction", "illuminance"],
        other => {
            return Err(src.invalid(
                e.kind.span(),
                format!("light kind \"{other}\" is unknown"),
                "write kind = \"point\", \"linear\", \"area\" or \"directional\"",
            ));
        }
    };
    let present: [(&str, Option<Range<usize>>); 11] = [
        ("position", e.position.as_ref().map(|s| s.span())),
        ("axis", e.axis.as_ref().map(|s| s.span())),
        ("up", e.up.as_ref().map(|s| s.span())),
        ("distribution", e.distribution.as_ref().map(|s| s.span())),
        ("intensity", e.intensity.as_ref().map(|s| s.span())),
        ("from", e.from.as_ref().map(|s| s.span())),
        ("to", e.to.as_ref().map(|s| s.span())),
        ("vertices", e.vertices.as_ref().map(|s| s.span())),
        ("luminance", e.luminance.as_ref().map(|s| s.span())),
        ("direction", e.direction.as_ref().map(|s| s.span())),
        ("illuminance", e.illuminance.as_ref().map(|s| s.span())),
    ];
    for (key, s) in present {
        if let Some(s) = s
            && !allowed.contains(&key)
        {
            return Err(src.invalid(
                s,
                format!("`{key}` is not a key of a {kind} light"),
                format!(
                    "a {kind} light takes {} (plus name, color)",
                    allowed.join(", ")
                ),
            ));
        }
    }
    let missing = |key: &str, example: &str| {
        src.invalid(
            span.clone(),
            format!("this {kind} light has no `{key}`"),
            format!("add {key} = {example}"),
        )
    };
    let from_photometry = |s: Range<usize>, e: scanlux_photometry::PhotometryError| {
        src.invalid(s, e.to_string(), "fix the light's values")
    };
    let color = match &e.color {
        None => [1.0; 3],
        Some(c) => {
            let v = *c.get_ref();
            if v.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
                return Err(src.invalid(
                    c.span(),
                    format!("color {v:?} has a negative or non-finite channel"),
                    "write three numbers ≥ 0, e.g. [1.0, 0.9, 0.8]",
                ));
            }
            v
        }
    };
    let name = e
        .name
        .as_ref()
        .map(|n| n.get_ref().clone())
        .unwrap_or_else(|| format!("light {}", index + 1));
    let (line, _) = src.line_column(span.start);
    let origin = LightOrigin::SceneFile { index, line };
    let mut distribution_label = None;
    let mut photometric = None;
    let light = match kind {
        "point" => {
            let pos = e
                .position
                .as_ref()
                .ok_or_else(|| missing("position", "[x, y, z]"))?;
            let position = finite(src, pos, "position")?;
            let axis = match &e.axis {
                Some(a) => finite(src, a, "axis")?,
                None => DEFAULT_AXIS,
            };
            let point = build_point(
                src,
                e,
                position,
                axis,
                &mut distribution_label,
                &mut photometric,
                warnings,
            )?;
            point
                .map_err(|err| from_photometry(span.clone(), err))?
                .into()
        }
        "linear" => {
            let a = finite(
                src,
                e.from
                    .as_ref()
                    .ok_or_else(|| missing("from", "[x, y, z]"))?,
                "from",
            )?;
            let b = finite(
                src,
                e.to.as_ref().ok_or_else(|| missing("to", "[x, y, z]"))?,
                "to",
            )?;
            let i = e
                .intensity
                .as_ref()
                .ok_or_else(|| missing("intensity", "120.0   # cd per metre"))?;
            LinearSource::new(a, b, *i.get_ref())
                .map_err(|err| from_photometry(span.clone(), err))?
                .into()
        }
        "area" => {
            let v = e
                .vertices
                .as_ref()
                .ok_or_else(|| missing("vertices", "[[x,y,z], [x,y,z], [x,y,z], ...]"))?;
            let verts: Vec<DVec3> = v.get_ref().iter().map(|p| DVec3::from_array(*p)).collect();
            let l = e
                .luminance
                .as_ref()
                .ok_or_else(|| missing("luminance", "2000.0   # cd/m²"))?;
            AreaSource::new(verts, *l.get_ref())
                .map_err(|err| from_photometry(v.span(), err))?
                .into()
        }
        _ => {
            let d = finite(
                src,
                e.direction
                    .as_ref()
                    .ok_or_else(|| missing("direction", "[0.3, -1.0, 0.2]"))?,
                "direction",
            )?;
            let i = e
                .illuminance
                .as_ref()
                .ok_or_else(|| missing("illuminance", "10000.0   # lux"))?;
            DirectionalSource::new(d, *i.get_ref())
                .map_err(|err| from_photometry(span.clone(), err))?
                .into()
        }
    };
    Ok(SceneLight {
        light,
        color,
        name,
        origin,
        distribution: distribution_label,
        photometric,
    })
}

/// The point light of a `[[light]]` table, or a photometry error to place at
/// the table.
fn build_point(
    src: &Source<'_>,
    e: &LightEntry,
    position: DVec3,
    axis: DVec3,
    label: &mut Option<String>,
    photometric: &mut Option<PhotometricSummary>,
    warnings: &mut Vec<LoadWarning>,
) -> Result<Result<PointSource, scanlux_photometry::PhotometryError>, SceneError> {
    let table = match e.distribution.as_ref().map(|d| (d.get_ref(), d.span())) {
        None => None,
        Some((DistributionEntry::Word(w), s)) => {
            let intensity = required_intensity(src, e)?;
            let (dist, name) = match w.as_str() {
                "nishita" => (
                    Nishita::new(intensity).map(Distribution::Nishita),
                    "nishita",
                ),
                "isotropic" => (
                    Isotropic::new(intensity).map(Distribution::Isotropic),
                    "isotropic",
                ),
                other => {
                    return Err(src.invalid(
                        s,
                        format!("distribution \"{other}\" is unknown"),
                        "write \"nishita\", \"isotropic\" or a table such as { cosine_power = 2.0 }",
                    ));
                }
            };
            reject_up(src, e)?;
            *label = Some(name.to_owned());
            return Ok(dist.and_then(|d| PointSource::new(position, axis, None, d)));
        }
        Some((DistributionEntry::Table(t), s)) => Some((t, s)),
    };
    let Some((t, s)) = table else {
        let intensity = required_intensity(src, e)?;
        reject_up(src, e)?;
        *label = Some("nishita".to_owned());
        return Ok(Nishita::new(intensity)
            .map(Distribution::Nishita)
            .and_then(|d| PointSource::new(position, axis, None, d)));
    };
    let forms = [
        t.cosine_power.is_some(),
        t.step_deg.is_some(),
        t.angles_deg.is_some(),
        t.ies.is_some(),
        t.ldt.is_some(),
        t.spot.is_some(),
    ];
    let one_form_hint = "give exactly one of cosine_power, step_deg (+ relative), angles_deg (+ relative), ies, ldt, spot";
    if forms.iter().filter(|f| **f).count() != 1
        || (t.relative.is_some() != (t.step_deg.is_some() || t.angles_deg.is_some()))
    {
        return Err(src.invalid(
            s,
            "the distribution table mixes or lacks forms",
            one_form_hint,
        ));
    }
    if let Some(file) = t.ies.as_ref().or(t.ldt.as_ref()) {
        let multiplier = match &e.intensity {
            None => 1.0,
            Some(i) => *i.get_ref(),
        };
        if !(multiplier.is_finite() && multiplier >= 0.0) {
            let span = e.intensity.as_ref().map_or(s.clone(), |i| i.span());
            return Err(src.invalid(
                span,
                format!("intensity multiplier {multiplier} must be a finite number ≥ 0"),
                "for photometric files `intensity` scales the file's candela; omit it for 1.0",
            ));
        }
        let path = src.resolve(file);
        let bytes = std::fs::read(&path).map_err(|source| SceneError::Io {
            path: path.clone(),
            source,
        })?;
        let parsed = if t.ies.is_some() {
            parse_ies(&path, &bytes)?
        } else {
            parse_ldt(&path, &bytes)?
        };
        let up = match &e.up {
            Some(u) => Some(finite(src, u, "up")?),
            None => None,
        };
        let built = photometric_point(&path, &parsed, position, axis, up, multiplier, warnings);
        *label = Some(format!(
            "{} ({})",
            if t.ies.is_some() { "ies" } else { "ldt" },
            if parsed.is_symmetric() {
                format!("symmetric, {} angles", parsed.gamma_deg.len())
            } else {
                format!("C–γ {}×{}", parsed.c_deg.len(), parsed.gamma_deg.len())
            }
        ));
        return Ok(built.map(|(p, summary)| {
            *photometric = Some(summary);
            p
        }));
    }
    reject_up(src, e)?;
    let intensity = required_intensity(src, e)?;
    let relative_cd = |rel: &[f64]| rel.iter().map(|r| r * intensity).collect::<Vec<f64>>();
    let dist = if let Some(n) = t.cosine_power {
        *label = Some(format!("cosine_power {n}"));
        CosinePower::new(intensity, n).map(Distribution::CosinePower)
    } else if let Some(step) = t.step_deg {
        let rel = t.relative.as_deref().unwrap_or(&[]);
        *label = Some(format!("tabulated every {step}°, {} values", rel.len()));
        Tabulated::uniform(step, relative_cd(rel)).map(Distribution::Tabulated)
    } else if let Some(angles) = &t.angles_deg {
        let rel = t.relative.as_deref().unwrap_or(&[]);
        *label = Some(format!("tabulated at {} angles", angles.len()));
        Tabulated::from_angles(angles.clone(), relative_cd(rel)).map(Distribution::Tabulated)
    } else {
        let sp = t
            .spot
            .as_ref()
            .ok_or_else(|| src.invalid(s.clone(), "no distribution form", one_form_hint))?;
        *label = Some(format!("spot {}°/{}°", sp.inner_deg, sp.outer_deg));
        Spot::new(
            intensity,
            sp.inner_deg.to_radians(),
            sp.outer_deg.to_radians(),
        )
        .map(Distribution::Spot)
    };
    Ok(dist.and_then(|d| PointSource::new(position, axis, None, d)))
}

fn required_intensity(src: &Source<'_>, e: &LightEntry) -> Result<f64, SceneError> {
    e.intensity.as_ref().map(|i| *i.get_ref()).ok_or_else(|| {
        src.invalid(
            e.kind.span(),
            "this point light has no `intensity`",
            "add intensity = 800.0   # cd on the axis",
        )
    })
}

fn reject_up(src: &Source<'_>, e: &LightEntry) -> Result<(), SceneError> {
    match &e.up {
        Some(u) => Err(src.invalid(
            u.span(),
            "`up` (the C0 direction) only applies to photometric files",
            "remove `up`, or use distribution = { ies = \"...\" } / { ldt = \"...\" }",
        )),
        None => Ok(()),
    }
}

/// Default C0 direction when a non-symmetric file gets no `up`.
fn default_c0(axis: DVec3) -> DVec3 {
    let a = axis.normalize_or_zero();
    if a.cross(DVec3::X).length() > 0.1 {
        DVec3::X
    } else {
        DVec3::Z
    }
}

/// Converts a parsed file into a point source oriented by `axis` and `up`.
pub(crate) fn photometric_point(
    path: &Path,
    file: &PhotometricFile,
    position: DVec3,
    axis: DVec3,
    up: Option<DVec3>,
    multiplier: f64,
    warnings: &mut Vec<LoadWarning>,
) -> Result<(PointSource, PhotometricSummary), scanlux_photometry::PhotometryError> {
    let tilt_factor = file.tilt.as_ref().map(|t| {
        let tilt_deg = scanlux_geom::angle_between(axis, DVec3::NEG_Y).to_degrees();
        t.factor(tilt_deg)
    });
    let scale = multiplier * tilt_factor.unwrap_or(1.0);
    let as_read = to_distribution(file, 1.0)?;
    let dist = to_distribution(file, scale)?;
    let loc = path.display().to_string();
    for n in &file.notes {
        warnings.push(LoadWarning::new(
            WarningKind::PhotometricFieldIgnored,
            loc.clone(),
            n.clone(),
        ));
    }
    let table_flux = as_read.flux();
    check_flux(&loc, file, table_flux, warnings);
    let (polar, c0) = match file.photometric_type {
        PhotometricType::C => (axis, up.unwrap_or_else(|| default_c0(axis))),
        PhotometricType::B => {
            let u = up.unwrap_or(if axis.normalize_or_zero().cross(DVec3::Y).length() > 0.1 {
                DVec3::Y
            } else {
                DVec3::Z
            });
            (axis.cross(u), axis)
        }
    };
    let c0_hint = if file.is_symmetric() && file.photometric_type == PhotometricType::C {
        None
    } else {
        Some(c0)
    };
    let point = PointSource::new(position, polar, c0_hint, dist)?;
    Ok((
        point,
        PhotometricSummary {
            file: path.to_path_buf(),
            format: file.format,
            version: file.version.clone(),
            photometric_type: file.photometric_type,
            c_planes: file.c_deg.len(),
            gamma_angles: file.gamma_deg.len(),
            header_lumens: file.header_lumens,
            header_luminaire_lumens: file.header_luminaire_lumens,
            table_flux_lm: table_flux,
            multiplier,
            tilt_factor,
        },
    ))
}

/// The file's grid as a photometry distribution, candela × `scale`.
/// Symmetric type C files become a `Tabulated` on their own γ grid; all
/// others a `CGammaTable` (type C with C mirrored to photometry's handedness).
pub fn to_distribution(
    file: &PhotometricFile,
    scale: f64,
) -> Result<Distribution, scanlux_photometry::PhotometryError> {
    let scaled = |row: &Vec<f64>| row.iter().map(|v| v * scale).collect::<Vec<f64>>();
    if file.is_symmetric() && file.photometric_type == PhotometricType::C {
        return Tabulated::from_angles(file.gamma_deg.clone(), scaled(&file.candela[0]))
            .map(Distribution::Tabulated);
    }
    let mut planes: Vec<(f64, Vec<f64>)> = file
        .c_deg
        .iter()
        .zip(&file.candela)
        .map(|(&c, row)| {
            let c = match file.photometric_type {
                PhotometricType::C => (360.0 - c).rem_euclid(360.0),
                PhotometricType::B => c,
            };
            (c, scaled(row))
        })
        .collect();
    planes.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (c, rows): (Vec<f64>, Vec<Vec<f64>>) = planes.into_iter().unzip();
    CGammaTable::new(c, file.gamma_deg.clone(), rows).map(Distribution::CGamma)
}

fn check_flux(loc: &str, file: &PhotometricFile, table_flux: f64, warnings: &mut Vec<LoadWarning>) {
    if let Some(expected) = file.header_luminaire_lumens {
        if expected > 0.0 && ((table_flux - expected) / expected).abs() > FLUX_MISMATCH_TOLERANCE {
            warnings.push(LoadWarning::new(
                WarningKind::FluxMismatch,
                loc.to_owned(),
                format!(
                    "the table's flux is {table_flux:.1} lm but the header implies {expected:.1} lm (lamp flux × LOR); check the file's units and multipliers"
                ),
            ));
        }
    } else if let Some(lamp) = file.header_lumens
        && table_flux > lamp * (1.0 + FLUX_MISMATCH_TOLERANCE)
    {
        warnings.push(LoadWarning::new(
            WarningKind::FluxMismatch,
            loc.to_owned(),
            format!(
                "the table's flux {table_flux:.1} lm exceeds the lamps' {lamp:.1} lm; check the candela multiplier"
            ),
        ));
    }
}

/// Converts glTF punctual lights (intensities in cd, directional in lux).
pub(crate) fn lights_from_gltf(
    file: &Path,
    lights: &[PunctualLight],
    warnings: &mut Vec<LoadWarning>,
) -> Result<Vec<SceneLight>, SceneError> {
    let mut out = Vec::with_capacity(lights.len());
    for l in lights {
        let err = |e: scanlux_photometry::PhotometryError| SceneError::Light {
            path: file.to_path_buf(),
            name: l.name.clone(),
            message: format!(
                "{e}; fix this KHR_lights_punctual light (on node {}) or its node's transform",
                l.node
            ),
        };
        if l.range.is_some() {
            warnings.push(LoadWarning::new(
                WarningKind::LightRangeIgnored,
                format!("{}: light \"{}\"", file.display(), l.name),
                "`range` ignored: scanlux lights follow the inverse-square law to any distance",
            ));
        }
        if l.color.iter().any(|c| !(c.is_finite() && *c >= 0.0)) {
            return Err(SceneError::Light {
                path: file.to_path_buf(),
                name: l.name.clone(),
                message: format!(
                    "color {:?} (node {}) has a negative or non-finite channel; give three numbers ≥ 0",
                    l.color, l.node
                ),
            });
        }
        let (light, label): (Light, Option<String>) = match l.kind {
            PunctualKind::Point => (
                PointSource::new(
                    l.position,
                    if l.direction == DVec3::ZERO {
                        DEFAULT_AXIS
                    } else {
                        l.direction
                    },
                    None,
                    Isotropic::new(l.intensity)
                        .map(Distribution::Isotropic)
                        .map_err(err)?,
                )
                .map_err(err)?
                .into(),
                Some("isotropic (glTF point)".to_owned()),
            ),
            PunctualKind::Spot {
                inner_rad,
                outer_rad,
            } => (
                PointSource::new(
                    l.position,
                    l.direction,
                    None,
                    Spot::new(l.intensity, inner_rad, outer_rad)
                        .map(Distribution::Spot)
                        .map_err(err)?,
                )
                .map_err(err)?
                .into(),
                Some(format!(
                    "spot {:.2}°/{:.2}° (glTF)",
                    inner_rad.to_degrees(),
                    outer_rad.to_degrees()
                )),
            ),
            PunctualKind::Directional => (
                DirectionalSource::new(l.direction, l.intensity)
                    .map_err(err)?
                    .into(),
                None,
            ),
        };
        out.push(SceneLight {
            light,
            color: l.color,
            name: l.name.clone(),
            origin: LightOrigin::Gltf {
                file: file.to_path_buf(),
                node: l.node,
            },
            distribution: label,
            photometric: None,
        });
    }
    Ok(out)
}
