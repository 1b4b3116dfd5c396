//! The uncertainty of the single-axis prediction that combined runs are fitted against.
//!
//! A combined run's residual is `tau - damping(nu)`, and `damping(nu)` is a sum over the
//! fitted sets at the run's rudder angle of `L_j nu_j + Q_j nu_j |nu_j|`. The error of one
//! set's `[L, Q]` is shared by every run that uses the set, so it correlates their residuals;
//! leaving it out would make the derivatives' standard errors too small (a drift run's `v`
//! is below the slowest sway run, where the sway set's `L` carries the prediction). Its
//! covariance, from each set's stored standard errors and `cov_lq`, enters the points'
//! covariance. The analytic rotational terms carry no stated uncertainty.

use hydrosim::coefficients::{CoefficientFile, SetSource};
use hydrosim::frame::{Direction, ForceComponent, VelocityAxis};
use std::collections::BTreeMap;

/// A fitted set whose statistics hold a coefficient pair: rudder angle (micro-degrees), axis,
/// direction.
pub type SetId = (i64, VelocityAxis, Direction);

/// The gradient of a component's single-axis prediction with respect to each set's `[L, Q]`.
pub type Gradient = BTreeMap<SetId, [f64; 2]>;

/// The sets (and weights) the file interpolates between at `rudder_deg`; empty outside the
/// measured angles (the mirror image is not followed: its uncertainty is then left out).
fn neighbours(file: &CoefficientFile, rudder_deg: f64) -> Vec<(f64, f64)> {
    let angles = file.rudder_angles();
    let k = angles.partition_point(|&a| a < rudder_deg - 1e-12);
    match (k.checked_sub(1).map(|i| angles[i]), angles.get(k).copied()) {
        (_, Some(a)) if (a - rudder_deg).abs() <= 1e-12 => vec![(a, 1.0)],
        (Some(a0), Some(a1)) => {
            let w = (rudder_deg - a0) / (a1 - a0);
            vec![(a0, 1.0 - w), (a1, w)]
        }
        _ => Vec::new(),
    }
}

/// The set whose statistics hold the coefficients of (angle, axis, direction): itself, or
/// for a set borrowed from the other direction, that one.
fn holder(file: &CoefficientFile, rudder_deg: f64, axis: VelocityAxis, dir: Direction) -> SetId {
    let borrowed = file.sets.iter().any(|s| {
        s.set.rudder_deg == rudder_deg
            && s.set.axis == axis
            && s.set.direction == dir
            && s.source == SetSource::OtherDirection
    });
    let d = if borrowed { dir.opposite() } else { dir };
    ((rudder_deg * 1e6).round() as i64, axis, d)
}

/// The gradient of the single-axis prediction at `nu` (body velocity, m/s) and `rudder_deg`
/// with respect to each set's `[L, Q]`: the same for every component.
pub fn gradient(file: &CoefficientFile, rudder_deg: f64, nu: [f64; 6]) -> Gradient {
    let mut g = Gradient::new();
    for (angle, weight) in neighbours(file, rudder_deg) {
        for axis in VelocityAxis::ALL {
            let v = nu[axis.index()];
            if v == 0.0 {
                continue;
            }
            let id = holder(file, angle, axis, Direction::of(v));
            let e = g.entry(id).or_insert([0.0; 2]);
            e[0] += weight * v;
            e[1] += weight * v * v.abs();
        }
    }
    g
}

/// The covariance of `[L, Q]` of component `c` in set `id` (zeros when it has no statistics).
pub fn set_covariance(file: &CoefficientFile, id: &SetId, c: ForceComponent) -> [[f64; 2]; 2] {
    let (udeg, axis, dir) = *id;
    let found = file.sets.iter().find(|s| {
        (s.set.rudder_deg * 1e6).round() as i64 == udeg
            && s.set.axis == axis
            && s.set.direction == dir
    });
    match found.and_then(|s| s.stats.get(c.index())) {
        Some(st) => [
            [st.std_error[0].powi(2), st.cov_lq],
            [st.cov_lq, st.std_error[1].powi(2)],
        ],
        None => [[0.0; 2]; 2],
    }
}

/// The factor `U` of the single-axis prediction's covariance of component `c` between the
/// points with gradients `grads`: `Cov(prediction_k, prediction_l) = sum_s g_ks' C_s g_ls =
/// (U U')_kl`, two columns per set (`C_s = F F'` by Cholesky, `U_k = g_ks' F`). A row per
/// point; the sets' columns in their order.
pub fn factor(file: &CoefficientFile, grads: &[&Gradient], c: ForceComponent) -> Vec<Vec<f64>> {
    let mut column: BTreeMap<SetId, usize> = BTreeMap::new();
    for g in grads {
        for id in g.keys() {
            column.entry(*id).or_insert(0);
        }
    }
    let mut chol: BTreeMap<SetId, [f64; 3]> = BTreeMap::new();
    for (k, (id, col)) in column.iter_mut().enumerate() {
        *col = 2 * k;
        let m = set_covariance(file, id, c);
        let f11 = m[0][0].max(0.0).sqrt();
        let f21 = if f11 > 0.0 { m[0][1] / f11 } else { 0.0 };
        let f22 = (m[1][1] - f21 * f21).max(0.0).sqrt();
        chol.insert(*id, [f11, f21, f22]);
    }
    grads
        .iter()
        .map(|g| {
            let mut row = vec![0.0; 2 * column.len()];
            for (id, a) in g.iter() {
                let [f11, f21, f22] = chol[id];
                row[column[id]] = a[0] * f11 + a[1] * f21;
                row[column[id] + 1] = a[1] * f22;
            }
            row
        })
        .collect()
}
