//! Where the pipeline reports progress: the [`Progress`] trait. The
//! command-line tool implements it with a progress bar for people and with
//! `progress stage=… done=… total=…` lines for farm managers; [`Quiet`]
//! reports nothing (tests, benches, library users).
//!
//! Stage names are single words (`loading`, `shadows`, `subdividing`,
//! `rasterising`, `shading`, `writing`, `reading`, `done`).

/// Where the pipeline reports progress.
pub trait Progress: Sync {
    /// A stage begins.
    fn set_message(&self, stage: &'static str);
    /// The current stage has `total` steps.
    fn set_length(&self, total: u64);
    /// `n` more steps are done.
    fn inc(&self, n: u64);
}

/// Reports nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl Progress for Quiet {
    fn set_message(&self, _stage: &'static str) {}
    fn set_length(&self, _total: u64) {}
    fn inc(&self, _n: u64) {}
}
