//! `hydrofit validate`: checks with verdicts, the Monte Carlo over the fitted covariance,
//! and the sensitivities.

use std::path::PathBuf;

/// Arguments of `hydrofit validate`.
#[derive(Debug, Clone, clap::Args)]
pub struct ValidateArgs {
    /// The coefficient file (default: the one the scenarios name).
    #[arg(long)]
    pub coefficients: Option<PathBuf>,
    /// Folder of the validation scenarios.
    #[arg(long, default_value = "hydrosim/scenarios")]
    pub scenarios: PathBuf,
    /// Output folder.
    #[arg(short, long, default_value = "reports/validation")]
    pub output: PathBuf,
    /// Seed of the Monte Carlo.
    #[arg(long, default_value_t = 2026)]
    pub seed: u64,
    /// Draws before the first convergence check (2 to 5,000; each draw flies the five
    /// validation runs, about 0.04 s of one core, at most 0.8 s under the step budget).
    #[arg(long, default_value_t = 200, value_parser = super::values::draws)]
    pub draws: usize,
    /// The most draws (at least `--draws`, at most 5,000).
    #[arg(long, default_value_t = 800, value_parser = super::values::draws)]
    pub max_draws: usize,
    /// The result to rank candidate CFD runs for.
    #[arg(long, default_value = "tactical-diameter", value_parser = parse_target)]
    pub target: crate::validate::results::Quantity,
    /// Threads (default: the cores), 1 to 1024.
    #[arg(long, value_parser = super::values::threads)]
    pub threads: Option<usize>,
}

/// A result's name as `--target` takes it.
fn parse_target(s: &str) -> Result<crate::validate::results::Quantity, String> {
    use crate::validate::results::Quantity;
    Quantity::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = Quantity::ALL.iter().map(|q| q.name()).collect();
        format!("expected one of {}", names.join(", "))
    })
}

impl ValidateArgs {
    /// Run it: the page and plots in `output`; exit 1 when a check fails.
    pub fn run(self) -> crate::Result<()> {
        if self.max_draws < self.draws {
            return Err(crate::error::Error::invalid(
                "--max-draws",
                None,
                format!(
                    "--max-draws {} is below --draws {}: the most draws must be at least the first batch",
                    self.max_draws, self.draws
                ),
            ));
        }
        let mut mc = crate::validate::montecarlo::Settings {
            seed: self.seed,
            min_draws: self.draws,
            max_draws: self.max_draws,
            ..crate::validate::montecarlo::Settings::default()
        };
        if let Some(t) = self.threads {
            mc.threads = t;
        }
        eprintln!("{}", cost_bound(&mc));
        let v = crate::validate::validate(&crate::validate::Options {
            coefficients: self.coefficients,
            scenarios: self.scenarios,
            output: self.output.clone(),
            monte_carlo: mc,
            target: self.target,
        })?;
        for n in &v.next_runs {
            println!(
                "runs that would shrink the {} most (over {}, sd now {:.4} {}):",
                n.quantity.name(),
                n.over,
                n.sd,
                n.quantity.unit()
            );
            for (i, r) in n.ranked.iter().take(5).enumerate() {
                println!(
                    "  {}. {}: sd {:.4}",
                    i + 1,
                    r.candidate.describe(),
                    r.predicted_sd
                );
            }
        }
        let failed: Vec<&str> = v
            .checks
            .iter()
            .filter(|c| !c.pass)
            .map(|c| c.name.as_str())
            .collect();
        println!(
            "validation: {} of {} checks pass; page {}",
            v.checks.len() - failed.len(),
            v.checks.len(),
            self.output.join("validation.md").display()
        );
        if failed.is_empty() {
            Ok(())
        } else {
            Err(crate::Error::new(
                self.output.join("validation.md"),
                None,
                crate::ErrorKind::CheckFailed(format!("checks failed: {}", failed.join("; "))),
            ))
        }
    }
}

/// The Monte Carlos' bound in time, said before they start: at most `max_draws` draws, each
/// of the standard manoeuvres and the two straight runs, each run at most
/// `DRAW_MAX_STEPS` integrator steps at the measured cost of a step.
fn cost_bound(mc: &crate::validate::montecarlo::Settings) -> String {
    // Every run kind of a draw: the float, the dive and the manoeuvres.
    let runs = crate::validate::results::RunKind::ALL.len();
    let bound_s =
        crate::validate::results::monte_carlo_bound_s(mc.max_draws, runs) / mc.threads as f64;
    format!(
        "validate: two Monte Carlos of at most {} draws, each draw {runs} runs of at most {:.0} steps: at most {} on {} thread(s) at the {:.1} microseconds a step costs here (a draw usually takes a twentieth of its bound)",
        mc.max_draws,
        crate::validate::results::DRAW_MAX_STEPS,
        if bound_s < 120.0 {
            format!("{bound_s:.0} s")
        } else {
            format!("{:.1} minutes", bound_s / 60.0)
        },
        mc.threads,
        1e6 * crate::validate::results::STEP_COST_S
    )
}
