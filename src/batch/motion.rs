//! The combined motion of a manifest row (`drift_deg`, `attack_deg`, `yaw_rate_rad_s`,
//! `pitch_rate_rad_s`) and the body velocity it gives.

/// The combined motion of a run: drift, angle of attack and rotation rates (all 0 for a
/// single-axis run).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Drift angle beta, degrees (positive: moving to starboard through the water).
    pub drift_deg: f64,
    /// Angle of attack alpha, degrees (positive: moving down through the water).
    pub attack_deg: f64,
    /// Yaw rate r of a rotating reference frame, rad/s.
    pub yaw_rate_rad_s: f64,
    /// Pitch rate q of a rotating reference frame, rad/s.
    pub pitch_rate_rad_s: f64,
}

impl Motion {
    /// Whether anything beyond the single-axis inflow is set.
    pub fn is_combined(&self) -> bool {
        *self != Motion::default()
    }
    /// Body velocity `[u v w]` (m/s) at resultant speed `speed` (m/s) and rates `[p q r]`
    /// (rad/s).
    pub fn velocity(&self, speed: f64) -> ([f64; 3], [f64; 3]) {
        let (b, a) = (self.drift_deg.to_radians(), self.attack_deg.to_radians());
        (
            [
                speed * a.cos() * b.cos(),
                speed * b.sin(),
                speed * a.sin() * b.cos(),
            ],
            [0.0, self.pitch_rate_rad_s, self.yaw_rate_rad_s],
        )
    }
    /// `drift 4 deg, yaw rate 0.2 rad/s` style description (empty for a single-axis run).
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        for (v, what, unit) in [
            (self.drift_deg, "drift", "deg"),
            (self.attack_deg, "angle of attack", "deg"),
            (self.yaw_rate_rad_s, "yaw rate", "rad/s"),
            (self.pitch_rate_rad_s, "pitch rate", "rad/s"),
        ] {
            if v != 0.0 {
                parts.push(format!("{what} {v} {unit}"));
            }
        }
        parts.join(", ")
    }
}
