//! A run judged from its windows: converged, uncertain (used with its uncertainty),
//! not converged (drifting, or an uncertainty that makes it worthless) or unchecked (too few
//! prints to check), with the words that explain the verdict and the uncertainty a run of
//! prints gets.

use super::columns::COMPONENTS;
use super::config::{BatchConfig, ConvergenceConfig};
use super::convergence::{WindowRule, WindowStats};
use super::sample::{Segment, Status};
use hydrosim::frame::ForceComponent;

/// What a run's values are: a solver history, or a force report's few prints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Values {
    /// An iteration or time-step history (report files, XY files).
    History,
    /// The prints of a force report or transcript.
    Prints,
}

/// The convergence verdict of a run from its window statistics.
pub(super) struct Verdict {
    pub(super) status: Status,
    /// The run's force scale (largest |force|), N.
    pub(super) f_scale: f64,
    /// The run's moment scale, N m.
    pub(super) m_scale: f64,
    pub(super) rel_half_range: f64,
    pub(super) rel_drift: f64,
    pub(super) rel_uncertainty: f64,
    pub(super) note: Option<String>,
}

/// Judge a run: with the `mser` rule, converged when every component's uncertainty is
/// within the tolerance of the run's scale and none drifts significantly beyond it,
/// uncertain when a component's uncertainty is above the tolerance but within
/// `max_uncertainty` without drift (with `use_uncertain`); with
/// `fixed-window` (and always for force-report prints), when half-range and drift are
/// within the tolerance.
/// `z_trend` is the two-sided critical value of the trend test at `trend_alpha`, computed
/// once per batch.
pub(super) fn judge(
    stats: &[Option<WindowStats>; 6],
    values: Values,
    cfg: &BatchConfig,
    z_trend: f64,
) -> Verdict {
    let conv = &cfg.convergence;
    let (f_scale, m_scale) = scales(stats, conv);
    let rule = if values == Values::Prints {
        WindowRule::FixedWindow
    } else {
        conv.rule
    };
    let mut v = Verdict {
        status: Status::Converged,
        f_scale,
        m_scale,
        rel_half_range: 0.0,
        rel_drift: 0.0,
        rel_uncertainty: 0.0,
        note: None,
    };
    let scale_of = |c: usize| [f_scale, m_scale][ForceComponent::ALL[c].kind().index()];
    let rel_drift: [f64; 6] =
        std::array::from_fn(|c| stats[c].map_or(0.0, |s| s.drift.abs() / scale_of(c)));
    let drifting = values == Values::Prints && prints_drift(stats, rel_drift, conv);
    let mut worst: Option<Worst> = None;
    let mut uncertain: Option<Worst> = None;
    for (c, s) in stats.iter().enumerate() {
        let Some(s) = s else { continue };
        let scale = scale_of(c);
        let (hr, dr, ur) = (
            s.half_range / scale,
            s.drift.abs() / scale,
            s.uncertainty / scale,
        );
        v.rel_half_range = v.rel_half_range.max(hr);
        v.rel_drift = v.rel_drift.max(dr);
        v.rel_uncertainty = v.rel_uncertainty.max(ur);
        let (excess, limit) =
            excess_and_limit(s, [hr, dr, ur], rule, values, conv, z_trend, drifting);
        if excess > conv.tolerance && excess <= limit && v.status == Status::Converged {
            v.status = Status::Uncertain;
        }
        let this = Worst {
            excess,
            component: c,
            half_range: hr,
            drift: dr,
            uncertainty: ur,
            stats: *s,
        };
        let slot = if excess <= limit {
            &mut uncertain
        } else {
            &mut worst
        };
        if excess > conv.tolerance && slot.is_none_or(|w| excess > w.excess) {
            *slot = Some(this);
        }
    }
    if let Some(w) = worst {
        v.status = Status::NotConverged;
        v.note = Some(w.note(rule, conv.tolerance));
    } else if let Some(w) = uncertain {
        v.note = Some(format!(
            "{}; used with its uncertainty (oscillates about its mean without drift, within max_uncertainty {:.2} %)",
            w.note(rule, conv.tolerance),
            100.0 * conv.max_uncertainty
        ));
    }
    v
}

/// A run's scales: its largest |force| (N), and for moments at least that times the
/// reference length (N m).
fn scales(stats: &[Option<WindowStats>; 6], conv: &ConvergenceConfig) -> (f64, f64) {
    let means = |r: std::ops::Range<usize>| {
        stats[r]
            .iter()
            .flatten()
            .map(|s| s.mean.abs())
            .fold(0.0f64, f64::max)
    };
    let f_scale = means(0..3).max(1e-12);
    (f_scale, means(3..6).max(f_scale * conv.reference_length_m))
}

/// How far beyond the tolerance a component is (`rel` = its half-range, drift and
/// uncertainty relative to the run's scale), and the limit beyond which that makes the run
/// worthless (drift, or an uncertainty beyond `max_uncertainty`) rather than uncertain.
fn excess_and_limit(
    s: &WindowStats,
    [hr, dr, ur]: [f64; 3],
    rule: WindowRule,
    values: Values,
    conv: &ConvergenceConfig,
    z_trend: f64,
    drifting_prints: bool,
) -> (f64, f64) {
    match rule {
        // Prints that vary within `max_uncertainty` without drifting (`prints_drift`) are
        // used with the prints' range as their bound.
        WindowRule::FixedWindow
            if values == Values::Prints && conv.use_uncertain && !drifting_prints =>
        {
            (hr.max(dr), conv.max_uncertainty)
        }
        WindowRule::FixedWindow => (hr.max(dr), conv.tolerance),
        WindowRule::Mser => {
            let drifting = s.trend_t.abs() > z_trend && dr > conv.tolerance;
            if drifting {
                (dr.max(ur), conv.tolerance)
            } else if conv.use_uncertain {
                (ur, conv.max_uncertainty)
            } else {
                (ur, conv.tolerance)
            }
        }
    }
}

/// Whether a run's prints drift: Fisher's combination of the trend tests of the
/// components whose drift across the prints exceeds the tolerance (`rel_drift[c]`, of the
/// run's scale), `-2 sum ln p` against chi-square with twice their number of degrees of
/// freedom at `alpha`. Each component's p is Student's t with the `n - 2` degrees of freedom
/// its line leaves: three prints leave one, and the normal critical value (3.3 at the
/// default 0.1 %) would call about a fifth of the runs whose prints sample an oscillation
/// without drift "drifting", since three such prints fall nearly on a line that often. A
/// real drift moves every component along its line: one component alone at t = 150 is not
/// significant with one degree of freedom (p = 0.004), six together are (p about 1e-9).
/// Fewer than three prints cannot show a trend.
fn prints_drift(
    stats: &[Option<WindowStats>; 6],
    rel_drift: [f64; 6],
    conv: &ConvergenceConfig,
) -> bool {
    let mut x2 = 0.0;
    let mut k = 0;
    for (c, s) in stats.iter().enumerate() {
        let Some(s) = s else { continue };
        if s.n < 3 || rel_drift[c] <= conv.tolerance {
            continue;
        }
        let p = crate::stats::t_two_sided_p(s.trend_t.abs(), (s.n - 2) as f64);
        x2 -= 2.0 * p.max(f64::MIN_POSITIVE).ln();
        k += 1;
    }
    k > 0 && crate::stats::chi2_upper_p(x2, 2.0 * k as f64) < conv.trend_alpha
}

/// The component furthest beyond the tolerance, its relative half-range, drift and
/// uncertainty (of the run's scale) and its window.
#[derive(Debug, Clone, Copy)]
struct Worst {
    excess: f64,
    component: usize,
    half_range: f64,
    drift: f64,
    uncertainty: f64,
    stats: WindowStats,
}

impl Worst {
    /// Why the run is not converged, in words.
    fn note(&self, rule: WindowRule, tolerance: f64) -> String {
        let name = COMPONENTS[self.component];
        match rule {
            WindowRule::FixedWindow => format!(
                "worst {}: half-range {:.2} % and drift {:.2} % of the run's scale, tolerance {:.2} %",
                name,
                100.0 * self.half_range,
                100.0 * self.drift,
                100.0 * tolerance
            ),
            WindowRule::Mser => format!(
                "worst {}: uncertainty {:.2} % and drift {:.2} % (trend t {:.1}) of the run's scale over the window from sample {}, tolerance {:.2} %",
                name,
                100.0 * self.uncertainty,
                100.0 * self.drift,
                self.stats.trend_t,
                self.stats.start,
                100.0 * tolerance
            ),
        }
    }
}

/// The spread of a few force-report prints estimates each component's iteration noise
/// with only `prints - 1` degrees of freedom (2 for the usual 3), too few to trust alone:
/// the noise relative to the run's scale is pooled over the components of a kind (forces,
/// moments), and each component's uncertainty is at least the pooled level times the scale.
pub(super) fn pool_print_spread(stats: &mut [Option<WindowStats>; 6], f_scale: f64, m_scale: f64) {
    for (range, scale) in [(0..3, f_scale), (3..6, m_scale)] {
        let rel: Vec<f64> = stats[range.clone()]
            .iter()
            .flatten()
            .filter(|s| s.n > 1)
            .map(|s| (s.std / scale).powi(2))
            .collect();
        if rel.is_empty() {
            continue;
        }
        let pooled = (rel.iter().sum::<f64>() / rel.len() as f64).sqrt() * scale;
        for s in stats[range].iter_mut().flatten() {
            if s.n > 1 {
                s.uncertainty = s.uncertainty.max(pooled);
            }
        }
    }
}

/// The status of a run from its verdict and its window sizes, with the notes that explain
/// it; a run too few prints can check gets the tolerance as a uniform bound on its error.
pub(super) fn status_of(
    stats: &mut [Option<WindowStats>; 6],
    verdict: &Verdict,
    values: Values,
    cfg: &BatchConfig,
    segment: &Segment,
    notes: &mut Vec<String>,
) -> Status {
    let conv = &cfg.convergence;
    let mut status = verdict.status;
    notes.extend(verdict.note.clone());
    let n = stats.iter().flatten().map(|s| s.n).min().unwrap_or(0);
    if values == Values::Prints && n < conv.force_report_prints && status == Status::Converged {
        status = Status::Unchecked;
        // Nothing measures this value's spread: take it as anywhere within the tolerance,
        // a uniform bound whose standard uncertainty is tolerance x scale / sqrt(3).
        for (c, s) in stats.iter_mut().enumerate() {
            if let Some(s) = s {
                let scale =
                    [verdict.f_scale, verdict.m_scale][ForceComponent::ALL[c].kind().index()];
                s.uncertainty = s.uncertainty.max(conv.tolerance * scale / 3f64.sqrt());
            }
        }
        notes.push(format!(
            "only {n} print(s), {} needed to check convergence; uncertainty taken as the tolerance / sqrt(3)",
            conv.force_report_prints
        ));
    } else if values == Values::Prints && status == Status::Uncertain {
        // The last print is somewhere within the prints' half-range and drift of the
        // converged value: a uniform bound, standard uncertainty (half-range + drift) / sqrt(3).
        for s in stats.iter_mut().flatten() {
            s.uncertainty = s
                .uncertainty
                .max((s.half_range + s.drift.abs()) / 3f64.sqrt());
        }
        notes.push("uncertainty taken as (half-range + drift) of the prints / sqrt(3)".to_string());
    } else if values == Values::History && n < conv.min_samples {
        status = Status::NotConverged;
        notes.push(match segment.start {
            // The segment after the last step is all there is to judge.
            Some(at) => format!(
                "{n} samples after the step at {} {at}, {} needed",
                segment.index_word(),
                conv.min_samples
            ),
            None => format!("window has {n} samples, fewer than {}", conv.min_samples),
        });
    }
    status
}
