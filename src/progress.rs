//! Progress on stderr for the steps that can take more than a second (ingest, fits, tables,
//! manoeuvres): an indicatif bar with what is done and left, the rate and the time to go.
//! Drawn only when stderr is a terminal and `--quiet` was not given; redirected output never
//! holds one.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};

static QUIET: AtomicBool = AtomicBool::new(false);

/// No bars for the rest of the process (`--quiet`).
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// A bar over `len` items of one step; hidden when stderr is not a terminal or quiet.
#[derive(Debug)]
pub struct Progress(indicatif::ProgressBar);

impl Progress {
    /// A bar for `len` items named `items` (`"runs"`, `"series"`) of the step `step`.
    pub fn new(step: &str, len: usize, items: &str) -> Self {
        let shown = !QUIET.load(Ordering::Relaxed) && std::io::stderr().is_terminal();
        let target = if shown {
            indicatif::ProgressDrawTarget::stderr()
        } else {
            indicatif::ProgressDrawTarget::hidden()
        };
        let bar = indicatif::ProgressBar::with_draw_target(Some(len as u64), target);
        let template =
            format!("{step} [{{bar:30}}] {{pos}}/{{len}} {items}, {{per_sec}}, {{eta}} to go");
        if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
            bar.set_style(style.progress_chars("=> "));
        }
        Progress(bar)
    }

    /// One more item done.
    pub fn tick(&self) {
        self.0.inc(1);
    }

    /// The step is over: the bar is cleared.
    pub fn finish(self) {
        self.0.finish_and_clear();
    }
}
