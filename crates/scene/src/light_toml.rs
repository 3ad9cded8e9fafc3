//! The scene file's `[[light]]` tables as scene lights.
//!
//! A table is one flat [`LightEntry`] with a `kind` key (see `file.rs` for
//! why it is not a serde-tagged enum), checked against the one table of
//! kinds and their keys in `light_kinds`; then one function per kind builds
//! the light. Point lights with a photometric file are oriented and checked
//! by `light_photometric`.

use std::ops::Range;

use scanlux_geom::DVec3;
use scanlux_photometry::{
    AreaSource, CosinePower, DirectionalSource, Distribution, Isotropic, Light, LinearSource,
    Nishita, PhotometryError, PointSource, Spot, Tabulated,
};

use crate::error::{LoadWarning, SceneError};
use crate::file::{DistributionEntry, DistributionTable, LightEntry, Source, Vec3};
use crate::light::{DEFAULT_AXIS, LightOrigin, PhotometricSummary, SceneLight};
use crate::light_kinds::{LightKind, checked_kind};
use crate::light_photometric::{photometric_point, read_photometric};
use crate::photometric::PhotometricFormat;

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

/// Where a light's errors go: the file, the table's span (missing keys and
/// most photometry errors are reported there) and the kind's name.
struct Ctx<'a, 's> {
    src: &'a Source<'s>,
    span: Range<usize>,
    kind: &'a str,
}

impl Ctx<'_, '_> {
    /// The error for a missing key, with an example value.
    fn missing(&self, key: &str, example: &str) -> SceneError {
        self.src.invalid(
            self.span.clone(),
            format!("this {} light has no `{key}`", self.kind),
            format!("add {key} = {example}"),
        )
    }

    /// A photometry error placed at `s`.
    fn photometry(&self, s: Range<usize>, e: PhotometryError) -> SceneError {
        self.src.invalid(s, e.to_string(), "fix the light's values")
    }

    /// A photometry error placed at the table.
    fn at_table(&self, e: PhotometryError) -> SceneError {
        self.photometry(self.span.clone(), e)
    }
}

fn light_from_entry(
    src: &Source<'_>,
    index: usize,
    e: &LightEntry,
    span: Range<usize>,
    warnings: &mut Vec<LoadWarning>,
) -> Result<SceneLight, SceneError> {
    let kind = checked_kind(src, e)?;
    let ctx = Ctx {
        src,
        span: span.clone(),
        kind: e.kind.get_ref().as_str(),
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
        LightKind::Point => {
            let pos = e
                .position
                .as_ref()
                .ok_or_else(|| ctx.missing("position", "[x, y, z]"))?;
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
            point.map_err(|err| ctx.at_table(err))?.into()
        }
        LightKind::Linear => linear_light(&ctx, e)?,
        LightKind::Area => area_light(&ctx, e)?,
        LightKind::Directional => directional_light(&ctx, e)?,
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

fn linear_light(ctx: &Ctx<'_, '_>, e: &LightEntry) -> Result<Light, SceneError> {
    let a = finite(
        ctx.src,
        e.from
            .as_ref()
            .ok_or_else(|| ctx.missing("from", "[x, y, z]"))?,
        "from",
    )?;
    let b = finite(
        ctx.src,
        e.to.as_ref()
            .ok_or_else(|| ctx.missing("to", "[x, y, z]"))?,
        "to",
    )?;
    let i = e
        .intensity
        .as_ref()
        .ok_or_else(|| ctx.missing("intensity", "120.0   # cd per metre"))?;
    Ok(LinearSource::new(a, b, *i.get_ref())
        .map_err(|err| ctx.at_table(err))?
        .into())
}

fn area_light(ctx: &Ctx<'_, '_>, e: &LightEntry) -> Result<Light, SceneError> {
    let v = e
        .vertices
        .as_ref()
        .ok_or_else(|| ctx.missing("vertices", "[[x,y,z], [x,y,z], [x,y,z], ...]"))?;
    let verts: Vec<DVec3> = v.get_ref().iter().map(|p| DVec3::from_array(*p)).collect();
    let l = e
        .luminance
        .as_ref()
        .ok_or_else(|| ctx.missing("luminance", "2000.0   # cd/m²"))?;
    Ok(AreaSource::new(verts, *l.get_ref())
        .map_err(|err| ctx.photometry(v.span(), err))?
        .into())
}

fn directional_light(ctx: &Ctx<'_, '_>, e: &LightEntry) -> Result<Light, SceneError> {
    let d = finite(
        ctx.src,
        e.direction
            .as_ref()
            .ok_or_else(|| ctx.missing("direction", "[0.3, -1.0, 0.2]"))?,
        "direction",
    )?;
    let i = e
        .illuminance
        .as_ref()
        .ok_or_else(|| ctx.missing("illuminance", "10000.0   # lux"))?;
    Ok(DirectionalSource::new(d, *i.get_ref())
        .map_err(|err| ctx.at_table(err))?
        .into())
}

/// The hint for a distribution table with no form or several.
const ONE_FORM_HINT: &str = "give exactly one of cosine_power, step_deg (+ relative), angles_deg (+ relative), ies, ldt, spot";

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
) -> Result<Result<PointSource, PhotometryError>, SceneError> {
    let point = |d: Distribution| PointSource::new(position, axis, None, d);
    let (t, s) = match e.distribution.as_ref().map(|d| (d.get_ref(), d.span())) {
        None => {
            let intensity = required_intensity(src, e)?;
            reject_up(src, e)?;
            *label = Some("nishita".to_owned());
            return Ok(Nishita::new(intensity)
                .map(Distribution::Nishita)
                .and_then(point));
        }
        Some((DistributionEntry::Word(w), s)) => {
            return Ok(named_distribution(src, e, w, s, label)?.and_then(point));
        }
        Some((DistributionEntry::Table(t), s)) => (t, s),
    };
    check_one_form(src, t, s.clone())?;
    if t.ies.is_some() || t.ldt.is_some() {
        let (built, file_label) = file_point(src, e, t, s, position, axis, warnings)?;
        *label = Some(file_label);
        return Ok(built.map(|(p, summary)| {
            *photometric = Some(summary);
            p
        }));
    }
    reject_up(src, e)?;
    let intensity = required_intensity(src, e)?;
    Ok(table_distribution(src, t, s, intensity, label)?.and_then(point))
}

/// The distribution `distribution = "nishita"` or `"isotropic"` (the word
/// `w`, written at `s`) of `intensity` cd; sets its label.
fn named_distribution(
    src: &Source<'_>,
    e: &LightEntry,
    w: &str,
    s: Range<usize>,
    label: &mut Option<String>,
) -> Result<Result<Distribution, PhotometryError>, SceneError> {
    let intensity = required_intensity(src, e)?;
    let (dist, name) = match w {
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
    Ok(dist)
}

/// Refuses a distribution table `t` (written at `s`) that has no form or
/// several, or `relative` without `step_deg`/`angles_deg` (or these
/// without it).
fn check_one_form(
    src: &Source<'_>,
    t: &DistributionTable,
    s: Range<usize>,
) -> Result<(), SceneError> {
    let forms = [
        t.cosine_power.is_some(),
        t.step_deg.is_some(),
        t.angles_deg.is_some(),
        t.ies.is_some(),
        t.ldt.is_some(),
        t.spot.is_some(),
    ];
    if forms.iter().filter(|f| **f).count() != 1
        || (t.relative.is_some() != (t.step_deg.is_some() || t.angles_deg.is_some()))
    {
        return Err(src.invalid(
            s,
            "the distribution table mixes or lacks forms",
            ONE_FORM_HINT,
        ));
    }
    Ok(())
}

/// The distribution of a table `t` (written at `s`) of one form other than
/// a photometric file, peaking at (or scaled by) `intensity` cd; sets its
/// label.
fn table_distribution(
    src: &Source<'_>,
    t: &DistributionTable,
    s: Range<usize>,
    intensity: f64,
    label: &mut Option<String>,
) -> Result<Result<Distribution, PhotometryError>, SceneError> {
    let relative_cd = |rel: &[f64]| rel.iter().map(|r| r * intensity).collect::<Vec<f64>>();
    Ok(if let Some(n) = t.cosine_power {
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
            .ok_or_else(|| src.invalid(s, "no distribution form", ONE_FORM_HINT))?;
        *label = Some(format!("spot {}°/{}°", sp.inner_deg, sp.outer_deg));
        Spot::new(
            intensity,
            sp.inner_deg.to_radians(),
            sp.outer_deg.to_radians(),
        )
        .map(Distribution::Spot)
    })
}

/// A point light from a photometric file (`{ ies = … }` or `{ ldt = … }`,
/// the table `t` written at `s`): `intensity` is a multiplier, `up` the C0
/// direction. Also returns the light's distribution label.
fn file_point(
    src: &Source<'_>,
    e: &LightEntry,
    t: &DistributionTable,
    s: Range<usize>,
    position: DVec3,
    axis: DVec3,
    warnings: &mut Vec<LoadWarning>,
) -> Result<(PhotometricPoint, String), SceneError> {
    let (file, format) = match (&t.ies, &t.ldt) {
        (Some(f), _) => (f, PhotometricFormat::Ies),
        (None, Some(f)) => (f, PhotometricFormat::Eulumdat),
        (None, None) => return Err(src.invalid(s, "no distribution form", ONE_FORM_HINT)),
    };
    let multiplier = match &e.intensity {
        None => 1.0,
        Some(i) => *i.get_ref(),
    };
    if !(multiplier.is_finite() && multiplier >= 0.0) {
        let span = e.intensity.as_ref().map_or(s, |i| i.span());
        return Err(src.invalid(
            span,
            format!("intensity multiplier {multiplier} must be a finite number ≥ 0"),
            "for photometric files `intensity` scales the file's candela; omit it for 1.0",
        ));
    }
    let path = src.resolve(file);
    let parsed = read_photometric(&path, format)?;
    let up = match &e.up {
        Some(u) => Some(finite(src, u, "up")?),
        None => None,
    };
    let built = photometric_point(&path, &parsed, position, axis, up, multiplier, warnings);
    let label = format!(
        "{} ({})",
        match format {
            PhotometricFormat::Ies => "ies",
            PhotometricFormat::Eulumdat => "ldt",
        },
        if parsed.is_symmetric() {
            format!("symmetric, {} angles", parsed.gamma_deg.len())
        } else {
            format!("C–γ {}×{}", parsed.c_deg.len(), parsed.gamma_deg.len())
        }
    );
    Ok((built, label))
}

/// A photometric-file point source with its summary, or a photometry error
/// to place at the table.
type PhotometricPoint = Result<(PointSource, PhotometricSummary), PhotometryError>;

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
