//! The front door: a scenario file and the files it names (a coefficient file, a buoyancy
//! table, relative to the scenario's folder) read into [`ScenarioFiles`], and a
//! [`Simulation`] that owns a scenario and the model built from it, so that the two cannot
//! disagree (the actuators move with the scenario's robot, the forces are computed with the
//! model's: one robot for both).
//!
//! ```
//! use hydrosim::Simulation;
//!
//! // Report figure 42: released at 1 m depth, level, the robot rises and floats at 0.057 m.
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/float-level.toml");
//! let sim = Simulation::load(std::path::Path::new(path))?;
//! let trajectory = sim.run()?;
//! let last = trajectory.rows.last().expect("rows at the output rate");
//! assert!((last.state.depth_m() - 0.057).abs() < 0.005);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::coefficients::CoefficientFile;
use crate::scenario::{DampingChoice, Scenario};
use crate::sim::{Model, SimError, Trajectory};
use crate::table::BuoyancyTable;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Why a scenario or a file it names could not be loaded: the file, the line where known,
/// and what was expected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct LoadError {
    /// The file.
    pub path: PathBuf,
    /// Its line (1-based), where known.
    pub line: Option<usize>,
    /// What was wrong and what was expected.
    pub message: String,
}

/// A scenario with the files it names, read and checked.
#[derive(Debug, Clone)]
pub struct ScenarioFiles {
    /// The scenario.
    pub scenario: Scenario,
    /// Its coefficient file (`damping = "cfd"` with `coefficients = "..."`).
    pub coefficients: Option<CoefficientFile>,
    /// Its buoyancy table (`buoyancy_table = "..."`; otherwise the model makes one from the
    /// robot's hull).
    pub table: Option<Arc<BuoyancyTable>>,
}

impl ScenarioFiles {
    /// Read the scenario file at `path` and the files it names; every file is opened as a
    /// regular file ([`crate::input`]: a FIFO is refused, never waited on).
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let read = |p: &Path| {
            crate::input::read_to_string(p).map_err(|e| LoadError {
                path: p.to_path_buf(),
                line: None,
                message: e.to_string(),
            })
        };
        let invalid = |p: &Path, line, message| LoadError {
            path: p.to_path_buf(),
            line,
            message,
        };
        Self::load_with(path, read, invalid)
    }

    /// [`ScenarioFiles::load`] with the caller's reading (`read`: a file's text) and errors
    /// (`invalid`: a file, its line and the message): what a program with its own input
    /// checks and error type uses.
    pub fn load_with<E>(
        path: &Path,
        mut read: impl FnMut(&Path) -> Result<String, E>,
        invalid: impl Fn(&Path, Option<usize>, String) -> E,
    ) -> Result<Self, E> {
        let dir = path.parent().unwrap_or(Path::new("."));
        let scenario = Scenario::from_toml_in(&read(path)?, dir)
            .map_err(|e| invalid(path, e.line, e.message))?;
        let coefficients = match (&scenario.damping, &scenario.coefficients) {
            (DampingChoice::Cfd, Some(c)) => {
                let p = dir.join(c);
                let text = read(&p)?;
                Some(
                    CoefficientFile::from_json_located(&text)
                        .map_err(|(line, msg)| invalid(&p, line, msg))?,
                )
            }
            _ => None,
        };
        let table = match &scenario.buoyancy_table {
            Some(t) => {
                let p = dir.join(t);
                let text = read(&p)?;
                let table = BuoyancyTable::from_json(&text).map_err(|e| invalid(&p, None, e))?;
                Some(Arc::new(table))
            }
            None => None,
        };
        Ok(ScenarioFiles {
            scenario,
            coefficients,
            table,
        })
    }

    /// The model of `s` (this scenario or one made from it, a manoeuvre for example) with
    /// these files.
    pub fn model(&self, s: &Scenario) -> Result<Model, SimError> {
        Model::with_table(s, self.coefficients.clone(), self.table.clone())
    }
}

/// A scenario and the model built from it, ready to run.
pub struct Simulation {
    scenario: Scenario,
    model: Model,
}

impl Simulation {
    /// The scenario file at `path` with the files it names (see [`ScenarioFiles::load`]).
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let files = ScenarioFiles::load(path)?;
        let model = files.model(&files.scenario).map_err(|e| LoadError {
            path: path.to_path_buf(),
            line: None,
            message: e.to_string(),
        })?;
        Ok(Simulation {
            scenario: files.scenario,
            model,
        })
    }

    /// A scenario built in code, with its coefficient file when `damping = "cfd"`.
    ///
    /// ```
    /// use hydrosim::{Scenario, Simulation};
    ///
    /// // The report's textbook drag model: no file needed. A minute at the surface.
    /// let scenario = Scenario::from_toml("damping = \"analytic\"\nduration_s = 60.0\n")?;
    /// let trajectory = Simulation::new(scenario, None)?.run()?;
    /// assert_eq!(trajectory.rows.len(), 601); // 10 rows a second, both ends
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(
        scenario: Scenario,
        coefficients: Option<CoefficientFile>,
    ) -> Result<Self, SimError> {
        let model = Model::new(&scenario, coefficients)?;
        Ok(Simulation { scenario, model })
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The model built from it.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Run the scenario: rows at its output rate (body frame SNAME, world NED; see
    /// [`crate::sim::Row`]).
    pub fn run(&self) -> Result<Trajectory, SimError> {
        crate::sim::run(&self.scenario, &self.model)
    }
}
