//! The rudder's part of a coefficient file (`rudder`, optional within version 4): the force
//! increments of the surge runs over rudder 0, fitted in the form of the MMG standard method
//! (Yasukawa & Yoshimura 2015, J Mar Sci Technol 20:37-52) without a propeller:
//!
//! ```text
//! F_N = 1/2 rho A_R f_alpha U^2 sin(delta)
//! X_R = -(1 - t_R) F_N sin(delta)          -> X = h_X(u) - C_X q sin^2(delta)
//! Y_R = -(1 + a_H) F_N cos(delta)          -> Y = h_Y(u) - C_Y q sin(delta) cos(delta)
//! N_R = -(x_R + a_H x_H) F_N cos(delta)    -> N = h_N(u) - C_N q sin(delta) cos(delta)
//! ```
//!
//! with `q = 1/2 rho u|u|` and `h_c(u)` the rudder-free value at each speed (a free
//! parameter per speed). The runs determine only the products `C_X = (1 - t_R) A_R f_alpha`,
//! `C_Y = (1 + a_H) A_R f_alpha` (m^2), `C_N = (x_R + a_H x_H) A_R f_alpha` (m^3) and, for a
//! rudder off the axis, `C_K = z_R C_Y` and `C_M = -z_R C_X` (m^3, from `K_R = -z_R Y_R`,
//! `M_R = z_R X_R`). Given the rudder's area and Fujii's `f_alpha = 6.13 Lambda /
//! (Lambda + 2.25)` at its aspect ratio, `1 + a_H` and `1 - t_R` follow; the data alone
//! cannot separate `A_R f_alpha` from the interaction factors.

use crate::frame::{Direction, ForceComponent};
use serde::{Deserialize, Serialize};

/// Fujii's lift-gradient coefficient of a rudder of effective aspect ratio `lambda`, per
/// radian (Fujii & Tsuda 1961, as used by the MMG standard method).
pub fn fujii_lift_slope(lambda: f64) -> f64 {
    6.13 * lambda / (lambda + 2.25)
}

/// Prandtl's lifting-line lift slope `2 pi Lambda / (Lambda + 2)`, per radian: the other end
/// of the model-form range of the aspect-ratio scaling.
pub fn prandtl_lift_slope(lambda: f64) -> f64 {
    2.0 * std::f64::consts::PI * lambda / (lambda + 2.0)
}

/// The rudder's planform: what the factors that the data cannot give are taken from
/// (`batch.toml`'s `[rudder]`; default the report's rudder).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RudderGeometry {
    /// Chord, m.
    pub chord_m: f64,
    /// Span (height), m.
    pub span_m: f64,
    /// Effective aspect ratio `Lambda` (absent: span / chord; a rudder against the hull acts
    /// up to twice its geometric ratio).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub aspect_ratio: Option<f64>,
}

impl Default for RudderGeometry {
    /// The report's rudder: NACA 0015, chord 70 mm, span 40 mm, geometric aspect ratio.
    fn default() -> Self {
        RudderGeometry {
            chord_m: 0.07,
            span_m: 0.04,
            aspect_ratio: None,
        }
    }
}

impl RudderGeometry {
    /// Planform area `A_R`, m^2.
    pub fn area_m2(&self) -> f64 {
        self.chord_m * self.span_m
    }

    /// The effective aspect ratio `Lambda`: as given, else span / chord.
    pub fn lambda(&self) -> f64 {
        self.aspect_ratio.unwrap_or(self.span_m / self.chord_m)
    }

    /// Why the geometry cannot be used: chord and span finite within 0.001 to 100 m, an
    /// aspect ratio within 0.1 to 20.
    pub fn check(&self) -> Result<(), String> {
        for (name, v) in [("chord_m", self.chord_m), ("span_m", self.span_m)] {
            if !(1e-3..=100.0).contains(&v) {
                return Err(format!(
                    "rudder.{name} must be a length from 0.001 to 100 m, found {v:?}"
                ));
            }
        }
        match self.aspect_ratio {
            Some(a) if !(0.1..=20.0).contains(&a) => Err(format!(
                "rudder.aspect_ratio must be from 0.1 to 20, found {a:?}"
            )),
            _ => Ok(()),
        }
    }
}

/// How a component's rudder increment follows the angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RudderForm {
    /// `q sin(delta) cos(delta)`: the normal force's lateral part (Y, K, N).
    SinCos,
    /// `q sin^2(delta)`: its longitudinal part (X, M).
    SinSquared,
}

impl RudderForm {
    /// The form of component `c`'s increment (none for Z: a vertical rudder gives no heave
    /// force).
    pub fn of(c: ForceComponent) -> Option<Self> {
        match c {
            ForceComponent::Y | ForceComponent::K | ForceComponent::N => Some(RudderForm::SinCos),
            ForceComponent::X | ForceComponent::M => Some(RudderForm::SinSquared),
            ForceComponent::Z => None,
        }
    }

    /// `g(delta)`, the angle factor of the regressor `q g(delta)`.
    pub fn angle_factor(self, delta_rad: f64) -> f64 {
        match self {
            RudderForm::SinCos => delta_rad.sin() * delta_rad.cos(),
            RudderForm::SinSquared => delta_rad.sin().powi(2),
        }
    }
}

/// A value and its standard error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimated {
    /// The value.
    pub value: f64,
    /// Its standard error (same units).
    pub std_error: f64,
}

/// The coefficient of one component fitted over a subset of the runs (one speed, or one
/// rudder angle).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PartialEstimate {
    /// The speed (m/s) or the rudder angle (degrees) of the subset.
    pub at: f64,
    /// The coefficient over that subset alone, m^2 or m^3.
    pub coefficient: f64,
    /// Its standard error.
    pub std_error: f64,
}

/// One component's rudder increment `tau_c = h_c(u) + beta q g(delta)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RudderTerm {
    /// The component.
    pub component: ForceComponent,
    /// The angle factor `g`.
    pub form: RudderForm,
    /// `beta`, m^2 for forces and m^3 for moments (`-C_X`, `-C_Y`, `C_K`, `C_M`, `-C_N`).
    pub coefficient: f64,
    /// Its standard error.
    pub std_error: f64,
    /// Runs fitted (outliers of the damping fits left out).
    pub n_points: usize,
    /// Residual degrees of freedom.
    pub dof: usize,
    /// `r' V^-1 r` of the fit under the noise model.
    pub chi2: f64,
    /// The standard error was scaled by `sqrt(chi2 / dof)`: the runs scatter about the form
    /// more than the noise model says (chi-square beyond its 1 % point).
    pub inconsistent: bool,
    /// `beta` fitted at each speed alone (the speed dependence: the form says none).
    pub by_speed: Vec<PartialEstimate>,
    /// Chi-square probability that the speeds share one `beta` (the `u^2` law).
    pub speed_law_p: Option<f64>,
    /// `beta` fitted at each rudder angle alone (linearity in the form's angle factor; a
    /// fall at the largest angles would be the stall).
    pub by_angle: Vec<PartialEstimate>,
    /// Chi-square probability that the angles share one `beta`.
    pub angle_law_p: Option<f64>,
}

/// The rudder model of one surge direction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RudderFit {
    /// Ahead (`Positive`) or astern.
    pub direction: Direction,
    /// Rudder angles of the runs, degrees (0 included).
    pub rudder_deg: Vec<f64>,
    /// Speeds at which at least two angles were run, m/s.
    pub speeds_mps: Vec<f64>,
    /// The fitted increments, one per measured component with a form.
    pub terms: Vec<RudderTerm>,
    /// `C_Y = (1 + a_H) A_R f_alpha`, m^2 (from the data).
    pub c_y_m2: Option<Estimated>,
    /// `C_X = (1 - t_R) A_R f_alpha`, m^2 (from the data).
    pub c_x_m2: Option<Estimated>,
    /// The effective lever `C_N / C_Y = (x_R + a_H x_H) / (1 + a_H)`, body x, m (from the
    /// data).
    pub lever_m: Option<Estimated>,
    /// The effective height `C_K / C_Y = z_R`, body z, m (from the data).
    pub height_m: Option<Estimated>,
    /// The planform the formula factors are taken from.
    pub geometry: RudderGeometry,
    /// Fujii's `f_alpha` at the geometry's aspect ratio (from the formula).
    pub f_alpha: f64,
    /// `1 + a_H = C_Y / (A_R f_alpha)` (data over formula).
    pub one_plus_a_h: Option<Estimated>,
    /// `1 - t_R = C_X / (A_R f_alpha)` (data over formula).
    pub one_minus_t_r: Option<Estimated>,
    /// What came from where and what the data cannot say, in words.
    pub notes: Vec<String>,
}

impl RudderFit {
    /// The fitted term of component `c`.
    pub fn term(&self, c: ForceComponent) -> Option<&RudderTerm> {
        self.terms.iter().find(|t| t.component == c)
    }
}
