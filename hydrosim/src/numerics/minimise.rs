//! Minimisers without derivatives: Nelder-Mead over several variables, golden-section over
//! one.

/// What [`nelder_mead`] reached.
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    /// The best point.
    pub x: Vec<f64>,
    /// `f` there.
    pub value: f64,
    /// Evaluations of `f`.
    pub evaluations: usize,
    /// Whether the simplex shrank below its tolerance (values within 1e-12 relative, points
    /// within 1e-9) before the evaluation budget ran out.
    pub converged: bool,
}

/// Minimise `f` over `x0.len()` variables by Nelder-Mead from `x0` with an initial simplex
/// of edge `step` (standard coefficients; 2000 evaluations per variable at most, at least
/// 6000), with what it reached and whether the simplex shrank below its tolerance.
pub fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, x0: Vec<f64>, step: f64) -> Minimum {
    let n = x0.len();
    let mut pts: Vec<(Vec<f64>, f64)> = (0..=n)
        .map(|k| {
            let mut x = x0.clone();
            if k > 0 {
                x[k - 1] += step;
            }
            let v = f(&x);
            (x, v)
        })
        .collect();
    let mut evals = n + 1;
    let max_evals = (2000 * n).max(6000);
    let mut converged = false;
    while evals < max_evals {
        pts.sort_by(|a, b| a.1.total_cmp(&b.1));
        let spread = (pts[n].1 - pts[0].1).abs();
        let size = (0..n)
            .map(|j| {
                (1..=n)
                    .map(|k| (pts[k].0[j] - pts[0].0[j]).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        if spread <= 1e-12 * pts[0].1.abs().max(1.0) && size < 1e-9 {
            converged = true;
            break;
        }
        let c: Vec<f64> = (0..n)
            .map(|j| (0..n).map(|k| pts[k].0[j]).sum::<f64>() / n as f64)
            .collect();
        let worst = pts[n].0.clone();
        let at = |t: f64| -> Vec<f64> { (0..n).map(|j| c[j] + t * (worst[j] - c[j])).collect() };
        let xr = at(-1.0);
        let fr = f(&xr);
        evals += 1;
        if fr < pts[0].1 {
            let xe = at(-2.0);
            let fe = f(&xe);
            evals += 1;
            pts[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < pts[n - 1].1 {
            pts[n] = (xr, fr);
        } else {
            let xc = if fr < pts[n].1 { at(-0.5) } else { at(0.5) };
            let fc = f(&xc);
            evals += 1;
            if fc < pts[n].1.min(fr) {
                pts[n] = (xc, fc);
            } else {
                let best = pts[0].0.clone();
                for p in pts.iter_mut().skip(1) {
                    p.0 = (0..n).map(|j| best[j] + 0.5 * (p.0[j] - best[j])).collect();
                    p.1 = f(&p.0);
                }
                evals += n;
            }
        }
    }
    pts.sort_by(|a, b| a.1.total_cmp(&b.1));
    let (x, value) = pts.swap_remove(0);
    Minimum {
        x,
        value,
        evaluations: evals,
        converged,
    }
}

/// The minimum of a unimodal `f` over `[lo, hi]` by golden-section search: 40 steps, which
/// shrink the bracket by 0.618^40 (about 4e-9).
pub fn golden_section(lo: f64, hi: f64, f: &mut impl FnMut(f64) -> f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..40 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_find_the_minimum_of_a_function_known_in_closed_form() {
        // Rosenbrock's valley: minimum 0 at (1, 1).
        let rosen = |x: &[f64]| (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2);
        let m = nelder_mead(&rosen, vec![-1.2, 1.0], 0.5);
        assert!(m.converged && m.value < 1e-12, "{m:?}");
        assert!(
            (m.x[0] - 1.0).abs() < 1e-5 && (m.x[1] - 1.0).abs() < 1e-5,
            "{m:?}"
        );
        // (x - 0.3)^2 on [0, 2].
        let x = golden_section(0.0, 2.0, &mut |x| (x - 0.3) * (x - 0.3));
        assert!((x - 0.3).abs() < 1e-8, "{x}");
    }
}
