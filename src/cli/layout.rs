//! Where the commands' outputs go by default.

use std::path::{Path, PathBuf};

/// Where outputs go, relative to the working directory: reports (not committed) and
/// coefficient files (committed).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// The reports folder (`reports`).
    pub reports: PathBuf,
    /// The coefficients folder (`coefficients`).
    pub coefficients: PathBuf,
}

impl Default for Layout {
    fn default() -> Self {
        Layout {
            reports: PathBuf::from("reports"),
            coefficients: PathBuf::from("coefficients"),
        }
    }
}

impl Layout {
    /// A layout with its reports in `reports`.
    pub fn with_reports(reports: PathBuf) -> Self {
        Layout {
            reports,
            ..Layout::default()
        }
    }

    /// `reports/<batch>`: the samples table, the fit report and the plots of a batch.
    pub fn batch_reports(&self, batch: &Path) -> PathBuf {
        self.reports.join(batch_name(batch))
    }

    /// `coefficients/<batch>.json`.
    pub fn coefficient_file(&self, batch: &Path) -> PathBuf {
        self.coefficients
            .join(format!("{}.json", batch_name(batch)))
    }

    /// `reports/tables`.
    pub fn tables(&self) -> PathBuf {
        self.reports.join("tables")
    }

    /// `reports/hydrostatics`: hydrostatic curves.
    pub fn hydrostatics(&self) -> PathBuf {
        self.reports.join("hydrostatics")
    }

    /// `reports/stability`: the robot's surface stability page.
    pub fn stability(&self) -> PathBuf {
        self.reports.join("stability")
    }

    /// `reports/crosscheck`.
    pub fn crosscheck(&self) -> PathBuf {
        self.reports.join("crosscheck")
    }

    /// `reports/sim`.
    pub fn sim(&self) -> PathBuf {
        self.reports.join("sim")
    }

    /// Standard manoeuvres.
    pub fn manoeuvres(&self) -> PathBuf {
        self.reports.join("manoeuvres")
    }

    /// The shipped mesh of the default hull, `coefficients/hull-report-cylinder.stl`.
    pub fn default_mesh(&self) -> PathBuf {
        self.coefficients.join("hull-report-cylinder.stl")
    }
}

pub(super) fn batch_name(dir: &Path) -> String {
    dir.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "batch".into())
}

/// A name from an input file (a hull's or a scenario's) made safe for a default output file
/// name: every character but letters, digits, `-`, `_` and `.` becomes `_`, and leading dots
/// are dropped, so that a name such as `../../x` cannot put a file outside the output folder.
pub fn file_name_of(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect();
    let s = s.trim_start_matches('.').to_string();
    if s.is_empty() {
        "unnamed".into()
    } else {
        s
    }
}
