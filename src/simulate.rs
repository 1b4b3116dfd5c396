//! The simulation stage: load a scenario (and the coefficient file it names), run it with
//! [`hydrosim::sim`], and write the trajectory CSV.

use crate::error::{Error, Result};
use hydrosim::coefficients::CoefficientFile;
use hydrosim::frame::FORCE_NAMES;
use hydrosim::scenario::Scenario;
use hydrosim::sim::{self, Model, Trajectory};
use std::fmt::Write as _;
use std::path::Path;

/// A scenario with the files it names, read.
#[derive(Debug, Clone)]
pub struct Inputs {
    /// The scenario.
    pub scenario: Scenario,
    /// Its coefficient file (`damping = "cfd"`).
    pub coefficients: Option<CoefficientFile>,
    /// Its buoyancy table (`buoyancy_table`).
    pub table: Option<std::sync::Arc<hydrosim::table::BuoyancyTable>>,
}

impl Inputs {
    /// The model of `s` (this scenario or one made from it) with these files.
    pub fn model(&self, s: &Scenario, path: &Path) -> Result<Model> {
        Model::with_table(s, self.coefficients.clone(), self.table.clone())
            .map_err(|e| Error::invalid(path, None, e.to_string()))
    }
}

/// Read and check a coefficient file, its problems as errors that name the file once, with
/// the line and key path where known.
pub fn read_coefficients(p: &Path) -> Result<CoefficientFile> {
    crate::io::note_input(p);
    CoefficientFile::read(p).map_err(|e| match e {
        hydrosim::coefficients::CoefficientError::Read { line, msg, .. } => {
            Error::format(p, line, msg)
        }
        other => Error::format(p, None, other.to_string()),
    })
}

/// Read a scenario file and the coefficient file and buoyancy table it names (relative to
/// the scenario's folder): hydrosim's loader ([`hydrosim::ScenarioFiles::load_with`]) with
/// this crate's reading (regular files only, text checked, every input noted) and errors.
pub fn read_inputs(path: &Path) -> Result<Inputs> {
    let f = hydrosim::ScenarioFiles::load_with(path, crate::error::read_text, |p, line, msg| {
        Error::format(p, line, msg)
    })?;
    Ok(Inputs {
        scenario: f.scenario,
        coefficients: f.coefficients,
        table: f.table,
    })
}

/// Read a scenario file and build its model (the coefficient and buoyancy-table paths are
/// relative to the file).
pub fn load(path: &Path) -> Result<(Scenario, Model)> {
    let inputs = read_inputs(path)?;
    let model = inputs.model(&inputs.scenario, path)?;
    Ok((inputs.scenario, model))
}

/// Run a loaded scenario.
pub fn run(path: &Path, s: &Scenario, m: &Model) -> Result<Trajectory> {
    sim::run(s, m).map_err(|e| Error::invalid(path, None, format!("simulation failed: {e}")))
}

/// The trajectory as CSV: time, NED position of CO, quaternion, Euler angles (deg), body
/// velocity, mass, ballast water, battery position, rudder, thrust, buoyancy and its centre,
/// and the damping, restoring and control force terms (body frame about CO).
pub fn csv(tr: &Trajectory) -> String {
    let mut s = String::from(
        "t_s,x_m,y_m,z_m,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,u_mps,v_mps,w_mps,p_radps,q_radps,r_radps,mass_kg,ballast_water_kg,battery_x_m,rudder_deg,thrust_n,buoyancy_n,xb_m,yb_m,zb_m",
    );
    for term in ["damping", "restoring", "control"] {
        for n in FORCE_NAMES {
            let _ = write!(s, ",{term}_{n}");
        }
    }
    s.push('\n');
    for r in &tr.rows {
        let y = &r.state;
        let _ = write!(s, "{}", r.t);
        for v in y.position_m.iter().chain(&y.attitude) {
            let _ = write!(s, ",{v}");
        }
        for e in r.euler {
            let _ = write!(s, ",{}", e.to_degrees());
        }
        for v in &y.velocity {
            let _ = write!(s, ",{v}");
        }
        let f = &r.forces;
        let _ = write!(
            s,
            ",{},{},{},{},{},{},{},{},{}",
            f.mass,
            y.ballast_kg,
            y.battery_x_m,
            y.rudder_rad.to_degrees(),
            r.thrust_n,
            f.buoyancy_n,
            f.cob[0],
            f.cob[1],
            f.cob[2]
        );
        for t in [f.damping, f.restoring, f.control] {
            for v in t {
                let _ = write!(s, ",{v}");
            }
        }
        s.push('\n');
    }
    s
}
