//! PythonVehicleSimulator (PVS): a vehicle class in PVS's interface (the attributes its
//! `mainLoop.simulate` reads: `nu`, `u_actual`, `dimU`, `controlMode`, `name`, `L`,
//! `controlDescription`, `controls`; `dynamics(eta, nu, u_actual, u_control, sampleTime)`
//! and `stepInput(t)`), so that PVS's own main loop flies the fitted model. The matrices are
//! module-level lists in SNAME axes (PVS's own), the equations of motion
//! `(M_RB + M_A) nu_dot = tau_thrust + D(nu) - C_RB(nu) nu - C_A(nu) nu - g(eta)`, one forward
//! Euler step per call as PVS's vehicles take.

use super::model::{Export, Fossen, Mat6};
use super::xml::num;

/// A matrix as a Python list of rows.
fn py_matrix(m: &Mat6) -> String {
    let rows: Vec<String> = m
        .iter()
        .map(|r| {
            format!(
                "    [{}],",
                r.iter().map(|v| num(*v)).collect::<Vec<_>>().join(", ")
            )
        })
        .collect();
    format!("[\n{}\n]", rows.join("\n"))
}

fn py_vec(v: &[f64]) -> String {
    format!(
        "[{}]",
        v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
    )
}

/// The module-level constants of the vehicle, `NAME = value` (what the round trip reads).
pub fn constants(f: &Fossen, thruster_m: [f64; 3]) -> Vec<(&'static str, String)> {
    vec![
        ("RUDDER_DEG", num(f.rudder_deg)),
        ("DENSITY", num(f.density_kg_m3)),
        ("GRAVITY", num(f.body.gravity_m_s2)),
        ("MASS", num(f.body.mass_kg)),
        ("R_G", py_vec(&f.body.cog_m)),
        ("VOLUME", num(f.body.volume_m3)),
        ("R_B", py_vec(&f.body.cob_m)),
        ("LENGTH", num(f.body.length_m)),
        ("R_THRUSTER", py_vec(&thruster_m)),
        ("M_RB", py_matrix(&f.body.rigid_body_mass())),
        ("M_A", py_matrix(&f.added_mass)),
        ("LINEAR", py_matrix(&f.linear)),
        ("QUADRATIC_ABS", py_matrix(&f.quadratic_abs)),
        ("QUADRATIC_SIGN", py_matrix(&f.quadratic_sign)),
        ("FORWARD_SPEED", py_matrix(&f.forward_speed)),
        ("DRIFT_SQUARED", py_matrix(&f.drift_squared)),
    ]
}

const CLASS: &str = r#"

def _coriolis(M, nu):
    """C(nu) nu for the 6 x 6 mass matrix M (Fossen's parametrisation):
    [nu2 x p1, nu1 x p1 + nu2 x p2] with p = M nu."""
    p = M @ nu
    a = np.cross(nu[3:], p[:3])
    b = np.cross(nu[:3], p[:3]) + np.cross(nu[3:], p[3:])
    return np.concatenate([a, b])


class HydrofitRobot:
    """The fitted robot in PythonVehicleSimulator's vehicle interface.

    HydrofitRobot('stepInput', thrust_n=20.0, restoring=True)
        thrust_n: the thruster's constant force (N) along body x at R_THRUSTER;
        restoring: gravity and buoyancy wholly submerged (False: neither, as hydrosim's
        restoring = "none").
    The rudder is fixed at RUDDER_DEG: the damping sets were exported at that angle.
    """

    def __init__(self, controlSystem="stepInput", thrust_n=20.0, restoring=True):
        self.controlMode = "stepInput"
        self.controlDescription = (
            "Step input: thrust %g N, rudder fixed at %g deg" % (thrust_n, RUDDER_DEG))
        self.name = "hydrofit robot (exported by hydrofit)"
        self.L = LENGTH
        self.thrust_n = thrust_n
        self.restoring = restoring
        self.nu = np.zeros(6)
        self.u_actual = np.array([thrust_n], float)
        self.controls = ["Thrust (N)"]
        self.dimU = len(self.controls)
        self.M_RB = np.array(M_RB)
        self.M_A = np.array(M_A)
        self.Minv = np.linalg.inv(self.M_RB + self.M_A)
        self.linear = np.array(LINEAR)
        self.quadratic_abs = np.array(QUADRATIC_ABS)
        self.quadratic_sign = np.array(QUADRATIC_SIGN)
        self.forward_speed = np.array(FORWARD_SPEED)
        self.drift_squared = np.array(DRIFT_SQUARED)

    def damping(self, nu):
        """The hydrodynamic damping force [X Y Z K M N] (N, N m) at nu."""
        return (self.linear @ nu
                + self.quadratic_abs @ (nu * np.abs(nu))
                + (self.quadratic_sign + self.drift_squared) @ (nu * nu)
                + nu[0] * (self.forward_speed @ nu))

    def restoring_force(self, eta):
        """g(eta) of Fossen (gvect): weight at R_G, buoyancy at R_B, wholly submerged."""
        if not self.restoring:
            return np.zeros(6)
        W = MASS * GRAVITY
        B = DENSITY * GRAVITY * VOLUME
        phi, theta = eta[3], eta[4]
        xg, yg, zg = R_G
        xb, yb, zb = R_B
        sth, cth = math.sin(theta), math.cos(theta)
        sphi, cphi = math.sin(phi), math.cos(phi)
        return np.array([
            (W - B) * sth,
            -(W - B) * cth * sphi,
            -(W - B) * cth * cphi,
            -(yg * W - yb * B) * cth * cphi + (zg * W - zb * B) * cth * sphi,
            (zg * W - zb * B) * sth + (xg * W - xb * B) * cth * cphi,
            -(xg * W - xb * B) * cth * sphi - (yg * W - yb * B) * sth,
        ])

    def dynamics(self, eta, nu, u_actual, u_control, sampleTime):
        """[nu, u_actual] = dynamics(eta, nu, u_actual, u_control, sampleTime): one forward
        Euler step of the equations of motion."""
        thrust = u_control[0]
        f = np.array([thrust, 0.0, 0.0])
        tau = np.concatenate([f, np.cross(np.array(R_THRUSTER), f)])
        rhs = (tau + self.damping(nu) - _coriolis(self.M_RB, nu)
               - _coriolis(self.M_A, nu) - self.restoring_force(eta))
        nu_dot = self.Minv @ rhs
        nu = nu + sampleTime * nu_dot
        return nu, np.array([thrust], float)

    def stepInput(self, t):
        """u_control = stepInput(t): the constant thrust."""
        return np.array([self.thrust_n], float)
"#;

/// The Python module.
pub fn write(f: &Fossen, source: &str, thruster_m: [f64; 3]) -> Export {
    let mut notes = f.notes.clone();
    notes.push("the rudder is fixed at the exported angle (the sets were taken there); thrust is a constant force at the thruster, no servo, ballast, moving battery or free surface".into());
    notes.push(
        "integration: PVS's forward Euler, one step per sample (hydrosim: RK4 or DP45)".into(),
    );
    let mut s = String::new();
    s.push_str(&format!(
        "\"\"\"A vehicle for PythonVehicleSimulator, exported by hydrofit from {} at rudder {} deg.\n\nApproximations:\n",
        source.replace('"', "'"),
        num(f.rudder_deg)
    ));
    for n in &notes {
        s.push_str(&format!("- {}\n", n.replace('"', "'")));
    }
    s.push_str("\"\"\"\n\nimport math\n\nimport numpy as np\n\n");
    for (name, value) in constants(f, thruster_m) {
        s.push_str(&format!("{name} = {value}\n"));
    }
    s.push_str(CLASS);
    Export { text: s, notes }
}
