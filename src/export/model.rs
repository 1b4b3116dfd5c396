//! The constant-coefficient Fossen model an export writes, the rigid body it needs and the
//! added-mass check: what the writers share.

use hydrosim::robot::Robot;

/// A 6 x 6 matrix, rows `[X Y Z K M N]`, columns `[u v w p q r]`.
pub type Mat6 = [[f64; 6]; 6];

/// The constant-coefficient Fossen model of a coefficient file at one rudder angle, in
/// SNAME/Fossen body axes about CO (SI units; damping in the sign of the force, so that
/// dissipative diagonal terms are negative).
#[derive(Debug, Clone, PartialEq)]
pub struct Fossen {
    /// Rudder angle the sets were taken at, degrees.
    pub rudder_deg: f64,
    /// Water density, kg/m^3.
    pub density_kg_m3: f64,
    /// Added mass `M_A`, positive (kg, kg m, kg m^2).
    pub added_mass: Mat6,
    /// `tau_i += linear_ij nu_j`.
    pub linear: Mat6,
    /// `tau_i += quadratic_abs_ij nu_j |nu_j|`.
    pub quadratic_abs: Mat6,
    /// `tau_i += quadratic_sign_ij nu_j^2`: half the difference of the two directions'
    /// quadratic terms (0 for a set whose directions agree).
    pub quadratic_sign: Mat6,
    /// `tau_i += forward_speed_ij u nu_j` (j > 0): the manoeuvring derivatives less the
    /// added-mass coupling the targets compute from `M_A`.
    pub forward_speed: Mat6,
    /// `tau_i += drift_squared_ij nu_j^2` for `X` on `v^2`, `r^2`, `w^2`, `q^2` from the
    /// manoeuvring fit (a target without such a term drops it, and says so).
    pub drift_squared: Mat6,
    /// The rigid body the targets need: mass (kg), centre of gravity (m), inertia about CO
    /// (kg m^2), displaced volume (m^3) and centre of buoyancy (m), hull length and
    /// diameter (m).
    pub body: Body,
    /// What the reduction approximated, one sentence each.
    pub notes: Vec<String>,
}

/// The rigid body of an export, body axes about CO.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Mass, kg.
    pub mass_kg: f64,
    /// Centre of gravity, m.
    pub cog_m: [f64; 3],
    /// Inertia tensor about CO, kg m^2.
    pub inertia_kgm2: [[f64; 3]; 3],
    /// Displaced volume wholly submerged, m^3.
    pub volume_m3: f64,
    /// Centre of buoyancy wholly submerged, m.
    pub cob_m: [f64; 3],
    /// Hull length, m.
    pub length_m: f64,
    /// Largest hull diameter, m.
    pub diameter_m: f64,
    /// Gravity, m/s^2.
    pub gravity_m_s2: f64,
    /// The hull (for targets that take the geometry).
    pub hull: hydrosim::hull::Hull,
}

impl Body {
    /// The robot's rigid body with `ballast_l` litres of water in the tank and the battery
    /// retracted, and its hull wholly submerged.
    pub fn of(robot: &Robot, ballast_l: f64) -> Self {
        let water_kg = ballast_l * 1e-3 * robot.density_kg_m3;
        let mp = robot.mass_properties(water_kg, robot.battery_x_range_m[0]);
        let (aft, fore) = robot.hull.extent();
        let b = hydrosim::hydrostatics::submerged(&robot.hull, 1e3, 0.0);
        Body {
            mass_kg: mp.mass,
            cog_m: mp.cog,
            inertia_kgm2: mp.inertia,
            volume_m3: b.volume,
            cob_m: [b.xb, 0.0, b.zb],
            length_m: fore - aft,
            diameter_m: 2.0 * robot.hull.max_radius(),
            gravity_m_s2: robot.gravity_m_s2,
            hull: robot.hull.clone(),
        }
    }

    /// The inertia tensor about the centre of gravity, kg m^2: the tensor about CO less the
    /// parallel-axis term of the whole mass at the centre of gravity.
    pub fn inertia_at_cog(&self) -> [[f64; 3]; 3] {
        let parallel = hydrosim::robot::point_inertia(self.mass_kg, self.cog_m);
        std::array::from_fn(|a| std::array::from_fn(|b| self.inertia_kgm2[a][b] - parallel[a][b]))
    }

    /// `M_RB` about CO (kg, kg m, kg m^2).
    pub fn rigid_body_mass(&self) -> Mat6 {
        hydrosim::dynamics::rigid_body_mass(self.mass_kg, self.cog_m, self.inertia_kgm2)
    }
}

/// Whether `M_RB - M_A` is positive definite (Cholesky): the condition under which a target
/// that applies the added mass explicitly from a measured acceleration stays stable. The
/// smallest pivot relative to the largest diagonal entry, negative when it fails.
pub fn added_mass_margin(body: &Body, m_a: &Mat6) -> f64 {
    let m_rb = body.rigid_body_mass();
    let a: Vec<f64> = (0..36)
        .map(|k| m_rb[k / 6][k % 6] - m_a[k / 6][k % 6])
        .collect();
    let scale = (0..6)
        .map(|k| m_rb[k][k].abs())
        .fold(0.0, f64::max)
        .max(1e-300);
    hydrosim::numerics::cholesky_pivots(&a, 6)
        .into_iter()
        .map(|p| p / scale)
        .fold(f64::INFINITY, f64::min)
}

/// What an export writes: the file's text and the notes to print.
pub struct Export {
    /// The file.
    pub text: String,
    /// The approximations, one sentence each (also in the file as comments).
    pub notes: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sphere of 10 kg with an added mass of half its displaced mass in every direction
    /// passes; with 12 kg of added mass in sway it fails, and the pivot says by how much.
    #[test]
    fn the_added_mass_check_fails_exactly_when_an_added_mass_exceeds_the_body_mass() {
        let body = Body {
            mass_kg: 10.0,
            cog_m: [0.0, 0.0, 0.01],
            inertia_kgm2: [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]],
            volume_m3: 0.01,
            cob_m: [0.0; 3],
            length_m: 0.27,
            diameter_m: 0.27,
            gravity_m_s2: 9.81,
            hull: hydrosim::hull::Hull::default(),
        };
        let mut m_a = [[0.0; 6]; 6];
        for k in 0..3 {
            m_a[k][k] = 5.0;
            m_a[3 + k][3 + k] = 0.01;
        }
        assert!(added_mass_margin(&body, &m_a) > 0.0);
        m_a[1][1] = 12.0;
        let m = added_mass_margin(&body, &m_a);
        assert!(m < 0.0, "{m}");
        assert!((m + 0.2).abs() < 1e-12, "{m}");
    }
}
