//! What a validation found: the checks, both Monte Carlos, the sensitivities and the page.

use super::checks::Check;
use super::montecarlo::MonteCarlo;
use super::results::Quantity;
use super::{results, sensitivity};
use std::path::PathBuf;

/// Everything the page shows.
pub struct Validation {
    /// The checks, in the page's order.
    pub checks: Vec<Check>,
    /// The Monte Carlo over the fitted coefficients alone.
    pub fitted: MonteCarlo,
    /// The Monte Carlo over every source.
    pub all: MonteCarlo,
    /// The sensitivities of the main results (over every source).
    pub sensitivity: Vec<sensitivity::Sensitivity>,
    /// The same over the fitted coefficients alone.
    pub sensitivity_fitted: Vec<sensitivity::Sensitivity>,
    /// The candidate CFD runs for the target, over every source and over the fitted
    /// coefficients alone.
    pub next_runs: [NextRuns; 2],
    /// The nominal value of each quantity (draw inputs at 0).
    pub nominal: results::Outcome,
    /// The coefficient file validated.
    pub file: hydrosim::coefficients::CoefficientFile,
    /// Where it came from.
    pub file_path: PathBuf,
    /// The Markdown page.
    pub page: String,
}

/// The candidate runs for one result under one Monte Carlo.
pub struct NextRuns {
    /// The result they are ranked for.
    pub quantity: Quantity,
    /// Which Monte Carlo: its sources in words.
    pub over: &'static str,
    /// The result's standard deviation in that Monte Carlo.
    pub sd: f64,
    /// The candidates, best first.
    pub ranked: Vec<super::next_runs::Ranked>,
}

impl Validation {
    /// Whether every check passed.
    pub fn passed(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }
}

/// The results whose sensitivities the page lists.
pub const SENSITIVITY_OF: [Quantity; 5] = [
    Quantity::TacticalDiameter,
    Quantity::Advance,
    Quantity::FirstOvershoot,
    Quantity::DiveTime,
    Quantity::DescentSpeed,
];
