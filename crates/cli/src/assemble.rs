//! `scanlux assemble`: join tiles into the whole render's images.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;
use scanlux_render::assemble::assemble;
use scanlux_render::settings::Exposure;
use scanlux_render::tile::Tile;

use crate::args::{MemoryBudget, ProgressArg};
use crate::outputs::{ExtraOutputs, check_image_outputs, write_outputs};
use crate::progress::Reporter;
use scanlux_render::limits::{check_budget, frame_bytes};

#[derive(Args)]
pub(crate) struct AssembleArgs {
    /// Tile files (`scanlux render --tile I/N` or `--pixel-bounds`), in any order.
    #[arg(required = true, value_name = "TILE")]
    pub(crate) tiles: Vec<PathBuf>,
    /// Output PNG (8-bit sRGB), as `scanlux render -o` would write it.
    #[arg(short, long, value_name = "OUT.png")]
    pub(crate) output: PathBuf,
    #[command(flatten)]
    pub(crate) extra: ExtraOutputs,
    #[command(flatten)]
    pub(crate) budget: MemoryBudget,
    /// Progress display.
    #[arg(long, value_enum, default_value = "bar")]
    pub(crate) progress: ProgressArg,
}

pub(crate) fn run(args: AssembleArgs) -> Result<ExitCode> {
    let inputs: Vec<&std::path::Path> = args.tiles.iter().map(PathBuf::as_path).collect();
    check_image_outputs(
        &args.output,
        args.extra.hdr.as_deref(),
        args.extra.false_color.as_deref(),
        &inputs,
    )?;
    let budget = args.budget.bytes()?;
    let levels = args.extra.false_color_levels()?;
    let reporter = Reporter::new(
        args.progress,
        "{spinner} {msg} {bar:30} {pos}/{len} tiles [{elapsed}]",
    );
    reporter.stage("reading");
    reporter.sink().set_length(args.tiles.len() as u64);
    let mut tiles = Vec::with_capacity(args.tiles.len());
    let mut held = 0u64;
    for p in &args.tiles {
        // Each tile may take what is left of the budget, no more: a file
        // that never ends stops there.
        let tile = Tile::read(p, budget.saturating_sub(held))?;
        held += tile.bytes();
        let s = &tile.header.settings;
        check_budget(
            &format!(
                "assembling a {}x{} image from these tiles",
                s.width, s.height
            ),
            held + frame_bytes(s.width, s.height, 1),
            budget,
        )?;
        tiles.push((p.clone(), tile));
        reporter.sink().inc(1);
    }
    let assembled = assemble(&tiles)?;
    drop(tiles);
    reporter.stage("writing");
    let exposure = match assembled.settings.exposure {
        None => Exposure::Auto,
        Some(w) => Exposure::Luminance(w),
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
