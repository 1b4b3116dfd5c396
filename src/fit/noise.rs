//! The pooled noise model of a batch, `sigma = floor + relative |tau|` (a floor for forces,
//! one for moments, one relative part), estimated by maximum likelihood from the residuals of
//! all the batch's fits and alternated with the weighted fits.

use hydrosim::coefficients::NoiseModel;
use hydrosim::frame::{ForceComponent, LoadKind};

/// A point of a final fit, for the noise model: fitted value, residual and leverage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual {
    /// Fitted value, N or N m.
    pub fitted: f64,
    /// Residual, N or N m.
    pub resid: f64,
    /// Leverage (diagonal of the weighted hat matrix), 0..1.
    pub leverage: f64,
    /// The point's own run variance `u^2` (N^2 or N^2 m^2), which adds to the pooled
    /// model's.
    pub run_variance: f64,
}

/// A known noise model for one series: the pooled model's standard deviation of a point
/// from its fitted value, each point's own uncertainty (from its run's history), and the
/// degrees of freedom the model was estimated with. A point's variance is
/// `sigma(tau)^2 + u^2`.
pub struct KnownNoise<'a> {
    /// `sigma(tau)` of the pooled model, N or N m.
    pub sigma: &'a dyn Fn(f64) -> f64,
    /// Standard uncertainty of each point of the series, N or N m (zeros: none known).
    pub uncertainty: &'a [f64],
    /// Degrees of freedom of the estimate (sets the critical values).
    pub dof: usize,
    /// Points the outlier test is repeated over (the batch's, all components): the
    /// Bonferroni family. With a known noise model a clean point of a near-zero cross term
    /// has no 5 % deviation gate to hide behind, so the test is family-wise over the batch.
    pub family: usize,
}

impl KnownNoise<'_> {
    /// The own uncertainty of point `i` of the series (0 when none is known).
    pub fn uncertainty_of(&self, i: usize) -> f64 {
        self.uncertainty.get(i).copied().unwrap_or(0.0)
    }
}

/// Alternate noise-model estimates and weighted refits, from the residuals of ordinary
/// least squares: `refit` fits everything with a model and returns the new residuals.
/// Ordinary residuals overstate the relative part (a heteroscedastic series leaks the noise
/// of its large points into the small ones), so the model is re-estimated from the weighted
/// residuals; four rounds settle it to about 1e-6. Returns the model of the last refit, or
/// `None` when the first estimate cannot be made.
pub fn alternate(
    first: Vec<(ForceComponent, Residual)>,
    floor_min: [f64; 2],
    mut refit: impl FnMut(&NoiseModel) -> Vec<(ForceComponent, Residual)>,
) -> Option<NoiseModel> {
    let mut residuals = first;
    let mut used = None;
    for _ in 0..4 {
        let Some(m) = estimate_noise(&residuals, floor_min) else {
            break;
        };
        residuals = refit(&m);
        used = Some(m);
    }
    used
}

/// Estimate the noise model `sigma = floor + relative |tau|` from the residuals of all fits
/// by maximum likelihood: `r / sqrt(1 - h)` of a point of leverage `h` is normal with
/// standard deviation `sigma`, so the estimate minimises `sum log sigma + z^2 / 2`, `z = |r| /
/// (sqrt(1 - h) sigma)`, over the three parameters (Nelder-Mead on their logarithms). A
/// point beyond 5 sigma counts as 5 sigma, so one gross outlier cannot inflate the model.
/// A point's own run variance `u^2` adds to the model's: `sigma_total^2 = sigma^2 + u^2`.
/// The floors are at least `floor_min` (forces N, moments N m: the data's own print
/// precision), so that the model cannot collapse onto exact values.
/// `None` with fewer than 20 residual degrees of freedom.
pub fn estimate_noise(
    residuals: &[(ForceComponent, Residual)],
    floor_min: [f64; 2],
) -> Option<NoiseModel> {
    // (is force, |fitted|, |r| / sqrt(1 - h), run variance)
    let rows: Vec<(bool, f64, f64, f64)> = residuals
        .iter()
        .filter(|(_, r)| r.leverage < 1.0 - 1e-9 && r.resid.is_finite() && r.fitted.is_finite())
        .map(|(i, r)| {
            (
                i.kind() == LoadKind::Force,
                r.fitted.abs(),
                r.resid.abs() / (1.0 - r.leverage).sqrt(),
                r.run_variance,
            )
        })
        .collect();
    let dof_sum: f64 = residuals.iter().map(|(_, r)| 1.0 - r.leverage).sum();
    let dof = (dof_sum.round() as usize).checked_sub(3)?;
    if dof < 20 {
        return None;
    }
    let has = [rows.iter().any(|r| r.0), rows.iter().any(|r| !r.0)];
    // Start: each floor the RMS residual of its kind, the relative part the RMS of r / |tau|
    // over the points whose |tau| is above the median.
    let f0 = rms(rows.iter().filter(|r| r.0).map(|r| r.2));
    let m0 = rms(rows.iter().filter(|r| !r.0).map(|r| r.2));
    let mut taus: Vec<f64> = rows.iter().map(|r| r.1).collect();
    taus.sort_by(f64::total_cmp);
    let median = taus.get(taus.len() / 2).copied().unwrap_or(0.0);
    let r0 = rms(&mut rows
        .iter()
        .filter(|r| r.1 > median && r.1 > 0.0)
        .map(|r| r.2 / r.1));
    let tiny = f64::MIN_POSITIVE.sqrt();
    let floors = |phi: &[f64; 3]| [floor_min[0] + phi[0].exp(), floor_min[1] + phi[1].exp()];
    let nll = |phi: &[f64; 3]| -> f64 {
        let fl = floors(phi);
        let rel = phi[2].exp();
        rows.iter()
            .map(|&(force, tau, a, u2)| {
                let model = (if force { fl[0] } else { fl[1] }) + rel * tau;
                let sigma = (model * model + u2).sqrt().max(tiny);
                let z = (a / sigma).min(5.0);
                sigma.ln() + 0.5 * z * z
            })
            .sum()
    };
    let start = [
        (f0 - floor_min[0]).max(1e-3 * f0).max(tiny).ln(),
        (m0 - floor_min[1]).max(1e-3 * m0).max(tiny).ln(),
        (0.5 * r0).max(1e-12).ln(),
    ];
    let mut phi = nelder_mead(&nll, start, 1.0);
    phi = nelder_mead(&nll, phi, 0.1);
    let fl = floors(&phi);
    Some(NoiseModel {
        floor_force_n: if has[0] { fl[0] } else { 0.0 },
        floor_moment_nm: if has[1] { fl[1] } else { 0.0 },
        relative: phi[2].exp(),
        dof,
        method: "pooled over the batch: maximum likelihood of r / sqrt(1 - h) ~ N(0, sigma^2 + u^2) with u each run's own uncertainty, residuals beyond 5 sigma capped, floors at least the print precision, series of exact or sub-precision values left out, alternated with the weighted fits 4 times".into(),
    })
}

/// Root mean square of `v` (1 when empty: a neutral starting scale).
fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    if n == 0 {
        1.0
    } else {
        (s / n as f64).sqrt()
    }
}

/// Minimise `f` over three variables by Nelder-Mead from `x0` with an initial simplex of
/// edge `step` (standard coefficients; 2000 evaluations at most).
fn nelder_mead(f: &dyn Fn(&[f64; 3]) -> f64, x0: [f64; 3], step: f64) -> [f64; 3] {
    let mut pts: Vec<([f64; 3], f64)> = (0..4)
        .map(|k| {
            let mut x = x0;
            if k > 0 {
                x[k - 1] += step;
            }
            (x, f(&x))
        })
        .collect();
    let mut evals = 4;
    while evals < 2000 {
        pts.sort_by(|a, b| a.1.total_cmp(&b.1));
        let spread = (pts[3].1 - pts[0].1).abs();
        let size = (0..3)
            .map(|j| {
                (1..4)
                    .map(|k| (pts[k].0[j] - pts[0].0[j]).abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        if spread <= 1e-12 * pts[0].1.abs().max(1.0) && size < 1e-9 {
            break;
        }
        let c: [f64; 3] = std::array::from_fn(|j| (0..3).map(|k| pts[k].0[j]).sum::<f64>() / 3.0);
        let at = |t: f64| -> [f64; 3] { std::array::from_fn(|j| c[j] + t * (pts[3].0[j] - c[j])) };
        let xr = at(-1.0);
        let fr = f(&xr);
        evals += 1;
        if fr < pts[0].1 {
            let xe = at(-2.0);
            let fe = f(&xe);
            evals += 1;
            pts[3] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < pts[2].1 {
            pts[3] = (xr, fr);
        } else {
            let xc = if fr < pts[3].1 { at(-0.5) } else { at(0.5) };
            let fc = f(&xc);
            evals += 1;
            if fc < pts[3].1.min(fr) {
                pts[3] = (xc, fc);
            } else {
                let best = pts[0].0;
                for p in pts.iter_mut().skip(1) {
                    p.0 = std::array::from_fn(|j| best[j] + 0.5 * (p.0[j] - best[j]));
                    p.1 = f(&p.0);
                }
                evals += 3;
            }
        }
    }
    pts.sort_by(|a, b| a.1.total_cmp(&b.1));
    pts[0].0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::config::FitConfig;
    use crate::fit::series::{fit_series_weighted, Term};

    /// A small deterministic normal generator (xorshift64* and Box-Muller), independent of
    /// the synthetic batch's.
    struct Normal(u64);
    impl Normal {
        fn uniform(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        fn next(&mut self) -> f64 {
            let (a, b) = (self.uniform(), self.uniform());
            (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
        }
    }

    /// Residuals of fits of series drawn with `sigma = floor + relative |tau|`: the estimate
    /// recovers the three parameters, weighted fits or not.
    #[test]
    fn the_pooled_noise_model_recovers_the_noise_that_made_the_data() {
        let (ff, fm, rel) = (0.002, 0.0005, 0.003);
        let truth = NoiseModel {
            floor_force_n: ff,
            floor_moment_nm: fm,
            relative: rel,
            dof: 0,
            method: String::new(),
        };
        let nu = [0.3, 0.6, 0.9, 1.2, 1.5];
        let mut g = Normal(0x9E37_79B9_7F4A_7C15);
        // The series, and one pass of fits of them all with a noise model (or none).
        let mut series = Vec::new();
        for s in 0..3000 {
            let i = ForceComponent::ALL[s % 6];
            // Diagonal-like, small cross and zero series, forces and moments.
            let (l, q) = match s % 3 {
                0 => (-4.0, -70.0),
                1 => (0.02, 0.3),
                _ => (0.0, 0.0),
            };
            let y: Vec<f64> = nu
                .iter()
                .map(|&v| {
                    let t = l * v + q * v * v;
                    t + truth.sigma(i, t) * g.next()
                })
                .collect();
            series.push((i, y));
        }
        let cfg = FitConfig {
            outlier_alpha: 1e-12,
            ..FitConfig::default()
        };
        let pass = |m: Option<&NoiseModel>| -> Vec<(ForceComponent, Residual)> {
            let mut res = Vec::new();
            for (i, y) in &series {
                let i = *i;
                let sigma = |t: f64| m.map_or(1.0, |m| m.sigma(i, t));
                let known = m.map(|m| KnownNoise {
                    sigma: &sigma,
                    uncertainty: &[0.0; 5],
                    dof: m.dof.max(1),
                    family: 15000,
                });
                let f = fit_series_weighted(&nu, y, Term::Cross, &cfg, known.as_ref());
                res.extend(f.residuals.iter().map(|r| (i, *r)));
            }
            res
        };
        let close = |m: &NoiseModel, tol: f64| {
            for (got, want) in [
                (m.floor_force_n, ff),
                (m.floor_moment_nm, fm),
                (m.relative, rel),
            ] {
                assert!((got - want).abs() < tol * want, "{got} vs {want}");
            }
        };
        // Residuals of fits weighted by the true model: the estimate is unbiased.
        let direct = estimate_noise(&pass(Some(&truth)), [0.0; 2]).unwrap();
        close(&direct, 0.03);
        assert_eq!(direct.dof, 3000 * 3 - 3);
        // Ordinary residuals overstate the relative part by more than half ...
        let first = estimate_noise(&pass(None), [0.0; 2]).unwrap();
        assert!(first.relative > 1.5 * rel, "{}", first.relative);
        // ... and the alternation from them reaches the truth.
        let m = alternate(pass(None), [0.0; 2], |m| pass(Some(m))).unwrap();
        close(&m, 0.03);
        // Too few residuals: no model.
        let few: Vec<(ForceComponent, Residual)> = (0..10)
            .map(|k| {
                (
                    ForceComponent::X,
                    Residual {
                        fitted: 1.0,
                        resid: 0.01 * k as f64,
                        leverage: 0.4,
                        run_variance: 0.0,
                    },
                )
            })
            .collect();
        assert!(estimate_noise(&few, [0.0; 2]).is_none());
    }

    /// One bad point next to the series' quietest point: leave-one-out with known noise must
    /// condemn the bad point, not its neighbour whose prediction the bad point spoils.
    #[test]
    fn with_known_noise_the_outlier_and_not_its_neighbour_is_dropped() {
        let nu = [0.3, 0.6, 0.9, 1.2, 1.5];
        let sigma = |t: f64| 5e-4 + 5e-4 * t.abs();
        let mut g = Normal(42);
        let mut y: Vec<f64> = nu
            .iter()
            .map(|&v| {
                let t = -4.0 * v - 76.0 * v * v;
                t + sigma(t) * g.next()
            })
            .collect();
        y[1] *= 0.8;
        let known = KnownNoise {
            sigma: &sigma,
            uncertainty: &[0.0; 5],
            dof: 400,
            family: 4000,
        };
        let f = fit_series_weighted(&nu, &y, Term::Diagonal, &FitConfig::default(), Some(&known));
        assert_eq!(f.stats.dropped.len(), 1, "{:?}", f.stats.dropped);
        assert_eq!(f.stats.dropped[0].nu, 0.6);
        assert!(
            (f.beta[1] + 76.0).abs() < 0.05 && (f.beta[0] + 4.0).abs() < 0.05,
            "{:?}",
            f.beta
        );
        // The same series without the bad point keeps all five.
        y[1] /= 0.8;
        let clean =
            fit_series_weighted(&nu, &y, Term::Diagonal, &FitConfig::default(), Some(&known));
        assert!(clean.stats.dropped.is_empty());
        assert_eq!(clean.stats.n_points, 5);
        // Its chi-square per degree of freedom is about 1 (3 dof: below 6 at 99.9 %).
        let c = clean.stats.chi2_dof.unwrap();
        assert!(c < 6.0, "{c}");
    }

    /// One gross outlier among the residuals moves the estimate by a few per cent at most.
    #[test]
    fn a_gross_residual_does_not_inflate_the_noise_model() {
        let mut g = Normal(7);
        let mut res: Vec<(ForceComponent, Residual)> = (0..8000)
            .map(|k| {
                let fitted = ((k / 2) % 50) as f64 * 0.1;
                let sigma = if k % 2 == 0 { 1e-3 } else { 5e-4 } + 1e-3 * fitted;
                (
                    if k % 2 == 0 {
                        ForceComponent::X
                    } else {
                        ForceComponent::K
                    },
                    Residual {
                        fitted,
                        resid: sigma * g.next() * 0.6f64.sqrt(),
                        leverage: 0.4,
                        run_variance: 0.0,
                    },
                )
            })
            .collect();
        let clean = estimate_noise(&res, [0.0; 2]).unwrap();
        res[10].1.resid = 1e3;
        let spoiled = estimate_noise(&res, [0.0; 2]).unwrap();
        for (a, b, want) in [
            (clean.floor_force_n, spoiled.floor_force_n, 1e-3),
            (clean.floor_moment_nm, spoiled.floor_moment_nm, 5e-4),
            (clean.relative, spoiled.relative, 1e-3),
        ] {
            // About 4 % sampling spread for the moment floor with 4000 points.
            assert!((a - want).abs() < 0.15 * want, "{a} vs {want}");
            assert!((a - b).abs() < 0.03 * a, "{a} vs {b}");
        }
    }
}
