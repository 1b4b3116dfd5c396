//! One component's series of combined runs as a caller of the estimation engine: the
//! generalised least-squares solve (iterated with the noise model at the fitted values, or
//! with the residual variance when there is no noise model), with the single-axis
//! prediction's shared error as the low-rank part of the points' covariance.

use super::prediction::Gradient;
use crate::fit::estimate::loo;
use crate::fit::estimate::{self, Estimate, PointCovariance};
use crate::fit_config::FitConfig;
use hydrosim::coefficients::manoeuvring::{ManoeuvringPoint, Regressor};
use hydrosim::coefficients::NoiseModel;
use hydrosim::frame::ForceComponent;

/// One combined run ready to fit.
pub(super) struct Point {
    /// What the file records of it.
    pub record: ManoeuvringPoint,
    /// The gradient of its single-axis prediction with respect to the sets' coefficients.
    pub gradient: Gradient,
    /// A captive-model run (why it has no single-axis prediction; that prediction is then
    /// 0): no single-axis sets at its rudder angle.
    pub captive: Option<String>,
}

/// What the fits of every component share.
pub(super) struct Context<'a> {
    pub cfg: &'a FitConfig,
    pub noise: Option<&'a NoiseModel>,
    /// Points the outlier test is repeated over.
    pub family: usize,
    /// Optional terms tested over the batch: an optional term is kept at `noise_alpha /
    /// optional_tests` (Bonferroni). Kept at `noise_alpha` each, a batch of eight tests would
    /// take a spurious term one time in twelve, and a term kept because its estimate came out
    /// large drags the lift term it is correlated with by as much (post-selection bias).
    pub optional_tests: usize,
}

/// The largest condition number of the whitened design accepted: beyond it the columns are
/// not identified by the runs.
const MAX_CONDITION: f64 = 1e8;

/// One component's points and the factor of their single-axis prediction's covariance.
pub(super) struct Series<'a> {
    /// The plane's points.
    pub points: &'a [&'a Point],
    /// The component.
    pub component: ForceComponent,
    /// `tau_i - single_axis_i` per point.
    pub y: Vec<f64>,
    /// Rows of `U`, `Cov(single-axis predictions) = U U'` (`prediction::factor`).
    pub shared: Vec<Vec<f64>>,
}

impl Series<'_> {
    fn i(&self) -> usize {
        self.component.index()
    }

    fn rows(&self, subset: &[usize], terms: &[Regressor]) -> Vec<Vec<f64>> {
        subset
            .iter()
            .map(|&k| {
                let nu = self.points[k].record.nu;
                terms.iter().map(|t| t.value(nu)).collect()
            })
            .collect()
    }

    /// The covariance of the points `subset` with the diagonal `d`.
    fn covariance(&self, subset: &[usize], d: &[f64], known: bool) -> Option<PointCovariance> {
        let rows = subset.iter().map(|&k| self.shared[k].clone()).collect();
        PointCovariance::shared(d, rows, known)
    }

    /// The fit of the points `subset` on `terms`, iterated with the noise model at the fitted
    /// totals (three rounds).
    pub(super) fn solve(
        &self,
        ctx: &Context,
        subset: &[usize],
        terms: &[Regressor],
    ) -> Option<Estimate> {
        let x = self.rows(subset, terms);
        let y: Vec<f64> = subset.iter().map(|&k| self.y[k]).collect();
        let Some(noise) = ctx.noise else {
            return self.solve_unknown(subset, &x, &y);
        };
        let i = self.i();
        estimate::reweighted(&x, &y, y.clone(), 3, MAX_CONDITION, |at| {
            let d: Vec<f64> = subset
                .iter()
                .zip(at)
                .map(|(&k, &a)| {
                    let r = &self.points[k].record;
                    let f = noise.uncertainty_factor(r.basis, self.component.kind());
                    noise.sigma(self.component, r.single_axis[i] + a).powi(2)
                        + (f * r.uncertainty[i]).powi(2)
                })
                .collect();
            self.covariance(subset, &d, true)
        })
        .ok()
    }

    /// Without a noise model: `V = s^2 I + U U'`, with `s^2` set so that `chi2 / dof = 1`
    /// (fixed point from the ordinary least-squares residual variance); ordinary least
    /// squares when that cannot be done.
    fn solve_unknown(&self, subset: &[usize], x: &[Vec<f64>], y: &[f64]) -> Option<Estimate> {
        let ols = estimate::fit(x, y, &PointCovariance::unit(y.len()), MAX_CONDITION).ok()?;
        let mut s2 = ols.scale();
        let mut out = None;
        for _ in 0..8 {
            if !(s2.is_finite() && s2 > 0.0) {
                break;
            }
            let Some(v) = self.covariance(subset, &vec![s2; y.len()], false) else {
                break;
            };
            let Ok(g) = estimate::fit(x, y, &v, MAX_CONDITION) else {
                break;
            };
            let ratio = g.scale();
            out = Some(g);
            s2 *= ratio;
            if (ratio - 1.0).abs() < 1e-6 {
                break;
            }
        }
        out.or(Some(ols))
    }
}

/// A series with the terms it is tested on, for the engine's outlier rejection.
pub(super) struct Tested<'a> {
    pub series: &'a Series<'a>,
    pub ctx: &'a Context<'a>,
    pub terms: &'a [Regressor],
}

impl loo::Series for Tested<'_> {
    fn len(&self) -> usize {
        self.series.points.len()
    }

    fn fit(&self, active: &[usize]) -> Option<Estimate> {
        self.series.solve(self.ctx, active, self.terms)
    }

    fn offset(&self, k: usize) -> f64 {
        self.series.points[k].record.single_axis[self.series.i()]
    }

    fn own_variance(&self, k: usize, total: f64) -> f64 {
        let i = self.series.i();
        self.ctx.noise.map_or(0.0, |m| {
            let r = &self.series.points[k].record;
            let f = m.uncertainty_factor(r.basis, self.series.component.kind());
            m.sigma(self.series.component, total).powi(2) + (f * r.uncertainty[i]).powi(2)
        })
    }
}
