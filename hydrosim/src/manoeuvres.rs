//! The standard manoeuvres (ITTC Recommended Procedure 7.5-04-02-01, *Full Scale Manoeuvring
//! Trials*, and IMO MSC.137(76)'s explanatory notes for the definitions): the scenarios that
//! run them from a base scenario (its robot, damping and thrust), and what is measured on the
//! trajectories.
//!
//! Each starts with an approach: the heading autopilot holds the initial heading for
//! `approach_s` so that the robot runs straight at its steady speed; then the manoeuvre is
//! executed at `t_e = approach_s`.
//! - **Turning circle** (open loop): rudder to `delta` at `t_e`. Advance and transfer are the
//!   distances along and across the approach heading from the position at `t_e` when the
//!   heading has changed by 90 degrees; the tactical diameter is the transfer at 180. The
//!   steady turning diameter is `2 U / |r|` in the steady turn, the drift angle
//!   `atan2(-v, u)` there (positive with the bow inside the turn's velocity), the speed loss
//!   `1 - U / U_approach`.
//! - **Zig-zag** `delta/psi` (open loop): rudder `delta`, reversed each time the heading has
//!   turned `psi` from the approach heading. Measured: the initial turning time (to the
//!   first reversal), the first and second overshoot angles (the heading beyond `psi` after a
//!   reversal) and the time from execution to the end of the second overshoot.
//! - **Pull-out**: after a steady turn the rudder returns to 0; the yaw rate decays to 0 for
//!   a directionally stable robot, and stays (the residual yaw rate) for an unstable one.
//! - **Heading change** (closed loop): the autopilot is given a new heading at `t_e`.
//!   Measured: the overshoot and the time until the heading stays within 1 degree.

use crate::scenario::{Action, Event, Scenario};
use crate::sim::{Row, Trajectory};
use std::f64::consts::PI;

/// A manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Manoeuvre {
    /// Turning circle at rudder angle `rudder_deg`.
    TurningCircle {
        /// Rudder, degrees (this crate's sign: positive turns the bow to starboard).
        rudder_deg: f64,
    },
    /// Zig-zag `rudder_deg / switch_deg`.
    ZigZag {
        /// Rudder, degrees.
        rudder_deg: f64,
        /// Heading change that reverses the rudder, degrees.
        switch_deg: f64,
    },
    /// Pull-out: a turn at `rudder_deg` for `turn_s`, then the rudder to 0.
    PullOut {
        /// Rudder during the turn, degrees.
        rudder_deg: f64,
        /// Length of the turn, s.
        turn_s: f64,
    },
    /// Closed-loop heading change of `change_deg`.
    HeadingChange {
        /// Heading change, degrees.
        change_deg: f64,
    },
}

impl Manoeuvre {
    /// A short name for file names and tables.
    pub fn name(&self) -> String {
        let n = |v: f64| format!("{v}").replace('-', "m");
        match *self {
            Manoeuvre::TurningCircle { rudder_deg } => format!("turning-circle-{}", n(rudder_deg)),
            Manoeuvre::ZigZag {
                rudder_deg,
                switch_deg,
            } => format!("zigzag-{}-{}", n(rudder_deg), n(switch_deg)),
            Manoeuvre::PullOut { rudder_deg, .. } => format!("pull-out-{}", n(rudder_deg)),
            Manoeuvre::HeadingChange { change_deg } => {
                format!("heading-change-{}", n(change_deg))
            }
        }
    }

    /// The scenario that runs it from `base` (robot, damping, thrust and initial state
    /// kept; events replaced): approach for `approach_s`, then the manoeuvre for `run_s`.
    pub fn scenario(&self, base: &Scenario, approach_s: f64, run_s: f64) -> Scenario {
        let heading0 = base.initial.euler_deg[2];
        let ev = |t_s: f64, action: Action| Event { t_s, action };
        let thrust = base
            .events
            .iter()
            .find_map(|e| match e.action {
                Action::Thrust { thrust_n } => Some(thrust_n),
                _ => None,
            })
            .flatten()
            .unwrap_or(base.initial.thrust_n);
        let rudder = |deg: f64| Action::Rudder {
            angle_rad: deg.to_radians(),
        };
        let heading = |deg: f64| Action::Heading {
            heading_rad: deg.to_radians(),
        };
        let mut events = vec![
            ev(
                0.0,
                Action::Thrust {
                    thrust_n: Some(thrust),
                },
            ),
            ev(0.0, heading(heading0)),
        ];
        let t_e = approach_s;
        match *self {
            Manoeuvre::TurningCircle { rudder_deg } => events.push(ev(t_e, rudder(rudder_deg))),
            Manoeuvre::ZigZag {
                rudder_deg,
                switch_deg,
            } => events.push(ev(
                t_e,
                Action::Zigzag {
                    rudder_rad: rudder_deg.to_radians(),
                    switch_rad: switch_deg.to_radians(),
                },
            )),
            Manoeuvre::PullOut { rudder_deg, turn_s } => {
                events.push(ev(t_e, rudder(rudder_deg)));
                events.push(ev(t_e + turn_s, rudder(0.0)));
            }
            Manoeuvre::HeadingChange { change_deg } => {
                events.push(ev(t_e, heading(heading0 + change_deg)));
            }
        }
        Scenario {
            name: self.name(),
            description: format!("{} from {}", self.name(), base.name),
            duration_s: approach_s + run_s,
            events,
            ..base.clone()
        }
    }
}

/// The rows from `t_e` (s) on.
fn after(tr: &Trajectory, t_e: f64) -> Vec<Row> {
    tr.rows
        .iter()
        .filter(|r| r.t >= t_e - 1e-9)
        .copied()
        .collect()
}

/// Heading unwrapped along the trajectory, rad.
fn unwrapped_headings(rows: &[Row]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(rows.len());
    for r in rows {
        let psi = r.euler[2];
        let v = match out.last() {
            Some(&prev) => prev + crate::autopilot::angle_error(psi, prev),
            None => psi,
        };
        out.push(v);
    }
    out
}

/// Linear interpolation of `f` at the first row where `g` reaches `level` (from below).
fn at_level(rows: &[Row], g: &[f64], level: f64, f: impl Fn(&Row) -> f64) -> Option<f64> {
    (1..rows.len()).find_map(|k| {
        (g[k - 1] < level && g[k] >= level).then(|| {
            let w = (level - g[k - 1]) / (g[k] - g[k - 1]);
            (1.0 - w) * f(&rows[k - 1]) + w * f(&rows[k])
        })
    })
}

/// What a turning circle measured; lengths in m, angles in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurningCircle {
    /// Advance at 90 degrees of heading change (None if not reached).
    pub advance: Option<f64>,
    /// Transfer at 90 degrees.
    pub transfer: Option<f64>,
    /// Tactical diameter: the transfer at 180 degrees.
    pub tactical_diameter: Option<f64>,
    /// Steady turning diameter `2 U / |r|` over the last 10 % of the run.
    pub steady_diameter: f64,
    /// Drift angle in the steady turn, degrees.
    pub drift_deg: f64,
    /// Speed loss in the steady turn, fraction of the approach speed.
    pub speed_loss: f64,
    /// Steady yaw rate, rad/s.
    pub yaw_rate: f64,
    /// Approach speed, m/s.
    pub approach_speed: f64,
}

fn speed(r: &Row) -> f64 {
    r.state.velocity[0].hypot(r.state.velocity[1])
}

/// Measure a turning circle executed at `t_e` (s).
pub fn turning_circle(tr: &Trajectory, t_e: f64) -> Option<TurningCircle> {
    let rows = after(tr, t_e);
    let first = rows.first()?;
    let psi = unwrapped_headings(&rows);
    let (psi0, p0) = (psi[0], first.state.position_m);
    let side = if rows.last()?.state.velocity[5] >= 0.0 {
        1.0
    } else {
        -1.0
    };
    let turned: Vec<f64> = psi.iter().map(|p| side * (p - psi0)).collect();
    let (c, s) = (psi0.cos(), psi0.sin());
    let along = |r: &Row| (r.state.position_m[0] - p0[0]) * c + (r.state.position_m[1] - p0[1]) * s;
    let across = |r: &Row| {
        side * (-(r.state.position_m[0] - p0[0]) * s + (r.state.position_m[1] - p0[1]) * c)
    };
    let steady = &rows[rows.len() - rows.len() / 10 - 1..];
    let mean = |f: &dyn Fn(&Row) -> f64| steady.iter().map(f).sum::<f64>() / steady.len() as f64;
    let u_st = mean(&speed);
    let r_st = mean(&|r: &Row| r.state.velocity[5]);
    let drift = mean(&|r: &Row| (-r.state.velocity[1] * side).atan2(r.state.velocity[0]));
    Some(TurningCircle {
        advance: at_level(&rows, &turned, PI / 2.0, along),
        transfer: at_level(&rows, &turned, PI / 2.0, across),
        tactical_diameter: at_level(&rows, &turned, PI, across),
        steady_diameter: 2.0 * u_st / r_st.abs().max(1e-12),
        drift_deg: drift.to_degrees(),
        speed_loss: 1.0 - u_st / speed(first),
        yaw_rate: r_st,
        approach_speed: speed(first),
    })
}

/// What a zig-zag measured; angles in degrees, times in s from execution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZigZag {
    /// Time to the first reversal (initial turning time).
    pub initial_turning_time: Option<f64>,
    /// First overshoot angle.
    pub first_overshoot: Option<f64>,
    /// Second overshoot angle.
    pub second_overshoot: Option<f64>,
    /// Time to the end of the second overshoot (the heading's second extreme).
    pub time_to_second_extreme: Option<f64>,
}

/// Measure a zig-zag of switch angle `switch_deg` executed at `t_e` with the first rudder to
/// the side of `sign` (+1: starboard).
pub fn zigzag(tr: &Trajectory, t_e: f64, switch_deg: f64, sign: f64) -> ZigZag {
    let rows = after(tr, t_e);
    let psi = unwrapped_headings(&rows);
    let Some(&psi0) = psi.first() else {
        return ZigZag {
            initial_turning_time: None,
            first_overshoot: None,
            second_overshoot: None,
            time_to_second_extreme: None,
        };
    };
    let turned: Vec<f64> = psi.iter().map(|p| sign * (p - psi0).to_degrees()).collect();
    let n = rows.len();
    // The reversals: the heading reaches +switch, then -switch, then +switch again.
    let reach = |from: usize, up: bool| {
        (from.max(1)..n).find(|&k| {
            if up {
                turned[k] >= switch_deg
            } else {
                turned[k] <= -switch_deg
            }
        })
    };
    let k1 = reach(1, true);
    let k2 = k1.and_then(|k| reach(k, false));
    let k3 = k2.and_then(|k| reach(k, true)).unwrap_or(n);
    // The heading's extreme between two reversals, and where it is.
    let extreme = |a: usize, b: usize, s: f64| {
        (a..b)
            .map(|k| (k, s * turned[k]))
            .max_by(|x, y| x.1.total_cmp(&y.1))
    };
    let first = k1.and_then(|a| extreme(a, k2.unwrap_or(n), 1.0));
    let second = k2.and_then(|a| extreme(a, k3, -1.0));
    ZigZag {
        initial_turning_time: k1.map(|k| rows[k].t - t_e),
        first_overshoot: first.map(|(_, v)| v - switch_deg),
        second_overshoot: second.map(|(_, v)| v - switch_deg),
        time_to_second_extreme: second.map(|(k, _)| rows[k].t - t_e),
    }
}

/// The yaw rate left after the rudder returned to 0 at `t_0` (rad/s), averaged over the last
/// 10 % of the rows from `t_0`: 0 for a directionally stable robot. `None` when the run
/// ends before `t_0`.
pub fn residual_yaw_rate(tr: &Trajectory, t_0: f64) -> Option<f64> {
    let rows = after(tr, t_0);
    let tail = rows.get(rows.len().checked_sub(rows.len() / 10 + 1)?..)?;
    Some(tail.iter().map(|r| r.state.velocity[5]).sum::<f64>() / tail.len() as f64)
}

/// What a closed-loop heading change measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingChange {
    /// Overshoot beyond the new heading, degrees.
    pub overshoot_deg: f64,
    /// Time from the command until the heading stays within 1 degree, s (None if never).
    pub settling_time: Option<f64>,
}

/// Measure a heading change of `change_deg` commanded at `t_e`. The error is wrapped (a 180
/// degree change may go either way); the overshoot is the error beyond the target after the
/// heading first reaches it, in the direction the robot turned.
pub fn heading_change(tr: &Trajectory, t_e: f64, change_deg: f64) -> HeadingChange {
    let rows = after(tr, t_e);
    let psi0 = rows.first().map(|r| r.euler[2]).unwrap_or(0.0);
    let target = psi0 + change_deg.to_radians();
    let err: Vec<f64> = rows
        .iter()
        .map(|r| crate::autopilot::angle_error(r.euler[2], target).to_degrees())
        .collect();
    // The direction of the turn: the first clear yaw rate.
    let dir = rows
        .iter()
        .map(|r| r.state.velocity[5])
        .find(|r| r.abs() > 1e-3)
        .map(f64::signum)
        .unwrap_or(1.0);
    let reached = (1..err.len()).find(|&k| dir * err[k - 1] < 0.0 && dir * err[k] >= 0.0);
    let overshoot = reached
        .map(|k0| err[k0..].iter().map(|e| dir * e).fold(0.0, f64::max))
        .unwrap_or(0.0);
    let last_out = err.iter().rposition(|e| e.abs() > 1.0);
    let settling_time = match last_out {
        Some(k) if k + 1 < rows.len() => Some(rows[k + 1].t - t_e),
        Some(_) => None,
        // Within 1 degree all along (no rows: nothing measured).
        None => rows.first().map(|_| 0.0),
    };
    HeadingChange {
        overshoot_deg: overshoot,
        settling_time,
    }
}
