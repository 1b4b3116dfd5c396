//! Converged values: the mean over a trailing window of a history, with diagnostics.
//!
//! For a history `(x_k, y_k)` sorted by `x` (iteration), the window is the last
//! `max(ceil(fraction * n), min_samples)` samples (all of them when the history is shorter).
//! Diagnostics: mean, sample standard deviation, half-range `(max - min) / 2`, and the drift
//! `slope * (x_last - x_first)` of the least-squares line through the window. A run is
//! converged when, for every component, half-range and |drift| are below the tolerance times
//! the run's scale (see [`super::config::ConvergenceConfig`]).

/// Window statistics of one component. Values in the component's unit (N or N m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WindowStats {
    /// Mean over the window: the converged value.
    pub mean: f64,
    /// Sample standard deviation over the window (0 for one sample).
    pub std: f64,
    /// Half of the range over the window.
    pub half_range: f64,
    /// Change across the window along the least-squares trend line.
    pub drift: f64,
    /// Samples in the window.
    pub n: usize,
}

/// Statistics of the trailing window of `y` (indexed by `x`, sorted ascending).
/// Returns `None` for an empty history.
pub fn window_stats(
    x: &[f64],
    y: &[f64],
    fraction: f64,
    min_samples: usize,
) -> Option<WindowStats> {
    let n_all = y.len().min(x.len());
    if n_all == 0 {
        return None;
    }
    let want = ((fraction * n_all as f64).ceil() as usize).max(min_samples);
    let n = want.min(n_all);
    let xs = &x[n_all - n..n_all];
    let ys = &y[n_all - n..n_all];
    let nf = n as f64;
    let mean = ys.iter().sum::<f64>() / nf;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut ss = 0.0;
    for &v in ys {
        lo = lo.min(v);
        hi = hi.max(v);
        ss += (v - mean) * (v - mean);
    }
    let std = if n > 1 { (ss / (nf - 1.0)).sqrt() } else { 0.0 };
    let xm = xs.iter().sum::<f64>() / nf;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (&a, &b) in xs.iter().zip(ys) {
        sxy += (a - xm) * (b - mean);
        sxx += (a - xm) * (a - xm);
    }
    let drift = if sxx > 0.0 {
        sxy / sxx * (xs[n - 1] - xs[0])
    } else {
        0.0
    };
    Some(WindowStats {
        mean,
        std,
        half_range: 0.5 * (hi - lo),
        drift,
        n,
    })
}

#[cfg(test)]
mod tests {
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
    }
}
