//! Options and parsing shared by several commands.

use anyhow::{Context, Result};
use clap::ValueEnum;
use scanlux_geom::DVec3;
use scanlux_render::input::SceneInput;
use scanlux_render::settings::Exposure;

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

/// Applies `--width`/`--height` over the scene's camera size; 0×0 is refused.
pub(crate) fn override_size(
    scene: &mut SceneInput,
    width: Option<u32>,
    height: Option<u32>,
) -> Result<()> {
    if let Some(w) = width {
        scene.view.width = w;
    }
    if let Some(h) = height {
        scene.view.height = h;
    }
    if scene.view.width == 0 || scene.view.height == 0 {
        anyhow::bail!("the image size must be at least 1x1");
    }
    Ok(())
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
