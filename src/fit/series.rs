//! The fit of one series (one component of one set, `tau_i = L nu_j + Q nu_j |nu_j|`) as a
//! caller of the estimation engine ([`super::estimate`]): outlier rejection, the final fit
//! (ordinary, or iteratively reweighted with a known noise model), the dissipativity
//! constraint of a diagonal term and the statistics written to the file.

use super::estimate::inference::Verdict;
use super::estimate::loo::{self, KnownModel};
use super::estimate::mixture::{self, OutlierPrior};
use super::estimate::{self, constraints, Estimate, FitError, PointCovariance};
use super::noise::{KnownNoise, Residual};
use crate::fit_config::FitConfig;
use hydrosim::coefficients::{DroppedPoint, OutlierAmbiguity, TermStats};

/// What a series' term is, which decides how it is fitted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Term {
    /// Force along the velocity axis (`X` from `u`, ...): constrained dissipative.
    Diagonal,
    /// Any other component: unconstrained.
    Cross,
    /// Fixed at 0 by the configuration (`[fit] zero`): not fitted.
    FixedZero,
}

/// A fitted series: `[L, Q]`, its statistics and the residuals of the points kept.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesFit {
    /// `[L, Q]`: N s/m and N s^2/m^2 for forces, N s and N s^2/m for moments.
    pub beta: [f64; 2],
    /// Statistics.
    pub stats: TermStats,
    /// Residuals of the points kept (empty for terms fixed at 0).
    pub residuals: Vec<Residual>,
}

/// The design row `[nu, nu |nu|]`.
pub fn design(nu: f64) -> [f64; 2] {
    [nu, nu * nu.abs()]
}

/// A set's series, for the engine: velocities, values and the known noise model if any.
struct SetSeries<'a> {
    nu: &'a [f64],
    y: &'a [f64],
    noise: Option<&'a KnownNoise<'a>>,
}

impl SetSeries<'_> {
    /// The ordinary least squares of the points `active`.
    fn ols(&self, active: &[usize]) -> Result<Estimate, FitError> {
        let (x, y) = self.rows(active);
        estimate::fit(&x, &y, &PointCovariance::unit(y.len()), f64::INFINITY)
    }

    fn rows(&self, active: &[usize]) -> (Vec<Vec<f64>>, Vec<f64>) {
        (
            active
                .iter()
                .map(|&k| design(self.nu[k]).to_vec())
                .collect(),
            active.iter().map(|&k| self.y[k]).collect(),
        )
    }

    /// Iteratively reweighted least squares of the points `active`, `w = 1 / (sigma^2 + u^2)`
    /// with `sigma` at the fitted values and `u` the points' own uncertainties, from the
    /// ordinary fit (four rounds).
    fn irls(&self, active: &[usize], noise: &KnownNoise) -> Result<Estimate, FitError> {
        let first = self.ols(active)?;
        let (x, y) = self.rows(active);
        estimate::reweighted(&x, &y, first.fitted_values(), 4, f64::INFINITY, |at| {
            let w = active
                .iter()
                .zip(at)
                .map(|(&k, &t)| {
                    let uk = noise.uncertainty_of(k);
                    1.0 / ((noise.sigma)(t).powi(2) + uk * uk)
                })
                .collect();
            PointCovariance::weights(w)
        })
    }
}

impl loo::Series for SetSeries<'_> {
    fn len(&self) -> usize {
        self.nu.len()
    }

    fn fit(&self, active: &[usize]) -> Option<Estimate> {
        match self.noise {
            Some(m) => self.irls(active, m).ok(),
            None => self.ols(active).ok(),
        }
    }

    fn own_variance(&self, k: usize, total: f64) -> f64 {
        self.noise.map_or(0.0, |m| {
            (m.sigma)(total).powi(2) + m.uncertainty_of(k).powi(2)
        })
    }
}

/// Fit one series by ordinary least squares. A series of one speed gives the quadratic
/// term alone (L = 0, flagged `fixed_zero`).
pub fn fit_series(nu: &[f64], y: &[f64], term: Term, cfg: &FitConfig) -> ([f64; 2], TermStats) {
    let f = fit_series_weighted(nu, y, term, cfg, None);
    (f.beta, f.stats)
}

/// A series fixed at 0: nothing fitted, the statistics of the zero model.
fn fixed_zero(y: &[f64]) -> SeriesFit {
    let y_max = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let rss: f64 = y.iter().map(|v| v * v).sum();
    SeriesFit {
        beta: [0.0; 2],
        stats: TermStats {
            n_points: y.len(),
            fixed_zero: true,
            rmse: (rss / y.len().max(1) as f64).sqrt(),
            nrmse: if y_max > 0.0 { 1.0 } else { 0.0 },
            max_residual: y_max,
            ..TermStats::default()
        },
        residuals: Vec::new(),
    }
}

/// One speed cannot separate L from Q: fit the quadratic term alone (L = 0), the report's
/// drag form, and say so through `fixed_zero`; Q keeps its standard error.
fn single_speed(nu: &[f64], y: &[f64], cfg: &FitConfig) -> SeriesFit {
    let mut stats = TermStats {
        n_points: nu.len(),
        ..TermStats::default()
    };
    let mut beta = [0.0; 2];
    let x: Vec<Vec<f64>> = nu.iter().map(|&v| vec![design(v)[1]]).collect();
    if let Ok(q) = estimate::fit(&x, y, &PointCovariance::unit(y.len()), f64::INFINITY) {
        fill_statistics(&mut stats, y, &q, &verdict(&q, &q, cfg), &[false, true]);
        stats.fixed_zero = true;
        beta = [0.0, q.beta[0]];
    }
    SeriesFit {
        beta,
        stats,
        residuals: Vec::new(),
    }
}

/// [`fit_series`] with a known noise model. Outliers are tested against it: a point's
/// deviation from the other points' weighted fit, over `sqrt(sigma^2 + u^2 +
/// var(prediction))`, against the Bonferroni critical value of Student's t with the model's
/// degrees of freedom. The kept points are fitted by iteratively reweighted least squares
/// and the standard errors follow from the noise model.
pub fn fit_series_weighted(
    nu: &[f64],
    y: &[f64],
    term: Term,
    cfg: &FitConfig,
    noise: Option<&KnownNoise>,
) -> SeriesFit {
    if term == Term::FixedZero {
        return fixed_zero(y);
    }
    let series = SetSeries { nu, y, noise };
    let all: Vec<usize> = (0..nu.len()).collect();
    let Ok(full) = series.ols(&all) else {
        return single_speed(nu, y, cfg);
    };
    let mut stats = TermStats::default();
    let known = noise.map(|m| KnownModel {
        dof: m.dof,
        family: m.family,
    });
    let (active, dropped) = loo::reject(&series, cfg, known, 2);
    stats.dropped = dropped
        .into_iter()
        .map(|d| DroppedPoint {
            nu: nu[d.index],
            value: y[d.index],
            reason: d.reason,
            t: d.t,
            rel_deviation: d.rel_deviation,
        })
        .collect();
    let (ay, au): (Vec<f64>, Vec<f64>) = active
        .iter()
        .map(|&i| (y[i], noise.map_or(0.0, |m| m.uncertainty_of(i))))
        .unzip();
    let basis: Vec<_> = active
        .iter()
        .map(|&i| noise.map_or(Default::default(), |m| m.basis_of(i)))
        .collect();
    let unconstrained = unconstrained_fit(&series, &active, noise, full, &mut stats);
    let mut fit = unconstrained.clone();
    let mut free = vec![true, true];
    let breaks = unconstrained.beta.iter().any(|b| *b > 0.0);
    if term == Term::Diagonal && cfg.dissipative && breaks {
        let x: Vec<Vec<f64>> = active.iter().map(|&k| design(nu[k]).to_vec()).collect();
        let bounds = [true, true];
        if let Some((f, fr)) =
            constraints::constrained_refit(&x, &ay, &unconstrained.cov, &bounds, f64::INFINITY)
        {
            fit = f;
            free = fr;
            stats.constrained = true;
        }
    }
    let v = verdict(&fit, &unconstrained, cfg);
    fill_statistics(&mut stats, &ay, &fit, &v, &free);
    if noise.is_some() {
        add_ambiguity(&mut stats, &series, &active, &unconstrained, known, cfg);
    }
    let residuals = (0..ay.len())
        .map(|k| Residual {
            fitted: ay[k] - fit.resid[k],
            resid: fit.resid[k],
            leverage: fit.leverage(k),
            run_variance: au[k] * au[k],
            basis: basis[k],
        })
        .collect();
    let (beta, _) = fit.expand(&free);
    SeriesFit {
        beta: [beta[0], beta[1]],
        stats,
        residuals,
    }
}

/// The fit of the kept points `active`: reweighted under the noise model when there is one,
/// else ordinary; where that fails, the next one down (ordinary, then the fit of every
/// point, `full`), with the reason in `stats.fallback`.
fn unconstrained_fit(
    series: &SetSeries,
    active: &[usize],
    noise: Option<&KnownNoise>,
    full: Estimate,
    stats: &mut TermStats,
) -> Estimate {
    let first = match noise.map(|m| series.irls(active, m)) {
        Some(Ok(e)) => return e,
        Some(Err(why)) => Some(why),
        None => None,
    };
    match series.ols(active) {
        Ok(e) => {
            if let Some(why) = first {
                stats.fallback = Some(format!(
                    "the reweighted fit failed ({why}): ordinary least squares of the kept points"
                ));
            }
            e
        }
        Err(why) => {
            stats.fallback = Some(format!(
                "the kept points could not be fitted ({why}): the fit of every point"
            ));
            full
        }
    }
}

/// The spread that other choices of outliers give (`estimate::mixture`) added to the
/// standard errors and recorded, when their posterior probability is at least 0.001.
///
/// Other choices can matter only where the test dropped a point or the kept points (fit
/// `kept`) scatter beyond the model (p < 0.01): elsewhere every choice that drops a point
/// fails the admissibility rule or weighs nothing, and enumerating them costs 30 fits.
fn add_ambiguity(
    stats: &mut TermStats,
    series: &SetSeries,
    active: &[usize],
    kept: &Estimate,
    known: Option<KnownModel>,
    cfg: &FitConfig,
) {
    let suspicious = kept.dof > 0 && crate::stats::chi2_upper_p(kept.chi2, kept.dof as f64) < 0.01;
    if stats.dropped.is_empty() && !suspicious {
        return;
    }
    let Some(a) = mixture::ambiguity(series, active, 2, OutlierPrior::of(cfg), known, cfg) else {
        return;
    };
    if a.probability < 1e-3 {
        return;
    }
    for k in 0..2 {
        stats.std_error[k] = (stats.std_error[k].powi(2) + a.extra[k][k]).sqrt();
    }
    stats.cov_lq += a.extra[0][1];
    stats.outlier_ambiguity = Some(OutlierAmbiguity {
        probability: a.probability,
        alternative_drops: a.alternative.iter().map(|&i| series.nu[i]).collect(),
    });
}

/// The engine's tests of `fit` with the uncertainty of `unconstrained`.
fn verdict(fit: &Estimate, unconstrained: &Estimate, cfg: &FitConfig) -> Verdict {
    super::estimate::inference::verdict(fit, unconstrained, cfg.consistency_alpha, cfg.noise_alpha)
}

/// The statistics of a final fit of the values `y` kept, with the verdict `v` whose
/// covariance is over the `free` columns of `[L, Q]` (all of them when the verdict's
/// uncertainty is the unconstrained fit's).
fn fill_statistics(stats: &mut TermStats, y: &[f64], fit: &Estimate, v: &Verdict, free: &[bool]) {
    let n = y.len();
    let mean = y.iter().sum::<f64>() / n as f64;
    let tss: f64 = y.iter().map(|v| (v - mean) * (v - mean)).sum();
    let rss: f64 = fit.resid.iter().map(|r| r * r).sum();
    // The verdict's columns: both when it comes from the unconstrained fit.
    let cols: Vec<usize> = if v.std_error.len() == 2 {
        vec![0, 1]
    } else {
        (0..2).filter(|&k| free[k]).collect()
    };
    let mut se = [0.0; 2];
    let mut cov_lq = 0.0;
    for (a, &ca) in cols.iter().enumerate() {
        se[ca] = v.std_error[a];
        for (b, &cb) in cols.iter().enumerate() {
            if (ca, cb) == (0, 1) {
                cov_lq = v.covariance[a][b];
            }
        }
    }
    stats.std_error = se;
    stats.cov_lq = cov_lq;
    stats.chi2_dof = v.chi2_dof;
    stats.inconsistent = v.inconsistent;
    stats.noise_dominated = v.noise_dominated;
    stats.unverifiable = v.unverifiable;
    stats.r2 = if tss > 0.0 { 1.0 - rss / tss } else { 0.0 };
    stats.rmse = (rss / n as f64).sqrt();
    let y_max = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    stats.nrmse = if y_max > 0.0 { stats.rmse / y_max } else { 0.0 };
    stats.max_residual = fit.resid.iter().fold(0.0f64, |a, r| a.max(r.abs()));
    stats.condition = fit.condition;
    stats.n_points = n;
}
