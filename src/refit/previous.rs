//! A previous coefficient file's points as samples, so that a refit fits them again beside
//! the new batch's runs: every set's `points` and the manoeuvring section's `points` carry
//! the run, the body velocity, the converged values, their uncertainties, their basis and
//! (from this version on) their print precision.

use crate::batch::config::{BatchConfig, VelocityMeaning};
use crate::batch::frame::FrameMap;
use crate::batch::manifest::{Case, Motion};
use crate::batch::{files::glob_match, InputFile, RunFormat, Sample, Status};
use hydrosim::coefficients::{CoefficientFile, PointOrigin, SetSource, UncertaintyBasis};
use hydrosim::frame::{Direction, ForceComponent, Vec3};
use std::path::Path;

/// The status and format that give a point's basis back (`Sample::uncertainty_basis`).
fn status_of(basis: UncertaintyBasis) -> (Status, RunFormat) {
    match basis {
        UncertaintyBasis::Bound => (Status::Unchecked, RunFormat::ForceReport),
        UncertaintyBasis::Prints => (Status::Converged, RunFormat::ForceReport),
        UncertaintyBasis::History => (Status::Converged, RunFormat::ReportFile),
    }
}

/// The combined motion of a body velocity and rates (the inverse of `Motion::velocity`).
fn motion_of(v: Vec3, rates: Vec3) -> (f64, Motion) {
    let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let beta = if speed > 0.0 {
        (v[1] / speed).asin()
    } else {
        0.0
    };
    let motion = Motion {
        drift_deg: beta.to_degrees(),
        attack_deg: v[2].atan2(v[0]).to_degrees(),
        yaw_rate_rad_s: rates[2],
        pitch_rate_rad_s: rates[1],
    };
    (speed, motion)
}

/// The batch of the points of `prev` that carry no origin: the first batch of its refit
/// chain, or its own batch when it is a plain fit.
pub fn root_batch(prev: &CoefficientFile) -> &str {
    prev.provenance
        .refit
        .as_ref()
        .and_then(|r| r.previous.first())
        .map_or(prev.provenance.batch.as_str(), |p| p.batch.as_str())
}

/// The inputs of the previous file's first batch that a run name covers (its `;`-separated
/// files, exact or as patterns); continuation files are not linked.
fn inputs_of(run: &str, prev: &CoefficientFile) -> Vec<InputFile> {
    let parts: Vec<&str> = run.split(';').map(str::trim).collect();
    let root = root_batch(prev);
    prev.provenance
        .inputs
        .iter()
        .filter(|i| i.batch.as_deref().is_none_or(|b| b == root))
        .filter(|i| parts.iter().any(|p| *p == i.file || glob_match(p, &i.file)))
        .map(|i| InputFile {
            file: i.file.clone(),
            sha256: i.sha256.clone(),
        })
        .collect()
}

/// Everything a point has, in the shape of a run's sample.
struct PointData<'a> {
    run: &'a str,
    rudder_deg: f64,
    velocity: Vec3,
    rates: Vec3,
    tau: [f64; 6],
    uncertainty: [f64; 6],
    precision: [f64; 6],
    basis: UncertaintyBasis,
    origin: Option<&'a PointOrigin>,
    /// A manoeuvring section's point (else a set's, along one axis).
    combined: bool,
}

/// One point as a sample: its case in the new batch's CFD axes, its values, and where it
/// came from (its origin, or the previous file's first batch when it has none).
fn sample_of(
    p: PointData,
    prev: &CoefficientFile,
    path: &Path,
    cfg: &BatchConfig,
    frame: &FrameMap,
) -> Sample {
    let (speed, motion) = if p.combined {
        motion_of(p.velocity, p.rates)
    } else {
        (p.velocity.iter().map(|x| x.abs()).sum(), Motion::default())
    };
    // The inflow (or the body velocity) along the forward motion, in CFD axes.
    let forward = if motion.drift_deg != 0.0 || motion.attack_deg != 0.0 {
        [p.velocity[0].signum(), 0.0, 0.0]
    } else {
        p.velocity
    };
    let sign = match cfg.velocity {
        VelocityMeaning::Inflow => -1.0,
        VelocityMeaning::Body => 1.0,
    };
    let cfd = frame.to_cfd(forward.map(|x| sign * x)).0;
    let k = (0..3)
        .max_by(|&a, &b| cfd[a].abs().total_cmp(&cfd[b].abs()))
        .unwrap_or(0);
    let (status, format) = status_of(p.basis);
    let inputs = match p.origin {
        Some(o) => o
            .inputs
            .iter()
            .map(|i| InputFile {
                file: i.file.clone(),
                sha256: i.sha256.clone(),
            })
            .collect(),
        None => inputs_of(p.run, prev),
    };
    let batch = p.origin.map_or(root_batch(prev), |o| &o.batch);
    Sample {
        case: Case {
            line: 0,
            file: p.run.to_string(),
            path: path.to_path_buf(),
            files: Vec::new(),
            rudder_deg: p.rudder_deg,
            axis: crate::batch::frame::CfdAxis::ALL[k],
            direction: Direction::of(cfd[k]),
            speed_mps: speed,
            motion,
        },
        format,
        inputs,
        velocity: p.velocity,
        rates: p.rates,
        tau: p.tau,
        uncertainty: p.uncertainty,
        precision: p.precision,
        measured: ForceComponent::ALL.map(|c| !prev.absent.contains(&c)),
        stats: Default::default(),
        rel_half_range: 0.0,
        rel_drift: 0.0,
        rel_uncertainty: 0.0,
        status,
        notes: vec![format!("point of {} (batch {batch})", path.display())],
        segment: Default::default(),
        origin: p.origin.cloned(),
        parts: Vec::new(),
    }
}

/// Refuse a previous file with a fitted set that records no points (files before version 2
/// kept only coefficients): a refit fits every previous point again, so such a set would be
/// lost from the output without a word.
pub fn check_has_points(prev: &CoefficientFile, path: &Path) -> crate::error::Result<()> {
    let bare: Vec<String> = prev
        .sets
        .iter()
        .enumerate()
        .filter(|(_, s)| s.source == SetSource::Cfd && s.points.is_empty())
        .map(|(k, s)| {
            format!(
                "$.sets[{k}] (rudder {} deg, {}{})",
                s.set.rudder_deg,
                s.set.axis.name(),
                s.set.direction.symbol()
            )
        })
        .collect();
    if bare.is_empty() {
        return Ok(());
    }
    Err(crate::error::Error::invalid(
        path,
        None,
        format!(
            "{} fitted set(s) record no points ({}{}): a refit fits the previous points again, and these sets would be lost; fit the batches together instead (one folder holding both manifests' runs)",
            bare.len(),
            bare[..bare.len().min(3)].join(", "),
            if bare.len() > 3 { ", ..." } else { "" }
        ),
    ))
}

/// Every point of `prev` (read from `path`) as a sample: the sets' points (borrowed sets
/// have none) and the manoeuvring section's, in the file's order.
pub fn samples(
    prev: &CoefficientFile,
    path: &Path,
    cfg: &BatchConfig,
    frame: &FrameMap,
) -> Vec<Sample> {
    let mut out = Vec::new();
    for set in prev.sets.iter().filter(|s| s.source == SetSource::Cfd) {
        for p in &set.points {
            let mut velocity = [0.0; 3];
            velocity[set.set.axis.index()] = p.nu;
            let data = PointData {
                run: &p.run,
                rudder_deg: set.set.rudder_deg,
                velocity,
                rates: [0.0; 3],
                tau: p.tau,
                uncertainty: p.uncertainty,
                precision: p.precision,
                basis: p.basis,
                origin: p.origin.as_ref(),
                combined: false,
            };
            out.push(sample_of(data, prev, path, cfg, frame));
        }
    }
    for p in prev.manoeuvring.iter().flat_map(|m| m.points.iter()) {
        let data = PointData {
            run: &p.run,
            rudder_deg: p.rudder_deg,
            velocity: [p.nu[0], p.nu[1], p.nu[2]],
            rates: [p.nu[3], p.nu[4], p.nu[5]],
            tau: p.tau,
            uncertainty: p.uncertainty,
            precision: [0.0; 6],
            basis: p.basis,
            origin: p.origin.as_ref(),
            combined: true,
        };
        out.push(sample_of(data, prev, path, cfg, frame));
    }
    out
}
