//! Monotone piecewise-cubic Hermite interpolation of offsets (Fritsch and Carlson 1980, with
//! the weighted harmonic-mean slopes of Fritsch and Butland 1984 and the shape-preserving
//! three-point end slopes, as Moler's `pchip`): between stations the curve is a cubic, it
//! passes through every offset, and it never overshoots: where the offsets are monotone so
//! is the curve, and a local extremum of the offsets is a flat point of it.

/// The slope at station `k` of the offsets `(x, y)` (x strictly increasing, at least two).
pub fn slope(x: &[f64], y: &[f64], k: usize) -> f64 {
    let n = x.len();
    let h = |i: usize| x[i + 1] - x[i];
    let delta = |i: usize| (y[i + 1] - y[i]) / h(i);
    if n == 2 {
        return delta(0);
    }
    if k == 0 || k == n - 1 {
        // Three-point end slope, kept to the sign of the end interval and within 3 times it.
        let (i0, i1) = if k == 0 { (0, 1) } else { (n - 2, n - 3) };
        let (h0, h1) = (h(i0), h(i1));
        let (d0, d1) = (delta(i0), delta(i1));
        let d = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if d.signum() != d0.signum() || d0 == 0.0 {
            0.0
        } else if d0.signum() != d1.signum() && d.abs() > 3.0 * d0.abs() {
            3.0 * d0
        } else {
            d
        }
    } else {
        let (d0, d1) = (delta(k - 1), delta(k));
        if d0 == 0.0 || d1 == 0.0 || d0.signum() != d1.signum() {
            return 0.0;
        }
        let (h0, h1) = (h(k - 1), h(k));
        let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
        (w1 + w2) / (w1 / d0 + w2 / d1)
    }
}

/// The interval `k` (`x[k] <= t <= x[k+1]`) that holds `t`, clamped to the ends.
pub fn interval(x: &[f64], t: f64) -> usize {
    x.partition_point(|&v| v <= t).clamp(1, x.len() - 1) - 1
}

/// The interpolated value at `t` (clamped to the offsets' span).
pub fn eval(x: &[f64], y: &[f64], t: f64) -> f64 {
    let k = interval(x, t);
    hermite(x, y, k, (slope(x, y, k), slope(x, y, k + 1)), t)
}

/// The slope at every station ([`slope`]), for [`eval_with_slopes`].
pub fn slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    (0..x.len()).map(|k| slope(x, y, k)).collect()
}

/// [`eval`] with the stations' slopes `d` computed once ([`slopes`]): the same value, bit
/// for bit, without recomputing two slopes at every call.
#[inline]
pub fn eval_with_slopes(x: &[f64], y: &[f64], d: &[f64], t: f64) -> f64 {
    let k = interval(x, t);
    hermite(x, y, k, (d[k], d[k + 1]), t)
}

/// The cubic of interval `k` with end slopes `(d0, d1)` at `t`.
#[inline]
fn hermite(x: &[f64], y: &[f64], k: usize, (d0, d1): (f64, f64), t: f64) -> f64 {
    let h = x[k + 1] - x[k];
    let s = ((t - x[k]) / h).clamp(0.0, 1.0);
    let (s2, s3) = (s * s, s * s * s);
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    h00 * y[k] + h10 * h * d0 + h01 * y[k + 1] + h11 * h * d1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_the_offsets_and_reproduces_a_line_and_a_constant() {
        let x = [0.0, 0.5, 1.5, 2.0, 3.5];
        let line: Vec<f64> = x.iter().map(|v| 0.2 + 0.7 * v).collect();
        for t in [0.0, 0.3, 0.5, 1.1, 2.0, 3.2, 3.5] {
            assert!(
                (eval(&x, &line, t) - (0.2 + 0.7 * t)).abs() < 1e-14,
                "t {t}"
            );
            assert_eq!(eval(&x, &[0.07; 5], t), 0.07);
        }
        let y = [0.0, 0.3, 0.35, 0.2, 0.0];
        for (k, &xk) in x.iter().enumerate() {
            assert!((eval(&x, &y, xk) - y[k]).abs() < 1e-15);
        }
    }

    #[test]
    fn never_overshoots_the_offsets() {
        // A nose that rises steeply and then flattens: a plain cubic spline overshoots the
        // flat part; the monotone one stays within each interval's offsets.
        let x = [0.0, 0.05, 0.1, 0.3, 0.6, 1.0];
        let y: [f64; 6] = [0.0, 0.05, 0.068, 0.069, 0.069, 0.069];
        for k in 0..x.len() - 1 {
            let (lo, hi) = (y[k].min(y[k + 1]), y[k].max(y[k + 1]));
            for j in 0..=100 {
                let t = x[k] + (x[k + 1] - x[k]) * j as f64 / 100.0;
                let v = eval(&x, &y, t);
                assert!(
                    v >= lo - 1e-15 && v <= hi + 1e-15,
                    "t {t}: {v} outside {lo}..{hi}"
                );
            }
        }
    }
}
