//! The pooled noise model of a batch, `sigma = floor + relative |tau|` (a floor for forces,
//! one for moments, one relative part), estimated by maximum likelihood from the residuals of
//! all the batch's fits and alternated with the weighted fits.

use hydrosim::coefficients::{NoiseModel, UncertaintyBasis, UncertaintyScale};
use hydrosim::frame::{ForceComponent, LoadKind};
use hydrosim::numerics::nelder_mead;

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
    /// model's: `u` is the run's uncertainty times the factor of its basis in the model that
    /// weighted the fit.
    pub run_variance: f64,
    /// How the run's uncertainty was obtained.
    pub basis: UncertaintyBasis,
}

/// A known noise model for one series: the pooled model's standard deviation of a point
/// from its fitted value, each point's own uncertainty (from its run's history), and the
/// degrees of freedom the model was estimated with. A point's variance is
/// `sigma(tau)^2 + u^2`.
pub struct KnownNoise<'a> {
    /// `sigma(tau)` of the pooled model, N or N m.
    pub sigma: &'a dyn Fn(f64) -> f64,
    /// Standard uncertainty of each point of the series (its run's, times the factor of its
    /// basis), N or N m (zeros: none known).
    pub uncertainty: &'a [f64],
    /// How each point's run uncertainty was obtained (empty: `history` for all).
    pub basis: &'a [UncertaintyBasis],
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

    /// The basis of point `i`'s run uncertainty (`history` when none is given).
    pub fn basis_of(&self, i: usize) -> UncertaintyBasis {
        self.basis.get(i).copied().unwrap_or_default()
    }
}

/// Alternate noise-model estimates and weighted refits, from the residuals of ordinary
/// least squares: `refit` fits everything with a model and returns the new residuals.
/// Ordinary residuals overstate the relative part (a heteroscedastic series leaks the noise
/// of its large points into the small ones), so the model is re-estimated from the weighted
/// residuals; six rounds settle it (and the factors on the runs' uncertainties, which the
/// first weighted round is the first to see) to about 1e-4. Returns the model of the last
/// refit, or `None` when the first estimate cannot be made.
pub fn alternate(
    first: Vec<(ForceComponent, Residual)>,
    floor_min: [f64; 2],
    mut refit: impl FnMut(&NoiseModel) -> Vec<(ForceComponent, Residual)>,
) -> Option<NoiseModel> {
    let mut residuals = first;
    let mut used: Option<NoiseModel> = None;
    let bar = crate::progress::Progress::new("fit", 6, "rounds");
    for _ in 0..6 {
        let Some(m) = estimate_noise(&residuals, floor_min, used.as_ref()) else {
            break;
        };
        residuals = refit(&m);
        used = Some(m);
        bar.tick();
    }
    bar.finish();
    used
}

/// The bases whose uncertainties the residuals scale: only `bound`, the tolerance bound of
/// a force report printed once, which is not a measurement of that run's error (on the
/// realistic campaigns it is 30 times the error of a settled run's print, for moments of a
/// sway run 100 times). A history's batch means and a few prints' spread are measurements:
/// scaling them by the same likelihood, which fits the core of a mixture (settled runs
/// whose uncertainty does not matter, oscillating ones whose uncertainty is conservative),
/// made the largest |z| of 50 realistic campaigns 7.5 instead of 4.5.
const SCALED_BASES: [UncertaintyBasis; 1] = [UncertaintyBasis::Bound];

/// Fewest residuals of one uncertainty basis and load kind with a run uncertainty for the
/// factor on those uncertainties to be estimated (else it stays as it was, 1 at first).
pub const MIN_SCALE_POINTS: usize = 20;

/// The spread of the prior on a factor's logarithm: the runs' own uncertainties are taken to
/// be right within about a factor of 10 until the residuals say otherwise (a factor the
/// residuals cannot see stays at 1).
const SCALE_PRIOR_LN_SD: f64 = std::f64::consts::LN_10;

/// One residual for the likelihood.
struct Row {
    force: bool,
    /// |fitted value|.
    tau: f64,
    /// |r| / sqrt(1 - h).
    a: f64,
    /// The run variance the residual was fitted with.
    u2: f64,
    /// The index of its free factor, if its basis and kind have one.
    slot: Option<usize>,
}

/// The factors on the runs' uncertainties that the residuals can estimate: (basis, kind,
/// the factor the residuals were fitted with, residuals behind it).
fn free_factors(
    residuals: &[(ForceComponent, Residual)],
    prev: Option<&NoiseModel>,
) -> Vec<(UncertaintyBasis, LoadKind, f64, usize)> {
    let mut out = Vec::new();
    for basis in SCALED_BASES {
        for kind in [LoadKind::Force, LoadKind::Moment] {
            let n = residuals
                .iter()
                .filter(|(c, r)| r.basis == basis && c.kind() == kind && r.run_variance > 0.0)
                .count();
            if n >= MIN_SCALE_POINTS {
                let was = prev.map_or(1.0, |m| m.uncertainty_factor(basis, kind));
                out.push((basis, kind, was, n));
            }
        }
    }
    out
}

/// Estimate the noise model `sigma = floor + relative |tau|` from the residuals of all fits
/// by maximum likelihood: `r / sqrt(1 - h)` of a point of leverage `h` is normal with
/// standard deviation `sigma`, so the estimate minimises `sum log sigma + z^2 / 2`, `z = |r| /
/// (sqrt(1 - h) sigma)`, over the three parameters (Nelder-Mead on their logarithms). A
/// point beyond 5 sigma counts as 5 sigma, so one gross outlier cannot inflate the model.
/// A point's own run variance `u^2` adds to the model's: `sigma_total^2 = sigma^2 + (f u)^2`,
/// with `f` a factor per uncertainty basis of [`SCALED_BASES`] and load kind (1 for the
/// others), estimated with the model where at least [`MIN_SCALE_POINTS`] residuals have a
/// run uncertainty (a variance component: how far the runs of a basis really scatter about
/// the fits, against what their own uncertainty says), under a log-normal prior of spread
/// [`SCALE_PRIOR_LN_SD`] about 1. The residuals were fitted with the factors of `prev`
/// (1 without): the estimate is relative to those.
/// The floors are at least `floor_min` (forces N, moments N m: the data's own print
/// precision), so that the model cannot collapse onto exact values.
/// `None` with fewer than 20 residual degrees of freedom.
pub fn estimate_noise(
    residuals: &[(ForceComponent, Residual)],
    floor_min: [f64; 2],
    prev: Option<&NoiseModel>,
) -> Option<NoiseModel> {
    let factors = free_factors(residuals, prev);
    let slot_of = |c: ForceComponent, r: &Residual| {
        factors
            .iter()
            .position(|f| f.0 == r.basis && f.1 == c.kind())
    };
    let rows: Vec<Row> = residuals
        .iter()
        .filter(|(_, r)| r.leverage < 1.0 - 1e-9 && r.resid.is_finite() && r.fitted.is_finite())
        .map(|(i, r)| Row {
            force: i.kind() == LoadKind::Force,
            tau: r.fitted.abs(),
            a: r.resid.abs() / (1.0 - r.leverage).sqrt(),
            u2: r.run_variance,
            slot: slot_of(*i, r),
        })
        .collect();
    let dof_sum: f64 = residuals.iter().map(|(_, r)| 1.0 - r.leverage).sum();
    let dof = (dof_sum.round() as usize).checked_sub(3)?;
    if dof < 20 {
        return None;
    }
    let has = [rows.iter().any(|r| r.force), rows.iter().any(|r| !r.force)];
    // Start: each floor the RMS residual of its kind, the relative part the RMS of r / |tau|
    // over the points whose |tau| is above the median, the factors where they were.
    let f0 = rms(rows.iter().filter(|r| r.force).map(|r| r.a));
    let m0 = rms(rows.iter().filter(|r| !r.force).map(|r| r.a));
    let mut taus: Vec<f64> = rows.iter().map(|r| r.tau).collect();
    taus.sort_by(f64::total_cmp);
    let median = taus.get(taus.len() / 2).copied().unwrap_or(0.0);
    let r0 = rms(rows
        .iter()
        .filter(|r| r.tau > median && r.tau > 0.0)
        .map(|r| r.a / r.tau));
    let tiny = f64::MIN_POSITIVE.sqrt();
    let floors = |phi: &[f64]| [floor_min[0] + phi[0].exp(), floor_min[1] + phi[1].exp()];
    let nll = |phi: &[f64]| -> f64 {
        let fl = floors(phi);
        let rel = phi[2].exp();
        let data: f64 = rows
            .iter()
            .map(|r| {
                let model = (if r.force { fl[0] } else { fl[1] }) + rel * r.tau;
                let u2 = r.slot.map_or(r.u2, |j| r.u2 * (2.0 * phi[3 + j]).exp());
                let sigma = (model * model + u2).sqrt().max(tiny);
                let z = (r.a / sigma).min(5.0);
                sigma.ln() + 0.5 * z * z
            })
            .sum();
        let prior: f64 = factors
            .iter()
            .enumerate()
            .map(|(j, f)| 0.5 * ((f.2.ln() + phi[3 + j]) / SCALE_PRIOR_LN_SD).powi(2))
            .sum();
        data + prior
    };
    let mut start = vec![
        (f0 - floor_min[0]).max(1e-3 * f0).max(tiny).ln(),
        (m0 - floor_min[1]).max(1e-3 * m0).max(tiny).ln(),
        (0.5 * r0).max(1e-12).ln(),
    ];
    start.extend(factors.iter().map(|_| 0.0));
    let mut phi = nelder_mead(&nll, start, 1.0).x;
    phi = nelder_mead(&nll, phi, 0.1).x;
    let fl = floors(&phi);
    Some(NoiseModel {
        floor_force_n: if has[0] { fl[0] } else { 0.0 },
        floor_moment_nm: if has[1] { fl[1] } else { 0.0 },
        relative: phi[2].exp(),
        dof,
        method: "pooled over the batch: maximum likelihood of r / sqrt(1 - h) ~ N(0, sigma^2 + (f u)^2) with u each run's own uncertainty and f a factor per load kind on the tolerance bounds of force reports printed once (estimated where 20 residuals have one, log-normal prior about 1 within a factor of 10; 1 on every measured uncertainty), residuals beyond 5 sigma capped, floors at least the print precision, series of exact or sub-precision values left out, alternated with the weighted fits 6 times".into(),
        uncertainty_scale: scales(&factors, &phi[3..], prev),
    })
}

/// The factors of the model: those estimated (the previous factor times the estimate's),
/// the others as they were in `prev`.
fn scales(
    factors: &[(UncertaintyBasis, LoadKind, f64, usize)],
    rel_ln: &[f64],
    prev: Option<&NoiseModel>,
) -> Vec<UncertaintyScale> {
    let mut out = Vec::new();
    for basis in UncertaintyBasis::ALL {
        let get = |kind: LoadKind| {
            factors
                .iter()
                .zip(rel_ln)
                .find(|(f, _)| f.0 == basis && f.1 == kind)
                .map(|(f, l)| (f.2 * l.exp(), f.3))
        };
        let (force, moment) = (get(LoadKind::Force), get(LoadKind::Moment));
        let was = prev.and_then(|m| m.uncertainty_scale.iter().find(|s| s.basis == basis));
        if force.is_none() && moment.is_none() && was.is_none() {
            continue;
        }
        let keep = |kind| prev.map_or(1.0, |m| m.uncertainty_factor(basis, kind));
        out.push(UncertaintyScale {
            basis,
            force: force.map_or(keep(LoadKind::Force), |f| f.0),
            moment: moment.map_or(keep(LoadKind::Moment), |f| f.0),
            points: force.map_or(0, |f| f.1) + moment.map_or(0, |f| f.1),
        });
    }
    out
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::series::{fit_series_weighted, Term};
    use crate::fit_config::FitConfig;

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
            uncertainty_scale: Vec::new(),
        };
        let nu = [0.3, 0.6, 0.9, 1.2, 1.5];
        let mut g = crate::random::Rng::stream(0x9E37_79B9_7F4A_7C15, 0);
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
                    t + truth.sigma(i, t) * g.normal()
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
                    basis: &[],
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
        let direct = estimate_noise(&pass(Some(&truth)), [0.0; 2], None).unwrap();
        close(&direct, 0.03);
        assert_eq!(direct.dof, 3000 * 3 - 3);
        // Ordinary residuals overstate the relative part by more than half ...
        let first = estimate_noise(&pass(None), [0.0; 2], None).unwrap();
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
                        basis: UncertaintyBasis::History,
                    },
                )
            })
            .collect();
        assert!(estimate_noise(&few, [0.0; 2], None).is_none());
    }

    /// Residuals of single prints whose bound (`u`) is 20 times their real scatter, among
    /// residuals of measured runs: the factor on the bound is found (within its sampling
    /// spread), the measured runs' factor stays 1, and too few prints leave the bound as it is.
    #[test]
    fn the_factor_on_single_prints_bounds_is_the_scatter_they_show() {
        let mut g = crate::random::Rng::stream(11, 0);
        let row = |g: &mut crate::random::Rng, basis, u: f64, real: f64| Residual {
            fitted: 2.0,
            resid: (2e-3f64.hypot(real)) * g.normal() * 0.6f64.sqrt(),
            leverage: 0.4,
            run_variance: u * u,
            basis,
        };
        let mut res: Vec<(ForceComponent, Residual)> = (0..3000)
            .map(|k| {
                let c = if k % 2 == 0 {
                    ForceComponent::Y
                } else {
                    ForceComponent::N
                };
                (c, row(&mut g, UncertaintyBasis::History, 1e-4, 1e-4))
            })
            .collect();
        let prints: Vec<(ForceComponent, Residual)> = (0..400)
            .map(|k| {
                let c = if k % 2 == 0 {
                    ForceComponent::Y
                } else {
                    ForceComponent::N
                };
                (c, row(&mut g, UncertaintyBasis::Bound, 0.2, 0.01))
            })
            .collect();
        let some = [res.clone(), prints.clone()].concat();
        let m = estimate_noise(&some, [0.0; 2], None).unwrap();
        for kind in [LoadKind::Force, LoadKind::Moment] {
            let f = m.uncertainty_factor(UncertaintyBasis::Bound, kind);
            assert!((f - 0.05).abs() < 0.01, "{kind:?}: {f}");
            assert_eq!(m.uncertainty_factor(UncertaintyBasis::History, kind), 1.0);
        }
        // Composed with the factor the residuals were fitted with: the same absolute factor.
        let scaled: Vec<_> = prints
            .iter()
            .map(|(c, r)| {
                let mut r = *r;
                r.run_variance *= 0.25;
                (*c, r)
            })
            .collect();
        let prev = NoiseModel {
            uncertainty_scale: vec![UncertaintyScale {
                basis: UncertaintyBasis::Bound,
                force: 0.5,
                moment: 0.5,
                points: 400,
            }],
            ..m.clone()
        };
        let again = estimate_noise(&[res.clone(), scaled].concat(), [0.0; 2], Some(&prev)).unwrap();
        let f = again.uncertainty_factor(UncertaintyBasis::Bound, LoadKind::Force);
        assert!((f - 0.05).abs() < 0.01, "{f}");
        // 19 prints of a kind are too few: their bound stays.
        res.extend(
            prints
                .into_iter()
                .filter(|(c, _)| *c == ForceComponent::Y)
                .take(19),
        );
        let few = estimate_noise(&res, [0.0; 2], None).unwrap();
        assert_eq!(
            few.uncertainty_factor(UncertaintyBasis::Bound, LoadKind::Force),
            1.0
        );
        assert!(few.uncertainty_scale.is_empty());
    }

    /// One bad point next to the series' quietest point: leave-one-out with known noise must
    /// condemn the bad point, not its neighbour whose prediction the bad point spoils.
    #[test]
    fn with_known_noise_the_outlier_and_not_its_neighbour_is_dropped() {
        let nu = [0.3, 0.6, 0.9, 1.2, 1.5];
        let sigma = |t: f64| 5e-4 + 5e-4 * t.abs();
        let mut g = crate::random::Rng::stream(42, 0);
        let mut y: Vec<f64> = nu
            .iter()
            .map(|&v| {
                let t = -4.0 * v - 76.0 * v * v;
                t + sigma(t) * g.normal()
            })
            .collect();
        y[1] *= 0.8;
        let known = KnownNoise {
            sigma: &sigma,
            uncertainty: &[0.0; 5],
            basis: &[],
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
        let mut g = crate::random::Rng::stream(7, 0);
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
                        resid: sigma * g.normal() * 0.6f64.sqrt(),
                        leverage: 0.4,
                        run_variance: 0.0,
                        basis: UncertaintyBasis::History,
                    },
                )
            })
            .collect();
        let clean = estimate_noise(&res, [0.0; 2], None).unwrap();
        res[10].1.resid = 1e3;
        let spoiled = estimate_noise(&res, [0.0; 2], None).unwrap();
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
