//! The parts of a converged value's uncertainty that do not depend on where the window
//! starts: the print precision of the file and the standard error of a mean of
//! autocorrelated samples (batch means; effective sample size for short windows).

/// Significant decimal digits of `v` as printed with the fewest digits that read back
/// exactly (`0.3308057` has 7; 250 has 2; 0 has 0).
pub fn significant_digits(v: f64) -> usize {
    if v == 0.0 || !v.is_finite() {
        return 0;
    }
    (1..=17usize)
        .find(|&d| format!("{:.*e}", d - 1, v).parse::<f64>().ok() == Some(v))
        .unwrap_or(17)
}

/// The unit of the last significant digit of `v` printed with `digits` significant digits.
pub fn digit_unit(v: f64, digits: usize) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return 0.0;
    }
    10f64.powi(v.abs().log10().floor() as i32 - digits as i32 + 1)
}

/// The fewest significant digits assumed for a print: Fluent writes report files with 7
/// (or full precision), force reports with 8 and XY files with 6 (`%g`), trimming trailing
/// zeros, so a value that reads back with fewer digits (`250`, `0.5`) was printed with
/// trailing zeros removed, not more coarsely.
pub const MIN_PRINT_DIGITS: usize = 6;

/// Print precision of a window as a standard uncertainty: the printed-digit unit at the
/// window's largest |value|, over sqrt(12), with the file's digits taken as the most seen
/// among its last (up to) 8 values and at least [`MIN_PRINT_DIGITS`].
pub fn print_precision(y: &[f64]) -> f64 {
    let last = y.iter().rev().take(8);
    let digits = last
        .clone()
        .map(|&v| significant_digits(v))
        .max()
        .unwrap_or(0)
        .max(MIN_PRINT_DIGITS);
    let big = last.fold(0.0f64, |a, v| a.max(v.abs()));
    digit_unit(big, digits) / 12f64.sqrt()
}

/// `sum a_i b_i` over sixteen interleaved partial sums (independent additions that the
/// compiler keeps in vector registers, so that a long history is not one chain of dependent
/// additions: several times faster on 10^6 samples; the rounding differs from a
/// left-to-right sum in the last bits).
pub fn dot4(a: &[f64], b: &[f64]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above.
        return unsafe { dot_avx2(a, b) };
    }
    dot_lanes(a, b)
}

/// [`dot_lanes`] compiled for AVX2 (wider registers; the same operations in the same order,
/// no fused multiply-add, so the same result bit for bit as without it).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn dot_avx2(a: &[f64], b: &[f64]) -> f64 {
    dot_lanes(a, b)
}

#[inline(always)]
fn dot_lanes(a: &[f64], b: &[f64]) -> f64 {
    const L: usize = 16;
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; L];
    let (ca, cb) = (a.chunks_exact(L), b.chunks_exact(L));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..L {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    pairwise(&acc) + tail
}

/// The sum of the sixteen partial sums, pairwise.
fn pairwise(acc: &[f64; 16]) -> f64 {
    let mut v = *acc;
    let mut w = 16;
    while w > 1 {
        w /= 2;
        for k in 0..w {
            v[k] += v[k + w];
        }
    }
    v[0]
}

/// `sum_i d_i d_(i+k)` for the lags `k` in `from..to`, over blocks of 4,096 samples (so
/// that the 16 lags read each block from the cache, not from memory).
fn lag_sums(d: &[f64], from: usize, to: usize) -> Vec<f64> {
    const BLOCK: usize = 4096;
    let n = d.len();
    let mut out = vec![0.0; to - from];
    let mut b = 0;
    while b < n {
        let end = (b + BLOCK).min(n);
        for (j, k) in (from..to).enumerate() {
            if end + k > n && b + k >= n {
                continue;
            }
            let stop = end.min(n - k);
            if stop > b {
                out[j] += dot4(&d[b..stop], &d[b + k..stop + k]);
            }
        }
        b = end;
    }
    out
}

/// Series longer than this have their autocorrelation estimated from
/// [`CORRELATION_BLOCKS`] blocks of [`CORRELATION_BLOCK`] samples spread evenly over them
/// (each lag within its block): 65,536 products per lag instead of n, with the correlation
/// time of a series of 10^6 samples known to a few per cent either way.
pub const CORRELATION_SUBSAMPLE_ABOVE: usize = 1 << 16;
/// The blocks of a long series' autocorrelation estimate.
pub const CORRELATION_BLOCKS: usize = 16;
/// Samples per block of a long series' autocorrelation estimate.
pub const CORRELATION_BLOCK: usize = 4096;

/// Effective sample size of `y` from the initial positive sequence of its autocorrelation
/// (Geyer 1992): `n / (-1 + 2 sum_m (rho_2m + rho_2m+1))`, summed while the pair sums are
/// positive (at most 200 lags), clamped to `1..n`; for a series longer than
/// [`CORRELATION_SUBSAMPLE_ABOVE`], the autocorrelation from evenly spread blocks of it.
pub fn effective_samples(y: &[f64]) -> f64 {
    let n = y.len();
    if n < 4 {
        return n as f64;
    }
    let mean = y.iter().sum::<f64>() / n as f64;
    let blocks: Vec<Vec<f64>> = if n > CORRELATION_SUBSAMPLE_ABOVE {
        let stride = (n - CORRELATION_BLOCK) / (CORRELATION_BLOCKS - 1);
        (0..CORRELATION_BLOCKS)
            .map(|b| {
                let from = b * stride;
                y[from..from + CORRELATION_BLOCK]
                    .iter()
                    .map(|v| v - mean)
                    .collect()
            })
            .collect()
    } else {
        vec![y.iter().map(|v| v - mean).collect()]
    };
    let c0: f64 = blocks.iter().map(|d| dot4(d, d)).sum();
    if c0 <= 0.0 {
        return n as f64;
    }
    let len = blocks[0].len();
    // Autocovariances a batch of lags at a time over blocks of the series that stay in the cache.
    let mut cov: Vec<f64> = Vec::new();
    let mut rho = |k: usize| -> f64 {
        while cov.len() <= k {
            // A few lags first (a white series stops there), then 16 at a time.
            let from = cov.len();
            let step = if from == 0 { 4 } else { 16 };
            let to = (from + step).min(len);
            let mut sums = vec![0.0; to - from];
            for d in &blocks {
                for (s, v) in sums.iter_mut().zip(lag_sums(d, from, to)) {
                    *s += v;
                }
            }
            cov.extend(sums);
        }
        cov[k] / c0
    };
    // At most 200 lags: past them the series is so correlated that n_eff is already at most
    // n / 400, and the sum would cost n^2.
    let max_lag = (len / 2).min(200);
    let mut tau = -1.0;
    let mut m = 0;
    while 2 * m + 1 < max_lag {
        let g = if m == 0 { 1.0 } else { rho(2 * m) } + rho(2 * m + 1);
        if g <= 0.0 {
            break;
        }
        tau += 2.0 * g;
        m += 1;
    }
    (n as f64 / tau.max(1.0 / n as f64)).clamp(1.0, n as f64)
}

/// The batch counts tried by the batch-means standard error, most first.
pub const BATCHES: [usize; 4] = [30, 20, 15, 10];

/// Standard error of the mean of an autocorrelated window `y` (sample standard deviation
/// `std`) by batch means: `std(batch means) / sqrt(b)` over `b` consecutive batches, with
/// the most batches (30, 20, 15 or 10, each of at least 3 samples) whose means are nearly
/// uncorrelated (lag-1 autocorrelation below 0.3: the batches are longer than the history's
/// correlation time and its oscillation's period), and never below the white-noise value
/// `std / sqrt(n)`; when even 10 batches are correlated, at least the value from the
/// effective sample size; windows too short for 10 batches use the effective sample size of
/// [`effective_samples`]. Batch means is used because an oscillation averages out over a
/// batch of a few periods, so that its mean's error falls as 1/n, which an effective sample
/// size from the autocorrelation overstates (about 4 times for 40-iteration periods over 400
/// iterations).
pub fn standard_error_of_mean(y: &[f64], std: f64) -> f64 {
    let n = y.len();
    let white = std / (n as f64).sqrt();
    for &b in &BATCHES {
        let len = n / b;
        if len < 3 {
            continue;
        }
        // Batches aligned to the end of the window.
        let off = n - len * b;
        let means: Vec<f64> = (0..b)
            .map(|j| y[off + j * len..off + (j + 1) * len].iter().sum::<f64>() / len as f64)
            .collect();
        let m = means.iter().sum::<f64>() / b as f64;
        let d: Vec<f64> = means.iter().map(|v| v - m).collect();
        let c0: f64 = d.iter().map(|v| v * v).sum();
        let c1: f64 = d.windows(2).map(|w| w[0] * w[1]).sum();
        let c2: f64 = d.windows(3).map(|w| w[0] * w[2]).sum();
        // An oscillation of about four batches per period passes the lag-1 test (its lag-1
        // autocorrelation is near 0) and shows as a strongly negative lag 2.
        let uncorrelated = c0 <= 0.0 || (c1 / c0 < 0.3 && c2 / c0 > -0.5);
        let var = c0 / (b - 1) as f64;
        if uncorrelated {
            return (var / b as f64).sqrt().max(white);
        }
        if b == BATCHES[BATCHES.len() - 1] {
            // Even ten batches are shorter than the correlation time (a slow oscillation,
            // a few periods in the window): neither estimate can be trusted alone, and the
            // larger is taken.
            let ess = std / effective_samples(y).sqrt();
            return (var / b as f64).sqrt().max(white).max(ess);
        }
    }
    std / effective_samples(y).sqrt()
}

/// `n` standard normals of the crate's generator (`random::Rng`, stream 0 of `seed`), for
/// the tests.
#[cfg(test)]
pub(super) fn normals(seed: u64, n: usize) -> Vec<f64> {
    let mut g = crate::random::Rng::stream(seed, 0);
    (0..n).map(|_| g.normal()).collect()
}
