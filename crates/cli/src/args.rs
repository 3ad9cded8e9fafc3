//! Options and parsing shared by several commands.

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use scanlux_geom::DVec3;
use scanlux_render::input::SceneInput;
use scanlux_render::limits::{DEFAULT_MEMORY_BUDGET_BYTES, check_image_side};
use scanlux_render::settings::Exposure;
use scanlux_scene::{Num, RenderSettings};

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum ProgressArg {
    /// A progress bar on a terminal (nothing when stderr is not one).
    Bar,
    /// `progress stage=… done=… total=…` lines on stderr, for farm managers.
    Lines,
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum ShadingArg {
    Gouraud,
    Exact,
}

/// Applies `--width`/`--height` over the scene's camera size; sides must
/// lie in 1..=[`scanlux_render::limits::MAX_IMAGE_SIDE`], as in the scene file.
pub(crate) fn override_size(
    scene: &mut SceneInput,
    width: Option<u32>,
    height: Option<u32>,
) -> Result<()> {
    if let Some(w) = width {
        check_image_side("--width", w)?;
    }
    if let Some(h) = height {
        check_image_side("--height", h)?;
    }
    let c = scene.camera;
    scene.camera = c.with_size(width.unwrap_or(c.width()), height.unwrap_or(c.height()))?;
    Ok(())
}

/// `--interreflection on|off`.
#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum OnOff {
    On,
    Off,
}

/// `--interreflection` and `--indirect-tolerance`, shared by the commands
/// that shade (render, illuminance, bench).
#[derive(Args, Clone, Copy)]
pub(crate) struct InterreflectionArgs {
    /// Diffuse interreflection between the surfaces (default: the scene's
    /// `[render] interreflection`; on when it does not say, unless the
    /// solve cannot take the scene, which a warning then says).
    #[arg(long, value_enum, value_name = "on|off")]
    pub(crate) interreflection: Option<OnOff>,
    /// Error bound of the interreflection solve relative to the local total
    /// illuminance (default: the scene's `indirect_tolerance`, else the
    /// solver's).
    #[arg(long, value_name = "T")]
    pub(crate) indirect_tolerance: Option<f64>,
}

impl InterreflectionArgs {
    /// The tolerance to solve with, or `None` when interreflection is off.
    /// `Some(None)` asks for the solver's default tolerance.
    pub(crate) fn resolve(&self, scene: &SceneInput) -> Result<Option<Option<f64>>> {
        if let Some(t) = self.indirect_tolerance
            && !RenderSettings::tolerance_is_valid(t)
        {
            anyhow::bail!("--indirect-tolerance must be in (0, 1), not {}", Num(t));
        }
        let on = interreflection_on(self.interreflection, scene)?;
        Ok(on.then_some(self.indirect_tolerance.or(scene.indirect_tolerance)))
    }
}

/// Whether interreflection is on: `flag` when given, else what the scene's
/// `[render] interreflection` says, else on by default where the solve takes
/// the scene (off with a warning naming why where it would refuse it). An
/// error when it is asked for on a scene whose reflectances the solve
/// refuses ([`SceneInput::interreflection_refusal`]).
pub(crate) fn interreflection_on(flag: Option<OnOff>, scene: &SceneInput) -> Result<bool> {
    let asked = match flag {
        Some(OnOff::On) => Some(true),
        Some(OnOff::Off) => Some(false),
        None => scene.interreflection,
    };
    match asked {
        Some(false) => Ok(false),
        Some(true) => match &scene.interreflection_refusal {
            Some(why) => anyhow::bail!("{why}"),
            None => Ok(true),
        },
        None => match scene.interreflection_by_default() {
            Ok(()) => Ok(true),
            Err(why) => {
                eprintln!(
                    "warning: interreflection (on by default) left off for this scene: {why} (write `[render] interreflection = false` in the scene file to say so)"
                );
                Ok(false)
            }
        },
    }
}

/// `--memory-budget`: how much memory a command may plan to use.
#[derive(Args, Clone, Copy)]
pub(crate) struct MemoryBudget {
    /// Memory the command may plan to use, GiB; requests whose estimate is
    /// larger (image size × samples², grid points, tiles) are refused before
    /// any work.
    #[arg(long = "memory-budget", value_name = "GIB", default_value_t = DEFAULT_MEMORY_BUDGET_BYTES as f64 / GIB)]
    gib: f64,
}

/// Bytes per GiB.
const GIB: f64 = (1u64 << 30) as f64;

impl MemoryBudget {
    /// The budget in bytes.
    pub(crate) fn bytes(&self) -> Result<u64> {
        if !(self.gib > 0.0 && self.gib.is_finite()) {
            anyhow::bail!(
                "--memory-budget must be a number of GiB > 0, not {}",
                self.gib
            );
        }
        Ok((self.gib * GIB).min(u64::MAX as f64) as u64)
    }
}

pub(crate) fn set_threads(threads: Option<usize>) -> Result<()> {
    if let Some(n) = threads {
        if n == 0 {
            anyhow::bail!("--threads must be at least 1");
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .context("setting up worker threads")?;
    }
    Ok(())
}

pub(crate) fn load_scene(path: &std::path::Path) -> Result<SceneInput> {
    let scene = scanlux_render::load_scene(path)?;
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    Ok(scene)
}

pub(crate) fn parse_exposure(s: &str) -> Result<Exposure> {
    if s == "auto" {
        return Ok(Exposure::Auto);
    }
    match s.parse::<f64>() {
        Ok(l) if l > 0.0 && l.is_finite() => Ok(Exposure::Luminance(l)),
        _ => anyhow::bail!("--exposure {s:?}: write `auto` or a luminance in cd/m² > 0"),
    }
}

pub(crate) fn parse_vec3(s: &str, option: &str) -> Result<DVec3> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow::anyhow!("{option} {s:?}: write three numbers `X,Y,Z`"))?;
    if v.len() != 3 || v.iter().any(|x| !x.is_finite()) {
        anyhow::bail!("{option} {s:?}: write three finite numbers `X,Y,Z`");
    }
    Ok(DVec3::new(v[0], v[1], v[2]))
}
