//! Stonefish: a scenario with the robot as a dynamic cylinder. Stonefish computes nearly
//! everything from geometry (volume, buoyancy, added mass from a fitted ellipsoid or
//! cylinder, drag per face); what it accepts explicitly is the mass, the inertia, the centre
//! of gravity and `<hydrodynamics viscous_drag="Cf.." quadratic_drag="Cd.."/>`, one pair per
//! body axis. Its drag (SolidEntity.cpp, `ComputeHydrodynamicForcesSubmerged` and
//! `CorrectHydrodynamicForces`, at b21eb8e): per face approached by the flow, `v |v| (-v.n)
//! A`, times `0.5 rho Cd`, and per face `v_t A` times `rho Cf`. For a translation at speed
//! `U` the first is `0.5 rho Cd S_q U^3` (cubic, with `S_q` the sum over the faces at unit
//! speed), the second `rho Cf S_f U`. The export sets `Cf` from the fitted linear term and
//! `Cd` so that the quadratic term is the fitted one at `speed` (a cubic law matches a
//! quadratic one at one speed), with `S_q` and `S_f` summed over a mesh of the hull as
//! Stonefish sums them.

use super::model::{Export, Fossen};
use super::xml::{header, num, nums};
use crate::tables::stl::{mesh_hull, Tri};

/// `(S_q, S_f)` for a translation along body axis `j` at unit speed over `mesh`: the sizes of
/// the sums Stonefish forms, m^2.
pub fn face_sums(mesh: &[Tri], j: usize) -> (f64, f64) {
    let mut vc = [0.0; 3];
    vc[j] = -1.0; // the fluid relative to a body moving ahead along j
    let (mut q, mut s) = ([0.0f64; 3], [0.0f64; 3]);
    for t in mesh {
        let e1: [f64; 3] = std::array::from_fn(|k| t[1][k] - t[0][k]);
        let e2: [f64; 3] = std::array::from_fn(|k| t[2][k] - t[0][k]);
        let n = [
            e1[1] * e2[2] - e1[2] * e2[1],
            e1[2] * e2[0] - e1[0] * e2[2],
            e1[0] * e2[1] - e1[1] * e2[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if len < 1e-12 {
            continue;
        }
        let n1 = n.map(|v| v / len);
        let a = 0.5 * len;
        let vn = vc[0] * n1[0] + vc[1] * n1[1] + vc[2] * n1[2];
        if vn < -1e-12 {
            for k in 0..3 {
                q[k] += vc[k] * 1.0 * (-vn) * a;
            }
        }
        let vt: [f64; 3] = std::array::from_fn(|k| vc[k] - vn * n1[k]);
        if vt.iter().map(|v| v * v).sum::<f64>() > 1e-9 {
            for k in 0..3 {
                s[k] += vt[k] * a;
            }
        }
    }
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    (norm(q), norm(s))
}

/// Stonefish's `(Cd, Cf)` per body axis for `f` at `speed` (m/s), and the notes of what
/// that leaves out.
pub fn coefficients(f: &Fossen, speed: f64) -> ([f64; 3], [f64; 3], Vec<String>) {
    let mesh = mesh_hull(&f.body.hull, 96, 64);
    let rho = f.density_kg_m3;
    let (mut cd, mut cf) = ([0.0; 3], [0.0; 3]);
    let mut clamped = Vec::new();
    for j in 0..3 {
        let (sq, sf) = face_sums(&mesh, j);
        let q = f.quadratic_abs[j][j];
        let l = f.linear[j][j];
        cd[j] = -2.0 * q / (rho * sq * speed);
        cf[j] = -l / (rho * sf);
        for (v, what) in [(&mut cd[j], "Cd"), (&mut cf[j], "Cf")] {
            if *v < 0.0 {
                clamped.push(format!("{what} on {}", ["x", "y", "z"][j]));
                *v = 0.0;
            }
        }
    }
    let mut notes = vec![format!(
        "Stonefish's face drag is cubic in the speed of a translation: Cd matches the fitted quadratic term at --speed {} m/s only (at half that speed its drag is half the fitted one, at twice it twice); Cf carries the fitted linear term exactly",
        num(speed)
    )];
    notes.push("one Cd and one Cf per body axis, symmetric: the mean of the two directions' quadratic terms; every cross term, the rudder's side force and the manoeuvring derivatives are dropped (Stonefish has no coefficient for them, and its bodies get no lift)".into());
    notes.push("rotational damping: Stonefish's own, from the same per-face drag of the rotating hull (not settable)".into());
    notes.push("added mass: Stonefish's own, from a cylinder fitted to the geometry (diagonal, one mean translational value), not the file's".into());
    notes.push("buoyancy: Stonefish's own from the cylinder's volume (and per face at the surface); inertia: the principal moments about the centre of gravity (products of inertia dropped)".into());
    if !clamped.is_empty() {
        notes.push(format!(
            "set to 0 (Stonefish takes none below 0; the fitted term was not dissipative): {}",
            clamped.join(", ")
        ));
    }
    (cd, cf, notes)
}

/// The scenario XML.
pub fn write(f: &Fossen, source: &str, speed: f64) -> Export {
    let (cd, cf, extra) = coefficients(f, speed);
    let mut notes = f.notes.clone();
    notes.extend(extra);
    let b = &f.body;
    let i = b.inertia_at_cog();
    let i_cg = [i[0][0], i[1][1], i[2][2]];
    let mut s = header("Stonefish", source, f.rudder_deg, &notes);
    s.push_str(&format!(
        "<scenario>\n  <environment>\n    <ned latitude=\"0.0\" longitude=\"0.0\"/>\n    <ocean>\n      <water density=\"{}\"/>\n    </ocean>\n  </environment>\n  <materials>\n    <material name=\"Hull\" density=\"{}\" restitution=\"0.5\"/>\n  </materials>\n  <looks>\n    <look name=\"Yellow\" rgb=\"1.0 0.9 0.0\" roughness=\"0.3\"/>\n  </looks>\n",
        num(f.density_kg_m3),
        num(b.mass_kg / b.volume_m3)
    ));
    s.push_str(&format!(
        "  <dynamic name=\"hydrofit_robot\" type=\"cylinder\" physics=\"submerged\" buoyant=\"true\">\n    <dimensions radius=\"{}\" height=\"{}\"/>\n    <origin xyz=\"0.0 0.0 0.0\" rpy=\"0.0 1.5707963267948966 0.0\"/>\n    <material name=\"Hull\"/>\n    <look name=\"Yellow\"/>\n    <mass value=\"{}\"/>\n    <inertia xyz=\"{}\"/>\n    <cg xyz=\"{}\" rpy=\"0.0 0.0 0.0\"/>\n    <hydrodynamics viscous_drag=\"{}\" quadratic_drag=\"{}\"/>\n    <world_transform xyz=\"0.0 0.0 5.0\" rpy=\"0.0 0.0 0.0\"/>\n  </dynamic>\n</scenario>\n",
        num(0.5 * b.diameter_m),
        num(b.length_m),
        num(b.mass_kg),
        nums(i_cg),
        nums(b.cog_m),
        nums(cf),
        nums(cd)
    ));
    Export { text: s, notes }
}
