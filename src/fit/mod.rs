//! Fits of linear + quadratic damping, per rudder angle, velocity axis, direction and
//! component: `tau_i = L_ij nu_j + Q_ij nu_j |nu_j|` (no intercept), as in the report
//! (chapter 4.a, 4.c), with outlier rejection, dissipativity constraints and direction
//! switching. The result is a [`hydrosim::coefficients::CoefficientFile`].
//!
//! Per series (5 speeds in the campaign):
//! 1. least squares with faer's QR ([`ols`]): ordinary, or weighted by a noise model of the
//!    whole batch ([`estimate_noise`], alternated with the fits by [`alternate`]);
//! 2. a test of `L = Q = 0` (F test, or chi-square with the noise model): a series whose
//!    model is not significant is *noise-dominated* (coefficient near 0, nothing dropped);
//! 3. otherwise leave-one-out: the candidate point is dropped when its deviation from the
//!    other points' prediction exceeds the Bonferroni critical value and is more than a set
//!    fraction of that prediction; repeated while at least `min_points` would remain and the
//!    test has a degree of freedom;
//! 4. diagonal terms (force along j from velocity along j) must be dissipative, `L <= 0` and
//!    `Q <= 0`; where the unconstrained fit breaks this the QP is solved with clarabel.

pub mod dist;
pub mod ols;
pub mod report;

use crate::batch::{Batch, Status};
use crate::error::{Error, Result};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use hydrosim::analytic::DragModel;
use hydrosim::coefficients::{
    AddedMass, CoefficientFile, DampingSet, DroppedPoint, FittedSet, Input, NoiseModel, Provenance,
    Rotational, TermStats, CONVENTIONS, SCHEMA, VERSION,
};
use hydrosim::frame::{Direction, VelocityAxis};
use std::collections::BTreeMap;

pub use crate::batch::config::{FitConfig, Weighting};

/// Solve `min ||X beta - y||^2` subject to `beta <= 0` with clarabel (X has the columns
/// `[nu, nu |nu|]`). Returns `None` if the solver does not reach a solution.
pub fn dissipative_qp(nu: &[f64], y: &[f64]) -> Option<[f64; 2]> {
    dissipative_qp_weighted(nu, y, None)
}

/// [`dissipative_qp`] with weights: `min sum w (x' beta - y)^2` subject to `beta <= 0`.
pub fn dissipative_qp_weighted(nu: &[f64], y: &[f64], w: Option<&[f64]>) -> Option<[f64; 2]> {
    let (mut s11, mut s12, mut s22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, (&v, &t)) in nu.iter().zip(y).enumerate() {
        let d = ols::design(v);
        let wk = w.map_or(1.0, |w| w[k]);
        s11 += wk * d[0] * d[0];
        s12 += wk * d[0] * d[1];
        s22 += wk * d[1] * d[1];
        b1 += wk * d[0] * t;
        b2 += wk * d[1] * t;
    }
    // 1/2 beta' (X'X) beta - (X'y)' beta; P upper triangular.
    let p = CscMatrix::new(2, 2, vec![0, 1, 3], vec![0, 0, 1], vec![s11, s12, s22]);
    let q = vec![-b1, -b2];
    let a = CscMatrix::new(2, 2, vec![0, 1, 2], vec![0, 1], vec![1.0, 1.0]);
    let b = vec![0.0, 0.0];
    let cones = [NonnegativeConeT(2)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .ok()?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            Some([solver.solution.x[0].min(0.0), solver.solution.x[1].min(0.0)])
        }
        _ => None,
    }
}

/// Fit one series by ordinary least squares. `diagonal`: force along the velocity axis
/// (constrained dissipative); `zero`: the term is fixed at 0 by the configuration. A series
/// of one point gives the quadratic term alone (L = 0, flagged `fixed_zero`).
pub fn fit_series(
    nu: &[f64],
    y: &[f64],
    diagonal: bool,
    zero: bool,
    cfg: &FitConfig,
) -> ([f64; 2], TermStats) {
    let f = fit_series_weighted(nu, y, diagonal, zero, cfg, None);
    (f.beta, f.stats)
}

/// A point of a final fit, for the noise model: fitted value, residual and leverage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual {
    /// Fitted value, N or N m.
    pub fitted: f64,
    /// Residual, N or N m.
    pub resid: f64,
    /// Leverage (diagonal of the weighted hat matrix), 0..1.
    pub leverage: f64,
}

/// A fitted series: `[L, Q]`, its statistics and the residuals of the points kept.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesFit {
    /// `[L, Q]`.
    pub beta: [f64; 2],
    /// Statistics.
    pub stats: TermStats,
    /// Residuals of the points kept (empty for terms fixed at 0).
    pub residuals: Vec<Residual>,
}

/// A known noise model for one component: a point's standard deviation from its fitted
/// value, and the degrees of freedom the model was estimated with.
pub struct KnownNoise<'a> {
    /// `sigma(tau)`, N or N m.
    pub sigma: &'a dyn Fn(f64) -> f64,
    /// Degrees of freedom of the estimate (sets the critical values).
    pub dof: usize,
    /// Points the outlier test is repeated over (the batch's, all components): the
    /// Bonferroni family. With a known noise model a clean point of a near-zero cross term
    /// has no 5 % deviation gate to hide behind, so the test is family-wise over the batch.
    pub family: usize,
}

/// Iteratively reweighted least squares, `w = 1 / sigma^2` at the fitted values, from the
/// ordinary fit: the fit and its weights.
fn irls(nu: &[f64], y: &[f64], noise: &KnownNoise) -> Option<(ols::Ols, Vec<f64>)> {
    let mut fit = ols::fit(nu, y, [true, true], [0.0; 2])?;
    let mut weights = vec![1.0; nu.len()];
    for _ in 0..4 {
        let w: Vec<f64> = nu
            .iter()
            .map(|&v| {
                let d = ols::design(v);
                1.0 / (noise.sigma)(d[0] * fit.beta[0] + d[1] * fit.beta[1]).powi(2)
            })
            .collect();
        fit = ols::fit_weighted(nu, y, Some(&w), [true, true], [0.0; 2])?;
        weights = w;
    }
    Some((fit, weights))
}

/// p-value of the chi-square test of `L = Q = 0` for a fit with known variances (2 dof:
/// `exp(-chi2 / 2)`).
fn significance_known(fit: &ols::Ols) -> f64 {
    let c = fit.xtx_inv;
    let det = c[0][0] * c[1][1] - c[0][1] * c[1][0];
    if det.is_nan() || det <= 0.0 {
        return 1.0;
    }
    let [l, q] = fit.beta;
    let chi2 = (c[1][1] * l * l - 2.0 * c[0][1] * l * q + c[0][0] * q * q) / det;
    (-0.5 * chi2).exp()
}

/// [`fit_series`] with a known noise model. Outliers are tested against it: a point's
/// deviation from the other points' weighted fit, over `sqrt(sigma^2 + var(prediction))`,
/// against the Bonferroni critical value of Student's t with the model's degrees of freedom.
/// The kept points are fitted by iteratively reweighted least squares and the standard
/// errors follow from the noise model.
pub fn fit_series_weighted(
    nu: &[f64],
    y: &[f64],
    diagonal: bool,
    zero: bool,
    cfg: &FitConfig,
    noise: Option<&KnownNoise>,
) -> SeriesFit {
    let n_all = nu.len();
    let y_max = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut stats = TermStats {
        n_points: n_all,
        ..TermStats::default()
    };
    if zero {
        stats.fixed_zero = true;
        let rss: f64 = y.iter().map(|v| v * v).sum();
        stats.rmse = (rss / n_all.max(1) as f64).sqrt();
        stats.nrmse = if y_max > 0.0 { 1.0 } else { 0.0 };
        stats.max_residual = y_max;
        return SeriesFit {
            beta: [0.0; 2],
            stats,
            residuals: Vec::new(),
        };
    }
    let mut active: Vec<usize> = (0..n_all).collect();
    let sub = |idx: &[usize]| -> (Vec<f64>, Vec<f64>) {
        (
            idx.iter().map(|&i| nu[i]).collect(),
            idx.iter().map(|&i| y[i]).collect(),
        )
    };
    let Some(full) = ols::fit(nu, y, [true, true], [0.0; 2]) else {
        // One speed cannot separate L from Q: fit the quadratic term alone (L = 0), the
        // report's drag form, and say so through `fixed_zero`.
        if let Some(q) = ols::fit(nu, y, [false, true], [0.0; 2]) {
            stats.fixed_zero = true;
            stats.max_residual = q.resid.iter().fold(0.0f64, |a, r| a.max(r.abs()));
            return SeriesFit {
                beta: q.beta,
                stats,
                residuals: Vec::new(),
            };
        }
        return SeriesFit {
            beta: [0.0; 2],
            stats,
            residuals: Vec::new(),
        };
    };
    while active.len() > cfg.min_points && active.len() >= 4 {
        let n = active.len();
        let mut worst: Option<(f64, usize, f64, f64)> = None;
        let mut best_score: Option<f64> = None;
        for k in 0..n {
            let rest: Vec<usize> = active.iter().copied().filter(|&i| i != active[k]).collect();
            let (rn, ry) = sub(&rest);
            let i = active[k];
            let d = ols::design(nu[i]);
            // The candidate is the point whose removal leaves the best fit of the others:
            // with a known noise model the smallest chi-square of the others (an outlier
            // among them would make a clean point look off), else the largest |t|.
            let (pred, var, others_chi2) = if let Some(noise) = noise {
                let Some((loo, _)) = irls(&rn, &ry, noise) else {
                    continue;
                };
                // Only a series whose other points carry a significant model can have an
                // outlier; otherwise it is noise-dominated.
                if significance_known(&loo) > cfg.noise_alpha {
                    continue;
                }
                let pred = d[0] * loo.beta[0] + d[1] * loo.beta[1];
                (
                    pred,
                    (noise.sigma)(pred).powi(2) + loo.leverage(nu[i]),
                    Some(loo.rss),
                )
            } else {
                let Some(loo) = ols::fit(&rn, &ry, [true, true], [0.0; 2]) else {
                    continue;
                };
                if significance(&ry, &loo) > cfg.noise_alpha {
                    continue;
                }
                let pred = d[0] * loo.beta[0] + d[1] * loo.beta[1];
                (pred, loo.sigma2() * (1.0 + loo.leverage(nu[i])), None)
            };
            let e = y[i] - pred;
            let t = if var > 0.0 {
                e / var.sqrt()
            } else if e != 0.0 {
                f64::INFINITY
            } else {
                0.0
            };
            let score = others_chi2.map_or(t.abs(), |c| -c);
            if best_score.is_none_or(|b| score > b) {
                best_score = Some(score);
                worst = Some((t, k, e, pred));
            }
        }
        let Some((t, k, e, pred)) = worst else { break };
        let (family, dof, what) = match noise {
            Some(m) => (
                m.family.max(n),
                m.dof,
                "deviation / sigma of the noise model",
            ),
            None => (n, n - 1 - 2, "externally studentised residual"),
        };
        let crit = dist::t_critical(cfg.outlier_alpha / family as f64, dof as f64);
        let rel = if pred != 0.0 {
            e.abs() / pred.abs()
        } else {
            f64::INFINITY
        };
        if t.abs() > crit && rel > cfg.outlier_min_deviation {
            let i = active[k];
            stats.dropped.push(DroppedPoint {
                nu: nu[i],
                value: y[i],
                reason: format!(
                    "{what} {:.1} > {:.1} (t, {dof} dof, Bonferroni alpha {} over {family} points) and {:.1} % off the other points' prediction (> {:.1} %)",
                    t.abs(),
                    crit,
                    cfg.outlier_alpha,
                    100.0 * rel,
                    100.0 * cfg.outlier_min_deviation
                ),
                t,
                rel_deviation: rel,
            });
            active.remove(k);
        } else {
            break;
        }
    }
    let (an, ay) = sub(&active);
    let (mut fit, weights, p) = match noise.and_then(|m| irls(&an, &ay, m)) {
        Some((f, w)) => {
            let p = significance_known(&f);
            (f, Some(w), p)
        }
        None => {
            let f = ols::fit(&an, &ay, [true, true], [0.0; 2]).unwrap_or(full);
            let p = significance(&ay, &f);
            (f, None, p)
        }
    };
    stats.noise_dominated = p > cfg.noise_alpha;
    let wref = weights.as_deref();
    if diagonal && cfg.dissipative && (fit.beta[0] > 0.0 || fit.beta[1] > 0.0) {
        if let Some(b) = dissipative_qp_weighted(&an, &ay, wref) {
            // Re-fit the free terms with the active bounds fixed at 0, for the statistics
            // (interior-point solutions sit a little inside the bound: relative threshold).
            let tol = 1e-6 * b[0].abs().max(b[1].abs());
            let mut free = [b[0] < -tol, b[1] < -tol];
            let mut refit = ols::fit_weighted(&an, &ay, wref, free, [0.0; 2]);
            if let Some(f) = &refit {
                if (0..2).any(|k| free[k] && f.beta[k] > 0.0) {
                    free = [free[0] && f.beta[0] <= 0.0, free[1] && f.beta[1] <= 0.0];
                    refit = ols::fit_weighted(&an, &ay, wref, free, [0.0; 2]);
                }
            }
            if let Some(f) = refit {
                fit = f;
                stats.constrained = true;
            }
        }
    }
    let n = an.len();
    let mean = ay.iter().sum::<f64>() / n as f64;
    let tss: f64 = ay.iter().map(|v| (v - mean) * (v - mean)).sum();
    let rss: f64 = fit.resid.iter().map(|r| r * r).sum();
    let cov = fit.covariance();
    let se = fit.std_errors();
    stats.std_error = [finite(se[0]), finite(se[1])];
    stats.cov_lq = finite(cov[0][1]);
    stats.r2 = if tss > 0.0 { 1.0 - rss / tss } else { 0.0 };
    stats.rmse = (rss / n as f64).sqrt();
    let ay_max = ay.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    stats.nrmse = if ay_max > 0.0 {
        stats.rmse / ay_max
    } else {
        0.0
    };
    stats.max_residual = fit.resid.iter().fold(0.0f64, |a, r| a.max(r.abs()));
    stats.condition = fit.condition;
    stats.n_points = n;
    stats.chi2_dof = (fit.known_variance && fit.dof > 0).then(|| fit.rss / fit.dof as f64);
    let residuals = an
        .iter()
        .zip(&fit.resid)
        .enumerate()
        .map(|(k, (&v, &r))| Residual {
            fitted: ay[k] - r,
            resid: r,
            leverage: wref.map_or(1.0, |w| w[k]) * fit.leverage(v),
        })
        .collect();
    SeriesFit {
        beta: fit.beta,
        stats,
        residuals,
    }
}

/// p-value of the F test of `L = Q = 0` for a fit of `y` (1 when it cannot be tested).
fn significance(y: &[f64], fit: &ols::Ols) -> f64 {
    if fit.dof == 0 {
        return 1.0;
    }
    let ss: f64 = y.iter().map(|v| v * v).sum();
    if fit.rss <= 0.0 {
        return if ss > 0.0 { 0.0 } else { 1.0 };
    }
    let f = ((ss - fit.rss) / 2.0) / (fit.rss / fit.dof as f64);
    dist::f_upper_p(f, 2.0, fit.dof as f64)
}

fn finite(v: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

/// Rotational damping and added mass of the report's hull (analytic), for the file.
fn analytic_parts(density: f64) -> (Rotational, AddedMass) {
    let m = DragModel {
        density,
        ..DragModel::default()
    };
    let r = m.rotational_damping();
    (
        Rotational {
            linear: r.linear,
            quadratic: r.quadratic,
            source: "analytic: strip theory on the report's cylinder (1.2 m x 0.1375 m, cross-flow Cd 0.8745); roll from skin friction Cf 0.004; see hydrosim::analytic".into(),
        },
        AddedMass {
            matrix: m.added_mass(),
            source: "analytic: slender-body strip theory (2-D circle added mass rho pi r^2 per length) and Lamb's k1 of the equivalent prolate spheroid; see hydrosim::analytic".into(),
        },
    )
}

/// What a fit of a batch produced, besides the file.
#[derive(Debug, Clone, Default)]
pub struct FitSummary {
    /// Rudder angle and axis combinations with no usable run in either direction.
    pub missing: Vec<String>,
    /// Sets copied from the opposite direction.
    pub borrowed: Vec<String>,
    /// Runs left out (not converged).
    pub excluded: Vec<String>,
}

/// (rudder angle in micro-degrees, axis, direction) of a set.
type SetKey = (i64, VelocityAxis, Direction);

/// The points of a batch grouped by set.
type Groups = BTreeMap<SetKey, Vec<(f64, [f64; 6])>>;

/// What one pass over all sets gives: the sets, the missing and the borrowed ones, and every
/// kept point's (component, residual).
type Pass = (
    Vec<FittedSet>,
    Vec<String>,
    Vec<String>,
    Vec<(usize, Residual)>,
);

/// Fit every set once, weighted by `noise` when given.
fn fit_sets(
    groups: &Groups,
    zero: &[(usize, usize)],
    cfg: &FitConfig,
    noise: Option<&NoiseModel>,
) -> Pass {
    let mut rudders: Vec<i64> = groups.keys().map(|k| k.0).collect();
    rudders.dedup();
    let (mut missing, mut borrowed, mut residuals) = (Vec::new(), Vec::new(), Vec::new());
    // Smallest standard deviation used: 1e-9 of the batch's largest |tau| of the kind, so
    // that a zero floor never gives an infinite weight.
    let mut scale = [0.0f64; 2];
    for pts in groups.values() {
        for p in pts {
            for (i, t) in p.1.iter().enumerate() {
                scale[i / 3] = scale[i / 3].max(t.abs());
            }
        }
    }
    let family = 6 * groups.values().map(Vec::len).sum::<usize>();
    let floor: [f64; 6] = std::array::from_fn(|i| (1e-9 * scale[i / 3]).max(f64::MIN_POSITIVE));
    let mut sets = Vec::new();
    for &r in &rudders {
        for axis in VelocityAxis::ALL {
            let pos = groups.get(&(r, axis, Direction::Positive));
            let neg = groups.get(&(r, axis, Direction::Negative));
            if pos.is_none() && neg.is_none() {
                missing.push(format!(
                    "rudder {} deg, axis {axis}: no runs",
                    r as f64 / 1e6
                ));
                continue;
            }
            let mut fitted: Vec<FittedSet> = Vec::new();
            for (dir, pts) in [(Direction::Positive, pos), (Direction::Negative, neg)] {
                let Some(pts) = pts else { continue };
                let mut pts = pts.clone();
                pts.sort_by(|a, b| a.0.abs().total_cmp(&b.0.abs()));
                let nu: Vec<f64> = pts.iter().map(|p| p.0).collect();
                let mut lin = [0.0; 6];
                let mut quad = [0.0; 6];
                let mut stats = Vec::new();
                for i in 0..6 {
                    let y: Vec<f64> = pts.iter().map(|p| p.1[i]).collect();
                    let sigma = |t: f64| noise.map_or(1.0, |m| m.sigma(i, t).max(floor[i]));
                    let known = noise.map(|m| KnownNoise {
                        sigma: &sigma,
                        dof: m.dof,
                        family,
                    });
                    let f = fit_series_weighted(
                        &nu,
                        &y,
                        i == axis.index(),
                        zero.contains(&(i, axis.index())),
                        cfg,
                        known.as_ref(),
                    );
                    lin[i] = f.beta[0];
                    quad[i] = f.beta[1];
                    residuals.extend(f.residuals.iter().map(|r| (i, *r)));
                    stats.push(f.stats);
                }
                fitted.push(FittedSet {
                    set: DampingSet {
                        rudder_deg: r as f64 / 1e6,
                        axis,
                        direction: dir,
                        linear: lin,
                        quadratic: quad,
                    },
                    source: "cfd".into(),
                    stats,
                });
            }
            if fitted.len() == 1 {
                let mut other = fitted[0].clone();
                other.set.direction = other.set.direction.opposite();
                other.source = "other-direction".into();
                other.stats = Vec::new();
                borrowed.push(format!(
                    "rudder {} deg, axis {axis}, direction {}: no runs, using direction {}",
                    r as f64 / 1e6,
                    other.set.direction,
                    fitted[0].set.direction
                ));
                fitted.push(other);
                fitted.sort_by_key(|f| f.set.direction);
            }
            sets.extend(fitted);
        }
    }
    (sets, missing, borrowed, residuals)
}

/// Alternate noise-model estimates and weighted refits, from the residuals of ordinary
/// least squares: `refit` fits everything with a model and returns the new residuals.
/// Ordinary residuals overstate the relative part (a heteroscedastic series leaks the noise
/// of its large points into the small ones), so the model is re-estimated from the weighted
/// residuals; four rounds settle it to about 1e-6. Returns the model of the last refit, or
/// `None` when the first estimate cannot be made.
pub fn alternate(
    first: Vec<(usize, Residual)>,
    mut refit: impl FnMut(&NoiseModel) -> Vec<(usize, Residual)>,
) -> Option<NoiseModel> {
    let mut residuals = first;
    let mut used = None;
    for _ in 0..4 {
        let Some(m) = estimate_noise(&residuals) else {
            break;
        };
        residuals = refit(&m);
        used = Some(m);
    }
    used
}

/// Estimate the noise model `sigma = floor + relative |tau|` from the residuals of all fits
/// by maximum likelihood: `r / sqrt(1 - h)` of a point of leverage `h` is normal with
/// standard deviation `sigma`, so the estimate minimises `sum log sigma + z^2 / 2`, `z = |r| /
/// (sqrt(1 - h) sigma)`, over the three parameters (Nelder-Mead on their logarithms). A
/// point beyond 5 sigma counts as 5 sigma, so one gross outlier cannot inflate the model.
/// `None` with fewer than 20 residual degrees of freedom.
pub fn estimate_noise(residuals: &[(usize, Residual)]) -> Option<NoiseModel> {
    // (is force, |fitted|, |r| / sqrt(1 - h))
    let rows: Vec<(bool, f64, f64)> = residuals
        .iter()
        .filter(|(_, r)| r.leverage < 1.0 - 1e-9 && r.resid.is_finite() && r.fitted.is_finite())
        .map(|(i, r)| {
            (
                *i < 3,
                r.fitted.abs(),
                r.resid.abs() / (1.0 - r.leverage).sqrt(),
            )
        })
        .collect();
    let dof_sum: f64 = residuals.iter().map(|(_, r)| 1.0 - r.leverage).sum();
    let dof = (dof_sum.round() as usize).checked_sub(3)?;
    if dof < 20 {
        return None;
    }
    let has = [rows.iter().any(|r| r.0), rows.iter().any(|r| !r.0)];
    // Start: each floor the RMS residual of its kind, the relative part the RMS of r / |tau|
    // over the points whose |tau| is above the median.
    let f0 = rms(rows.iter().filter(|r| r.0).map(|r| r.2));
    let m0 = rms(rows.iter().filter(|r| !r.0).map(|r| r.2));
    let mut taus: Vec<f64> = rows.iter().map(|r| r.1).collect();
    taus.sort_by(f64::total_cmp);
    let median = taus.get(taus.len() / 2).copied().unwrap_or(0.0);
    let r0 = rms(&mut rows
        .iter()
        .filter(|r| r.1 > median && r.1 > 0.0)
        .map(|r| r.2 / r.1));
    let tiny = f64::MIN_POSITIVE.sqrt();
    let nll = |phi: &[f64; 3]| -> f64 {
        let th = phi.map(f64::exp);
        rows.iter()
            .map(|&(force, tau, a)| {
                let sigma = (if force { th[0] } else { th[1] }) + th[2] * tau;
                let z = (a / sigma.max(tiny)).min(5.0);
                sigma.max(tiny).ln() + 0.5 * z * z
            })
            .sum()
    };
    let start = [
        f0.max(tiny).ln(),
        m0.max(tiny).ln(),
        (0.5 * r0).max(1e-12).ln(),
    ];
    let mut phi = nelder_mead(&nll, start, 1.0);
    phi = nelder_mead(&nll, phi, 0.1);
    let th = phi.map(f64::exp);
    Some(NoiseModel {
        floor_force_n: if has[0] { th[0] } else { 0.0 },
        floor_moment_nm: if has[1] { th[1] } else { 0.0 },
        relative: th[2],
        dof,
        method: "pooled over the batch: maximum likelihood of r / sqrt(1 - h) ~ N(0, sigma^2), residuals beyond 5 sigma capped, alternated with the weighted fits 4 times".into(),
    })
}

/// Root mean square of `v` (1 when empty: a neutral starting scale).
fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    if n == 0 {
        1.0
    } else {
        (s / n as f64).sqrt()
    }
}

/// Minimise `f` over three variables by Nelder-Mead from `x0` with an initial simplex of
/// edge `step` (standard coefficients; 2000 evaluations at most).
fn nelder_mead(f: &dyn Fn(&[f64; 3]) -> f64, x0: [f64; 3], step: f64) -> [f64; 3] {
    let mut pts: Vec<([f64; 3], f64)> = (0..4)
        .map(|k| {
            let mut x = x0;
            if k > 0 {
                x[k - 1] += step;
            }
            (x, f(&x))
        })
        .collect();
    let mut evals = 4;
    while evals < 2000 {
        pts.sort_by(|a, b| a.1.total_cmp(&b.1));
        let spread = (pts[3].1 - pts[0].1).abs();
        let size = (0..3)
            .map(|j| {
                (1..4)
                    .map(|k| (pts[k].0[j] - pts[0].0[j]).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        if spread <= 1e-12 * pts[0].1.abs().max(1.0) && size < 1e-9 {
            break;
        }
        let c: [f64; 3] = std::array::from_fn(|j| (0..3).map(|k| pts[k].0[j]).sum::<f64>() / 3.0);
        let at = |t: f64| -> [f64; 3] { std::array::from_fn(|j| c[j] + t * (pts[3].0[j] - c[j])) };
        let xr = at(-1.0);
        let fr = f(&xr);
        evals += 1;
        if fr < pts[0].1 {
            let xe = at(-2.0);
            let fe = f(&xe);
            evals += 1;
            pts[3] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < pts[2].1 {
            pts[3] = (xr, fr);
        } else {
            let xc = if fr < pts[3].1 { at(-0.5) } else { at(0.5) };
            let fc = f(&xc);
            evals += 1;
            if fc < pts[3].1.min(fr) {
                pts[3] = (xc, fc);
            } else {
                let best = pts[0].0;
                for p in pts.iter_mut().skip(1) {
                    p.0 = std::array::from_fn(|j| best[j] + 0.5 * (p.0[j] - best[j]));
                    p.1 = f(&p.0);
                }
                evals += 3;
            }
        }
    }
    pts.sort_by(|a, b| a.1.total_cmp(&b.1));
    pts[0].0
}

/// Fit every set of a batch.
pub fn fit_batch(batch: &Batch) -> Result<(CoefficientFile, FitSummary)> {
    let cfg = &batch.config.fit;
    let toml_path = batch.dir.join("batch.toml");
    let zero = cfg.zero_terms(&toml_path)?;
    let mut summary = FitSummary::default();
    // (rudder micro-degrees, axis, direction) -> points (nu_j, tau)
    let mut groups: Groups = BTreeMap::new();
    for s in &batch.samples {
        if s.status == Status::NotConverged && batch.config.convergence.exclude_non_converged {
            summary.excluded.push(s.case.file.clone());
            continue;
        }
        let nz: Vec<usize> = (0..3).filter(|&k| s.velocity[k] != 0.0).collect();
        let [j] = nz[..] else {
            return Err(Error::invalid(
                &s.case.path,
                None,
                format!(
                    "expected a body velocity along one axis, found {:?}",
                    s.velocity
                ),
            ));
        };
        let axis = VelocityAxis::from_index(j).expect("axis index");
        let v = s.velocity[j];
        let key = (
            (s.case.rudder_deg * 1e6).round() as i64,
            axis,
            Direction::of(v),
        );
        groups.entry(key).or_default().push((v, s.tau));
    }
    let mut pass = fit_sets(&groups, &zero, cfg, None);
    let mut noise_model = None;
    if cfg.weighting == Weighting::Pooled {
        noise_model = alternate(pass.3.clone(), |m| {
            pass = fit_sets(&groups, &zero, cfg, Some(m));
            pass.3.clone()
        });
    }
    let (mut sets, missing, borrowed, _) = pass;
    summary.missing = missing;
    summary.borrowed = borrowed;
    sets.sort_by(|a, b| {
        a.set
            .rudder_deg
            .total_cmp(&b.set.rudder_deg)
            .reverse()
            .then(a.set.axis.cmp(&b.set.axis))
            .then(a.set.direction.cmp(&b.set.direction))
    });
    let (rotational, added_mass) = analytic_parts(batch.config.density_kg_m3);
    let mut inputs: Vec<Input> = batch
        .meta_inputs
        .iter()
        .chain(batch.samples.iter().flat_map(|s| s.inputs.iter()))
        .map(|i| Input {
            file: i.file.clone(),
            sha256: i.sha256.clone(),
        })
        .collect();
    inputs.sort_by(|a, b| a.file.cmp(&b.file));
    inputs.dedup();
    let settings = serde_json::json!({
        "fit": serde_json::to_value(cfg).unwrap_or_default(),
        "convergence": serde_json::to_value(&batch.config.convergence).unwrap_or_default(),
        "frame": serde_json::to_value(&batch.config.frame).unwrap_or_default(),
    });
    let file = CoefficientFile {
        schema: SCHEMA.into(),
        version: VERSION,
        conventions: CONVENTIONS.into(),
        density_kg_m3: batch.config.density_kg_m3,
        sets,
        rotational,
        added_mass,
        noise_model,
        provenance: Provenance {
            tool: format!("hydrofit {}", env!("CARGO_PKG_VERSION")),
            batch: batch
                .dir
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            inputs,
            settings,
        },
    };
    Ok((file, summary))
}

/// Serialise a coefficient file (pretty JSON, trailing newline) and write it atomically.
pub fn write_coefficients(file: &CoefficientFile, path: &std::path::Path) -> Result<()> {
    let mut json =
        serde_json::to_string_pretty(file).map_err(|e| Error::format(path, None, e.to_string()))?;
    json.push('\n');
    crate::io::write_atomic(path, json.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic normal generator (xorshift64* and Box-Muller), independent of
    /// the synthetic batch's.
    struct Normal(u64);
    impl Normal {
        fn uniform(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        fn next(&mut self) -> f64 {
            let (a, b) = (self.uniform(), self.uniform());
            (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
        }
    }

    /// Residuals of fits of series drawn with `sigma = floor + relative |tau|`: the estimate
    /// recovers the three parameters, weighted fits or not.
    #[test]
    fn the_pooled_noise_model_recovers_the_noise_that_made_the_data() {
        let (ff, fm, rel) = (0.002, 0.0005, 0.003);
        let truth = NoiseModel {
            floor_force_n: ff,
            floor_moment_nm: fm,
            relative: rel,
            dof: 0,
            method: String::new(),
        };
        let nu = [0.3, 0.6, 0.9, 1.2, 1.5];
        let mut g = Normal(0x9E37_79B9_7F4A_7C15);
        // The series, and one pass of fits of them all with a noise model (or none).
        let mut series = Vec::new();
        for s in 0..3000 {
            let i = s % 6;
            // Diagonal-like, small cross and zero series, forces and moments.
            let (l, q) = match s % 3 {
                0 => (-4.0, -70.0),
                1 => (0.02, 0.3),
                _ => (0.0, 0.0),
            };
            let y: Vec<f64> = nu
                .iter()
                .map(|&v| {
                    let t = l * v + q * v * v;
                    t + truth.sigma(i, t) * g.next()
                })
                .collect();
            series.push((i, y));
        }
        let cfg = FitConfig {
            outlier_alpha: 1e-12,
            ..FitConfig::default()
        };
        let pass = |m: Option<&NoiseModel>| -> Vec<(usize, Residual)> {
            let mut res = Vec::new();
            for (i, y) in &series {
                let i = *i;
                let sigma = |t: f64| m.map_or(1.0, |m| m.sigma(i, t));
                let known = m.map(|m| KnownNoise {
                    sigma: &sigma,
                    dof: m.dof.max(1),
                    family: 15000,
                });
                let f = fit_series_weighted(&nu, y, false, false, &cfg, known.as_ref());
                res.extend(f.residuals.iter().map(|r| (i, *r)));
            }
            res
        };
        let close = |m: &NoiseModel, tol: f64| {
            for (got, want) in [
                (m.floor_force_n, ff),
                (m.floor_moment_nm, fm),
                (m.relative, rel),
            ] {
                assert!((got - want).abs() < tol * want, "{got} vs {want}");
            }
        };
        // Residuals of fits weighted by the true model: the estimate is unbiased.
        let direct = estimate_noise(&pass(Some(&truth))).unwrap();
        close(&direct, 0.03);
        assert_eq!(direct.dof, 3000 * 3 - 3);
        // Ordinary residuals overstate the relative part by more than half ...
        let first = estimate_noise(&pass(None)).unwrap();
        assert!(first.relative > 1.5 * rel, "{}", first.relative);
        // ... and the alternation from them reaches the truth.
        let m = alternate(pass(None), |m| pass(Some(m))).unwrap();
        close(&m, 0.03);
        // Too few residuals: no model.
        let few: Vec<(usize, Residual)> = (0..10)
            .map(|k| {
                (
                    0,
                    Residual {
                        fitted: 1.0,
                        resid: 0.01 * k as f64,
                        leverage: 0.4,
                    },
                )
            })
            .collect();
        assert!(estimate_noise(&few).is_none());
    }

    /// One bad point next to the series' quietest point: leave-one-out with known noise must
    /// condemn the bad point, not its neighbour whose prediction the bad point spoils.
    #[test]
    fn with_known_noise_the_outlier_and_not_its_neighbour_is_dropped() {
        let nu = [0.3, 0.6, 0.9, 1.2, 1.5];
        let sigma = |t: f64| 5e-4 + 5e-4 * t.abs();
        let mut g = Normal(42);
        let mut y: Vec<f64> = nu
            .iter()
            .map(|&v| {
                let t = -4.0 * v - 76.0 * v * v;
                t + sigma(t) * g.next()
            })
            .collect();
        y[1] *= 0.8;
        let known = KnownNoise {
            sigma: &sigma,
            dof: 400,
            family: 4000,
        };
        let f = fit_series_weighted(&nu, &y, true, false, &FitConfig::default(), Some(&known));
        assert_eq!(f.stats.dropped.len(), 1, "{:?}", f.stats.dropped);
        assert_eq!(f.stats.dropped[0].nu, 0.6);
        assert!(
            (f.beta[1] + 76.0).abs() < 0.05 && (f.beta[0] + 4.0).abs() < 0.05,
            "{:?}",
            f.beta
        );
        // The same series without the bad point keeps all five.
        y[1] /= 0.8;
        let clean = fit_series_weighted(&nu, &y, true, false, &FitConfig::default(), Some(&known));
        assert!(clean.stats.dropped.is_empty());
        assert_eq!(clean.stats.n_points, 5);
        // Its chi-square per degree of freedom is about 1 (3 dof: below 6 at 99.9 %).
        let c = clean.stats.chi2_dof.unwrap();
        assert!(c < 6.0, "{c}");
    }

    /// One gross outlier among the residuals moves the estimate by a few per cent at most.
    #[test]
    fn a_gross_residual_does_not_inflate_the_noise_model() {
        let mut g = Normal(7);
        let mut res: Vec<(usize, Residual)> = (0..8000)
            .map(|k| {
                let fitted = ((k / 2) % 50) as f64 * 0.1;
                let sigma = if k % 2 == 0 { 1e-3 } else { 5e-4 } + 1e-3 * fitted;
                (
                    if k % 2 == 0 { 0 } else { 3 },
                    Residual {
                        fitted,
                        resid: sigma * g.next() * 0.6f64.sqrt(),
                        leverage: 0.4,
                    },
                )
            })
            .collect();
        let clean = estimate_noise(&res).unwrap();
        res[10].1.resid = 1e3;
        let spoiled = estimate_noise(&res).unwrap();
        for (a, b, want) in [
            (clean.floor_force_n, spoiled.floor_force_n, 1e-3),
            (clean.floor_moment_nm, spoiled.floor_moment_nm, 5e-4),
            (clean.relative, spoiled.relative, 1e-3),
        ] {
            // About 4 % sampling spread for the moment floor with 4000 points.
            assert!((a - want).abs() < 0.15 * want, "{a} vs {want}");
            assert!((a - b).abs() < 0.03 * a, "{a} vs {b}");
        }
    }
}
