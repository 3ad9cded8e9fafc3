//! Progress on stderr, as `--progress` asks: the indicatif bar for people,
//! or lines for farm managers. [`ProgressLines`] writes one line per step,
//! in the form
//!
//! ```text
//! progress stage=<name>
//! progress stage=<name> done=<n> total=<n>
//! ```
//!
//! the first when a stage begins, the second as a counted stage (rows being
//! shaded) advances, at most once per whole percent. Stage names are single
//! words (`loading`, `shadows`, `interreflection`, `gathering`,
//! `subdividing`, `rasterising`, `shading`, `writing`, `reading`, `done`).

use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressStyle};
use scanlux_render::progress::Progress;

use crate::args::ProgressArg;

/// The indicatif bar as a [`Progress`] sink.
pub(crate) struct Bar(ProgressBar);

impl Progress for Bar {
    fn set_message(&self, stage: &'static str) {
        self.0.set_message(stage);
    }
    fn set_length(&self, total: u64) {
        self.0.set_length(total);
    }
    fn inc(&self, n: u64) {
        self.0.inc(n);
    }
}

/// The progress bar or progress lines, as `--progress` asks.
pub(crate) enum Reporter {
    Bar(Bar),
    Lines(ProgressLines),
}

impl Reporter {
    pub(crate) fn new(mode: ProgressArg, template: &str) -> Self {
        match mode {
            ProgressArg::Bar => {
                let bar = ProgressBar::new(0);
                bar.set_style(ProgressStyle::with_template(template).expect("static template"));
                Reporter::Bar(Bar(bar))
            }
            ProgressArg::Lines => Reporter::Lines(ProgressLines::new()),
        }
    }
    pub(crate) fn sink(&self) -> &dyn Progress {
        match self {
            Reporter::Bar(b) => b,
            Reporter::Lines(l) => l,
        }
    }
    pub(crate) fn stage(&self, name: &'static str) {
        self.sink().set_message(name);
    }
    pub(crate) fn finish(&self) {
        match self {
            Reporter::Bar(b) => b.0.finish_and_clear(),
            Reporter::Lines(l) => l.set_message("done"),
        }
    }
}

/// Machine-readable progress lines on stderr (module docs).
#[derive(Debug, Default)]
pub(crate) struct ProgressLines {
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
    pub(crate) fn new() -> Self {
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
