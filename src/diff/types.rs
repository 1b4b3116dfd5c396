//! The types of a comparison: which set, which term, what changed.

use hydrosim::coefficients::DampingSet;
use hydrosim::frame::{Direction, ForceComponent, VelocityAxis};
use serde::Serialize;

/// The linear or the quadratic term of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Term {
    /// `L`, N s/m (N s for moments).
    #[serde(rename = "linear")]
    Linear,
    /// `Q`, N s^2/m^2 (N s^2/m for moments).
    #[serde(rename = "quadratic")]
    Quadratic,
}

impl Term {
    /// `L` or `Q`.
    pub fn symbol(self) -> &'static str {
        match self {
            Term::Linear => "L",
            Term::Quadratic => "Q",
        }
    }
}

/// Which set: rudder angle (degrees), velocity axis, direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SetLabel {
    /// Rudder angle, degrees.
    pub rudder_deg: f64,
    /// Velocity axis.
    pub axis: VelocityAxis,
    /// Direction of the velocity.
    pub direction: Direction,
}

impl SetLabel {
    /// The label of `s`.
    pub fn of(s: &DampingSet) -> Self {
        SetLabel {
            rudder_deg: s.rudder_deg,
            axis: s.axis,
            direction: s.direction,
        }
    }
}

/// One term compared.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TermChange {
    /// The set.
    pub set: SetLabel,
    /// The force or moment component.
    pub component: ForceComponent,
    /// Linear or quadratic.
    pub term: Term,
    /// Value in the first file.
    pub old: f64,
    /// Value in the second file.
    pub new: f64,
    /// `new - old`.
    pub change: f64,
    /// Standard errors in the two files.
    pub se: [f64; 2],
    /// Correlation of the two estimates from their shared points.
    pub correlation: f64,
    /// Points both fits used.
    pub shared_points: usize,
    /// Standard error of the change, `sqrt(se_a^2 + se_b^2 - 2 rho se_a se_b)`.
    pub se_change: f64,
    /// `change / se_change` (0 when both are 0).
    pub z: f64,
    /// Two-sided p-value of `z` (normal).
    pub p: f64,
    /// Significant at the family-wise level (Holm).
    pub significant: bool,
}

/// The comparison of two files.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diff {
    /// Every term fitted in both files (not held at 0), in set order.
    pub terms: Vec<TermChange>,
    /// Sets fitted in the second file only.
    pub added: Vec<SetLabel>,
    /// Sets fitted in the first file only.
    pub removed: Vec<SetLabel>,
    /// Family-wise significance level.
    pub alpha: f64,
    /// `[floor_force_n, floor_moment_nm, relative]` of the two noise models, where both
    /// have one.
    pub noise_model: Option<[[f64; 3]; 2]>,
    /// Largest change of an added-mass entry relative to the largest diagonal entry of the
    /// first file's matrix, and the entry (row, column).
    pub added_mass: (f64, usize, usize),
    /// The water density of the first and the second file, kg/m^3: terms compare as written,
    /// so a difference here changes every force by its ratio.
    pub density_kg_m3: [f64; 2],
}

impl Diff {
    /// The terms flagged.
    pub fn flagged(&self) -> impl Iterator<Item = &TermChange> {
        self.terms.iter().filter(|t| t.significant)
    }
}
