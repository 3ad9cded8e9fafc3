//! `scanlux curve`: polar luminous-intensity plots of scene lights and
//! photometric files.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use scanlux_scene::photometric::{PhotometricFile, PhotometricFormat};

#[derive(Args)]
pub(crate) struct CurveArgs {
    /// Scene files (TOML) or photometric files (.ies, .ldt); all curves go on one plot.
    #[arg(required = true, value_name = "SOURCE")]
    pub(crate) sources: Vec<PathBuf>,
    /// 0-based light index (the order `scanlux info` lists) for scene files;
    /// repeat for several. Default: every point light of each scene.
    #[arg(long = "light", value_name = "N")]
    pub(crate) lights: Vec<usize>,
    /// Output PNG.
    #[arg(short, long, value_name = "OUT.png")]
    pub(crate) output: PathBuf,
    /// Title drawn above the plot.
    #[arg(long)]
    pub(crate) title: Option<String>,
    /// Image width in pixels.
    #[arg(long, default_value_t = 800)]
    pub(crate) width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 600)]
    pub(crate) height: u32,
}

pub(crate) fn run(args: CurveArgs) -> Result<ExitCode> {
    let mut curves = Vec::new();
    for source in &args.sources {
        let is_scene = source
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
        if !is_scene {
            let file = load_photometric(source)?;
            curves.push(scanlux_plot::curve_from_photometric(source, &file)?);
            continue;
        }
        let scene = scanlux_scene::Scene::load(source)?.value;
        if args.lights.is_empty() {
            // Every point light; the others have no intensity curve.
            for light in &scene.lights {
                if matches!(light.light, scanlux_photometry::Light::Point(_)) {
                    curves.push(scanlux_plot::curve_from_scene_light(light)?);
                }
            }
        } else {
            for &n in &args.lights {
                let curve = scanlux_plot::curve_from_scene(&scene, n)
                    .with_context(|| format!("{}: light {n}", source.display()))?;
                curves.push(curve);
            }
        }
    }
    anyhow::ensure!(
        !curves.is_empty(),
        "no point light with an intensity curve in {}",
        args.sources
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    let defaults = scanlux_plot::PolarOptions::default();
    let opts = scanlux_plot::PolarOptions {
        width: args.width,
        height: args.height,
        title: args.title.unwrap_or(defaults.title),
    };
    scanlux_plot::write_polar_png(&args.output, &curves, &opts)
        .with_context(|| format!("writing {}", args.output.display()))?;
    Ok(ExitCode::SUCCESS)
}

/// Reads an IES (`.ies`) or EULUMDAT (`.ldt`) file named on the command
/// line; the format is the extension's.
fn load_photometric(path: &Path) -> Result<PhotometricFile> {
    let format = PhotometricFormat::from_path(path).with_context(|| {
        format!(
            "{}: not a photometric file; give an IES (.ies) or EULUMDAT (.ldt) file",
            path.display()
        )
    })?;
    // Read through the scene crate's cap, as a scene's photometric files
    // are: a huge file or /dev/zero stops there instead of filling memory.
    let bytes = match scanlux_scene::read_capped(
        path,
        scanlux_scene::MAX_PHOTOMETRY_FILE_BYTES,
        "photometric file",
    ) {
        Ok(bytes) => bytes,
        Err(scanlux_scene::SceneError::Io { source, .. }) => {
            return Err(source).with_context(|| format!("cannot read {}", path.display()));
        }
        Err(e) => return Err(e.into()),
    };
    Ok(scanlux_scene::parse_photometric(format, path, &bytes)?)
}
