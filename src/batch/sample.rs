//! What one run becomes: its format, status and converged `Sample`, and the inputs with their
//! SHA-256. A leaf of `batch`: the readers and the extraction produce these, the batch holds
//! them.

use super::convergence::WindowStats;
use super::manifest::Case;
use crate::error::Result;
use hydrosim::coefficients::UncertaintyBasis;
use hydrosim::frame::Vec3;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::Path;

/// The format of a run's (first) file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum RunFormat {
    /// A report-definition file (`*.out`), with its continuation files.
    ReportFile,
    /// A force/moment report (`.frp`) or console transcript (`.trn`).
    ForceReport,
    /// An XY-plot file.
    Xy,
    /// OpenFOAM forces (`forces.dat`, or `force.dat` and `moment.dat`), a file or a case's
    /// `postProcessing/<object>/` folder.
    OpenFoamForces,
    /// OpenFOAM force coefficients (`forceCoeffs.dat`, `coefficient.dat`).
    OpenFoamCoefficients,
    /// A STAR-CCM+ monitor or plot export (a history).
    StarMonitors,
    /// A STAR-CCM+ report summary (one value per report).
    StarSummary,
}

impl RunFormat {
    /// All formats, in the order the summary counts them.
    pub const ALL: [RunFormat; 7] = [
        RunFormat::ReportFile,
        RunFormat::ForceReport,
        RunFormat::Xy,
        RunFormat::OpenFoamForces,
        RunFormat::OpenFoamCoefficients,
        RunFormat::StarMonitors,
        RunFormat::StarSummary,
    ];

    /// `report-file`, `force-report`, `xy`, `openfoam-forces`, `openfoam-coefficients`,
    /// `star-monitors` or `star-summary`, as in the samples table.
    pub fn name(self) -> &'static str {
        match self {
            RunFormat::ReportFile => "report-file",
            RunFormat::ForceReport => "force-report",
            RunFormat::Xy => "xy",
            RunFormat::OpenFoamForces => "openfoam-forces",
            RunFormat::OpenFoamCoefficients => "openfoam-coefficients",
            RunFormat::StarMonitors => "star-monitors",
            RunFormat::StarSummary => "star-summary",
        }
    }

    /// The format in the words of the ingest summary (plural).
    pub fn described(self) -> &'static str {
        match self {
            RunFormat::ReportFile => "report files",
            RunFormat::ForceReport => "force reports",
            RunFormat::Xy => "XY files",
            RunFormat::OpenFoamForces => "OpenFOAM force histories",
            RunFormat::OpenFoamCoefficients => "OpenFOAM coefficient histories",
            RunFormat::StarMonitors => "STAR-CCM+ monitor exports",
            RunFormat::StarSummary => "STAR-CCM+ report summaries",
        }
    }

    /// A file whose moments always carry their centre (a force report's `Moment Center`,
    /// OpenFOAM's `CofR`): one without it is taken with `[moments] centre_m` only.
    pub fn prints_its_centre(self) -> bool {
        matches!(
            self,
            RunFormat::ForceReport | RunFormat::OpenFoamForces | RunFormat::OpenFoamCoefficients
        )
    }
}

/// A part of a run's converged loads (OpenFOAM's pressure, viscous or porous part).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoadParts {
    /// Which part.
    pub part: crate::openfoam::LoadPart,
    /// Its `[X Y Z K M N]` over the same window as the totals, N and N m, body frame about
    /// CO (the moments moved with the part's own force); 0 where not measured.
    pub tau: [f64; 6],
}

/// How a run's convergence came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Status {
    /// Used: every component's value is known to within the tolerance (rule `mser`) or
    /// steady over the window (rule `fixed-window`).
    Converged,
    /// Only a final value (fewer force-report prints than needed): not assessed; fitted
    /// (by default) with the tolerance as a uniform bound on its error, and checked by the
    /// fit's leave-one-out test.
    Unchecked,
    /// Oscillates about a well-defined mean (no significant drift) with an uncertainty
    /// above the tolerance but within `max_uncertainty` (rule `mser`): fitted (by default)
    /// with that uncertainty, so that its weight falls as it should.
    Uncertain,
    /// A component drifts or oscillates beyond tolerance, or the history is too short.
    NotConverged,
}

impl Status {
    /// `converged`, `unchecked`, `uncertain` or `not_converged`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::Unchecked => "unchecked",
            Status::Uncertain => "uncertain",
            Status::NotConverged => "not_converged",
        }
    }
}

/// One input file with its SHA-256 (hex).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct InputFile {
    /// Path relative to the batch folder, `/`-separated.
    pub file: String,
    /// SHA-256 of the file's bytes, lower-case hex.
    pub sha256: String,
}

/// One level change found in a run's history (`batch::convergence::steps`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepFound {
    /// The history's index at the first sample of the new level: the iteration or time
    /// step, or the flow time (s) of a history written against time.
    pub at: f64,
    /// The largest change of a component across the step, relative to the run's scale of
    /// its kind (force or moment), with its sign.
    pub rel_size: f64,
    /// The CFD component (fx .. mz, 0-5) that changed most.
    pub component: usize,
}

/// The part of a run's history that was judged: the segment after its last level change.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Segment {
    /// The history's index at the segment's first sample (`None`: the whole history, no
    /// step was found).
    pub start: Option<f64>,
    /// Every level change found, in order.
    pub steps: Vec<StepFound>,
    /// The history's index is the flow time (s), not an iteration or time-step count.
    pub flow_time: bool,
}

impl Segment {
    /// The steps in words: `401 (+9.80 % fx); 650 (-1.20 % mz)`.
    pub fn describe(&self) -> String {
        let names = super::columns::COMPONENTS;
        let list: Vec<String> = self
            .steps
            .iter()
            .map(|s| {
                format!(
                    "{} ({:+.2} % {})",
                    s.at,
                    100.0 * s.rel_size,
                    names[s.component.min(5)]
                )
            })
            .collect();
        list.join("; ")
    }

    /// What the history's index counts, in words: `iteration` or `flow time`.
    pub fn index_word(&self) -> &'static str {
        if self.flow_time {
            "flow time"
        } else {
            "iteration"
        }
    }
}

/// The converged result of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// The manifest row.
    pub case: Case,
    /// The format of the run's first file.
    pub format: RunFormat,
    /// The files read for this run (its files and their continuation files).
    pub inputs: Vec<InputFile>,
    /// Body velocity relative to the water `[u v w]`, m/s, body frame.
    pub velocity: Vec3,
    /// Body rotation rates `[p q r]`, rad/s (0 but for rotating-frame runs).
    pub rates: Vec3,
    /// Converged `[X Y Z K M N]`, N and N m, body frame about CO (0 where not measured).
    pub tau: [f64; 6],
    /// Standard uncertainty of each converged value (autocorrelation-corrected standard
    /// error of the window mean, residual transient and print precision in quadrature; for
    /// a force report, the spread of its last prints), N and N m, body frame about CO.
    pub uncertainty: [f64; 6],
    /// Print precision of each value as a standard uncertainty (the last printed digit's
    /// unit / sqrt(12)), N and N m, body frame about CO.
    pub precision: [f64; 6],
    /// Which of `[X Y Z K M N]` the batch measures (`batch.toml` `measured`).
    pub measured: [bool; 6],
    /// Window statistics of the raw CFD components fx fy fz mx my mz (CFD frame, about the
    /// report's moment centre; default values where not measured).
    pub stats: [WindowStats; 6],
    /// Largest half-range relative to the run's scale, over the components.
    pub rel_half_range: f64,
    /// Largest |drift| relative to the run's scale, over the components.
    pub rel_drift: f64,
    /// Largest uncertainty relative to the run's scale, over the components.
    pub rel_uncertainty: f64,
    /// Convergence status.
    pub status: Status,
    /// Why the status is not `Converged`, and other notes (restarts, truncated rows).
    pub notes: Vec<String>,
    /// The segment of the history that was judged and the level changes before it (empty
    /// for force-report prints, which are too few to search).
    pub segment: Segment,
    /// The batch and files of the run's point, written with the point into the coefficient
    /// file: set by a refit, which fits runs of several batches together (`None`: a plain
    /// fit's run, or a point of the refit chain's first batch).
    pub origin: Option<hydrosim::coefficients::PointOrigin>,
    /// The parts of the converged loads where the files give them (OpenFOAM: pressure,
    /// viscous, porous), in the order written; empty otherwise. The totals are fitted.
    pub parts: Vec<LoadParts>,
}

impl Sample {
    /// How the run's uncertainty was obtained: a bound for a force report printed once
    /// (`unchecked`), the prints' spread for other force reports, batch means of the window
    /// for a history.
    pub fn uncertainty_basis(&self) -> UncertaintyBasis {
        match (self.status, self.format) {
            (Status::Unchecked, _) => UncertaintyBasis::Bound,
            (_, RunFormat::ForceReport | RunFormat::StarSummary) => UncertaintyBasis::Prints,
            _ => UncertaintyBasis::History,
        }
    }
}

/// A digest as lower-case hex.
pub fn hex(digest: &[u8]) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

/// SHA-256 of bytes, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// The input `path` (named relative to `dir`) with the SHA-256 `digest` of its bytes.
pub(crate) fn input_file(dir: &Path, path: &Path, digest: &[u8]) -> InputFile {
    InputFile {
        file: relative(dir, path),
        sha256: hex(digest),
    }
}

/// `path` relative to `dir`, `/`-separated.
fn relative(dir: &Path, path: &Path) -> String {
    path.strip_prefix(dir)
        .unwrap_or(path)
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}

pub(crate) fn hash_file(dir: &Path, path: &Path) -> Result<InputFile> {
    let bytes = crate::error::read_bytes(path)?;
    Ok(InputFile {
        file: relative(dir, path),
        sha256: sha256_hex(&bytes),
    })
}
