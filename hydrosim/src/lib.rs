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
//! Modules: [`frame`] (axes, directions, vector helpers), [`analytic`] (the report's textbook
//! drag model), [`added_mass`] (the hull's added mass by [`panel`], the potential-flow panel
//! method, or by strip theory), [`numerics`] (the dense factorisations, minimisers and root finders both crates use), [`quadrature`] (Gauss-Legendre), [`coefficients`] (damping sets keyed by velocity axis, direction and rudder
//! angle), [`hull`] (axisymmetric hull profiles; offsets by [`pchip`]), [`hydrostatics`] (displaced volume and
//! centre of buoyancy by quadrature, equilibrium), [`table`] (the buoyancy lookup table),
//! [`dynamics`] (M_RB, C_RB, C_A, kinematics), [`robot`] (parameters and actuators),
//! [`integrate`] (RK4, Dormand-Prince 5(4)), [`input`] (input files opened as regular files,
//! never waiting on a FIFO), [`state`] (the simulator's state), [`scenario`]
//! (scenario files; [`event`] their timed events), [`lift`] (body lift and the rudder at its effective angle),
//! [`autopilot`] (control laws, their designs and a model's resolved autopilots), [`rudder`]
//! (candidate rudders: the fitted rudder model scaled to another planform and place),
//! [`manoeuvres`] (the ITTC manoeuvres built from a scenario and measured) and [`sim`]
//! (running a scenario: `sim::types` the plain types, `sim::model` the model and its
//! derivative, `sim::control`, `sim::run` the event loop, `sim::stability`).
#![warn(missing_docs)]
// Index loops mirror the matrix algebra of the model; iterator chains would hide it.
#![allow(clippy::needless_range_loop)]

pub mod added_mass;
pub mod analytic;
pub mod autopilot;
pub mod coefficients;
pub mod dynamics;
pub mod event;
pub mod frame;
pub mod hull;
pub mod hydrostatics;
pub mod input;
pub mod integrate;
pub mod keyline;
pub mod lift;
pub mod manoeuvres;
pub mod numerics;
pub mod panel;
pub mod pchip;
pub mod quadrature;
pub mod robot;
pub mod rudder;
pub mod scenario;
pub mod sim;
pub mod state;
pub mod suboff;
pub mod table;
pub mod threads;
