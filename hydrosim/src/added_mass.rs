//! The added mass of a hull, by the method the user chooses: the potential-flow panel method
//! of [`crate::panel`] (default), or slender-body strip theory with Lamb's k1 of the
//! equivalent prolate spheroid (the earlier estimate, kept as a named alternative).
//!
//! Both give `M_A` about CO in the body frame (rows/columns u v w p q r; kg, kg m, kg m^2),
//! positive definite, with Fossen's derivatives `X_udot = -M_A[0][0]` etc. Only the
//! panel method resolves the flat ends of a cylinder: on the report's hull strip theory puts
//! m_A11 at a third of the panel method's value and m_A22 and m_A66 8 % and 25 % high.

pub use crate::coefficients::added_mass::AddedMassMethod;
use crate::coefficients::added_mass::{AddedMass, AddedMassConvergence};
use crate::hull::Hull;
use crate::panel::{self, PanelError, DEFAULT_PANELS, MAX_PANELS, MIN_PANELS};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// `[added_mass]` of `batch.toml` and of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AddedMassSettings {
    /// The method (default the panel method).
    pub method: AddedMassMethod,
    /// Meridian panels of the panel method (default [`DEFAULT_PANELS`]); the file also
    /// records the solution at half as many.
    pub panels: usize,
}

impl Default for AddedMassSettings {
    fn default() -> Self {
        AddedMassSettings {
            method: AddedMassMethod::Panel,
            panels: DEFAULT_PANELS,
        }
    }
}

impl AddedMassSettings {
    /// Every setting in its domain, the message naming the key (`added_mass.panels`: 16 to
    /// [`MAX_PANELS`]), as `batch.toml`, a scenario and the command line all require.
    pub fn check(&self) -> Result<(), String> {
        if !(MIN_PANELS..=MAX_PANELS).contains(&self.panels) {
            return Err(format!(
                "added_mass.panels must be {MIN_PANELS} to {MAX_PANELS} (4000 panels and their half take about 45 s and 0.5 GB, and the matrices grow as the square of the count; more only costs), found {}",
                self.panels
            ));
        }
        Ok(())
    }
}

/// The added mass of `hull` in fluid of `density` (kg/m^3), as stored in a coefficient
/// file: the matrix, the method, a sentence on the source and, for the panel method, the
/// convergence in panel count.
pub fn compute(
    hull: &Hull,
    density: f64,
    settings: &AddedMassSettings,
) -> Result<AddedMass, PanelError> {
    match settings.method {
        AddedMassMethod::Panel => {
            let am = panel::added_mass(hull, density, settings.panels)?;
            Ok(AddedMass {
                matrix: am.fine.matrix,
                source: format!(
                    "potential-flow panel method (axisymmetric ring sources, unbounded fluid) on hull '{}', {} meridian panels; see hydrosim::panel",
                    hull.name, am.fine.panels
                ),
                method: AddedMassMethod::Panel,
                convergence: Some(AddedMassConvergence {
                    panels: am.fine.panels,
                    coarse_panels: am.coarse.panels,
                    coarse_matrix: am.coarse.matrix,
                    error: am.error,
                }),
            })
        }
        AddedMassMethod::StripTheory => Ok(AddedMass {
            matrix: strip_theory(hull, density),
            source: format!(
                "strip theory (2-D circle added mass rho pi r^2 per length) and Lamb's k1 of the equivalent prolate spheroid, on hull '{}'; see hydrosim::added_mass",
                hull.name
            ),
            method: AddedMassMethod::StripTheory,
            convergence: None,
        }),
    }
}

/// The matrix alone, as a simulator needs it: one panel solve at `settings.panels`, without
/// the coarse solve that [`compute`] adds for the file's convergence record.
pub fn matrix(
    hull: &Hull,
    density: f64,
    settings: &AddedMassSettings,
) -> Result<[[f64; 6]; 6], PanelError> {
    match settings.method {
        AddedMassMethod::Panel => Ok(panel::solve(hull, density, settings.panels)?.matrix),
        AddedMassMethod::StripTheory => Ok(strip_theory(hull, density)),
    }
}

/// Lamb's k1 (axial) of a prolate spheroid of length `l` and diameter `d` (l > d).
pub fn lamb_k1(l: f64, d: f64) -> f64 {
    let e = (1.0 - (d / l).powi(2)).sqrt();
    let alpha0 = 2.0 * (1.0 - e * e) / e.powi(3) * (0.5 * ((1.0 + e) / (1.0 - e)).ln() - e);
    alpha0 / (2.0 - alpha0)
}

/// Strip-theory added mass of `hull`: `m_22 = m_33 = int rho pi r^2 dx`,
/// `m_26 = -m_35 = int rho pi r^2 x dx`, `m_55 = m_66 = int rho pi r^2 x^2 dx` (midpoint
/// rule, 4,000 strips), and `m_11 = k1 rho V` with Lamb's k1 of the spheroid of the hull's
/// length and largest diameter. Roll 0.
pub fn strip_theory(hull: &Hull, density: f64) -> [[f64; 6]; 6] {
    let (aft, fore) = hull.extent();
    let n = 4000;
    let dx = (fore - aft) / n as f64;
    let (mut area, mut first, mut second) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let x = aft + (k as f64 + 0.5) * dx;
        let a = density * PI * hull.radius(x).powi(2) * dx;
        area += a;
        first += a * x;
        second += a * x * x;
    }
    let k1 = lamb_k1(fore - aft, 2.0 * hull.max_radius());
    let mut m = [[0.0; 6]; 6];
    m[0][0] = k1 * area;
    m[1][1] = area;
    m[2][2] = area;
    m[1][5] = first;
    m[5][1] = first;
    m[2][4] = -first;
    m[4][2] = -first;
    m[4][4] = second;
    m[5][5] = second;
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strip_theory_on_the_cylinder_is_the_textbook_formula() {
        // rho pi r^2 L, rho pi r^2 L^3 / 12, worked by hand for the report's cylinder.
        let m = strip_theory(&Hull::default(), 1025.0);
        let per_length = 1025.0 * PI * 0.06875_f64.powi(2);
        assert!((m[1][1] - per_length * 1.2).abs() < 1e-9 * m[1][1]);
        assert!((m[5][5] - per_length * 1.2_f64.powi(3) / 12.0).abs() < 1e-6 * m[5][5]);
        assert!(m[1][5].abs() < 1e-12);
        // Lamb's k1 for L/D = 8.73 is about 0.03 (Fossen's table: 0.0279 at L/D = 8).
        let k1 = m[0][0] / m[1][1];
        assert!(k1 > 0.02 && k1 < 0.035, "k1 = {k1}");
    }

    #[test]
    fn the_file_entry_names_its_method_and_convergence() {
        let s = AddedMassSettings {
            panels: 100,
            ..AddedMassSettings::default()
        };
        let am = compute(&Hull::default(), 1025.0, &s).unwrap();
        assert_eq!(am.method, AddedMassMethod::Panel);
        // The simulator's matrix is the file's, without the coarse solve.
        assert_eq!(matrix(&Hull::default(), 1025.0, &s).unwrap(), am.matrix);
        let c = am.convergence.unwrap();
        assert_eq!((c.panels, c.coarse_panels), (100, 50));
        assert!(am.source.contains("panel method"));
        let strip = AddedMassSettings {
            method: AddedMassMethod::StripTheory,
            ..s
        };
        let am = compute(&Hull::default(), 1025.0, &strip).unwrap();
        assert!(am.convergence.is_none() && am.source.contains("strip theory"));
    }
}
