//! Progress reports: the indicatif bar for people, or lines for farm managers.
//!
//! [`ProgressLines`] writes one line per step to stderr, in the form
//!
//! ```text
//! progress stage=<name>
//! progress stage=<name> done=<n> total=<n>
//! ```
//!
//! the first when a stage begins, the second as a counted stage (rows being
//! shaded) advances, at most once per whole percent. Stage names are single
//! words (`loading`, `shadows`, `subdividing`, `rasterising`, `shading`,
//! `writing`, `reading`, `done`).

use std::sync::Mutex;

use indicatif::ProgressBar;

/// Where the pipeline reports progress. `&ProgressBar` coerces to
/// `&dyn Progress`.
pub trait Progress: Sync {
    /// A stage begins.
    fn set_message(&self, stage: &'static str);
    /// The current stage has `total` steps.
    fn set_length(&self, total: u64);
    /// `n` more steps are done.
    fn inc(&self, n: u64);
}

impl Progress for ProgressBar {
    fn set_message(&self, stage: &'static str) {
        ProgressBar::set_message(self, stage);
    }
    fn set_length(&self, total: u64) {
        ProgressBar::set_length(self, total);
    }
    fn inc(&self, n: u64) {
        ProgressBar::inc(self, n);
    }
}

/// Machine-readable progress lines on stderr (module docs).
#[derive(Debug, Default)]
pub struct ProgressLines {
    state: Mutex<LineState>,
}

#[derive(Debug, Default)]
struct LineState {
    stage: &'static str,
    done: u64,
    total: u64,
    /// The last whole percent reported.
    percent: Option<u64>,
}

impl ProgressLines {
    /// A reporter that has printed nothing yet.
    pub fn new() -> Self {
        Self::default()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, LineState> {
        // A panic while printing leaves plain counters behind: keep going.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }
}

impl Progress for ProgressLines {
    fn set_message(&self, stage: &'static str) {
        let mut s = self.lock();
        *s = LineState {
            stage,
            ..LineState::default()
        };
        eprintln!("progress stage={stage}");
    }
    fn set_length(&self, total: u64) {
        let mut s = self.lock();
        s.total = total;
        s.done = 0;
        s.percent = None;
    }
    fn inc(&self, n: u64) {
        let mut s = self.lock();
        s.done += n;
        let percent = (s.done * 100).checked_div(s.total).unwrap_or(100);
        if s.percent != Some(percent) || s.done == s.total {
            s.percent = Some(percent);
            eprintln!(
                "progress stage={} done={} total={}",
                s.stage, s.done, s.total
            );
        }
    }
}
