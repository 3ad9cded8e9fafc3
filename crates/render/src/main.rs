//! The `scanlux` command-line tool.
//!
//! Exit status: 0 success; 1 a `diff` threshold was exceeded; 2 an error
//! (bad input, unreadable file, bad option), with one message on stderr.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};

/// Exit status for "the comparison found differences beyond the thresholds".
const EXIT_DIFFERENT: u8 = 1;
/// Exit status for errors (bad input, I/O, usage).
const EXIT_ERROR: u8 = 2;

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
    /// Compare two images (PNG with PNG, EXR/PFM with EXR/PFM).
    Diff(DiffArgs),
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
    let result = match cli.command {
        Command::Diff(a) => run_diff(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(EXIT_ERROR)
        }
    }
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
