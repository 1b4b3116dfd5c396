//! `hydrofit refit`: a new batch fitted together with a previous coefficient file's points;
//! the file, its fit report, what the merge did, and the diff against the previous file.

use super::layout::Layout;
use crate::batch::config::ReplacePolicy;
use crate::refit::{refit, RefitOptions};
use std::path::PathBuf;

/// `--replace`: what a repeat of a previous case does.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum ReplaceArg {
    /// A repeat that agrees is fitted beside the previous point; one that disagrees is an
    /// error.
    Never,
    /// Every repeat replaces the previous point of its case.
    Newer,
}

/// Arguments of `hydrofit refit`.
#[derive(Debug, Clone, clap::Args)]
pub struct RefitArgs {
    /// The new batch folder (cases.csv and its runs; batch.toml's settings are the fit's).
    pub new_batch: PathBuf,
    /// The coefficient file to refit from (its points are fitted again beside the new runs).
    #[arg(long)]
    pub previous: PathBuf,
    /// Output coefficient file (default: coefficients/<new batch>.json).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// What a repeat of a previous case does (default: batch.toml's [refit] replace, else
    /// never).
    #[arg(long, value_enum)]
    pub replace: Option<ReplaceArg>,
    /// Fit every set again, also those whose points the new batch did not change (default:
    /// they are copied from the previous file as they were).
    #[arg(long)]
    pub refit_all: bool,
    /// Folder for the Markdown fit report (default: beside the output file when `-o` is
    /// given, else reports/<new batch>).
    #[arg(long)]
    pub report_dir: Option<PathBuf>,
    /// Write the fit-quality plots and the diff's PNG into this folder.
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Family-wise level of the diff's flags.
    #[arg(long, default_value_t = 0.05, value_parser = super::values::probability)]
    pub alpha: f64,
}

impl RefitArgs {
    /// Refit, write the file and report, print the merge and the diff.
    pub fn run(self) -> crate::Result<()> {
        let layout = Layout::default();
        let coef = self
            .output
            .clone()
            .unwrap_or_else(|| layout.coefficient_file(&self.new_batch));
        let report = super::pipeline::report_path(
            self.report_dir.as_deref(),
            self.output.as_deref(),
            layout.batch_reports(&self.new_batch),
        );
        let opts = RefitOptions {
            replace: self.replace.map(|r| match r {
                ReplaceArg::Never => ReplacePolicy::Never,
                ReplaceArg::Newer => ReplacePolicy::Newer,
            }),
            refit_all: self.refit_all,
        };
        let r = refit(&self.new_batch, &self.previous, &opts)?;
        super::pipeline::write_fit(
            &r.batch,
            &r.file,
            &r.summary,
            &coef,
            &report,
            self.plots.as_deref(),
        )?;
        if let Some(rec) = &r.file.provenance.refit {
            println!(
                "refit: {} previous file(s); {} point(s) replaced, {} repeat(s) fitted beside their originals, {} set(s) carried unchanged",
                rec.previous.len(),
                rec.replaced.len(),
                rec.repeats.len(),
                rec.carried_sets.len()
            );
            for x in &rec.replaced {
                println!(
                    "  replaced ({}): {} {}/{} by {}/{}",
                    x.reason, x.case, x.old_batch, x.old_run, x.new_batch, x.new_run
                );
            }
        }
        let d = crate::diff::compare(&r.previous, &r.file, self.alpha);
        if let Some(dir) = &self.plots {
            let png = crate::report::diff_plots::changes_figure(&d, &dir.join("changes.png"))?;
            println!("diff plot: {}", png.display());
        }
        print!(
            "{}",
            crate::diff::markdown(
                &d,
                &self.previous.display().to_string(),
                &coef.display().to_string()
            )
        );
        Ok(())
    }
}
