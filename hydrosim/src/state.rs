//! The simulator's state: named fields for the model and the event loop, a flat array only
//! where the integrators need one ([`State::to_array`], [`State::from_array`]).

use crate::frame::Vec3;

/// Number of state variables in the integrators' array.
pub const NSTATE: usize = 17;

/// The state of the robot.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// NED position of CO, m (z is the depth, positive down).
    pub position_m: Vec3,
    /// Unit quaternion `[w, x, y, z]`, body to world.
    pub attitude: [f64; 4],
    /// Body velocity `nu = [u v w p q r]`, m/s and rad/s, relative to the water.
    pub velocity: [f64; 6],
    /// Ballast water in the tank, kg.
    pub ballast_kg: f64,
    /// Battery position, body x, m.
    pub battery_x_m: f64,
    /// Rudder angle, rad (the report's sign: delta > 0 gives Y_R < 0 ahead).
    pub rudder_rad: f64,
    /// The heading autopilot's integral of its error, rad s (0 while it is not engaged).
    pub heading_error_integral: f64,
}

impl State {
    /// The integrators' array: position (0..3), attitude (3..7), velocity (7..13), ballast
    /// (13), battery (14), rudder (15), heading-error integral (16).
    pub fn to_array(&self) -> [f64; NSTATE] {
        let mut y = [0.0; NSTATE];
        y[..3].copy_from_slice(&self.position_m);
        y[3..7].copy_from_slice(&self.attitude);
        y[7..13].copy_from_slice(&self.velocity);
        y[13] = self.ballast_kg;
        y[14] = self.battery_x_m;
        y[15] = self.rudder_rad;
        y[16] = self.heading_error_integral;
        y
    }

    /// The state of an integrator's array (the inverse of [`State::to_array`]).
    pub fn from_array(y: &[f64; NSTATE]) -> Self {
        State {
            position_m: [y[0], y[1], y[2]],
            attitude: [y[3], y[4], y[5], y[6]],
            velocity: std::array::from_fn(|i| y[7 + i]),
            ballast_kg: y[13],
            battery_x_m: y[14],
            rudder_rad: y[15],
            heading_error_integral: y[16],
        }
    }

    /// Depth of CO, m (positive down).
    pub fn depth_m(&self) -> f64 {
        self.position_m[2]
    }

    /// Whether every variable is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_array_round_trips_and_keeps_each_variable_in_its_place() {
        let s = State {
            position_m: [1.0, 2.0, 3.0],
            attitude: [4.0, 5.0, 6.0, 7.0],
            velocity: [8.0, 9.0, 10.0, 11.0, 12.0, 13.0],
            ballast_kg: 14.0,
            battery_x_m: 15.0,
            rudder_rad: 16.0,
            heading_error_integral: 17.0,
        };
        let y = s.to_array();
        assert_eq!(y, std::array::from_fn(|i| (i + 1) as f64));
        assert_eq!(State::from_array(&y), s);
        assert_eq!(s.depth_m(), 3.0);
    }
}
