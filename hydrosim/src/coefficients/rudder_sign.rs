//! Which way a positive rudder angle turns the bow, from the data: CFD set-ups differ in the
//! rudder's sign, and the simulator's zig-zag, autopilot and rudder lift must follow the
//! file, not assume this crate's convention (positive turns the bow to starboard).

use super::CoefficientFile;
use crate::frame::{Direction, VelocityAxis};

/// The side a positive rudder angle turns the bow, and how it was found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RudderSign {
    /// +1: a positive rudder angle turns the bow to starboard (this crate's convention); -1:
    /// to port.
    pub sign: f64,
    /// Whether the file's sets decided it (the yaw moment of the rudder sets at forward
    /// speed); `false`: no set at a non-zero rudder angle beside a zero one, the convention
    /// assumed.
    pub from_data: bool,
}

impl CoefficientFile {
    /// The side a positive rudder angle turns the bow: the sign of
    /// `sum over rudder sets of sign(delta) (N(delta) - N(0))` at 1 m/s ahead (the rudder's
    /// yaw moment, N > 0 turning the bow to starboard), from the forward-surge sets.
    pub fn rudder_sign(&self) -> RudderSign {
        let n_at = |delta: f64| {
            self.sets
                .iter()
                .find(|s| {
                    s.set.axis == VelocityAxis::U
                        && s.set.direction == Direction::Positive
                        && s.set.rudder_deg == delta
                })
                .map(|s| s.set.force(1.0)[5])
        };
        let Some(n0) = n_at(0.0) else {
            return RudderSign {
                sign: 1.0,
                from_data: false,
            };
        };
        let evidence: f64 = self
            .rudder_angles()
            .into_iter()
            .filter(|d| *d != 0.0)
            .filter_map(|d| n_at(d).map(|n| d.signum() * (n - n0)))
            .sum();
        if evidence == 0.0 || !evidence.is_finite() {
            return RudderSign {
                sign: 1.0,
                from_data: false,
            };
        }
        RudderSign {
            sign: evidence.signum(),
            from_data: true,
        }
    }
}
