//! How a run's own uncertainty was obtained: a leaf of `coefficients`, which the points of
//! the sets and of the manoeuvring fits both carry.

use serde::{Deserialize, Serialize};

/// How a run's own uncertainty was obtained, which decides the factor the batch's scatter
/// puts on it ([`super::NoiseModel::uncertainty_scale`]).
#[derive(
    Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize,
)]
pub enum UncertaintyBasis {
    /// Batch means of the window of a solver history (report and XY files).
    #[default]
    #[serde(rename = "history")]
    History,
    /// The spread of a force report's few prints (three or more).
    #[serde(rename = "prints")]
    Prints,
    /// A uniform bound, not a measurement: a force report printed once, its value anywhere
    /// within the convergence tolerance (`unchecked`).
    #[serde(rename = "bound")]
    Bound,
}

impl UncertaintyBasis {
    /// Every basis, in file order.
    pub const ALL: [UncertaintyBasis; 3] = [
        UncertaintyBasis::History,
        UncertaintyBasis::Prints,
        UncertaintyBasis::Bound,
    ];

    /// `history`, `prints` or `bound`.
    pub fn name(self) -> &'static str {
        match self {
            UncertaintyBasis::History => "history",
            UncertaintyBasis::Prints => "prints",
            UncertaintyBasis::Bound => "bound",
        }
    }

    /// The default, `history` (for serde's `skip_serializing_if`).
    pub fn is_history(&self) -> bool {
        *self == UncertaintyBasis::History
    }
}
