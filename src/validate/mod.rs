//! `hydrofit validate`: the report's validation cases as checks with verdicts, the spread of
//! the simulator's results under the fitted covariance and the model-form ranges (a Monte
//! Carlo), and what drives that spread (sensitivity).
//!
//! - `draw`: the uncertain inputs and one draw of them;
//! - `results`: the quantities, the scenarios that give them and how they are measured
//!   (`peak`: a peak between the rows);
//! - `montecarlo`: the seeded, thread-independent, adaptive Monte Carlo (`bands`: its first
//!   draws' depth and heading against time);
//! - `sensitivity`: linearised shares, screened by the draws' rank correlations;
//! - `checks` and `numerics`: the checks and their verdicts;
//! - `next_runs`: the candidate CFD runs ranked by the variance they would remove;
//! - `outcome`: what a validation found; `page`: the checks and their figures (computed),
//!   the figures drawn and the Markdown page.
//!
//! [`validate`] loads its inputs once, computes every result without writing, and renders
//! the plots and the page last.

pub mod bands;
pub mod checks;
pub mod draw;
pub mod montecarlo;
pub mod next_runs;
pub mod numerics;
pub mod outcome;
pub mod page;
pub mod peak;
pub mod results;
pub mod sensitivity;

use crate::error::{Error, Result};
use draw::{Perturbation, Source};
pub use outcome::{NextRuns, Validation, SENSITIVITY_OF};
use results::{Bench, Quantity};
use std::path::{Path, PathBuf};

/// What `validate` runs on and how.
#[derive(Debug, Clone)]
pub struct Options {
    /// The coefficient file (None: the one the surface scenario names).
    pub coefficients: Option<PathBuf>,
    /// Folder of the validation scenarios.
    pub scenarios: PathBuf,
    /// Output folder of the page and plots.
    pub output: PathBuf,
    /// The Monte Carlo's settings (its sources are set per run).
    pub monte_carlo: montecarlo::Settings,
    /// The result the candidate CFD runs are ranked for.
    pub target: Quantity,
}

/// The coefficient file to validate and its path.
fn coefficient_file(o: &Options) -> Result<(hydrosim::coefficients::CoefficientFile, PathBuf)> {
    if let Some(c) = &o.coefficients {
        return Ok((crate::simulate::read_coefficients(c)?, c.clone()));
    }
    let base = o.scenarios.join("surface-rudder0.toml");
    let inputs = crate::simulate::read_inputs(&base)?;
    let name = inputs.scenario.coefficients.clone().unwrap_or_default();
    let file = inputs.coefficients.ok_or_else(|| {
        Error::invalid(&base, None, "expected a scenario with damping = \"cfd\" and its coefficient file (or --coefficients)".to_string())
    })?;
    Ok((file, base.parent().unwrap_or(Path::new(".")).join(name)))
}

/// Run the checks, the Monte Carlo and the sensitivities, then write the page and its plots
/// into `o.output` (nothing is written before every result is computed).
pub fn validate(o: &Options) -> Result<Validation> {
    let (file, file_path) = coefficient_file(o)?;
    let bench = Bench::new(&o.scenarios, &file)?;
    let p = Perturbation::new(&file, 1.0);
    let run = |sources: Vec<Source>| {
        let s = montecarlo::Settings {
            sources,
            ..o.monte_carlo.clone()
        };
        montecarlo::run(&bench, &p, &s)
    };
    let fitted = run(vec![Source::Fitted]);
    let all = run(Source::ALL.to_vec());
    let mut of = SENSITIVITY_OF.to_vec();
    if !of.contains(&o.target) {
        of.push(o.target);
    }
    let sensitivity = sensitivity::compute(&bench, &p, &all, &of);
    let sensitivity_fitted = sensitivity::compute(&bench, &p, &fitted, &of);
    let next = |mc: &montecarlo::MonteCarlo, s: &[sensitivity::Sensitivity], over| {
        let s = s
            .iter()
            .find(|s| s.quantity == o.target)
            .expect("target differentiated");
        NextRuns {
            quantity: o.target,
            over,
            sd: mc.spread(o.target).sd,
            ranked: next_runs::rank(&bench, &p, mc, s),
        }
    };
    let next_runs = [
        next(&all, &sensitivity, "every source"),
        next(
            &fitted,
            &sensitivity_fitted,
            "the fitted coefficients alone",
        ),
    ];
    let nominal = bench.outcome(&p.apply(&vec![0.0; p.inputs().len()]));
    let given = o.coefficients.as_ref().map(|_| &file);
    let (checks, figures) = page::checks(&o.scenarios, given, &fitted)?;
    let band_runs = bands::compute(
        &bench,
        &p,
        &[("every source", &all), ("fitted coefficients", &fitted)],
    );
    // Everything is computed: the plots and the page are drawn last.
    let mut plots = page::render(&figures, &o.output)?;
    plots.extend(bands::write(&band_runs, &o.output)?);
    let mut v = Validation {
        checks,
        fitted,
        all,
        sensitivity,
        sensitivity_fitted,
        next_runs,
        nominal,
        file,
        file_path,
        page: String::new(),
    };
    v.page = page::markdown(&v, &p, &plots);
    crate::io::write_atomic(&o.output.join("validation.md"), v.page.as_bytes())?;
    Ok(v)
}
