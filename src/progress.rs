//! Progress on stderr for the steps that can take more than a second (ingest, fits, tables,
//! manoeuvres): an indicatif bar with what is done and left, the rate and the time to go.
//! Drawn only in a command whose context asks for them (`--quiet` not given: see
//! [`crate::session::Context`]) and when stderr is a terminal; redirected output and library
//! callers never get one. The computations report their steps here and never decide.

use std::io::IsTerminal;

/// A bar over `len` items of one step; hidden when stderr is not a terminal or quiet.
#[derive(Debug)]
pub struct Progress(indicatif::ProgressBar);

impl Progress {
    /// A bar for `len` items named `items` (`"runs"`, `"series"`) of the step `step`.
    pub fn new(step: &str, len: usize, items: &str) -> Self {
        let shown = crate::session::progress_shown() && std::io::stderr().is_terminal();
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
