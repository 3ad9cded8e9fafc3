//! The `[render]` section: shading, tolerance, exposure, ambient and
//! interreflection settings, their types and their validation.

use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::error::SceneError;
use crate::file::{ExposureEntry, SceneFile, Source};
use crate::num::Num;

/// Default relative tolerance of adaptive Gouraud refinement.
pub const DEFAULT_TOLERANCE: f64 = 0.01;

/// How images are shaded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shading {
    /// Exact vertex illuminance, adaptive subdivision, Gouraud interpolation.
    Gouraud,
    /// Exact illuminance at the surface point behind every pixel centre.
    Exact,
}

/// How luminance maps to white.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Exposure {
    /// Chosen from the image.
    Auto,
    /// This luminance (cd/m²) maps to white.
    Luminance(f64),
}

/// The `[render]` section, validated.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RenderSettings {
    /// `gouraud` (default) or `exact`.
    pub shading: Shading,
    /// Relative illuminance error adaptive refinement aims for, in (0, 1)
    /// ([`RenderSettings::tolerance_is_valid`]).
    pub tolerance: f64,
    /// `auto` (default) or a luminance in cd/m².
    pub exposure: Exposure,
    /// Constant ambient illuminance added everywhere, lux (≥ 0; default 0):
    /// an explicit extra for direct-only runs (`scanlux render` leaves it
    /// out when interreflection is on; `--ambient` adds it in any case).
    pub ambient_lux: f64,
    /// Diffuse interreflection between the surfaces (design §11):
    /// `Some(true)` / `Some(false)` when the file says
    /// `interreflection = true` / `false`, `None` when it does not say.
    /// Unsaid means on wherever the solve takes the scene (the renderer
    /// turns it off with a warning for a scene the solve refuses: too many
    /// surfaces, or a reflectance outside [0, 1)); said `true`, such a
    /// scene is an error.
    pub interreflection: Option<bool>,
    /// Error bound of the interreflection solve relative to the local total
    /// illuminance, in (0, 1); `None` for the solver's default.
    pub indirect_tolerance: Option<f64>,
    /// With interreflection: the relative error (of the local total)
    /// within which pixels interpolate the indirect light between
    /// gathered ones, in [0, 1); 0 gathers at every pixel; `None` for the
    /// renderer's default.
    pub indirect_interpolation: Option<f64>,
}

impl RenderSettings {
    /// The one tolerance rule (scene file and command line): a relative
    /// error strictly inside (0, 1). 1 would let refinement accept any
    /// interpolation, and the renderer's sample tests divide by 1 − t.
    pub fn tolerance_is_valid(tolerance: f64) -> bool {
        tolerance > 0.0 && tolerance < 1.0
    }

    /// The indirect interpolation rule (scene file and command line): a
    /// relative error in [0, 1), 0 meaning none.
    pub fn indirect_interpolation_is_valid(tolerance: f64) -> bool {
        (0.0..1.0).contains(&tolerance)
    }
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            shading: Shading::Gouraud,
            tolerance: DEFAULT_TOLERANCE,
            exposure: Exposure::Auto,
            ambient_lux: 0.0,
            interreflection: None,
            indirect_tolerance: None,
            indirect_interpolation: None,
        }
    }
}

/// The `[render]` table of `file` checked and with its defaults filled in;
/// errors name the key and its place in `src`.
pub(crate) fn render_settings(
    src: &Source<'_>,
    file: &SceneFile,
) -> Result<RenderSettings, SceneError> {
    let mut r = RenderSettings::default();
    let Some(sec) = &file.render else {
        return Ok(r);
    };
    if let Some(s) = &sec.shading {
        r.shading = shading(src, s)?;
    }
    if let Some(t) = &sec.tolerance {
        r.tolerance = tolerance(src, t)?;
    }
    if let Some(e) = &sec.exposure {
        r.exposure = exposure(src, e)?;
    }
    if let Some(a) = &sec.ambient {
        r.ambient_lux = ambient(src, a)?;
    }
    if let Some(i) = &sec.interreflection {
        r.interreflection = Some(*i.get_ref());
    }
    if let Some(t) = &sec.indirect_tolerance {
        r.indirect_tolerance = Some(indirect_tolerance(src, t)?);
    }
    if let Some(t) = &sec.indirect_interpolation {
        r.indirect_interpolation = Some(indirect_interpolation(src, t)?);
    }
    Ok(r)
}

/// `shading = "gouraud"` or `"exact"`.
fn shading(src: &Source<'_>, s: &Spanned<String>) -> Result<Shading, SceneError> {
    match s.get_ref().as_str() {
        "gouraud" => Ok(Shading::Gouraud),
        "exact" => Ok(Shading::Exact),
        other => Err(src.invalid(
            s.span(),
            format!("shading \"{other}\" is unknown"),
            "write shading = \"gouraud\" or \"exact\"",
        )),
    }
}

/// `tolerance`: a relative error in (0, 1)
/// ([`RenderSettings::tolerance_is_valid`]).
fn tolerance(src: &Source<'_>, t: &Spanned<f64>) -> Result<f64, SceneError> {
    checked(
        src,
        t,
        RenderSettings::tolerance_is_valid,
        format!(
            "[render] tolerance = {} must be in (0, 1)",
            Num(*t.get_ref())
        ),
        "write a relative error such as tolerance = 0.01",
    )
}

/// The number `v` when `valid` accepts it, else the error `message`, with
/// `hint`, at its place in `src`.
fn checked(
    src: &Source<'_>,
    v: &Spanned<f64>,
    valid: fn(f64) -> bool,
    message: String,
    hint: &str,
) -> Result<f64, SceneError> {
    let x = *v.get_ref();
    if !valid(x) {
        return Err(src.invalid(v.span(), message, hint));
    }
    Ok(x)
}

/// `exposure = "auto"` or a finite luminance > 0 (cd/m²).
fn exposure(src: &Source<'_>, e: &Spanned<ExposureEntry>) -> Result<Exposure, SceneError> {
    match e.get_ref() {
        ExposureEntry::Word(w) if w == "auto" => Ok(Exposure::Auto),
        ExposureEntry::Luminance(l) if l.is_finite() && *l > 0.0 => Ok(Exposure::Luminance(*l)),
        other => Err(src.invalid(
            e.span(),
            match other {
                ExposureEntry::Word(w) => {
                    format!("exposure \"{w}\" is neither \"auto\" nor a positive luminance")
                }
                ExposureEntry::Luminance(l) => format!(
                    "exposure = {} is neither \"auto\" nor a positive luminance",
                    Num(*l)
                ),
            },
            "write exposure = \"auto\" or a luminance in cd/m², e.g. exposure = 100.0",
        )),
    }
}

/// `ambient`: a finite illuminance ≥ 0, lux.
fn ambient(src: &Source<'_>, a: &Spanned<f64>) -> Result<f64, SceneError> {
    checked(
        src,
        a,
        |v| v.is_finite() && v >= 0.0,
        format!(
            "ambient = {} must be a finite number ≥ 0",
            Num(*a.get_ref())
        ),
        "write an illuminance in lux, e.g. ambient = 5.0",
    )
}

/// `indirect_interpolation`: a relative error in [0, 1) (0: gather at
/// every pixel).
fn indirect_interpolation(src: &Source<'_>, t: &Spanned<f64>) -> Result<f64, SceneError> {
    checked(
        src,
        t,
        RenderSettings::indirect_interpolation_is_valid,
        format!(
            "indirect_interpolation = {} must lie in [0, 1)",
            Num(*t.get_ref())
        ),
        "write a relative error such as indirect_interpolation = 0.005, or 0 to gather the indirect light at every pixel",
    )
}

/// `indirect_tolerance`: a relative error in (0, 1).
fn indirect_tolerance(src: &Source<'_>, t: &Spanned<f64>) -> Result<f64, SceneError> {
    checked(
        src,
        t,
        |v| v > 0.0 && v < 1.0,
        format!(
            "indirect_tolerance = {} must lie in (0, 1)",
            Num(*t.get_ref())
        ),
        "write a relative error such as indirect_tolerance = 0.01",
    )
}
