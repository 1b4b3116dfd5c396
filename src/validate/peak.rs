//! The peak of a result sampled at the draws' output rate, between its rows.

/// The deepest depth of CO over `rows`, m: the largest row refined by the cubic Hermite
/// interpolant of depth and vertical speed on the intervals beside it (rows are at
/// the draws' output rate (2 Hz): the largest row alone misses a peak between rows by up to
/// `w dt / 2`, `w` the vertical speed, which would add noise of its own to the spread).
pub fn deepest(rows: &[hydrosim::sim::Row]) -> f64 {
    let t: Vec<f64> = rows.iter().map(|r| r.t).collect();
    let y: Vec<f64> = rows.iter().map(|r| r.state.position_m[2]).collect();
    let dy: Vec<f64> = rows.iter().map(vertical_speed).collect();
    peak_of(&t, &y, &dy)
}

/// The largest value of a smooth function known at times `t` with its values `y` and
/// derivatives `dy`: the largest sample refined by the cubic Hermite interpolant on the
/// intervals beside it.
pub fn peak_of(t: &[f64], y: &[f64], dy: &[f64]) -> f64 {
    let Some(i) = (0..y.len()).max_by(|&a, &b| y[a].total_cmp(&y[b])) else {
        return f64::NEG_INFINITY;
    };
    let mut best = y[i];
    for j in i.saturating_sub(1)..=i {
        if j + 1 >= y.len() {
            continue;
        }
        let h = t[j + 1] - t[j];
        if h.is_nan() || h <= 0.0 {
            continue;
        }
        let (y0, y1, m0, m1) = (y[j], y[j + 1], dy[j] * h, dy[j + 1] * h);
        // p(s) = y0 + m0 s + c2 s^2 + c3 s^3 on s in 0..1.
        let c2 = 3.0 * (y1 - y0) - 2.0 * m0 - m1;
        let c3 = 2.0 * (y0 - y1) + m0 + m1;
        let p = |s: f64| y0 + s * (m0 + s * (c2 + s * c3));
        // p'(s) = m0 + 2 c2 s + 3 c3 s^2 = 0.
        let (a, b, c) = (3.0 * c3, 2.0 * c2, m0);
        let roots: Vec<f64> = if a.abs() < 1e-300 {
            if b != 0.0 {
                vec![-c / b]
            } else {
                vec![]
            }
        } else {
            let d = b * b - 4.0 * a * c;
            if d < 0.0 {
                vec![]
            } else {
                vec![(-b + d.sqrt()) / (2.0 * a), (-b - d.sqrt()) / (2.0 * a)]
            }
        };
        for s in roots.into_iter().filter(|s| (0.0..=1.0).contains(s)) {
            best = best.max(p(s));
        }
    }
    best
}

/// Vertical speed of CO in the world frame (positive down), m/s.
pub fn vertical_speed(r: &hydrosim::sim::Row) -> f64 {
    let row = hydrosim::dynamics::rotation(&r.state.attitude)[2];
    let v = &r.state.velocity;
    row[0] * v[0] + row[1] * v[1] + row[2] * v[2]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_peak_between_rows_is_found_by_its_hermite_cubic() {
        // y = 9.4 - 0.01 (t - 3.3)^2 sampled every 0.5 s with its derivative: the largest row
        // is 9.4 - 0.0004, the cubic through values and slopes is exact for a parabola.
        let t: Vec<f64> = (0..20).map(|k| 0.5 * k as f64).collect();
        let y: Vec<f64> = t.iter().map(|t| 9.4 - 0.01 * (t - 3.3).powi(2)).collect();
        let dy: Vec<f64> = t.iter().map(|t| -0.02 * (t - 3.3)).collect();
        assert!((peak_of(&t, &y, &dy) - 9.4).abs() < 1e-12);
        // A fast reversal (y = -|t - 3.3| rounded over 0.2 s, peak 0): at most half the
        // largest row's error (0.124; the cubic's is 0.046), never above the peak.
        let f = |t: f64| -((t - 3.3).powi(2) + 0.01).sqrt() + 0.1;
        let df = |t: f64| -(t - 3.3) / ((t - 3.3).powi(2) + 0.01).sqrt();
        let (y, dy): (Vec<f64>, Vec<f64>) = t.iter().map(|&t| (f(t), df(t))).unzip();
        let largest = y.iter().copied().fold(f64::MIN, f64::max);
        let p = peak_of(&t, &y, &dy);
        assert!(p.abs() < 0.5 * largest.abs() && p <= 0.0, "{p} {largest}");
        // At an end: the largest value itself.
        assert_eq!(peak_of(&[0.0, 1.0], &[2.0, 1.0], &[-1.0, -1.0]), 2.0);
        assert_eq!(peak_of(&[], &[], &[]), f64::NEG_INFINITY);
    }
}
