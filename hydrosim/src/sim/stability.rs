//! Straight-line (directional) stability in the horizontal plane, two ways.
//!
//! 1. The criterion from the sway-yaw derivatives (Abkowitz; Fossen 2021, sec. 7): with
//!    `A = d(tau_hydro - C_RB(nu) nu - C_A(nu) nu) / d(v, r)` about straight running (the
//!    hydrodynamic forces with the lift terms, and the rigid-body and added-mass Coriolis
//!    terms, so the Munk moment is in `N_v`),
//!    `C = Y_v N_r' - N_v Y_r'` = det A, where `Y_r' = Y_r - m u` and `N_r' = N_r - m x_g u`
//!    hold the Coriolis terms. With the 2x2 mass block `M` (rigid body plus added mass)
//!    positive definite, straight running is stable when `C > 0` and `tr(M^-1 A) < 0`; the
//!    eigenvalues of `M^-1 A` are the reduced model's.
//! 2. The eigenvalues of the simulator's own linearisation: central differences of
//!    [`Model::derivative`] in v and r, read in v-dot and r-dot. That includes every coupling
//!    the 6-DoF model has (sway-roll through the centre of gravity, the restoring terms); it
//!    must give the same verdict.
//!
//! Derivatives are taken at the given state with steps of 1e-6 (m/s, rad/s), so a term that
//! is not smooth at v = r = 0 (a `v |v|` drag) contributes its one-sided slope 0.

use super::model::Model;
use super::types::{Commands, SimError};
use crate::dynamics;
use crate::state::State;

/// A complex number `re + i im`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

/// The sway-yaw linearisation about a straight-running state.
#[derive(Debug, Clone, PartialEq)]
pub struct StraightRunning {
    /// Surge speed, m/s.
    pub speed: f64,
    /// Sway-yaw mass block `[[m_22, m_26], [m_62, m_66]]` (rigid body plus added mass), kg,
    /// kg m, kg m^2.
    pub mass: [[f64; 2]; 2],
    /// `[[Y_v, Y_r'], [N_v, N_r']]`: N s/m, N s, N s, N m s (Coriolis terms included).
    pub derivatives: [[f64; 2]; 2],
    /// `C = Y_v N_r' - N_v Y_r'`, N^2 s^2 (> 0 with `trace < 0`: stable).
    pub criterion: f64,
    /// Eigenvalues of `M^-1 A`, 1/s.
    pub reduced_eigenvalues: [Complex; 2],
    /// Eigenvalues of the simulator's finite-difference Jacobian of (v-dot, r-dot) in (v, r),
    /// 1/s.
    pub model_eigenvalues: [Complex; 2],
}

impl StraightRunning {
    /// The criterion's verdict: stable when `C > 0` and `tr(M^-1 A) < 0`.
    pub fn criterion_says_stable(&self) -> bool {
        self.criterion > 0.0 && self.reduced_eigenvalues.iter().all(|l| l.re < 0.0)
    }
    /// The simulator's verdict: both eigenvalues in the left half-plane.
    pub fn model_says_stable(&self) -> bool {
        self.model_eigenvalues.iter().all(|l| l.re < 0.0)
    }
    /// One line for a report.
    pub fn summary(&self) -> String {
        let e = |l: &[Complex; 2]| {
            l.iter()
                .map(|c| {
                    if c.im == 0.0 {
                        format!("{:.4}", c.re)
                    } else {
                        format!("{:.4}{:+.4}i", c.re, c.im)
                    }
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "straight running at {:.3} m/s: C = Y_v N_r' - N_v Y_r' = {:.4} ({}); Y_v {:.3} N s/m, Y_r' {:.3} N s, N_v {:.3} N s, N_r' {:.3} N m s; eigenvalues {} 1/s (derivatives), {} 1/s (simulator)",
            self.speed,
            self.criterion,
            if self.criterion_says_stable() { "stable" } else { "unstable" },
            self.derivatives[0][0],
            self.derivatives[0][1],
            self.derivatives[1][0],
            self.derivatives[1][1],
            e(&self.reduced_eigenvalues),
            e(&self.model_eigenvalues)
        )
    }
}

/// Eigenvalues of a 2x2 matrix.
pub fn eigenvalues2(a: [[f64; 2]; 2]) -> [Complex; 2] {
    let tr = a[0][0] + a[1][1];
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let disc = 0.25 * tr * tr - det;
    if disc >= 0.0 {
        let s = disc.sqrt();
        [
            Complex {
                re: 0.5 * tr + s,
                im: 0.0,
            },
            Complex {
                re: 0.5 * tr - s,
                im: 0.0,
            },
        ]
    } else {
        let s = (-disc).sqrt();
        [
            Complex {
                re: 0.5 * tr,
                im: s,
            },
            Complex {
                re: 0.5 * tr,
                im: -s,
            },
        ]
    }
}

const STEP: f64 = 1e-6;

impl Model {
    /// The hydrodynamic forces with lift, minus the rigid-body and added-mass Coriolis
    /// terms: what the sway-yaw derivatives are derivatives of.
    pub(super) fn manoeuvring_forces(&self, y: &State) -> Result<[f64; 6], SimError> {
        let mp = self.robot.mass_properties(y.ballast_kg, y.battery_x_m);
        let m_rb = dynamics::rigid_body_mass(mp.mass, mp.cog, mp.inertia);
        let cr = dynamics::coriolis_force(&m_rb, &y.velocity);
        let ca = self.added_mass_coriolis(&y.velocity);
        let d = self.damping(y)?;
        Ok(std::array::from_fn(|i| d[i] - cr[i] - ca[i]))
    }

    /// Linearise sway and yaw about `y` (straight running: v = r = 0, the surge speed and
    /// depth as given) with the commands `c`.
    pub fn straight_running(&self, y: &State, c: &Commands) -> Result<StraightRunning, SimError> {
        let mp = self.robot.mass_properties(y.ballast_kg, y.battery_x_m);
        let m_rb = dynamics::rigid_body_mass(mp.mass, mp.cog, mp.inertia);
        let (iv, ir) = (1, 5);
        let m = |i: usize, j: usize| m_rb[i][j] + self.added_mass[i][j];
        let mass = [[m(iv, iv), m(iv, ir)], [m(ir, iv), m(ir, ir)]];
        let perturbed = |k: usize, h: f64| {
            let mut s = *y;
            s.velocity[k] += h;
            s
        };
        let mut a = [[0.0; 2]; 2];
        let mut jac = [[0.0; 2]; 2];
        for (col, k) in [iv, ir].into_iter().enumerate() {
            let (yp, ym) = (perturbed(k, STEP), perturbed(k, -STEP));
            let (fp, fm) = (self.manoeuvring_forces(&yp)?, self.manoeuvring_forces(&ym)?);
            let (dp, dm) = (self.derivative(0.0, &yp, c)?, self.derivative(0.0, &ym, c)?);
            for (row, i) in [iv, ir].into_iter().enumerate() {
                a[row][col] = (fp[i] - fm[i]) / (2.0 * STEP);
                jac[row][col] = (dp.velocity[i] - dm.velocity[i]) / (2.0 * STEP);
            }
        }
        let det_m = mass[0][0] * mass[1][1] - mass[0][1] * mass[1][0];
        let inv = [
            [mass[1][1] / det_m, -mass[0][1] / det_m],
            [-mass[1][0] / det_m, mass[0][0] / det_m],
        ];
        let reduced: [[f64; 2]; 2] = std::array::from_fn(|i| {
            std::array::from_fn(|j| inv[i][0] * a[0][j] + inv[i][1] * a[1][j])
        });
        Ok(StraightRunning {
            speed: y.velocity[0],
            mass,
            derivatives: a,
            criterion: a[0][0] * a[1][1] - a[0][1] * a[1][0],
            reduced_eigenvalues: eigenvalues2(reduced),
            model_eigenvalues: eigenvalues2(jac),
        })
    }
}
