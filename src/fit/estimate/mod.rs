//! The one estimation engine every fit calls: weighted or generalised least squares on any
//! number of columns, leave-one-out outliers by the hat matrix (`loo`), the dissipativity
//! constraints for any number of terms (`constraints`) and the tests of a fit (`tests`:
//! significance, nested models, chi-square consistency).
//!
//! The points' covariance is `V = D + U U'` ([`PointCovariance`]): `D` diagonal (the noise
//! model's `sigma^2` plus each run's own `u^2`, or a unit variance when none is known) and
//! `U` (n x m) the factor of an error the points share (the single-axis prediction that
//! combined runs are fitted against; none for the single-axis series). The fit solves the
//! augmented least squares of Henderson's mixed-model equations,
//!
//! ```text
//! [ D^-1/2 y ]   [ D^-1/2 X   D^-1/2 U ] [ beta  ]
//! [    0     ] = [    0          I     ] [ gamma ]  + unit noise,
//! ```
//!
//! by QR: its `beta` is the generalised least-squares estimate, the `beta` block of
//! `(Z'Z)^-1` is `(X' V^-1 X)^-1` and its residual sum of squares is `r' V^-1 r`, without an
//! n x n matrix (cost O(n (p + m)^2)). With `m = 0` it is weighted least squares by QR on the
//! rows scaled by `sqrt(w)`. Deleting a point deletes one row of that system, so every
//! leave-one-out fit follows from the one factorisation (`loo`).

pub mod constraints;
pub mod inference;
pub mod loo;
pub mod mixture;

use faer::prelude::*;
use faer::Mat;

/// The covariance of a fit's points, `V = D + U U'`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointCovariance {
    /// `1 / D_kk`, the weight of each point.
    weights: Vec<f64>,
    /// Rows of `U` (n x m), the factor of the shared error; empty rows when `m = 0`.
    shared: Vec<Vec<f64>>,
    /// Columns of `U`.
    m: usize,
    /// `V` is the points' covariance (a known noise model); else it is known up to a scale
    /// estimated from the residuals.
    pub known: bool,
}

impl PointCovariance {
    /// Unit variances, scale unknown: ordinary least squares.
    pub fn unit(n: usize) -> Self {
        PointCovariance {
            weights: vec![1.0; n],
            shared: vec![Vec::new(); n],
            m: 0,
            known: false,
        }
    }

    /// Independent points of known weights `w = 1 / variance`; `None` when a weight is not
    /// finite and positive.
    pub fn weights(w: Vec<f64>) -> Option<Self> {
        if w.iter().any(|v| !v.is_finite() || *v <= 0.0) {
            return None;
        }
        let n = w.len();
        Some(PointCovariance {
            weights: w,
            shared: vec![Vec::new(); n],
            m: 0,
            known: true,
        })
    }

    /// Variances `d` (the diagonal `D`) and the rows of the shared error's factor `U`
    /// (`Cov = D + U U'`); `known` as for [`PointCovariance::known`]. `None` when a variance
    /// is not finite and positive or the rows differ in length or hold a non-finite value.
    pub fn shared(d: &[f64], rows: Vec<Vec<f64>>, known: bool) -> Option<Self> {
        let m = rows.first().map_or(0, Vec::len);
        if rows.len() != d.len()
            || rows
                .iter()
                .any(|r| r.len() != m || r.iter().any(|v| !v.is_finite()))
        {
            return None;
        }
        let mut c = PointCovariance::weights(d.iter().map(|v| 1.0 / v).collect())?;
        c.shared = rows;
        c.m = m;
        c.known = known;
        Some(c)
    }

    /// Points.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// No points.
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// `V_kk`: the variance of point `k`.
    pub fn variance(&self, k: usize) -> f64 {
        1.0 / self.weights[k] + self.shared_variance(k)
    }

    /// `(U U')_kk`: the shared part of point `k`'s variance.
    pub fn shared_variance(&self, k: usize) -> f64 {
        self.shared[k].iter().map(|v| v * v).sum()
    }

    /// `r' V^-1 r`: for independent points `sum w r^2`; with a shared error the residual sum
    /// of squares of `min |D^-1/2 (r - U g)|^2 + |g|^2` (Woodbury's identity), by QR.
    pub fn chi2(&self, r: &[f64]) -> f64 {
        if self.m == 0 {
            return r
                .iter()
                .enumerate()
                .map(|(i, r)| {
                    let s = self.weights[i].sqrt();
                    s * s * r * r
                })
                .sum();
        }
        let (n, m) = (self.len(), self.m);
        let z = Mat::<f64>::from_fn(n + m, m, |i, j| self.row(i, j, 0, &|_, _| 0.0));
        let rhs = Mat::<f64>::from_fn(n + m, 1, |i, _| if i < n { self.sw(i) * r[i] } else { 0.0 });
        let g = z.qr().solve_lstsq(rhs.as_ref());
        (0..n + m)
            .map(|i| {
                let fitted: f64 = (0..m).map(|j| z[(i, j)] * g[(j, 0)]).sum();
                (rhs[(i, 0)] - fitted).powi(2)
            })
            .sum()
    }

    fn sw(&self, i: usize) -> f64 {
        self.weights[i].sqrt()
    }

    /// Entry `(i, j)` of the augmented design with `p` design columns given by `x(i, j)`.
    fn row(&self, i: usize, j: usize, p: usize, x: &dyn Fn(usize, usize) -> f64) -> f64 {
        let n = self.len();
        match (i < n, j < p) {
            (true, true) => self.sw(i) * x(i, j),
            (true, false) => self.sw(i) * self.shared[i][j - p],
            (false, true) => 0.0,
            (false, false) => f64::from(u8::from(i - n == j - p)),
        }
    }
}

/// A fit of `y = X beta + e`, `Cov(e) = V`.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// The coefficients, one per column (units of the column's term).
    pub beta: Vec<f64>,
    /// `(X' V^-1 X)^-1`: the covariance of `beta` when `V` is known; see
    /// [`Estimate::covariance`].
    pub xtvx_inv: Vec<Vec<f64>>,
    /// Residuals `y - X beta`.
    pub resid: Vec<f64>,
    /// `r' V^-1 r` (the weighted residual sum of squares).
    pub chi2: f64,
    /// Degrees of freedom n - p.
    pub dof: usize,
    /// Condition number of the whitened design `V^-1/2 X`.
    pub condition: f64,
    /// The design rows and the values fitted.
    x: Vec<Vec<f64>>,
    y: Vec<f64>,
    /// The covariance of the points.
    pub cov: PointCovariance,
    /// `(Z'Z)^-1` of the augmented system ((p + m) square) and its residuals (n + m), for the
    /// leave-one-out fits.
    zz_inv: Mat<f64>,
    aug_resid: Vec<f64>,
}

/// Why the engine gave no fit.
#[derive(Debug, Clone, PartialEq)]
pub enum FitError {
    /// The design rows, the values and the covariance do not have matching lengths.
    Shape {
        /// Design rows.
        rows: usize,
        /// Values.
        values: usize,
        /// Points of the covariance.
        covariance: usize,
    },
    /// Fewer points than columns.
    TooFewPoints {
        /// Points.
        points: usize,
        /// Columns (with the covariance's shared-error columns).
        columns: usize,
    },
    /// The whitened design is singular (a column is a combination of the others).
    Singular,
    /// The whitened design's condition number is at or above the limit.
    IllConditioned {
        /// Its condition number.
        condition: f64,
        /// The limit.
        limit: f64,
    },
    /// The covariance of a reweighted round could not be formed at the fitted values.
    NoCovariance,
}

impl std::fmt::Display for FitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FitError::Shape {
                rows,
                values,
                covariance,
            } => write!(
                f,
                "{rows} design rows, {values} values and {covariance} points of covariance"
            ),
            FitError::TooFewPoints { points, columns } => {
                write!(f, "{points} points for {columns} columns")
            }
            FitError::Singular => f.write_str("a singular design"),
            FitError::IllConditioned { condition, limit } => {
                write!(
                    f,
                    "condition number {condition:.3e} at or above {limit:.1e}"
                )
            }
            FitError::NoCovariance => f.write_str("no covariance at the fitted values"),
        }
    }
}

/// Fit `y` (n) on the design rows `x` (n x p) with the points' covariance `cov`. An error
/// says why with fewer points than columns, mismatched lengths, or a whitened design that is
/// singular or whose condition number reaches `max_condition`. `p = 0` gives the zero model.
pub fn fit(
    x: &[Vec<f64>],
    y: &[f64],
    cov: &PointCovariance,
    max_condition: f64,
) -> Result<Estimate, FitError> {
    let n = y.len();
    let p = x.first().map_or(0, Vec::len);
    if x.len() != n || cov.len() != n || x.iter().any(|r| r.len() != p) {
        return Err(FitError::Shape {
            rows: x.len(),
            values: n,
            covariance: cov.len(),
        });
    }
    if n < p {
        return Err(FitError::TooFewPoints {
            points: n,
            columns: p,
        });
    }
    let q = p + cov.m;
    let xf = |i: usize, j: usize| x[i][j];
    let z = Mat::<f64>::from_fn(n + cov.m, q, |i, j| cov.row(i, j, p, &xf));
    let rhs = Mat::<f64>::from_fn(
        n + cov.m,
        1,
        |i, _| if i < n { cov.sw(i) * y[i] } else { 0.0 },
    );
    let mut condition = 1.0;
    let mut theta = vec![0.0; q];
    let mut zz_inv = Mat::<f64>::zeros(q, q);
    if q > 0 {
        if n + cov.m < q {
            return Err(FitError::TooFewPoints {
                points: n + cov.m,
                columns: q,
            });
        }
        let qr = z.qr();
        let b = qr.solve_lstsq(rhs.as_ref());
        let mut r_inv = Mat::<f64>::identity(q, q);
        qr.thin_R().solve_upper_triangular_in_place(&mut r_inv);
        zz_inv = &r_inv * r_inv.transpose();
        theta = (0..q).map(|k| b[(k, 0)]).collect();
        if p > 0 {
            condition = design_condition(&z, &zz_inv, p, cov.m).ok_or(FitError::Singular)?;
            if condition >= max_condition {
                return Err(FitError::IllConditioned {
                    condition,
                    limit: max_condition,
                });
            }
        }
    }
    let beta: Vec<f64> = theta[..p].to_vec();
    let resid: Vec<f64> = (0..n)
        .map(|i| x[i].iter().zip(&beta).fold(y[i], |acc, (a, b)| acc - a * b))
        .collect();
    let aug_resid = (0..n + cov.m)
        .map(|i| rhs[(i, 0)] - (0..q).map(|j| z[(i, j)] * theta[j]).sum::<f64>())
        .collect();
    Ok(Estimate {
        chi2: cov.chi2(&resid),
        xtvx_inv: (0..p)
            .map(|a| (0..p).map(|c| zz_inv[(a, c)]).collect())
            .collect(),
        beta,
        resid,
        dof: n - p,
        condition,
        x: x.to_vec(),
        y: y.to_vec(),
        cov: cov.clone(),
        zz_inv,
        aug_resid,
    })
}

/// The condition number of `V^-1/2 X`: from its singular values when the points are
/// independent, else from the eigenvalues of `(X' V^-1 X)^-1`. `None` when singular.
fn design_condition(z: &Mat<f64>, zz_inv: &Mat<f64>, p: usize, m: usize) -> Option<f64> {
    let s = if m == 0 {
        z.singular_values().ok()?
    } else {
        let c = Mat::<f64>::from_fn(p, p, |a, b| zz_inv[(a, b)]);
        let mut e: Vec<f64> = c.self_adjoint_eigenvalues(faer::Side::Lower).ok()?;
        e.sort_by(|a, b| b.total_cmp(a));
        // Singular values of the whitened design are 1 / sqrt of these, largest first.
        e.iter().rev().map(|v| 1.0 / v.max(0.0).sqrt()).collect()
    };
    let smin = *s.last()?;
    if smin.is_nan() || smin <= 0.0 || !smin.is_finite() {
        return None;
    }
    Some(s[0] / smin)
}

/// Iterate a fit whose points' covariance depends on the fitted values: `cov(at)` from the
/// values `at` (first the given ones, then each fit's), `rounds` (at least 1) times; the last
/// fit, or why a round failed.
pub fn reweighted(
    x: &[Vec<f64>],
    y: &[f64],
    mut at: Vec<f64>,
    rounds: usize,
    max_condition: f64,
    cov: impl Fn(&[f64]) -> Option<PointCovariance>,
) -> Result<Estimate, FitError> {
    let mut out = Err(FitError::NoCovariance);
    for _ in 0..rounds.max(1) {
        let e = fit(
            x,
            y,
            &cov(&at).ok_or(FitError::NoCovariance)?,
            max_condition,
        )?;
        at = e.fitted_values();
        out = Ok(e);
    }
    out
}

impl Estimate {
    /// Points fitted.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// No points.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// Columns.
    pub fn terms(&self) -> usize {
        self.beta.len()
    }

    /// The residual variance scale `chi2 / dof` (NaN without degrees of freedom).
    pub fn scale(&self) -> f64 {
        variance_scale(self.chi2, self.dof)
    }

    /// The covariance of `beta`: `(X' V^-1 X)^-1` for a known `V`, else times
    /// [`Estimate::scale`].
    pub fn covariance(&self) -> Vec<Vec<f64>> {
        if self.cov.known {
            return self.xtvx_inv.clone();
        }
        let s2 = self.scale();
        self.xtvx_inv
            .iter()
            .map(|r| r.iter().map(|v| v * s2).collect())
            .collect()
    }

    /// The prediction at the design row `x`.
    pub fn predict(&self, x: &[f64]) -> f64 {
        dot(x, &self.beta)
    }

    /// The fitted values of the points.
    pub fn fitted_values(&self) -> Vec<f64> {
        self.x.iter().map(|r| self.predict(r)).collect()
    }

    /// `x' (X' V^-1 X)^-1 x`: the variance of the prediction at the design row `x` (known
    /// variance; scale it otherwise).
    pub fn prediction_variance(&self, x: &[f64]) -> f64 {
        quadratic_form(&self.xtvx_inv, x)
    }

    /// The leverage of point `k`, the diagonal of the hat matrix of the whitened design:
    /// `w_k x_k' (X' V^-1 X)^-1 x_k` for independent points.
    pub fn leverage(&self, k: usize) -> f64 {
        self.cov.weights[k] * self.prediction_variance(&self.x[k])
    }

    /// The design row of point `k`.
    pub fn row(&self, k: usize) -> &[f64] {
        &self.x[k]
    }

    /// The value of point `k`.
    pub fn value(&self, k: usize) -> f64 {
        self.y[k]
    }

    /// The same coefficients over all `free.len()` columns: the fitted columns where `free`
    /// is true (in order), 0 (and no covariance) where it is false.
    pub fn expand(&self, free: &[bool]) -> (Vec<f64>, Vec<Vec<f64>>) {
        let cols: Vec<usize> = (0..free.len()).filter(|&k| free[k]).collect();
        let mut beta = vec![0.0; free.len()];
        let mut cov = vec![vec![0.0; free.len()]; free.len()];
        for (a, &ca) in cols.iter().enumerate() {
            beta[ca] = self.beta[a];
            for (c, &cc) in cols.iter().enumerate() {
                cov[ca][cc] = self.xtvx_inv[a][c];
            }
        }
        (beta, cov)
    }
}

/// `x . beta`: the prediction of a design row.
pub fn dot(x: &[f64], beta: &[f64]) -> f64 {
    x.iter().zip(beta).map(|(a, b)| a * b).sum()
}

/// The residual variance scale `chi2 / dof` (NaN without degrees of freedom).
pub fn variance_scale(chi2: f64, dof: usize) -> f64 {
    if dof == 0 {
        f64::NAN
    } else {
        chi2 / dof as f64
    }
}

/// `x' M x` for a square `M`.
pub fn quadratic_form(m: &[Vec<f64>], x: &[f64]) -> f64 {
    x.iter()
        .zip(m)
        .map(|(xa, row)| xa * row.iter().zip(x).map(|(v, xb)| v * xb).sum::<f64>())
        .sum()
}

#[cfg(test)]
mod unit_tests;
