//! # hydrosim — physics of a small surface-cum-underwater robot
//!
//! The robot of the project report: a cylinder 1.2 m long and 0.1375 m in diameter, about
//! 17.5 kg, that runs on the surface with a thruster and a rudder and dives by taking in
//! ballast water and shifting its battery.
//!
//! Conventions (everywhere in this crate):
//! - SI units; angles in radians inside the code (degrees only in files and on the command line).
//! - Body frame SNAME / Fossen: origin CO at the hull's geometric centre, x forward (nose),
//!   y starboard, z down. Velocities `nu = [u v w p q r]`, forces `tau = [X Y Z K M N]`.
//! - World frame NED, free surface at z = 0, depth positive down; pitch > 0 is nose up.
//! - Damping is stored as force coefficients
//!   `tau_i = sum_j L_ij nu_j + Q_ij nu_j |nu_j|` with `nu` the body velocity relative to the
//!   water, so dissipative diagonal terms are negative.
//!
//! ## Start here
//!
//! [`Simulation::load`] reads a scenario file (TOML, [`scenario`]) with the coefficient file
//! and buoyancy table it names, and [`Simulation::run`] gives the [`Trajectory`]: rows of
//! [`State`] (NED position of CO, attitude quaternion, body velocity, ballast, battery,
//! rudder) and the force terms at the output rate. [`Simulation::new`] takes a [`Scenario`]
//! built in code. `examples/embed.rs` is a whole program in a dozen lines.
//!
//! ```
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/surface-rudder0.toml");
//! let trajectory = hydrosim::Simulation::load(std::path::Path::new(path))?.run()?;
//! let surge = trajectory.rows.last().unwrap().state.velocity[0];
//! assert!(surge > 1.0 && surge < 1.5, "{surge} m/s at 20 N of thrust");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Modules
//!
//! The physics: [`frame`] (axes, directions, vector helpers), [`analytic`] (the report's
//! textbook drag model), [`added_mass`] (the hull's added mass by [`panel`], the
//! potential-flow panel method, or by strip theory), [`coefficients`] (the coefficient file:
//! damping sets keyed by velocity axis, direction and rudder angle), [`hull`] (axisymmetric
//! hull profiles), [`hydrostatics`] (displaced volume and centre of buoyancy by quadrature,
//! equilibrium), [`table`] (the buoyancy lookup table), [`dynamics`] (M_RB, C_RB, C_A,
//! kinematics), [`robot`] (parameters and actuators), [`lift`] (body lift and the rudder at
//! its effective angle), [`rudder`] (candidate rudders: the fitted rudder model scaled to
//! another planform and place).
//!
//! Running it: [`scenario`] (scenario files; [`event`] their timed events), [`state`] (the
//! simulator's state), [`integrate`] (RK4, Dormand-Prince 5(4) with a step budget),
//! [`autopilot`] (control laws, their designs and a model's resolved autopilots),
//! [`manoeuvres`] (the ITTC manoeuvres built from a scenario and measured), [`sim`] (`sim::types`
//! the plain types, `sim::model` the model and its derivative, `sim::control`, `sim::run` the
//! event loop, `sim::stability`) and [`simulation`] (the front door above).
//!
//! Numerics: [`numerics`] (the dense factorisations, minimisers and root finders both crates
//! use, dependency-free).
//!
//! Hidden from these pages, public only because hydrofit shares them: `input` (input files
//! opened as regular files, never waiting on a FIFO), `threads` (items over threads, results
//! in their order), `keyline` (the line of a key in a TOML text, for errors found after parsing), `suboff`
//! (the DARPA SUBOFF bare hull, a reference body for tests and benchmarks) and `quadrature`
//! (Gauss-Legendre nodes).
#![warn(missing_docs)]
// Index loops mirror the matrix algebra of the model; iterator chains would hide it.
#![allow(clippy::needless_range_loop)]

pub use coefficients::CoefficientFile;
pub use scenario::Scenario;
pub use sim::{Model, Row, SimError, State, Trajectory};
pub use simulation::{LoadError, ScenarioFiles, Simulation};

pub mod added_mass;
pub mod analytic;
pub mod autopilot;
pub mod coefficients;
pub mod dynamics;
pub mod event;
pub mod frame;
pub mod hull;
pub mod hydrostatics;
#[doc(hidden)]
pub mod input;
pub mod integrate;
#[doc(hidden)]
pub mod keyline;
pub mod lift;
pub mod manoeuvres;
pub mod numerics;
pub mod panel;
pub(crate) mod pchip;
#[doc(hidden)]
pub mod quadrature;
pub mod robot;
pub mod rudder;
pub mod scenario;
pub mod sim;
pub mod simulation;
pub mod state;
#[doc(hidden)]
pub mod suboff;
pub mod table;
#[doc(hidden)]
pub mod threads;
