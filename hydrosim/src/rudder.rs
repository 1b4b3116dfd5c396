//! Candidate rudders: the rudder model fitted from a batch
//! ([`crate::coefficients::rudder_model`]) scaled to another planform, position and stop, so
//! that a rudder that was never run in CFD can be flown.
//!
//! A model flown with a [`CandidateRudder`] takes the coefficient file's sets at rudder 0
//! (the hull with the present rudder straight) and adds, in body axes about CO:
//!
//! 1. **The rudder's normal force at its effective angle**, in the MMG form fitted from the
//!    batch: `tau_c = beta_c' q_R g_c`, with `q_R = 1/2 rho (u_R^2 + v_R^2)`,
//!    `g = s(alpha_R) cos(delta)` for Y, K, N and `s(alpha_R) sin(delta)` for X, M, `s` the
//!    sine limited at the candidate's stall angle, and the effective angle
//!    `alpha_R = delta + atan2(gamma_R v_R, |u_R|)` from the local inflow at the rudder
//!    (`u_R = u + q z_R - r y_R`, `v_R = v + r x_R - p z_R`; MMG's `gamma_R` the flow
//!    straightening, 1 in free stream). At zero drift this is the fitted increment
//!    `beta_c q g_c(delta)`; under way it is the rudder's own share of the sway and yaw
//!    derivatives, which makes an aft rudder stabilise and a forward one destabilise straight
//!    running. Astern (`u < 0`) only the fitted increment at `q = 1/2 rho u|u|` is used.
//!
//!    The fitted `beta_c` are scaled to the candidate. With `own = A_R f_alpha(Lambda)` the
//!    rudder's own normal-force coefficient (m^2), `k = own_c / own_0` (candidate over the
//!    planform the batch was fitted with), the side-force sign `s_Y` of the fit and
//!    `x_0, z_0` the present rudder's position:
//!    - [`Interaction::Kept`]: the hull-rudder interaction factors `1 + a_H`, `1 - t_R` and
//!      `a_H x_H` as fitted: `beta_Y' = k beta_Y`, `beta_X' = k beta_X`,
//!      `beta_N' = k beta_N + (x_c - x_0) s_Y own_c` (MMG's `N_R = -(x_R + a_H x_H) F_N cos`
//!      at the new `x_R`);
//!    - [`Interaction::RudderOnly`]: only the rudder's own force changes, the hull's induced
//!      share of the present rudder staying as fitted: `beta_Y' = beta_Y + s_Y (own_c - own_0)`,
//!      `beta_X' = beta_X - (own_c - own_0)`, `beta_N' = beta_N + s_Y (own_c x_c - own_0 x_0)`.
//!
//!    Both give the fitted model back for the present rudder. The heights of the fitted roll
//!    and pitch moments (`-beta_K / beta_Y`, `beta_M / beta_X`) move with the candidate's
//!    `z`. `f_alpha` is Fujii's or the lifting line's ([`SlopeFormula`]): the model-form
//!    range of the scaling, with `gamma_R` ([`Scaling::drift_factor`]).
//! 2. **The drag that changes with the planform**: the section drag
//!    `X = -1/2 rho C_D0 (A_c - A_0) u|u|`, and the plate's cross-flow drag in the local
//!    cross-flow `v + r x - p z`, the candidate's added and the present rudder's (which the
//!    sway sets hold) taken off.
//!
//! The model's analytic rudder lift ([`crate::lift`]) is off while a candidate flies: item 1
//! holds the rudder's lift at drift.

use crate::coefficients::rudder_model::{fujii_lift_slope, RudderFit, RudderForm, RudderGeometry};
use crate::frame::{Direction, ForceComponent};
use crate::lift::lifting_line_slope;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// The aspect-ratio formula of the rudder's lift-gradient coefficient `f_alpha`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SlopeFormula {
    /// Fujii's `6.13 Lambda / (Lambda + 2.25)` (the MMG standard method's).
    Fujii,
    /// The lifting line `[1/(2 pi 0.9) + 1/(pi Lambda)]^-1` (Prestero 2001, eq. 4.30).
    LiftingLine,
}

impl SlopeFormula {
    /// Both formulas, in the page's order.
    pub const ALL: [SlopeFormula; 2] = [SlopeFormula::Fujii, SlopeFormula::LiftingLine];

    /// `f_alpha` per radian at effective aspect ratio `lambda`.
    pub fn slope(self, lambda: f64) -> f64 {
        match self {
            SlopeFormula::Fujii => fujii_lift_slope(lambda),
            SlopeFormula::LiftingLine => lifting_line_slope(lambda),
        }
    }

    /// A name for tables.
    pub fn name(self) -> &'static str {
        match self {
            SlopeFormula::Fujii => "Fujii",
            SlopeFormula::LiftingLine => "lifting line",
        }
    }
}

/// How the fitted hull-rudder interaction carries over to a candidate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interaction {
    /// `1 + a_H`, `1 - t_R` and `a_H x_H` as fitted: the hull's share scales with the rudder.
    Kept,
    /// The hull's induced share stays that of the present rudder; only the rudder's own force
    /// `A_R f_alpha` changes.
    RudderOnly,
}

impl Interaction {
    /// Both, in the page's order.
    pub const ALL: [Interaction; 2] = [Interaction::Kept, Interaction::RudderOnly];

    /// A name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Interaction::Kept => "interaction kept",
            Interaction::RudderOnly => "rudder only",
        }
    }
}

/// A rudder to be flown: planform, place, stop and rate. Body frame, CO origin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RudderDesign {
    /// Chord, m.
    pub chord_m: f64,
    /// Span (height), m.
    pub span_m: f64,
    /// Effective aspect ratio (absent: span / chord).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aspect_ratio: Option<f64>,
    /// Centre of pressure, body x (forward), y, z (down), m.
    pub position_m: [f64; 3],
    /// Stop angle, degrees (the turning circle is run at it).
    pub stop_deg: f64,
    /// Rate limit, degrees per second.
    pub rate_deg_s: f64,
    /// Section stall angle, degrees.
    pub stall_deg: f64,
}

impl RudderDesign {
    /// Planform area `A_R`, m^2.
    pub fn area_m2(&self) -> f64 {
        self.chord_m * self.span_m
    }

    /// The effective aspect ratio: as given, else span / chord.
    pub fn lambda(&self) -> f64 {
        self.aspect_ratio.unwrap_or(self.span_m / self.chord_m)
    }

    /// The planform as the rudder model names it.
    pub fn geometry(&self) -> RudderGeometry {
        RudderGeometry {
            chord_m: self.chord_m,
            span_m: self.span_m,
            aspect_ratio: self.aspect_ratio,
        }
    }

    /// Why the design cannot be flown: the planform's own checks, a finite position within
    /// 1 km, a stop from 1 to 90 degrees, a rate above 0 and a stall angle from 1 to 89.
    pub fn check(&self) -> Result<(), String> {
        self.geometry().check()?;
        if self
            .position_m
            .iter()
            .any(|v| !(v.is_finite() && v.abs() <= 1e3))
        {
            return Err(format!(
                "position_m must be finite body coordinates within 1 km, found {:?}",
                self.position_m
            ));
        }
        let within = |v: f64, lo: f64, hi: f64| v.is_finite() && (lo..=hi).contains(&v);
        if !within(self.stop_deg, 1.0, 90.0) {
            return Err(format!(
                "stop_deg must be from 1 to 90 degrees, found {:?}",
                self.stop_deg
            ));
        }
        if !(self.rate_deg_s.is_finite() && self.rate_deg_s > 0.0 && self.rate_deg_s <= 1e4) {
            return Err(format!(
                "rate_deg_s must be above 0 and at most 1e4 degrees per second, found {:?}",
                self.rate_deg_s
            ));
        }
        if !within(self.stall_deg, 1.0, 89.0) {
            return Err(format!(
                "stall_deg must be from 1 to 89 degrees, found {:?}",
                self.stall_deg
            ));
        }
        Ok(())
    }
}

/// The drag coefficients of the planform's change.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlanformDrag {
    /// Section (profile) drag coefficient at zero angle on the planform area (default 0.016,
    /// a 15 % thick section at a chord Reynolds number near 1e5).
    pub section_cd: f64,
    /// Cross-flow drag coefficient of the plate (default 1.1: a flat plate of low aspect
    /// ratio broadside on, Hoerner 1965, ch. 3).
    pub cross_flow_cd: f64,
}

impl Default for PlanformDrag {
    fn default() -> Self {
        PlanformDrag {
            section_cd: 0.016,
            cross_flow_cd: 1.1,
        }
    }
}

/// A model-form choice of the scaling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaling {
    /// The aspect-ratio formula.
    pub formula: SlopeFormula,
    /// How the interaction carries over.
    pub interaction: Interaction,
    /// The factor `gamma_R` on the drift the rudder sees, `v_R`: below 1 MMG's flow
    /// straightening by the hull ahead (ships' aft rudders 0.4 to 0.6, Yasukawa & Yoshimura
    /// 2015); above 1 a lift at drift steeper than the fitted one at deflection (the bare
    /// rudder's lifting line, which the simulator's lift at drift uses, is 1.5 times the
    /// example's fitted `C_Y / A_R`). 1: the fitted slope in the free stream.
    pub drift_factor: f64,
}

impl Default for Scaling {
    /// Fujii's formula with the interaction kept (the MMG standard method), the fitted
    /// slope at drift (`gamma_R = 1`).
    fn default() -> Self {
        Scaling {
            formula: SlopeFormula::Fujii,
            interaction: Interaction::Kept,
            drift_factor: 1.0,
        }
    }
}

/// The present rudder: the planform the batch was fitted with and where it sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PresentRudder {
    /// Its planform (the coefficient file's `rudder` geometry).
    pub geometry: RudderGeometry,
    /// Its centre of pressure, body frame, m.
    pub position_m: [f64; 3],
}

/// The fitted increments of one surge direction, scaled: `beta_c'` per component (0 where
/// the fit has no term).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Scaled {
    beta: [f64; 6],
}

/// A candidate rudder ready to fly: the scaled increments ahead and astern, the effective
/// angle lift, and the drag differences.
#[derive(Debug, Clone, PartialEq)]
pub struct CandidateRudder {
    /// The design flown.
    pub design: RudderDesign,
    /// The scaling's model-form choice.
    pub scaling: Scaling,
    ahead: Option<Scaled>,
    astern: Option<Scaled>,
    stall_rad: f64,
    present: PresentRudder,
    drag: PlanformDrag,
    density: f64,
}

/// Each fitted component's coefficient `beta_c`, perturbed by `z_c` standard errors
/// (`z[c]`, 0 for the nominal fit).
fn fitted_beta(fit: &RudderFit, z: &[f64; 6]) -> [f64; 6] {
    let mut beta = [0.0; 6];
    for t in &fit.terms {
        let c = t.component.index();
        beta[c] = t.coefficient + z[c] * t.std_error;
    }
    beta
}

/// Scale one direction's fitted `beta` (file's sign) to `design`.
fn scale(beta: [f64; 6], present: &PresentRudder, d: &RudderDesign, s: Scaling) -> Scaled {
    let (x, y, k_, m, n) = (0, 1, 3, 4, 5);
    let g0 = present.geometry;
    let own0 = g0.area_m2() * s.formula.slope(g0.lambda());
    let ownc = d.area_m2() * s.formula.slope(d.lambda());
    let (x0, z0) = (present.position_m[0], present.position_m[2]);
    let (xc, zc) = (d.position_m[0], d.position_m[2]);
    let s_y = if beta[y] != 0.0 {
        beta[y].signum()
    } else {
        -1.0
    };
    let mut out = [0.0; 6];
    match s.interaction {
        Interaction::Kept => {
            let k = ownc / own0;
            out[y] = k * beta[y];
            out[x] = k * beta[x];
            out[n] = k * beta[n] + (xc - x0) * s_y * ownc;
        }
        Interaction::RudderOnly => {
            out[y] = beta[y] + s_y * (ownc - own0);
            out[x] = beta[x] - (ownc - own0);
            out[n] = beta[n] + s_y * (ownc * xc - own0 * x0);
        }
    }
    // The fitted heights of the roll and pitch moments, moved with the candidate's z.
    let h_k = if beta[y] != 0.0 {
        -beta[k_] / beta[y]
    } else {
        z0
    };
    let h_m = if beta[x] != 0.0 {
        beta[m] / beta[x]
    } else {
        z0
    };
    out[k_] = -(h_k + zc - z0) * out[y];
    out[m] = (h_m + zc - z0) * out[x];
    Scaled { beta: out }
}

/// `sin(a)` up to the stall angle, then falling linearly to 0 at 90 degrees; odd in `a`.
fn stalled_sine(a: f64, stall: f64) -> f64 {
    let m = a.abs().min(FRAC_PI_2);
    let s = if m <= stall {
        m.sin()
    } else {
        stall.sin() * (FRAC_PI_2 - m) / (FRAC_PI_2 - stall)
    };
    s * a.signum()
}

impl CandidateRudder {
    /// The candidate `design` from the file's fitted rudder models `fits` (one per surge
    /// direction), with the coefficients moved by `z` standard errors per direction
    /// (`[ahead, astern]`, component-indexed; zeros for the fit itself). Errors: no fit
    /// ahead, or an invalid design.
    pub fn new(
        fits: &[RudderFit],
        present: PresentRudder,
        design: &RudderDesign,
        scaling: Scaling,
        drag: PlanformDrag,
        density: f64,
        z: &[[f64; 6]; 2],
    ) -> Result<Self, String> {
        design.check()?;
        let of = |d: Direction, z: &[f64; 6]| {
            fits.iter()
                .find(|f| f.direction == d)
                .map(|f| scale(fitted_beta(f, z), &present, design, scaling))
        };
        let ahead = of(Direction::Positive, &z[0]);
        if ahead.is_none() {
            return Err("the coefficient file has no rudder model ahead (its `rudder` section needs surge runs at two or more rudder angles at one speed)".into());
        }
        Ok(CandidateRudder {
            design: design.clone(),
            scaling,
            ahead,
            astern: of(Direction::Negative, &z[1]),
            stall_rad: design.stall_deg.to_radians(),
            present,
            drag,
            density,
        })
    }

    /// The scaled coefficient `beta_c'` ahead of component `c` (m^2 for forces, m^3 for
    /// moments; the file's rudder sign).
    pub fn beta_ahead(&self, c: ForceComponent) -> f64 {
        self.ahead.map_or(0.0, |s| s.beta[c.index()])
    }

    /// +1 when a positive rudder angle turns the bow to starboard ahead (`beta_N' > 0`), -1
    /// when to port: the side of the scaled yaw moment, which a forward rudder flips.
    pub fn turn_sign(&self) -> f64 {
        if self.beta_ahead(ForceComponent::N) < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// +1 when a positive rudder angle pushes the rudder to port ahead (`beta_Y' < 0`), -1
    /// to starboard.
    pub fn push_sign(&self) -> f64 {
        if self.beta_ahead(ForceComponent::Y) > 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// The rudder's force and the drag differences `[X Y Z K M N]` (N, N m) about CO at
    /// body velocity `nu` and rudder angle `delta` (rad, the coefficient file's sign).
    pub fn force(&self, nu: [f64; 6], delta: f64) -> [f64; 6] {
        let mut tau = self.normal_force(nu, delta);
        let u = nu[0];
        let (ac, a0) = (self.design.area_m2(), self.present.geometry.area_m2());
        tau[0] -= 0.5 * self.density * self.drag.section_cd * (ac - a0) * u * u.abs();
        for (area, sign, p) in [
            (ac, 1.0, self.design.position_m),
            (a0, -1.0, self.present.position_m),
        ] {
            let [xr, _, zr] = p;
            let vr = nu[1] + nu[5] * xr - nu[3] * zr;
            let y = -sign * 0.5 * self.density * self.drag.cross_flow_cd * area * vr * vr.abs();
            tau[1] += y;
            tau[3] += -zr * y;
            tau[5] += xr * y;
        }
        tau
    }

    /// Item 1 of the module: the scaled normal force at the effective angle ahead, the
    /// fitted increment astern.
    fn normal_force(&self, nu: [f64; 6], delta: f64) -> [f64; 6] {
        let [u, v, _, p, q, r] = nu;
        let [xr, yr, zr] = self.design.position_m;
        let (scaled, q_r, alpha) = if u >= 0.0 {
            let ur = u + q * zr - r * yr;
            let vr = self.scaling.drift_factor * (v + r * xr - p * zr);
            // The drift turns the effective angle the way the rudder pushes.
            let alpha = delta + self.push_sign() * vr.atan2(ur.abs());
            (self.ahead, 0.5 * self.density * (ur * ur + vr * vr), alpha)
        } else {
            (self.astern, 0.5 * self.density * u * u.abs(), delta)
        };
        let mut tau = [0.0; 6];
        let Some(s) = scaled else {
            return tau;
        };
        let sine = stalled_sine(alpha, self.stall_rad);
        for c in ForceComponent::ALL {
            let g = match RudderForm::of(c) {
                Some(RudderForm::SinCos) => sine * delta.cos(),
                Some(RudderForm::SinSquared) => sine * delta.sin(),
                None => 0.0,
            };
            tau[c.index()] = s.beta[c.index()] * q_r * g;
        }
        tau
    }
}

#[cfg(test)]
mod tests;
