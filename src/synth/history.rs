//! Convergence histories: how a run's six CFD-frame components approach their converged
//! values, with the ways real runs fail to (oscillating, drifting, stopped early), and the
//! CFD-frame components whose history settles to a body-frame force about CO.

use super::options::Rng;
use crate::batch::frame::{CfdVec, FrameMap};
use hydrosim::frame::{cross, Vec3};

/// How a run's history is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum History {
    /// Settles to the target (the default).
    Settles,
    /// Oscillates to the end (4 % of the scale).
    Oscillates,
    /// Drifts by 10 % of the scale across the history.
    Drifts,
    /// Stopped while an oscillation of this relative amplitude (at the end) and period
    /// (iterations) is still decaying.
    Unsettled { amplitude: f64, period: f64 },
    /// An oscillation of this relative amplitude and period (iterations) that does not
    /// decay: a periodic wake shedding the steady solver never damps out.
    Persistent { amplitude: f64, period: f64 },
}

impl History {
    /// The name written in `ground_truth.json`.
    pub(super) fn name(self) -> &'static str {
        match self {
            History::Settles => "settles",
            History::Unsettled { .. } => "unsettled",
            History::Persistent { .. } => "persistent",
            History::Drifts => "drifts",
            History::Oscillates => "oscillates",
        }
    }
}

/// A level change in a history (a scheme switch, a restart from another solution): before
/// it the history sits at another level; from it on, at the run's own, after an optional
/// transient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LevelStep {
    /// Where the new level starts, as a fraction of the run's iterations.
    pub at_fraction: f64,
    /// The change of level, relative to each component's value (plus 1 % of the run's
    /// force or moment scale, for components near 0).
    pub size: f64,
    /// Per component, the factor (of either sign) on `size`.
    pub factor: [f64; 6],
    /// Time constant (iterations) of a transient after the step, of 30 % of the step's
    /// size toward the old level; 0 for none.
    pub settle: f64,
}

/// The six CFD-frame components (forces, then moments about `centre_cfd`, a point given in
/// CFD coordinates) whose history settles to the body-frame `tau` about CO.
pub(super) fn cfd_components(frame: &FrameMap, tau: [f64; 6], centre_cfd: Vec3) -> [f64; 6] {
    let f_b = [tau[0], tau[1], tau[2]];
    let m_co = [tau[3], tau[4], tau[5]];
    let shift = cross(frame.point_to_body(CfdVec(centre_cfd)), f_b);
    let m_c = [m_co[0] - shift[0], m_co[1] - shift[1], m_co[2] - shift[2]];
    let CfdVec(f) = frame.to_cfd(f_b);
    let CfdVec(m) = frame.to_cfd(m_c);
    [f[0], f[1], f[2], m[0], m[1], m[2]]
}

/// A convergence history of `n` iterations that settles to `target`, with a level change
/// at iteration `step.0` when there is one.
pub(super) fn history(
    rng: &mut Rng,
    target: [f64; 6],
    n: usize,
    kind: History,
    step: Option<(usize, LevelStep)>,
    noise: f64,
) -> Vec<[f64; 6]> {
    let f_scale = target[..3].iter().map(|v| v.abs()).fold(1e-9, f64::max);
    let m_scale = target[3..]
        .iter()
        .map(|v| v.abs())
        .fold(1.2 * f_scale, f64::max);
    let start: [f64; 6] =
        std::array::from_fn(|c| target[c] * 1.8 + 0.1 * if c < 3 { f_scale } else { m_scale });
    let phase = rng.uniform() * std::f64::consts::TAU;
    (1..=n)
        .map(|k| {
            let kf = k as f64;
            std::array::from_fn(|c| {
                let scale = if c < 3 { f_scale } else { m_scale };
                let mut y = target[c]
                    + (start[c] - target[c]) * (-kf / 60.0).exp()
                    + 0.05 * scale * (-kf / 60.0).exp() * (kf / 6.0 + phase + c as f64).sin()
                    + noise * scale * rng.normal();
                match kind {
                    History::Settles => {}
                    History::Oscillates => y += 0.04 * scale * (kf / 5.0 + c as f64).sin(),
                    History::Drifts => y += 0.1 * scale * (kf / n as f64 - 0.95),
                    History::Unsettled { amplitude, period } => {
                        let grow = (5f64.ln() * (n as f64 - kf) / n as f64).exp();
                        // Of the component's own value, with a floor of 1 % of that at the
                        // run's scale for components near 0.
                        y += amplitude
                            * grow
                            * (target[c].abs() + 0.01 * scale)
                            * (std::f64::consts::TAU * kf / period + phase + 1.3 * c as f64).sin()
                    }
                    History::Persistent { amplitude, period } => {
                        y += amplitude
                            * (target[c].abs() + 0.01 * scale)
                            * (std::f64::consts::TAU * kf / period + phase + 0.7 * c as f64).sin()
                    }
                }
                if let Some((at, s)) = step {
                    let delta = s.size * s.factor[c] * (target[c].abs() + 0.01 * scale);
                    if k < at {
                        y += delta;
                    } else if s.settle > 0.0 {
                        y += 0.3 * delta * (-((k - at) as f64) / s.settle).exp();
                    }
                }
                y
            })
        })
        .collect()
}
