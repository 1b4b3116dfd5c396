//! Where the points of a coefficient file came from: the input files, the batch of each
//! point when a file was refitted from several batches, and the chain of coefficient files a
//! refit merged. A leaf of `coefficients`.

use serde::{Deserialize, Serialize};

/// One input file of the provenance.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Input {
    /// The batch the file belongs to (absent: the file's own `provenance.batch`; written by
    /// refits, whose inputs come from several batches).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub batch: Option<String>,
    /// Path relative to the batch folder.
    pub file: String,
    /// SHA-256, hex.
    pub sha256: String,
}

/// Where one fitted point came from (written by refits; absent in a plain fit, whose points
/// all come from `provenance.batch` and its `inputs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointOrigin {
    /// The batch folder's name.
    pub batch: String,
    /// The run's files with their SHA-256 (empty when an older file did not record them).
    pub inputs: Vec<Input>,
}

/// A coefficient file a refit started from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PreviousFile {
    /// The path as given to `hydrofit refit`.
    pub file: String,
    /// SHA-256 of its bytes, hex.
    pub sha256: String,
    /// Its `provenance.batch`.
    pub batch: String,
    /// Its `provenance.tool`.
    pub tool: String,
}

/// A point of the previous file that a run of the new batch replaced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Replacement {
    /// The case, in words (rudder, axis, direction, speed, combined motion).
    pub case: String,
    /// The previous point's batch and run.
    pub old_batch: String,
    /// The previous point's run.
    pub old_run: String,
    /// The new point's batch.
    pub new_batch: String,
    /// The new point's run.
    pub new_run: String,
    /// Why: `newer` (`--replace newer` or `[refit] replace = "newer"`) or `listed`
    /// (`[refit] replaces`).
    pub reason: String,
}

/// What a refit merged: the chain of previous files (oldest first, the one given last), the
/// points replaced, the repeats kept beside their originals, and the sets carried over
/// unchanged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RefitRecord {
    /// The previous coefficient files, oldest first.
    pub previous: Vec<PreviousFile>,
    /// Points replaced by runs of the new batch.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub replaced: Vec<Replacement>,
    /// Repeats of a previous case that agreed with it and are fitted beside it, as
    /// `case: old batch/run + new batch/run`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub repeats: Vec<String>,
    /// Sets whose points the new batch did not change, copied from the previous file as
    /// they were (rudder, axis, direction in words); the others were fitted again.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub carried_sets: Vec<String>,
}
