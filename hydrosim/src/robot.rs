//! The robot's parameters and its actuators: mass properties that change with the ballast
//! water and the battery position, the ballast pump, the moving mass, the thruster, the
//! rudder and the floor. Defaults are the report's values; where the report is silent the
//! choice and its reason stand next to the number.

use crate::dynamics::Mat3;
use crate::frame::Vec3;
use crate::hull::Hull;
use serde::{Deserialize, Serialize};

/// Robot parameters. SI units, body frame (x forward, y starboard, z down), CO origin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Robot {
    /// Hull geometry (default: the report's 1.2 m x 0.1375 m cylinder).
    pub hull: Hull,
    /// Water density, kg/m^3 (seawater: the report's 17.5 kg floats at 0.057 m only in it).
    pub density_kg_m3: f64,
    /// Gravity, m/s^2.
    pub gravity_m_s2: f64,
    /// Everything but battery and ballast water, kg: 17.5 kg total (report) less the 3 kg
    /// battery.
    pub structure_mass_kg: f64,
    /// Centre of gravity of the structure, m. x puts the total CoG at CO with the battery
    /// retracted (the report's robot floats level); z = 4 mm below the axis gives, with the
    /// battery, a CoG 5 mm below the axis, so that the battery fully forward tilts the
    /// submerged robot to atan(71.2 / 5) = 86 degrees (the report: "almost 87").
    pub structure_cog_m: Vec3,
    /// Principal inertia of the structure about its own CoG, kg m^2 (default: a uniform
    /// solid cylinder of the hull's size; the report gives none).
    pub structure_inertia_kgm2: Vec3,
    /// Battery (moving mass), kg (report: about 3 kg).
    pub battery_mass_kg: f64,
    /// Battery x when the actuator is retracted and extended, m. The travel of 0.415 m moves
    /// the CoG by 71.2 mm with 17.5 kg (report, iteration 2). Extending moves it forward
    /// (nose down), which is what the dive needs.
    pub battery_x_range_m: [f64; 2],
    /// Battery y and z, m (z: 10 mm below the axis, on the lead screw).
    pub battery_yz_m: [f64; 2],
    /// Battery speed, m/s (report: up to 70 mm/s).
    pub battery_speed_m_s: f64,
    /// Ballast tank capacity, litres (report: about 1 L).
    pub ballast_capacity_l: f64,
    /// Pump flow, litres per minute (report: KDLP600, 0.6 L/min).
    pub pump_rate_l_min: f64,
    /// Centre of the ballast water, m (report silent: at CO, so filling does not trim).
    pub ballast_position_m: Vec3,
    /// Default thrust, N (report: T200 assumed at a constant 20 N).
    pub thrust_n: f64,
    /// Thruster position, m (the tail, behind the 1.2 m hull).
    pub thruster_position_m: Vec3,
    /// Rudder rate limit, degrees per second (report silent; a hobby servo is faster).
    pub rudder_rate_deg_s: f64,
    /// Largest rudder angle, degrees (the CFD sets cover -10 to 10).
    pub rudder_limit_deg: f64,
    /// Depth of the floor, m (report: 10 m).
    pub floor_depth_m: f64,
    /// Floor contact stiffness, N/m, and damping, N s/m (a penalty contact that stops the
    /// descent within a few cm without stiff dynamics at a 5 ms step).
    pub floor_contact: [f64; 2],
    /// Gain of the quaternion normalisation, 1/s.
    pub quaternion_gain: f64,
}

impl Robot {
    /// Each parameter finite and in its physical domain; the message starts with its key
    /// (`robot.structure_mass_kg: ...`) so that the scenario names its line.
    pub fn check(&self) -> Result<(), String> {
        let positive = [
            ("structure_mass_kg", self.structure_mass_kg, 1e6),
            ("gravity_m_s2", self.gravity_m_s2, 100.0),
            ("battery_speed_m_s", self.battery_speed_m_s, 100.0),
            ("pump_rate_l_min", self.pump_rate_l_min, 1e6),
            ("rudder_rate_deg_s", self.rudder_rate_deg_s, 1e4),
            ("floor_depth_m", self.floor_depth_m, 11_000.0),
        ];
        for (key, v, max) in positive {
            if !(v > 0.0 && v <= max) {
                return Err(format!(
                    "robot.{key}: expected a finite value above 0 and at most {max}, found {v}"
                ));
            }
        }
        for (key, v) in [
            ("battery_mass_kg", self.battery_mass_kg),
            ("ballast_capacity_l", self.ballast_capacity_l),
        ] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!(
                    "robot.{key}: expected a finite value >= 0, found {v}"
                ));
            }
        }
        if !(500.0..=2000.0).contains(&self.density_kg_m3) {
            return Err(format!(
                "robot.density_kg_m3: expected a water density from 500 to 2000 kg/m^3, found {:?}",
                self.density_kg_m3
            ));
        }
        if !(self.rudder_limit_deg >= 0.0 && self.rudder_limit_deg <= 90.0) {
            return Err(format!(
                "robot.rudder_limit_deg: expected a rudder stop from 0 (no rudder) to 90 degrees, found {:?}",
                self.rudder_limit_deg
            ));
        }
        if !self.thrust_n.is_finite() || self.thrust_n.abs() > crate::event::MAX_THRUST_N {
            return Err(format!(
                "robot.thrust_n: expected a thrust within +-{} N, found {:?}",
                crate::event::MAX_THRUST_N,
                self.thrust_n
            ));
        }
        let vectors = [
            ("structure_cog_m", &self.structure_cog_m[..]),
            ("structure_inertia_kgm2", &self.structure_inertia_kgm2[..]),
            ("battery_x_range_m", &self.battery_x_range_m[..]),
            ("battery_yz_m", &self.battery_yz_m[..]),
            ("ballast_position_m", &self.ballast_position_m[..]),
            ("thruster_position_m", &self.thruster_position_m[..]),
            ("floor_contact", &self.floor_contact[..]),
        ];
        for (key, v) in vectors {
            if v.iter().any(|x| !x.is_finite() || x.abs() > 1e6) {
                return Err(format!("robot.{key}: expected finite values, found {v:?}"));
            }
        }
        if self.structure_inertia_kgm2.iter().any(|&i| i < 0.0) {
            return Err(format!(
                "robot.structure_inertia_kgm2: expected principal inertias >= 0, found {:?}",
                self.structure_inertia_kgm2
            ));
        }
        Ok(())
    }
}

impl Default for Robot {
    fn default() -> Self {
        let hull = Hull::default();
        let (l, r) = (1.2, 0.06875);
        let ms = 14.5;
        let xr = 0.41545 / 2.0;
        Robot {
            hull,
            density_kg_m3: 1025.0,
            gravity_m_s2: 9.81,
            structure_mass_kg: ms,
            structure_cog_m: [3.0 * xr / ms, 0.0, 0.004],
            structure_inertia_kgm2: [
                0.5 * ms * r * r,
                ms * (3.0 * r * r + l * l) / 12.0,
                ms * (3.0 * r * r + l * l) / 12.0,
            ],
            battery_mass_kg: 3.0,
            battery_x_range_m: [-xr, xr],
            battery_yz_m: [0.0, 0.01],
            battery_speed_m_s: 0.07,
            ballast_capacity_l: 1.0,
            pump_rate_l_min: 0.6,
            ballast_position_m: [0.0; 3],
            thrust_n: 20.0,
            thruster_position_m: [-0.66, 0.0, 0.0],
            rudder_rate_deg_s: 20.0,
            rudder_limit_deg: 10.0,
            floor_depth_m: 10.0,
            floor_contact: [5000.0, 1000.0],
            quaternion_gain: 1.0,
        }
    }
}

/// Mass, centre of gravity and inertia about CO at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Total mass, kg.
    pub mass: f64,
    /// Centre of gravity, m.
    pub cog: Vec3,
    /// Inertia tensor about CO, kg m^2.
    pub inertia: Mat3,
}

/// The inertia of a point mass `m` (kg) at `r` (m) about the origin, kg m^2: the
/// parallel-axis term `m (|r|^2 I - r r')`.
pub fn point_inertia(m: f64, r: Vec3) -> Mat3 {
    let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    std::array::from_fn(|i| {
        std::array::from_fn(|j| m * (if i == j { r2 } else { 0.0 } - r[i] * r[j]))
    })
}

impl Robot {
    /// Ballast capacity, kg of water.
    pub fn ballast_capacity_kg(&self) -> f64 {
        self.ballast_capacity_l * 1e-3 * self.density_kg_m3
    }

    /// Pump flow, kg/s of water.
    pub fn pump_rate_kg_s(&self) -> f64 {
        self.pump_rate_l_min * 1e-3 / 60.0 * self.density_kg_m3
    }

    /// Mass properties with `water_kg` of ballast and the battery at `battery_x` (m).
    pub fn mass_properties(&self, water_kg: f64, battery_x: f64) -> MassProperties {
        let parts = [
            (self.structure_mass_kg, self.structure_cog_m),
            (
                self.battery_mass_kg,
                [battery_x, self.battery_yz_m[0], self.battery_yz_m[1]],
            ),
            (water_kg, self.ballast_position_m),
        ];
        let mass: f64 = parts.iter().map(|p| p.0).sum();
        let cog = std::array::from_fn(|k| parts.iter().map(|p| p.0 * p.1[k]).sum::<f64>() / mass);
        // Structure: its own principal inertia plus the parallel-axis term; battery and
        // water as point masses.
        let mut inertia = [[0.0; 3]; 3];
        for (m, r) in parts {
            let pi = point_inertia(m, r);
            for i in 0..3 {
                for j in 0..3 {
                    inertia[i][j] += pi[i][j];
                }
            }
        }
        for k in 0..3 {
            inertia[k][k] += self.structure_inertia_kgm2[k];
        }
        MassProperties { mass, cog, inertia }
    }
}
