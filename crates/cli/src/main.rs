//! The `scanlux` command-line tool.
//!
//! Exit status (one message on stderr for every error):
//! - 0 success;
//! - 1 a `diff` threshold was exceeded;
//! - 2 bad input: a scene, option, probe file or tile that is invalid or
//!   unreadable, an output in a directory that does not exist, tiles that do
//!   not make one image — found before any output is written;
//! - 3 a failed render: the input was accepted but writing an output failed
//!   (disk full, permissions, the path taken by a directory) or scanlux hit
//!   an internal error (a panic; a bug to report). Nothing partial is left.
//!
//! Farm managers can retry 3 and should not retry 2. See docs/farm.md for
//! tiles (`render --tile`, `assemble`) and `--progress=lines`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use scanlux::assemble::assemble;
use scanlux::falsecolor::{Scale, default_max, even_levels, render_false_color};
use scanlux::frame::Frame;
use scanlux::input::SceneInput;
use scanlux::output::{ImageFormat, write_hdr, write_png};
use scanlux::pipeline::{Job, Settings, Shading, render, render_window};
use scanlux::probes::{Grid, evaluate, read_probes, summarize, write_csv};
use scanlux::progress::{Progress, ProgressLines};
use scanlux::shading::{LightField, normal_toward};
use scanlux::shadows::ShadowedLights;
use scanlux::tile::{PixelBounds, Tile, TileCamera, TileIndex, TileSettings};
use scanlux::tonemap::{Exposure, to_srgb8, white_level};
use scanlux_geom::DVec3;

/// Exit status for "the comparison found differences beyond the thresholds".
const EXIT_DIFFERENT: u8 = 1;
/// Exit status for bad input (scene, options, tiles; usage).
const EXIT_ERROR: u8 = 2;
/// Exit status for a failed render (writing an output failed; internal error).
const EXIT_FAILED: u8 = 3;

#[derive(Parser)]
#[command(
    name = "scanlux",
    version,
    about = "Exact direct illuminance: scanline renders, lux probes, image diffs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene to an 8-bit sRGB PNG (and optionally linear/false-colour images).
    Render(RenderArgs),
    /// Exact illuminance (lux) at probe points or on a grid, as CSV.
    Illuminance(IlluminanceArgs),
    /// Compare two images (PNG with PNG, EXR/PFM with EXR/PFM).
    Diff(DiffArgs),
    /// Print what a scene holds: geometry, materials, lights with flux, camera, warnings.
    Info(InfoArgs),
    /// Draw luminous intensity curves (polar plot, cd against θ from the axis) as a PNG.
    Curve(CurveArgs),
    /// Time against error: exact as reference, gouraud at a ladder of tolerances, one table.
    Bench(BenchArgs),
    /// Join tiles (`render --tile` / `--pixel-bounds`) into the whole render's images.
    Assemble(AssembleArgs),
}

#[derive(Clone, Copy, ValueEnum)]
enum ProgressArg {
    /// A progress bar on a terminal (nothing when stderr is not one).
    Bar,
    /// `progress stage=… done=… total=…` lines on stderr, for farm managers.
    Lines,
}

/// The linear and false-colour outputs `render` and `assemble` share.
#[derive(Args)]
struct ExtraOutputs {
    /// Also write linear luminance (cd/m²) and illuminance (lux) as EXR (or PFM by extension).
    #[arg(long, value_name = "OUT.exr")]
    hdr: Option<PathBuf>,
    /// Also write the illuminance as a false-colour map with a legend.
    #[arg(long, value_name = "OUT.png")]
    false_color: Option<PathBuf>,
    /// False colour on a logarithmic scale (3 decades).
    #[arg(long)]
    log: bool,
    /// Top of the false-colour scale in lux (default: the image's maximum, rounded up).
    #[arg(long, value_name = "LUX")]
    scale_max: Option<f64>,
    /// Isolux contours on the false-colour map: levels in lux (`50,100,200`) or a count (`5`).
    #[arg(long, value_name = "LEVELS|COUNT")]
    isolux: Option<String>,
}

impl ExtraOutputs {
    /// Checks the false-colour options; the isolux levels, if asked for.
    fn false_color_levels(&self) -> Result<Option<Isolux>> {
        check_scale_max(self.scale_max)?;
        self.isolux.as_deref().map(parse_isolux).transpose()
    }

    /// The false-colour map to write, if one was asked for, with the
    /// `levels` from [`ExtraOutputs::false_color_levels`].
    fn false_color_out(&self, levels: Option<Isolux>) -> Option<FalseColorOut<'_>> {
        self.false_color.as_deref().map(|path| FalseColorOut {
            path,
            log: self.log,
            scale_max: self.scale_max,
            levels,
        })
    }
}

#[derive(Args)]
struct AssembleArgs {
    /// Tile files (`scanlux render --tile I/N` or `--pixel-bounds`), in any order.
    #[arg(required = true, value_name = "TILE")]
    tiles: Vec<PathBuf>,
    /// Output PNG (8-bit sRGB), as `scanlux render -o` would write it.
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    #[command(flatten)]
    extra: ExtraOutputs,
    /// Progress display.
    #[arg(long, value_enum, default_value = "bar")]
    progress: ProgressArg,
}

#[derive(Args)]
struct BenchArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Gouraud tolerances to measure, comma-separated.
    #[arg(long, default_value = "0.05,0.01,0.002", value_name = "T1,T2,...")]
    tolerances: String,
    /// Also draw error against time (log-log) as a PNG.
    #[arg(long, value_name = "OUT.png")]
    plot: Option<PathBuf>,
    /// Image width in pixels (default: the scene camera's).
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels (default: the scene camera's).
    #[arg(long)]
    height: Option<u32>,
    /// Renders per mode; the table shows the median time.
    #[arg(long, default_value_t = 3)]
    repeat: u32,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Also print the scaling table: time against pixels (4 image sizes) and
    /// against polygon count (every face split ×1, ×4, ×16, ×64), exact and
    /// gouraud at the scene's tolerance.
    #[arg(long)]
    scaling: bool,
}

#[derive(Args)]
struct CurveArgs {
    /// Scene files (TOML) or photometric files (.ies, .ldt); all curves go on one plot.
    #[arg(required = true, value_name = "SOURCE")]
    sources: Vec<PathBuf>,
    /// 0-based light index (the order `scanlux info` lists) for scene files;
    /// repeat for several. Default: every point light of each scene.
    #[arg(long = "light", value_name = "N")]
    lights: Vec<usize>,
    /// Output PNG.
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    /// Title drawn above the plot.
    #[arg(long)]
    title: Option<String>,
    /// Image width in pixels.
    #[arg(long, default_value_t = 800)]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 600)]
    height: u32,
}

#[derive(Args)]
struct InfoArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum ShadingArg {
    Gouraud,
    Exact,
}

#[derive(Args)]
struct RenderArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Output PNG (8-bit sRGB).
    #[arg(short, long, value_name = "OUT.png")]
    output: PathBuf,
    /// Shading mode (default: the scene's).
    #[arg(long)]
    shading: Option<ShadingArg>,
    /// Relative illuminance error Gouraud refinement aims for (default: the scene's).
    #[arg(long)]
    tolerance: Option<f64>,
    /// `auto`, or the luminance in cd/m² that maps to white (default: the scene's).
    #[arg(long)]
    exposure: Option<String>,
    /// Ambient illuminance in lux added everywhere (default: the scene's).
    #[arg(long)]
    ambient: Option<f64>,
    /// Image width in pixels (default: the scene camera's).
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels (default: the scene camera's).
    #[arg(long)]
    height: Option<u32>,
    /// Anti-aliasing: N×N samples per pixel, box filter (1 = off).
    #[arg(long, default_value_t = 1)]
    samples: u32,
    #[command(flatten)]
    extra: ExtraOutputs,
    /// Ignore occlusion (no shadows).
    #[arg(long)]
    no_shadows: bool,
    /// Print what the render did (faces, vertices, evaluations, times) to stderr.
    #[arg(long)]
    stats: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Render only band I (from 0) of N horizontal bands of rows into a tile
    /// file (-o NAME.tile); join the tiles with `scanlux assemble`.
    #[arg(long, value_name = "I/N", conflicts_with_all = ["tiles", "pixel_bounds"])]
    tile: Option<String>,
    /// Render one of N bands, its index taken from --tile-index-from-env.
    #[arg(
        long,
        value_name = "N",
        requires = "tile_index_from_env",
        conflicts_with = "pixel_bounds"
    )]
    tiles: Option<u32>,
    /// The environment variable holding the tile index, e.g.
    /// SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX (needs --tiles N).
    #[arg(long, value_name = "VAR", requires = "tiles")]
    tile_index_from_env: Option<String>,
    /// The variable's value for tile 0 (1 for a Slurm `--array=1-N`).
    #[arg(
        long,
        value_name = "B",
        default_value_t = 0,
        requires = "tile_index_from_env"
    )]
    tile_index_base: u32,
    /// Render only output pixels x0 <= x < x1, y0 <= y < y1 into a tile file.
    #[arg(long, value_name = "x0,x1,y0,y1")]
    pixel_bounds: Option<String>,
    /// Progress display.
    #[arg(long, value_enum, default_value = "bar")]
    progress: ProgressArg,
}

#[derive(Args)]
struct IlluminanceArgs {
    /// Scene file (TOML).
    scene: PathBuf,
    /// Probe CSV with the header `x,y,z,nx,ny,nz`.
    #[arg(long, value_name = "PROBES.csv", conflicts_with = "grid")]
    points: Option<PathBuf>,
    /// Probe a rectangular grid instead (see --origin, --edge-u, --edge-v, --counts/--spacing).
    #[arg(long, requires_all = ["origin", "edge_u", "edge_v"])]
    grid: bool,
    /// Grid corner `X,Y,Z` (metres).
    #[arg(long, value_name = "X,Y,Z")]
    origin: Option<String>,
    /// First grid edge vector `X,Y,Z` (metres).
    #[arg(long, value_name = "X,Y,Z")]
    edge_u: Option<String>,
    /// Second grid edge vector `X,Y,Z` (metres).
    #[arg(long, value_name = "X,Y,Z")]
    edge_v: Option<String>,
    /// Grid cells along each edge `NU,NV`.
    #[arg(long, value_name = "NU,NV")]
    counts: Option<String>,
    /// Grid spacing in metres (instead of --counts).
    #[arg(long, value_name = "METRES")]
    spacing: Option<f64>,
    /// Probe normal `X,Y,Z` (default: edge-u × edge-v).
    #[arg(long, value_name = "X,Y,Z")]
    normal: Option<String>,
    /// Add one column per light (`light0`, `light1`, … in definition order).
    #[arg(long)]
    per_light: bool,
    /// Ignore occlusion.
    #[arg(long)]
    no_shadows: bool,
    /// With --grid: print only the summary, as JSON.
    #[arg(long)]
    json: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(Args)]
struct DiffArgs {
    /// Reference image.
    a: PathBuf,
    /// Image to compare with the reference.
    b: PathBuf,
    /// Per-pixel threshold on the largest channel difference for the
    /// "pixels above threshold" count (image units: [0, 1] for PNG).
    #[arg(long, default_value_t = 0.05)]
    threshold: f64,
    /// Exit with status 1 if the RMSE exceeds this.
    #[arg(long)]
    max_rmse: Option<f64>,
    /// Exit with status 1 if the mean FLIP error exceeds this.
    #[arg(long)]
    max_flip: Option<f64>,
    /// Write FLIP's per-pixel error as a heat map PNG.
    #[arg(long, value_name = "OUT.png")]
    diff: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_ERROR } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let run = std::panic::AssertUnwindSafe(|| match cli.command {
        Command::Render(a) => run_render(a),
        Command::Illuminance(a) => run_illuminance(a),
        Command::Diff(a) => run_diff(a),
        Command::Info(a) => run_info(a),
        Command::Curve(a) => run_curve(a),
        Command::Bench(a) => run_bench(a),
        Command::Assemble(a) => run_assemble(a),
    });
    match std::panic::catch_unwind(run) {
        Ok(Ok(code)) => code,
        Ok(Err(e)) => {
            eprintln!("error: {}", one_line(&e));
            let failed = e.chain().any(|c| c.is::<Failed>());
            ExitCode::from(if failed { EXIT_FAILED } else { EXIT_ERROR })
        }
        Err(_) => {
            // The panic hook has printed the message and location.
            eprintln!("error: internal failure (a bug in scanlux; please report it)");
            ExitCode::from(EXIT_FAILED)
        }
    }
}

/// The error and its causes on one line, leaving out causes whose text the
/// message before already contains (library errors quote their source).
fn one_line(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let msg = cause.to_string();
        if !out.contains(&msg) {
            if !out.is_empty() {
                out.push_str(": ");
            }
            out.push_str(&msg);
        }
    }
    out
}

fn run_info(args: InfoArgs) -> Result<ExitCode> {
    let loaded = scanlux_scene::Scene::load(&args.scene)?;
    let report = scanlux_scene::SceneReport::from_loaded(&loaded);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{report}");
    }
    Ok(ExitCode::SUCCESS)
}

/// Applies `--width`/`--height` over the scene's camera size; 0×0 is refused.
fn override_size(scene: &mut SceneInput, width: Option<u32>, height: Option<u32>) -> Result<()> {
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

fn run_curve(args: CurveArgs) -> Result<ExitCode> {
    let mut curves = Vec::new();
    for source in &args.sources {
        let is_scene = source
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
        if !is_scene {
            curves.push(scanlux_plot::curve_from_photometric_file(source)?);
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

fn run_diff(args: DiffArgs) -> Result<ExitCode> {
    if args.threshold.is_nan() || args.threshold < 0.0 {
        anyhow::bail!("--threshold must be a number >= 0, not {}", args.threshold);
    }
    let (report, heat) = scanlux::diff::diff_files(&args.a, &args.b, args.threshold)?;
    if let Some(path) = &args.diff {
        scanlux::output::write_png(path, report.width, report.height, &heat)
            .with_context(|| "writing the --diff heat map")?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!("size        {}x{}", report.width, report.height);
        println!("rmse        {}", report.rmse);
        match report.psnr_db {
            Some(p) => println!("psnr_db     {p:.3}"),
            None => println!("psnr_db     inf"),
        }
        println!("max_abs     {}", report.max_abs);
        println!(
            "above       {} pixels (threshold {})",
            report.above_threshold, report.threshold
        );
        println!("flip_mean   {}", report.flip_mean);
    }
    let mut failed = Vec::new();
    if let Some(m) = args.max_rmse {
        if report.rmse > m {
            failed.push(format!("rmse {} > --max-rmse {m}", report.rmse));
        }
    }
    if let Some(m) = args.max_flip {
        if report.flip_mean > m {
            failed.push(format!("flip {} > --max-flip {m}", report.flip_mean));
        }
    }
    if failed.is_empty() {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!("images differ: {}", failed.join("; "));
        Ok(ExitCode::from(EXIT_DIFFERENT))
    }
}

fn set_threads(threads: Option<usize>) -> Result<()> {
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

fn load_scene(path: &std::path::Path) -> Result<SceneInput> {
    let scene = scanlux::load_scene(path)?;
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    Ok(scene)
}

fn parse_exposure(s: &str) -> Result<Exposure> {
    if s == "auto" {
        return Ok(Exposure::Auto);
    }
    match s.parse::<f64>() {
        Ok(l) if l > 0.0 && l.is_finite() => Ok(Exposure::Fixed(l)),
        _ => anyhow::bail!("--exposure {s:?}: write `auto` or a luminance in cd/m² > 0"),
    }
}

fn check_png_path(path: &std::path::Path, option: &str) -> Result<()> {
    if ImageFormat::from_path(path)? != ImageFormat::Png {
        anyhow::bail!(
            "{option} {}: the file name must end in .png",
            path.display()
        );
    }
    Ok(())
}

/// An error after the input was accepted: an output could not be written.
/// `main` gives it [`EXIT_FAILED`] instead of [`EXIT_ERROR`].
#[derive(Debug, thiserror::Error)]
#[error("render failed, output not written: {0}")]
struct Failed(scanlux::RenderError);

/// Marks an output-writing error as a failed render.
fn failed(e: scanlux::RenderError) -> anyhow::Error {
    anyhow::Error::new(Failed(e))
}

/// Refuses an output whose directory does not exist (bad input, checked
/// before rendering), so that a later write error is a failed render.
fn check_output_dir(path: &Path, option: &str) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        anyhow::bail!(
            "{option} {}: the directory {} does not exist",
            path.display(),
            dir.display()
        );
    }
    Ok(())
}

fn check_tile_path(path: &Path) -> Result<()> {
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

/// The progress bar or progress lines, as `--progress` asks.
enum Reporter {
    Bar(ProgressBar),
    Lines(ProgressLines),
}

impl Reporter {
    fn new(mode: ProgressArg, template: &str) -> Self {
        match mode {
            ProgressArg::Bar => {
                let bar = ProgressBar::new(0);
                bar.set_style(ProgressStyle::with_template(template).expect("static template"));
                Reporter::Bar(bar)
            }
            ProgressArg::Lines => Reporter::Lines(ProgressLines::new()),
        }
    }
    fn sink(&self) -> &dyn Progress {
        match self {
            Reporter::Bar(b) => b,
            Reporter::Lines(l) => l,
        }
    }
    fn stage(&self, name: &'static str) {
        self.sink().set_message(name);
    }
    fn finish(&self) {
        match self {
            Reporter::Bar(b) => b.finish_and_clear(),
            Reporter::Lines(l) => l.set_message("done"),
        }
    }
}

/// The tile `--tiles N --tile-index-from-env VAR` asks for.
fn index_from_env(var: &str, base: u32, count: u32, height: u32) -> Result<TileIndex> {
    let value = match std::env::var(var) {
        Ok(v) => v,
        Err(std::env::VarError::NotPresent) => anyhow::bail!(
            "--tile-index-from-env {var}: the variable {var} is not set (Slurm array jobs set SLURM_ARRAY_TASK_ID, Kubernetes Indexed Jobs JOB_COMPLETION_INDEX)"
        ),
        Err(std::env::VarError::NotUnicode(v)) => {
            anyhow::bail!("--tile-index-from-env {var}: {var}={v:?} is not a whole number")
        }
    };
    let Ok(n) = value.trim().parse::<u64>() else {
        anyhow::bail!("--tile-index-from-env {var}: {var}={value:?} is not a whole number");
    };
    let last = u64::from(base) + u64::from(count) - 1;
    if n < u64::from(base) || n > last {
        anyhow::bail!(
            "--tile-index-from-env {var}: {var}={n} is outside {base}..={last}, the indices of --tiles {count} with --tile-index-base {base}"
        );
    }
    TileIndex::new((n - u64::from(base)) as u32, count, height)
        .map_err(|m| anyhow::anyhow!("--tiles {count}: {m}"))
}

/// The pixels a tiled render covers (and its band), or `None` for a whole render.
fn tile_window(
    args: &RenderArgs,
    width: u32,
    height: u32,
) -> Result<Option<(PixelBounds, Option<TileIndex>)>> {
    let tile = if let Some(s) = &args.tile {
        Some(TileIndex::parse(s, height)?)
    } else if let (Some(n), Some(var)) = (args.tiles, &args.tile_index_from_env) {
        Some(index_from_env(var, args.tile_index_base, n, height)?)
    } else {
        None
    };
    if let Some(t) = tile {
        return Ok(Some((PixelBounds::band(t, width, height), Some(t))));
    }
    match &args.pixel_bounds {
        Some(s) => Ok(Some((PixelBounds::parse(s, width, height)?, None))),
        None => Ok(None),
    }
}

/// Where the false-colour map goes and how it is drawn.
struct FalseColorOut<'a> {
    path: &'a Path,
    log: bool,
    scale_max: Option<f64>,
    levels: Option<Isolux>,
}

/// Writes the PNG, the optional HDR image and false-colour map of a whole
/// frame (`scanlux render` and `scanlux assemble` alike); returns the white
/// level used. Write errors are [`Failed`].
fn write_outputs(
    frame: &Frame,
    exposure: Exposure,
    surfaces: u32,
    png: &Path,
    hdr: Option<&Path>,
    false_color: Option<FalseColorOut>,
) -> Result<f64> {
    let white = white_level(frame, exposure);
    let bytes = to_srgb8(&frame.luminance, white);
    write_png(png, frame.width, frame.height, &bytes).map_err(failed)?;
    if let Some(p) = hdr {
        write_hdr(p, frame).map_err(failed)?;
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
        write_png(fc.path, w, h, &img).map_err(failed)?;
    }
    Ok(white)
}

fn check_scale_max(scale_max: Option<f64>) -> Result<()> {
    if let Some(m) = scale_max {
        if !(m > 0.0 && m.is_finite()) {
            anyhow::bail!("--scale-max must be a finite number > 0, not {m}");
        }
    }
    Ok(())
}

/// Checks the image outputs' names and directories (before any work).
fn check_image_outputs(png: &Path, hdr: Option<&Path>, false_color: Option<&Path>) -> Result<()> {
    check_png_path(png, "-o")?;
    check_output_dir(png, "-o")?;
    if let Some(p) = false_color {
        check_png_path(p, "--false-color")?;
        check_output_dir(p, "--false-color")?;
    }
    if let Some(p) = hdr {
        if ImageFormat::from_path(p)? == ImageFormat::Png {
            anyhow::bail!("--hdr {}: use a .exr or .pfm file name", p.display());
        }
        check_output_dir(p, "--hdr")?;
    }
    Ok(())
}

fn run_render(args: RenderArgs) -> Result<ExitCode> {
    set_threads(args.threads)?;
    // Check every option before the (possibly long) render.
    let tiled = args.tile.is_some() || args.tiles.is_some() || args.pixel_bounds.is_some();
    if tiled {
        check_tile_path(&args.output)?;
        check_output_dir(&args.output, "-o")?;
        if args.extra.hdr.is_some() || args.extra.false_color.is_some() {
            anyhow::bail!(
                "--hdr and --false-color are written by `scanlux assemble` from the tiles, not by a tile render"
            );
        }
    } else {
        check_image_outputs(
            &args.output,
            args.extra.hdr.as_deref(),
            args.extra.false_color.as_deref(),
        )?;
    }
    if args.samples == 0 || args.samples > 16 {
        anyhow::bail!("--samples must be between 1 and 16, not {}", args.samples);
    }
    let levels_arg = args.extra.false_color_levels()?;
    let reporter = Reporter::new(
        args.progress,
        "{spinner} {msg} {bar:30} {pos}/{len} rows [{elapsed}]",
    );
    reporter.stage("loading");
    let (mut scene, files) = scanlux::load_scene_and_files(&args.scene)?;
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    let exposure = match &args.exposure {
        Some(s) => parse_exposure(s)?,
        None => scene.exposure,
    };
    let tolerance = args.tolerance.unwrap_or(scene.tolerance);
    if !(tolerance > 0.0 && tolerance < 1.0) {
        anyhow::bail!("--tolerance must be in (0, 1), not {tolerance}");
    }
    let ambient = args.ambient.unwrap_or(scene.ambient);
    if !(ambient >= 0.0 && ambient.is_finite()) {
        anyhow::bail!("--ambient must be a finite number >= 0, not {ambient}");
    }
    override_size(&mut scene, args.width, args.height)?;
    let (width, height) = (scene.view.width, scene.view.height);
    let window = tile_window(&args, width, height)?;
    let shading = match args.shading {
        Some(ShadingArg::Gouraud) => Shading::Gouraud,
        Some(ShadingArg::Exact) => Shading::Exact,
        None => scene.shading,
    };
    let settings = Settings {
        shading,
        tolerance,
        ambient,
        samples: args.samples,
    };
    let scene_hash = match window {
        Some(_) => Some(scanlux::tile::scene_sha256(&files, &scene)?),
        None => None,
    };
    reporter.stage("shadows");
    let t0 = std::time::Instant::now();
    let occluders = (!args.no_shadows).then(|| scanlux::occluders(&scene));
    let normals: Vec<DVec3> = scene
        .surfaces
        .iter()
        .map(|s| normal_toward(s, scene.view.eye))
        .collect();
    let shadowed = occluders
        .as_ref()
        .map(|o| ShadowedLights::planned(&scene.lights, o, &normals));
    let lights: &dyn LightField = match &shadowed {
        Some(s) => s,
        None => &scene.lights,
    };
    let t_plan = t0.elapsed();
    let job = Job {
        surfaces: &scene.surfaces,
        emitters: &scene.emitters,
        lights,
        view: scene.view,
        settings,
    };
    let bounds = window.map_or(PixelBounds::full(width, height), |(b, _)| b);
    let (frame, stats) = render_window(&job, bounds, reporter.sink());
    let t_render = t0.elapsed();

    reporter.stage("writing");
    let n_surf = scene.surfaces.len() as u32;
    let white = match (window, scene_hash) {
        (Some((bounds, index)), Some(hash)) => {
            let v = scene.view;
            let tile_settings = TileSettings {
                scanlux: env!("CARGO_PKG_VERSION").into(),
                shading,
                tolerance,
                ambient,
                samples: args.samples,
                exposure: match exposure {
                    Exposure::Auto => None,
                    Exposure::Fixed(w) => Some(w),
                },
                width,
                height,
                no_shadows: args.no_shadows,
                camera: TileCamera {
                    eye: v.eye.to_array(),
                    forward: v.forward.to_array(),
                    right: v.right.to_array(),
                    up: v.up.to_array(),
                    tan_half_fov: v.tan_half_fov,
                },
            };
            Tile::new(bounds, index, n_surf, hash, tile_settings, frame)
                .write(&args.output)
                .map_err(failed)?;
            None
        }
        _ => Some(write_outputs(
            &frame,
            exposure,
            n_surf,
            &args.output,
            args.extra.hdr.as_deref(),
            args.extra.false_color_out(levels_arg),
        )?),
    };
    reporter.finish();
    if args.stats {
        eprintln!(
            "render      {:.3} s total ({:?} shading, tolerance {tolerance})",
            t_render.as_secs_f64(),
            shading
        );
        if let Some((b, index)) = window {
            match index {
                Some(i) => eprintln!("tile        {i}: pixels {b} (x0,x1,y0,y1)"),
                None => eprintln!("tile        pixels {b} (x0,x1,y0,y1)"),
            }
        }
        eprintln!("faces       {}", stats.faces);
        if let Some(s) = &stats.subdivision {
            eprintln!(
                "subdivided  {} triangles, {} vertices, {} re-fanned for T-junctions",
                s.triangles, s.vertices, s.conformed
            );
            eprintln!(
                "exact tris  {} ({} may hold a shadow boundary, of {} tested)",
                s.unresolved, s.shadowed_leaves, s.shadow_tests
            );
            eprintln!("error floor {} lux", stats.error_floor_lux);
        }
        eprintln!("evaluations {} (points x lights)", stats.evaluations);
        eprintln!(
            "raster      {} polygons, {} dropped, {} span pixels; {} pixels covered",
            stats.raster_polygons, stats.raster_dropped, stats.raster_pixels, stats.covered_pixels
        );
        eprintln!(
            "time        subdivide {:.3} s, raster {:.3} s, shade {:.3} s",
            stats.time_subdivide_s, stats.time_raster_s, stats.time_shade_s
        );
        match white {
            Some(white) => eprintln!("exposure    white = {white} cd/m²"),
            None => eprintln!("exposure    decided by `scanlux assemble`"),
        }
        match shadowed.as_ref().and_then(ShadowedLights::stats) {
            Some(p) => {
                eprintln!(
                    "shadows     planned in {:.3} s, over all lights:",
                    t_plan.as_secs_f64()
                );
                eprintln!("{p}");
            }
            None => eprintln!("shadows     off"),
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn run_assemble(args: AssembleArgs) -> Result<ExitCode> {
    check_image_outputs(
        &args.output,
        args.extra.hdr.as_deref(),
        args.extra.false_color.as_deref(),
    )?;
    let levels = args.extra.false_color_levels()?;
    let reporter = Reporter::new(
        args.progress,
        "{spinner} {msg} {bar:30} {pos}/{len} tiles [{elapsed}]",
    );
    reporter.stage("reading");
    reporter.sink().set_length(args.tiles.len() as u64);
    let mut tiles = Vec::with_capacity(args.tiles.len());
    for p in &args.tiles {
        tiles.push((p.clone(), Tile::read(p)?));
        reporter.sink().inc(1);
    }
    let assembled = assemble(&tiles)?;
    drop(tiles);
    reporter.stage("writing");
    let exposure = match assembled.settings.exposure {
        None => Exposure::Auto,
        Some(w) => Exposure::Fixed(w),
    };
    write_outputs(
        &assembled.frame,
        exposure,
        assembled.surfaces,
        &args.output,
        args.extra.hdr.as_deref(),
        args.extra.false_color_out(levels),
    )?;
    reporter.finish();
    Ok(ExitCode::SUCCESS)
}

enum Isolux {
    Levels(Vec<f64>),
    Count(u32),
}

fn parse_isolux(s: &str) -> Result<Isolux> {
    if !s.contains(',') {
        if let Ok(c) = s.parse::<u32>() {
            if c == 0 || c > 64 {
                anyhow::bail!("--isolux count must be between 1 and 64");
            }
            return Ok(Isolux::Count(c));
        }
    }
    let levels: Result<Vec<f64>, _> = s.split(',').map(|t| t.trim().parse::<f64>()).collect();
    match levels {
        Ok(l) if l.iter().all(|x| *x > 0.0 && x.is_finite()) => Ok(Isolux::Levels(l)),
        _ => anyhow::bail!("--isolux {s:?}: write levels in lux (`50,100,200`) or a count (`5`)"),
    }
}

fn parse_vec3(s: &str, option: &str) -> Result<DVec3> {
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

fn run_illuminance(args: IlluminanceArgs) -> Result<ExitCode> {
    set_threads(args.threads)?;
    let (probes, grid) = if args.grid {
        let counts = match &args.counts {
            Some(c) => {
                let v: Vec<u32> = c
                    .split(',')
                    .map(|t| t.trim().parse::<u32>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| anyhow::anyhow!("--counts {c:?}: write `NU,NV`"))?;
                if v.len() != 2 {
                    anyhow::bail!("--counts {c:?}: write `NU,NV`");
                }
                Some((v[0], v[1]))
            }
            None => None,
        };
        let normal = args
            .normal
            .as_deref()
            .map(|s| parse_vec3(s, "--normal"))
            .transpose()?;
        let grid = Grid::new(
            parse_vec3(args.origin.as_deref().unwrap_or_default(), "--origin")?,
            parse_vec3(args.edge_u.as_deref().unwrap_or_default(), "--edge-u")?,
            parse_vec3(args.edge_v.as_deref().unwrap_or_default(), "--edge-v")?,
            counts,
            args.spacing,
            normal,
        )?;
        (grid.probes(), true)
    } else {
        let Some(path) = &args.points else {
            anyhow::bail!("give --points PROBES.csv or --grid");
        };
        (read_probes(path)?, false)
    };
    let scene = load_scene(&args.scene)?;
    let occluders = (!args.no_shadows).then(|| scanlux::occluders(&scene));
    let shadowed = occluders
        .as_ref()
        .map(|o| ShadowedLights::unplanned(&scene.lights, o));
    let lights: &dyn LightField = match &shadowed {
        Some(s) => s,
        None => &scene.lights,
    };
    let values = evaluate(&probes, |pr| {
        (0..lights.len())
            .map(|l| lights.illuminance(l, pr.p, pr.n, None))
            .collect()
    });
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    use std::io::Write;
    if grid {
        let lux: Vec<f64> = values.iter().map(|v| scanlux::probes::total(v)).collect();
        let s = summarize(&lux);
        if args.json {
            writeln!(out, "{}", serde_json::to_string_pretty(&s)?)?;
        } else {
            write_csv(&mut out, &probes, &values, args.per_light)?;
            writeln!(
                out,
                "# points={} Emin={} Eavg={} Emax={} U0={}",
                s.points, s.e_min, s.e_avg, s.e_max, s.u0
            )?;
        }
    } else {
        write_csv(&mut out, &probes, &values, args.per_light)?;
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}

/// Median of a non-empty list of times.
fn median(mut t: Vec<f64>) -> f64 {
    t.sort_by(f64::total_cmp);
    let n = t.len();
    if n % 2 == 1 {
        t[n / 2]
    } else {
        0.5 * (t[n / 2 - 1] + t[n / 2])
    }
}

fn parse_tolerances(s: &str) -> Result<Vec<f64>> {
    let t: Result<Vec<f64>, _> = s.split(',').map(|t| t.trim().parse::<f64>()).collect();
    match t {
        Ok(t) if !t.is_empty() && t.iter().all(|x| *x > 0.0 && x.is_finite()) => Ok(t),
        _ => anyhow::bail!("--tolerances {s:?}: write relative tolerances > 0, e.g. `0.05,0.01`"),
    }
}

/// Render settings of every bench run. Direct light only (ambient 0): the
/// error is that of the illuminance the lights give, not diluted by a
/// constant.
fn bench_settings(shading: Shading, tolerance: f64) -> Settings {
    Settings {
        shading,
        tolerance,
        ambient: 0.0,
        samples: 1,
    }
}

/// Renders `job` `repeat` times: the median time in seconds, and the last
/// render's frame and stats.
fn timed_render(
    job: &Job,
    repeat: u32,
) -> (f64, scanlux::frame::Frame, scanlux::pipeline::RenderStats) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..repeat {
        let t = std::time::Instant::now();
        let out = render(job, &ProgressBar::hidden());
        times.push(t.elapsed().as_secs_f64());
        last = Some(out);
    }
    let (frame, stats) = last.expect("repeat >= 1");
    (median(times), frame, stats)
}

fn run_bench(args: BenchArgs) -> Result<ExitCode> {
    set_threads(args.threads)?;
    let tolerances = parse_tolerances(&args.tolerances)?;
    if args.repeat == 0 {
        anyhow::bail!("--repeat must be at least 1");
    }
    if let Some(p) = &args.plot {
        check_png_path(p, "--plot")?;
    }
    let mut scene = load_scene(&args.scene)?;
    override_size(&mut scene, args.width, args.height)?;
    let t0 = std::time::Instant::now();
    let occluders = scanlux::occluders(&scene);
    let normals: Vec<DVec3> = scene
        .surfaces
        .iter()
        .map(|s| normal_toward(s, scene.view.eye))
        .collect();
    let lights = ShadowedLights::planned(&scene.lights, &occluders, &normals);
    let t_plan = t0.elapsed().as_secs_f64();
    let run = |shading: Shading, tolerance: f64| {
        let job = Job {
            surfaces: &scene.surfaces,
            emitters: &scene.emitters,
            lights: &lights,
            view: scene.view,
            settings: bench_settings(shading, tolerance),
        };
        timed_render(&job, args.repeat)
    };
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    println!(
        "scene {}: {}x{}, {} faces, {} lights; median of {} renders per mode; shadow plan {:.3} s (not included)",
        args.scene.display(),
        scene.view.width,
        scene.view.height,
        scene.surfaces.len(),
        scene.lights.len(),
        args.repeat,
        t_plan
    );
    println!(
        "machine: {} {}, {cores} cores available, --threads {}",
        std::env::consts::ARCH,
        std::env::consts::OS,
        args.threads.map_or_else(
            || format!("default ({})", rayon::current_num_threads()),
            |n| n.to_string()
        )
    );
    let (t_exact, exact, xs) = run(Shading::Exact, 0.01);
    println!(
        "{:<16} {:>9} {:>9} {:>12} {:>10} {:>10} {:>8} {:>10}",
        "mode", "time_s", "vertices", "evaluations", "max_rel", "rms_rel", "speed", "worst_at"
    );
    println!(
        "{:<16} {:>9.3} {:>9} {:>12} {:>10} {:>10} {:>7.2}x {:>10}",
        "exact", t_exact, "-", xs.evaluations, "reference", "reference", 1.0, "-"
    );
    let mut points = Vec::new();
    for &tol in &tolerances {
        let (t, g, st) = run(Shading::Gouraud, tol);
        let err = scanlux::report::relative_error(&exact, &g, st.error_floor_lux);
        let vertices = st.subdivision.map_or(0, |s| s.vertices);
        let label = format!("gouraud {tol}");
        let worst_at = err
            .worst_pixel
            .map_or_else(|| "-".to_owned(), |(x, y)| format!("{x},{y}"));
        println!(
            "{:<16} {:>9.3} {:>9} {:>12} {:>10.2e} {:>10.2e} {:>7.2}x {:>10}",
            label,
            t,
            vertices,
            st.evaluations,
            err.max_rel,
            err.rms_rel,
            t_exact / t,
            worst_at
        );
        points.push(scanlux_plot::ErrorPoint {
            label: format!("tol {tol}"),
            seconds: t,
            max_rel_error: err.max_rel,
            rms_rel_error: err.rms_rel,
        });
    }
    println!(
        "errors: |E - E_exact| / max(E_exact, floor) on pixels whose 3x3 neighbourhood shows one face; direct light only; worst_at = pixel (column,row) of max_rel"
    );
    if let Some(p) = &args.plot {
        let opts = scanlux_plot::ErrorPlotOptions {
            reference_seconds: Some(t_exact),
            ..Default::default()
        };
        scanlux_plot::write_error_time_png(p, &points, &opts)
            .with_context(|| format!("writing {}", p.display()))?;
    }
    if args.scaling {
        run_scaling(&scene, &lights, t_plan, args.repeat);
    }
    Ok(ExitCode::SUCCESS)
}

/// Image sizes of the pixel sweep, as fractions (numerator, denominator) of
/// the bench's image size, both sides scaled (the camera's aspect kept):
/// ×4 pixels per step.
const SCALING_SIZES: [(u32, u32); 4] = [(1, 4), (1, 2), (1, 1), (2, 1)];

/// Split levels of the polygon-count sweep: every face split into 4^k
/// pieces (×1, ×4, ×16, ×64 for triangles and quadrilaterals).
const SCALING_LEVELS: std::ops::RangeInclusive<u32> = 0..=3;

/// One row of the scaling table.
struct ScalingRow {
    sweep: &'static str,
    shading: Shading,
    width: u32,
    height: u32,
    split: u32,
    faces: usize,
    plan_s: f64,
    time_s: f64,
    evaluations: u64,
    vertices: Option<usize>,
}

/// `bench --scaling`: time against pixels at the scene's polygon count, and
/// against polygon count at the bench's image size, each for exact and for
/// gouraud at the scene's tolerance; `lights` are the unsplit scene's
/// planned lights (planned in `t_plan` s). The repeats run round-robin over
/// all rows (every row once, then again), so a slow spell of a shared
/// machine slows every row alike instead of a few.
fn run_scaling(scene: &SceneInput, lights: &ShadowedLights, t_plan: f64, repeat: u32) {
    let tolerance = scene.tolerance;
    let modes = [Shading::Exact, Shading::Gouraud];
    // The split scenes, their occluders, and the shadow plans (timed).
    let splits: Vec<(u32, scanlux::scaling::Split)> = SCALING_LEVELS
        .map(|level| {
            let split = scanlux::scaling::split_surfaces(&scene.surfaces, level);
            (4u32.pow(level), split)
        })
        .collect();
    let occluders: Vec<(scanlux_visibility::Occluders, f64)> = splits
        .iter()
        .map(|(_, split)| {
            let t0 = std::time::Instant::now();
            let o = scanlux_visibility::Occluders::new(
                split.surfaces.iter().map(|s| s.vertices.clone()).collect(),
            );
            (o, t0.elapsed().as_secs_f64())
        })
        .collect();
    let planned: Vec<(ShadowedLights, f64)> = splits
        .iter()
        .zip(&occluders)
        .map(|((_, split), (o, t_occluders))| {
            let t0 = std::time::Instant::now();
            let normals: Vec<DVec3> = split
                .surfaces
                .iter()
                .map(|s| normal_toward(s, scene.view.eye))
                .collect();
            let l = ShadowedLights::planned(&scene.lights, o, &normals);
            (l, t_occluders + t0.elapsed().as_secs_f64())
        })
        .collect();
    // Every row's job: (sweep, split factor, plan time, job).
    let mut jobs: Vec<(&'static str, u32, f64, Job)> = Vec::new();
    for shading in modes {
        for (num, den) in SCALING_SIZES {
            let mut view = scene.view;
            view.width = (scene.view.width * num).div_ceil(den).max(1);
            view.height = (scene.view.height * num).div_ceil(den).max(1);
            let job = Job {
                surfaces: &scene.surfaces,
                emitters: &scene.emitters,
                lights,
                view,
                settings: bench_settings(shading, tolerance),
            };
            jobs.push(("pixels", 1, t_plan, job));
        }
    }
    for shading in modes {
        for ((factor, split), (split_lights, plan_s)) in splits.iter().zip(&planned) {
            let job = Job {
                surfaces: &split.surfaces,
                emitters: &scene.emitters,
                lights: split_lights,
                view: scene.view,
                settings: bench_settings(shading, tolerance),
            };
            jobs.push(("faces", *factor, *plan_s, job));
        }
    }
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); jobs.len()];
    let mut stats = vec![None; jobs.len()];
    for _ in 0..repeat {
        for (k, (_, _, _, job)) in jobs.iter().enumerate() {
            let t = std::time::Instant::now();
            let (_, st) = render(job, &ProgressBar::hidden());
            times[k].push(t.elapsed().as_secs_f64());
            stats[k] = Some(st);
        }
    }
    let rows: Vec<ScalingRow> = jobs
        .iter()
        .zip(times)
        .zip(stats)
        .map(|(((sweep, split, plan_s, job), t), st)| {
            let st = st.expect("repeat >= 1");
            ScalingRow {
                sweep,
                shading: job.settings.shading,
                width: job.view.width,
                height: job.view.height,
                split: *split,
                faces: st.faces,
                plan_s: *plan_s,
                time_s: median(t),
                evaluations: st.evaluations,
                vertices: st.subdivision.map(|s| s.vertices),
            }
        })
        .collect();

    println!();
    println!(
        "scaling: median of {repeat} renders per row, repeats round-robin over the rows; gouraud at the scene's tolerance {tolerance}; direct light only; plan_s = shadow plan of that scene, not in time_s; ratio = time_s / the first row of its sweep and mode"
    );
    println!(
        "  pixels: the camera's aspect at 1/4, 1/2, 1, 2 x {}x{} ({} faces); faces: every face split into 4^k coplanar pieces (split x1, x4, x16, x64) at {}x{}",
        scene.view.width,
        scene.view.height,
        scene.surfaces.len(),
        scene.view.width,
        scene.view.height
    );
    println!(
        "{:<7} {:<8} {:>9} {:>6} {:>8} {:>7} {:>8} {:>9} {:>12} {:>9} {:>9} {:>7}",
        "sweep",
        "mode",
        "size",
        "split",
        "pixels",
        "faces",
        "plan_s",
        "time_s",
        "evaluations",
        "vertices",
        "us_per_px",
        "ratio"
    );
    let mut first: Option<(&str, Shading, f64)> = None;
    for r in &rows {
        let t_first = match first {
            Some((sweep, shading, t)) if sweep == r.sweep && shading == r.shading => t,
            _ => {
                first = Some((r.sweep, r.shading, r.time_s));
                r.time_s
            }
        };
        let pixels = u64::from(r.width) * u64::from(r.height);
        println!(
            "{:<7} {:<8} {:>9} {:>6} {:>8} {:>7} {:>8.5} {:>9.5} {:>12} {:>9} {:>9.3} {:>6.2}x",
            r.sweep,
            match r.shading {
                Shading::Exact => "exact",
                Shading::Gouraud => "gouraud",
            },
            format!("{}x{}", r.width, r.height),
            format!("x{}", r.split),
            pixels,
            r.faces,
            r.plan_s,
            r.time_s,
            r.evaluations,
            r.vertices.map_or_else(|| "-".to_owned(), |v| v.to_string()),
            r.time_s * 1e6 / pixels as f64,
            r.time_s / t_first
        );
    }
}
