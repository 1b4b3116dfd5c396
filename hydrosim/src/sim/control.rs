//! The autopilots inside the model: the actuator rates they command from the state, and the
//! heading gains designed from the model itself.

use super::model::Model;
use super::types::Commands;
use crate::autopilot::{angle_error, AutopilotSettings, DepthGains, HeadingGains};
use crate::dynamics;
use crate::state::State;

/// Actuator rates and the heading integral's rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Rates {
    pub pump_kg_s: f64,
    pub battery_m_s: f64,
    pub rudder_rad_s: f64,
    pub heading_error: f64,
}

impl Model {
    /// The state the autopilots are designed at: straight running at the design speed.
    fn design_state(settings: &AutopilotSettings, y0: &State) -> State {
        let mut y = *y0;
        y.velocity = [settings.design_speed_m_s, 0.0, 0.0, 0.0, 0.0, 0.0];
        y.rudder_rad = 0.0;
        y
    }

    /// Depth gains for the heave mass (rigid body plus added mass) at `y0`.
    pub(super) fn design_depth(&self, settings: &AutopilotSettings, y0: &State) -> DepthGains {
        let mp = self.robot.mass_properties(y0.ballast_kg, y0.battery_x_m);
        let m_rb = dynamics::rigid_body_mass(mp.mass, mp.cog, mp.inertia);
        DepthGains::design(
            settings.depth_bandwidth_rad_s,
            m_rb[2][2] + self.added_mass[2][2],
            self.robot.gravity_m_s2,
        )
    }

    /// Design the heading gains at straight running at the design speed: `I = m_66`, `N_r'`
    /// and `N_delta` from the model's own forces by central differences (`N_delta` over
    /// half the rudder's travel).
    pub(super) fn design_heading(
        &self,
        settings: &AutopilotSettings,
        y0: &State,
    ) -> Result<HeadingGains, String> {
        let y = Self::design_state(settings, y0);
        let mp = self.robot.mass_properties(y.ballast_kg, y.battery_x_m);
        let m_rb = dynamics::rigid_body_mass(mp.mass, mp.cog, mp.inertia);
        let inertia = m_rb[5][5] + self.added_mass[5][5];
        let h = 1e-6;
        let n_of = |dr: f64, dd: f64| -> Result<f64, String> {
            let mut s = y;
            s.velocity[5] += dr;
            s.rudder_rad += dd;
            Ok(self.manoeuvring_forces(&s).map_err(|e| e.to_string())?[5])
        };
        let n_r = (n_of(h, 0.0)? - n_of(-h, 0.0)?) / (2.0 * h);
        // The rudder's slope over half its travel: a fitted file's zero-rudder set need not
        // vanish, and its mirror image jumps at 0, so a tiny step would measure the jump.
        let d = 0.5 * self.robot.rudder_limit_deg.to_radians();
        let n_delta = (n_of(0.0, d)? - n_of(0.0, -d)?) / (2.0 * d);
        if n_delta.is_nan() || n_delta.abs() < 1e-9 {
            return Err("the rudder makes no yaw moment at the design speed".into());
        }
        Ok(HeadingGains::design(settings, inertia, n_r, n_delta))
    }

    /// The actuator rates at state `y`: the events' rates, or the autopilots' where they
    /// are engaged.
    pub(super) fn actuator_rates(&self, y: &State, c: &Commands) -> Rates {
        let r = &self.robot;
        let mut out = Rates {
            pump_kg_s: c.pump_kg_s,
            battery_m_s: c.battery_m_s,
            rudder_rad_s: c.rudder_rad_s,
            heading_error: 0.0,
        };
        if c.heading_rad.is_none() && c.depth_m.is_none() && c.pitch_rad.is_none() {
            return out;
        }
        let euler = dynamics::euler(&dynamics::rotation(&y.attitude));
        let nu = y.velocity;
        // Model::new refuses heading events without heading gains.
        if let (Some(psi_d), Ok(g)) = (c.heading_rad, &self.autopilot.heading) {
            let limit = r.rudder_limit_deg.to_radians();
            let e = angle_error(euler[2], psi_d);
            let (cmd, saturated) = g.command(e, y.heading_error_integral, nu[5], limit);
            let rate = r.rudder_rate_deg_s.to_radians();
            out.rudder_rad_s = ((cmd - y.rudder_rad) / g.servo_time_s).clamp(-rate, rate);
            out.heading_error = if saturated { 0.0 } else { e };
        }
        let a = &self.autopilot.settings;
        if let Some(z_d) = c.depth_m {
            // World-down speed of CO.
            let z_dot = dynamics::mul(&dynamics::rotation(&y.attitude), [nu[0], nu[1], nu[2]])[2];
            let g = &self.autopilot.depth;
            let mp = r.mass_properties(y.ballast_kg, y.battery_x_m);
            let d_b = dynamics::transpose_mul(&dynamics::rotation(&y.attitude), [0.0, 0.0, 1.0]);
            let displaced = r.density_kg_m3 * self.buoyancy(y.depth_m(), d_b).volume;
            let net_kg = mp.mass - displaced;
            let want = g.kp * (z_d - y.depth_m()) - g.kd * z_dot - g.kw * net_kg;
            let max = r.pump_rate_kg_s();
            let mut p = want.clamp(-max, max);
            if (p > 0.0 && y.ballast_kg >= r.ballast_capacity_kg())
                || (p < 0.0 && y.ballast_kg <= 0.0)
            {
                p = 0.0;
            }
            out.pump_kg_s = p;
        }
        if let Some(theta_d) = c.pitch_rad {
            let want = -a.pitch_kp * (theta_d - euler[1]) + a.pitch_kd * nu[4];
            let max = r.battery_speed_m_s;
            let mut b = want.clamp(-max, max);
            let [lo, hi] = r.battery_x_range_m;
            if (b > 0.0 && y.battery_x_m >= hi) || (b < 0.0 && y.battery_x_m <= lo) {
                b = 0.0;
            }
            out.battery_m_s = b;
        }
        out
    }
}
