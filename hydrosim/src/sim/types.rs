//! The simulator's plain types: errors, the damping and restoring choices, actuator
//! commands, force terms, output rows and trajectories, and a scenario's initial state.

use crate::analytic::DragModel;
use crate::coefficients::rudder_index::IndexedFile;
use crate::dynamics;
use crate::frame::Vec3;
use crate::integrate;
use crate::scenario::Scenario;
use crate::state::State;
use crate::table::BuoyancyTable;

/// Errors of a simulation.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The scenario needs a coefficient file and none was given or it could not be used.
    #[error("coefficients: {0}")]
    Coefficients(String),
    /// The buoyancy table cannot serve the simulation.
    #[error("buoyancy table: {0}")]
    BuoyancyTable(String),
    /// The mass matrix became singular.
    #[error("singular mass matrix at t = {0} s")]
    Singular(f64),
    /// The adaptive integrator failed.
    #[error(transparent)]
    Step(#[from] integrate::StepFailure),
    /// The state is no longer finite.
    #[error("the state is not finite at t = {0} s")]
    NotFinite(f64),
    /// The panel method could not give the hull's added mass.
    #[error("added mass: {0}")]
    AddedMass(#[from] crate::panel::PanelError),
}

/// The damping model in use.
pub enum Damping {
    /// Fitted CFD sets.
    Cfd(Box<IndexedFile>),
    /// The textbook model and strip-theory rotational damping.
    Analytic(DragModel),
}

/// How buoyancy is evaluated.
pub enum Restoring {
    /// Bilinear lookup (shared: a table is megabytes and every model of a Monte Carlo uses
    /// the same one).
    Table(std::sync::Arc<BuoyancyTable>),
    /// Quadrature at every evaluation.
    Quadrature,
    /// Off.
    None,
}

/// Actuator rates between events.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Commands {
    /// Pump, kg/s (positive in).
    pub pump_kg_s: f64,
    /// Battery speed, m/s.
    pub battery_m_s: f64,
    /// Rudder rate, rad/s.
    pub rudder_rad_s: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Heading the autopilot holds, rad (None: the rudder follows the events).
    pub heading_rad: Option<f64>,
    /// Depth of CO the pump holds, m (None: the pump follows the events).
    pub depth_m: Option<f64>,
    /// Pitch the battery holds, rad (None: the battery follows the events).
    pub pitch_rad: Option<f64>,
}

/// The force terms at a state (body frame about CO).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Forces {
    /// Damping.
    pub damping: [f64; 6],
    /// Gravity plus buoyancy.
    pub restoring: [f64; 6],
    /// Thrust and floor contact.
    pub control: [f64; 6],
    /// Buoyancy, N.
    pub buoyancy_n: f64,
    /// Centre of buoyancy, body frame, m.
    pub cob: Vec3,
    /// Total mass, kg.
    pub mass: f64,
}

/// One output row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Time, s.
    pub t: f64,
    /// The state.
    pub state: State,
    /// Roll, pitch, yaw, rad.
    pub euler: Vec3,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Force terms.
    pub forces: Forces,
}

/// A simulation result.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Rows at the output rate.
    pub rows: Vec<Row>,
    /// Integrator steps tried (with Dormand-Prince, rejected ones included).
    pub steps: usize,
}

/// The initial state of a scenario.
pub fn initial_state(s: &Scenario) -> State {
    let i = &s.initial;
    let r = &s.robot;
    let q = dynamics::quaternion_from_euler(
        i.euler_deg[0].to_radians(),
        i.euler_deg[1].to_radians(),
        i.euler_deg[2].to_radians(),
    );
    State {
        position_m: i.position_m,
        attitude: q,
        velocity: i.velocity,
        ballast_kg: i.ballast_l * 1e-3 * r.density_kg_m3,
        battery_x_m: r.battery_x_range_m[0]
            + i.battery * (r.battery_x_range_m[1] - r.battery_x_range_m[0]),
        rudder_rad: i.rudder_deg.to_radians(),
        heading_error_integral: 0.0,
    }
}
