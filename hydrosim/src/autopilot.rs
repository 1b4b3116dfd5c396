//! Feedback: a heading autopilot (PID with yaw-rate feedback on the rudder) and depth and
//! pitch holds (on the ballast pump and the moving battery), engaged by scenario events.
//!
//! **Heading.** `delta_c = -(K_p e + K_i int e dt + K_d r)`, `e` the heading error wrapped to
//! (-pi, pi], clamped to the rudder's limit; the rudder follows `delta_c` as a first-order
//! servo of time constant `servo_time_s`, at most at its rate limit. The integral stops while
//! the command is saturated (anti-windup). Default gains by pole placement on Nomoto's
//! first-order yaw model `I r' = N_r' r + N_delta delta` (Fossen 2021, *Handbook of Marine
//! Craft Hydrodynamics and Motion Control*, 2nd ed., sec. 15.3): `K_p = omega_n^2 I /
//! N_delta`, `K_d = (2 zeta omega_n I + N_r') / N_delta`, `K_i = omega_n K_p / 10`, with `I`
//! (rigid body plus added mass), `N_r'` (yaw damping with its Coriolis terms) and `N_delta`
//! taken from the model itself at the design speed.
//!
//! **Depth** (positive down): pump rate `K_p (z_d - z) - K_d z' - K_w W / g` (water in makes
//! the robot sink), within the pump's rate and the tank's capacity, `W` the net weight
//! (weight minus buoyancy, N, known to the model from the ballast and the buoyancy table).
//! The pump integrates its rate into weight, so without the `W` term the loop
//! `m z''' = g (K_p e - K_d z')` is a triple integrator that PD cannot damp. With it, and
//! `m` the heave mass (rigid body plus added mass), drag neglected, the closed loop is
//! `m z''' + K_w m z'' + g K_d z' + g K_p z = g K_p z_d`; placing its three poles at
//! `-a` gives `K_w = 3 a`, `K_d = 3 a^2 m / g`, `K_p = a^3 m / g`. **Pitch** (nose up positive):
//! moving the battery forward pitches the nose down, so the battery speed is
//! `-K_p (theta_d - theta) + K_d q`, within its speed and travel.

use serde::{Deserialize, Serialize};

/// Gains and design choices of the autopilots (scenario `[autopilot]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AutopilotSettings {
    /// Heading: proportional gain, rad of rudder per rad of error (default: pole placement).
    pub heading_kp: Option<f64>,
    /// Heading: integral gain, 1/s (default: pole placement).
    pub heading_ki: Option<f64>,
    /// Heading: yaw-rate gain, s (default: pole placement).
    pub heading_kd: Option<f64>,
    /// Closed-loop natural frequency of the design, rad/s.
    pub natural_frequency_rad_s: f64,
    /// Closed-loop relative damping of the design.
    pub damping_ratio: f64,
    /// Surge speed the heading gains are designed for, m/s.
    pub design_speed_m_s: f64,
    /// Rudder servo time constant, s.
    pub servo_time_s: f64,
    /// Depth: closed-loop bandwidth of the design, rad/s (the pump is slow: 0.6 L/min).
    pub depth_bandwidth_rad_s: f64,
    /// Pitch: battery speed per rad of pitch error, m/s/rad.
    pub pitch_kp: f64,
    /// Pitch: battery speed per rad/s of pitch rate, m/rad.
    pub pitch_kd: f64,
}

impl Default for AutopilotSettings {
    fn default() -> Self {
        AutopilotSettings {
            heading_kp: None,
            heading_ki: None,
            heading_kd: None,
            natural_frequency_rad_s: 1.0,
            damping_ratio: 0.9,
            design_speed_m_s: 1.0,
            servo_time_s: 0.1,
            depth_bandwidth_rad_s: 0.1,
            pitch_kp: 0.5,
            pitch_kd: 0.5,
        }
    }
}

/// Resolved heading gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingGains {
    /// Proportional, rad/rad.
    pub kp: f64,
    /// Integral, 1/s.
    pub ki: f64,
    /// Yaw rate, s.
    pub kd: f64,
    /// Servo time constant, s.
    pub servo_time_s: f64,
}

impl HeadingGains {
    /// Pole placement on Nomoto's first-order model (see the module doc) from the yaw inertia
    /// `i` (kg m^2), the yaw damping `n_r` (N m s, with its Coriolis terms) and the rudder's
    /// yaw moment per radian `n_delta` (N m), unless `s` gives the gains.
    pub fn design(s: &AutopilotSettings, i: f64, n_r: f64, n_delta: f64) -> Self {
        let (w, z) = (s.natural_frequency_rad_s, s.damping_ratio);
        let kp = s.heading_kp.unwrap_or(w * w * i / n_delta);
        HeadingGains {
            kp,
            ki: s.heading_ki.unwrap_or(w * kp / 10.0),
            kd: s.heading_kd.unwrap_or((2.0 * z * w * i + n_r) / n_delta),
            servo_time_s: s.servo_time_s,
        }
    }

    /// The rudder command (rad, within `limit`) at heading error `e` (rad), its integral
    /// `int_e` (rad s) and yaw rate `r` (rad/s); and whether it saturated.
    pub fn command(&self, e: f64, int_e: f64, r: f64, limit: f64) -> (f64, bool) {
        let c = -(self.kp * e + self.ki * int_e + self.kd * r);
        (c.clamp(-limit, limit), c.abs() > limit)
    }
}

/// Resolved depth gains (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DepthGains {
    /// Pump rate per m of depth error, kg/s/m.
    pub kp: f64,
    /// Pump rate per m/s of vertical speed, kg/m.
    pub kd: f64,
    /// Pump rate per kg of net weight (W / g), 1/s.
    pub kw: f64,
}

impl DepthGains {
    /// Three poles at `-a` (`a` the bandwidth, rad/s) for heave mass `m` (kg), gravity `g`.
    pub fn design(a: f64, m: f64, g: f64) -> Self {
        DepthGains {
            kp: a * a * a * m / g,
            kd: 3.0 * a * a * m / g,
            kw: 3.0 * a,
        }
    }
}

/// `a - b` wrapped to (-pi, pi].
pub fn angle_error(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * std::f64::consts::PI);
    if d > std::f64::consts::PI {
        d - 2.0 * std::f64::consts::PI
    } else {
        d
    }
}

/// The resolved autopilots of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Autopilots {
    /// The scenario's settings (pitch gains).
    pub settings: AutopilotSettings,
    /// The heading gains (designed from the model unless the scenario gives them), or why
    /// there are none (a rudder that makes no yaw moment; a model that cannot be evaluated
    /// at the design speed).
    pub heading: Result<HeadingGains, String>,
    /// The depth gains (designed from the model's heave mass).
    pub depth: DepthGains,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_wrap_and_the_design_places_the_poles() {
        assert!((angle_error(0.1, 2.0 * std::f64::consts::PI - 0.1) - 0.2).abs() < 1e-12);
        assert!((angle_error(-3.0, 3.0) - (2.0 * std::f64::consts::PI - 6.0)).abs() < 1e-12);
        // I e'' + (N_delta K_d - N_r) e' + N_delta K_p e = 0 with omega_n 1, zeta 0.9.
        let g = HeadingGains::design(&AutopilotSettings::default(), 2.0, -0.5, 4.0);
        assert!((4.0 * g.kp / 2.0 - 1.0).abs() < 1e-12);
        assert!(((4.0 * g.kd + 0.5) / 2.0 - 1.8).abs() < 1e-12);
        let (c, sat) = g.command(1.0, 0.0, 0.0, 0.1);
        assert!(sat && c == -0.1);
    }
}
