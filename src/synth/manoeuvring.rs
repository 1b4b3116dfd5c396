//! Combined-motion runs of a synthetic batch (`hydrofit synth --manoeuvring`): oblique tows
//! (drift angle, angle of attack) and rotating-frame runs (yaw rate, pitch rate), from
//! documented true derivatives.
//!
//! A run's true value is the single-axis ground truth at its velocity
//! ([`super::truth_model`]`.force`, superposed over u, v, w as the model is), plus the
//! strip-theory rotational damping the coefficient file carries (`DragModel::default()` at
//! the batch's density: no CFD of pure rotation exists to be truer than it), plus
//! `sum_k a_k regressor_k(nu)` with the derivatives of [`true_derivatives`]: the linearised
//! lift and added-mass coupling of the simulator's default model of the report's robot,
//! written out in closed form so that the test of the fit does not lean on the code it tests.
//! Noise as the single-axis runs (`relative |tau| + floor`); in a realistic campaign a third
//! of the histories are stopped while still oscillating and one drifts (`Layout`); one run
//! carries an outlier on a lift component (value x 1 +- 20..30 %). Placed by a second stream
//! seeded by the batch's seed.

use super::history::History;
use super::options::Rng;
use super::quirks::{Format, Quirks, RunName};
use crate::batch::manifest::Motion;
use hydrosim::analytic::DragModel;
use hydrosim::coefficients::manoeuvring::{added_mass_coupling, Plane, Regressor};
use hydrosim::dynamics::Mat6;
use hydrosim::frame::ForceComponent;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One true derivative of a synthetic batch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrueDerivative {
    /// The component.
    pub component: ForceComponent,
    /// The term.
    pub term: Regressor,
    /// Its value (unit of [`Regressor::unit`]).
    pub value: f64,
    /// How it is made up, in words.
    pub source: String,
}

/// One combined run of the plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CombinedRun {
    /// Rudder angle, degrees.
    pub rudder_deg: f64,
    /// Resultant speed, m/s.
    pub speed_mps: f64,
    /// Drift, angle of attack and rates.
    pub motion: Motion,
}

impl CombinedRun {
    /// The body velocity `[u v w p q r]`.
    pub fn nu(&self) -> [f64; 6] {
        let (v, w) = self.motion.velocity(self.speed_mps);
        [v[0], v[1], v[2], w[0], w[1], w[2]]
    }

    /// File stem, e.g. `m_r0_drift-6_1.2` or `m_r0_yaw0.2_0.6`.
    pub(super) fn name(&self) -> RunName {
        let m = &self.motion;
        let what = if m.drift_deg != 0.0 {
            format!("drift{}", m.drift_deg)
        } else if m.attack_deg != 0.0 {
            format!("attack{}", m.attack_deg)
        } else if m.yaw_rate_rad_s != 0.0 {
            format!("yaw{}", m.yaw_rate_rad_s)
        } else {
            format!("pitch{}", m.pitch_rate_rad_s)
        };
        RunName {
            stem: format!("m_r{}_{what}_{:.1}", self.rudder_deg, self.speed_mps),
            speed_mps: self.speed_mps,
        }
    }
}

/// The plan: drift and angle of attack +-3, 6, 9, 12 degrees and yaw and pitch rates +-0.1,
/// 0.2, 0.3 rad/s at 0.6 and 1.2 m/s with the rudder at 0, and drift +-6, 12 degrees at
/// 1.2 m/s with the rudder at -10 degrees: 60 runs.
pub fn plan() -> Vec<CombinedRun> {
    let mut out = Vec::new();
    let run = |rudder_deg: f64, speed_mps: f64, motion: Motion| CombinedRun {
        rudder_deg,
        speed_mps,
        motion,
    };
    // One motion of each plane at each signed value: drift and attack, yaw and pitch rate.
    let motions = |value: f64, angles: bool| {
        let (h, v) = if angles {
            (
                Motion {
                    drift_deg: value,
                    ..Motion::default()
                },
                Motion {
                    attack_deg: value,
                    ..Motion::default()
                },
            )
        } else {
            (
                Motion {
                    yaw_rate_rad_s: value,
                    ..Motion::default()
                },
                Motion {
                    pitch_rate_rad_s: value,
                    ..Motion::default()
                },
            )
        };
        [h, v]
    };
    for speed in [0.6, 1.2] {
        let values = [3.0, 6.0, 9.0, 12.0].map(|a| (a, true));
        for (x, angles) in values
            .into_iter()
            .chain([0.1, 0.2, 0.3].map(|r| (r, false)))
        {
            for s in [1.0, -1.0] {
                for m in motions(s * x, angles) {
                    out.push(run(0.0, speed, m));
                }
            }
        }
    }
    for a in [6.0, 12.0] {
        for s in [1.0, -1.0] {
            let drift = Motion {
                drift_deg: s * a,
                ..Motion::default()
            };
            out.push(run(-10.0, 1.2, drift));
        }
    }
    out
}

/// The true derivatives, in closed form, ahead (u > 0):
///
/// - Jorgensen's base lift of the flat aft end (`crate::lift`'s default for a blunt base):
///   `Y = k u (v + x_b r)`, `N = x_b Y`, `Z = k u (w - x_b q)`, `M = -x_b Z`, with
///   `k = -rho pi r^2` and `x_b = -L/2`;
/// - the rudder's lift at its effective angle, linearised: `Y = s u (v + x_R r)` with
///   `s = -1/2 rho A_R c_La` (lifting line at the rudder's span / chord), `N = x_R Y`,
///   `K = -z_R Y`, and its drag `X = s (v + x_R r)^2`;
/// - the added-mass coupling measured in steady flow, `-(C_A(nu) nu)` bilinear in u and the
///   plane's velocities for `added_mass` (the Munk moment in `N_uv`, `M_uw`).
///
/// `X_ww`, `X_qq` are 0 (no horizontal lifting surface): true-zero terms.
pub fn true_derivatives(drag: &DragModel, added_mass: &Mat6) -> Vec<TrueDerivative> {
    use ForceComponent as C;
    use Regressor as R;
    const TERMS: [(C, R); 14] = [
        (C::X, R::VV),
        (C::X, R::RR),
        (C::Y, R::UV),
        (C::Y, R::UR),
        (C::K, R::UV),
        (C::K, R::UR),
        (C::N, R::UV),
        (C::N, R::UR),
        (C::X, R::WW),
        (C::X, R::QQ),
        (C::Z, R::UW),
        (C::Z, R::UQ),
        (C::M, R::UW),
        (C::M, R::UQ),
    ];
    let parts = LiftParts::of(drag);
    TERMS
        .iter()
        .map(|&(c, t)| {
            let (lift, source) = parts.lift(c, t);
            // The coupling at the unit value of the regressor (0 for the squares: not
            // bilinear in u).
            let mut nu = [0.0; 6];
            let [i_t, i_r] = t.plane().velocity_indices();
            nu[0] = if t.is_lift() { 1.0 } else { 0.0 };
            let rotation = matches!(t, R::UR | R::UQ | R::RR | R::QQ);
            nu[if rotation { i_r } else { i_t }] = 1.0;
            let munk = -added_mass_coupling(added_mass, nu, t.plane())[c.index()];
            let source = if t.is_lift() && matches!(c, C::Y | C::N | C::Z | C::M) {
                format!("{source} + added-mass coupling")
            } else {
                source
            };
            TrueDerivative {
                component: c,
                term: t,
                value: lift + munk,
                source,
            }
        })
        .collect()
}

/// The closed-form lift of the report's robot ahead: Jorgensen's base lift of the flat aft
/// end and the rudder's lifting line.
struct LiftParts {
    /// `-rho pi r^2`, kg/m.
    k: f64,
    /// The aft end, body x, m.
    x_b: f64,
    /// `-1/2 rho A_R c_La`, kg/m.
    s: f64,
    /// The rudder's centre of pressure, body x and z, m.
    x_r: f64,
    z_r: f64,
}

impl LiftParts {
    fn of(drag: &DragModel) -> Self {
        let r_b = 0.5 * drag.diameter;
        let c_la = hydrosim::lift::lifting_line_slope(drag.rudder_span / drag.rudder_chord);
        LiftParts {
            k: -drag.density * PI * r_b * r_b,
            x_b: -0.5 * drag.length,
            s: -0.5 * drag.density * drag.rudder_area() * c_la,
            x_r: drag.rudder_position[0],
            z_r: drag.rudder_position[2],
        }
    }

    /// The lift part of the derivative of `c` on `t`, and its source in words.
    fn lift(&self, c: ForceComponent, t: Regressor) -> (f64, String) {
        use ForceComponent as C;
        use Regressor as R;
        let LiftParts {
            k,
            x_b,
            s,
            x_r,
            z_r,
        } = *self;
        let (both, base) = (
            "Jorgensen base lift + rudder lift (lifting line)",
            "Jorgensen base lift",
        );
        let (v, what) = match (c, t) {
            (C::X, R::VV) => (s, "rudder drag at drift"),
            (C::X, R::RR) => (s * x_r * x_r, "rudder drag in yaw"),
            (C::Y, R::UV) => (k + s, both),
            (C::Y, R::UR) => (k * x_b + s * x_r, both),
            (C::K, R::UV) => (-z_r * s, "rudder lift below CO"),
            (C::K, R::UR) => (-z_r * s * x_r, "rudder lift below CO"),
            (C::N, R::UV) => (k * x_b + s * x_r, both),
            (C::N, R::UR) => (k * x_b * x_b + s * x_r * x_r, both),
            (C::Z, R::UW) => (k, base),
            (C::Z, R::UQ) => (-k * x_b, base),
            (C::M, R::UW) => (-k * x_b, base),
            (C::M, R::UQ) => (k * x_b * x_b, base),
            _ => (0.0, "none (true zero)"),
        };
        (v, what.to_string())
    }
}

/// The true `[X Y Z K M N]` of a combined run: the single-axis truth, the rotational damping
/// and the derivatives.
pub fn true_force(
    model: &DragModel,
    derivatives: &[TrueDerivative],
    run: &CombinedRun,
) -> [f64; 6] {
    let nu = run.nu();
    let mut tau = model.force(run.rudder_deg.to_radians(), [nu[0], nu[1], nu[2]]);
    let rot = DragModel {
        density: model.density,
        ..DragModel::default()
    }
    .rotational_damping();
    for k in 0..3 {
        let w = nu[3 + k];
        tau[3 + k] += rot.linear[k] * w + rot.quadratic[k] * w * w.abs();
    }
    for d in derivatives {
        tau[d.component.index()] += d.value * d.term.value(nu);
    }
    tau
}

/// How the combined runs' histories end and where the outlier goes: [`Layout::plan`].
pub(super) struct Layout {
    /// Per run.
    pub history: Vec<History>,
    /// The run with the outlier, the component (index into `[X Y Z K M N]`) and the factor.
    pub outlier: (usize, usize, f64),
}

impl Layout {
    /// From a stream seeded by `seed`: in a realistic campaign a third of the runs stopped
    /// while their oscillation is still visible (as the single-axis runs) and one run that
    /// drifts; in the example's style every history settles. The outlier goes on a lift
    /// component of a run that does not drift (value x 1 +- 20..30 %).
    pub fn plan(
        seed: u64,
        realism: Option<&super::options::Realism>,
        runs: &[CombinedRun],
    ) -> Self {
        let n = runs.len();
        let mut rng = Rng(seed ^ 0x6d61_6e6f_6575_7672);
        let mut history = vec![History::Settles; n];
        let mut pool: Vec<usize> = (0..n).collect();
        let pick = |rng: &mut Rng, pool: &mut Vec<usize>| {
            let j = ((rng.uniform() * pool.len() as f64) as usize).min(pool.len() - 1);
            pool.swap_remove(j)
        };
        if let Some(r) = realism {
            if r.drifting > 0 {
                history[pick(&mut rng, &mut pool)] = History::Drifts;
            }
            let mut settled = pool.clone();
            for _ in 0..(r.unsettled_fraction * n as f64).round() as usize {
                history[pick(&mut rng, &mut settled)] = History::Unsettled {
                    amplitude: r.unsettled_amplitude,
                    period: 20.0 + 40.0 * rng.uniform(),
                };
            }
        }
        let idx = pick(&mut rng, &mut pool);
        let plane = Plane::of(runs[idx].nu()).unwrap_or(Plane::Horizontal);
        let lift = plane.lift_components();
        let c = lift[usize::from(rng.uniform() < 0.5)].index();
        let size = 0.2 + 0.1 * rng.uniform();
        let factor = if rng.uniform() < 0.5 {
            1.0 + size
        } else {
            1.0 - size
        };
        Layout {
            history,
            outlier: (idx, c, factor),
        }
    }

    /// The quirks of run `idx`: its history, and the formats in turn, mostly report files
    /// as campaigns export them (one in ten a force report, one a transcript, one an XY
    /// file; a force report's three prints cannot show an unsettled history converged).
    pub fn quirks(&self, idx: usize) -> Quirks {
        const FORMATS: [Format; 10] = [
            Format::Full,
            Format::Seven,
            Format::Full,
            Format::ForceReport,
            Format::Full,
            Format::Seven,
            Format::Xy,
            Format::Full,
            Format::Transcript,
            Format::Seven,
        ];
        Quirks {
            format: FORMATS[idx % FORMATS.len()],
            outlier: None,
            history: self.history[idx],
            layout: None,
            per_zone: false,
            step_zero: false,
            crlf: false,
            single_print: false,
            step: None,
        }
    }
}
