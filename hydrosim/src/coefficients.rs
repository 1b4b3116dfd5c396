//! Damping coefficient sets keyed by velocity axis, direction and rudder angle.
//!
//! A set holds, for motion along one body-velocity axis `j` (u, v or w) in one direction
//! (the sign of `nu_j`) at one rudder angle, the six-vectors `L` and `Q` of
//! `tau_i = L_i nu_j + Q_i nu_j |nu_j|`, `tau = [X Y Z K M N]` in the body frame about CO.

use crate::frame::{Direction, VelocityAxis};
use serde::{Deserialize, Serialize};

/// One (rudder angle, axis, direction) set of translational damping coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DampingSet {
    /// Rudder angle, degrees.
    pub rudder_deg: f64,
    /// The body-velocity axis j this set is for.
    pub axis: VelocityAxis,
    /// The sign of nu_j this set is for.
    pub direction: Direction,
    /// Linear coefficients `L_ij`, i = X Y Z K M N: N s/m for forces, N s for moments.
    pub linear: [f64; 6],
    /// Quadratic coefficients `Q_ij`: N s^2/m^2 for forces, N s^2/m for moments.
    pub quadratic: [f64; 6],
}

impl DampingSet {
    /// `tau` (N, N m) at the velocity component `nu_j` (m/s).
    pub fn force(&self, nu_j: f64) -> [f64; 6] {
        std::array::from_fn(|i| self.linear[i] * nu_j + self.quadratic[i] * nu_j * nu_j.abs())
    }
}
