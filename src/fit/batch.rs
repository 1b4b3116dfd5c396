//! The fit of a whole batch: the points grouped by set (rudder angle, velocity axis,
//! direction), every series fitted, the noise model alternated with the weighted fits, and
//! sets without data in one direction borrowed from the other.

use super::noise::{alternate, KnownNoise, Residual};
use super::series::{fit_series_weighted, Term};
use crate::batch::{Batch, Sample, Status};
use crate::error::{Error, Result};
use crate::fit_config::{FitConfig, Weighting, ZeroTerm};
use hydrosim::coefficients::{
    DampingSet, FittedSet, NoiseModel, PointOrigin, PointRecord, SetSource, TermStats,
    UncertaintyBasis,
};
use hydrosim::frame::{Direction, ForceComponent, VelocityAxis};
use std::collections::BTreeMap;

/// What a fit of a batch produced, besides the file.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct FitSummary {
    /// Rudder angle and axis combinations with no usable run in either direction.
    pub missing: Vec<String>,
    /// Sets copied from the opposite direction.
    pub borrowed: Vec<String>,
    /// Runs left out (not converged).
    pub excluded: Vec<String>,
    /// Runs fitted whose convergence was not confirmed (status `unchecked` or `uncertain`),
    /// with their status: the fit's leave-one-out test is their check.
    pub used_unconfirmed: Vec<String>,
}

/// The key of a set: rudder angle (micro-degrees, for exact comparison), velocity axis and
/// direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct SetKey {
    /// Rudder angle, micro-degrees.
    pub rudder_udeg: i64,
    /// The body-velocity axis of the set.
    pub axis: VelocityAxis,
    /// The sign of the velocity.
    pub direction: Direction,
}

impl SetKey {
    /// Rudder angle, degrees.
    pub fn rudder_deg(&self) -> f64 {
        self.rudder_udeg as f64 / 1e6
    }
}

/// One point of a set: the velocity component and the body-frame forces of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct SetPoint {
    /// The run, as the manifest names its file(s).
    pub run: String,
    /// Body velocity component `nu_j` along the set's axis, m/s.
    pub nu: f64,
    /// `[X Y Z K M N]`, N and N m, body frame about CO.
    pub tau: [f64; 6],
    /// Standard uncertainty of each value from the run's history, N and N m.
    pub uncertainty: [f64; 6],
    /// Print precision of each value as a standard uncertainty, N and N m.
    pub precision: [f64; 6],
    /// How `uncertainty` was obtained.
    pub basis: UncertaintyBasis,
    /// The point's batch and files (refits only).
    pub origin: Option<PointOrigin>,
}

/// The points of a batch grouped by set, each set sorted by |nu|.
pub type Groups = BTreeMap<SetKey, Vec<SetPoint>>;

/// What one pass of fits over all sets gives.
struct Pass {
    /// The fitted sets (borrowed ones included).
    sets: Vec<FittedSet>,
    /// Rudder angle and axis combinations without runs.
    missing: Vec<String>,
    /// Sets borrowed from the opposite direction.
    borrowed: Vec<String>,
    /// Every kept point's (component index, residual), for the noise model.
    residuals: Vec<(ForceComponent, Residual)>,
}

/// Whether the fits leave a run out for its convergence status (`[convergence]`
/// `exclude_non_converged`, `use_unchecked`, `use_uncertain`).
pub fn left_out(batch: &Batch, s: &Sample) -> bool {
    let conv = &batch.config.convergence;
    match s.status {
        Status::Converged => false,
        Status::NotConverged => conv.exclude_non_converged,
        Status::Unchecked => !conv.use_unchecked,
        Status::Uncertain => !conv.use_uncertain,
    }
}

/// Group the usable samples of a batch by set; the excluded runs go to `summary.excluded`,
/// the used ones whose convergence is not confirmed to `summary.used_unconfirmed`.
pub fn group(batch: &Batch, summary: &mut FitSummary) -> Result<Groups> {
    let mut groups: Groups = BTreeMap::new();
    for s in &batch.samples {
        if left_out(batch, s) {
            summary
                .excluded
                .push(format!("{} ({})", s.case.file, s.status.name()));
            continue;
        }
        if s.status != Status::Converged {
            summary
                .used_unconfirmed
                .push(format!("{} ({})", s.case.file, s.status.name()));
        }
        if s.case.motion.is_combined() {
            // Fitted into manoeuvring derivatives against these sets (`fit::manoeuvring`).
            continue;
        }
        let nz: Vec<usize> = (0..3).filter(|&k| s.velocity[k] != 0.0).collect();
        let [j] = nz[..] else {
            return Err(Error::invalid(
                &s.case.path,
                None,
                format!(
                    "expected a body velocity along one axis, found {:?}",
                    s.velocity
                ),
            ));
        };
        let axis = VelocityAxis::from_index(j).expect("axis index");
        let v = s.velocity[j];
        let key = SetKey {
            rudder_udeg: (s.case.rudder_deg * 1e6).round() as i64,
            axis,
            direction: Direction::of(v),
        };
        groups.entry(key).or_default().push(SetPoint {
            run: s.case.file.clone(),
            nu: v,
            tau: s.tau,
            uncertainty: s.uncertainty,
            precision: s.precision,
            basis: s.uncertainty_basis(),
            origin: s.origin.clone(),
        });
    }
    for pts in groups.values_mut() {
        pts.sort_by(|a, b| a.nu.abs().total_cmp(&b.nu.abs()));
    }
    Ok(groups)
}

/// What the fits of a batch share: the settings, the terms fixed at 0 and the components
/// measured.
struct Plan<'a> {
    cfg: &'a FitConfig,
    zero: &'a [ZeroTerm],
    measured: [bool; 6],
}

/// How a component of a set is fitted.
fn term_of(i: usize, axis: VelocityAxis, plan: &Plan) -> Term {
    let c = ForceComponent::from_index(i).expect("component index");
    if plan.zero.iter().any(|z| (z.component, z.axis) == (c, axis)) || !plan.measured[i] {
        Term::FixedZero
    } else if i == axis.index() {
        Term::Diagonal
    } else {
        Term::Cross
    }
}

/// Whether a series carries no information about the noise: every value exactly 0 or
/// within its print precision of 0.
fn trivial(pts: &[SetPoint], i: usize) -> bool {
    pts.iter().all(|p| p.tau[i].abs() <= p.precision[i])
}

/// Fit the six series of one set.
fn fit_set(
    key: SetKey,
    pts: &[SetPoint],
    plan: &Plan,
    weighting: Option<(&NoiseModel, &[f64; 6], usize)>,
    residuals: &mut Vec<(ForceComponent, Residual)>,
) -> FittedSet {
    let nu: Vec<f64> = pts.iter().map(|p| p.nu).collect();
    let mut lin = [0.0; 6];
    let mut quad = [0.0; 6];
    let mut stats: Vec<TermStats> = Vec::new();
    for c in ForceComponent::ALL {
        let i = c.index();
        let y: Vec<f64> = pts.iter().map(|p| p.tau[i]).collect();
        // Each run's own uncertainty times its basis' factor in the model.
        let u: Vec<f64> = pts
            .iter()
            .map(|p| {
                let f = weighting.map_or(1.0, |(m, _, _)| m.uncertainty_factor(p.basis, c.kind()));
                f * p.uncertainty[i]
            })
            .collect();
        let basis: Vec<UncertaintyBasis> = pts.iter().map(|p| p.basis).collect();
        let sigma = |t: f64| weighting.map_or(1.0, |(m, floor, _)| m.sigma(c, t).max(floor[i]));
        let known = weighting.map(|(m, _, family)| KnownNoise {
            sigma: &sigma,
            uncertainty: &u,
            basis: &basis,
            dof: m.dof,
            family,
        });
        let term = term_of(i, key.axis, plan);
        let f = fit_series_weighted(&nu, &y, term, plan.cfg, known.as_ref());
        lin[i] = f.beta[0];
        quad[i] = f.beta[1];
        if !trivial(pts, i) {
            residuals.extend(f.residuals.iter().map(|r| (c, *r)));
        }
        stats.push(f.stats);
    }
    FittedSet {
        set: DampingSet {
            rudder_deg: key.rudder_deg(),
            axis: key.axis,
            direction: key.direction,
            linear: lin,
            quadratic: quad,
        },
        source: SetSource::Cfd,
        stats,
        points: pts
            .iter()
            .map(|p| PointRecord {
                run: p.run.clone(),
                nu: p.nu,
                tau: p.tau,
                uncertainty: p.uncertainty,
                basis: p.basis,
                precision: p.precision,
                origin: p.origin.clone(),
            })
            .collect(),
    }
}

/// Fit every set once, weighted by `noise` when given.
fn fit_sets(groups: &Groups, plan: &Plan, noise: Option<&NoiseModel>) -> Pass {
    let mut rudders: Vec<i64> = groups.keys().map(|k| k.rudder_udeg).collect();
    rudders.dedup();
    let (mut missing, mut borrowed, mut residuals) = (Vec::new(), Vec::new(), Vec::new());
    // Smallest standard deviation used: 1e-9 of the batch's largest |tau| of the kind, so
    // that a zero floor never gives an infinite weight.
    let mut scale = [0.0f64; 2];
    for pts in groups.values() {
        for p in pts {
            for c in ForceComponent::ALL {
                let k = c.kind().index();
                scale[k] = scale[k].max(p.tau[c.index()].abs());
            }
        }
    }
    let family = 6 * groups.values().map(Vec::len).sum::<usize>();
    let floor: [f64; 6] =
        ForceComponent::ALL.map(|c| (1e-9 * scale[c.kind().index()]).max(f64::MIN_POSITIVE));
    let weighting = noise.map(|m| (m, &floor, family));
    let mut sets = Vec::new();
    for &r in &rudders {
        for axis in VelocityAxis::ALL {
            let key = |direction| SetKey {
                rudder_udeg: r,
                axis,
                direction,
            };
            let pos = groups.get(&key(Direction::Positive));
            let neg = groups.get(&key(Direction::Negative));
            if pos.is_none() && neg.is_none() {
                missing.push(format!(
                    "rudder {} deg, axis {axis}: no runs",
                    r as f64 / 1e6
                ));
                continue;
            }
            let mut fitted: Vec<FittedSet> = Vec::new();
            for (dir, pts) in [(Direction::Positive, pos), (Direction::Negative, neg)] {
                let Some(pts) = pts else { continue };
                fitted.push(fit_set(key(dir), pts, plan, weighting, &mut residuals));
            }
            if fitted.len() == 1 {
                let mut other = fitted[0].clone();
                other.set.direction = other.set.direction.opposite();
                other.source = SetSource::OtherDirection;
                other.stats = Vec::new();
                other.points = Vec::new();
                borrowed.push(format!(
                    "rudder {} deg, axis {axis}, direction {}: no runs, using direction {}",
                    r as f64 / 1e6,
                    other.set.direction,
                    fitted[0].set.direction
                ));
                fitted.push(other);
                fitted.sort_by_key(|f| f.set.direction);
            }
            sets.extend(fitted);
        }
    }
    Pass {
        sets,
        missing,
        borrowed,
        residuals,
    }
}

/// Lower bounds of the noise model's floors: the median print precision (as a standard
/// uncertainty) of the non-zero force and moment values of the batch.
fn floor_bounds(groups: &Groups) -> [f64; 2] {
    let mut p: [Vec<f64>; 2] = Default::default();
    for pts in groups.values() {
        for pt in pts {
            for c in ForceComponent::ALL {
                if pt.tau[c.index()] != 0.0 {
                    p[c.kind().index()].push(pt.precision[c.index()]);
                }
            }
        }
    }
    p.map(|mut v| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(0.0)
    })
}

/// The fitted sets of a batch, sorted by rudder angle (descending), axis and direction,
/// with the noise model that weighted them (`None`: ordinary least squares).
pub struct BatchFit {
    /// The sets.
    pub sets: Vec<FittedSet>,
    /// The pooled noise model.
    pub noise_model: Option<NoiseModel>,
    /// Missing, borrowed and excluded runs and sets.
    pub summary: FitSummary,
    /// The points each set was fitted from.
    pub groups: Groups,
}

/// Fit every set of a batch.
pub fn fit_groups(batch: &Batch) -> Result<BatchFit> {
    let cfg = &batch.config.fit;
    let mut summary = FitSummary::default();
    let groups = group(batch, &mut summary)?;
    let plan = Plan {
        cfg,
        zero: &cfg.zero,
        measured: std::array::from_fn(|i| batch.is_measured(ForceComponent::ALL[i])),
    };
    let mut pass = fit_sets(&groups, &plan, None);
    let mut noise_model = None;
    if cfg.weighting == Weighting::Pooled {
        noise_model = alternate(pass.residuals.clone(), floor_bounds(&groups), |m| {
            pass = fit_sets(&groups, &plan, Some(m));
            pass.residuals.clone()
        });
    }
    summary.missing = pass.missing;
    summary.borrowed = pass.borrowed;
    let mut sets = pass.sets;
    sets.sort_by(|a, b| {
        a.set
            .rudder_deg
            .total_cmp(&b.set.rudder_deg)
            .reverse()
            .then(a.set.axis.cmp(&b.set.axis))
            .then(a.set.direction.cmp(&b.set.direction))
    });
    Ok(BatchFit {
        sets,
        noise_model,
        summary,
        groups,
    })
}
