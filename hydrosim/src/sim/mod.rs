//! Running a scenario: the state, its derivative, events and output.
//!
//! The state ([`State`]): NED position of CO, unit quaternion body-to-world, body velocity
//! `nu`, ballast water (kg), battery x (m), rudder angle (rad). Actuators move at
//! constant rates between events, and the times at which they reach their ends are known in
//! advance, so the integration runs from event to event and hits every switch exactly.

mod access;
mod control;
mod inertia;
mod measured;
mod model;
mod run;
pub mod stability;
mod types;

pub use crate::autopilot::Autopilots;
pub use crate::state::{State, NSTATE};
pub use model::Model;
pub use run::run;
pub use types::{initial_state, Commands, Damping, Forces, Restoring, Row, SimError, Trajectory};
