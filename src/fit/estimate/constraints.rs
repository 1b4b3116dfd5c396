//! Sign constraints on any of a fit's terms (dissipative diagonal damping: `L <= 0`,
//! `Q <= 0`) as a quadratic program solved with clarabel, and the refit of the terms the
//! bounds leave free, for the statistics.

use super::{fit, Estimate, PointCovariance};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};

/// Solve `min (X beta - y)' W (X beta - y)` subject to `beta_j <= 0` wherever `nonpositive[j]`
/// (independent points of weights `w`; `None`: unit weights) with clarabel. Returns `None`
/// if the solver does not reach a solution.
pub fn nonpositive_qp(
    x: &[Vec<f64>],
    y: &[f64],
    w: Option<&[f64]>,
    nonpositive: &[bool],
) -> Option<Vec<f64>> {
    let p = nonpositive.len();
    // P = X'WX (upper triangle, by columns), q = -X'Wy.
    let (mut col_ptr, mut rows, mut vals) = (vec![0], Vec::new(), Vec::new());
    for b in 0..p {
        for a in 0..=b {
            rows.push(a);
            vals.push(
                x.iter()
                    .enumerate()
                    .map(|(k, r)| w.map_or(1.0, |w| w[k]) * r[a] * r[b])
                    .sum::<f64>(),
            );
        }
        col_ptr.push(rows.len());
    }
    let pm = CscMatrix::new(p, p, col_ptr, rows, vals);
    let q: Vec<f64> = (0..p)
        .map(|a| {
            -x.iter()
                .enumerate()
                .map(|(k, r)| w.map_or(1.0, |w| w[k]) * r[a] * y[k])
                .sum::<f64>()
        })
        .collect();
    let bounded: Vec<usize> = (0..p).filter(|&j| nonpositive[j]).collect();
    let am = CscMatrix::new(
        bounded.len(),
        p,
        (0..=p)
            .map(|j| bounded.iter().filter(|&&b| b < j).count())
            .collect(),
        (0..bounded.len()).collect(),
        vec![1.0; bounded.len()],
    );
    let cones = [NonnegativeConeT(bounded.len())];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .ok()?;
    let mut solver =
        DefaultSolver::new(&pm, &q, &am, &vec![0.0; bounded.len()], &cones, settings).ok()?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => Some(
            (0..p)
                .map(|j| {
                    let v = solver.solution.x[j];
                    if nonpositive[j] {
                        v.min(0.0)
                    } else {
                        v
                    }
                })
                .collect(),
        ),
        _ => None,
    }
}

/// The constrained fit of a series whose unconstrained fit breaks a bound: the QP, then a
/// least-squares refit of the terms it leaves free (interior-point solutions sit a little
/// inside the bound, so "free" uses a relative threshold), again without any term that the
/// refit puts past its bound. The refit (on the free columns) and which columns are free;
/// `None` when the QP or the refit has no solution.
pub fn constrained_refit(
    x: &[Vec<f64>],
    y: &[f64],
    cov: &PointCovariance,
    nonpositive: &[bool],
    max_condition: f64,
) -> Option<(Estimate, Vec<bool>)> {
    let w = cov.known.then_some(cov.weights.as_slice());
    let b = nonpositive_qp(x, y, w, nonpositive)?;
    let tol = 1e-6 * b.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let mut free: Vec<bool> = (0..b.len())
        .map(|j| !nonpositive[j] || b[j] < -tol)
        .collect();
    let refit = |free: &[bool]| {
        let cols: Vec<Vec<f64>> = x
            .iter()
            .map(|r| (0..r.len()).filter(|&j| free[j]).map(|j| r[j]).collect())
            .collect();
        fit(&cols, y, cov, max_condition)
    };
    let mut est = refit(&free).ok()?;
    let (beta, _) = est.expand(&free);
    if (0..free.len()).any(|j| free[j] && nonpositive[j] && beta[j] > 0.0) {
        free = (0..free.len())
            .map(|j| free[j] && !(nonpositive[j] && beta[j] > 0.0))
            .collect();
        est = refit(&free).ok()?;
    }
    Some((est, free))
}
