//! The coefficient file's added-mass record: the matrix, the method that gave it and the
//! panel method's convergence. A leaf: [`crate::added_mass`] computes these, the file stores
//! them.

use serde::{Deserialize, Serialize};

/// How the added mass is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AddedMassMethod {
    /// Axisymmetric potential-flow panel method (ring sources), unbounded fluid.
    #[default]
    Panel,
    /// Strip theory (2-D circle `rho pi r^2` per unit length) for sway, heave, pitch and
    /// yaw; Lamb's k1 of the prolate spheroid of the hull's length and largest diameter for
    /// surge.
    StripTheory,
}

/// Added mass, as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AddedMass {
    /// `M_A` (kg, kg m, kg m^2), positive definite, rows/columns u v w p q r, about CO in the
    /// body frame.
    pub matrix: [[f64; 6]; 6],
    /// Where the values come from, in words.
    pub source: String,
    /// The method (version 3; files before it used strip theory).
    #[serde(default = "strip_theory")]
    pub method: AddedMassMethod,
    /// The panel method's convergence in panel count (absent for strip theory).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub convergence: Option<AddedMassConvergence>,
}

fn strip_theory() -> AddedMassMethod {
    AddedMassMethod::StripTheory
}

/// How far the panel method's added mass is from converged: the solution at a second, coarser
/// panel count and the estimated discretisation error of every entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddedMassConvergence {
    /// Meridian panels of `matrix`.
    pub panels: usize,
    /// Meridian panels of `coarse_matrix` (about half).
    pub coarse_panels: usize,
    /// `M_A` at `coarse_panels`, same units as `matrix`.
    pub coarse_matrix: [[f64; 6]; 6],
    /// Estimated discretisation error of each entry of `matrix`, `|matrix - coarse_matrix|`
    /// (see [`crate::panel::PanelAddedMass::error`]), same units.
    pub error: [[f64; 6]; 6],
}
