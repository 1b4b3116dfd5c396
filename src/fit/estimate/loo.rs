//! Leave-one-out fits by the hat matrix and the outlier rejection every fit shares.
//!
//! Deleting point `k` deletes row `k` of the augmented system `Z theta = b` (see the module
//! above), so with `G = (Z'Z)^-1`, `g = G z_k`, the leverage `h = z_k' g` and the augmented
//! residual `e_k`: `theta_(-k) = theta - g e_k / (1 - h)`, `G_(-k) = G + g g' / (1 - h)` and
//! the residual sum of squares drops by `e_k^2 / (1 - h)`. The points' covariance is held at
//! the fit of all the active points (a refit per candidate would cost n factorisations).
//!
//! The candidate is the point whose removal leaves the best fit of the others (with a known
//! noise model the smallest chi-square of the others, since an outlier among them would make
//! a clean point look off; else the largest |t|, and only where the others carry a
//! significant model). It is dropped when its deviation from their prediction, over the
//! square root of its variance, exceeds the Bonferroni critical value of Student's t and
//! when it is more than `outlier_min_deviation` of that prediction. That repeats while more
//! than `min_points` (and more than the terms plus one) points would remain, and at least 4.

use super::inference::nested_p;
use super::{dot, quadratic_form, variance_scale, Estimate};
use crate::fit_config::FitConfig;
use crate::stats as dist;

/// The fit of all the active points but one.
#[derive(Debug, Clone, PartialEq)]
pub struct LeftOut {
    /// The coefficients without the point.
    pub beta: Vec<f64>,
    /// Their `(X' V^-1 X)^-1` without the point.
    pub xtvx_inv: Vec<Vec<f64>>,
    /// `r' V^-1 r` of the other points.
    pub chi2: f64,
    /// Degrees of freedom of the other points' fit.
    pub dof: usize,
}

impl LeftOut {
    /// The prediction at the design row `x`.
    pub fn predict(&self, x: &[f64]) -> f64 {
        dot(x, &self.beta)
    }

    /// `chi2 / dof` (NaN without degrees of freedom).
    pub fn scale(&self) -> f64 {
        variance_scale(self.chi2, self.dof)
    }
}

impl Estimate {
    /// The fit of every point but `k`; `None` when the others do not identify the columns
    /// (the point's leverage is 1).
    pub fn leave_out(&self, k: usize) -> Option<LeftOut> {
        let (n, p) = (self.len(), self.terms());
        if n == 0 || k >= n || n - 1 < p {
            return None;
        }
        let q = self.zz_inv.nrows();
        let xf = |i: usize, j: usize| self.x[i][j];
        let z: Vec<f64> = (0..q).map(|j| self.cov.row(k, j, p, &xf)).collect();
        let g: Vec<f64> = (0..q)
            .map(|a| (0..q).map(|b| self.zz_inv[(a, b)] * z[b]).sum())
            .collect();
        let h: f64 = z.iter().zip(&g).map(|(a, b)| a * b).sum();
        let room = 1.0 - h;
        if room.is_nan() || room <= 1e-9 {
            return None;
        }
        let e = self.aug_resid[k];
        let rss: f64 = self.aug_resid.iter().map(|r| r * r).sum();
        Some(LeftOut {
            beta: (0..p).map(|a| self.beta[a] - g[a] * e / room).collect(),
            xtvx_inv: (0..p)
                .map(|a| {
                    (0..p)
                        .map(|b| self.zz_inv[(a, b)] + g[a] * g[b] / room)
                        .collect()
                })
                .collect(),
            chi2: (rss - e * e / room).max(0.0),
            dof: n - 1 - p,
        })
    }
}

/// A series the outlier rejection can test.
pub trait Series {
    /// Points.
    fn len(&self) -> usize;
    /// No points.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The fit of the points `active` (indices into the series), design rows in that order.
    fn fit(&self, active: &[usize]) -> Option<Estimate>;
    /// What the fit does not model at point `k`, added to the fitted value to predict the
    /// measured value (the single-axis prediction of a combined run; 0 for a set's series).
    fn offset(&self, _k: usize) -> f64 {
        0.0
    }
    /// With a known noise model, the variance of point `k`'s measured value about the
    /// prediction `total` that the fit's covariance does not already share between points
    /// (the noise model's `sigma(total)^2` plus the run's own `u^2`).
    fn own_variance(&self, k: usize, total: f64) -> f64;
}

/// A known noise model's part in the outlier test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KnownModel {
    /// Degrees of freedom the model was estimated with (the critical values').
    pub dof: usize,
    /// Points the test is repeated over (the Bonferroni family): with a known model a
    /// clean point of a near-zero term has no relative gate to hide behind, so the test is
    /// family-wise over the batch.
    pub family: usize,
}

/// A point the rejection dropped.
#[derive(Debug, Clone, PartialEq)]
pub struct Dropped {
    /// Index in the series.
    pub index: usize,
    /// Standardised deviation from the other points' prediction.
    pub t: f64,
    /// The other points' prediction of the measured value, N or N m.
    pub prediction: f64,
    /// `|deviation| / |prediction|`.
    pub rel_deviation: f64,
    /// Why, in words with the numbers.
    pub reason: String,
}

/// A deviation over the square root of its variance; infinite for a deviation of zero
/// variance, 0 for none.
pub fn standardised(deviation: f64, variance: f64) -> f64 {
    if variance > 0.0 {
        deviation / variance.sqrt()
    } else if deviation != 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// The candidate of one pass: position in `active`, `t`, deviation, prediction.
type Candidate = (usize, f64, f64, f64);

fn candidate(
    series: &impl Series,
    est: &Estimate,
    active: &[usize],
    known: Option<KnownModel>,
    cfg: &FitConfig,
) -> Option<Candidate> {
    let null = match known {
        Some(_) => None,
        None => Some(
            super::fit(
                &vec![Vec::new(); est.len()],
                &est.y,
                &est.cov,
                f64::INFINITY,
            )
            .ok()?,
        ),
    };
    let mut best: Option<(f64, Candidate)> = None;
    for (a, &k) in active.iter().enumerate() {
        let Some(left) = est.leave_out(a) else {
            continue;
        };
        let x = est.row(a);
        let fitted = left.predict(x);
        let prediction = series.offset(k) + fitted;
        let deviation = est.value(a) - fitted;
        let pv = quadratic_form(&left.xtvx_inv, x);
        let (variance, score) = match &null {
            None => (
                series.own_variance(k, prediction) + est.cov.shared_variance(a) + pv,
                Some(-left.chi2),
            ),
            Some(null) => {
                let zero = null.leave_out(a)?.chi2;
                if nested_p(zero, left.chi2, left.dof, est.terms(), false) > cfg.noise_alpha {
                    continue;
                }
                (left.scale() * (est.cov.variance(a) + pv), None)
            }
        };
        let t = standardised(deviation, variance);
        let score = score.unwrap_or(t.abs());
        if best.is_none_or(|b| score > b.0) {
            best = Some((score, (a, t, deviation, prediction)));
        }
    }
    best.map(|b| b.1)
}

/// The test of the candidate at `a` (position in the fit's points): its drop with the
/// reason when its `t` exceeds the Bonferroni critical value for a series of `n` points and
/// its deviation is more than `outlier_min_deviation` of the prediction.
fn tested_drop(
    (index, t, deviation, prediction): (usize, f64, f64, f64),
    n: usize,
    terms: usize,
    known: Option<KnownModel>,
    cfg: &FitConfig,
) -> Option<Dropped> {
    let (family, dof, what) = match known {
        Some(m) => (m.family.max(n), m.dof, "deviation / its standard deviation"),
        None => (
            n,
            n.saturating_sub(1 + terms),
            "externally studentised residual",
        ),
    };
    let crit = dist::t_critical(cfg.outlier_alpha / family as f64, dof as f64);
    let rel = if prediction != 0.0 {
        deviation.abs() / prediction.abs()
    } else {
        f64::INFINITY
    };
    if !(t.abs() > crit && rel > cfg.outlier_min_deviation) {
        return None;
    }
    Some(Dropped {
        index,
        t,
        prediction,
        rel_deviation: rel,
        reason: format!(
            "{what} {:.1} > {crit:.1} (t, {dof} dof, Bonferroni alpha {} over {family} points) and {:.1} % off the other points' prediction (> {:.1} %)",
            t.abs(),
            cfg.outlier_alpha,
            100.0 * rel,
            100.0 * cfg.outlier_min_deviation
        ),
    })
}

/// Drop outliers from `series` by repeated leave-one-out; the indices kept and the drops,
/// each with its reason. With a known noise model, when two or more points were dropped,
/// the drops are checked against masking ([`unmasked`]).
pub fn reject(
    series: &impl Series,
    cfg: &FitConfig,
    known: Option<KnownModel>,
    terms: usize,
) -> (Vec<usize>, Vec<Dropped>) {
    let mut active: Vec<usize> = (0..series.len()).collect();
    let mut dropped = Vec::new();
    while active.len() > cfg.min_points.max(terms + 1) && active.len() >= 4 {
        let n = active.len();
        let Some(est) = series.fit(&active) else {
            break;
        };
        let Some((a, t, deviation, prediction)) = candidate(series, &est, &active, known, cfg)
        else {
            break;
        };
        let Some(d) = tested_drop((active[a], t, deviation, prediction), n, terms, known, cfg)
        else {
            break;
        };
        dropped.push(d);
        active.remove(a);
    }
    if dropped.len() >= 2 && known.is_some() {
        if let Some(better) = unmasked(series, cfg, known, terms, &active) {
            return better;
        }
    }
    (active, dropped)
}

/// The most subsets [`unmasked`] fits.
const MAX_SUBSETS: usize = 2000;

/// Masking: when several points of a short series are off, the sequential test can drop
/// clean points and keep the outliers that outvote them (two outliers of five), leaving an
/// inconsistent series. Then, among every way of dropping the same number of points, the one
/// whose remaining points fit best (least chi-square under the known noise model) is taken,
/// provided they are consistent (at `consistency_alpha`) and each point it drops passes the
/// outlier test against the fit of the others; `None` when the sequential drops
/// are that choice (`current`, the points they keep), or when there are too many subsets to
/// try.
fn unmasked(
    series: &impl Series,
    cfg: &FitConfig,
    known: Option<KnownModel>,
    terms: usize,
    current: &[usize],
) -> Option<(Vec<usize>, Vec<Dropped>)> {
    let n = series.len();
    let k = n - current.len();
    // Only drops that leave an inconsistent series suggest masking: a consistent remainder
    // is kept (the least chi-square alone would favour subsets of imprecise points).
    let now = series.fit(current)?;
    if now.dof == 0 || dist::chi2_upper_p(now.chi2, now.dof as f64) >= cfg.consistency_alpha {
        return None;
    }
    let subsets = (0..k).fold(1usize, |c, i| c.saturating_mul(n - i) / (i + 1));
    if subsets > MAX_SUBSETS {
        return None;
    }
    let mut best: Option<(f64, Vec<usize>)> = None;
    let mut out = vec![0usize; k];
    combinations(n, k, 0, 0, &mut out, &mut |drop| {
        let kept: Vec<usize> = (0..n).filter(|i| !drop.contains(i)).collect();
        if let Some(est) = series.fit(&kept) {
            if best.as_ref().is_none_or(|b| est.chi2 < b.0) {
                best = Some((est.chi2, kept));
            }
        }
    });
    let (chi2, kept) = best?;
    let dof = kept.len().saturating_sub(terms);
    if kept == current || dist::chi2_upper_p(chi2, dof as f64) < cfg.consistency_alpha {
        return None;
    }
    let mut drops = Vec::new();
    for d in (0..n).filter(|i| !kept.contains(i)) {
        let mut dropped = drop_test(series, &kept, d, terms, known, cfg)?;
        dropped.reason.push_str(&format!(
            "; the best-fitting {} of the {n} points",
            kept.len()
        ));
        drops.push(dropped);
    }
    Some((kept, drops))
}

/// The outlier test of point `d` against the fit of the points `kept` (sorted, without
/// `d`): its drop when it fails, `None` when it passes or cannot be tested.
pub(super) fn drop_test(
    series: &impl Series,
    kept: &[usize],
    d: usize,
    terms: usize,
    known: Option<KnownModel>,
    cfg: &FitConfig,
) -> Option<Dropped> {
    let mut with = kept.to_vec();
    with.push(d);
    with.sort_unstable();
    let a = with.iter().position(|&i| i == d)?;
    let est = series.fit(&with)?;
    let left = est.leave_out(a)?;
    let x = est.row(a);
    let fitted = left.predict(x);
    let prediction = series.offset(d) + fitted;
    let deviation = est.value(a) - fitted;
    let variance = series.own_variance(d, prediction)
        + est.cov.shared_variance(a)
        + quadratic_form(&left.xtvx_inv, x);
    let t = standardised(deviation, variance);
    tested_drop(
        (d, t, deviation, prediction),
        series.len(),
        terms,
        known,
        cfg,
    )
}

/// Call `f` with every increasing choice of `out.len()` indices of `0..n`.
pub(super) fn combinations(
    n: usize,
    k: usize,
    from: usize,
    depth: usize,
    out: &mut Vec<usize>,
    f: &mut impl FnMut(&[usize]),
) {
    if depth == k {
        f(out);
        return;
    }
    for i in from..n {
        out[depth] = i;
        combinations(n, k, i + 1, depth + 1, out, f);
    }
}
