//! `scanlux info`: what a scene holds.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;

#[derive(Args)]
pub(crate) struct InfoArgs {
    /// Scene file (TOML).
    pub(crate) scene: PathBuf,
    /// Print the report as JSON.
    #[arg(long)]
    pub(crate) json: bool,
}

pub(crate) fn run(args: InfoArgs) -> Result<ExitCode> {
    let loaded = scanlux_scene::Scene::load(&args.scene)?;
    let report = scanlux_scene::SceneReport::from_loaded(&loaded);
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        // The report's text ends with its own newline.
        let text = report.to_string();
        outln!("{}", text.strip_suffix('\n').unwrap_or(&text));
    }
    Ok(ExitCode::SUCCESS)
}
