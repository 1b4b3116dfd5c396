//! gz-sim: a minimal model SDF whose link carries the rigid body and the added mass as
//! `<fluid_added_mass>` (applied implicitly by DART, so that an added mass larger than the
//! mass, as this robot's in sway, stays stable), and the Hydrodynamics system's damping tags
//! (`<xU>`, `<xUabsU>`, `<yVU>`, ...: `tau_i += lin_ij v_j + quadAbs_ijk |v_k| v_j + quad_ijk
//! v_k v_j`, Hydrodynamics.cc) in the link's REP-103 axes (x forward, y port, z up).

use super::model::{Export, Fossen};
use super::xml::{flu3, header, num, FRD_TO_FLU};

/// SNAME letters of the force rows and the velocity columns, as the system builds its tags.
const FORCE: [char; 6] = ['x', 'y', 'z', 'k', 'm', 'n'];
const VEL: [char; 6] = ['U', 'V', 'W', 'P', 'Q', 'R'];

/// The damping tags of `f` in FLU axes: (tag, value), zeros left out.
pub fn damping_tags(f: &Fossen) -> Vec<(String, f64)> {
    let t = FRD_TO_FLU;
    let mut tags = Vec::new();
    for i in 0..6 {
        for j in 0..6 {
            let (fi, vj) = (FORCE[i], VEL[j]);
            let push = |tags: &mut Vec<(String, f64)>, name: String, v: f64| {
                if v != 0.0 {
                    tags.push((name, v));
                }
            };
            push(&mut tags, format!("{fi}{vj}"), t[i] * t[j] * f.linear[i][j]);
            push(
                &mut tags,
                format!("{fi}{vj}abs{vj}"),
                t[i] * t[j] * f.quadratic_abs[i][j],
            );
            // nu_j^2 is the same in both axes.
            push(
                &mut tags,
                format!("{fi}{vj}{vj}"),
                t[i] * (f.quadratic_sign[i][j] + f.drift_squared[i][j]),
            );
            if j > 0 {
                push(
                    &mut tags,
                    format!("{fi}{vj}U"),
                    t[i] * t[j] * f.forward_speed[i][j],
                );
            }
        }
    }
    tags
}

/// The `<fluid_added_mass>` entries (upper triangle, `xx xy .. rr`) in FLU axes.
pub fn added_mass_tags(f: &Fossen) -> Vec<(String, f64)> {
    let names = ['x', 'y', 'z', 'p', 'q', 'r'];
    let t = FRD_TO_FLU;
    let mut out = Vec::new();
    for i in 0..6 {
        for j in i..6 {
            out.push((
                format!("{}{}", names[i], names[j]),
                t[i] * t[j] * f.added_mass[i][j],
            ));
        }
    }
    out
}

/// The inertia about the centre of gravity in FLU axes.
fn inertia_at_cog(f: &Fossen) -> [[f64; 3]; 3] {
    let (i, t) = (f.body.inertia_at_cog(), FRD_TO_FLU);
    std::array::from_fn(|a| std::array::from_fn(|b| t[a] * t[b] * i[a][b]))
}

/// The model SDF.
pub fn write(f: &Fossen, source: &str) -> Export {
    let mut notes = f.notes.clone();
    notes.push("axes: the link's REP-103 axes (x forward, y port, z up), converted from SNAME (y starboard, z down) by a rotation of pi about x".into());
    notes.push("added mass as the link's <fluid_added_mass> (DART applies it implicitly, with its Coriolis and Munk terms); with another physics engine use the plugin's <xDotU>.. tags (negative), which gz-sim applies explicitly and which are unstable here if M_A exceeds M_RB".into());
    notes.push("restoring: gz-sim's Buoyancy system from the collision cylinder, not hydrosim's buoyancy table; no thruster, rudder servo, ballast or moving battery".into());
    let cog = flu3(f.body.cog_m);
    let i = inertia_at_cog(f);
    let mut s = header("gz-sim", source, f.rudder_deg, &notes);
    s.push_str("<sdf version=\"1.11\">\n  <model name=\"hydrofit_robot\">\n    <link name=\"base_link\">\n      <inertial>\n");
    s.push_str(&format!(
        "        <pose>{} {} {} 0 0 0</pose>\n        <mass>{}</mass>\n        <inertia>\n",
        num(cog[0]),
        num(cog[1]),
        num(cog[2]),
        num(f.body.mass_kg)
    ));
    for (name, (a, b)) in [
        ("ixx", (0, 0)),
        ("ixy", (0, 1)),
        ("ixz", (0, 2)),
        ("iyy", (1, 1)),
        ("iyz", (1, 2)),
        ("izz", (2, 2)),
    ] {
        s.push_str(&format!("          <{name}>{}</{name}>\n", num(i[a][b])));
    }
    s.push_str("        </inertia>\n        <fluid_added_mass>\n");
    for (name, v) in added_mass_tags(f) {
        s.push_str(&format!("          <{name}>{}</{name}>\n", num(v)));
    }
    s.push_str("        </fluid_added_mass>\n      </inertial>\n");
    let shape = format!(
        "<geometry><cylinder><radius>{}</radius><length>{}</length></cylinder></geometry>",
        num(0.5 * f.body.diameter_m),
        num(f.body.length_m)
    );
    for kind in ["collision", "visual"] {
        s.push_str(&format!(
            "      <{kind} name=\"hull_{kind}\">\n        <pose>0 0 0 0 1.5707963267948966 0</pose>\n        {shape}\n      </{kind}>\n"
        ));
    }
    s.push_str("    </link>\n    <plugin filename=\"gz-sim-hydrodynamics-system\" name=\"gz::sim::systems::Hydrodynamics\">\n      <link_name>base_link</link_name>\n");
    for (name, v) in damping_tags(f) {
        s.push_str(&format!("      <{name}>{}</{name}>\n", num(v)));
    }
    s.push_str("    </plugin>\n  </model>\n</sdf>\n");
    Export { text: s, notes }
}
