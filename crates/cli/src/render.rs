//! `scanlux render`: a scene to images, or to a tile for `assemble`.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use scanlux_geom::DVec3;
use scanlux_render::frame::Frame;
use scanlux_render::input::SceneInput;
use scanlux_render::interreflection;
use scanlux_render::pipeline::{Job, render_window};
use scanlux_render::settings::{Exposure, Settings, Shading};
use scanlux_render::shading::{Indirect, LightField, normal_toward};
use scanlux_render::shadows::ShadowedLights;
use scanlux_render::tile::{Tile, TileCamera, TileSettings};
use scanlux_render::window::{PixelBounds, TileIndex};
use scanlux_scene::{Num, RenderSettings};
use scanlux_visibility::Occluders;

use crate::args::{
    InterreflectionArgs, MemoryBudget, ProgressArg, ShadingArg, override_size, parse_exposure,
    set_threads,
};
use crate::outputs::{
    ExtraOutputs, Isolux, check_distinct, check_image_outputs, check_output_dir, check_tile_path,
    failed, write_outputs,
};
use crate::progress::Reporter;
use scanlux_render::limits::{check_budget, frame_bytes};

mod stats;

pub(crate) use stats::print_solve_stats;
use stats::report;

#[derive(Args)]
pub(crate) struct RenderArgs {
    /// Scene file (TOML).
    pub(crate) scene: PathBuf,
    /// Output PNG (8-bit sRGB).
    #[arg(short, long, value_name = "OUT.png")]
    pub(crate) output: PathBuf,
    /// Shading mode (default: the scene's).
    #[arg(long)]
    pub(crate) shading: Option<ShadingArg>,
    /// Relative illuminance error Gouraud refinement aims for (default: the scene's).
    #[arg(long)]
    pub(crate) tolerance: Option<f64>,
    /// `auto`, or the luminance in cd/m² that maps to white (default: the scene's).
    #[arg(long)]
    pub(crate) exposure: Option<String>,
    /// Ambient illuminance in lux added everywhere (default: the scene's
    /// `ambient` for direct light only; 0 with interreflection, which the
    /// ambient term stands in for).
    #[arg(long)]
    pub(crate) ambient: Option<f64>,
    /// Image width in pixels (default: the scene camera's).
    #[arg(long)]
    pub(crate) width: Option<u32>,
    /// Image height in pixels (default: the scene camera's).
    #[arg(long)]
    pub(crate) height: Option<u32>,
    /// Anti-aliasing: N×N samples per pixel, box filter (1 = off).
    #[arg(long, default_value_t = 1)]
    pub(crate) samples: u32,
    #[command(flatten)]
    pub(crate) budget: MemoryBudget,
    #[command(flatten)]
    pub(crate) extra: ExtraOutputs,
    /// Ignore occlusion (no shadows of the lights; the interreflection's
    /// own visibility between surfaces stays exact).
    #[arg(long)]
    pub(crate) no_shadows: bool,
    /// Evaluate every light at every point: no light is left out, even where
    /// its bound says it cannot add more than the shading's budget (exact
    /// mode 1e-10 of the local total; Gouraud's exactly shaded pixels a
    /// tenth of the tolerance).
    #[arg(long)]
    pub(crate) no_light_skip: bool,
    #[command(flatten)]
    pub(crate) interreflection: InterreflectionArgs,
    /// With interreflection: pixels interpolate the indirect light
    /// between gathered ones where it agrees with test gathers within this
    /// relative error of the local total, in [0, 1); 0 gathers at every
    /// pixel (default: the scene's `indirect_interpolation`, else 0.005).
    #[arg(long, value_name = "T")]
    pub(crate) indirect_interpolation: Option<f64>,
    /// Print what the render did (faces, vertices, evaluations, times) to stderr.
    #[arg(long)]
    pub(crate) stats: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub(crate) threads: Option<usize>,
    /// Render only band I (from 0) of N horizontal bands of rows into a tile
    /// file (-o NAME.tile); join the tiles with `scanlux assemble`.
    #[arg(long, value_name = "I/N", conflicts_with_all = ["tiles", "pixel_bounds"])]
    pub(crate) tile: Option<String>,
    /// Render one of N bands, its index taken from --tile-index-from-env.
    #[arg(
        long,
        value_name = "N",
        requires = "tile_index_from_env",
        conflicts_with = "pixel_bounds"
    )]
    pub(crate) tiles: Option<u32>,
    /// The environment variable holding the tile index, e.g.
    /// SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX (needs --tiles N).
    #[arg(long, value_name = "VAR", requires = "tiles")]
    pub(crate) tile_index_from_env: Option<String>,
    /// The variable's value for tile 0 (1 for a Slurm `--array=1-N`).
    #[arg(
        long,
        value_name = "B",
        default_value_t = 0,
        requires = "tile_index_from_env"
    )]
    pub(crate) tile_index_base: u32,
    /// Render only output pixels x0 <= x < x1, y0 <= y < y1 into a tile file.
    #[arg(long, value_name = "x0,x1,y0,y1")]
    pub(crate) pixel_bounds: Option<String>,
    /// Progress display.
    #[arg(long, value_enum, default_value = "bar")]
    pub(crate) progress: ProgressArg,
}

/// The tile `--tiles N --tile-index-from-env VAR` asks for.
pub(crate) fn index_from_env(var: &str, base: u32, count: u32, height: u32) -> Result<TileIndex> {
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
pub(crate) fn tile_window(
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

/// A render's inputs once every option is checked: the scene (camera
/// resized), what it is rendered with, and which pixels.
struct Validated {
    scene: SceneInput,
    exposure: Exposure,
    settings: Settings,
    /// The pixel window and tile index of a tile or `--pixel-bounds` render.
    window: Option<(PixelBounds, Option<TileIndex>)>,
    /// The pixels rendered (the window, or the whole image).
    bounds: PixelBounds,
    /// The scene files' hash, for a tile's header.
    scene_hash: Option<String>,
    /// The solve's tolerance (`Some(None)`: the solver's default), or
    /// `None` without interreflection.
    indirect_tolerance: Option<Option<f64>>,
}

/// Shadows and interreflection for a [`Validated`] render (the occluders
/// they borrow are built first, by [`occluders`]).
struct Planned<'a> {
    shadowed: Option<ShadowedLights<'a>>,
    solution: Option<interreflection::Solution<'a>>,
    t_plan: std::time::Duration,
    t_solve: std::time::Duration,
}

pub(crate) fn run(args: RenderArgs) -> Result<ExitCode> {
    set_threads(args.threads)?;
    let reporter = Reporter::new(
        args.progress,
        "{spinner} {msg} {bar:30} {pos}/{len} rows [{elapsed}]",
    );
    let (v, levels) = validate(&args, &reporter)?;
    reporter.stage("shadows");
    let t0 = std::time::Instant::now();
    let (occluders, solve_occluders) = occluders(&args, &v);
    let planned = plan(&v, &occluders, &solve_occluders, t0, &reporter)?;
    let job = Job {
        surfaces: &v.scene.surfaces,
        emitters: &v.scene.emitters,
        lights: match &planned.shadowed {
            Some(s) => s,
            None => &v.scene.lights,
        },
        indirect: planned.solution.as_ref().map(|s| s as &dyn Indirect),
        camera: v.scene.camera,
        settings: v.settings,
    };
    let (frame, stats) = render_window(&job, v.bounds, reporter.sink());
    let t_render = t0.elapsed();
    reporter.stage("writing");
    let white = write(&args, &v, frame, levels)?;
    reporter.finish();
    if args.stats {
        report(&v, &planned, &stats, white, t_render);
    }
    Ok(ExitCode::SUCCESS)
}

/// Checks every option before the (possibly long) render, loads the scene
/// and applies the options over its settings; also returns the isolux
/// levels of `--false-color`.
fn validate(args: &RenderArgs, reporter: &Reporter) -> Result<(Validated, Option<Isolux>)> {
    check_outputs(args)?;
    if args.samples == 0 || args.samples > 16 {
        anyhow::bail!("--samples must be between 1 and 16, not {}", args.samples);
    }
    let levels = args.extra.false_color_levels()?;
    reporter.stage("loading");
    let (mut scene, files) = scanlux_render::load_scene_and_files(&args.scene)?;
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    let exposure = match &args.exposure {
        Some(s) => parse_exposure(s)?,
        None => scene.exposure,
    };
    let tolerance = render_tolerance(args, &scene)?;
    let indirect_tolerance = args.interreflection.resolve(&scene)?;
    // The scene's ambient stands in for the bounced light: it is added to
    // direct-only runs, not on top of interreflection; `--ambient` is added
    // in either case.
    let ambient = args.ambient.unwrap_or(match indirect_tolerance {
        Some(_) => 0.0,
        None => scene.ambient,
    });
    if !(ambient >= 0.0 && ambient.is_finite()) {
        anyhow::bail!(
            "--ambient must be a finite number >= 0, not {}",
            Num(ambient)
        );
    }
    override_size(&mut scene, args.width, args.height)?;
    let (width, height) = (scene.camera.width(), scene.camera.height());
    let window = tile_window(args, width, height)?;
    let bounds = window.map_or(PixelBounds::full(width, height), |(b, _)| b);
    check_frame_budget(args, bounds)?;
    let shading = match args.shading {
        Some(ShadingArg::Gouraud) => Shading::Gouraud,
        Some(ShadingArg::Exact) => Shading::Exact,
        None => scene.shading,
    };
    let scene_hash = match window {
        Some(_) => Some(scanlux_render::tile::scene_sha256(&files, &scene)?),
        None => None,
    };
    if let Some(t) = args.indirect_interpolation
        && !RenderSettings::indirect_interpolation_is_valid(t)
    {
        anyhow::bail!("--indirect-interpolation must be in [0, 1), not {}", Num(t));
    }
    let indirect_interpolation = args
        .indirect_interpolation
        .or(scene.indirect_interpolation)
        .unwrap_or(scanlux_render::settings::DEFAULT_INDIRECT_INTERPOLATION);
    let v = Validated {
        settings: Settings {
            shading,
            tolerance,
            ambient,
            samples: args.samples,
            light_skip: !args.no_light_skip,
            indirect_interpolation,
        },
        scene,
        exposure,
        window,
        bounds,
        scene_hash,
        indirect_tolerance,
    };
    Ok((v, levels))
}

/// Checks the output paths: a tile file for a tiled render (which writes
/// no `--hdr` or `--false-color`), else the images; none may be the scene.
fn check_outputs(args: &RenderArgs) -> Result<()> {
    let tiled = args.tile.is_some() || args.tiles.is_some() || args.pixel_bounds.is_some();
    if tiled {
        check_tile_path(&args.output)?;
        check_output_dir(&args.output, "-o")?;
        check_distinct(&[("-o", &args.output)], &[&args.scene])?;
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
            &[&args.scene],
        )?;
    }
    Ok(())
}

/// The tolerance to render with: `--tolerance`, else the scene's. The
/// scene's was checked at load by the same rule
/// ([`RenderSettings::tolerance_is_valid`]); only the option is new here.
fn render_tolerance(args: &RenderArgs, scene: &SceneInput) -> Result<f64> {
    match args.tolerance {
        Some(t) if !RenderSettings::tolerance_is_valid(t) => {
            anyhow::bail!("--tolerance must be in (0, 1), not {}", Num(t))
        }
        Some(t) => Ok(t),
        None => Ok(scene.tolerance),
    }
}

/// Refuses a render whose frame of `bounds` pixels × `--samples`² would
/// exceed `--memory-budget`.
fn check_frame_budget(args: &RenderArgs, bounds: PixelBounds) -> Result<()> {
    check_budget(
        &format!(
            "rendering {}x{} pixels with {}x{} samples each",
            bounds.width(),
            bounds.height(),
            args.samples,
            args.samples
        ),
        frame_bytes(bounds.width(), bounds.height(), args.samples),
        args.budget.bytes()?,
    )?;
    Ok(())
}

/// The occluders of the camera's shadow plan (none with `--no-shadows`),
/// and the solve's own when interreflection is on without shadows.
fn occluders(args: &RenderArgs, v: &Validated) -> (Option<Occluders>, Option<Occluders>) {
    let occluders = (!args.no_shadows).then(|| scanlux_render::occluders(&v.scene));
    // The solve sees both sides of every surface: its direct light is not
    // planned for the camera's side.
    let solve = match (&occluders, v.indirect_tolerance) {
        (None, Some(_)) => Some(scanlux_render::occluders(&v.scene)),
        _ => None,
    };
    (occluders, solve)
}

/// The camera's shadow plan and the interreflection solve; `t0` is when the
/// occluders' construction began (the plan's time counts it).
fn plan<'a>(
    v: &'a Validated,
    occluders: &'a Option<Occluders>,
    solve_occluders: &'a Option<Occluders>,
    t0: std::time::Instant,
    reporter: &Reporter,
) -> Result<Planned<'a>> {
    let scene = &v.scene;
    let normals: Vec<DVec3> = scene
        .surfaces
        .iter()
        .map(|s| normal_toward(s, scene.camera.eye()))
        .collect();
    let shadowed = occluders
        .as_ref()
        .map(|o| ShadowedLights::planned(&scene.lights, o, &normals));
    let t_plan = t0.elapsed();
    let t_solve0 = std::time::Instant::now();
    let solution = match v.indirect_tolerance {
        Some(tol) => {
            let o = occluders
                .as_ref()
                .or(solve_occluders.as_ref())
                .expect("built by `occluders`");
            let unplanned = occluders
                .as_ref()
                .map(|o| ShadowedLights::unplanned(&scene.lights, o));
            let direct: &dyn LightField = match &unplanned {
                Some(s) => s,
                None => &scene.lights,
            };
            Some(interreflection::solve(
                &scene.surfaces,
                o,
                direct,
                tol,
                reporter.sink(),
            )?)
        }
        None => None,
    };
    Ok(Planned {
        shadowed,
        solution,
        t_plan,
        t_solve: t_solve0.elapsed(),
    })
}

/// Writes the tile, or the images (PNG and the extra outputs); returns the
/// white level of the images (`None` for a tile: `assemble` decides it).
fn write(
    args: &RenderArgs,
    v: &Validated,
    frame: Frame,
    levels: Option<Isolux>,
) -> Result<Option<f64>> {
    let n_surf = v.scene.surfaces.len() as u32;
    let s = &v.settings;
    Ok(match (v.window, &v.scene_hash) {
        (Some((bounds, index)), Some(hash)) => {
            let c = v.scene.camera;
            let tile_settings = TileSettings {
                scanlux: env!("CARGO_PKG_VERSION").into(),
                shading: s.shading,
                tolerance: s.tolerance,
                ambient: s.ambient,
                samples: s.samples,
                exposure: match v.exposure {
                    Exposure::Auto => None,
                    Exposure::Luminance(w) => Some(w),
                },
                width: c.width(),
                height: c.height(),
                no_shadows: args.no_shadows,
                light_skip: s.light_skip,
                interreflection: v
                    .indirect_tolerance
                    .map(|t| t.unwrap_or(interreflection::Settings::default().tolerance)),
                indirect_interpolation: if v.indirect_tolerance.is_some() {
                    s.indirect_interpolation
                } else {
                    0.0
                },
                camera: TileCamera {
                    eye: c.eye().to_array(),
                    forward: c.forward().to_array(),
                    right: c.right().to_array(),
                    up: c.up().to_array(),
                    tan_half_fov: c.tan_half_fov(),
                },
            };
            Tile::new(bounds, index, n_surf, hash.clone(), tile_settings, frame)
                .write(&args.output)
                .map_err(failed)?;
            None
        }
        _ => Some(write_outputs(
            &frame,
            v.exposure,
            n_surf,
            &args.output,
            args.extra.hdr.as_deref(),
            args.extra.false_color_out(levels),
        )?),
    })
}
