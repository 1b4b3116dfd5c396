//! One run reduced to a [`Sample`]: its files read (one or several, each with its
//! continuation files; [`super::histories`]), each component's window, converged value and
//! uncertainty ([`super::convergence`]), the run judged, and the values moved to the body
//! frame about CO.
//!
//! A run may be spread over several files (one report definition per file, as Fluent's
//! report files are often set up: `drag-rfile.out`, `lift-rfile.out`); each component must
//! come from exactly one of them. Only the components `batch.toml` declares `measured` are
//! read.

use super::columns::{self, COMPONENTS};
use super::config::{BatchConfig, VelocityMeaning};
use super::convergence::{window_stats_by, WindowRule, WindowStats};
use super::files::DirIndex;
use super::frame::{CfdVec, FrameMap};
use super::histories::Histories;
use super::judge::{judge, pool_print_spread, status_of, Values};
use super::sample::{InputFile, RunFormat, Sample, Segment, Status};
use super::segment::last_segment;
use super::solvers::read_part;
use crate::error::{Error, Result};
use hydrosim::frame::{cross, ForceComponent, Vec3};
use std::path::Path;

/// The CFD components (fx .. mz) that the measured body components need.
fn needed_cfd(cfg: &BatchConfig, frame: &FrameMap) -> [bool; 6] {
    let mut need = [false; 6];
    for c in &cfg.measured {
        // The CFD force or moment components (same kind) whose axes map to this one.
        let (base, axis) = (3 * c.kind().index(), c.index() % 3);
        need[base + frame.index[axis]] = true;
    }
    need
}

/// Read every file of a run and add up their histories: the run's format (its first
/// file's), its inputs with their SHA-256, and the histories.
fn read_run(
    dir: &Path,
    case: &super::manifest::Case,
    cfg: &BatchConfig,
    index: &mut DirIndex,
) -> Result<(RunFormat, Vec<InputFile>, Histories)> {
    let names: Vec<String> = case
        .files
        .iter()
        .map(|p| p.strip_prefix(dir).unwrap_or(p).display().to_string())
        .collect();
    let mut inputs = Vec::new();
    let mut h = Histories::default();
    let mut format = RunFormat::ReportFile;
    for (k, p) in case.files.iter().enumerate() {
        let (f, part) = read_part(dir, p, k, cfg, index, &mut inputs)?;
        if k == 0 {
            format = f;
        }
        h.seen.extend(part.seen);
        h.notes.extend(part.notes);
        h.centre = h.centre.or(part.centre);
        h.parts.extend(part.parts);
        h.add(part.comps, &names, &case.path)?;
    }
    if case.files.len() > 1 {
        h.notes.push(format!("{} files", case.files.len()));
    }
    Ok((format, inputs, h))
}

/// What a run's windows give: per needed CFD component its window statistics and raw value
/// (the window mean, or the chosen print), whether the values are a history or
/// force-report prints, and the segment that was judged.
struct Windows {
    stats: [Option<WindowStats>; 6],
    raw: [f64; 6],
    values: Values,
    segment: Segment,
    /// Each part's window means (CFD frame), over the windows of the totals.
    parts: Vec<(crate::openfoam::LoadPart, [f64; 6])>,
}

/// The mean of each part's components over the window the total's component got (its
/// history shares the total's x).
fn part_means(
    parts: &[super::histories::PartHistories],
    stats: &[Option<WindowStats>; 6],
) -> Vec<(crate::openfoam::LoadPart, [f64; 6])> {
    parts
        .iter()
        .map(|p| {
            let means = std::array::from_fn(|c| match (&p.comps[c], stats[c]) {
                (Some(h), Some(s)) if s.start < h.y.len() => {
                    let w = &h.y[s.start..(s.start + s.n).min(h.y.len())];
                    w.iter().sum::<f64>() / w.len().max(1) as f64
                }
                _ => 0.0,
            });
            (p.part, means)
        })
        .collect()
}

/// The windows of every needed CFD component within the run's last steady segment.
fn windows(h: &mut Histories, need: [bool; 6], cfg: &BatchConfig, path: &Path) -> Result<Windows> {
    let conv = &cfg.convergence;
    let (segment, starts) = last_segment(h, need, cfg);
    let mut stats: [Option<WindowStats>; 6] = Default::default();
    let mut raw = [0.0; 6];
    let mut values = Values::History;
    for c in 0..6 {
        if !need[c] {
            continue;
        }
        // Each history is dropped once its window is found: a run of 10^6 rows then holds
        // fewer of them at a time.
        let Some(hist) = h.comps[c].take() else {
            return Err(columns::missing_column(c, &h.seen, path));
        };
        if hist.prints {
            values = Values::Prints;
        }
        let (fraction, min_samples, rule) = if hist.prints {
            (1.0, 1, WindowRule::FixedWindow)
        } else {
            (conv.window_fraction, conv.min_samples, conv.rule)
        };
        let mut s = window_stats_by(&hist.x, &hist.y, rule, fraction, min_samples, starts[c])
            .ok_or_else(|| Error::format(path, None, format!("no values for {}", COMPONENTS[c])))?;
        if let Some(v) = hist.value {
            // One print is the value: its uncertainty is the spread of the prints (or the
            // print precision alone for a single print).
            s.uncertainty = s.std.max(s.precision);
            raw[c] = v;
        } else {
            raw[c] = s.mean;
        }
        stats[c] = Some(s);
    }
    let parts = part_means(&h.parts, &stats);
    Ok(Windows {
        stats,
        raw,
        values,
        segment,
        parts,
    })
}

/// The centre the run's moments are about, CFD coordinates, m: the one its files print (a
/// force report's `Moment Center`), else `[moments] centre_m`, else the CFD origin. A force
/// report whose moments print no centre is taken with `centre_m` only when `batch.toml`
/// sets it (and says so in the notes), and refused otherwise: a report always prints one,
/// and guessing the origin would move every moment by an unknown lever arm.
fn moment_centre(
    format: RunFormat,
    printed: Option<[f64; 3]>,
    has_moments: bool,
    cfg: &BatchConfig,
    path: &Path,
    notes: &mut Vec<String>,
) -> Result<[f64; 3]> {
    if let Some(c) = printed {
        return Ok(c);
    }
    if format.prints_its_centre() && has_moments {
        let Some(c) = cfg.moments.centre_m else {
            return Err(Error::format(
                path,
                None,
                "its moments carry no centre, no 'Moment Center (x y z)' (a force report) or '# CofR' (OpenFOAM), and batch.toml sets no [moments] centre_m: expected one of them (the moments cannot be moved to CO without it)",
            ));
        };
        notes.push(format!(
            "moment centre {c:?} m from batch.toml's [moments] centre_m: the report prints none"
        ));
        return Ok(c);
    }
    Ok(cfg.moments.centre_m.unwrap_or([0.0; 3]))
}

/// Read one run and reduce it to a sample.
pub(super) fn extract(
    dir: &Path,
    case: super::manifest::Case,
    cfg: &BatchConfig,
    frame: &FrameMap,
    index: &mut DirIndex,
    z_trend: f64,
) -> Result<Sample> {
    let path = case.path.clone();
    let (format, inputs, mut h) = read_run(dir, &case, cfg, index)?;
    let Windows {
        mut stats,
        raw,
        values,
        segment,
        parts,
    } = windows(&mut h, needed_cfd(cfg, frame), cfg, &path)?;
    let verdict = judge(&stats, values, cfg, z_trend);
    // Prints that oscillate beyond the tolerance are bounded per component by their own
    // range (`status_of`): pooling one component's oscillation into the others would bury
    // their values.
    if values == Values::Prints && verdict.status == Status::Converged {
        pool_print_spread(&mut stats, verdict.f_scale, verdict.m_scale);
    }
    let mut notes = h.notes;
    if !segment.steps.is_empty() {
        notes.push(format!(
            "judged after the last level change: steps at {} {}",
            segment.index_word(),
            segment.describe()
        ));
    }
    let status = status_of(&mut stats, &verdict, values, cfg, &segment, &mut notes);
    let u_raw: [f64; 6] = std::array::from_fn(|c| stats[c].map_or(0.0, |s| s.uncertainty));
    let p_raw: [f64; 6] = std::array::from_fn(|c| stats[c].map_or(0.0, |s| s.precision));
    let has_moments = stats[3..].iter().any(Option::is_some);
    let centre_cfd = moment_centre(format, h.centre, has_moments, cfg, &path, &mut notes)?;
    let r_c = frame.point_to_body(CfdVec(centre_cfd));
    let body = to_body(raw, u_raw, r_c, frame, cfg, &path)?;
    let precision = to_body(raw, p_raw, r_c, frame, cfg, &path)?.1;
    let parts = parts_to_body(parts, r_c, frame, cfg, &path)?;
    let (velocity, rates) = body_motion(dir, &case, cfg, frame)?;
    let measured = std::array::from_fn(|i| cfg.is_measured(ForceComponent::ALL[i]));
    Ok(Sample {
        case,
        format,
        inputs,
        velocity,
        rates,
        tau: body.0,
        uncertainty: body.1,
        precision,
        measured,
        stats: stats.map(Option::unwrap_or_default),
        rel_half_range: verdict.rel_half_range,
        rel_drift: verdict.rel_drift,
        // After `status_of`: an unchecked or uncertain print's bound is its uncertainty.
        rel_uncertainty: stats
            .iter()
            .enumerate()
            .filter_map(|(c, st)| {
                let scale =
                    [verdict.f_scale, verdict.m_scale][ForceComponent::ALL[c].kind().index()];
                st.map(|st| st.uncertainty / scale)
            })
            .fold(verdict.rel_uncertainty, f64::max),
        status,
        notes,
        segment,
        origin: None,
        parts,
    })
}

/// The parts' window means in the body frame about CO, each moment moved with its part's
/// own force.
fn parts_to_body(
    parts: Vec<(crate::openfoam::LoadPart, [f64; 6])>,
    r_c: Vec3,
    frame: &FrameMap,
    cfg: &BatchConfig,
    path: &Path,
) -> Result<Vec<super::sample::LoadParts>> {
    parts
        .into_iter()
        .map(|(part, means)| {
            Ok(super::sample::LoadParts {
                part,
                tau: to_body(means, [0.0; 6], r_c, frame, cfg, path)?.0,
            })
        })
        .collect()
}

/// The run's body velocity relative to the water (m/s) and rotation rates (rad/s), body
/// frame: the inflow (or body velocity) of its axis and direction, or for a combined-motion
/// run its motion at the resultant speed, whose forward motion must be ahead along body x.
fn body_motion(
    dir: &Path,
    case: &super::manifest::Case,
    cfg: &BatchConfig,
    frame: &FrameMap,
) -> Result<(Vec3, Vec3)> {
    let mut v_cfd = [0.0; 3];
    v_cfd[case.axis.index()] = case.direction.sign() * case.speed_mps;
    let v_b = frame.to_body(CfdVec(v_cfd));
    let velocity = match cfg.velocity {
        VelocityMeaning::Inflow => v_b.map(|v| if v == 0.0 { 0.0 } else { -v }),
        VelocityMeaning::Body => v_b,
    };
    let rates = [0.0; 3];
    if case.motion.is_combined() {
        // The row's inflow is the forward motion: it must be ahead along body x.
        if !(velocity[0] > 0.0 && velocity[1] == 0.0 && velocity[2] == 0.0) {
            return Err(Error::invalid(
                dir.join("cases.csv"),
                Some(case.line),
                format!(
                    "a combined-motion run ({}) needs its axis and direction to be the forward motion (body u > 0), found body velocity {velocity:?} from axis {}{}",
                    case.motion.describe(),
                    case.axis,
                    case.direction.symbol()
                ),
            ));
        }
        return Ok(case.motion.velocity(case.speed_mps));
    }
    Ok((velocity, rates))
}

/// Rotate CFD-frame values and their uncertainties to the body frame and move the moments
/// from the report's centre `r_c` (body coordinates) to CO: `M_CO = M_C + r_c x F`, with
/// the uncertainties combined in quadrature. Components not measured stay 0.
fn to_body(
    raw: [f64; 6],
    u: [f64; 6],
    r_c: Vec3,
    frame: &FrameMap,
    cfg: &BatchConfig,
    path: &Path,
) -> Result<([f64; 6], [f64; 6])> {
    let f_b = frame.to_body(CfdVec([raw[0], raw[1], raw[2]]));
    let m_c = frame.to_body(CfdVec([raw[3], raw[4], raw[5]]));
    let uf = frame.to_body(CfdVec([u[0], u[1], u[2]])).map(f64::abs);
    let um = frame.to_body(CfdVec([u[3], u[4], u[5]])).map(f64::abs);
    let moments = (3..6).any(|i| cfg.is_measured(ForceComponent::ALL[i]));
    let forces = (0..3).all(|i| cfg.is_measured(ForceComponent::ALL[i]));
    if moments && !forces && r_c.iter().any(|v| *v != 0.0) {
        return Err(Error::invalid(
            path,
            None,
            "moments are measured about a centre away from CO but not all forces are: the \
             moments cannot be moved to CO (measure X, Y and Z too, or report the moments \
             about CO)",
        ));
    }
    let shift = cross(r_c, f_b);
    let u_shift = [
        (r_c[1] * uf[2]).hypot(r_c[2] * uf[1]),
        (r_c[2] * uf[0]).hypot(r_c[0] * uf[2]),
        (r_c[0] * uf[1]).hypot(r_c[1] * uf[0]),
    ];
    let tau = [
        f_b[0],
        f_b[1],
        f_b[2],
        m_c[0] + shift[0],
        m_c[1] + shift[1],
        m_c[2] + shift[2],
    ];
    let unc = [
        uf[0],
        uf[1],
        uf[2],
        um[0].hypot(u_shift[0]),
        um[1].hypot(u_shift[1]),
        um[2].hypot(u_shift[2]),
    ];
    let keep = |i: usize, v: f64| {
        if cfg.is_measured(ForceComponent::ALL[i]) {
            v
        } else {
            0.0
        }
    };
    Ok((
        std::array::from_fn(|i| keep(i, tau[i])),
        std::array::from_fn(|i| keep(i, unc[i])),
    ))
}
