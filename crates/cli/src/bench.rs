//! `scanlux bench`: time against error (exact as the reference, Gouraud at a
//! ladder of tolerances) and `--scaling`, printed as tables.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use scanlux_render::bench::{self, ScalingRow, Sweep};
use scanlux_render::input::SceneInput;
use scanlux_render::settings::Shading;
use scanlux_render::shading::LightField;
use scanlux_scene::Num;

use crate::args::{OnOff, interreflection_on, load_scene, override_size, set_threads};
use crate::outputs::check_png_path;

#[derive(Args)]
pub(crate) struct BenchArgs {
    /// Scene file (TOML).
    pub(crate) scene: PathBuf,
    /// Gouraud tolerances to measure, comma-separated.
    #[arg(long, default_value = "0.05,0.01,0.002", value_name = "T1,T2,...")]
    pub(crate) tolerances: String,
    /// Also draw error against time (log-log) as a PNG.
    #[arg(long, value_name = "OUT.png")]
    pub(crate) plot: Option<PathBuf>,
    /// Image width in pixels (default: the scene camera's).
    #[arg(long)]
    pub(crate) width: Option<u32>,
    /// Image height in pixels (default: the scene camera's).
    #[arg(long)]
    pub(crate) height: Option<u32>,
    /// Renders per mode; the table shows the median time.
    #[arg(long, default_value_t = 3)]
    pub(crate) repeat: u32,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub(crate) threads: Option<usize>,
    /// Also print the scaling table: time against pixels (4 image sizes) and
    /// against polygon count (every face split ×1, ×4, ×16, ×64), exact and
    /// gouraud at the scene's tolerance.
    #[arg(long)]
    pub(crate) scaling: bool,
    /// The scaling table's sweeps, comma-separated: pixels, faces, lights
    /// (a big scene's ×64 faces may not fit in memory; its lights sweep does).
    #[arg(
        long,
        requires = "scaling",
        value_delimiter = ',',
        value_parser = parse_sweep,
        default_value = "pixels,faces,lights",
        value_name = "S1,S2,..."
    )]
    pub(crate) sweeps: Vec<Sweep>,
    /// Also print the interreflection table: solve and exact render at each
    /// of --indirect-tolerances against a reference solved 4x tighter
    /// (default: the scene's `[render] interreflection`; on where it does
    /// not say and the solve takes the scene).
    #[arg(long, value_enum, value_name = "on|off")]
    pub(crate) interreflection: Option<OnOff>,
    /// Interreflection tolerances to measure, comma-separated, each in (0, 1).
    #[arg(long, default_value = "0.1,0.05,0.02", value_name = "T1,T2,...")]
    pub(crate) indirect_tolerances: String,
    /// The interreflection table's renders (not its reference, which
    /// gathers at every pixel) interpolate the indirect light within this
    /// relative error, in [0, 1) (default: the scene's
    /// `indirect_interpolation`, else 0.005).
    #[arg(long, value_name = "T")]
    pub(crate) indirect_interpolation: Option<f64>,
}

/// One `--sweeps` name ([`Sweep::name`]).
fn parse_sweep(s: &str) -> Result<Sweep, String> {
    Sweep::from_name(s.trim()).ok_or_else(|| {
        let names: Vec<&str> = Sweep::ALL.iter().map(|s| s.name()).collect();
        format!("write one of {}", names.join(", "))
    })
}

pub(crate) fn parse_tolerances(s: &str) -> Result<Vec<f64>> {
    let t: Result<Vec<f64>, _> = s.split(',').map(|t| t.trim().parse::<f64>()).collect();
    match t {
        Ok(t) if !t.is_empty() && t.iter().all(|x| *x > 0.0 && x.is_finite()) => Ok(t),
        _ => anyhow::bail!("--tolerances {s:?}: write relative tolerances > 0, e.g. `0.05,0.01`"),
    }
}

pub(crate) fn run(args: BenchArgs) -> Result<ExitCode> {
    set_threads(args.threads)?;
    let (tolerances, indirect_tolerances) = check_args(&args)?;
    let mut scene = load_scene(&args.scene)?;
    override_size(&mut scene, args.width, args.height)?;
    // Refused before any table, not after minutes of them.
    let interreflection = interreflection_on(args.interreflection, &scene)?;
    let t0 = std::time::Instant::now();
    let occluders = scanlux_render::occluders(&scene);
    let lights = bench::plan_lights(&scene, &occluders);
    let t_plan = t0.elapsed().as_secs_f64();
    print_header(&args, &scene, t_plan)?;
    let rows = bench::ladder(&scene, &lights, &tolerances, args.repeat);
    let t_exact = rows[0].time_s;
    let points = print_ladder(&rows)?;
    if let Some(p) = &args.plot {
        let opts = scanlux_plot::ErrorPlotOptions {
            reference_seconds: Some(t_exact),
            ..Default::default()
        };
        scanlux_plot::write_error_time_png(p, &points, &opts)
            .with_context(|| format!("writing {}", p.display()))?;
    }
    if args.scaling {
        let rows = bench::scaling_rows(&scene, &lights, t_plan, args.repeat, &args.sweeps)?;
        print_scaling(&scene, &rows, args.repeat)?;
    }
    if interreflection {
        let interpolation = args
            .indirect_interpolation
            .or(scene.indirect_interpolation)
            .unwrap_or(scanlux_render::settings::DEFAULT_INDIRECT_INTERPOLATION);
        let rows = bench::indirect_ladder(
            &scene,
            &occluders,
            &lights,
            &indirect_tolerances,
            interpolation,
            args.repeat,
        )?;
        print_indirect(&rows, args.repeat, interpolation)?;
    }
    match peak_resident_bytes() {
        Some(b) => eprintln!(
            "peak resident memory: {:.1} MB (VmHWM of this process, every render above)",
            b as f64 / 1e6
        ),
        None => eprintln!("peak resident memory: unknown on this system (no /proc/self/status)"),
    }
    Ok(ExitCode::SUCCESS)
}

/// Checks the options before the scene is loaded; returns the Gouraud
/// tolerances and the interreflection tolerances.
fn check_args(args: &BenchArgs) -> Result<(Vec<f64>, Vec<f64>)> {
    let tolerances = parse_tolerances(&args.tolerances)?;
    let indirect_tolerances = parse_tolerances(&args.indirect_tolerances)?;
    if let Some(t) = indirect_tolerances.iter().find(|&&t| t >= 1.0) {
        anyhow::bail!(
            "--indirect-tolerances: {} is not below 1; write tolerances in (0, 1)",
            Num(*t)
        );
    }
    if let Some(t) = args.indirect_interpolation
        && !scanlux_scene::RenderSettings::indirect_interpolation_is_valid(t)
    {
        anyhow::bail!("--indirect-interpolation must be in [0, 1), not {}", Num(t));
    }
    if args.repeat == 0 {
        anyhow::bail!("--repeat must be at least 1");
    }
    if let Some(p) = &args.plot {
        check_png_path(p, "--plot")?;
    }
    Ok((tolerances, indirect_tolerances))
}

/// Prints the scene and machine lines above the tables; `t_plan` is the
/// shadow plan's time, seconds.
fn print_header(args: &BenchArgs, scene: &SceneInput, t_plan: f64) -> Result<()> {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    outln!(
        "scene {}: {}x{}, {} faces, {} lights; median of {} renders per mode; shadow plan {:.3} s (not included)",
        args.scene.display(),
        scene.camera.width(),
        scene.camera.height(),
        scene.surfaces.len(),
        scene.lights.len(),
        args.repeat,
        t_plan
    );
    outln!(
        "machine: {} {}, {cores} cores available, --threads {}",
        std::env::consts::ARCH,
        std::env::consts::OS,
        args.threads.map_or_else(
            || format!("default ({})", rayon::current_num_threads()),
            |n| n.to_string()
        )
    );
    Ok(())
}

/// Prints the tolerance ladder's table of [`bench::ladder`] (the first row
/// is the exact reference); returns the Gouraud rows' points for `--plot`.
fn print_ladder(rows: &[bench::LadderRow]) -> Result<Vec<scanlux_plot::ErrorPoint>> {
    let t_exact = rows[0].time_s;
    outln!(
        "{:<16} {:>9} {:>9} {:>12} {:>10} {:>10} {:>8} {:>10}",
        "mode",
        "time_s",
        "vertices",
        "evaluations",
        "max_rel",
        "rms_rel",
        "speed",
        "worst_at"
    );
    let mut points = Vec::new();
    for row in rows {
        let (Some(tol), Some(err)) = (row.tolerance, &row.error) else {
            outln!(
                "{:<16} {:>9.3} {:>9} {:>12} {:>10} {:>10} {:>7.2}x {:>10}",
                "exact",
                row.time_s,
                "-",
                row.evaluations,
                "reference",
                "reference",
                1.0,
                "-"
            );
            continue;
        };
        let label = format!("gouraud {tol}");
        let worst_at = err
            .worst_pixel
            .map_or_else(|| "-".to_owned(), |(x, y)| format!("{x},{y}"));
        outln!(
            "{:<16} {:>9.3} {:>9} {:>12} {:>10.2e} {:>10.2e} {:>7.2}x {:>10}",
            label,
            row.time_s,
            row.vertices.unwrap_or(0),
            row.evaluations,
            err.max_rel,
            err.rms_rel,
            t_exact / row.time_s,
            worst_at
        );
        points.push(scanlux_plot::ErrorPoint {
            label: format!("tol {tol}"),
            seconds: row.time_s,
            max_rel_error: err.max_rel,
            rms_rel_error: err.rms_rel,
        });
    }
    outln!(
        "errors: |E - E_exact| / max(E_exact, floor) on pixels whose 3x3 neighbourhood shows one face; direct light only; worst_at = pixel (column,row) of max_rel"
    );
    Ok(points)
}

/// The process's peak resident set (bytes), from Linux's
/// `/proc/self/status` (`VmHWM: N kB`); `None` elsewhere.
fn peak_resident_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Prints the `--scaling` table of [`bench::scaling_rows`].
pub(crate) fn print_scaling(scene: &SceneInput, rows: &[ScalingRow], repeat: u32) -> Result<()> {
    let tolerance = scene.tolerance;
    outln!();
    outln!(
        "scaling: median of {repeat} renders per row, repeats round-robin over the rows; gouraud at the scene's tolerance {tolerance}; direct light only; plan_s = shadow plan of that scene, not in time_s; ratio = time_s / the first row of its sweep and mode"
    );
    outln!(
        "  pixels: the camera's aspect at 1/4, 1/2, 1, 2 x {}x{} ({} faces); faces: every face split into 4^k coplanar pieces (split x1, x4, x16, x64) at {}x{}; lights: the scene's first 1, 2, 4, ... of {} lights at {}x{}",
        scene.camera.width(),
        scene.camera.height(),
        scene.surfaces.len(),
        scene.camera.width(),
        scene.camera.height(),
        scene.lights.len(),
        scene.camera.width(),
        scene.camera.height()
    );
    outln!(
        "{:<7} {:<8} {:>9} {:>6} {:>8} {:>7} {:>6} {:>8} {:>9} {:>12} {:>9} {:>9} {:>7}",
        "sweep",
        "mode",
        "size",
        "split",
        "pixels",
        "faces",
        "lights",
        "plan_s",
        "time_s",
        "evaluations",
        "vertices",
        "us_per_px",
        "ratio"
    );
    let mut first: Option<(&str, Shading, f64)> = None;
    for r in rows {
        let t_first = match first {
            Some((sweep, shading, t)) if sweep == r.sweep && shading == r.shading => t,
            _ => {
                first = Some((r.sweep, r.shading, r.time_s));
                r.time_s
            }
        };
        let pixels = u64::from(r.width) * u64::from(r.height);
        outln!(
            "{:<7} {:<8} {:>9} {:>6} {:>8} {:>7} {:>6} {:>8.5} {:>9.5} {:>12} {:>9} {:>9.3} {:>6.2}x",
            r.sweep,
            match r.shading {
                Shading::Exact => "exact",
                Shading::Gouraud => "gouraud",
            },
            format!("{}x{}", r.width, r.height),
            format!("x{}", r.split),
            pixels,
            r.faces,
            r.lights,
            r.plan_s,
            r.time_s,
            r.evaluations,
            r.vertices.map_or_else(|| "-".to_owned(), |v| v.to_string()),
            r.time_s * 1e6 / pixels as f64,
            r.time_s / t_first
        );
    }
    Ok(())
}

/// Prints the interreflection table of [`bench::indirect_ladder`].
fn print_indirect(rows: &[bench::IndirectRow], repeat: u32, interpolation: f64) -> Result<()> {
    outln!();
    outln!(
        "interreflection: median of {repeat} solves and exact renders per tolerance; reference = solved at the tightest / {}, indirect gathered at every pixel; the other renders interpolate it within {} (--indirect-interpolation); errors of the total (direct + indirect) illuminance against the reference render, pixels whose 3x3 neighbourhood shows one face; links_per_patch and us_per_nlogn (solve microseconds per patch x log2 patches) show how the solve grows with the patch count N (constant columns down the table: N log N)",
        bench::INDIRECT_REFERENCE_FACTOR,
        Num(interpolation)
    );
    outln!(
        "{:<11} {:>9} {:>9} {:>8} {:>9} {:>8} {:>10} {:>10} {:>10} {:>15} {:>12}",
        "tolerance",
        "solve_s",
        "render_s",
        "patches",
        "links",
        "rounds",
        "est_err",
        "max_rel",
        "rms_rel",
        "links_per_patch",
        "us_per_nlogn"
    );
    for r in rows {
        let (max, rms) = match &r.error {
            Some(e) => (format!("{:.2e}", e.max_rel), format!("{:.2e}", e.rms_rel)),
            None => ("reference".to_owned(), "reference".to_owned()),
        };
        // One patch or none: log2 N is 0, nothing to normalise by.
        let n = r.stats.patches as f64;
        let per_nlogn = if n > 1.0 {
            format!("{:.3}", r.solve_s * 1e6 / (n * n.log2()))
        } else {
            "-".to_owned()
        };
        let links_per_patch = if n > 0.0 {
            format!("{:.2}", r.stats.links as f64 / n)
        } else {
            "-".to_owned()
        };
        outln!(
            "{:<11} {:>9.3} {:>9.3} {:>8} {:>9} {:>8} {:>10.2e} {:>10} {:>10} {:>15} {:>12}",
            r.tolerance,
            r.solve_s,
            r.render_s,
            r.stats.patches,
            r.stats.links,
            r.stats.rounds,
            r.stats.estimated_error,
            max,
            rms,
            links_per_patch,
            per_nlogn
        );
    }
    Ok(())
}
