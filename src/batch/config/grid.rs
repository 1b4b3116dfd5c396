//! `[grid]` of `batch.toml`: the runs a batch is expected to hold.

use crate::batch::frame::CfdAxis;
use hydrosim::frame::Direction;
use serde::{Deserialize, Serialize};

/// `[grid]`: the expected runs. Default: the report's campaign, 4 x 3 x 2 x 5 = 120 runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GridConfig {
    /// Rudder angles, degrees.
    pub rudder_deg: Vec<f64>,
    /// Inflow axes (CFD frame): `x`, `y`, `z`.
    pub axes: Vec<CfdAxis>,
    /// Directions: `+`, `-`.
    pub directions: Vec<Direction>,
    /// Speeds, m/s.
    pub speeds_mps: Vec<f64>,
    /// Accept a batch with missing runs (default false: missing runs are an error).
    pub allow_partial: bool,
}

impl Default for GridConfig {
    fn default() -> Self {
        GridConfig {
            rudder_deg: vec![0.0, -5.0, -7.5, -10.0],
            axes: vec![CfdAxis::X, CfdAxis::Y, CfdAxis::Z],
            directions: vec![Direction::Positive, Direction::Negative],
            speeds_mps: vec![0.3, 0.6, 0.9, 1.2, 1.5],
            allow_partial: false,
        }
    }
}

impl GridConfig {
    /// Positive speeds and finite rudder angles.
    pub fn check(&self) -> Result<(), String> {
        if self.speeds_mps.iter().any(|s| !(s.is_finite() && *s > 0.0))
            || self.rudder_deg.iter().any(|r| !r.is_finite())
        {
            return Err("grid: speeds must be positive and rudder angles finite".into());
        }
        Ok(())
    }
}
