//! The command line: argument types (clap) and the commands they run. `main.rs` only parses
//! and calls [`run`].

use crate::batch::{self, Batch, Status};
use crate::synth::{self, SynthOptions};
use clap::{Parser, Subcommand};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// hydrofit: CFD results to hydrodynamic coefficients, buoyancy tables and simulations.
#[derive(Debug, Parser)]
#[command(author, version, about)]
pub struct Cli {
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the main job on the bundled example batch (cfd_results/example): ingest, write
    /// the samples table, fit the coefficients (coefficients/<batch>.json), write the fit
    /// report and plots.
    Run {
        /// The batch folder.
        #[arg(long, default_value = "cfd_results/example")]
        batch: PathBuf,
        /// Folder for the reports and tables.
        #[arg(long, default_value = "reports")]
        reports: PathBuf,
    },
    /// Read a CFD batch folder, print a summary and write the samples table (CSV).
    Ingest {
        /// The batch folder (holding cases.csv and optionally batch.toml).
        batch_dir: PathBuf,
        /// Output CSV (default: reports/<batch>/samples.csv).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Ingest a batch and fit the damping coefficients; write the coefficient file and the
    /// Markdown fit report.
    Fit {
        /// The batch folder.
        batch_dir: PathBuf,
        /// Output coefficient file (default: coefficients/<batch>.json).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Write the fit-quality plots (PNG) into this folder.
        #[arg(long)]
        plots: Option<PathBuf>,
        /// Folder for the Markdown fit report (default: reports/<batch>).
        #[arg(long)]
        report_dir: Option<PathBuf>,
    },
    /// Write a synthetic batch in real Fluent formats from the documented ground truth.
    Synth {
        /// Output folder.
        out_dir: PathBuf,
        /// PRNG seed.
        #[arg(long, default_value_t = SynthOptions::default().seed)]
        seed: u64,
    },
}

fn batch_name(dir: &Path) -> String {
    dir.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "batch".into())
}

/// A human summary of an ingested batch.
pub fn summary(b: &Batch) -> String {
    let mut s = String::new();
    let n = b.samples.len();
    let count = |f: &str| b.samples.iter().filter(|x| x.format == f).count();
    let _ = writeln!(
        s,
        "batch {}: {n} runs read ({} report files, {} force reports, {} XY files)",
        b.dir.display(),
        count("report-file"),
        count("force-report"),
        count("xy")
    );
    let _ = writeln!(
        s,
        "grid: {} expected, {} missing, {} not in the expected grid",
        b.grid.expected,
        b.grid.missing.len(),
        b.grid.extra.len()
    );
    for k in &b.grid.missing {
        let _ = writeln!(s, "  missing: {}", k.describe());
    }
    for k in &b.grid.extra {
        let _ = writeln!(s, "  extra:   {}", k.describe());
    }
    let conv = b.with_status(Status::Converged).count();
    let unch = b.with_status(Status::Unchecked).count();
    let bad = b.with_status(Status::NotConverged).count();
    let _ = writeln!(
        s,
        "convergence: {conv} converged, {unch} unchecked (final value only), {bad} not converged{}",
        if bad > 0 && b.config.convergence.exclude_non_converged {
            " (excluded from fits)"
        } else {
            ""
        }
    );
    for st in [Status::NotConverged, Status::Unchecked] {
        for x in b.with_status(st) {
            let _ = writeln!(
                s,
                "  {}: {} — {}",
                st.name(),
                x.case.file,
                x.notes.join("; ")
            );
        }
    }
    let noted: Vec<_> = b
        .samples
        .iter()
        .filter(|x| {
            x.status == Status::Converged && !x.notes.is_empty() && x.format != "force-report"
        })
        .collect();
    if !noted.is_empty() {
        let _ = writeln!(s, "notes:");
        for x in noted {
            let _ = writeln!(s, "  {}: {}", x.case.file, x.notes.join("; "));
        }
    }
    s
}

fn ingest(dir: &Path, out: &Path) -> crate::Result<Batch> {
    let b = batch::load(dir)?;
    batch::table::write_samples(&b, out)?;
    print!("{}", summary(&b));
    println!("samples table: {}", out.display());
    Ok(b)
}

fn fit(dir: &Path, coef: &Path, report_dir: &Path, plots: Option<&Path>) -> crate::Result<()> {
    let b = batch::load(dir)?;
    let (file, sum) = crate::fit::fit_batch(&b)?;
    let mut notes = Vec::new();
    for m in &sum.missing {
        notes.push(format!("missing: {m}"));
    }
    for m in &sum.borrowed {
        notes.push(format!("direction switching: {m}"));
    }
    for m in &sum.excluded {
        notes.push(format!("excluded (not converged): {m}"));
    }
    let md = crate::fit::report::markdown(&file, &notes);
    let report = report_dir.join("fit-report.md");
    crate::fit::write_coefficients(&file, coef)?;
    crate::io::write_atomic(&report, md.as_bytes())?;
    let c = crate::fit::report::poor_counts(&file);
    let fits: usize = file.sets.iter().map(|s| s.stats.len()).sum();
    println!(
        "fit: {} sets, {fits} component fits; poor fits: diagonal {} noise-dominated / {} outlier, cross {} noise-dominated / {} outlier, {} other",
        file.sets.len(),
        c.diagonal_noise,
        c.diagonal_outlier,
        c.cross_noise,
        c.cross_outlier,
        c.other
    );
    for n in &notes {
        println!("  {n}");
    }
    println!("coefficients: {}", coef.display());
    println!("fit report: {}", report.display());
    if let Some(p) = plots {
        let files = crate::report::fit_plots::write_all(&b, &file, p)?;
        println!("fit plots: {} PNG files in {}", files.len(), p.display());
    }
    Ok(())
}

fn execute(cmd: Command) -> crate::Result<()> {
    match cmd {
        Command::Run { batch, reports } => {
            let dir = reports.join(batch_name(&batch));
            ingest(&batch, &dir.join("samples.csv"))?;
            let coef = PathBuf::from("coefficients").join(format!("{}.json", batch_name(&batch)));
            fit(&batch, &coef, &dir, Some(&dir.join("plots")))?;
        }
        Command::Fit {
            batch_dir,
            output,
            plots,
            report_dir,
        } => {
            let coef = output.unwrap_or_else(|| {
                PathBuf::from("coefficients").join(format!("{}.json", batch_name(&batch_dir)))
            });
            let dir =
                report_dir.unwrap_or_else(|| PathBuf::from("reports").join(batch_name(&batch_dir)));
            fit(&batch_dir, &coef, &dir, plots.as_deref())?;
        }
        Command::Ingest { batch_dir, output } => {
            let out = output.unwrap_or_else(|| {
                PathBuf::from("reports")
                    .join(batch_name(&batch_dir))
                    .join("samples.csv")
            });
            ingest(&batch_dir, &out)?;
        }
        Command::Synth { out_dir, seed } => {
            let opts = SynthOptions {
                seed,
                ..SynthOptions::default()
            };
            let t = synth::write_batch(&out_dir, &opts)?;
            println!(
                "wrote a synthetic batch of {} runs to {} (ground truth in ground_truth.json)",
                t.runs.len(),
                out_dir.display()
            );
        }
    }
    Ok(())
}

/// Run a parsed command line; errors are printed to stderr with a non-zero exit code.
pub fn run(cli: Cli) -> ExitCode {
    match execute(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
