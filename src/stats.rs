//! Student t, F and chi-square distributions: the regularised incomplete beta function
//! (continued fraction, as in Numerical Recipes' `betacf`) and incomplete gamma function,
//! for the significance tests of the fits and the convergence trend test. Imports nothing
//! of the crate.

fn ln_gamma(x: f64) -> f64 {
    // Lanczos approximation (g = 7, n = 9), accurate to about 1e-15 for x > 0.
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

fn betacf(a: f64, b: f64, x: f64) -> f64 {
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let tiny = 1e-300;
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < tiny {
        d = tiny;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// Regularised incomplete beta function I_x(a, b), for a, b > 0 and 0 <= x <= 1.
pub fn inc_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let front = ln_front.exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * betacf(a, b, x) / a
    } else {
        1.0 - front * betacf(b, a, 1.0 - x) / b
    }
}

/// Two-sided tail probability P(|T| > t) of Student's t with `dof` degrees of freedom.
pub fn t_two_sided_p(t: f64, dof: f64) -> f64 {
    inc_beta(0.5 * dof, 0.5, dof / (dof + t * t))
}

/// Upper tail probability P(F > f) of the F distribution with (d1, d2) degrees of freedom.
pub fn f_upper_p(f: f64, d1: f64, d2: f64) -> f64 {
    if f <= 0.0 {
        return 1.0;
    }
    inc_beta(0.5 * d2, 0.5 * d1, d2 / (d2 + d1 * f))
}

/// Regularised upper incomplete gamma function Q(a, x) = Gamma(a, x) / Gamma(a), a > 0,
/// x >= 0: the series for x < a + 1, Lentz's continued fraction beyond (as in Numerical
/// Recipes, section 6.2).
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let ln_front = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        let (mut sum, mut term, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..1000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        1.0 - sum * ln_front.exp()
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-16 {
                break;
            }
        }
        ln_front.exp() * h
    }
}

/// Upper tail probability P(X > chi2) of the chi-square distribution with `dof` degrees
/// of freedom.
pub fn chi2_upper_p(chi2: f64, dof: f64) -> f64 {
    gamma_q(0.5 * dof, 0.5 * chi2)
}

/// The two-sided critical value t with P(|T| > t) = alpha (bisection on the CDF).
pub fn t_critical(alpha: f64, dof: f64) -> f64 {
    use hydrosim::numerics::{bisect, Until};
    bisect(0.0, 1e6, Until::Steps(200), |t| {
        t_two_sided_p(t, dof) > alpha
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn critical_values_match_published_tables() {
        // Student t two-sided, from standard tables.
        assert!((t_critical(0.05, 2.0) - 4.303).abs() < 1e-3);
        assert!((t_critical(0.01, 2.0) - 9.925).abs() < 1e-3);
        assert!((t_critical(0.05, 10.0) - 2.228).abs() < 1e-3);
        // Large dof (the pooled noise model's): t(0.975, 400) = 1.9659, near z = 1.9600.
        assert!((t_critical(0.05, 400.0) - 1.9659).abs() < 1e-3);
        // Closed form for 2 dof: t = sqrt(2 / (alpha (2 - alpha)) - 2).
        let a: f64 = 0.002;
        assert!((t_critical(a, 2.0) - (2.0 / (a * (2.0 - a)) - 2.0).sqrt()).abs() < 1e-6);
        // F(2, 3) upper 1 % point is 30.82; F(1, 1) tail is 1 - 2/pi atan(sqrt f).
        assert!((f_upper_p(30.82, 2.0, 3.0) - 0.01).abs() < 1e-4);
        let f: f64 = 4.0;
        let exact = 1.0 - 2.0 / std::f64::consts::PI * f.sqrt().atan();
        assert!((f_upper_p(f, 1.0, 1.0) - exact).abs() < 1e-12);
        // Chi-square: 2 dof has the closed form exp(-x / 2); the upper 0.1 % points of 3
        // and 10 dof are 16.266 and 29.588 (standard tables).
        assert!((chi2_upper_p(5.0, 2.0) - (-2.5f64).exp()).abs() < 1e-12);
        assert!((chi2_upper_p(16.266, 3.0) - 0.001).abs() < 2e-6);
        assert!((chi2_upper_p(29.588, 10.0) - 0.001).abs() < 2e-6);
        assert!((chi2_upper_p(0.5, 10.0) - 0.99999).abs() < 1e-5);
    }
}
