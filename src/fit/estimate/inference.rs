//! The tests of a fit: a nested comparison (significance of the terms, an optional term),
//! the chi-square consistency of a fit under a known covariance, and the flags every fit
//! writes (`noise_dominated`, `inconsistent`, `unverifiable`).

use super::Estimate;
use crate::stats as dist;

/// The p-value of a nested comparison: the smaller model's `r' V^-1 r` (`small`) against the
/// larger one's (`big`, with `big_dof` degrees of freedom and `extra` more terms), by the
/// likelihood ratio (chi-square with `extra` dof) when the covariance is known, else by F.
/// 1 when it cannot be tested (no degrees of freedom without a known covariance).
pub fn nested_p(small: f64, big: f64, big_dof: usize, extra: usize, known: bool) -> f64 {
    let delta = (small - big).max(0.0);
    if known {
        return dist::chi2_upper_p(delta, extra as f64);
    }
    if big_dof == 0 {
        return 1.0;
    }
    if big <= 0.0 {
        return if delta > 0.0 { 0.0 } else { 1.0 };
    }
    let f = (delta / extra as f64) / (big / big_dof as f64);
    dist::f_upper_p(f, extra as f64, big_dof as f64)
}

/// The p-value of "every term is 0" for `est`: the zero model's `y' V^-1 y` against the fit.
pub fn significance(est: &Estimate) -> f64 {
    let y: Vec<f64> = (0..est.len()).map(|k| est.value(k)).collect();
    nested_p(
        est.cov.chi2(&y),
        est.chi2,
        est.dof,
        est.terms().max(1),
        est.cov.known,
    )
}

/// The verdict of a fit's tests and the covariance of its coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The covariance of the coefficients: [`Estimate::covariance`], times `chi2_dof` for an
    /// inconsistent fit.
    pub covariance: Vec<Vec<f64>>,
    /// Standard errors, the square roots of the covariance's diagonal (0 where not finite).
    pub std_error: Vec<f64>,
    /// `chi2 / dof` under a known covariance with degrees of freedom.
    pub chi2_dof: Option<f64>,
    /// The points scatter more than the known covariance allows (p below
    /// `consistency_alpha`): the covariance is scaled by `chi2_dof`.
    pub inconsistent: bool,
    /// The terms together (of the unconstrained fit) are not significant at `noise_alpha`.
    pub noise_dominated: bool,
    /// No more points than terms: neither an outlier nor a consistency test was possible.
    pub unverifiable: bool,
}

/// The tests of `est` at `consistency_alpha` and `noise_alpha`, with the covariance of
/// `uncertainty` (the same fit, or the unconstrained one for a fit held at a bound: its
/// coefficients' honest uncertainty).
pub fn verdict(
    est: &Estimate,
    uncertainty: &Estimate,
    consistency_alpha: f64,
    noise_alpha: f64,
) -> Verdict {
    let mut covariance = uncertainty.covariance();
    let mut std_error: Vec<f64> = (0..covariance.len())
        .map(|k| covariance[k][k].max(0.0).sqrt())
        .collect();
    let chi2_dof = (est.cov.known && est.dof > 0).then(|| est.chi2 / est.dof as f64);
    let mut inconsistent = false;
    if let Some(c) = chi2_dof {
        if dist::chi2_upper_p(est.chi2, est.dof as f64) < consistency_alpha {
            inconsistent = true;
            std_error = std_error.iter().map(|v| v * c.sqrt()).collect();
            covariance = covariance
                .iter()
                .map(|r| r.iter().map(|v| v * c).collect())
                .collect();
        }
    }
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    Verdict {
        covariance: covariance
            .iter()
            .map(|r| r.iter().map(|v| finite(*v)).collect())
            .collect(),
        std_error: std_error.into_iter().map(finite).collect(),
        chi2_dof,
        inconsistent,
        noise_dominated: significance(uncertainty) > noise_alpha,
        unverifiable: est.dof == 0,
    }
}
