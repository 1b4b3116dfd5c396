//! An oscillation that a window still holds, fitted so that the window's mean can be taken
//! about it.
//!
//! A run stopped while a start-up oscillation still decays, or one whose oscillation never
//! decays (a limit cycle the steady solver does not damp), holds a sinusoid in its window.
//! Batch means then see batches shorter than a period as correlated, and the standard error
//! falls back on the effective sample size, which for a sinusoid is about `n pi / P`
//! samples: for periods of 20 to 60 iterations in a window of 400 the value's uncertainty is
//! 5 to 15 times its real error (the mean of a sinusoid over whole periods is exact; what is
//! left is the part of one period at the window's end). Fitting the oscillation
//! `e^(-(x - x0) / tau) (a cos w (x - x0) + b sin w (x - x0))` with the mean, and taking the
//! mean of what is left, gives the value with the uncertainty of that fit.

use super::uncertainty::{effective_samples, standard_error_of_mean};

/// A damped (or undamped) sinusoid fitted through a window that starts at `x0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Oscillation {
    /// Angular frequency, radians per index unit (iteration or second).
    pub omega: f64,
    /// Decay time constant, index units; infinite when the oscillation does not decay.
    pub tau: f64,
    /// Cosine amplitude at the window's start, N or N m.
    pub cos_amplitude: f64,
    /// Sine amplitude at the window's start, N or N m.
    pub sin_amplitude: f64,
    /// The window's first index value.
    pub x0: f64,
    /// Standard uncertainty of the oscillation's mean over the window that the fitted
    /// amplitudes leave, N or N m (from their covariance, residuals' autocorrelation
    /// included).
    pub mean_uncertainty: f64,
    /// Fraction of the window's variance the oscillation explains.
    pub explained: f64,
}

impl Oscillation {
    /// The oscillation's value at `x`.
    pub fn value(&self, x: f64) -> f64 {
        let t = x - self.x0;
        let env = if self.tau.is_finite() {
            (-t / self.tau).exp()
        } else {
            1.0
        };
        env * (self.cos_amplitude * (self.omega * t).cos()
            + self.sin_amplitude * (self.omega * t).sin())
    }
}

/// The least squares of `y` on `[1, e cos, e sin]` for one frequency and decay: the
/// coefficients, the residual sum of squares and `(X'X)^-1`.
struct Fit {
    coef: [f64; 3],
    sse: f64,
    inv: [[f64; 3]; 3],
}

/// The columns `e cos w t`, `e sin w t` at the window's samples. Evenly spaced samples (the
/// usual case) are rotated and damped by one complex factor per step instead of a sine, a
/// cosine and an exponential per sample (the rounding this accumulates over 10^6 steps is
/// about 1e-10).
fn columns(xs: &[f64], omega: f64, tau: f64) -> (Vec<f64>, Vec<f64>) {
    let x0 = xs[0];
    let rate = if tau.is_finite() { 1.0 / tau } else { 0.0 };
    let n = xs.len();
    let dx = if n > 1 {
        (xs[n - 1] - x0) / (n - 1) as f64
    } else {
        0.0
    };
    let even = xs
        .iter()
        .enumerate()
        .all(|(k, &x)| (x - x0 - k as f64 * dx).abs() <= 1e-9 * dx.abs().max(1.0));
    if even {
        let damp = (-dx * rate).exp();
        let (sd, cd) = (omega * dx).sin_cos();
        let (mut c, mut s) = (1.0, 0.0);
        let mut out = (Vec::with_capacity(n), Vec::with_capacity(n));
        for _ in 0..n {
            out.0.push(c);
            out.1.push(s);
            (c, s) = (damp * (c * cd - s * sd), damp * (s * cd + c * sd));
        }
        return out;
    }
    xs.iter()
        .map(|&x| {
            let t = x - x0;
            let env = (-t * rate).exp();
            let (s, c) = (omega * t).sin_cos();
            (env * c, env * s)
        })
        .unzip()
}

fn fit_at(xs: &[f64], ys: &[f64], omega: f64, tau: f64) -> Option<Fit> {
    let (c, s) = columns(xs, omega, tau);
    let n = ys.len() as f64;
    let cols = [&c[..], &s[..]];
    // Normal equations of [1, c, s].
    let mut a = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    a[0][0] = n;
    for (k, &y) in ys.iter().enumerate() {
        let row = [1.0, c[k], s[k]];
        for i in 0..3 {
            r[i] += row[i] * y;
            for j in i..3 {
                if i > 0 || j > 0 {
                    a[i][j] += row[i] * row[j];
                }
            }
        }
    }
    (a[1][0], a[2][0], a[2][1]) = (a[0][1], a[0][2], a[1][2]);
    let inv = hydrosim::numerics::invert_symmetric3(a)?;
    let coef: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| inv[i][j] * r[j]).sum());
    let sse = ys
        .iter()
        .enumerate()
        .map(|(k, &y)| {
            let e = y - coef[0] - coef[1] * cols[0][k] - coef[2] * cols[1][k];
            e * e
        })
        .sum();
    Some(Fit { coef, sse, inv })
}

/// The period suggested by the window's crossings of a band of half a standard deviation
/// about its mean (index units); `None` with fewer than four crossings (two periods).
fn crossing_period(xs: &[f64], ys: &[f64], mean: f64, std: f64) -> Option<f64> {
    let band = 0.5 * std;
    let mut state = 0i8;
    let mut first = None;
    let mut last = 0.0;
    let mut count = 0usize;
    for (&x, &y) in xs.iter().zip(ys) {
        let now = if y - mean > band {
            1
        } else if y - mean < -band {
            -1
        } else {
            continue;
        };
        if now != state {
            if state != 0 {
                count += 1;
                first.get_or_insert(x);
                last = x;
            }
            state = now;
        }
    }
    let first = first?;
    (count >= 4 && last > first).then(|| 2.0 * (last - first) / (count - 1) as f64)
}

/// The oscillation in the window `(xs, ys)` (sorted by `xs`), when there is one: at least
/// two periods by the band crossings, of at least 4 samples each, and a fit that explains at
/// least half the window's variance and is significant against the constant at 0.1 % over
/// the frequencies a search could have found (`n / 2`): the F statistic of the two added
/// amplitudes, with the residuals' sum of squares inflated by their autocorrelation
/// (`n / n_eff`), beyond `ln(500 n)` (`P(F_2,inf > f) = e^-f`). The frequency is refined
/// around the crossings' by golden-section search, and the decay time over a geometric grid
/// from a third of the window to 30 windows, and none.
pub fn oscillation_fit(xs: &[f64], ys: &[f64]) -> Option<Oscillation> {
    let n = ys.len().min(xs.len());
    if n < 40 {
        return None;
    }
    let (xs, ys) = (&xs[..n], &ys[..n]);
    let nf = n as f64;
    let mean = ys.iter().sum::<f64>() / nf;
    let sse0: f64 = ys.iter().map(|y| (y - mean) * (y - mean)).sum();
    if sse0.is_nan() || sse0 <= 0.0 {
        return None;
    }
    let std = (sse0 / (nf - 1.0)).sqrt();
    let span = xs[n - 1] - xs[0];
    let period = crossing_period(xs, ys, mean, std)?;
    let step = span / (nf - 1.0);
    if period.is_nan() || period < 4.0 * step || span.is_nan() || span <= 0.0 {
        return None;
    }
    let w0 = std::f64::consts::TAU / period;
    let sse_at = |w: f64, tau: f64| fit_at(xs, ys, w, tau).map_or(f64::INFINITY, |f| f.sse);
    let mut tau = f64::INFINITY;
    let mut omega = hydrosim::numerics::golden_section(w0 / 1.3, w0 * 1.3, &mut |w| sse_at(w, tau));
    let mut best = sse_at(omega, tau);
    for k in 0..16 {
        let t = span / 3.0 * 90f64.powf(k as f64 / 15.0);
        let e = sse_at(omega, t);
        if e < best {
            (best, tau) = (e, t);
        }
    }
    if tau.is_finite() {
        let l = hydrosim::numerics::golden_section(tau.ln() - 0.3, tau.ln() + 0.3, &mut |l| {
            sse_at(omega, l.exp())
        });
        tau = l.exp();
    }
    omega = hydrosim::numerics::golden_section(omega / 1.1, omega * 1.1, &mut |w| sse_at(w, tau));
    let fit = fit_at(xs, ys, omega, tau)?;
    let explained = 1.0 - fit.sse / sse0;
    if explained.is_nan() || explained < 0.5 {
        return None;
    }
    let (c, s) = columns(xs, omega, tau);
    let resid: Vec<f64> = (0..n)
        .map(|k| ys[k] - fit.coef[0] - fit.coef[1] * c[k] - fit.coef[2] * s[k])
        .collect();
    let inflate = if fit.sse > 0.0 {
        nf / effective_samples(&resid)
    } else {
        1.0
    };
    let s2 = fit.sse / (nf - 5.0) * inflate;
    let f = if s2 > 0.0 {
        (sse0 - fit.sse) / 2.0 / s2
    } else {
        f64::INFINITY
    };
    if f.is_nan() || f <= (500.0 * nf).ln() {
        return None;
    }
    // The oscillation's mean over the window, g . (a, b), and its variance g' C g.
    let g = [c.iter().sum::<f64>() / nf, s.iter().sum::<f64>() / nf];
    let var: f64 = (0..2)
        .flat_map(|i| (0..2).map(move |j| (i, j)))
        .map(|(i, j)| g[i] * g[j] * fit.inv[i + 1][j + 1] * s2)
        .sum();
    Some(Oscillation {
        omega,
        tau,
        cos_amplitude: fit.coef[1],
        sin_amplitude: fit.coef[2],
        x0: xs[0],
        mean_uncertainty: var.max(0.0).sqrt(),
        explained,
    })
}

/// The window without its oscillation, and the standard error of that window's mean
/// (batch means of what is left, the fitted amplitudes' part in quadrature).
pub fn without_oscillation(xs: &[f64], ys: &[f64], osc: &Oscillation) -> (Vec<f64>, f64) {
    let rest: Vec<f64> = xs.iter().zip(ys).map(|(&x, &y)| y - osc.value(x)).collect();
    let nf = rest.len() as f64;
    let mean = rest.iter().sum::<f64>() / nf;
    let sd =
        (rest.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (nf - 1.0).max(1.0)).sqrt();
    let se = standard_error_of_mean(&rest, sd).hypot(osc.mean_uncertainty);
    (rest, se)
}

#[cfg(test)]
mod tests {
    use super::super::uncertainty::normals;
    use super::*;

    /// 200 decaying oscillations (periods 20 to 60, random phase) in white noise: the mean
    /// without the oscillation is within its uncertainty as often as a normal error is
    /// (rms of error / uncertainty 0.92; 0.8 to 1.25 allowed), and that uncertainty is far below (about 150 times) the batch
    /// means' of the raw window.
    #[test]
    fn decaying_oscillations_are_found_and_their_means_calibrated() {
        let n = 400;
        let x: Vec<f64> = (401..=800).map(f64::from).collect();
        let (mut z2, mut found, mut gain) = (0.0, 0, 0.0);
        for seed in 1..=200u64 {
            let e = normals(seed, n + 2);
            let period = 20.0 + 40.0 * (0.5 + 0.5 * e[n]).clamp(0.0, 1.0);
            let phase = 3.0 * e[n + 1];
            let y: Vec<f64> = x
                .iter()
                .zip(&e)
                .map(|(&k, &r)| {
                    let grow = (5f64.ln() * (800.0 - k) / 800.0).exp();
                    10.0 + 0.1 * grow * (std::f64::consts::TAU * k / period + phase).sin()
                        + 0.002 * r
                })
                .collect();
            let Some(osc) = oscillation_fit(&x, &y) else {
                continue;
            };
            found += 1;
            let (rest, se) = without_oscillation(&x, &y, &osc);
            let mean = rest.iter().sum::<f64>() / n as f64;
            z2 += ((mean - 10.0) / se).powi(2);

            let m = y.iter().sum::<f64>() / n as f64;
            let sd = (y.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
            gain += standard_error_of_mean(&y, sd) / se;
        }
        assert_eq!(found, 200);
        let rms = (z2 / found as f64).sqrt();
        assert!(rms > 0.8 && rms < 1.25, "rms z {rms}");
        assert!(gain / found as f64 > 5.0, "{}", gain / found as f64);
    }

    /// White noise and red noise (AR(1), phi 0.9) hold no oscillation: none is found in
    /// more than 2 of 200 windows of each.
    #[test]
    fn noise_is_not_an_oscillation() {
        let n = 400;
        let x: Vec<f64> = (1..=n).map(|k| k as f64).collect();
        for phi in [0.0, 0.9] {
            let mut found = 0;
            for seed in 0..200u64 {
                let e = normals(1000 + seed, n);
                let mut y = vec![0.0; n];
                for k in 0..n {
                    y[k] = e[k] + if k > 0 { phi * y[k - 1] } else { 0.0 };
                }
                found += usize::from(oscillation_fit(&x, &y).is_some());
            }
            assert!(found <= 2, "phi {phi}: {found} of 200");
        }
    }

    /// A persistent oscillation of 2.4 periods in the window: the mean about it is exact to
    /// its uncertainty, where the raw window mean is off by several of the raw standard errors.
    #[test]
    fn a_slow_persistent_oscillation_leaves_its_mean() {
        let n = 400;
        let x: Vec<f64> = (1..=n).map(|k| k as f64).collect();
        let e = normals(7, n);
        let y: Vec<f64> = x
            .iter()
            .zip(&e)
            .map(|(&k, &r)| 5.0 + 0.2 * (std::f64::consts::TAU * k / 167.0 + 0.4).sin() + 1e-3 * r)
            .collect();
        let osc = oscillation_fit(&x, &y).expect("an oscillation");
        assert!(
            (std::f64::consts::TAU / osc.omega - 167.0).abs() < 1.0,
            "{osc:?}"
        );
        let (rest, se) = without_oscillation(&x, &y, &osc);
        let mean = rest.iter().sum::<f64>() / n as f64;
        assert!((mean - 5.0).abs() < 3.0 * se, "{mean} {se}");
        assert!(se < 1e-3, "{se}");
    }
}
