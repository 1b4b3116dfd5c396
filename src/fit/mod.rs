//! Fits of linear + quadratic damping, per rudder angle, velocity axis, direction and
//! component: `tau_i = L_ij nu_j + Q_ij nu_j |nu_j|` (no intercept), as in the report
//! (chapter 4.a, 4.c), with outlier rejection, dissipativity constraints and direction
//! switching. The result is a [`hydrosim::coefficients::CoefficientFile`].
//!
//! Per series (5 speeds in the campaign):
//! 1. ordinary least squares with faer's QR ([`ols`]);
//! 2. an F test of `L = Q = 0`: a series whose model is not significant is *noise-dominated*
//!    (coefficient near 0, nothing dropped);
//! 3. otherwise leave-one-out: the point with the largest externally studentised residual is
//!    dropped when that residual exceeds the Bonferroni critical value and the point deviates
//!    from the other points' prediction by more than a set fraction of the series' largest
//!    |tau|; repeated while at least `min_points` would remain and the test has a degree of
//!    freedom;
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
    AddedMass, CoefficientFile, DampingSet, DroppedPoint, FittedSet, Input, Provenance, Rotational,
    TermStats, CONVENTIONS, SCHEMA, VERSION,
};
use hydrosim::frame::{Direction, VelocityAxis};
use std::collections::BTreeMap;

pub use crate::batch::config::FitConfig;

/// Solve `min ||X beta - y||^2` subject to `beta <= 0` with clarabel (X has the columns
/// `[nu, nu |nu|]`). Returns `None` if the solver does not reach a solution.
pub fn dissipative_qp(nu: &[f64], y: &[f64]) -> Option<[f64; 2]> {
    let (mut s11, mut s12, mut s22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&v, &t) in nu.iter().zip(y) {
        let d = ols::design(v);
        s11 += d[0] * d[0];
        s12 += d[0] * d[1];
        s22 += d[1] * d[1];
        b1 += d[0] * t;
        b2 += d[1] * t;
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

/// Fit one series. `diagonal`: force along the velocity axis (constrained dissipative);
/// `zero`: the term is fixed at 0 by the configuration. A series of one point gives the
/// quadratic term alone (L = 0, flagged `fixed_zero`).
pub fn fit_series(
    nu: &[f64],
    y: &[f64],
    diagonal: bool,
    zero: bool,
    cfg: &FitConfig,
) -> ([f64; 2], TermStats) {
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
        return ([0.0; 2], stats);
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
            return (q.beta, stats);
        }
        return ([0.0; 2], stats);
    };
    while active.len() > cfg.min_points && active.len() >= 4 {
        let n = active.len();
        let mut worst: Option<(f64, usize, f64, f64)> = None;
        for k in 0..n {
            let rest: Vec<usize> = active.iter().copied().filter(|&i| i != active[k]).collect();
            let (rn, ry) = sub(&rest);
            let Some(loo) = ols::fit(&rn, &ry, [true, true], [0.0; 2]) else {
                continue;
            };
            // Only a series whose other points carry a significant model can have an outlier;
            // otherwise it is noise-dominated.
            if significance(&ry, &loo) > cfg.noise_alpha {
                continue;
            }
            let i = active[k];
            let d = ols::design(nu[i]);
            let pred = d[0] * loo.beta[0] + d[1] * loo.beta[1];
            let e = y[i] - pred;
            let var = loo.sigma2() * (1.0 + loo.leverage(nu[i]));
            let t = if var > 0.0 {
                e / var.sqrt()
            } else if e != 0.0 {
                f64::INFINITY
            } else {
                0.0
            };
            if worst.is_none_or(|w| t.abs() > w.0.abs()) {
                worst = Some((t, k, e, pred));
            }
        }
        let Some((t, k, e, pred)) = worst else { break };
        let dof = (n - 1 - 2) as f64;
        let crit = dist::t_critical(cfg.outlier_alpha / n as f64, dof);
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
                    "studentised residual {:.1} > {:.1} (Bonferroni, alpha {}) and {:.1} % off the other points' prediction (> {:.1} %)",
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
    let mut fit = ols::fit(&an, &ay, [true, true], [0.0; 2]).unwrap_or(full);
    stats.noise_dominated = significance(&ay, &fit) > cfg.noise_alpha;
    if diagonal && cfg.dissipative && (fit.beta[0] > 0.0 || fit.beta[1] > 0.0) {
        if let Some(b) = dissipative_qp(&an, &ay) {
            // Re-fit the free terms with the active bounds fixed at 0, for the statistics
            // (interior-point solutions sit a little inside the bound: relative threshold).
            let tol = 1e-6 * b[0].abs().max(b[1].abs());
            let mut free = [b[0] < -tol, b[1] < -tol];
            let mut refit = ols::fit(&an, &ay, free, [0.0; 2]);
            if let Some(f) = &refit {
                if (0..2).any(|k| free[k] && f.beta[k] > 0.0) {
                    free = [free[0] && f.beta[0] <= 0.0, free[1] && f.beta[1] <= 0.0];
                    refit = ols::fit(&an, &ay, free, [0.0; 2]);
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
    let cov = fit.covariance();
    let se = fit.std_errors();
    stats.std_error = [finite(se[0]), finite(se[1])];
    stats.cov_lq = finite(cov[0][1]);
    stats.r2 = if tss > 0.0 { 1.0 - fit.rss / tss } else { 0.0 };
    stats.rmse = (fit.rss / n as f64).sqrt();
    let ay_max = ay.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    stats.nrmse = if ay_max > 0.0 {
        stats.rmse / ay_max
    } else {
        0.0
    };
    stats.max_residual = fit.resid.iter().fold(0.0f64, |a, r| a.max(r.abs()));
    stats.condition = fit.condition;
    stats.n_points = n;
    (fit.beta, stats)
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

/// Fit every set of a batch.
pub fn fit_batch(batch: &Batch) -> Result<(CoefficientFile, FitSummary)> {
    let cfg = &batch.config.fit;
    let toml_path = batch.dir.join("batch.toml");
    let zero = cfg.zero_terms(&toml_path)?;
    let mut summary = FitSummary::default();
    // (rudder micro-degrees, axis, direction) -> points (nu_j, tau)
    let mut groups: BTreeMap<SetKey, Vec<(f64, [f64; 6])>> = BTreeMap::new();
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
    let mut rudders: Vec<i64> = groups.keys().map(|k| k.0).collect();
    rudders.dedup();
    let mut sets = Vec::new();
    for &r in &rudders {
        for axis in VelocityAxis::ALL {
            let pos = groups.get(&(r, axis, Direction::Positive));
            let neg = groups.get(&(r, axis, Direction::Negative));
            if pos.is_none() && neg.is_none() {
                summary.missing.push(format!(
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
                    let (b, st) = fit_series(
                        &nu,
                        &y,
                        i == axis.index(),
                        zero.contains(&(i, axis.index())),
                        cfg,
                    );
                    lin[i] = b[0];
                    quad[i] = b[1];
                    stats.push(st);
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
                summary.borrowed.push(format!(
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
