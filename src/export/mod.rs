//! A coefficient file in the simulators users already run: the fitted model reduced to the
//! constant-coefficient Fossen form those simulators hold ([`Fossen`]), with every
//! approximation that takes written down ([`Fossen::notes`]), and one writer per target
//! (`gz`: gz-sim's Hydrodynamics system in a minimal model SDF; `uuv`: UUV Simulator's
//! `fossen` hydrodynamic model in a URDF; `pvs`: a PythonVehicleSimulator vehicle class;
//! `stonefish`: a Stonefish scenario with its drag overrides).
//!
//! hydrosim's model is richer than any target: damping sets per rudder angle and per
//! direction of each velocity, manoeuvring derivatives fitted as increments, a buoyancy
//! table. The reduction, in SNAME/Fossen axes (x forward, y starboard, z down) about CO:
//! - the sets at the chosen rudder angle, interpolated between the fitted angles as the
//!   simulator does;
//! - per velocity `nu_j`, the two directions' `L` and `Q` as `tau_i = L_ij nu_j +
//!   a_ij nu_j |nu_j| + b_ij nu_j^2`, with `a = (Q+ + Q-) / 2` and `b = (Q+ - Q-) / 2`
//!   (exact for the quadratic part in both directions) and `L` the mean of the two (the
//!   one approximation of the sets: no target has a `|nu_j|` term);
//! - the rotational terms as they are;
//! - the manoeuvring derivatives `u v`, `u r`, `u w`, `u q` as forward-speed terms, with
//!   the part of the added-mass Coriolis force bilinear in u put back: the fitted
//!   derivatives hold it (steady CFD sees the Munk moment) and the targets apply all of
//!   `-C_A(nu) nu` themselves, so it must count once.

pub mod gz;
mod model;
pub mod pvs;
pub mod stonefish;
pub mod uuv;
mod xml;

pub use model::{added_mass_margin, Body, Export, Fossen, Mat6};

use crate::error::{Error, Result};
use hydrosim::coefficients::manoeuvring::added_mass_coupling;
use hydrosim::coefficients::terms::{Plane, Regressor};
use hydrosim::coefficients::{CoefficientFile, Manoeuvring};
use hydrosim::frame::{Direction, ForceComponent, VelocityAxis};
use std::path::Path;

/// The simulators hydrofit exports to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// gz-sim's Hydrodynamics system (`gz::sim::systems::Hydrodynamics`), in a minimal
    /// model SDF with the added mass as the link's `<fluid_added_mass>`.
    Gz,
    /// UUV Simulator's underwater-object plugin, `hydrodynamic_model type="fossen"`, in a
    /// URDF.
    Uuv,
    /// PythonVehicleSimulator: a vehicle class (Python module) its main loop flies.
    Pvs,
    /// Stonefish: a scenario with the robot as a dynamic cylinder and its drag overrides.
    Stonefish,
}

impl Target {
    /// `gz`, `uuv`, `pvs` or `stonefish`, as on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Target::Gz => "gz",
            Target::Uuv => "uuv",
            Target::Pvs => "pvs",
            Target::Stonefish => "stonefish",
        }
    }
}

/// Reduce `file` at `rudder_deg` for the rigid body `body`; `path` names the file in errors.
/// Refused: a rudder angle outside the fitted ones (the sets would be extrapolated), and
/// manoeuvring planes fitted as total forces (captive-model data: their sets would have to
/// be rebuilt from the derivatives, which this reduction does not do).
pub fn reduce(file: &CoefficientFile, rudder_deg: f64, body: Body, path: &Path) -> Result<Fossen> {
    if let Some(m) = &file.manoeuvring {
        for plane in Plane::ALL {
            if m.plane(plane).is_some_and(|fit| !fit.form.is_increment()) {
                return Err(Error::invalid(
                    path,
                    None,
                    format!("the {} plane's derivatives are fitted as total forces (captive-model data without single-axis runs): exporting them needs damping sets rebuilt from the derivatives, which hydrofit does not do yet; no file written", plane.name()),
                ));
            }
        }
    }
    let angles = file.rudder_angles();
    if angles.is_empty() {
        return Err(Error::invalid(
            path,
            None,
            "the file has no single-axis damping sets to export",
        ));
    }
    let (lo, hi) = angles
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if !(rudder_deg >= lo - 1e-9 && rudder_deg <= hi + 1e-9) {
        return Err(Error::invalid(
            path,
            None,
            format!("--rudder {rudder_deg} deg is outside the fitted rudder angles {lo} to {hi} deg: the sets would be extrapolated"),
        ));
    }
    let mut f = Fossen {
        rudder_deg,
        density_kg_m3: file.density_kg_m3,
        added_mass: file.added_mass.matrix,
        linear: [[0.0; 6]; 6],
        quadratic_abs: [[0.0; 6]; 6],
        quadratic_sign: [[0.0; 6]; 6],
        forward_speed: [[0.0; 6]; 6],
        drift_squared: [[0.0; 6]; 6],
        body,
        notes: Vec::new(),
    };
    sets(file, rudder_deg, &mut f, path)?;
    for k in 0..3 {
        f.linear[3 + k][3 + k] += file.rotational.linear[k];
        f.quadratic_abs[3 + k][3 + k] += file.rotational.quadratic[k];
    }
    f.notes.push(format!(
        "rotational damping K_p, M_q, N_r: {}",
        file.rotational.source
    ));
    match &file.manoeuvring {
        Some(m) => manoeuvring(m, &mut f),
        None => f.notes.push(
            "no manoeuvring derivatives in the file (no combined-motion runs): the lift of a hull at a drift angle and the Munk moment's fitted part are not exported; hydrosim adds its analytic lift model, the targets fly without it".into(),
        ),
    }
    if !file.absent.is_empty() {
        f.notes.push(format!(
            "components not measured, written as 0: {}",
            file.absent
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    Ok(f)
}

/// The damping sets at `rudder_deg`, both directions of each axis combined.
fn sets(file: &CoefficientFile, rudder_deg: f64, f: &mut Fossen, path: &Path) -> Result<()> {
    let mut worst: (f64, String) = (0.0, String::new());
    for axis in VelocityAxis::ALL {
        let j = axis.index();
        let get = |d| {
            file.set_at(rudder_deg, axis, d)
                .map_err(|e| Error::invalid(path, None, e.to_string()))
        };
        let (p, n) = (get(Direction::Positive)?, get(Direction::Negative)?);
        // The set's own force at 1 m/s (times half the hull's length for a moment): the
        // scale of a difference.
        let own = (p.linear[j] + p.quadratic[j]).abs().max(1e-12);
        let scale = |i: usize| {
            if i < 3 {
                own
            } else {
                own * 0.5 * f.body.length_m
            }
        };
        for i in 0..6 {
            f.linear[i][j] = 0.5 * (p.linear[i] + n.linear[i]);
            f.quadratic_abs[i][j] = 0.5 * (p.quadratic[i] + n.quadratic[i]);
            f.quadratic_sign[i][j] = 0.5 * (p.quadratic[i] - n.quadratic[i]);
            // How far the mean linear term is from each direction's at 1 m/s, against the
            // set's largest force (moment) there.
            let off = 0.5 * (p.linear[i] - n.linear[i]).abs() / scale(i);
            if off > worst.0 {
                let c = ForceComponent::ALL[i];
                worst = (off, format!("{c} from {axis}"));
            }
        }
    }
    f.notes.push(format!(
        "sets at rudder {rudder_deg} deg; each velocity's linear term is the mean of its two directions (no target holds a |nu| term); the largest difference this leaves at 1 m/s is {:.2} % of the set's own force (for a moment, times half the hull's length) ({})",
        100.0 * worst.0,
        worst.1
    ));
    f.notes.push(
        "the quadratic terms of the two directions are kept exactly as a nu|nu| term (their mean) and a nu^2 term (half their difference)".into(),
    );
    Ok(())
}

/// The manoeuvring derivatives as forward-speed terms, the added-mass coupling put back.
fn manoeuvring(m: &Manoeuvring, f: &mut Fossen) {
    // The u nu_j coefficients of C_A(nu) nu (bilinear, so u = nu_j = 1 gives them), which
    // the targets subtract with the rest of it.
    let coupling = |j: usize, plane: Plane| -> [f64; 6] {
        let mut nu = [0.0; 6];
        nu[0] = 1.0;
        nu[j] = 1.0;
        added_mass_coupling(&f.added_mass, nu, plane)
    };
    let includes = m.includes_added_mass_coupling;
    for (plane, j, term) in [
        (Plane::Horizontal, 1, Regressor::UV),
        (Plane::Horizontal, 5, Regressor::UR),
        (Plane::Vertical, 2, Regressor::UW),
        (Plane::Vertical, 4, Regressor::UQ),
    ] {
        if m.plane(plane).is_none() {
            continue;
        }
        // The fitted derivative holds -c (steady CFD sees the Munk moment); the target adds
        // -C_A(nu) nu, which holds -c again: the export adds c back once.
        let c = if includes {
            coupling(j, plane)
        } else {
            [0.0; 6]
        };
        for comp in ForceComponent::ALL {
            let i = comp.index();
            if let Some((v, _)) = m.derivative(comp, term) {
                f.forward_speed[i][j] += v + c[i];
            }
        }
    }
    for (j, term) in [
        (1, Regressor::VV),
        (5, Regressor::RR),
        (2, Regressor::WW),
        (4, Regressor::QQ),
    ] {
        if let Some((v, _)) = m.derivative(ForceComponent::X, term) {
            f.drift_squared[0][j] += v;
        }
    }
    for (j, term) in [
        (1, Regressor::VAbsV),
        (5, Regressor::RAbsR),
        (2, Regressor::WAbsW),
        (4, Regressor::QAbsQ),
    ] {
        for comp in ForceComponent::ALL {
            if let Some((v, _)) = m.derivative(comp, term) {
                f.quadratic_abs[comp.index()][j] += v;
            }
        }
    }
    let less = ", with the added-mass coupling (Munk moment) the target computes from M_A put back so that it counts once";
    f.notes.push(format!(
        "manoeuvring derivatives (u v, u r, u w, u q) as forward-speed terms{}; their rudder dependence is the fit's pooled value",
        if includes { less } else { "" }
    ));
}

/// What a writer needs besides the reduction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The thruster's position, body axes, m (the targets that fly it).
    pub thruster_m: [f64; 3],
    /// The speed at which a target's drag law is matched to the fitted one where the two
    /// laws differ (Stonefish's is cubic), m/s.
    pub speed_mps: f64,
}

/// Write `fossen` for `target`; `source` names the coefficient file in the header.
pub fn export(target: Target, fossen: &Fossen, source: &str, options: Options) -> Export {
    match target {
        Target::Gz => gz::write(fossen, source),
        Target::Uuv => uuv::write(fossen, source),
        Target::Pvs => pvs::write(fossen, source, options.thruster_m),
        Target::Stonefish => stonefish::write(fossen, source, options.speed_mps),
    }
}
