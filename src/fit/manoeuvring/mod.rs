//! The fit of the combined-motion runs (oblique tows, rotating-frame runs) into manoeuvring
//! derivatives: the coefficient file's `manoeuvring` section
//! ([`hydrosim::coefficients::Manoeuvring`], whose doc has the model).
//!
//! Per plane and component, the run's measured value minus the single-axis prediction
//! (`CoefficientFile::damping`, the sets and rotational terms at the run's velocity and rudder
//! angle) is fitted by the estimation engine's generalised least squares
//! ([`crate::fit::estimate`]) on the plane's terms, with the same statistics as the
//! single-axis fits:
//!
//! - the covariance of the points is the batch's noise model `sigma(tau)^2` (at the fitted
//!   value, iterated) plus each run's own `u^2`, plus the covariance of the single-axis
//!   prediction that the runs share (`prediction`, as its low-rank factor). Without a noise model (`weighting =
//!   "none"`, or too few single-axis points) it is ordinary least squares with the variance
//!   from the residuals;
//! - outliers by leave-one-out at the fit's `outlier_alpha` (Bonferroni over the combined
//!   points of every component) and `outlier_min_deviation` (of the other points' prediction
//!   of the value);
//! - the optional quadratic terms tested by a likelihood ratio (F without a noise model) and
//!   reported; fitted only as `[fit] manoeuvring_quadratic` says (`report`, the default:
//!   never; `select`: when significant at `noise_alpha`, Bonferroni over the batch's tests;
//!   `always`); `noise_dominated` when the terms together are not significant at
//!   `noise_alpha`;
//! - a chi-square consistency test at `consistency_alpha` that scales the standard errors of
//!   an inconsistent component.
//!
//! A run whose velocity mixes the two planes (drift and angle of attack together) is left out
//! with its reason: no cross-plane terms are fitted.

mod prediction;
pub mod prime;
pub mod report;
mod series;
pub mod terms;

use crate::batch::Batch;
use crate::fit::estimate::inference::{nested_p, verdict};
use crate::fit::estimate::loo::{self, KnownModel};
use crate::fit::estimate::mixture::{self, Ambiguity, OutlierPrior};
use crate::fit::estimate::Estimate;
use crate::fit_config::QuadraticTerms;
use hydrosim::coefficients::manoeuvring::{
    DerivativeFit, DroppedRun, Manoeuvring, ManoeuvringPoint, ModelForm, Plane, PlaneFit,
    Regressor, RunAmbiguity, TermTest,
};
use hydrosim::coefficients::CoefficientFile;
use hydrosim::frame::ForceComponent;
use prediction::Gradient;
use series::{Context, Point, Series, Tested};

/// How the section's derivatives were fitted, for the file.
const METHOD: &str = "generalised least squares of (tau - single-axis prediction) on the plane's terms, pooled over the rudder angles; point covariance: noise model sigma(tau)^2 + the run's own (f u)^2 (f the noise model's factor on its uncertainty's basis) + the single-axis sets' covariance propagated to the prediction; leave-one-out outliers (Bonferroni over the combined points); optional v|v|, r|r| (w|w|, q|q|) terms tested by likelihood ratio and fitted as [fit] manoeuvring_quadratic says";

/// Fit component `c` of `plane` over `points`; `None` when the runs identify none of its
/// terms.
fn fit_component(
    ctx: &Context,
    file: &CoefficientFile,
    points: &[&Point],
    (plane, form): (Plane, ModelForm),
    c: ForceComponent,
) -> Option<DerivativeFit> {
    let i = c.index();
    let grads: Vec<&Gradient> = points.iter().map(|p| &p.gradient).collect();
    let series = Series {
        points,
        component: c,
        y: points
            .iter()
            .map(|p| p.record.tau[i] - p.record.single_axis[i])
            .collect(),
        shared: prediction::factor(file, &grads, c),
    };
    let present = |t: &Regressor| points.iter().any(|p| t.value(p.record.nu) != 0.0);
    let terms = match form {
        ModelForm::Increment => terms::base_terms(plane, c).to_vec(),
        ModelForm::Total => terms::total_terms(plane, c, ctx.cfg.captive_offset),
    };
    let base: Vec<Regressor> = terms.into_iter().filter(present).collect();
    if base.is_empty() || points.len() < base.len() + 1 {
        return None;
    }
    let known = ctx.noise.map(|m| KnownModel {
        dof: m.dof,
        family: ctx.family,
    });
    let tested_on = Tested {
        series: &series,
        ctx,
        terms: &base,
    };
    let (active, dropped, ambiguity) = outliers(&tested_on, points, i, known);
    let n_base = base.len();
    let (terms, g, tested) = optional_terms(ctx, &series, &active, plane, base, present)?;
    let mut v = verdict(&g, &g, ctx.cfg.consistency_alpha, ctx.cfg.noise_alpha);
    if let Some((a, _)) = &ambiguity {
        widen(&mut v.covariance, &mut v.std_error, &a.extra, n_base);
    }
    Some(DerivativeFit {
        component: c,
        std_error: v.std_error,
        values: g.beta.clone(),
        terms,
        covariance: v.covariance,
        n_points: active.len(),
        dof: g.dof,
        chi2_dof: v.chi2_dof,
        inconsistent: v.inconsistent,
        noise_dominated: v.noise_dominated,
        unverifiable: v.unverifiable,
        rmse: (g.resid.iter().map(|r| r * r).sum::<f64>() / g.resid.len() as f64).sqrt(),
        dropped,
        tested,
        outlier_ambiguity: ambiguity.map(|a| a.1),
    })
}

/// The runs the outlier test keeps and drops (component index `i`), and where it dropped
/// one, the other choices of outliers ([`mixture::ambiguity`]) when their posterior is at
/// least 0.001.
fn outliers(
    tested_on: &Tested,
    points: &[&Point],
    i: usize,
    known: Option<KnownModel>,
) -> (
    Vec<usize>,
    Vec<DroppedRun>,
    Option<(Ambiguity, RunAmbiguity)>,
) {
    let (cfg, terms) = (tested_on.ctx.cfg, tested_on.terms.len());
    let (active, drops) = loo::reject(tested_on, cfg, known, terms);
    let ambiguity = (known.is_some() && !drops.is_empty())
        .then(|| mixture::ambiguity(tested_on, &active, terms, OutlierPrior::of(cfg), known, cfg))
        .flatten()
        .filter(|a| a.probability >= 1e-3)
        .map(|a| {
            let runs = a.alternative.iter().map(|&k| points[k].record.run.clone());
            let record = RunAmbiguity {
                probability: a.probability,
                alternative_runs: runs.collect(),
            };
            (a, record)
        });
    let dropped = drops
        .into_iter()
        .map(|d| DroppedRun {
            run: points[d.index].record.run.clone(),
            value: points[d.index].record.tau[i],
            prediction: d.prediction,
            t: d.t,
            reason: d.reason,
        })
        .collect();
    (active, dropped, ambiguity)
}

/// Add `extra` (the spread of the other choices of outliers, over the first `n` terms: the
/// base terms, which the optional ones follow) to a fit's covariance and standard errors.
fn widen(cov: &mut [Vec<f64>], se: &mut [f64], extra: &[Vec<f64>], n: usize) {
    for a in 0..n.min(cov.len()) {
        for b in 0..n.min(cov.len()) {
            cov[a][b] += extra[a][b];
        }
        se[a] = cov[a][a].max(0.0).sqrt();
    }
}

/// The fit of the `active` points on the base terms and the plane's optional terms, each
/// tested by a nested comparison (both models' residuals under the larger one's covariance)
/// and kept as `[fit] manoeuvring_quadratic` says: the terms, the fit and the tests.
fn optional_terms(
    ctx: &Context,
    series: &Series,
    active: &[usize],
    plane: Plane,
    base: Vec<Regressor>,
    present: impl Fn(&Regressor) -> bool,
) -> Option<(Vec<Regressor>, Estimate, Vec<TermTest>)> {
    let known = ctx.noise.is_some();
    let mut terms = base;
    let mut current = series.solve(ctx, active, &terms)?;
    let mut tested = Vec::new();
    for &t in terms::optional_terms(plane, series.component)
        .iter()
        .filter(|t| present(t))
    {
        let mut with = terms.clone();
        with.push(t);
        match series.solve(ctx, active, &with) {
            Some(bigger) if bigger.dof > 0 => {
                let small = bigger.cov.chi2(&current.resid);
                let p = nested_p(small, bigger.chi2, bigger.dof, 1, known);
                let kept = match ctx.cfg.manoeuvring_quadratic {
                    QuadraticTerms::Report => false,
                    QuadraticTerms::Select => p < ctx.cfg.noise_alpha / ctx.optional_tests as f64,
                    QuadraticTerms::Always => true,
                };
                tested.push(TermTest {
                    term: t,
                    p_value: Some(p),
                    kept,
                });
                if kept {
                    terms = with;
                    current = bigger;
                }
            }
            _ => tested.push(TermTest {
                term: t,
                p_value: None,
                kept: false,
            }),
        }
    }
    Some((terms, current, tested))
}

/// The combined runs of a batch as points against `file`'s single-axis prediction; runs that
/// cannot be fitted go to `excluded` with the reason.
fn points_of(batch: &Batch, file: &CoefficientFile, excluded: &mut Vec<String>) -> Vec<Point> {
    let mut out = Vec::new();
    for s in batch.samples.iter().filter(|s| s.case.motion.is_combined()) {
        if super::batch::left_out(batch, s) {
            continue;
        }
        let [u, v, w] = s.velocity;
        let [p, q, r] = s.rates;
        let nu = [u, v, w, p, q, r];
        let why = |m: String| {
            format!(
                "{} (combined motion: {}; {m})",
                s.case.file,
                s.case.motion.describe()
            )
        };
        let Some(plane) = Plane::of(nu) else {
            excluded.push(why(
                "it mixes the horizontal and vertical planes, and no cross-plane terms are fitted"
                    .into(),
            ));
            continue;
        };
        // Without single-axis sets at its rudder angle the run is a captive-model point,
        // fitted as a total force (`ModelForm::Total`).
        let (single_axis, captive) = match file.damping(nu, s.case.rudder_deg.to_radians()) {
            Ok(t) => (t, None),
            Err(e) => (
                [0.0; 6],
                Some(why(format!("no single-axis prediction: {e}"))),
            ),
        };
        out.push(Point {
            captive,
            gradient: prediction::gradient(file, s.case.rudder_deg, nu),
            record: ManoeuvringPoint {
                run: s.case.file.clone(),
                rudder_deg: s.case.rudder_deg,
                nu,
                tau: s.tau,
                uncertainty: s.uncertainty,
                basis: s.uncertainty_basis(),
                single_axis,
                plane,
                origin: s.origin.clone(),
            },
        });
    }
    out
}

/// The model form of a plane from its points: total forces when none has single-axis sets
/// at its rudder angle (captive-model data), else increments, the captive points then left
/// out with the reason.
fn plane_form(pts: &mut Vec<&Point>, excluded: &mut Vec<String>) -> ModelForm {
    if pts.iter().all(|p| p.captive.is_some()) {
        return ModelForm::Total;
    }
    pts.retain(|p| match &p.captive {
        Some(why) => {
            excluded.push(format!(
                "{why}; the plane's other runs have one, so it is not a captive-model series"
            ));
            false
        }
        None => true,
    });
    ModelForm::Increment
}

/// Fit the combined-motion runs of `batch` against the single-axis fit `file` (its sets,
/// rotational terms and noise model). `None` when the batch has no usable combined run.
pub fn fit_manoeuvring(
    batch: &Batch,
    file: &CoefficientFile,
    excluded: &mut Vec<String>,
) -> Option<Manoeuvring> {
    let points = points_of(batch, file, excluded);
    if points.is_empty() {
        return None;
    }
    let measured = |c: &&ForceComponent| batch.is_measured(**c);
    let family = Plane::ALL
        .iter()
        .map(|pl| {
            let n = points.iter().filter(|p| p.record.plane == *pl).count();
            n * pl.components().iter().filter(measured).count()
        })
        .sum();
    let optional_tests = Plane::ALL
        .iter()
        .filter(|pl| points.iter().any(|p| p.record.plane == **pl))
        .flat_map(|pl| {
            pl.components()
                .iter()
                .filter(measured)
                .map(|c| terms::optional_terms(*pl, *c).len())
        })
        .sum::<usize>()
        .max(1);
    let ctx = Context {
        cfg: &batch.config.fit,
        noise: file.noise_model.as_ref(),
        family,
        optional_tests,
    };
    let mut planes = Vec::new();
    let mut total = Vec::new();
    for plane in Plane::ALL {
        let mut pts: Vec<&Point> = points.iter().filter(|p| p.record.plane == plane).collect();
        let form = plane_form(&mut pts, excluded);
        if form == ModelForm::Total {
            total.push(plane);
        }
        if pts.is_empty() {
            continue;
        }
        let fits: Vec<DerivativeFit> = plane
            .components()
            .iter()
            .filter(measured)
            .filter_map(|&c| fit_component(&ctx, file, &pts, (plane, form), c))
            .collect();
        if !fits.is_empty() {
            planes.push(PlaneFit { plane, form, fits });
        }
    }
    let mut m = Manoeuvring {
        planes,
        // The captive points of an increment plane were left out (`plane_form`).
        points: points
            .into_iter()
            .filter(|p| p.captive.is_none() || total.contains(&p.record.plane))
            .map(|p| p.record)
            .collect(),
        includes_added_mass_coupling: true,
        method: METHOD.into(),
        prime: None,
    };
    let (aft, fore) = batch.hull.extent();
    let length = ctx.cfg.prime_length_m.unwrap_or(fore - aft);
    m.prime = prime::prime(file, &m, length);
    Some(m)
}
