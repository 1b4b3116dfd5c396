//! Least squares of `tau = L nu + Q nu |nu|` (no intercept) with faer's QR, ordinary or
//! weighted, and the statistics of a fit.

use faer::prelude::*;
use faer::Mat;

/// Result of a least-squares fit on the columns `[nu, nu |nu|]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ols {
    /// `[L, Q]`.
    pub beta: [f64; 2],
    /// Residuals `y - X beta` (unweighted, N or N m).
    pub resid: Vec<f64>,
    /// `(X' W X)^-1`, row major 2 x 2 (for free columns; zeros for fixed ones). With weights
    /// `1 / sigma^2` this is the covariance of `[L, Q]`.
    pub xtx_inv: [[f64; 2]; 2],
    /// Residual sum of squares, weighted: `sum w r^2`.
    pub rss: f64,
    /// The weights `w` were `1 / sigma^2` of a known noise model: the covariance is
    /// `(X' W X)^-1` and not scaled by the residual variance.
    pub known_variance: bool,
    /// Degrees of freedom n - p.
    pub dof: usize,
    /// Condition number of X (largest / smallest singular value).
    pub condition: f64,
}

/// The design row `[nu, nu |nu|]`.
pub fn design(nu: f64) -> [f64; 2] {
    [nu, nu * nu.abs()]
}

/// Ordinary least squares with the columns in `free` (true = estimated; false = fixed at
/// `fixed`). Returns `None` when fewer points than free parameters or the design is singular.
pub fn fit(nu: &[f64], y: &[f64], free: [bool; 2], fixed: [f64; 2]) -> Option<Ols> {
    fit_weighted(nu, y, None, free, fixed)
}

/// Least squares weighted by `w = 1 / sigma^2` (the known variances of the points; `None`:
/// ordinary least squares with the variance estimated from the residuals). Returns `None`
/// when fewer points than free parameters, the design is singular or a weight is not
/// finite and positive.
pub fn fit_weighted(
    nu: &[f64],
    y: &[f64],
    w: Option<&[f64]>,
    free: [bool; 2],
    fixed: [f64; 2],
) -> Option<Ols> {
    let n = nu.len();
    if let Some(w) = w {
        if w.len() != n || w.iter().any(|v| !v.is_finite() || *v <= 0.0) {
            return None;
        }
    }
    let sw = |i: usize| w.map_or(1.0, |w| w[i].sqrt());
    let cols: Vec<usize> = (0..2).filter(|&k| free[k]).collect();
    let p = cols.len();
    if n < p || n == 0 {
        return None;
    }
    // Right-hand side with the fixed columns moved over.
    let rhs: Vec<f64> = (0..n)
        .map(|i| {
            let d = design(nu[i]);
            y[i] - (0..2)
                .filter(|&k| !free[k])
                .map(|k| d[k] * fixed[k])
                .sum::<f64>()
        })
        .collect();
    let mut beta = fixed;
    let mut xtx_inv = [[0.0; 2]; 2];
    let mut condition = 1.0;
    if p > 0 {
        let x = Mat::<f64>::from_fn(n, p, |i, j| sw(i) * design(nu[i])[cols[j]]);
        let yv = Mat::<f64>::from_fn(n, 1, |i, _| sw(i) * rhs[i]);
        let s = x.singular_values().ok()?;
        let smin = *s.last()?;
        if smin.is_nan() || smin <= 0.0 || !smin.is_finite() {
            return None;
        }
        condition = s[0] / smin;
        let qr = x.qr();
        let b = qr.solve_lstsq(yv.as_ref());
        // (X'X)^-1 = R^-1 R^-T from the thin R factor: no normal equations are formed.
        let mut r_inv = Mat::<f64>::identity(p, p);
        qr.thin_R().solve_upper_triangular_in_place(&mut r_inv);
        let inv = &r_inv * r_inv.transpose();
        for (a, &ca) in cols.iter().enumerate() {
            beta[ca] = b[(a, 0)];
            for (c, &cc) in cols.iter().enumerate() {
                xtx_inv[ca][cc] = inv[(a, c)];
            }
        }
    }
    let resid: Vec<f64> = (0..n)
        .map(|i| {
            let d = design(nu[i]);
            y[i] - d[0] * beta[0] - d[1] * beta[1]
        })
        .collect();
    let rss = resid
        .iter()
        .enumerate()
        .map(|(i, r)| sw(i) * sw(i) * r * r)
        .sum();
    Some(Ols {
        beta,
        resid,
        xtx_inv,
        rss,
        known_variance: w.is_some(),
        dof: n - p,
        condition,
    })
}

impl Ols {
    /// Residual variance estimate RSS / (n - p) (NaN without degrees of freedom).
    pub fn sigma2(&self) -> f64 {
        if self.dof == 0 {
            f64::NAN
        } else {
            self.rss / self.dof as f64
        }
    }

    /// Covariance of `[L, Q]`: `(X' W X)^-1` for known variances, else `sigma^2 (X'X)^-1`.
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        if self.known_variance {
            return self.xtx_inv;
        }
        let s2 = self.sigma2();
        self.xtx_inv.map(|r| r.map(|v| v * s2))
    }

    /// Standard errors of `[L, Q]`.
    pub fn std_errors(&self) -> [f64; 2] {
        let c = self.covariance();
        [c[0][0].max(0.0).sqrt(), c[1][1].max(0.0).sqrt()]
    }

    /// `x' (X' W X)^-1 x` at `nu`: the leverage `h_ii` of an unweighted fit's point, the
    /// variance factor of a prediction; a weighted fit's leverage is this times `w_i`.
    pub fn leverage(&self, nu: f64) -> f64 {
        let d = design(nu);
        let m = &self.xtx_inv;
        d[0] * (m[0][0] * d[0] + m[0][1] * d[1]) + d[1] * (m[1][0] * d[0] + m[1][1] * d[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_data_gives_exact_coefficients_and_zero_residuals() {
        let nu = [0.3, 0.6, 0.9, 1.2, 1.5];
        let y: Vec<f64> = nu.iter().map(|v| -2.0 * v - 11.0 * v * v).collect();
        let f = fit(&nu, &y, [true, true], [0.0; 2]).unwrap();
        assert!((f.beta[0] + 2.0).abs() < 1e-10 && (f.beta[1] + 11.0).abs() < 1e-10);
        assert!(f.rss < 1e-20);
        // Closed-form (X'X)^-1 for this design, from the 2 x 2 normal matrix by hand.
        let (s11, s12, s22) = nu.iter().fold((0.0, 0.0, 0.0), |a, v| {
            (a.0 + v * v, a.1 + v * v * v, a.2 + v * v * v * v)
        });
        let det = s11 * s22 - s12 * s12;
        assert!((f.xtx_inv[0][0] - s22 / det).abs() < 1e-9 * (s22 / det));
        assert!((f.xtx_inv[0][1] + s12 / det).abs() < 1e-9 * (s12 / det));
        // Sum of the leverages equals the number of parameters.
        let h: f64 = nu.iter().map(|&v| f.leverage(v)).sum();
        assert!((h - 2.0).abs() < 1e-12);
    }

    #[test]
    fn weighted_fit_solves_the_weighted_normal_equations() {
        let nu = [-0.3, -0.6, -0.9, -1.2, -1.5];
        let y = [0.71, 2.95, 6.2, 11.4, 17.0];
        let w = [400.0, 100.0, 25.0, 9.0, 4.0];
        let f = fit_weighted(&nu, &y, Some(&w), [true, true], [0.0; 2]).unwrap();
        // X'WX beta = X'Wy by hand (Cramer's rule).
        let (mut a, mut b, mut c, mut p, mut q) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for k in 0..5 {
            let (x1, x2) = (nu[k], nu[k] * nu[k].abs());
            a += w[k] * x1 * x1;
            b += w[k] * x1 * x2;
            c += w[k] * x2 * x2;
            p += w[k] * x1 * y[k];
            q += w[k] * x2 * y[k];
        }
        let det = a * c - b * b;
        let (l, qq) = ((c * p - b * q) / det, (a * q - b * p) / det);
        assert!((f.beta[0] - l).abs() < 1e-10 * l.abs().max(1.0));
        assert!((f.beta[1] - qq).abs() < 1e-10 * qq.abs().max(1.0));
        // Known variances: the covariance is (X'WX)^-1, not rescaled by the residuals.
        assert!(f.known_variance);
        let cov = f.covariance();
        assert!((cov[0][0] - c / det).abs() < 1e-9 * (c / det));
        assert!((cov[1][1] - a / det).abs() < 1e-9 * (a / det));
        // The weighted leverages sum to the number of parameters.
        let h: f64 = (0..5).map(|k| w[k] * f.leverage(nu[k])).sum();
        assert!((h - 2.0).abs() < 1e-12);
        // Equal weights reproduce ordinary least squares.
        let o = fit(&nu, &y, [true, true], [0.0; 2]).unwrap();
        let e = fit_weighted(&nu, &y, Some(&[3.0; 5]), [true, true], [0.0; 2]).unwrap();
        assert!((o.beta[0] - e.beta[0]).abs() < 1e-12 && (o.beta[1] - e.beta[1]).abs() < 1e-12);
        // A weight that is not positive and finite is refused.
        assert!(fit_weighted(
            &nu,
            &y,
            Some(&[1.0, 0.0, 1.0, 1.0, 1.0]),
            [true; 2],
            [0.0; 2]
        )
        .is_none());
        assert!(fit_weighted(&nu, &y, Some(&[1.0; 4]), [true; 2], [0.0; 2]).is_none());
    }
}
