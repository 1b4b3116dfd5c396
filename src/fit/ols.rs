//! Least squares of `tau = L nu + Q nu |nu|` (no intercept) with faer's QR, and the
//! statistics of a fit.

use faer::prelude::*;
use faer::Mat;

/// Result of a least-squares fit on the columns `[nu, nu |nu|]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ols {
    /// `[L, Q]`.
    pub beta: [f64; 2],
    /// Residuals `y - X beta`.
    pub resid: Vec<f64>,
    /// `(X'X)^-1`, row major 2 x 2 (for free columns; zeros for fixed ones).
    pub xtx_inv: [[f64; 2]; 2],
    /// Residual sum of squares.
    pub rss: f64,
    /// Degrees of freedom n - p.
    pub dof: usize,
    /// Condition number of X (largest / smallest singular value).
    pub condition: f64,
}

/// The design row `[nu, nu |nu|]`.
pub fn design(nu: f64) -> [f64; 2] {
    [nu, nu * nu.abs()]
}

/// Least squares with the columns in `free` (true = estimated; false = fixed at `fixed`).
/// Returns `None` when fewer points than free parameters or the design is singular.
pub fn fit(nu: &[f64], y: &[f64], free: [bool; 2], fixed: [f64; 2]) -> Option<Ols> {
    let n = nu.len();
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
        let x = Mat::<f64>::from_fn(n, p, |i, j| design(nu[i])[cols[j]]);
        let yv = Mat::<f64>::from_fn(n, 1, |i, _| rhs[i]);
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
    let rss = resid.iter().map(|r| r * r).sum();
    Some(Ols {
        beta,
        resid,
        xtx_inv,
        rss,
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

    /// Covariance of `[L, Q]`: sigma^2 (X'X)^-1.
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        let s2 = self.sigma2();
        self.xtx_inv.map(|r| r.map(|v| v * s2))
    }

    /// Standard errors of `[L, Q]`.
    pub fn std_errors(&self) -> [f64; 2] {
        let c = self.covariance();
        [c[0][0].max(0.0).sqrt(), c[1][1].max(0.0).sqrt()]
    }

    /// Leverage `h_ii = x_i' (X'X)^-1 x_i` of the point at `nu`.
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
}
