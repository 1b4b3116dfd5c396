//! Converged values from a force history, with their uncertainty and diagnostics.
//!
//! A steady RANS history has a start-up transient, a stationary part (noise and limit-cycle
//! oscillation, autocorrelated) and sometimes a drift. For a history `(x_k, y_k)` sorted by
//! `x` (iteration) the steady window is chosen by one of two rules
//! ([`WindowRule`], `[convergence] rule` in `batch.toml`):
//!
//! - `mser` (default): the truncation point that minimises the MSER-5 statistic (White
//!   1997; White, Cobb & Spratt 2000): the history is cut into batches of 5 samples and the
//!   start `d` minimises `sum_{j >= d} (b_j - mean)^2 / (nb - d)^2` over the batch means
//!   `b_j`, searched while at least `min_samples` samples remain; then moved past what is
//!   left of a transient that a fitted exponential decay still finds in the window;
//! - `fixed-window`: the last `max(ceil(fraction * n), min_samples)` samples.
//!
//! Over the window: the mean (the converged value), the standard error of the mean corrected
//! for autocorrelation (batch means; for short windows the effective sample size from the
//! initial positive sequence of the autocorrelation, Geyer 1992), what is left of a transient (from a fitted exponential
//! decay, and the change between the window's halves), the print precision of the file
//! (half a unit in the last printed digit, as a uniform rounding error), and a trend test
//! (least-squares slope over its standard error, autocorrelation-corrected). The standard
//! uncertainty of the value is the three uncertainty parts in quadrature.

mod oscillation;
pub mod steps;
mod transient;
mod uncertainty;

pub use oscillation::{oscillation_fit, without_oscillation, Oscillation};
use serde::{Deserialize, Serialize};
pub use transient::{decay_fit, residual_transient, trend, Decay};
pub use uncertainty::{
    digit_unit, effective_samples, print_precision, significant_digits, standard_error_of_mean,
    BATCHES, MIN_PRINT_DIGITS,
};

/// How the steady window of a history is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum WindowRule {
    /// MSER-5 truncation, at least `min_samples` samples (default). A run is used when its
    /// value's uncertainty is within the tolerance of its scale and it has no significant
    /// drift beyond the tolerance.
    #[default]
    Mser,
    /// The last `window_fraction` of the history, at least `min_samples` samples. A run is
    /// used when half-range and drift across the window are within the tolerance.
    FixedWindow,
}

/// Window statistics of one component. Values in the component's unit (N or N m).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WindowStats {
    /// Mean over the window: the converged value.
    pub mean: f64,
    /// Sample standard deviation over the window (0 for one sample).
    pub std: f64,
    /// Half of the range over the window.
    pub half_range: f64,
    /// Change along the least-squares trend line across the trend span: the window (rule
    /// `fixed-window`), or the window and at least the history's second half (rule `mser`).
    pub drift: f64,
    /// Samples in the window.
    pub n: usize,
    /// Index of the window's first sample in the history (0-based).
    pub start: usize,
    /// Effective number of independent samples in the window, `(std / se_mean)^2` (1..n).
    pub n_eff: f64,
    /// Standard error of the mean, autocorrelation-corrected (batch means, see
    /// [`standard_error_of_mean`]).
    pub se_mean: f64,
    /// What is left of a start-up transient in the mean: the distance to the asymptote of a
    /// fitted exponential decay when it is significant, and at least half the change of the
    /// mean between the window's halves (see [`residual_transient`]) and, when the window's
    /// trend is visible (|t| > 2), half the trend's change across the window.
    pub transient: f64,
    /// Print precision as a standard uncertainty: the last printed digit's unit / sqrt(12).
    pub precision: f64,
    /// Standard uncertainty of the converged value: `se_mean`, `transient` and `precision`
    /// in quadrature.
    pub uncertainty: f64,
    /// t statistic of the trend across the trend span (slope / its autocorrelation-corrected
    /// standard error); 0 when it cannot be computed.
    pub trend_t: f64,
    /// Index of the trend span's first sample in the history.
    pub span_start: usize,
}

/// MSER-5 start of the steady part of `y`: the batch-means truncation point that minimises
/// the MSER statistic, keeping at least `min_samples` samples.
pub fn mser5_start(y: &[f64], min_samples: usize) -> usize {
    const B: usize = 5;
    let n = y.len();
    let nb = n / B;
    let keep = min_samples.div_ceil(B).max(2);
    if nb <= keep {
        return n.saturating_sub(min_samples.max(1).min(n));
    }
    // Batches aligned to the end, so that the last sample is always in the window.
    let off = n - nb * B;
    let b: Vec<f64> = (0..nb)
        .map(|j| y[off + j * B..off + (j + 1) * B].iter().sum::<f64>() / B as f64)
        .collect();
    // Suffix sums of b and b^2.
    let (mut s1, mut s2) = (vec![0.0; nb + 1], vec![0.0; nb + 1]);
    for j in (0..nb).rev() {
        s1[j] = s1[j + 1] + b[j];
        s2[j] = s2[j + 1] + b[j] * b[j];
    }
    let mut best = (f64::INFINITY, 0);
    for d in 0..=nb - keep {
        let m = (nb - d) as f64;
        let sse = (s2[d] - s1[d] * s1[d] / m).max(0.0);
        let mser = sse / (m * m);
        if mser < best.0 {
            best = (mser, d);
        }
    }
    off + best.1 * B
}

/// Move a window's start past a transient it still holds: while a significant exponential
/// decay is fitted through the window, start where the fitted transient has fallen to a
/// quarter of the mean's standard error (MSER accepts the tail of a transient while it is
/// below about half a sample's standard deviation, which can bias the mean by one or two
/// standard errors). At least `min_samples` samples are kept; three rounds at most.
fn settled_start(x: &[f64], y: &[f64], mut start: usize, min_samples: usize) -> usize {
    let n = y.len().min(x.len());
    let last = n.saturating_sub(min_samples.max(2));
    for _ in 0..3 {
        let (xs, ys) = (&x[start..n], &y[start..n]);
        let mean = ys.iter().sum::<f64>() / ys.len() as f64;
        let Some(d) = decay_fit(xs, ys, mean) else {
            break;
        };
        let std = (ys.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>()
            / (ys.len() as f64 - 1.0).max(1.0))
        .sqrt();
        let se = standard_error_of_mean(ys, std);
        if se <= 0.0 || d.amplitude.abs() <= 0.25 * se {
            break;
        }
        let t_cut = d.tau * (d.amplitude.abs() / (0.25 * se)).ln();
        let target = xs[0] + t_cut;
        let next = (start + x[start..n].partition_point(|&v| v < target)).min(last);
        if next <= start {
            break;
        }
        start = next;
    }
    start
}

/// Statistics of the window of `y` (indexed by `x`, sorted ascending) chosen by `rule`,
/// within the history's last steady segment, which starts at sample `segment` (0 for a
/// history without level changes, [`steps::level_changes`]): nothing before it is looked
/// at. Returns `None` for an empty history or segment.
pub fn window_stats_by(
    x: &[f64],
    y: &[f64],
    rule: WindowRule,
    fraction: f64,
    min_samples: usize,
    segment: usize,
) -> Option<WindowStats> {
    let n_all = y.len().min(x.len());
    if segment >= n_all {
        return None;
    }
    let len = n_all - segment;
    let start = match rule {
        WindowRule::FixedWindow => {
            let want = ((fraction * len as f64).ceil() as usize).max(min_samples);
            n_all - want.min(len)
        }
        WindowRule::Mser => {
            let first = segment + mser5_start(&y[segment..n_all], min_samples);
            settled_start(x, y, first, min_samples)
        }
    };
    let (mut s, raw_trend) = stats_of(&x[start..n_all], &y[start..n_all], start);
    if rule == WindowRule::Mser {
        // A drift makes MSER pick the shortest window, across which it hardly changes: the
        // trend is judged over at least the segment's second half (the window's own trend,
        // already computed, where the span is the window and nothing was taken out of it).
        let span = start.min(segment + len / 2);
        let (drift, t) = if span == start && raw_trend {
            (s.drift, s.trend_t)
        } else {
            trend(&x[span..n_all], &y[span..n_all])
        };
        s.span_start = span;
        s.drift = drift;
        s.trend_t = t;
        // A window shorter than an oscillation that persists over the span sees a part of
        // one period: its mean is off the span's by about the amplitude, and its own spread
        // does not show it. That difference (beyond what the span's mean is itself unsure
        // of) is a part of the window mean's uncertainty.
        if span < start {
            let ys = &y[span..n_all];
            let mean = ys.iter().sum::<f64>() / ys.len() as f64;
            let sd = (ys.iter().map(|v| (v - mean).powi(2)).sum::<f64>()
                / (ys.len() - 1).max(1) as f64)
                .sqrt();
            let se_span = standard_error_of_mean(ys, sd);
            let gap = ((s.mean - mean).abs() - se_span).max(0.0);
            if gap > 0.0 {
                s.transient = s.transient.hypot(gap);
                s.uncertainty = s.uncertainty.hypot(gap);
            }
        }
    } else {
        s.span_start = start;
    }
    Some(s)
}

/// Statistics of the fixed trailing window: the last `max(ceil(fraction * n), min_samples)`
/// samples (all of them when the history is shorter).
pub fn window_stats(
    x: &[f64],
    y: &[f64],
    fraction: f64,
    min_samples: usize,
) -> Option<WindowStats> {
    window_stats_by(x, y, WindowRule::FixedWindow, fraction, min_samples, 0)
}

/// The statistics of one window `(xs, ys)` that starts at sample `start` of its history.
///
/// When the batch means see the window as correlated (their standard error more than twice
/// the white-noise value) and it holds an oscillation ([`oscillation_fit`]), the mean, its
/// standard error, the transient and the trend are those of the window without the
/// oscillation; the spread and the half-range stay the window's own.
/// Also whether the trend is that of the window as it is (no oscillation taken out).
fn stats_of(xs: &[f64], ys: &[f64], start: usize) -> (WindowStats, bool) {
    let n = ys.len();
    let nf = n as f64;
    let raw_mean = ys.iter().sum::<f64>() / nf;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut ss = 0.0;
    for &v in ys {
        lo = lo.min(v);
        hi = hi.max(v);
        ss += (v - raw_mean) * (v - raw_mean);
    }
    let std = if n > 1 { (ss / (nf - 1.0)).sqrt() } else { 0.0 };
    let mut se_mean = standard_error_of_mean(ys, std);
    let mut rest = None;
    if se_mean > 2.0 * std / nf.sqrt() {
        if let Some(osc) = oscillation_fit(xs, ys) {
            let (r, se) = without_oscillation(xs, ys, &osc);
            se_mean = se;
            rest = Some(r);
        }
    }
    let ys_steady = rest.as_deref().unwrap_or(ys);
    let mean = ys_steady.iter().sum::<f64>() / nf;
    let (drift, trend_t) = trend(xs, ys_steady);
    let n_eff = if se_mean > 0.0 {
        (std * std / (se_mean * se_mean)).clamp(1.0, nf)
    } else {
        nf
    };
    // A trend visible in the window (|t| > 2) puts its mean half the trend's change away
    // from the latest values, and at least that far from the value the run converges to.
    let visible_trend = if trend_t.abs() > 2.0 {
        0.5 * drift.abs()
    } else {
        0.0
    };
    let transient = residual_transient(xs, ys_steady, mean).max(visible_trend);
    let precision = print_precision(ys);
    let uncertainty = (se_mean * se_mean + transient * transient + precision * precision).sqrt();
    let raw = rest.is_none();
    (
        WindowStats {
            mean,
            std,
            half_range: 0.5 * (hi - lo),
            drift,
            n,
            start,
            n_eff,
            se_mean,
            transient,
            precision,
            uncertainty,
            trend_t,
            span_start: start,
        },
        raw,
    )
}

#[cfg(test)]
mod tests {
    use super::uncertainty::normals;
    use super::*;

    #[test]
    fn constant_history_has_no_spread() {
        let x: Vec<f64> = (1..=200).map(f64::from).collect();
        let y = vec![2.5; 200];
        let s = window_stats(&x, &y, 0.1, 50).unwrap();
        assert_eq!(
            (s.mean, s.std, s.half_range, s.drift, s.n),
            (2.5, 0.0, 0.0, 0.0, 50)
        );
        // 2.5 reads back with two digits, taken as printed with six: the unit is 1e-5.
        assert!((s.precision - 1e-5 / 12f64.sqrt()).abs() < 1e-18);
    }

    #[test]
    fn linear_drift_is_measured_exactly() {
        // y = 3 + 0.01 x over the last 100 of 1000 samples: drift = 0.01 * 99.
        let x: Vec<f64> = (1..=1000).map(f64::from).collect();
        let y: Vec<f64> = x.iter().map(|v| 3.0 + 0.01 * v).collect();
        let s = window_stats(&x, &y, 0.1, 50).unwrap();
        assert_eq!(s.n, 100);
        assert!((s.drift - 0.99).abs() < 1e-9);
        assert!((s.mean - (3.0 + 0.01 * 950.5)).abs() < 1e-9);
        assert!((s.half_range - 0.495).abs() < 1e-9);
        assert!(s.trend_t.is_infinite() || s.trend_t > 1e6);
    }

    #[test]
    fn print_precision_is_the_last_printed_digit() {
        assert_eq!(significant_digits(0.3308057), 7);
        assert_eq!(significant_digits(-7.221022e-06), 7);
        assert_eq!(significant_digits(250.0), 2);
        assert_eq!(significant_digits(0.0), 0);
        assert_eq!(digit_unit(0.3308057, 7), 1e-7);
        assert_eq!(digit_unit(-7.221022e-06, 7), 1e-12);
        // Seven-digit prints around 0.33: the unit is 1e-7.
        let p = print_precision(&[0.3308057, 0.3308061, 0.33081]);
        assert!((p - 1e-7 / 12f64.sqrt()).abs() < 1e-22, "{p}");
        // Full-precision prints: at the level of f64 rounding.
        assert!(print_precision(&[0.1 + 0.2, 0.7]) < 1e-16);
    }

    /// White noise: n_eff is about n. AR(1) with phi: n_eff about n (1 - phi) / (1 + phi),
    /// the closed form of the integrated autocorrelation time.
    #[test]
    fn effective_samples_match_the_closed_forms() {
        let e = normals(11, 20000);
        let white = effective_samples(&e);
        assert!((white / 20000.0 - 1.0).abs() < 0.1, "{white}");
        let phi = 0.8;
        let mut ar = vec![0.0; e.len()];
        for k in 1..e.len() {
            ar[k] = phi * ar[k - 1] + e[k];
        }
        let want = 20000.0 * (1.0 - phi) / (1.0 + phi);
        let got = effective_samples(&ar);
        assert!((got / want - 1.0).abs() < 0.2, "{got} vs {want}");
    }

    /// A series longer than the subsampling threshold: its blocks give the closed form too.
    #[test]
    fn effective_samples_of_a_long_series_come_from_its_blocks() {
        let n = 400_000;
        let e = normals(12, n);
        let phi = 0.8;
        let mut ar = vec![0.0; n];
        for k in 1..n {
            ar[k] = phi * ar[k - 1] + e[k];
        }
        let want = n as f64 * (1.0 - phi) / (1.0 + phi);
        let got = effective_samples(&ar);
        assert!((got / want - 1.0).abs() < 0.1, "{got} vs {want}");
        let white = effective_samples(&e) / n as f64;
        assert!((white - 1.0).abs() < 0.1, "{white}");
    }

    /// A transient that decays into noise: MSER-5 starts the window after it, and the
    /// window's mean is within its uncertainty of the asymptote.
    #[test]
    fn mser_cuts_the_start_up_transient() {
        let n = 2000;
        let e = normals(3, n);
        let x: Vec<f64> = (1..=n).map(|k| k as f64).collect();
        let y: Vec<f64> = (0..n)
            .map(|k| 10.0 + 5.0 * (-(k as f64) / 50.0).exp() + 0.01 * e[k])
            .collect();
        let s = window_stats_by(&x, &y, WindowRule::Mser, 0.1, 50, 0).unwrap();
        // The transient is below the noise (0.01) after about 50 ln(500) = 311 samples.
        assert!(s.start > 150 && s.start < 700, "{}", s.start);
        assert!((s.mean - 10.0).abs() < 3.0 * s.uncertainty, "{s:?}");
    }

    /// A transient that has not decayed into the noise: the window mean is biased, and the
    /// uncertainty extrapolated from the thirds' decay covers the distance to the asymptote.
    #[test]
    fn a_visible_transient_is_extrapolated_into_the_uncertainty() {
        let n = 800;
        let e = normals(5, n);
        let x: Vec<f64> = (1..=n).map(|k| k as f64).collect();
        let y: Vec<f64> = (0..n)
            .map(|k| -65.0 - 45.0 * (-(k as f64) / 60.0).exp() + 3e-4 * e[k])
            .collect();
        let s = window_stats_by(&x, &y, WindowRule::Mser, 0.1, 50, 0).unwrap();
        let err = (s.mean + 65.0).abs();
        assert!(err > 3.0 * s.se_mean, "the bias is above the noise: {s:?}");
        assert!(err < 3.0 * s.uncertainty, "{err} vs {s:?}");
    }

    /// A history that oscillates around a constant with period 31 iterations: the mean over
    /// the window is well defined, its uncertainty covers the error, and there is no trend.
    #[test]
    fn an_oscillating_history_has_a_mean_with_an_uncertainty() {
        let n = 800;
        let x: Vec<f64> = (1..=n).map(|k| k as f64).collect();
        let y: Vec<f64> = x.iter().map(|k| 3.0 + 0.04 * (k / 5.0).sin()).collect();
        let s = window_stats_by(&x, &y, WindowRule::Mser, 0.1, 50, 0).unwrap();
        assert!((s.mean - 3.0).abs() < 3.0 * s.uncertainty, "{s:?}");
        assert!(s.uncertainty < 0.005 * 3.0, "{s:?}");
        assert!(s.trend_t.abs() < 3.0, "{s:?}");
    }
}
