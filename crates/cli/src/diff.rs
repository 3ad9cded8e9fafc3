//! `scanlux diff`: RMSE, PSNR and FLIP between two images.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::Args;
use scanlux_scene::Num;

use crate::EXIT_DIFFERENT;

#[derive(Args)]
pub(crate) struct DiffArgs {
    /// Reference image.
    pub(crate) a: PathBuf,
    /// Image to compare with the reference.
    pub(crate) b: PathBuf,
    /// Per-pixel threshold on the largest channel difference for the
    /// "pixels above threshold" count (image units: [0, 1] for PNG).
    #[arg(long, default_value_t = 0.05)]
    pub(crate) threshold: f64,
    /// Exit with status 1 if the RMSE exceeds this.
    #[arg(long)]
    pub(crate) max_rmse: Option<f64>,
    /// Exit with status 1 if the mean FLIP error exceeds this.
    #[arg(long)]
    pub(crate) max_flip: Option<f64>,
    /// Write FLIP's per-pixel error as a heat map PNG.
    #[arg(long, value_name = "OUT.png")]
    pub(crate) diff: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub(crate) json: bool,
}

pub(crate) fn run(args: DiffArgs) -> Result<ExitCode> {
    if args.threshold.is_nan() || args.threshold < 0.0 {
        anyhow::bail!(
            "--threshold must be a number >= 0, not {}",
            Num(args.threshold)
        );
    }
    let (report, heat) = scanlux_render::diff::diff_files(&args.a, &args.b, args.threshold)?;
    if let Some(path) = &args.diff {
        scanlux_render::output::write_png(path, report.width, report.height, &heat)
            .with_context(|| "writing the --diff heat map")?;
    }
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        outln!("size        {}x{}", report.width, report.height);
        outln!("rmse        {}", report.rmse);
        match report.psnr_db {
            Some(p) => outln!("psnr_db     {p:.3}"),
            None => outln!("psnr_db     inf"),
        }
        outln!("max_abs     {}", report.max_abs);
        outln!(
            "above       {} pixels (threshold {})",
            report.above_threshold,
            report.threshold
        );
        outln!("flip_mean   {}", report.flip_mean);
    }
    let mut failed = Vec::new();
    if let Some(m) = args.max_rmse
        && report.rmse > m
    {
        failed.push(format!("rmse {} > --max-rmse {}", Num(report.rmse), Num(m)));
    }
    if let Some(m) = args.max_flip
        && report.flip_mean > m
    {
        failed.push(format!(
            "flip {} > --max-flip {}",
            Num(report.flip_mean),
            Num(m)
        ));
    }
    if failed.is_empty() {
        Ok(ExitCode::SUCCESS)
    } else {
        eprintln!("images differ: {}", failed.join("; "));
        Ok(ExitCode::from(EXIT_DIFFERENT))
    }
}
