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

/// `e_k = exp(-(x_k - x_0) / tau)`; for evenly spaced `x` by four interleaved products of
/// `r^4` (`r = exp(-dx / tau)`), so that the powers are not one chain of dependent
/// multiplications.
fn fill_decay(e: &mut [f64], xs: &[f64], tau: f64, even: bool) {
    let x0 = xs[0];
    if !even {
        for (ek, &x) in e.iter_mut().zip(xs) {
            *ek = (-(x - x0) / tau).exp();
        }
        return;
    }
    let r = (-(xs[1] - x0) / tau).exp();
    let r4 = r * r * r * r;
    let mut v = [1.0, r, r * r, r * r * r];
    let mut chunks = e.chunks_exact_mut(4);
    for c in chunks.by_ref() {
        c.copy_from_slice(&v);
        for x in &mut v {
            *x *= r4;
        }
    }
    for (ek, x) in chunks.into_remainder().iter_mut().zip(v) {
        *ek = x;
    }
}

/// For evenly spaced samples, `(mean e, sum (e - em)^2, sum e dy)` (`dy = y - mean`) with `e_k = r^k`,
/// `r = exp(-dx / tau)`: the first two in closed form (geometric series, by `expm1`), the
/// last in one pass of sixteen interleaved powers (`sum dy = 0`, so `sum (e - em) dy = sum e
/// dy`).
fn even_sums(n: usize, dx: f64, tau: f64, ys: &[f64], mean: f64) -> (f64, f64, f64) {
    let nf = n as f64;
    let a = -dx / tau;
    // 1 - r, 1 - r^n, 1 - r^2, 1 - r^2n without cancellation.
    let (q1, qn, q2, q2n) = (
        -a.exp_m1(),
        -(nf * a).exp_m1(),
        -(2.0 * a).exp_m1(),
        -(2.0 * nf * a).exp_m1(),
    );
    let (sum_e, sum_e2) = if q1 > 0.0 {
        (qn / q1, q2n / q2)
    } else {
        (nf, nf)
    };
    let em = sum_e / nf;
    let see = (sum_e2 - nf * em * em).max(0.0);
    // Sixteen interleaved powers r^(16 j + k), kept in vector registers.
    let r = a.exp();
    let mut v = [0.0f64; 16];
    let mut p = 1.0;
    for x in &mut v {
        *x = p;
        p *= r;
    }
    (em, see, decay_dot(v, p, ys, mean))
}

/// `sum e_k (y_k - mean)` for the powers `e` that start at `v` and step by `r16` every
/// sixteen.
fn decay_dot(v: [f64; 16], r16: f64, ys: &[f64], mean: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above.
        return unsafe { decay_dot_avx2(v, r16, ys, mean) };
    }
    decay_dot_lanes(v, r16, ys, mean)
}

/// [`decay_dot_lanes`] for AVX2: the same operations, no fused multiply-add.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn decay_dot_avx2(v: [f64; 16], r16: f64, ys: &[f64], mean: f64) -> f64 {
    decay_dot_lanes(v, r16, ys, mean)
}

#[inline(always)]
fn decay_dot_lanes(mut v: [f64; 16], r16: f64, ys: &[f64], mean: f64) -> f64 {
    let mut acc = [0.0f64; 16];
    let c = ys.chunks_exact(16);
    let rest = c.remainder();
    for d in c {
        for k in 0..16 {
            acc[k] += v[k] * (d[k] - mean);
            v[k] *= r16;
        }
    }
    let tail: f64 = rest.iter().zip(v).map(|(d, e)| (d - mean) * e).sum();
    acc.iter().sum::<f64>() + tail
}

/// `sum e` over four interleaved partial sums.
fn sum4(e: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let c = e.chunks_exact(4);
    let tail: f64 = c.remainder().iter().sum();
    for x in c {
        for k in 0..4 {
            acc[k] += x[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// `(sum (e - em)^2, sum (e - em) dy)` over four interleaved partial sums.
fn centred_sums(e: &[f64], em: f64, dy: &[f64]) -> (f64, f64) {
    let (mut see, mut sey) = ([0.0f64; 4], [0.0f64; 4]);
    let (ce, cy) = (e.chunks_exact(4), dy.chunks_exact(4));
    let (mut tee, mut tey) = (0.0, 0.0);
    for (a, b) in ce.remainder().iter().zip(cy.remainder()) {
        tee += (a - em) * (a - em);
        tey += (a - em) * b;
    }
    for (a, b) in ce.zip(cy) {
        for k in 0..4 {
            let d = a[k] - em;
            see[k] += d * d;
            sey[k] += d * b[k];
        }
    }
    (
        (see[0] + see[1]) + (see[2] + see[3]) + tee,
        (sey[0] + sey[1]) + (sey[2] + sey[3]) + tey,
    )
}

/// The most samples the decay is fitted through: a longer window is fitted through the
/// means of blocks of consecutive samples (at most this many blocks), which keeps the F
/// test's ratio for white noise (both sums of squares fall by the block length) and costs
/// 40 passes over a few thousand numbers instead of over 10^6.
pub const DECAY_MAX_SAMPLES: usize = 16_384;

/// The best exponential decay through the window, when it is significant (see
/// [`residual_transient`]); through block means where the window is longer than
/// [`DECAY_MAX_SAMPLES`], its amplitude given at the window's first sample.
pub fn decay_fit(xs: &[f64], ys: &[f64], mean: f64) -> Option<Decay> {
    let n = ys.len().min(xs.len());
    if n <= DECAY_MAX_SAMPLES {
        return decay_fit_samples(&xs[..n], &ys[..n], mean);
    }
    let b = n.div_ceil(DECAY_MAX_SAMPLES);
    // Blocks aligned to the end, all of `b` samples (so evenly spaced where the samples
    // are, and the decay's powers need no exponential each); the first `n mod b` samples
    // are left out of the fit.
    let first = n - (n / b) * b;
    let mut bx = Vec::with_capacity(n / b);
    let mut by = Vec::with_capacity(n / b);
    let avg = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    for (cx, cy) in xs[first..n]
        .chunks_exact(b)
        .zip(ys[first..n].chunks_exact(b))
    {
        bx.push(avg(cx));
        by.push(avg(cy));
    }
    let m = avg(&by);
    let d = decay_fit_samples(&bx, &by, m)?;
    Some(Decay {
        amplitude: d.amplitude * ((bx[0] - xs[0]) / d.tau).exp(),
        ..d
    })
}

/// [`decay_fit`] through every sample.
fn decay_fit_samples(xs: &[f64], ys: &[f64], mean: f64) -> Option<Decay> {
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
    // y - mean, once for every tau (only where the samples are unevenly spaced).
    let dy: Vec<f64> = if even {
        Vec::new()
    } else {
        ys.iter().map(|y| y - mean).collect()
    };
    // The decay's values, only where the samples are unevenly spaced (else in closed form).
    let mut e = if even { Vec::new() } else { vec![0.0; n] };
    for k in 0..STEPS {
        let tau = span / 50.0 * (150.0f64).powf(k as f64 / (STEPS - 1) as f64);
        // Least squares on [1, e]: centred normal equations.
        let (em, see, sey) = if even {
            even_sums(n, dx, tau, ys, mean)
        } else {
            fill_decay(&mut e, xs, tau, false);
            let em = sum4(&e) / n as f64;
            let (see, sey) = centred_sums(&e, em, &dy);
            (em, see, sey)
        };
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
    e.resize(n, 0.0);
    fill_decay(&mut e, xs, tau, even);
    let em = sum4(&e) / n as f64;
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
