//! What is left of a start-up transient in a window: the least-squares trend, an
//! exponential decay fitted to the window, and the residual transient they imply.

use super::uncertainty::effective_samples;

/// The least-squares trend of `(xs, ys)`: the change across it along the trend line, and
/// the slope's t statistic with its standard error from the residuals, inflated by their
/// autocorrelation (`n / n_eff`); t is 0 when it cannot be computed.
pub fn trend(xs: &[f64], ys: &[f64]) -> (f64, f64) {
    let n = ys.len().min(xs.len());
    if n < 2 {
        return (0.0, 0.0);
    }
    let nf = n as f64;
    let mean = ys[..n].iter().sum::<f64>() / nf;
    let xm = xs[..n].iter().sum::<f64>() / nf;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (&a, &b) in xs.iter().zip(ys) {
        sxy += (a - xm) * (b - mean);
        sxx += (a - xm) * (a - xm);
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let drift = slope * (xs[n - 1] - xs[0]);
    if n < 3 || sxx <= 0.0 {
        return (drift, 0.0);
    }
    let resid: Vec<f64> = xs
        .iter()
        .zip(ys)
        .map(|(&a, &b)| b - mean - slope * (a - xm))
        .collect();
    let s2 = resid.iter().map(|r| r * r).sum::<f64>() / (nf - 2.0);
    // Three points (a force report's prints) leave one residual degree of freedom: no
    // autocorrelation can be estimated, and prints on a line give a large t.
    let inflate = if n > 3 {
        nf / effective_samples(&resid)
    } else {
        1.0
    };
    let se_slope = (s2 * inflate / sxx).sqrt();
    let t = if se_slope > 0.0 {
        slope / se_slope
    } else if slope != 0.0 {
        f64::INFINITY * slope.signum()
    } else {
        0.0
    };
    (drift, t)
}

/// What is left of a start-up transient in the mean of a window, as a standard uncertainty.
///
/// A decaying transient `c + A e^(-(x - x0) / tau)` is fitted to the window by least
/// squares (for each `tau` on a geometric grid from a fiftieth of the window to three
/// windows, `c` and `A` are linear). When the decay explains significantly more than a
/// constant (F test of one added term at 0.1 %, its residual sum of squares inflated by the
/// residuals' autocorrelation `n / n_eff`), the transient part is at least the distance of
/// the window mean from the fitted asymptote, `|mean - c|`. It is also at least half the
/// change of the mean between the window's halves, `|m2 - m1| / 2` (the distance of the
/// window mean from its second half's mean): MSER admits the tail of a transient up to about
/// half a sample's standard deviation, too little to be fitted but enough to bias the mean
/// by one or two standard errors, and this bound covers it (for pure noise it adds about one
/// standard error: the uncertainty is conservative by up to sqrt(2)).
pub fn residual_transient(xs: &[f64], ys: &[f64], mean: f64) -> f64 {
    let n = ys.len().min(xs.len());
    let avg = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let half = n / 2;
    let halves = if half < 2 {
        0.0
    } else {
        0.5 * (avg(&ys[half..n]) - avg(&ys[..half])).abs()
    };
    match decay_fit(&xs[..n], &ys[..n], mean) {
        Some(d) => (mean - d.asymptote).abs().max(halves),
        None => halves,
    }
}

/// A significant exponential decay `asymptote + amplitude e^(-(x - x0) / tau)` through a
/// window that starts at `x0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decay {
    /// The value the history decays to, N or N m.
    pub asymptote: f64,
    /// The transient at the window's start, N or N m.
    pub amplitude: f64,
    /// Time constant, in the history's index unit (iterations).
    pub tau: f64,
}

/// The best exponential decay through the window, when it is significant (see
/// [`residual_transient`]).
pub fn decay_fit(xs: &[f64], ys: &[f64], mean: f64) -> Option<Decay> {
    let n = ys.len();
    if n < 10 {
        return None;
    }
    let x0 = xs[0];
    let span = xs[n - 1] - x0;
    if span <= 0.0 {
        return None;
    }
    let sse_const: f64 = ys.iter().map(|v| (v - mean) * (v - mean)).sum();
    if sse_const <= 0.0 {
        return None;
    }
    let mut best: Option<(f64, f64, f64)> = None; // (sse, c, tau)
    const STEPS: usize = 40;
    // Evenly spaced samples (the usual case) let e^(-(x - x0) / tau) be built by repeated
    // multiplication instead of one exponential per sample.
    let dx = xs[1] - x0;
    let even = xs
        .windows(2)
        .all(|w| ((w[1] - w[0]) - dx).abs() <= 1e-9 * dx.abs().max(1.0));
    let decay = |tau: f64| -> Vec<f64> {
        if even {
            let r = (-dx / tau).exp();
            let mut v = 1.0;
            (0..n)
                .map(|_| {
                    let e = v;
                    v *= r;
                    e
                })
                .collect()
        } else {
            xs.iter().map(|&x| (-(x - x0) / tau).exp()).collect()
        }
    };
    for k in 0..STEPS {
        let tau = span / 50.0 * (150.0f64).powf(k as f64 / (STEPS - 1) as f64);
        // Least squares on [1, e]: centred normal equations.
        let e = decay(tau);
        let em = e.iter().sum::<f64>() / n as f64;
        let (mut see, mut sey) = (0.0, 0.0);
        for (ek, yk) in e.iter().zip(ys) {
            see += (ek - em) * (ek - em);
            sey += (ek - em) * (yk - mean);
        }
        if see <= 0.0 {
            continue;
        }
        let a = sey / see;
        let c = mean - a * em;
        let sse = (sse_const - a * sey).max(0.0);
        if best.is_none_or(|b| sse < b.0) {
            best = Some((sse, c, tau));
        }
    }
    let (sse, c, tau) = best?;
    // Residuals of the decay fit, for their autocorrelation.
    let e = decay(tau);
    let em = e.iter().sum::<f64>() / n as f64;
    let a = (mean - c) / em;
    let decay = Decay {
        asymptote: c,
        amplitude: a,
        tau,
    };
    if sse <= 0.0 {
        return Some(decay);
    }
    let r: Vec<f64> = e.iter().zip(ys).map(|(ek, y)| y - c - a * ek).collect();
    let dof = n as f64 - 3.0;
    let inflate = n as f64 / effective_samples(&r);
    let f = (sse_const - sse) / (sse / dof * inflate);
    // F(1, large) upper 0.1 % point.
    (f > 10.83).then_some(decay)
}
