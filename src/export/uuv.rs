//! UUV Simulator: a URDF whose `<gazebo>` block carries the underwater-object plugin with a
//! `fossen` hydrodynamic model (HydrodynamicModel.cc: the plugin turns the link's velocity
//! into SNAME axes itself, so the matrices stay in SNAME axes, damping negative, added mass
//! positive): `tau = L nu + u F nu + diag(Q_ii |nu_i|) nu` with `L` = `linear_damping`,
//! `F` = `linear_damping_forward_speed` and `Q` the diagonal of `quadratic_damping`.

use super::model::{added_mass_margin, Export, Fossen, Mat6};
use super::xml::{flu3, header, num, nums, FRD_TO_FLU};

/// The plugin's three damping matrices of `f`: `(linear, forward_speed, quadratic)` (the
/// quadratic one diagonal: the plugin reads only its diagonal), SNAME axes.
pub fn matrices(f: &Fossen) -> (Mat6, Mat6, Mat6) {
    let linear = f.linear;
    let mut forward: Mat6 = [[0.0; 6]; 6];
    let mut quadratic: Mat6 = [[0.0; 6]; 6];
    for i in 0..6 {
        // Column u: u F_i0 u = F_i0 u^2. Surge's own term carries the fore/aft difference;
        // another component's u|u| term goes in with its ahead value (exact ahead).
        forward[i][0] = f.quadratic_sign[i][0] + if i == 0 { 0.0 } else { f.quadratic_abs[i][0] };
        forward[i][1..].copy_from_slice(&f.forward_speed[i][1..]);
        quadratic[i][i] = f.quadratic_abs[i][i];
    }
    (linear, forward, quadratic)
}

/// What the plugin cannot hold, as notes: the largest dropped term of each kind relative to
/// the diagonal term of its column.
fn dropped(f: &Fossen) -> Vec<String> {
    let mut notes = Vec::new();
    let mut worst = |what: &str, m: &Mat6, keep: &dyn Fn(usize, usize) -> bool| {
        let mut w = (0.0f64, 0, 0);
        for (i, row) in m.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                if keep(i, j) || *v == 0.0 {
                    continue;
                }
                let rel = v.abs() / f.quadratic_abs[j][j].abs().max(1e-12);
                if rel > w.0 {
                    w = (rel, i, j);
                }
            }
        }
        if w.0 > 0.0 {
            let names = ["X", "Y", "Z", "K", "M", "N"];
            let vel = ["u", "v", "w", "p", "q", "r"];
            notes.push(format!(
                "dropped (the plugin has no such term): {what}; the largest is {} on {}, {:.3} of its column's diagonal quadratic term",
                names[w.1], vel[w.2], w.0
            ));
        }
    };
    worst(
        "quadratic cross terms nu_j|nu_j| other than u|u|",
        &f.quadratic_abs,
        &|i, j| i == j || j == 0,
    );
    worst(
        "the nu_j^2 difference of the two directions other than u",
        &f.quadratic_sign,
        &|_, j| j == 0,
    );
    worst("X on v^2, r^2, w^2, q^2", &f.drift_squared, &|_, _| false);
    notes.push("a component's u|u| term other than surge's is written as u^2 with its ahead value (linear_damping_forward_speed, column u): exact ahead, astern it takes the ahead set's sign and size".into());
    notes
}

/// The reduction's notes, what the plugin drops, the added-mass check and the restoring.
fn notes(f: &Fossen) -> Vec<String> {
    let mut notes = f.notes.clone();
    notes.extend(dropped(f));
    let margin = added_mass_margin(&f.body, &f.added_mass);
    if margin <= 0.0 {
        notes.push(format!(
            "WARNING: M_RB - M_A is not positive definite (smallest pivot {margin:.3} of M_RB's largest diagonal entry): UUV Simulator applies the added mass explicitly from a filtered acceleration, which users report unstable in that case (uuv_simulator issue 181); a smaller time step or scaling_added_mass may be needed"
        ));
    }
    notes.push("restoring: the plugin's volume and centre of buoyancy (linear in the bounding box's immersion at the surface), not hydrosim's buoyancy table; no thruster, rudder servo, ballast or moving battery".into());
    notes
}

/// The URDF.
pub fn write(f: &Fossen, source: &str) -> Export {
    let notes = notes(f);
    let (lin, fwd, quad) = matrices(f);
    let cog = flu3(f.body.cog_m);
    let cob = flu3(f.body.cob_m);
    let (i, m) = (f.body.inertia_at_cog(), f.body.mass_kg);
    let ic = |a: usize, b: usize| FRD_TO_FLU[a] * FRD_TO_FLU[b] * i[a][b];
    let rows = |m: &Mat6| {
        m.iter()
            .map(|row| format!("          {}", nums(row.iter().copied())))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let mut s = header("UUV Simulator", source, f.rudder_deg, &notes);
    s.push_str("<robot name=\"hydrofit_robot\">\n  <link name=\"base_link\">\n    <inertial>\n");
    s.push_str(&format!(
        "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n      <mass value=\"{}\"/>\n      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n    </inertial>\n",
        nums(cog),
        num(m),
        num(ic(0, 0)),
        num(ic(0, 1)),
        num(ic(0, 2)),
        num(ic(1, 1)),
        num(ic(1, 2)),
        num(ic(2, 2))
    ));
    let cyl = format!(
        "<origin xyz=\"0 0 0\" rpy=\"0 1.5707963267948966 0\"/>\n      <geometry><cylinder radius=\"{}\" length=\"{}\"/></geometry>",
        num(0.5 * f.body.diameter_m),
        num(f.body.length_m)
    );
    s.push_str(&format!(
        "    <visual>\n      {cyl}\n    </visual>\n    <collision>\n      {cyl}\n    </collision>\n  </link>\n"
    ));
    s.push_str(&format!(
        "  <gazebo>\n    <plugin name=\"uuv_plugin\" filename=\"libuuv_underwater_object_ros_plugin.so\">\n      <fluid_density>{}</fluid_density>\n      <flow_velocity_topic>hydrodynamics/current_velocity</flow_velocity_topic>\n      <debug>0</debug>\n      <link name=\"base_link\">\n        <neutrally_buoyant>0</neutrally_buoyant>\n        <volume>{}</volume>\n        <box><width>{}</width><length>{}</length><height>{}</height></box>\n        <center_of_buoyancy>{}</center_of_buoyancy>\n        <hydrodynamic_model>\n          <type>fossen</type>\n",
        num(f.density_kg_m3),
        num(f.body.volume_m3),
        num(f.body.diameter_m),
        num(f.body.length_m),
        num(f.body.diameter_m),
        nums(cob)
    ));
    for (tag, m) in [
        ("added_mass", &f.added_mass),
        ("linear_damping", &lin),
        ("linear_damping_forward_speed", &fwd),
        ("quadratic_damping", &quad),
    ] {
        s.push_str(&format!(
            "          <{tag}>\n{}\n          </{tag}>\n",
            rows(m)
        ));
    }
    s.push_str(
        "        </hydrodynamic_model>\n      </link>\n    </plugin>\n  </gazebo>\n</robot>\n",
    );
    Export { text: s, notes }
}
