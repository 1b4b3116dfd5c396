//! The prime-system derivatives of a fitted manoeuvring section
//! ([`hydrosim::coefficients::prime`]): the slope at zero drift (angle of attack, rate) of
//! the fitted model at the runs' speed U. For a total-force plane that is the lift term
//! times U; for an increment plane the single-axis part is added: the mean over the two
//! directions of the rudder-0 sway (heave) sets' linear term, and the rotational damping's
//! linear term for `N'r` (`M'q`).

use hydrosim::coefficients::manoeuvring::{Manoeuvring, ModelForm, Plane, Regressor};
use hydrosim::coefficients::prime::{PrimeDerivative, PrimeSystem};
use hydrosim::coefficients::CoefficientFile;
use hydrosim::frame::{Direction, ForceComponent as C, VelocityAxis};

/// Symbol, component, lift term, power of L in the denominator.
const TABLE: [(&str, C, Regressor, i32); 8] = [
    ("Y'v", C::Y, Regressor::UV, 2),
    ("N'v", C::N, Regressor::UV, 3),
    ("Y'r", C::Y, Regressor::UR, 3),
    ("N'r", C::N, Regressor::UR, 4),
    ("Z'w", C::Z, Regressor::UW, 2),
    ("M'w", C::M, Regressor::UW, 3),
    ("Z'q", C::Z, Regressor::UQ, 3),
    ("M'q", C::M, Regressor::UQ, 4),
];

/// The single-axis slope of component `c` along the translation or rate of `term` at
/// rudder 0 (increment planes only), N or N m per m/s or rad/s.
fn single_axis_slope(file: &CoefficientFile, c: C, term: Regressor) -> f64 {
    let axis = match term {
        Regressor::UV => VelocityAxis::V,
        Regressor::UW => VelocityAxis::W,
        Regressor::UR => {
            return if c == C::N {
                file.rotational.linear[2]
            } else {
                0.0
            }
        }
        _ => {
            return if c == C::M {
                file.rotational.linear[1]
            } else {
                0.0
            }
        }
    };
    let l: Vec<f64> = [Direction::Positive, Direction::Negative]
        .iter()
        .filter_map(|&d| file.set_at(0.0, axis, d).ok())
        .map(|s| s.linear[c.index()])
        .collect();
    if l.is_empty() {
        0.0
    } else {
        l.iter().sum::<f64>() / l.len() as f64
    }
}

/// The median resultant speed of the runs of `plane`, m/s.
fn speed(m: &Manoeuvring, plane: Plane) -> Option<f64> {
    let mut u: Vec<f64> = m
        .points
        .iter()
        .filter(|p| p.plane == plane)
        .map(|p| (p.nu[0].powi(2) + p.nu[1].powi(2) + p.nu[2].powi(2)).sqrt())
        .collect();
    u.sort_by(f64::total_cmp);
    u.get(u.len() / 2).copied()
}

/// The prime derivatives of `m` (fitted against `file`) with reference length `length_m`;
/// `None` when no plane has a lift term.
pub fn prime(file: &CoefficientFile, m: &Manoeuvring, length_m: f64) -> Option<PrimeSystem> {
    let rho = file.density_kg_m3;
    let mut derivatives = Vec::new();
    let mut reference_speed = None;
    for (symbol, c, term, k) in TABLE {
        let Some(pf) = m.plane(term.plane()) else {
            continue;
        };
        let (Some((a, se)), Some(u)) = (
            pf.fit_of(c).and_then(|f| f.get(term)),
            speed(m, term.plane()),
        ) else {
            continue;
        };
        reference_speed.get_or_insert(u);
        let base = match pf.form {
            ModelForm::Increment => single_axis_slope(file, c, term),
            ModelForm::Total => 0.0,
        };
        let scale = 0.5 * rho * u * length_m.powi(k);
        derivatives.push(PrimeDerivative {
            symbol: symbol.into(),
            value: (a * u + base) / scale,
            std_error: se * u / scale,
        });
    }
    Some(PrimeSystem {
        length_m,
        speed_mps: reference_speed?,
        density_kg_m3: rho,
        moment_reference: "CO (the body frame's origin; moments of the runs moved to it)".into(),
        derivatives,
    })
}
