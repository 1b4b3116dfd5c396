//! `[refit]` of `batch.toml`: how `hydrofit refit` treats the batch's runs that repeat a case
//! the previous coefficient file already has (same rudder angle and body velocity).

use serde::{Deserialize, Serialize};

/// What a repeat of a previous case does when nothing names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum ReplacePolicy {
    /// A repeat that agrees with the previous point (within both points' standard
    /// deviations) is fitted beside it; one that disagrees is an error (default).
    #[default]
    Never,
    /// Every repeat replaces the previous point of its case.
    Newer,
}

impl ReplacePolicy {
    /// `never` or `newer`.
    pub fn name(self) -> &'static str {
        match self {
            ReplacePolicy::Never => "never",
            ReplacePolicy::Newer => "newer",
        }
    }
}

/// `[refit]`: `replace = "newer"` makes every repeat replace its previous point;
/// `replaces = ["runs/a.out", ...]` names the runs of this batch (as `cases.csv` names
/// them) that replace the previous point of their case, for example cases re-run on a finer
/// mesh. A listed run that repeats no previous case is an error.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct RefitConfig {
    /// The policy for repeats not listed in `replaces`.
    pub replace: ReplacePolicy,
    /// Runs of this batch that replace their case's previous point.
    pub replaces: Vec<String>,
}
