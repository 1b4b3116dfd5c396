//! What a [`Model`] shows of itself, and the one change it allows (its lift).

use super::model::Model;
use super::types::{Damping, Restoring};
use crate::autopilot::Autopilots;
use crate::dynamics::Mat6;
use crate::lift::Lift;
use crate::robot::Robot;

impl Model {
    /// The robot's parameters the forces are computed with (a [`crate::Simulation`] moves
    /// the actuators with the same robot).
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The damping model.
    pub fn damping_model(&self) -> &Damping {
        &self.damping
    }

    /// Body lift and the rudder at its effective angle.
    pub fn lift(&self) -> &Lift {
        &self.lift
    }

    /// The added mass `M_A` (body frame about CO; kg, kg m, kg m^2).
    pub fn added_mass(&self) -> &Mat6 {
        &self.added_mass
    }

    /// How the restoring forces are computed.
    pub fn restoring_model(&self) -> &Restoring {
        &self.restoring
    }

    /// The autopilots.
    pub fn autopilot(&self) -> &Autopilots {
        &self.autopilot
    }

    /// +1 when a positive rudder angle turns the bow to starboard (this crate's convention),
    /// -1 when the coefficient file's rudder sets turn it to port.
    pub fn rudder_sign(&self) -> f64 {
        self.rudder_sign
    }

    /// The model with another lift (body lift and rudder at its effective angle): the lift
    /// enters no other part, so it is the one part a model may change (a Monte Carlo draws
    /// the body-lift model form and the rudder's slope).
    pub fn with_lift(mut self, lift: Lift) -> Self {
        self.lift = lift;
        self
    }
}
