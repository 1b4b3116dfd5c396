//! Which CFD runs next: candidate runs ranked by how much each would shrink one result's
//! Monte Carlo variance.
//!
//! - **A missing grid case** (a speed of the grid, taken over every set of the same axis,
//!   that one set lacks): the run adds the point `x = [nu, nu |nu|]` to each component's
//!   series of that set. With the series' covariance `C` (the file's, inflated where it is)
//!   and the point's variance `s^2 sigma^2` (the noise model at the set's predicted value plus
//!   the run's own uncertainty as the set's nearest point had it, times the series'
//!   inflation `s^2 = tr(C J) / rank`, `J` the information of its points), the covariance
//!   after the run is `C - C x x^T C / (s^2 sigma^2 + x^T C x)` (Sherman-Morrison) and the
//!   result's variance falls by `(g^T C x)^2 / (s^2 sigma^2 + x^T C x)`, `g` its gradient in
//!   the series' coefficients. In the Monte Carlo's own inputs (`C = S S^T`, `xi` along the
//!   columns of `S`) that is `(g_xi . S^T x)^2 / (s^2 sigma^2 + |S^T x|^2)`, with the
//!   gradients of the sensitivity analysis; components add (their series are fitted
//!   independently).
//! - **A pair of drift runs** at `+-beta` and speed `U` (rudder 0, combined motion, the fit's
//!   selection rule needs both signs) where the file has no manoeuvring derivatives: their
//!   fitted derivatives replace the body-lift model, the model-form input `xi_BL ~ U(-1, 1)`
//!   that blends Jorgensen's and Hoerner's lift. The pair measures `xi_BL` with the variance
//!   `1 / sum_c 2 d_c^2 / var_c` over `c = Y, N`, where `d_c` is the change of the
//!   component per unit `xi_BL` at the run's velocity and `var_c` the noise model's variance
//!   at the run's predicted load; the result's variance falls by `g^2 (1/3 - var(xi_BL))`.
//!
//! The prediction is linear in the coefficients (the sensitivity's gradients), holds the
//! noise model fixed, and ignores the small change a new point makes to the other sets
//! through the noise model's re-estimate. Repeats of existing cases are not candidates: a
//! batch holds each case once (`cases.csv` refuses a duplicate).

use super::draw::{Coefficient, Perturbation, Source};
use super::montecarlo::MonteCarlo;
use super::results::{Bench, Quantity};
use super::sensitivity::Sensitivity;
use hydrosim::coefficients::{CoefficientFile, FittedSet, SetSource};
use hydrosim::frame::{Direction, ForceComponent, VelocityAxis};
use hydrosim::lift::Lift;

/// Drift angles of the drift-run candidates, degrees.
pub const DRIFT_DEG: [f64; 4] = [2.5, 5.0, 7.5, 10.0];

/// A CFD run (or pair of runs) that could be added to the batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Candidate {
    /// A case of the grid one set lacks.
    Missing {
        /// Index of the set in the coefficient file.
        set: usize,
        /// Its rudder angle, degrees.
        rudder_deg: f64,
        /// Its velocity axis.
        axis: VelocityAxis,
        /// Its direction.
        direction: Direction,
        /// The missing speed, m/s.
        speed: f64,
    },
    /// A pair of combined-motion runs at drift angles `+-drift_deg`, rudder 0.
    DriftPair {
        /// Speed through the water, m/s.
        speed_mps: f64,
        /// Drift angle, degrees.
        drift_deg: f64,
    },
}

impl Candidate {
    /// The run in words, as `cases.csv` would name it.
    pub fn describe(&self) -> String {
        match *self {
            Candidate::Missing {
                rudder_deg,
                axis,
                direction,
                speed,
                ..
            } => format!(
                "rudder {rudder_deg} deg, {}{direction}, speed {speed}",
                axis.name()
            ),
            Candidate::DriftPair {
                speed_mps,
                drift_deg,
            } => format!("drift +-{drift_deg} deg at {speed_mps} m/s, rudder 0 (two runs)"),
        }
    }
}

/// A candidate with its predicted effect on one result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ranked {
    /// The run.
    pub candidate: Candidate,
    /// Predicted fall of the result's variance, in the result's unit squared.
    pub variance_reduction: f64,
    /// Predicted standard deviation of the result after the run, from the Monte Carlo's.
    pub predicted_sd: f64,
}

/// The candidates for `mc`'s result `s.quantity`, largest predicted reduction first. Only
/// the inputs that `mc` drew count (a fitted-only Monte Carlo ranks only grid cases).
pub fn rank(bench: &Bench, p: &Perturbation, mc: &MonteCarlo, s: &Sensitivity) -> Vec<Ranked> {
    let var = mc.spread(s.quantity).sd.powi(2);
    let drawn = |k: usize| {
        mc.settings
            .sources
            .contains(&p.inputs()[k].coefficient.source())
    };
    let gradient = |k: usize| {
        s.gradient
            .iter()
            .find(|(j, _)| *j == k)
            .map_or(0.0, |(_, g)| *g)
    };
    let mut out = Vec::new();
    if mc.settings.sources.contains(&Source::Fitted) {
        for (candidate, x) in missing_cases(p.nominal_file()) {
            let Candidate::Missing { set, .. } = candidate else {
                continue;
            };
            let reduction =
                series_reduction(p, set, x, &|k| if drawn(k) { gradient(k) } else { 0.0 });
            out.push((candidate, reduction));
        }
    }
    if let Some(k) = p
        .inputs()
        .iter()
        .position(|i| i.coefficient == Coefficient::BodyLift)
        .filter(|&k| drawn(k) && p.nominal_file().manoeuvring.is_none())
    {
        let g = gradient(k);
        let lifts = body_lifts(bench, p);
        for (speed_mps, drift_deg) in drift_cases(p.nominal_file()) {
            let v = lifts
                .as_ref()
                .and_then(|l| drift_pair_variance(p, l, speed_mps, drift_deg));
            if let Some(v) = v {
                let reduction = g * g * (1.0 / 3.0 - v).max(0.0);
                out.push((
                    Candidate::DriftPair {
                        speed_mps,
                        drift_deg,
                    },
                    reduction,
                ));
            }
        }
    }
    let mut ranked: Vec<Ranked> = out
        .into_iter()
        .map(|(candidate, r)| Ranked {
            candidate,
            variance_reduction: r,
            predicted_sd: (var - r).max(0.0).sqrt(),
        })
        .collect();
    ranked.sort_by(|a, b| b.variance_reduction.total_cmp(&a.variance_reduction));
    ranked
}

/// The grid's speeds per axis over every fitted set (absolute values, m/s).
fn grid_speeds(file: &CoefficientFile, axis: VelocityAxis) -> Vec<f64> {
    let mut v: Vec<f64> = file
        .sets
        .iter()
        .filter(|fs| fs.set.axis == axis && fs.source == SetSource::Cfd)
        .flat_map(|fs| fs.points.iter().map(|pt| pt.nu.abs()))
        .collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs().max(1.0));
    v
}

/// Every fitted set's missing grid cases, with the signed velocity of each.
pub fn missing_cases(file: &CoefficientFile) -> Vec<(Candidate, f64)> {
    let mut out = Vec::new();
    for (k, fs) in file.sets.iter().enumerate() {
        if fs.source != SetSource::Cfd {
            continue;
        }
        let s = &fs.set;
        for speed in grid_speeds(file, s.axis) {
            let have = fs
                .points
                .iter()
                .any(|pt| (pt.nu.abs() - speed).abs() <= 1e-9 * speed.max(1.0));
            if !have {
                out.push((
                    Candidate::Missing {
                        set: k,
                        rudder_deg: s.rudder_deg,
                        axis: s.axis,
                        direction: s.direction,
                        speed,
                    },
                    s.direction.sign() * speed,
                ));
            }
        }
    }
    out
}

/// The fall of the result's variance when set `set` gains a point at velocity `nu`, from the
/// gradient along each input (`gradient(k)`, 0 for an input not drawn or not differentiated).
fn series_reduction(p: &Perturbation, set: usize, nu: f64, gradient: &dyn Fn(usize) -> f64) -> f64 {
    let file = p.nominal_file();
    let fs = &file.sets[set];
    let x = [nu, nu * nu.abs()];
    let mut total = 0.0;
    for c in ForceComponent::ALL {
        // The inputs of this series: its columns of S (times the Perturbation's scale).
        let cols: Vec<(usize, [f64; 2])> = p
            .inputs()
            .iter()
            .enumerate()
            .filter(|(_, i)| i.coefficient == Coefficient::Series { set, component: c })
            .filter_map(|(k, i)| i.series_step().map(|st| (k, st.map(|v| v * p.scale))))
            .collect();
        if cols.is_empty() {
            continue;
        }
        let cov = covariance(&cols);
        let s2 = inflation(file, fs, c, &cov);
        let var_point = s2 * point_variance(file, fs, c, nu);
        let sx: Vec<f64> = cols
            .iter()
            .map(|(_, st)| st[0] * x[0] + st[1] * x[1])
            .collect();
        let num: f64 = cols
            .iter()
            .zip(&sx)
            .map(|((k, _), v)| gradient(*k) * v)
            .sum();
        let den = var_point + sx.iter().map(|v| v * v).sum::<f64>();
        if den > 0.0 {
            total += num * num / den;
        }
    }
    total
}

/// `S S^T` of a series' columns.
fn covariance(cols: &[(usize, [f64; 2])]) -> [[f64; 2]; 2] {
    std::array::from_fn(|i| std::array::from_fn(|j| cols.iter().map(|(_, s)| s[i] * s[j]).sum()))
}

/// The variance of a point's value as the fit weighted it: the noise model at `tau` plus
/// the run's own uncertainty times its basis's factor (only the uncertainty without a noise
/// model).
fn point_sigma2(
    file: &CoefficientFile,
    c: ForceComponent,
    tau: f64,
    own: f64,
    basis: hydrosim::coefficients::UncertaintyBasis,
) -> f64 {
    match &file.noise_model {
        Some(m) => {
            let f = m.uncertainty_factor(basis, c.kind());
            m.sigma(c, tau).powi(2) + (f * own).powi(2)
        }
        None => own * own,
    }
}

/// The variance of a new point of set `fs`, component `c`, at velocity `nu`: at the set's
/// predicted value, with the run uncertainty of the set's point nearest in speed.
fn point_variance(file: &CoefficientFile, fs: &FittedSet, c: ForceComponent, nu: f64) -> f64 {
    let i = c.index();
    let tau = fs.set.force(nu)[i];
    let nearest = fs
        .points
        .iter()
        .min_by(|a, b| (a.nu - nu).abs().total_cmp(&(b.nu - nu).abs()));
    let (own, basis) = nearest.map_or((0.0, Default::default()), |pt| {
        (pt.uncertainty[i], pt.basis)
    });
    let v = point_sigma2(file, c, tau, own, basis);
    if v > 0.0 {
        v
    } else {
        fs.stats.get(i).map_or(0.0, |st| st.rmse * st.rmse)
    }
}

/// The series' inflation `tr(C J) / rank`: its covariance over the covariance its points'
/// weights alone give (1 for a consistent series without outlier ambiguity).
fn inflation(
    file: &CoefficientFile,
    fs: &FittedSet,
    c: ForceComponent,
    cov: &[[f64; 2]; 2],
) -> f64 {
    let i = c.index();
    let dropped = fs.stats.get(i).map(|st| &st.dropped);
    let mut j = [[0.0; 2]; 2];
    for pt in &fs.points {
        let out = dropped.is_some_and(|d| {
            d.iter().any(|dp| {
                dp.nu == pt.nu && (dp.value - pt.tau[i]).abs() <= 1e-12 * dp.value.abs().max(1.0)
            })
        });
        let w = point_sigma2(file, c, pt.tau[i], pt.uncertainty[i], pt.basis);
        if out || w <= 0.0 {
            continue;
        }
        let x = [pt.nu, pt.nu * pt.nu.abs()];
        for a in 0..2 {
            for b in 0..2 {
                j[a][b] += x[a] * x[b] / w;
            }
        }
    }
    let rank = (0..2).filter(|&a| cov[a][a] > 0.0).count();
    let tr: f64 = (0..2)
        .map(|a| (0..2).map(|b| cov[a][b] * j[b][a]).sum::<f64>())
        .sum();
    if rank == 0 || tr.is_nan() || tr <= 0.0 {
        1.0
    } else {
        tr / rank as f64
    }
}

/// The drift-pair candidates: every speed of the rudder-0 surge set, at [`DRIFT_DEG`].
fn drift_cases(file: &CoefficientFile) -> Vec<(f64, f64)> {
    let speeds: Vec<f64> = file
        .sets
        .iter()
        .filter(|fs| {
            fs.set.axis == VelocityAxis::U
                && fs.set.rudder_deg == 0.0
                && fs.source == SetSource::Cfd
                && fs.set.direction == Direction::Positive
        })
        .flat_map(|fs| fs.points.iter().map(|pt| pt.nu))
        .collect();
    speeds
        .iter()
        .flat_map(|&u| DRIFT_DEG.map(|b| (u, b)))
        .collect()
}

/// Jorgensen's and Hoerner's lift of the bench's surface run (None: it has none), the two
/// ends of the body-lift input.
fn body_lifts(bench: &Bench, p: &Perturbation) -> Option<(Lift, Lift)> {
    let k = bench.index(super::results::RunKind::Turn)?;
    let zero = vec![0.0; p.inputs().len()];
    let lift_at = |share: f64| {
        let mut d = p.apply(&zero);
        d.hoerner_share = Some(share);
        bench.model(k, &d).ok().map(|m| m.lift().clone())
    };
    Some((lift_at(0.0)?, lift_at(1.0)?))
}

/// The variance of `xi_BL` a pair of drift runs at `+-drift_deg` and `speed_mps` measures
/// (None: the bench has no surface run to take the lift model from).
fn drift_pair_variance(
    p: &Perturbation,
    (j, h): &(Lift, Lift),
    speed_mps: f64,
    drift_deg: f64,
) -> Option<f64> {
    let b = drift_deg.to_radians();
    let nu = [speed_mps * b.cos(), speed_mps * b.sin(), 0.0, 0.0, 0.0, 0.0];
    let (fj, fh) = (j.force(nu, 0.0), h.force(nu, 0.0));
    let file = p.nominal_file();
    let damping = file.damping(nu, 0.0).ok()?;
    let mut info = 0.0;
    for c in [ForceComponent::Y, ForceComponent::N] {
        let i = c.index();
        // xi_BL = -1 is Jorgensen's lift (share 0), +1 Hoerner's: d per unit xi.
        let d = 0.5 * (fh[i] - fj[i]);
        let tau = damping[i] + 0.5 * (fh[i] + fj[i]);
        let var = point_sigma2(file, c, tau, 0.0, Default::default());
        if var > 0.0 {
            info += 2.0 * d * d / var;
        }
    }
    (info > 0.0).then(|| 1.0 / info)
}

/// The top `n` candidates as a Markdown table, for the result `q` with the Monte Carlo's
/// standard deviation `sd`.
pub fn table(q: Quantity, sd: f64, ranked: &[Ranked], n: usize) -> String {
    let mut s = format!(
        "| rank | candidate | predicted sd of {} after it ({}) | fall of the variance |\n|---:|---|---:|---:|\n",
        q.name(),
        q.unit()
    );
    for (i, r) in ranked.iter().take(n).enumerate() {
        let share = if sd > 0.0 {
            r.variance_reduction / (sd * sd)
        } else {
            0.0
        };
        s += &format!(
            "| {} | {} | {:.4} | {:.1} % |\n",
            i + 1,
            r.candidate.describe(),
            r.predicted_sd,
            100.0 * share
        );
    }
    s
}
