//! The report's textbook drag model ("Drag calculation of simplified geometry", chapter 4.a),
//! written as translational damping force coefficients.
//!
//! Each drag force is `F = 1/2 rho C_D A V^2`, opposing the motion, so in the coefficient form
//! `tau_i = L_ij nu_j + Q_ij nu_j |nu_j|` it contributes `Q = -1/2 rho C_D A` (N s^2/m^2).
//!
//! | part | area | C_D | report |
//! |---|---|---|---|
//! | hull, axial | pi d^2 / 4 | 1.0 (L/D = 8.73) | yes |
//! | hull, cross-flow | L d | 0.8745 | yes |
//! | thruster, axial only | pi d_t^2 / 4, d_t = 0.1 m | 0.9 (L/D = 1.13) | yes |
//! | rudder, axial | chord x span = 0.07 x 0.04 m | 0.01 | yes |
//!
//! The rudder lift of the report's surface model, `Y_R = -1/2 rho U^2 A_r C_Ldelta delta` and
//! `X_R = -1/2 rho U^2 A_r C_Ldelta delta^2`, acts at the rudder position `r_R`, giving the
//! moments `K = -z_R Y_R`, `M = z_R X_R`, `N = x_R Y_R`.
//!
//! Beyond the report (all default to the report's symmetric model, i.e. off):
//! astern and heave-direction factors on the quadratic terms, a cross-flow centre of pressure
//! `x_cp` aft of CO, the rudder's own cross-flow drag, a reduced rudder lift astern, and the
//! linear damping terms (the report needed "non-zero linear damping" but gives no values).

use crate::frame::{cross, Direction, VelocityAxis};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Parameters of the textbook drag model. Lengths in m, areas derived, density in kg/m^3,
/// linear damping in N s/m (negative = dissipative), rudder lift slope per radian.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DragModel {
    /// Water density, kg/m^3 (seawater, as in the project report).
    pub density: f64,
    /// Hull length, m.
    pub length: f64,
    /// Hull diameter, m.
    pub diameter: f64,
    /// Axial drag coefficient of the hull on its frontal area.
    pub cd_axial: f64,
    /// Cross-flow drag coefficient of the hull on the area L x d.
    pub cd_cross: f64,
    /// Thruster diameter, m (modelled as a cylinder, axial drag only).
    pub thruster_diameter: f64,
    /// Thruster axial drag coefficient.
    pub thruster_cd: f64,
    /// Rudder chord, m.
    pub rudder_chord: f64,
    /// Rudder span (height), m.
    pub rudder_span: f64,
    /// Rudder axial drag coefficient on its planform area.
    pub rudder_cd: f64,
    /// Rudder lift slope C_Ldelta, per radian. Not given in the report; default from
    /// Helmbold's low-aspect-ratio formula for span/chord = 0.57: 2 pi A / (2 + sqrt(A^2 + 4)).
    pub rudder_cl_delta: f64,
    /// Rudder centre of pressure in the body frame, m. The report gives no position; default
    /// at the tail (x = -0.6 m) and 0.09 m below the axis (z down), where a rudder under the
    /// hull of radius 0.069 m with span 0.04 m would sit.
    pub rudder_position: [f64; 3],
    /// Cross-flow drag coefficient of the rudder plate (0 = ignored, as in the report).
    pub rudder_cd_cross: f64,
    /// Rudder lift astern as a fraction of the lift ahead (1 = as ahead).
    pub rudder_astern_factor: f64,
    /// Factor on the axial quadratic drag when moving astern (u < 0).
    pub astern_factor: f64,
    /// Factor on the heave quadratic drag when moving down (w > 0).
    pub heave_down_factor: f64,
    /// Body-x of the hull's cross-flow centre of pressure, m (0 = at CO).
    pub cross_flow_cp_x: f64,
    /// Linear damping on u, v, w: `[X_u, Y_v, Z_w]`, N s/m (negative).
    pub linear: [f64; 3],
    /// How the rudder's force follows its angle (default the report's linear law).
    #[serde(skip_serializing_if = "RudderLaw::is_linear")]
    pub rudder_law: RudderLaw,
}

/// How the rudder's force in a surge run follows the rudder angle `delta` (radians), with
/// `l = 1/2 rho A_R C_Ldelta` (N s^2/m^2; times the astern factor astern) and `u|u|`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "lowercase", deny_unknown_fields)]
pub enum RudderLaw {
    /// The report's surface model: `Y_R = -l delta`, `X_R = -l delta^2`, acting at the
    /// rudder position (`K = -z_R Y_R`, `M = z_R X_R`, `N = x_R Y_R`).
    #[default]
    Linear,
    /// The MMG standard method (Yasukawa & Yoshimura 2015, J Mar Sci Technol 20:37-52), with
    /// `C_Ldelta` as its lift-gradient coefficient `f_alpha` and no propeller: the normal
    /// force `F_N = l sin(delta)`, `X_R = -(1 - t_R) F_N sin(delta)`,
    /// `Y_R = -(1 + a_H) F_N cos(delta)`, `N_R = -(x_R + a_H x_H) F_N cos(delta)`; the
    /// rudder's height gives `K_R = -z_R Y_R` and `M_R = z_R X_R`.
    Mmg {
        /// Thrust-deduction factor of the rudder's drag, `t_R`.
        t_r: f64,
        /// Rudder force increase factor `a_H` (the hull's share of the side force).
        a_h: f64,
        /// Body x of the hull's induced side force `x_H`, m.
        x_h_m: f64,
    },
}

impl RudderLaw {
    /// The report's law (serialised only when another is chosen).
    pub fn is_linear(&self) -> bool {
        matches!(self, RudderLaw::Linear)
    }

    /// The force and moment coefficients `[X Y Z K M N]` on `u|u|` of a rudder at `delta`
    /// (radians) with lift coefficient `l` (N s^2/m^2) placed at `r` (body frame, m).
    pub fn surge_coefficients(&self, delta: f64, l: f64, r: [f64; 3]) -> [f64; 6] {
        match *self {
            RudderLaw::Linear => with_moment([-l * delta * delta, -l * delta, 0.0], r),
            RudderLaw::Mmg { t_r, a_h, x_h_m } => {
                let f_n = l * delta.sin();
                let x = -(1.0 - t_r) * f_n * delta.sin();
                let y = -(1.0 + a_h) * f_n * delta.cos();
                let n = -(r[0] + a_h * x_h_m) * f_n * delta.cos() - r[1] * x;
                [x, y, 0.0, -r[2] * y, r[2] * x, n]
            }
        }
    }
}

impl Default for DragModel {
    fn default() -> Self {
        let (span, chord) = (0.04, 0.07);
        let a = span / chord;
        DragModel {
            density: 1025.0,
            length: 1.2,
            diameter: 0.1375,
            cd_axial: 1.0,
            cd_cross: 0.8745,
            thruster_diameter: 0.1,
            thruster_cd: 0.9,
            rudder_chord: chord,
            rudder_span: span,
            rudder_cd: 0.01,
            rudder_cl_delta: 2.0 * PI * a / (2.0 + (a * a + 4.0).sqrt()),
            rudder_position: [-0.6, 0.0, 0.09],
            rudder_cd_cross: 0.0,
            rudder_astern_factor: 1.0,
            astern_factor: 1.0,
            heave_down_factor: 1.0,
            cross_flow_cp_x: 0.0,
            linear: [0.0; 3],
            rudder_law: RudderLaw::Linear,
        }
    }
}

/// Linear and quadratic force coefficients of one velocity axis and direction:
/// `tau = linear * nu_j + quadratic * nu_j |nu_j|`, components `[X Y Z K M N]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisCoefficients {
    /// Linear coefficients, N s/m (forces) and N s (moments).
    pub linear: [f64; 6],
    /// Quadratic coefficients, N s^2/m^2 (forces) and N s^2/m (moments).
    pub quadratic: [f64; 6],
}

impl AxisCoefficients {
    /// `tau` at the velocity component `nu_j`.
    pub fn force(&self, nu_j: f64) -> [f64; 6] {
        std::array::from_fn(|i| self.linear[i] * nu_j + self.quadratic[i] * nu_j * nu_j.abs())
    }
}

/// Add the moments about CO of a force coefficient vector acting at `r`.
fn with_moment(f: [f64; 3], r: [f64; 3]) -> [f64; 6] {
    let m = cross(r, f);
    [f[0], f[1], f[2], m[0], m[1], m[2]]
}

fn add(a: [f64; 6], b: [f64; 6]) -> [f64; 6] {
    std::array::from_fn(|i| a[i] + b[i])
}

impl DragModel {
    /// Hull frontal area pi d^2/4, m^2.
    pub fn frontal_area(&self) -> f64 {
        PI * self.diameter * self.diameter / 4.0
    }

    /// Hull cross-flow (planform) area L d, m^2.
    pub fn cross_area(&self) -> f64 {
        self.length * self.diameter
    }

    /// Rudder planform area, m^2.
    pub fn rudder_area(&self) -> f64 {
        self.rudder_chord * self.rudder_span
    }

    /// Coefficients of the model for motion along `axis` in `direction` at rudder angle
    /// `rudder` (radians; the report's sign: delta > 0 gives Y_R < 0 ahead).
    pub fn axis_coefficients(
        &self,
        rudder: f64,
        axis: VelocityAxis,
        direction: Direction,
    ) -> AxisCoefficients {
        let half_rho = 0.5 * self.density;
        let r_rud = self.rudder_position;
        let mut lin = [0.0; 6];
        let mut quad = [0.0; 6];
        match axis {
            VelocityAxis::U => {
                let thr_area = PI * self.thruster_diameter * self.thruster_diameter / 4.0;
                let mut q_axial = -half_rho
                    * (self.cd_axial * self.frontal_area()
                        + self.thruster_cd * thr_area
                        + self.rudder_cd * self.rudder_area());
                let mut lift = half_rho * self.rudder_area() * self.rudder_cl_delta;
                if direction == Direction::Negative {
                    q_axial *= self.astern_factor;
                    lift *= self.rudder_astern_factor;
                }
                quad[0] = q_axial;
                lin[0] = self.linear[0];
                // Rudder lift and induced drag act at the rudder.
                quad = add(
                    quad,
                    self.rudder_law.surge_coefficients(rudder, lift, r_rud),
                );
            }
            VelocityAxis::V => {
                let q_hull = -half_rho * self.cd_cross * self.cross_area();
                let hull = with_moment([0.0, q_hull, 0.0], [self.cross_flow_cp_x, 0.0, 0.0]);
                let q_rud = -half_rho * self.rudder_cd_cross * self.rudder_area() * rudder.cos();
                // The deflected plate's normal force has a component along x.
                let rud = with_moment([-q_rud * rudder.sin(), q_rud, 0.0], r_rud);
                quad = add(hull, rud);
                lin = with_moment([0.0, self.linear[1], 0.0], [self.cross_flow_cp_x, 0.0, 0.0]);
            }
            VelocityAxis::W => {
                let mut q_hull = -half_rho * self.cd_cross * self.cross_area();
                if direction == Direction::Positive {
                    q_hull *= self.heave_down_factor;
                }
                quad = with_moment([0.0, 0.0, q_hull], [self.cross_flow_cp_x, 0.0, 0.0]);
                lin = with_moment([0.0, 0.0, self.linear[2]], [self.cross_flow_cp_x, 0.0, 0.0]);
            }
        }
        AxisCoefficients {
            linear: lin,
            quadratic: quad,
        }
    }

    /// The translational damping force `[X Y Z K M N]` about CO at body velocity `uvw`
    /// (m/s, relative to the water), by superposition over the three axes as in the report.
    pub fn force(&self, rudder: f64, uvw: [f64; 3]) -> [f64; 6] {
        let mut tau = [0.0; 6];
        for axis in VelocityAxis::ALL {
            let nu = uvw[axis.index()];
            let c = self.axis_coefficients(rudder, axis, Direction::of(nu));
            tau = add(tau, c.force(nu));
        }
        tau
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surge_drag_matches_the_report_formula() {
        let m = DragModel::default();
        // F = 0.5 rho V^2 (Cd A) summed over hull, thruster and rudder, computed by hand.
        let a_hull = PI * 0.1375_f64.powi(2) / 4.0;
        let a_thr = PI * 0.1_f64.powi(2) / 4.0;
        let a_rud = 0.07 * 0.04;
        let v = 1.2;
        let expect = -0.5 * 1025.0 * v * v * (1.0 * a_hull + 0.9 * a_thr + 0.01 * a_rud);
        let tau = m.force(0.0, [v, 0.0, 0.0]);
        assert!((tau[0] - expect).abs() < 1e-12 * expect.abs());
        assert_eq!(tau[1], 0.0);
    }

    #[test]
    fn drag_opposes_motion_in_every_direction() {
        let m = DragModel {
            linear: [-1.0, -2.0, -3.0],
            astern_factor: 1.2,
            ..DragModel::default()
        };
        for axis in 0..3 {
            for s in [-1.0, 1.0] {
                let mut uvw = [0.0; 3];
                uvw[axis] = 0.7 * s;
                let tau = m.force(-0.1, uvw);
                assert!(tau[axis] * uvw[axis] < 0.0, "axis {axis} sign {s}");
            }
        }
    }

    #[test]
    fn rudder_side_force_and_yaw_moment_follow_the_surface_model() {
        let m = DragModel::default();
        let delta = (-10.0_f64).to_radians();
        let tau = m.force(delta, [1.0, 0.0, 0.0]);
        let y_r = -0.5 * 1025.0 * m.rudder_area() * m.rudder_cl_delta * delta;
        assert!((tau[1] - y_r).abs() < 1e-12);
        assert!((tau[5] - m.rudder_position[0] * y_r).abs() < 1e-12);
        assert!((tau[3] + m.rudder_position[2] * y_r).abs() < 1e-12);
    }

    #[test]
    fn the_mmg_rudder_law_follows_its_formulas() {
        let (t_r, a_h, x_h_m) = (0.3, 0.2, -0.45);
        let m = DragModel {
            rudder_law: RudderLaw::Mmg { t_r, a_h, x_h_m },
            ..DragModel::default()
        };
        let (delta, u) = ((-10.0_f64).to_radians(), 1.3);
        let tau = m.force(delta, [u, 0.0, 0.0]);
        let rudder_free = m.force(0.0, [u, 0.0, 0.0]);
        // Yasukawa & Yoshimura (2015), eqs. for X_R, Y_R, N_R, by hand.
        let f_n = 0.5 * 1025.0 * m.rudder_area() * m.rudder_cl_delta * u * u * delta.sin();
        let x_r = m.rudder_position[0];
        let expect = [
            -(1.0 - t_r) * f_n * delta.sin(),
            -(1.0 + a_h) * f_n * delta.cos(),
            0.0,
            m.rudder_position[2] * (1.0 + a_h) * f_n * delta.cos(),
            -m.rudder_position[2] * (1.0 - t_r) * f_n * delta.sin(),
            -(x_r + a_h * x_h_m) * f_n * delta.cos(),
        ];
        for i in 0..6 {
            let got = tau[i] - rudder_free[i];
            assert!(
                (got - expect[i]).abs() < 1e-12,
                "component {i}: {got} vs {}",
                expect[i]
            );
        }
        // Without interaction it is the linear law to third order in delta.
        let plain = DragModel {
            rudder_law: RudderLaw::Mmg {
                t_r: 0.0,
                a_h: 0.0,
                x_h_m: 0.0,
            },
            ..DragModel::default()
        };
        let small = 0.01;
        let a = plain.force(small, [1.0, 0.0, 0.0]);
        let lin = DragModel::default().force(small, [1.0, 0.0, 0.0]);
        assert!((a[1] - lin[1]).abs() < 1e-4 * lin[1].abs());
        assert!((a[5] - lin[5]).abs() < 1e-4 * lin[5].abs());
    }
}

/// Rotational damping `[K_p, M_q, N_r]` (N m s) and `[K_|p|p, M_|q|q, N_|r|r]` (N m s^2) of
/// the hull by strip theory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RotationalDamping {
    /// Linear terms `[K_p, M_q, N_r]`, N m s (negative).
    pub linear: [f64; 3],
    /// Quadratic terms `[K_|p|p, M_|q|q, N_|r|r]`, N m s^2 (negative).
    pub quadratic: [f64; 3],
}

/// Skin-friction coefficient used for roll damping (turbulent flat plate, Re ~ 1e6).
pub const ROLL_FRICTION_CF: f64 = 0.004;

impl DragModel {
    /// Strip theory for the cylinder: a section at x moving sideways at `x q` (or `x r`)
    /// has cross-flow drag `1/2 rho C_D d |x q| x q` per unit length, so
    /// `M_|q|q = N_|r|r = -1/2 rho C_D d * 2 (L/2)^4 / 4 = -rho C_D d L^4 / 64`; the linear
    /// sway damping per unit length `Y_v / L` gives `M_q = N_r = Y_v L^2 / 12`. Roll: skin
    /// friction on the wetted surface, `K_|p|p = -pi rho C_f r^4 L` ([`ROLL_FRICTION_CF`]),
    /// no linear term.
    pub fn rotational_damping(&self) -> RotationalDamping {
        let (l, d) = (self.length, self.diameter);
        let r = 0.5 * d;
        let quad = -self.density * self.cd_cross * d * l.powi(4) / 64.0;
        let lin_pitch = self.linear[2] * l * l / 12.0;
        let lin_yaw = self.linear[1] * l * l / 12.0;
        RotationalDamping {
            linear: [0.0, lin_pitch, lin_yaw],
            quadratic: [
                -PI * self.density * ROLL_FRICTION_CF * r.powi(4) * l,
                quad,
                quad,
            ],
        }
    }
}

#[cfg(test)]
mod strip_tests {
    use super::*;

    #[test]
    fn strip_theory_integrals_match_numeric_quadrature() {
        let m = DragModel::default();
        let (l, d) = (m.length, m.diameter);
        // Midpoint rule of -1/2 rho Cd d |x|^3 over the length.
        let n = 100_000;
        let dx = l / n as f64;
        let q: f64 = (0..n)
            .map(|k| {
                let x = -0.5 * l + (k as f64 + 0.5) * dx;
                -0.5 * m.density * m.cd_cross * d * x.abs().powi(3) * dx
            })
            .sum();
        let rd = m.rotational_damping();
        assert!((rd.quadratic[2] - q).abs() < 1e-8 * q.abs());
    }
}
