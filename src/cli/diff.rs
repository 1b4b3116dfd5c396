//! `hydrofit diff`: two coefficient files compared in units of their standard errors.

use std::path::PathBuf;

/// Arguments of `hydrofit diff`.
#[derive(Debug, Clone, clap::Args)]
pub struct DiffArgs {
    /// The older coefficient file.
    pub old: PathBuf,
    /// The newer coefficient file.
    pub new: PathBuf,
    /// Family-wise significance level of the flags (Holm over every term compared).
    #[arg(long, default_value_t = 0.05, value_parser = super::values::probability)]
    pub alpha: f64,
    /// Print JSON instead of Markdown.
    #[arg(long)]
    pub json: bool,
    /// Write the PNG of the changes against the rudder angle into this folder.
    #[arg(long)]
    pub plots: Option<PathBuf>,
}

impl DiffArgs {
    /// Compare the files; the report on stdout.
    pub fn run(self) -> crate::Result<()> {
        let a = crate::simulate::read_coefficients(&self.old)?;
        let b = crate::simulate::read_coefficients(&self.new)?;
        let d = crate::diff::compare(&a, &b, self.alpha);
        if let Some(dir) = &self.plots {
            let png = crate::report::diff_plots::changes_figure(&d, &dir.join("changes.png"))?;
            eprintln!("plot: {}", png.display());
        }
        if self.json {
            let text = serde_json::to_string_pretty(&d)
                .map_err(|e| crate::error::Error::invalid(&self.new, None, e.to_string()))?;
            println!("{text}");
        } else {
            print!(
                "{}",
                crate::diff::markdown(
                    &d,
                    &self.old.display().to_string(),
                    &self.new.display().to_string()
                )
            );
        }
        Ok(())
    }
}
