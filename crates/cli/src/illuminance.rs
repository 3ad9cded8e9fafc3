//! `scanlux illuminance`: exact lux at probe points or on a grid.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use scanlux_render::input::SceneInput;
use scanlux_render::interreflection;
use scanlux_render::probes::{
    Grid, GridSummary, Probe, evaluate, read_probes, summarize, totals, write_csv,
};
use scanlux_render::shading::LightField;
use scanlux_render::shadows::ShadowedLights;
use scanlux_scene::Num;
use scanlux_visibility::Occluders;

use crate::args::{
    InterreflectionArgs, MemoryBudget, OnOff, ProgressArg, load_scene, parse_vec3, set_threads,
};
use crate::progress::Reporter;
use crate::render::print_solve_stats;
use scanlux_render::limits::{check_budget, probe_bytes};

#[derive(Args)]
pub(crate) struct IlluminanceArgs {
    /// Scene file (TOML).
    pub(crate) scene: PathBuf,
    /// Probe CSV with the header `x,y,z,nx,ny,nz`.
    #[arg(long, value_name = "PROBES.csv", conflicts_with = "grid")]
    pub(crate) points: Option<PathBuf>,
    /// Probe a rectangular grid instead (see --origin, --edge-u, --edge-v, --counts/--spacing).
    #[arg(long, requires_all = ["origin", "edge_u", "edge_v"])]
    pub(crate) grid: bool,
    /// Grid corner `X,Y,Z` (metres).
    #[arg(long, value_name = "X,Y,Z")]
    pub(crate) origin: Option<String>,
    /// First grid edge vector `X,Y,Z` (metres).
    #[arg(long, value_name = "X,Y,Z")]
    pub(crate) edge_u: Option<String>,
    /// Second grid edge vector `X,Y,Z` (metres).
    #[arg(long, value_name = "X,Y,Z")]
    pub(crate) edge_v: Option<String>,
    /// Grid cells along each edge `NU,NV`.
    #[arg(long, value_name = "NU,NV")]
    pub(crate) counts: Option<String>,
    /// Grid spacing in metres (instead of --counts).
    #[arg(long, value_name = "METRES")]
    pub(crate) spacing: Option<f64>,
    /// Probe normal `X,Y,Z` (default: up, +y, for a horizontal grid;
    /// edge-u × edge-v otherwise).
    #[arg(long, value_name = "X,Y,Z")]
    pub(crate) normal: Option<String>,
    /// Add one column per light (`light0`, `light1`, … in definition order)
    /// and, with interreflection, an `indirect` column.
    #[arg(long)]
    pub(crate) per_light: bool,
    /// Ignore occlusion (no shadows of the lights; the interreflection's
    /// own visibility between surfaces stays exact).
    #[arg(long)]
    pub(crate) no_shadows: bool,
    #[command(flatten)]
    pub(crate) interreflection: InterreflectionArgs,
    /// Direct light only, whatever the scene says (same as
    /// `--interreflection off`).
    #[arg(long, conflicts_with_all = ["interreflection", "indirect_tolerance"])]
    pub(crate) direct_only: bool,
    /// Print the interreflection solve's statistics on stderr.
    #[arg(long)]
    pub(crate) stats: bool,
    /// Progress display (shown while the interreflection is solved).
    #[arg(long, value_enum, default_value = "bar")]
    pub(crate) progress: ProgressArg,
    /// With --grid: print only the summary, as JSON.
    #[arg(long)]
    pub(crate) json: bool,
    #[command(flatten)]
    pub(crate) budget: MemoryBudget,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub(crate) threads: Option<usize>,
}

pub(crate) fn run(args: IlluminanceArgs) -> Result<ExitCode> {
    set_threads(args.threads)?;
    let (grid, probes) = if args.grid {
        (Some(grid(&args)?), Vec::new())
    } else {
        let Some(path) = &args.points else {
            anyhow::bail!("give --points PROBES.csv or --grid");
        };
        (None, read_probes(path)?)
    };
    let scene = load_scene(&args.scene)?;
    let count = grid.as_ref().map_or(probes.len() as u64, Grid::probe_count);
    check_budget(
        &format!("{count} probes of {} lights", scene.lights.len()),
        probe_bytes(count, scene.lights.len()),
        args.budget.bytes()?,
    )?;
    let probes = match &grid {
        Some(g) => g.probes(),
        None => probes,
    };
    let occluders = (!args.no_shadows).then(|| scanlux_render::occluders(&scene));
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
    let mut ir = args.interreflection;
    if args.direct_only {
        ir.interreflection = Some(OnOff::Off);
    }
    let indirect = match ir.resolve(&scene)? {
        Some(tolerance) => {
            let o = occluders.as_ref();
            Some(solve_indirect(
                &scene, o, lights, tolerance, &probes, &args,
            )?)
        }
        None => {
            if args.stats {
                eprintln!("indirect    off (direct light only)");
            }
            None
        }
    };
    let lux = totals(&values, indirect.as_deref());
    warn_if_all_dark(&scene, &lux, grid.as_ref());
    // A grid gets its summary: alone as JSON with --json, else after the CSV.
    let summary = grid.is_some().then(|| summarize(&lux));
    write_results(
        &args,
        &probes,
        &values,
        indirect.as_deref(),
        summary.as_ref(),
    )?;
    Ok(ExitCode::SUCCESS)
}

/// The `--grid` of probes: corner, edges (metres), `--counts` or
/// `--spacing`, and `--normal`.
fn grid(args: &IlluminanceArgs) -> Result<Grid> {
    let counts = args.counts.as_deref().map(parse_counts).transpose()?;
    let normal = args
        .normal
        .as_deref()
        .map(|s| parse_vec3(s, "--normal"))
        .transpose()?;
    Ok(Grid::new(
        parse_vec3(args.origin.as_deref().unwrap_or_default(), "--origin")?,
        parse_vec3(args.edge_u.as_deref().unwrap_or_default(), "--edge-u")?,
        parse_vec3(args.edge_v.as_deref().unwrap_or_default(), "--edge-v")?,
        counts,
        args.spacing,
        normal,
    )?)
}

/// `--counts NU,NV`: grid cells along each edge.
fn parse_counts(c: &str) -> Result<(u32, u32)> {
    let v: Vec<u32> = c
        .split(',')
        .map(|t| t.trim().parse::<u32>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow::anyhow!("--counts {c:?}: write `NU,NV`"))?;
    if v.len() != 2 {
        anyhow::bail!("--counts {c:?}: write `NU,NV`");
    }
    Ok((v[0], v[1]))
}

/// The indirect illuminance at `probes`, lux: the interreflection solved
/// at `tolerance` with `lights` as its direct light (unplanned: both sides
/// of every surface; unshadowed with --no-shadows, as in `render`) and its
/// own exact visibility between surfaces (`occluders`, built here when
/// shadows are off), then gathered; progress and --stats on stderr.
fn solve_indirect(
    scene: &SceneInput,
    occluders: Option<&Occluders>,
    lights: &dyn LightField,
    tolerance: Option<f64>,
    probes: &[Probe],
    args: &IlluminanceArgs,
) -> Result<Vec<f64>> {
    let reporter = Reporter::new(
        args.progress,
        "{spinner} {msg} {bar:30} {pos}/{len} rounds [{elapsed}]",
    );
    let t0 = std::time::Instant::now();
    let built = occluders
        .is_none()
        .then(|| scanlux_render::occluders(scene));
    let o = occluders
        .or(built.as_ref())
        .expect("one of the two is built");
    let solution = interreflection::solve(&scene.surfaces, o, lights, tolerance, reporter.sink())?;
    let t_solve = t0.elapsed();
    reporter.stage("gathering");
    let indirect = interreflection::probe_indirect(&solution, probes);
    reporter.finish();
    if args.stats {
        print_solve_stats(solution.stats(), t_solve.as_secs_f64());
        eprintln!(
            "indirect    gathered at {} probes in {:.3} s",
            probes.len(),
            (t0.elapsed() - t_solve).as_secs_f64()
        );
    }
    Ok(indirect)
}

/// Warns on stderr when every probe reads 0 lux (`lux`) in a scene with
/// lights, naming the grid's normal.
fn warn_if_all_dark(scene: &SceneInput, lux: &[f64], grid: Option<&Grid>) {
    if !scene.lights.is_empty() && lux.iter().all(|&e| e == 0.0) {
        eprintln!(
            "warning: every probe reads 0 lux: no light reaches the side their normal faces; check --normal{}",
            grid.map_or_else(String::new, |g| {
                let n = g.normal();
                format!(
                    " (the grid's probes face {},{},{})",
                    Num(n.x),
                    Num(n.y),
                    Num(n.z)
                )
            })
        );
    }
}

/// Writes the results on stdout: a grid's `summary` alone as JSON with
/// --json, else the CSV of `probes` with their direct `values` and
/// `indirect` lux (per light with --per-light), then the summary line.
fn write_results(
    args: &IlluminanceArgs,
    probes: &[Probe],
    values: &[Vec<f64>],
    indirect: Option<&[f64]>,
    summary: Option<&GridSummary>,
) -> Result<()> {
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    match summary {
        Some(s) if args.json => writeln!(out, "{}", serde_json::to_string_pretty(s)?)?,
        _ => {
            write_csv(&mut out, probes, values, indirect, args.per_light)?;
            if let Some(s) = summary {
                writeln!(
                    out,
                    "# points={} Emin={} Eavg={} Emax={} U0={}",
                    s.points, s.e_min, s.e_avg, s.e_max, s.u0
                )?;
            }
        }
    }
    out.flush()?;
    Ok(())
}
