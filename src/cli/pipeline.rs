//! The pipeline commands: `run` (the main job), `ingest` and `fit`, and the summaries they
//! print.

use super::hydrostatics::{self, BuoyancyArgs, CrosscheckArgs};
use super::layout::Layout;
use super::tools;
use crate::batch::{self, Batch, RunFormat, Status};
use crate::synth::{self, SynthOptions};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The seed of the realistic batch `run` makes and fits.
pub const REALISTIC_SEED: u64 = 13;

/// The summary's line on the runs judged after a level change (empty when there are none).
fn level_changes(b: &Batch) -> String {
    let n = b
        .samples
        .iter()
        .filter(|x| !x.segment.steps.is_empty())
        .count();
    if n == 0 {
        return String::new();
    }
    format!(
        "level changes: {n} run(s) judged on the segment after their last step (segment_start and steps in the samples table)\n"
    )
}

/// A human summary of an ingested batch.
pub fn summary(b: &Batch) -> String {
    let mut s = String::new();
    let n = b.samples.len();
    let count = |f: RunFormat| b.samples.iter().filter(|x| x.format == f).count();
    // Fluent's three formats always, the other solvers' where the batch has them.
    let formats: Vec<String> = RunFormat::ALL
        .iter()
        .filter(|&&f| f as usize <= RunFormat::Xy as usize || count(f) > 0)
        .map(|&f| format!("{} {}", count(f), f.described()))
        .collect();
    let _ = writeln!(
        s,
        "batch {}: {n} runs read ({})",
        b.dir.display(),
        formats.join(", ")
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
    let unc = b.with_status(Status::Uncertain).count();
    let bad = b.with_status(Status::NotConverged).count();
    let fitted = |used: bool| if used { "fitted" } else { "not fitted" };
    let _ = writeln!(
        s,
        "convergence: {conv} converged, {unch} unchecked (final value only; {}), {unc} uncertain (oscillating beyond the tolerance without drift; {}), {bad} not converged{}",
        fitted(b.config.convergence.use_unchecked),
        fitted(b.config.convergence.use_uncertain),
        if bad > 0 && b.config.convergence.exclude_non_converged {
            " (excluded from fits)"
        } else {
            ""
        }
    );
    s.push_str(&level_changes(b));
    for st in [Status::NotConverged, Status::Uncertain, Status::Unchecked] {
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
            x.status == Status::Converged
                && !x.notes.is_empty()
                && x.format != RunFormat::ForceReport
                && x.format != RunFormat::StarSummary
        })
        .collect();
    if !noted.is_empty() {
        let _ = writeln!(s, "notes:");
        for x in noted {
            let _ = writeln!(s, "  {}: {}", x.case.file, x.notes.join("; "));
        }
    }
    s.push_str(&run_table(b));
    s
}

/// Per run: status, window start, effective samples, largest relative uncertainty and the
/// largest |trend t| over the measured components.
pub fn run_table(b: &Batch) -> String {
    let mut s = String::from(
        "runs (window start, effective samples, largest uncertainty / scale, largest |trend t|):\n",
    );
    for x in &b.samples {
        let used: Vec<_> = x.stats.iter().filter(|w| w.n > 0).collect();
        let start = used.iter().map(|w| w.start).min().unwrap_or(0);
        let n_eff = used.iter().map(|w| w.n_eff).fold(f64::INFINITY, f64::min);
        let trend = used.iter().map(|w| w.trend_t.abs()).fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "  {:<14} {:<40} start {:>6}  n_eff {:>7.1}  u {:>7.3} %  |t| {:>6.1}",
            x.status.name(),
            x.case.file,
            start,
            if n_eff.is_finite() { n_eff } else { 0.0 },
            100.0 * x.rel_uncertainty,
            trend
        );
    }
    s
}

fn ingest(dir: &Path, out: &Path, allow_partial: bool) -> crate::Result<Batch> {
    let b = batch::load_with(dir, allow_partial)?;
    batch::table::write_samples(&b, out)?;
    print!("{}", summary(&b));
    println!("samples table: {}", out.display());
    Ok(b)
}

fn fit(b: &Batch, coef: &Path, report: &Path, plots: Option<&Path>) -> crate::Result<()> {
    let (file, sum) = crate::fit::cache::fit_cached(b)?;
    write_fit(b, &file, &sum, coef, report, plots)
}

/// Where a fit's report goes: `fit-report.md` in `--report-dir`; beside an explicit output
/// file, named after it (`x.json` -> `x-fit-report.md`, so that two fits into one folder
/// keep both reports); else `fit-report.md` in `default_dir` (`reports/<batch>`).
pub(super) fn report_path(
    report_dir: Option<&Path>,
    output: Option<&Path>,
    default_dir: PathBuf,
) -> PathBuf {
    match (report_dir, output) {
        (Some(d), _) => d.join("fit-report.md"),
        (None, Some(o)) => {
            let stem = o.file_stem().map_or("fit".into(), |s| s.to_string_lossy());
            o.with_file_name(format!("{stem}-fit-report.md"))
        }
        (None, None) => default_dir.join("fit-report.md"),
    }
}

/// Write a fitted file, its fit report and (with `plots`) its plots, and print the summary.
pub(super) fn write_fit(
    b: &Batch,
    file: &hydrosim::coefficients::CoefficientFile,
    sum: &crate::fit::FitSummary,
    coef: &Path,
    report: &Path,
    plots: Option<&Path>,
) -> crate::Result<()> {
    let mut notes = Vec::new();
    for m in &sum.missing {
        notes.push(format!("missing: {m}"));
    }
    for m in &sum.borrowed {
        notes.push(format!("direction switching: {m}"));
    }
    for m in &sum.excluded {
        notes.push(format!("excluded: {m}"));
    }
    for m in &sum.used_unconfirmed {
        notes.push(format!("used, convergence not confirmed: {m}"));
    }
    notes.push(crate::fit::report::rudder_sign_note(
        file,
        b.config.fit.rudder_turns_bow,
    ));
    let md = crate::fit::report::markdown(file, &notes);
    crate::fit::write_coefficients(file, coef)?;
    crate::io::write_atomic(report, md.as_bytes())?;
    let c = crate::fit::report::poor_counts(file);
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
    if let Some(m) = &file.manoeuvring {
        println!("{}", crate::fit::manoeuvring::report::summary(m));
    }
    if let Some(r) = crate::fit::rudder::report::summary(&file.rudder) {
        println!("{r}");
    }
    for n in &notes {
        println!("  {n}");
    }
    use crate::fit::report::{flagged, SeriesFlag};
    for n in flagged(file, SeriesFlag::Inconsistent) {
        println!("  inconsistent with the noise model (standard errors scaled): {n}");
    }
    for n in flagged(file, SeriesFlag::Unverifiable) {
        println!("  unverifiable (no more points than terms, nothing checks it): {n}");
    }
    for n in flagged(file, SeriesFlag::AmbiguousOutliers) {
        println!("  ambiguous outliers (their spread is in the standard errors): {n}");
    }
    println!("coefficients: {}", coef.display());
    println!("fit report: {}", report.display());
    if let Some(p) = plots {
        let files = crate::report::fit_plots::write_all(file, p)?;
        println!("fit plots: {} PNG files in {}", files.len(), p.display());
    }
    Ok(())
}

/// `hydrofit run`: ingest and fit the batch, make and fit the realistic campaign, the
/// default buoyancy table and mesh with its cross-check, and every validation scenario.
fn run_all(batch: &Path, layout: &Layout, scenarios: &Path) -> crate::Result<()> {
    // Every scenario is read and checked (with the files it names) before the first step,
    // so that a bad one stops the job before it has written anything.
    for f in scenario_files(scenarios)? {
        crate::session::checking(|| crate::simulate::read_inputs(&f))?;
    }
    let dir = layout.batch_reports(batch);
    let b = ingest(batch, &dir.join("samples.csv"), false)?;
    let coef = layout.coefficient_file(batch);
    fit(
        &b,
        &coef,
        &dir.join("fit-report.md"),
        Some(&dir.join("plots")),
    )?;
    // A realistic campaign next to the example: made, ingested and fitted, so that
    // every run shows the pipeline on data unlike the example's, combined-motion runs and
    // their manoeuvring derivatives included.
    let real = layout.reports.join("realistic");
    let real_batch = real.join("batch");
    let real_opts = SynthOptions {
        manoeuvring: true,
        ..SynthOptions::realistic(REALISTIC_SEED)
    };
    synth::write_batch(&real_batch, &real_opts)?;
    println!(
        "realistic batch (seed {REALISTIC_SEED}): {}",
        real_batch.display()
    );
    let rb = ingest(&real_batch, &real.join("samples.csv"), false)?;
    fit(
        &rb,
        &real.join("coefficients.json"),
        &real.join("fit-report.md"),
        Some(&real.join("plots")),
    )?;
    // The default buoyancy table, its plots, and the shipped mesh of the default hull.
    hydrostatics::buoyancy(&BuoyancyArgs {
        output: Some(layout.tables().join("buoyancy-report-cylinder.json")),
        plots: Some(layout.tables()),
        write_stl: Some(layout.default_mesh()),
        ..BuoyancyArgs::default()
    })?;
    hydrostatics::crosscheck(&CrosscheckArgs {
        hull: None,
        cad: None,
        stl: Some(layout.default_mesh()),
        output: Some(layout.crosscheck().join("hull-report-cylinder.csv")),
        tol_volume: 1e-3,
        tol_position: 1e-3,
    })?;
    super::robot_stability::write_page(&layout.stability())?;
    validation_runs(layout, scenarios)?;
    manoeuvre_sets(layout, scenarios, &real)?;
    validation_page(layout, scenarios)?;
    Ok(())
}

/// The validation page: the checks with their verdicts and the Monte Carlo.
fn validation_page(layout: &Layout, scenarios: &Path) -> crate::Result<()> {
    // A failed check is a result on
    // the page (and `hydrofit validate`'s exit code), not a failure of the pipeline.
    if scenarios.join("surface-rudder0.toml").exists() {
        let out = layout.reports.join("validation");
        let v = crate::validate::validate(&crate::validate::Options {
            coefficients: None,
            scenarios: scenarios.to_path_buf(),
            output: out.clone(),
            monte_carlo: crate::validate::montecarlo::Settings::default(),
            target: crate::validate::results::Quantity::TacticalDiameter,
        })?;
        let pass = v.checks.iter().filter(|c| c.pass).count();
        println!(
            "validation: {pass} of {} checks pass: {}",
            v.checks.len(),
            out.join("validation.md").display()
        );
        rudder_study(layout, scenarios)?;
    }
    Ok(())
}

/// Draws per candidate of `run`'s rudder study (`hydrofit rudder study` takes 100).
const RUN_RUDDER_DRAWS: usize = 40;

/// A short rudder study of the surface run: `hydrofit rudder study`'s default grid with
/// [`RUN_RUDDER_DRAWS`] draws, into `reports/rudder/`.
fn rudder_study(layout: &Layout, scenarios: &Path) -> crate::Result<()> {
    super::rudder::RudderStudyArgs::default_grid(
        scenarios.join("surface-rudder0.toml"),
        RUN_RUDDER_DRAWS,
        layout.reports.join("rudder"),
    )
    .run()
}

/// The scenario files (`*.toml`) of the folder `scenarios`, sorted.
fn scenario_files(scenarios: &Path) -> crate::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(scenarios)
        .map_err(|e| crate::Error::io(scenarios, e))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    Ok(files)
}

/// Every scenario of `scenarios` simulated, and the validation summary.
fn validation_runs(layout: &Layout, scenarios: &Path) -> crate::Result<()> {
    let mut figures = Vec::new();
    for f in scenario_files(scenarios)? {
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        figures.push(tools::simulate(
            &f,
            Some(layout.sim().join(format!("{name}.csv"))),
        )?);
    }
    let md = layout.sim().join("validation.md");
    crate::io::write_atomic(&md, tools::validation_markdown(&figures).as_bytes())?;
    println!("validation summary: {}", md.display());
    Ok(())
}

/// The standard manoeuvres of the surface run, with the analytic lift and with the
/// realistic campaign's (in `real`) fitted manoeuvring derivatives.
fn manoeuvre_sets(layout: &Layout, scenarios: &Path, real: &Path) -> crate::Result<()> {
    // The standard manoeuvres of the surface run.
    let base = scenarios.join("surface-rudder0.toml");
    if base.exists() {
        let out = layout.manoeuvres();
        crate::manoeuvres::run(&base, &out)?;
        println!(
            "standard manoeuvres: {}",
            out.join("manoeuvres.md").display()
        );
        // The same set with the realistic campaign's fitted manoeuvring derivatives in
        // place of the analytic lift.
        let measured_file = real.join("coefficients.json");
        let mut inputs = crate::simulate::read_inputs(&base)?;
        inputs.coefficients = Some(crate::simulate::read_coefficients(&measured_file)?);
        let measured_out = out.join("measured-derivatives");
        crate::manoeuvres::run_with(&base, &inputs, Some(&measured_file), &measured_out)?;
        println!(
            "standard manoeuvres with the realistic campaign's measured derivatives: {}",
            measured_out.join("manoeuvres.md").display()
        );
    }
    Ok(())
}

/// Arguments of `hydrofit run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// The batch folder.
    #[arg(long, default_value = "cfd_results/example")]
    pub batch: PathBuf,
    /// Folder for the reports and tables.
    #[arg(long, default_value = "reports")]
    pub reports: PathBuf,
    /// Folder of the validation scenarios to run.
    #[arg(long, default_value = "hydrosim/scenarios")]
    pub scenarios: PathBuf,
}

impl RunArgs {
    /// The main job.
    pub fn run(self) -> crate::Result<()> {
        run_all(
            &self.batch,
            &Layout::with_reports(self.reports),
            &self.scenarios,
        )
    }
}

/// Arguments of `hydrofit ingest`.
#[derive(Debug, Clone, clap::Args)]
pub struct IngestArgs {
    /// The batch folder (holding cases.csv and optionally batch.toml).
    pub batch_dir: PathBuf,
    /// Output CSV (default: reports/<batch>/samples.csv).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Accept missing runs (as `[grid] allow_partial = true` in batch.toml).
    #[arg(long)]
    pub allow_partial: bool,
}

impl IngestArgs {
    /// Read the batch, print the summary, write the samples table.
    pub fn run(self) -> crate::Result<()> {
        let out = self.output.unwrap_or_else(|| {
            Layout::default()
                .batch_reports(&self.batch_dir)
                .join("samples.csv")
        });
        ingest(&self.batch_dir, &out, self.allow_partial)?;
        Ok(())
    }
}

/// Arguments of `hydrofit fit`.
#[derive(Debug, Clone, clap::Args)]
pub struct FitArgs {
    /// The batch folder.
    pub batch_dir: PathBuf,
    /// Output coefficient file (default: coefficients/<batch>.json).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Write the fit-quality plots (PNG) into this folder.
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Folder for the Markdown fit report (default: beside the output file when `-o` is
    /// given, else reports/<batch>).
    #[arg(long)]
    pub report_dir: Option<PathBuf>,
    /// Accept missing runs (as `[grid] allow_partial = true` in batch.toml).
    #[arg(long)]
    pub allow_partial: bool,
}

impl FitArgs {
    /// Ingest and fit: the fit report goes beside an explicit output file, else into
    /// `reports/<batch>`.
    pub fn run(self) -> crate::Result<()> {
        let layout = Layout::default();
        let report = report_path(
            self.report_dir.as_deref(),
            self.output.as_deref(),
            layout.batch_reports(&self.batch_dir),
        );
        let coef = self
            .output
            .unwrap_or_else(|| layout.coefficient_file(&self.batch_dir));
        let b = batch::load_with(&self.batch_dir, self.allow_partial)?;
        fit(&b, &coef, &report, self.plots.as_deref())
    }
}
