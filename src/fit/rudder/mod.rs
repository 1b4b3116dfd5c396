//! The rudder model fitted from a coefficient file's surge points, as a caller of the one
//! estimation engine: per surge direction and component, `tau_c = h_c(u) + beta q g(delta)`
//! (`q = 1/2 rho u|u|`, `g` the MMG form of [`RudderForm`], `h_c(u)` one free value per
//! speed), weighted by the file's noise model at the fitted values, as the damping series
//! are. The speed and angle laws are tested by nested fits (one `beta` per speed, one per
//! angle). The form, what the data determine and what comes from Fujii's formula are in
//! [`hydrosim::coefficients::rudder_model`].

pub mod report;

use super::estimate::{self, Estimate, PointCovariance};
use hydrosim::coefficients::rudder_model::{
    fujii_lift_slope, Estimated, PartialEstimate, RudderFit, RudderForm, RudderGeometry, RudderTerm,
};
use hydrosim::coefficients::{CoefficientFile, NoiseModel, SetSource, UncertaintyBasis};
use hydrosim::frame::{Direction, ForceComponent, VelocityAxis};

/// One surge run as the rudder fit sees it.
struct Run {
    rudder_deg: f64,
    /// Index of its speed group.
    speed: usize,
    u: f64,
    tau: [f64; 6],
    uncertainty: [f64; 6],
    basis: UncertaintyBasis,
    /// Left out of component c's damping fit (an outlier there).
    dropped: [bool; 6],
}

/// The surge runs of one direction and the speeds at which two or more angles were run.
struct Runs {
    runs: Vec<Run>,
    speeds: Vec<f64>,
    angles: Vec<f64>,
}

/// A fit's conditioning limit: the design's columns are indicators and one regressor.
const MAX_CONDITION: f64 = 1e12;

/// Every surge direction's rudder model of `file`, with the planform `geometry` for the
/// factors the data cannot give: empty when no direction has runs at two rudder angles
/// and one speed.
pub fn fit_rudder(file: &CoefficientFile, geometry: &RudderGeometry) -> Vec<RudderFit> {
    [Direction::Positive, Direction::Negative]
        .into_iter()
        .filter_map(|d| fit_direction(file, geometry, d))
        .collect()
}

/// The runs of the surge sets of direction `d`, grouped by speed (relative 1e-6), keeping
/// the speeds with runs at two or more angles.
fn surge_runs(file: &CoefficientFile, d: Direction) -> Option<Runs> {
    let mut runs = Vec::new();
    let mut speeds: Vec<f64> = Vec::new();
    for s in file.sets.iter().filter(|s| {
        s.source == SetSource::Cfd && s.set.axis == VelocityAxis::U && s.set.direction == d
    }) {
        for p in &s.points {
            let dropped = std::array::from_fn(|c| {
                s.stats.get(c).is_some_and(|st| {
                    st.dropped
                        .iter()
                        .any(|q| q.nu == p.nu && q.value == p.tau[c])
                })
            });
            let speed = match speeds.iter().position(|v| same_speed(*v, p.nu.abs())) {
                Some(k) => k,
                None => {
                    speeds.push(p.nu.abs());
                    speeds.len() - 1
                }
            };
            runs.push(Run {
                rudder_deg: s.set.rudder_deg,
                speed,
                u: p.nu,
                tau: p.tau,
                uncertainty: p.uncertainty,
                basis: p.basis,
                dropped,
            });
        }
    }
    let angles_at = |k: usize| distinct(runs.iter().filter(|r| r.speed == k).map(|r| r.rudder_deg));
    let keep: Vec<usize> = (0..speeds.len())
        .filter(|&k| angles_at(k).len() >= 2)
        .collect();
    if keep.is_empty() {
        return None;
    }
    runs.retain(|r| keep.contains(&r.speed));
    for r in &mut runs {
        r.speed = keep.iter().position(|&k| k == r.speed).unwrap_or(0);
    }
    let angles = distinct(runs.iter().map(|r| r.rudder_deg));
    Some(Runs {
        speeds: keep.iter().map(|&k| speeds[k]).collect(),
        angles,
        runs,
    })
}

fn same_speed(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs())
}

fn distinct(v: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = v.collect();
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}

/// How the regressor is split: one `beta` for all runs, or one per speed or per angle.
#[derive(Clone, Copy, PartialEq)]
enum Split {
    Common,
    BySpeed,
    ByAngle,
}

/// The design of component `c` under `split`: one indicator per speed, then the rudder
/// regressor(s) `q g(delta)`; the angles of `ByAngle` skip rudder 0 (its regressor is 0).
fn design(runs: &Runs, rows: &[&Run], form: RudderForm, rho: f64, split: Split) -> Vec<Vec<f64>> {
    let nonzero: Vec<f64> = runs.angles.iter().copied().filter(|a| *a != 0.0).collect();
    let groups = match split {
        Split::Common => 1,
        Split::BySpeed => runs.speeds.len(),
        Split::ByAngle => nonzero.len(),
    };
    rows.iter()
        .map(|r| {
            let mut x = vec![0.0; runs.speeds.len() + groups];
            x[r.speed] = 1.0;
            let g = match split {
                Split::Common => 0,
                Split::BySpeed => r.speed,
                Split::ByAngle => nonzero.iter().position(|a| *a == r.rudder_deg).unwrap_or(0),
            };
            x[runs.speeds.len() + g] =
                0.5 * rho * r.u * r.u.abs() * form.angle_factor(r.rudder_deg.to_radians());
            x
        })
        .collect()
}

/// Fit the rows of component `c` on `x`: reweighted by the noise model at the fitted values
/// (four rounds) when the file has one, else ordinary least squares.
fn weighted_fit(
    x: &[Vec<f64>],
    rows: &[&Run],
    c: ForceComponent,
    noise: Option<&NoiseModel>,
) -> Option<Estimate> {
    let y: Vec<f64> = rows.iter().map(|r| r.tau[c.index()]).collect();
    let Some(m) = noise else {
        return estimate::fit(x, &y, &PointCovariance::unit(y.len()), MAX_CONDITION).ok();
    };
    estimate::reweighted(x, &y, y.clone(), 4, MAX_CONDITION, |at| {
        let w = rows
            .iter()
            .zip(at)
            .map(|(r, &t)| {
                let u = r.uncertainty[c.index()] * m.uncertainty_factor(r.basis, c.kind());
                1.0 / (m.sigma(c, t).powi(2) + u * u)
            })
            .collect();
        PointCovariance::weights(w)
    })
    .ok()
}

/// The regressors' estimates of a split fit (the columns after the speeds' indicators).
fn partials(e: &Estimate, first: usize, at: &[f64]) -> Vec<PartialEstimate> {
    let cov = e.covariance();
    at.iter()
        .enumerate()
        .map(|(k, &a)| PartialEstimate {
            at: a,
            coefficient: e.beta[first + k],
            std_error: cov[first + k][first + k].max(0.0).sqrt(),
        })
        .collect()
}

/// The probability of the common fit against a split one (nested, chi-square of the
/// difference), when the noise is known and the split adds columns.
fn nested_p(common: &Estimate, split: &Estimate) -> Option<f64> {
    let extra = common.dof.checked_sub(split.dof).filter(|d| *d > 0)?;
    common
        .cov
        .known
        .then(|| crate::stats::chi2_upper_p((common.chi2 - split.chi2).max(0.0), extra as f64))
}

/// One component's rudder term, `None` with too few runs to fit.
fn fit_term(
    runs: &Runs,
    c: ForceComponent,
    form: RudderForm,
    file: &CoefficientFile,
) -> Option<RudderTerm> {
    let rows: Vec<&Run> = runs.runs.iter().filter(|r| !r.dropped[c.index()]).collect();
    let rho = file.density_kg_m3;
    let noise = file.noise_model.as_ref();
    let fit = |split| weighted_fit(&design(runs, &rows, form, rho, split), &rows, c, noise);
    let common = fit(Split::Common)?;
    let p = runs.speeds.len();
    if common.dof == 0 {
        return None;
    }
    let known = common.cov.known;
    let var = common.covariance()[p][p];
    let consistent_p = crate::stats::chi2_upper_p(common.chi2, common.dof as f64);
    let inconsistent = known && consistent_p < 0.01;
    let scale = if inconsistent {
        common.chi2 / common.dof as f64
    } else {
        1.0
    };
    let by_speed = fit(Split::BySpeed);
    let by_angle = fit(Split::ByAngle);
    let nonzero: Vec<f64> = runs.angles.iter().copied().filter(|a| *a != 0.0).collect();
    Some(RudderTerm {
        component: c,
        form,
        coefficient: common.beta[p],
        std_error: (var * scale).max(0.0).sqrt(),
        n_points: rows.len(),
        dof: common.dof,
        chi2: common.chi2,
        inconsistent,
        speed_law_p: by_speed.as_ref().and_then(|e| nested_p(&common, e)),
        by_speed: by_speed.map_or_else(Vec::new, |e| partials(&e, p, &runs.speeds)),
        angle_law_p: by_angle.as_ref().and_then(|e| nested_p(&common, e)),
        by_angle: by_angle.map_or_else(Vec::new, |e| partials(&e, p, &nonzero)),
    })
}

/// `a / b` with the standard error of independent estimates (first order).
fn ratio(a: Estimated, b: Estimated) -> Estimated {
    let value = a.value / b.value;
    let rel = ((a.std_error / a.value).powi(2) + (b.std_error / b.value).powi(2)).sqrt();
    Estimated {
        value,
        std_error: (value * rel).abs(),
    }
}

fn estimated(t: Option<&RudderTerm>, sign: f64) -> Option<Estimated> {
    t.map(|t| Estimated {
        value: sign * t.coefficient,
        std_error: t.std_error,
    })
}

/// The rudder model of surge direction `d`.
fn fit_direction(
    file: &CoefficientFile,
    geometry: &RudderGeometry,
    d: Direction,
) -> Option<RudderFit> {
    let runs = surge_runs(file, d)?;
    let terms: Vec<RudderTerm> = ForceComponent::ALL
        .into_iter()
        .filter(|c| !file.absent.contains(c))
        .filter_map(|c| fit_term(&runs, c, RudderForm::of(c)?, file))
        .collect();
    if terms.is_empty() {
        return None;
    }
    let term = |c| terms.iter().find(|t| t.component == c);
    let c_y = estimated(term(ForceComponent::Y), -1.0);
    let c_x = estimated(term(ForceComponent::X), -1.0);
    let f_alpha = fujii_lift_slope(geometry.lambda());
    let formula = Estimated {
        value: geometry.area_m2() * f_alpha,
        std_error: 0.0,
    };
    let lever = c_y
        .zip(estimated(term(ForceComponent::N), -1.0))
        .map(|(y, n)| ratio(n, y));
    let height = c_y
        .zip(estimated(term(ForceComponent::K), 1.0))
        .map(|(y, k)| ratio(k, y));
    let notes = notes(&runs, geometry, f_alpha, &terms);
    Some(RudderFit {
        direction: d,
        rudder_deg: runs.angles.clone(),
        speeds_mps: runs.speeds.clone(),
        c_y_m2: c_y,
        c_x_m2: c_x,
        lever_m: lever,
        height_m: height,
        geometry: *geometry,
        f_alpha,
        one_plus_a_h: c_y.map(|y| ratio(y, formula)),
        one_minus_t_r: c_x.map(|x| ratio(x, formula)),
        terms,
        notes,
    })
}

/// What came from the data, what from the formula, and what the data cannot say.
fn notes(runs: &Runs, g: &RudderGeometry, f_alpha: f64, terms: &[RudderTerm]) -> Vec<String> {
    let max_deg = runs.angles.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut out = vec![
        format!(
            "From the data: C_Y = (1 + a_H) A_R f_alpha, C_X = (1 - t_R) A_R f_alpha, C_N = (x_R + a_H x_H) A_R f_alpha and the rudder's height, from {} surge runs at {} angles and {} speeds.",
            runs.runs.len(),
            runs.angles.len(),
            runs.speeds.len()
        ),
        format!(
            "From the formula: f_alpha = {f_alpha:.4} (Fujii, 6.13 Lambda / (Lambda + 2.25) at Lambda = {:.3}) and A_R = {:.6} m^2 (chord {} m, span {} m); 1 + a_H and 1 - t_R are the data's products over A_R f_alpha. The runs cannot separate A_R, f_alpha and the interaction factors: only their products are measured.",
            g.lambda(),
            g.area_m2(),
            g.chord_m,
            g.span_m
        ),
    ];
    let y = terms.iter().find(|t| t.component == ForceComponent::Y);
    out.push(angle_law_note(y, max_deg));
    out.push("No rudder-at-drift runs are fitted here: the flow-straightening coefficient gamma_R and the effective position l'_R are not determined.".into());
    out
}

/// What the side force's angle law says: the form holds, the coefficient falls at the
/// largest angle (a stall beginning) or rises with the angle (a law steeper than
/// `sin(delta) cos(delta)`, such as the linear `delta` of a lifting-line increment).
fn angle_law_note(y: Option<&RudderTerm>, max_deg: f64) -> String {
    let departs = y.and_then(|t| t.angle_law_p.filter(|p| *p < 0.01).map(|p| (t, p)));
    let Some((t, p)) = departs else {
        return format!(
            "The side force follows sin(delta) cos(delta) over the runs' angles (up to {max_deg} degrees): no stall, and the section's stall angle is not determined by this batch."
        );
    };
    let by_size = |e: &&PartialEstimate| e.at.abs();
    let smallest = t
        .by_angle
        .iter()
        .min_by(|a, b| by_size(a).total_cmp(&by_size(b)));
    let largest = t
        .by_angle
        .iter()
        .max_by(|a, b| by_size(a).total_cmp(&by_size(b)));
    match smallest.zip(largest) {
        Some((s, l)) if l.coefficient.abs() < s.coefficient.abs() => format!(
            "The side force departs from sin(delta) cos(delta) (p = {p:.2e}) and its magnitude falls from {:.5} at {} to {:.5} at {} degrees: a stall may begin within the runs' angles.",
            s.coefficient, s.at, l.coefficient, l.at
        ),
        Some((s, l)) => format!(
            "The side force departs from sin(delta) cos(delta) (p = {p:.2e}) and its magnitude rises from {:.5} at {} to {:.5} at {} degrees: the force grows with the angle faster than the form (closer to linear in delta); no stall within the runs' angles.",
            s.coefficient, s.at, l.coefficient, l.at
        ),
        None => format!("The side force departs from sin(delta) cos(delta) (p = {p:.2e})."),
    }
}
