//! The `scanlux` command-line tool.
//!
//! Exit status (one message on stderr for every error):
//! - 0 success;
//! - 1 a `diff` threshold was exceeded;
//! - 2 bad input: a scene, option, probe file or tile that is invalid or
//!   unreadable, an output in a directory that does not exist, tiles that do
//!   not make one image — found before any output is written;
//! - 3 a failed render: the input was accepted but writing an output failed
//!   (disk full, permissions, the path taken by a directory). Nothing
//!   partial is left, and of several outputs none is replaced unless all
//!   were written;
//! - 4 an internal failure (a panic: a bug to report). Deterministic, so
//!   not worth retrying.
//!
//! Farm managers can retry 3 and should not retry 2 or 4. See docs/farm.md for
//! tiles (`render --tile`, `assemble`) and `--progress=lines`.
//!
//! The engine is the `scanlux-render` library; this crate holds only the
//! command line: one module per command (options, checks, orchestration,
//! printing) and the pieces they share ([`args`], [`outputs`], [`progress`]).

/// `println!` that returns an error when standard output is closed
/// instead of panicking ([`stdout::line()`]); for functions returning
/// `anyhow::Result`.
macro_rules! outln {
    () => {
        $crate::stdout::line(format_args!(""))?
    };
    ($($arg:tt)*) => {
        $crate::stdout::line(format_args!($($arg)*))?
    };
}

mod args;
mod assemble;
mod bench;
mod curve;
mod diff;
mod illuminance;
mod info;
mod outputs;
mod progress;
mod render;
mod stdout;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::assemble::AssembleArgs;
use crate::bench::BenchArgs;
use crate::curve::CurveArgs;
use crate::diff::DiffArgs;
use crate::illuminance::IlluminanceArgs;
use crate::info::InfoArgs;
use crate::outputs::Failed;
use crate::render::RenderArgs;

/// Exit status for "the comparison found differences beyond the thresholds".
pub(crate) const EXIT_DIFFERENT: u8 = 1;
/// Exit status for bad input (scene, options, tiles; usage).
pub(crate) const EXIT_ERROR: u8 = 2;
/// Exit status for a failed render (writing an output failed; internal error).
pub(crate) const EXIT_FAILED: u8 = 3;
/// Exit status for an internal failure (a panic): a bug, deterministic, so
/// farm managers must not retry it the way they retry [`EXIT_FAILED`].
const EXIT_BUG: u8 = 4;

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
        Command::Render(a) => render::run(a),
        Command::Illuminance(a) => illuminance::run(a),
        Command::Diff(a) => diff::run(a),
        Command::Info(a) => info::run(a),
        Command::Curve(a) => curve::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Assemble(a) => assemble::run(a),
    });
    match std::panic::catch_unwind(run) {
        Ok(Ok(code)) => code,
        // `scanlux … | head`: the reader has what it wanted.
        Ok(Err(e)) if stdout::is_closed_pipe(&e) => ExitCode::SUCCESS,
        Ok(Err(e)) => {
            eprintln!("error: {}", one_line(&e));
            let failed = e.chain().any(|c| c.is::<Failed>());
            ExitCode::from(if failed { EXIT_FAILED } else { EXIT_ERROR })
        }
        Err(_) => {
            // The panic hook has printed the message and location.
            eprintln!(
                "error: internal failure (a bug in scanlux; please report it with the input; retrying will not help)"
            );
            ExitCode::from(EXIT_BUG)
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
