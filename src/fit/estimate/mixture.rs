//! How far the choice of outliers can be trusted: the posterior over every choice of points
//! to leave out, under a contaminated normal (Box & Tiao 1968), and the spread of the fits
//! those choices give.
//!
//! Leave-one-out finds one outlier at a time. Two outliers in a series of four or five points
//! can outvote the others: a curve through them and one good point fits, and a good point is
//! dropped instead (or the remainder is a line through two outliers with one degree of
//! freedom left). The data cannot always tell which choice is right, but they say how likely
//! each is. Each point is an outlier with the prior probability `rate`, its deviation then
//! `width` times its standard deviation; with a flat prior on the coefficients, the choice
//! `D` of `k` outliers among the points has the posterior weight
//!
//! ```text
//! log w(D) = -chi2(kept) / 2 - log det(X' V^-1 X)(kept) / 2 + k (log(rate / (1 - rate)) - log width)
//! ```
//!
//! (the outliers' own residuals are dropped from their broad density, a term of order
//! `1 / width^2`). The kept fit's covariance then gains the spread of the other choices'
//! coefficients about its own, weighted by their posterior: the standard errors cover what
//! the outlier choice does not settle.

use super::loo::{drop_test, KnownModel, Series};
use crate::fit_config::FitConfig;

/// The contaminated-normal prior of the outliers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutlierPrior {
    /// Prior probability that a point is an outlier.
    pub rate: f64,
    /// An outlier's standard deviation in units of the point's own.
    pub width: f64,
}

/// What the choice of outliers leaves unsettled in a fit.
#[derive(Debug, Clone, PartialEq)]
pub struct Ambiguity {
    /// Posterior probability that another choice of outliers than the kept one is right.
    pub probability: f64,
    /// The covariance to add to the kept fit's: `sum_D w(D) (beta_D - beta) (beta_D - beta)'`.
    pub extra: Vec<Vec<f64>>,
    /// The points the most probable other choice leaves out (indices into the series).
    pub alternative: Vec<usize>,
}

impl OutlierPrior {
    /// The prior of the fit's `[fit] outlier_rate` and `outlier_width`.
    pub fn of(cfg: &FitConfig) -> Self {
        OutlierPrior {
            rate: cfg.outlier_rate,
            width: cfg.outlier_width,
        }
    }
}

/// The most fits [`ambiguity`] makes.
const MAX_CHOICES: usize = 2000;

/// The ambiguity of the choice `kept` (sorted indices into `series`) among every choice that
/// keeps at least `terms` points and whose every left-out point fails the outlier test
/// against the fit of the points it keeps (a choice the test itself would not make does not
/// count: without this, a choice of small posterior that leaves a series' lowest speed out
/// widens the standard error of `L` many times for nothing); `None` when the choices are too many to enumerate (more
/// than [`MAX_CHOICES`] up to the kept choice's number of outliers plus one), or the kept
/// choice cannot be fitted.
pub fn ambiguity(
    series: &impl Series,
    kept: &[usize],
    terms: usize,
    prior: OutlierPrior,
    known: Option<KnownModel>,
    cfg: &FitConfig,
) -> Option<Ambiguity> {
    let n = series.len();
    let base = series.fit(kept)?;
    let per_outlier = (prior.rate / (1.0 - prior.rate)).ln() - prior.width.ln();
    let mut choices: Vec<Choice> = Vec::new();
    let mut count = 0usize;
    let most = n.saturating_sub(terms);
    for k in 0..=most {
        let size = (0..k).fold(1usize, |c, i| c.saturating_mul(n - i) / (i + 1));
        count = count.saturating_add(size);
        if count > MAX_CHOICES {
            if k <= n - kept.len() {
                return None;
            }
            break;
        }
        let mut out = vec![0usize; k];
        super::loo::combinations(n, k, 0, 0, &mut out, &mut |drop| {
            let keep: Vec<usize> = (0..n).filter(|i| !drop.contains(i)).collect();
            let is_kept = keep == kept;
            if !is_kept
                && drop
                    .iter()
                    .any(|&d| drop_test(series, &keep, d, terms, known, cfg).is_none())
            {
                return;
            }
            let Some(est) = series.fit(&keep) else {
                return;
            };
            let Some(logdet) = log_det(&est.xtvx_inv) else {
                return;
            };
            let lw = -0.5 * est.chi2 + 0.5 * logdet + k as f64 * per_outlier;
            choices.push((lw, est.beta, drop.to_vec()));
        });
    }
    posterior(&choices, kept, n, &base.beta)
}

/// A choice of outliers: its log weight, its coefficients and the points it leaves out.
type Choice = (f64, Vec<f64>, Vec<usize>);

/// The [`Ambiguity`] of the choice that keeps `kept` of the `n` points (coefficients
/// `beta`) among `choices`.
fn posterior(choices: &[Choice], kept: &[usize], n: usize, beta: &[f64]) -> Option<Ambiguity> {
    let top = choices
        .iter()
        .map(|c| c.0)
        .fold(f64::NEG_INFINITY, f64::max);
    if !top.is_finite() {
        return None;
    }
    let total: f64 = choices.iter().map(|c| (c.0 - top).exp()).sum();
    let p = beta.len();
    let mut extra = vec![vec![0.0; p]; p];
    let mut probability = 0.0;
    let mut best_other: Option<(f64, &Vec<usize>)> = None;
    for (lw, b, drop) in choices {
        let w = (lw - top).exp() / total;
        if drop.len() == n - kept.len() && drop.iter().all(|i| !kept.contains(i)) {
            continue;
        }
        probability += w;
        if best_other.is_none_or(|o| w > o.0) {
            best_other = Some((w, drop));
        }
        for a in 0..p {
            for c in 0..p {
                extra[a][c] += w * (b[a] - beta[a]) * (b[c] - beta[c]);
            }
        }
    }
    Some(Ambiguity {
        probability,
        extra,
        alternative: best_other.map(|b| b.1.clone()).unwrap_or_default(),
    })
}

/// `log det` of a symmetric positive-definite matrix by Cholesky; `None` when it is not.
fn log_det(a: &[Vec<f64>]) -> Option<f64> {
    let flat: Vec<f64> = a.iter().flatten().copied().collect();
    let c = hydrosim::numerics::Cholesky::new(&flat, a.len(), 0.0).ok()?;
    Some(c.log_det())
}
