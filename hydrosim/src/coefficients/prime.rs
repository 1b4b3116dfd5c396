//! Nondimensional manoeuvring derivatives in the prime system (SNAME 1950, ITTC symbols),
//! as towing-tank and PMM reports publish them: `Y'v = Y_v / (0.5 rho U L^2)`,
//! `N'v = N_v / (0.5 rho U L^3)`, `Y'r = Y_r / (0.5 rho U L^3)`, `N'r = N_r / (0.5 rho U L^4)`
//! and the vertical plane's `Z'w`, `M'w`, `Z'q`, `M'q` likewise. The coefficient file keeps
//! the dimensional values; these are derived from them at the runs' speed.

use serde::{Deserialize, Serialize};

/// One prime derivative.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrimeDerivative {
    /// `Y'v`, `N'v`, `Y'r`, `N'r`, `Z'w`, `M'w`, `Z'q`, `M'q`.
    pub symbol: String,
    /// The value, dimensionless: the slope at zero drift (angle of attack, rate) of the
    /// fitted model at speed `speed_mps`, over `0.5 rho U L^k`.
    pub value: f64,
    /// Its standard error, from the lift term's.
    pub std_error: f64,
}

/// The prime derivatives of a file's manoeuvring section and their reference values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrimeSystem {
    /// Reference length L, m.
    pub length_m: f64,
    /// Reference speed U, m/s: the median resultant speed of the plane's runs.
    pub speed_mps: f64,
    /// Water density, kg/m^3.
    pub density_kg_m3: f64,
    /// The point moments are taken about (body frame).
    pub moment_reference: String,
    /// The derivatives the runs determine.
    pub derivatives: Vec<PrimeDerivative>,
}
