//! The image outputs `render` and `assemble` share: their options, the checks
//! made before any work, and the writing (errors after the input was
//! accepted are [`Failed`]).

use std::path::Path;

use anyhow::Result;
use clap::Args;
use scanlux_render::falsecolor::{Scale, default_max, even_levels, render_false_color};
use scanlux_render::frame::Frame;
use scanlux_render::output::{ImageFormat, stage_hdr, stage_png};
use scanlux_render::settings::Exposure;
use scanlux_render::tonemap::{to_srgb8, white_level};
use scanlux_scene::Num;
use scanlux_scene::parent_dir;
use std::path::PathBuf;

/// The linear and false-colour outputs `render` and `assemble` share.
#[derive(Args)]
pub(crate) struct ExtraOutputs {
    /// Also write linear luminance (cd/m²) and illuminance (lux) as EXR (or PFM by extension).
    #[arg(long, value_name = "OUT.exr")]
    pub(crate) hdr: Option<PathBuf>,
    /// Also write the illuminance as a false-colour map with a legend.
    #[arg(long, value_name = "OUT.png")]
    pub(crate) false_color: Option<PathBuf>,
    /// False colour on a logarithmic scale (3 decades).
    #[arg(long)]
    pub(crate) log: bool,
    /// Top of the false-colour scale in lux (default: the 99th percentile of
    /// the surfaces' illuminance, rounded up; brighter pixels saturate).
    #[arg(long, visible_alias = "max-lux", value_name = "LUX")]
    pub(crate) scale_max: Option<f64>,
    /// Isolux contours on the false-colour map: levels in lux (`50,100,200`) or a count (`5`).
    #[arg(long, value_name = "LEVELS|COUNT")]
    pub(crate) isolux: Option<String>,
}

impl ExtraOutputs {
    /// Checks the false-colour options; the isolux levels, if asked for.
    pub(crate) fn false_color_levels(&self) -> Result<Option<Isolux>> {
        check_scale_max(self.scale_max)?;
        self.isolux.as_deref().map(parse_isolux).transpose()
    }

    /// The false-colour map to write, if one was asked for, with the
    /// `levels` from [`ExtraOutputs::false_color_levels`].
    pub(crate) fn false_color_out(&self, levels: Option<Isolux>) -> Option<FalseColorOut<'_>> {
        self.false_color.as_deref().map(|path| FalseColorOut {
            path,
            log: self.log,
            scale_max: self.scale_max,
            levels,
        })
    }
}

pub(crate) fn check_png_path(path: &std::path::Path, option: &str) -> Result<()> {
    check_not_a_directory(path, option)?;
    if ImageFormat::from_path(path)? != ImageFormat::Png {
        anyhow::bail!(
            "{option} {}: the file name must end in .png",
            path.display()
        );
    }
    Ok(())
}

/// An error after the input was accepted: an output could not be written.
/// `main` gives it [`crate::EXIT_FAILED`] instead of [`crate::EXIT_ERROR`].
#[derive(Debug, thiserror::Error)]
#[error("render failed, output not written: {0}")]
pub(crate) struct Failed(scanlux_render::RenderError);

/// Marks an output-writing error as a failed render.
pub(crate) fn failed(e: scanlux_render::RenderError) -> anyhow::Error {
    anyhow::Error::new(Failed(e))
}

/// Refuses an output whose directory does not exist (bad input, checked
/// before rendering), so that a later write error is a failed render.
pub(crate) fn check_output_dir(path: &Path, option: &str) -> Result<()> {
    let dir = parent_dir(path);
    if !dir.is_dir() {
        anyhow::bail!(
            "{option} {}: the directory {} does not exist",
            path.display(),
            dir.display()
        );
    }
    Ok(())
}

pub(crate) fn check_tile_path(path: &Path) -> Result<()> {
    check_not_a_directory(path, "-o")?;
    let ok = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("tile"));
    if !ok {
        anyhow::bail!(
            "-o {}: a tile's file name must end in .tile (the image comes from `scanlux assemble`)",
            path.display()
        );
    }
    Ok(())
}

/// Where the false-colour map goes and how it is drawn.
pub(crate) struct FalseColorOut<'a> {
    pub(crate) path: &'a Path,
    pub(crate) log: bool,
    pub(crate) scale_max: Option<f64>,
    pub(crate) levels: Option<Isolux>,
}

/// Writes the PNG, the optional HDR image and false-colour map of a whole
/// frame (`scanlux render` and `scanlux assemble` alike); returns the white
/// level used. Write errors are [`Failed`].
pub(crate) fn write_outputs(
    frame: &Frame,
    exposure: Exposure,
    surfaces: u32,
    png: &Path,
    hdr: Option<&Path>,
    false_color: Option<FalseColorOut>,
) -> Result<f64> {
    let white = white_level(frame, exposure);
    let bytes = to_srgb8(&frame.luminance, white);
    // Every output is written to a temporary first; they are renamed into
    // place only when all of them were written (all or nothing).
    let mut staged = vec![stage_png(png, frame.width, frame.height, &bytes).map_err(failed)?];
    if let Some(p) = hdr {
        staged.push(stage_hdr(p, frame).map_err(failed)?);
    }
    if let Some(fc) = false_color {
        let scale = Scale {
            max: fc.scale_max.unwrap_or_else(|| default_max(frame, surfaces)),
            log: fc.log,
        };
        if !(scale.max > 0.0 && scale.max.is_finite()) {
            anyhow::bail!("--scale-max must be > 0");
        }
        let levels = match fc.levels {
            Some(Isolux::Levels(l)) => l,
            Some(Isolux::Count(c)) => even_levels(&scale, c),
            None => Vec::new(),
        };
        let (w, h, img) = render_false_color(frame, surfaces, &scale, &levels);
        staged.push(stage_png(fc.path, w, h, &img).map_err(failed)?);
    }
    for s in staged {
        s.commit().map_err(failed)?;
    }
    Ok(white)
}

pub(crate) fn check_scale_max(scale_max: Option<f64>) -> Result<()> {
    if let Some(m) = scale_max
        && !(m > 0.0 && m.is_finite())
    {
        anyhow::bail!("--scale-max must be a finite number > 0, not {}", Num(m));
    }
    Ok(())
}

/// Checks the image outputs' names and directories (before any work).
pub(crate) fn check_image_outputs(
    png: &Path,
    hdr: Option<&Path>,
    false_color: Option<&Path>,
    inputs: &[&Path],
) -> Result<()> {
    check_png_path(png, "-o")?;
    check_output_dir(png, "-o")?;
    if let Some(p) = false_color {
        check_png_path(p, "--false-color")?;
        check_output_dir(p, "--false-color")?;
    }
    if let Some(p) = hdr {
        check_not_a_directory(p, "--hdr")?;
        if ImageFormat::from_path(p)? == ImageFormat::Png {
            anyhow::bail!("--hdr {}: use a .exr or .pfm file name", p.display());
        }
        check_output_dir(p, "--hdr")?;
    }
    let outputs: Vec<(&str, &Path)> = [
        ("-o", Some(png)),
        ("--hdr", hdr),
        ("--false-color", false_color),
    ]
    .into_iter()
    .filter_map(|(o, p)| p.map(|p| (o, p)))
    .collect();
    check_distinct(&outputs, inputs)
}

/// The file a path names, for comparing paths that may be spelled
/// differently (`a.png`, `./a.png`): its directory made canonical, then its
/// name. A directory that does not exist is caught by [`check_output_dir`].
fn identity(path: &Path) -> PathBuf {
    let dir = parent_dir(path);
    let dir = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
    match path.file_name() {
        Some(name) => dir.join(name),
        None => dir,
    }
}

/// Refuses outputs that name the same file as each other or as an input
/// (the scene file, a tile): one would overwrite the other.
pub(crate) fn check_distinct(outputs: &[(&str, &Path)], inputs: &[&Path]) -> Result<()> {
    for (k, (opt, p)) in outputs.iter().enumerate() {
        let id = identity(p);
        for (other, q) in &outputs[..k] {
            if identity(q) == id {
                anyhow::bail!(
                    "{opt} {} and {other} {} name the same file; give each output its own name",
                    p.display(),
                    q.display()
                );
            }
        }
        for q in inputs {
            if identity(q) == id {
                anyhow::bail!(
                    "{opt} {}: that is an input of this command; write the output elsewhere",
                    p.display()
                );
            }
        }
    }
    Ok(())
}

/// Refuses an output path that is a directory, saying so.
pub(crate) fn check_not_a_directory(path: &Path, option: &str) -> Result<()> {
    if path.is_dir() {
        anyhow::bail!(
            "{option} {}: is a directory; give a file name",
            path.display()
        );
    }
    Ok(())
}

pub(crate) enum Isolux {
    Levels(Vec<f64>),
    Count(u32),
}

pub(crate) fn parse_isolux(s: &str) -> Result<Isolux> {
    if !s.contains(',')
        && let Ok(c) = s.parse::<u32>()
    {
        if c == 0 || c > 64 {
            anyhow::bail!("--isolux count must be between 1 and 64");
        }
        return Ok(Isolux::Count(c));
    }
    let levels: Result<Vec<f64>, _> = s.split(',').map(|t| t.trim().parse::<f64>()).collect();
    match levels {
        Ok(l) if l.iter().all(|x| *x > 0.0 && x.is_finite()) => Ok(Isolux::Levels(l)),
        _ => anyhow::bail!("--isolux {s:?}: write levels in lux (`50,100,200`) or a count (`5`)"),
    }
}
