//! The results a validation draw measures, the scenarios that give them, and how each is read
//! off a trajectory.
//!
//! The scenarios are built from the validation folder's own files: the standard manoeuvres
//! from the surface run (`surface-rudder0.toml`: its robot, thrust and damping), the dive from
//! `dive-sequence-1.toml` and the float from `float-level.toml`. Draws run them with the
//! adaptive Dormand-Prince 5(4) integrator at [`DRAW_TOLERANCE`] and rows at [`DRAW_OUTPUT_HZ`] (the nominal runs keep the
//! scenarios' own integrator; the page's convergence check compares the two).

use super::draw::Draw;
use crate::error::{Error, Result};
use hydrosim::manoeuvres::{self as m, Manoeuvre};
use hydrosim::scenario::{IntegratorChoice, Scenario};
use hydrosim::sim::{Commands, Model, Trajectory};
use hydrosim::table::BuoyancyTable;
use std::path::{Path, PathBuf};

/// Straight approach before each manoeuvre, s (as on the manoeuvre page).
pub const APPROACH_S: f64 = crate::manoeuvres::APPROACH_S;

/// Relative and absolute tolerance of the draws' adaptive integrator.
pub const DRAW_TOLERANCE: [f64; 2] = [1e-5, 1e-7];
/// The draws' largest step, s.
pub const DRAW_MAX_STEP_S: f64 = 0.2;
/// How often a draw's zig-zag watches the heading near a switch, s (the scenario's `step_s`
/// does that job for the adaptive integrator; further from the switch it watches at half the
/// time the heading rate needs to reach it).
pub const DRAW_WATCH_S: f64 = 0.02;
/// The draws' output rate, Hz (crossing times are interpolated between rows).
pub const DRAW_OUTPUT_HZ: f64 = 2.0;
/// The most Dormand-Prince steps a draw's run may try: what bounds a draw's cost. A run takes
/// 1 600 to 6 200 here (the 430 s turning circle the most), about 3.2 microseconds each, so
/// a draw of five runs costs at most about 0.8 s and usually 0.04 s. (A chattering model took
/// 100 000 before the rudder's mirror was made continuous at 0.)
pub const DRAW_MAX_STEPS: f64 = 50_000.0;
/// What one integration step of a draw's run costs here, s (`cargo bench --bench validate`:
/// 9.9 s for 200 draws of five runs, 3 100 steps a draw on the example): the measured cost
/// the bound below is stated with.
pub const STEP_COST_S: f64 = 3.2e-6;

/// The most the Monte Carlos can cost before they start, core-seconds: two of them (the
/// fitted coefficients alone, every source), each at most `max_draws` draws of `runs` runs,
/// every run at most [`DRAW_MAX_STEPS`] steps of [`STEP_COST_S`].
pub fn monte_carlo_bound_s(max_draws: usize, runs: usize) -> f64 {
    2.0 * max_draws as f64 * runs as f64 * DRAW_MAX_STEPS * STEP_COST_S
}

/// A result the Monte Carlo reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Quantity {
    /// Depth of CO where the level float settles, m.
    FloatDepth,
    /// Deepest depth of CO in dive sequence 1, m.
    DiveDepth,
    /// Time from the start of the sequence to 90 % of the nominal run's deepest depth, s.
    DiveTime,
    /// Fastest descent in dive sequence 1, m/s.
    DescentSpeed,
    /// Tactical diameter of the -10 degree turning circle, m.
    TacticalDiameter,
    /// Its advance, m.
    Advance,
    /// Its transfer, m.
    Transfer,
    /// Its steady turning diameter, m.
    SteadyDiameter,
    /// First overshoot of the 10/10 zig-zag, degrees.
    FirstOvershoot,
    /// Second overshoot of the 10/10 zig-zag, degrees.
    SecondOvershoot,
    /// Residual yaw rate of the pull-out after the -10 degree turn, rad/s.
    ResidualYawRate,
}

impl Quantity {
    /// Every result, in the page's order.
    pub const ALL: [Quantity; 11] = [
        Quantity::FloatDepth,
        Quantity::DiveDepth,
        Quantity::DiveTime,
        Quantity::DescentSpeed,
        Quantity::TacticalDiameter,
        Quantity::Advance,
        Quantity::Transfer,
        Quantity::SteadyDiameter,
        Quantity::FirstOvershoot,
        Quantity::SecondOvershoot,
        Quantity::ResidualYawRate,
    ];

    /// The quantity's place in [`Quantity::ALL`].
    fn index(self) -> usize {
        // The variants are declared in the order of `ALL` (a test checks it).
        self as usize
    }

    /// The name on the command line (`--target`) and in tables.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::FloatDepth => "float-depth",
            Quantity::DiveDepth => "dive-depth",
            Quantity::DiveTime => "dive-time",
            Quantity::DescentSpeed => "descent-speed",
            Quantity::TacticalDiameter => "tactical-diameter",
            Quantity::Advance => "advance",
            Quantity::Transfer => "transfer",
            Quantity::SteadyDiameter => "steady-turning-diameter",
            Quantity::FirstOvershoot => "first-overshoot",
            Quantity::SecondOvershoot => "second-overshoot",
            Quantity::ResidualYawRate => "residual-yaw-rate",
        }
    }

    /// Its unit.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::FloatDepth
            | Quantity::DiveDepth
            | Quantity::TacticalDiameter
            | Quantity::Advance
            | Quantity::Transfer
            | Quantity::SteadyDiameter => "m",
            Quantity::DiveTime => "s",
            Quantity::DescentSpeed => "m/s",
            Quantity::FirstOvershoot | Quantity::SecondOvershoot => "deg",
            Quantity::ResidualYawRate => "rad/s",
        }
    }

    /// The quantity of a name.
    pub fn from_name(s: &str) -> Option<Quantity> {
        Quantity::ALL.into_iter().find(|q| q.name() == s)
    }

    /// The run that gives it.
    pub fn run(self) -> RunKind {
        match self {
            Quantity::FloatDepth => RunKind::Float,
            Quantity::DiveDepth | Quantity::DiveTime | Quantity::DescentSpeed => RunKind::Dive,
            Quantity::TacticalDiameter
            | Quantity::Advance
            | Quantity::Transfer
            | Quantity::SteadyDiameter => RunKind::Turn,
            Quantity::FirstOvershoot | Quantity::SecondOvershoot => RunKind::ZigZag,
            Quantity::ResidualYawRate => RunKind::PullOut,
        }
    }
}

/// The runs of a draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum RunKind {
    /// The level float from 1 m.
    Float,
    /// Dive sequence 1.
    Dive,
    /// The -10 degree turning circle.
    Turn,
    /// The 10/10 zig-zag.
    ZigZag,
    /// The pull-out after the -10 degree turn.
    PullOut,
}

impl RunKind {
    /// Every run.
    pub const ALL: [RunKind; 5] = [
        RunKind::Float,
        RunKind::Dive,
        RunKind::Turn,
        RunKind::ZigZag,
        RunKind::PullOut,
    ];
}

/// What one draw measured: a value per quantity (None: undefined in this draw, for example a
/// turn that never reaches 180 degrees, or a run that failed) and whether the straight-line
/// criterion says the robot is directionally unstable.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// One per [`Quantity::ALL`], in its order: read and set by quantity ([`Outcome::get`]).
    values: [Option<f64>; Quantity::ALL.len()],
    /// The straight-line criterion at the approach speed is negative (None: not run).
    pub unstable: Option<bool>,
    /// Runs of this draw stopped by their step budget ([`DRAW_MAX_STEPS`]; their results
    /// are undefined).
    pub over_budget: u8,
}

impl Outcome {
    /// The value of `q`.
    pub fn get(&self, q: Quantity) -> Option<f64> {
        self.values[q.index()]
    }

    /// Every result undefined (no run measured yet).
    pub fn undefined() -> Outcome {
        Outcome {
            values: [None; Quantity::ALL.len()],
            unstable: None,
            over_budget: 0,
        }
    }

    /// Set the value of `q`.
    pub fn set(&mut self, q: Quantity, value: Option<f64>) {
        self.values[q.index()] = value;
    }
}

/// The scenarios of a draw with the files they share.
#[derive(Debug, Clone)]
pub struct Bench {
    /// One scenario per run kind that exists in the folder.
    pub runs: Vec<(RunKind, Scenario)>,
    /// The scenario files they come from (for errors).
    pub paths: Vec<PathBuf>,
    /// The buoyancy table the scenarios name (one for all: the validation scenarios share it).
    pub table: Option<std::sync::Arc<BuoyancyTable>>,
    /// The dive's depth threshold for [`Quantity::DiveTime`], m (90 % of the nominal deepest).
    pub dive_threshold: f64,
    /// The pull-out's time of rudder return, s.
    pub pull_out_at: f64,
    /// +1 when a positive rudder turns the bow to starboard in the nominal file.
    pub rudder_sign: f64,
}

/// The -10 degree turning circle, the 10/10 zig-zag and the pull-out of the standard set.
pub fn manoeuvres() -> [(RunKind, Manoeuvre, f64); 3] {
    use crate::manoeuvres::{PULL_OUT_10, TURN_10, ZIGZAG_10_10};
    [
        (RunKind::Turn, TURN_10.manoeuvre, TURN_10.run_s),
        (RunKind::ZigZag, ZIGZAG_10_10.manoeuvre, ZIGZAG_10_10.run_s),
        (RunKind::PullOut, PULL_OUT_10.manoeuvre, PULL_OUT_10.run_s),
    ]
}

/// A scenario switched to the draws' adaptive integrator.
pub fn adaptive(mut s: Scenario) -> Scenario {
    s.integrator = IntegratorChoice::Dp45;
    s.tolerance = DRAW_TOLERANCE;
    s.max_step_s = DRAW_MAX_STEP_S;
    s.step_s = DRAW_WATCH_S;
    s.output_rate_hz = DRAW_OUTPUT_HZ;
    s.max_steps = DRAW_MAX_STEPS;
    s
}

impl Bench {
    /// The draws' scenarios from the validation folder `scenarios`; `nominal` is the coefficient
    /// file the draws perturb (for the rudder sign).
    pub fn new(
        scenarios: &Path,
        nominal: &hydrosim::coefficients::CoefficientFile,
    ) -> Result<Self> {
        let mut runs = Vec::new();
        let mut paths = Vec::new();
        let mut table = None;
        let surface = scenarios.join("surface-rudder0.toml");
        if surface.exists() {
            let inputs = crate::simulate::read_inputs(&surface)?;
            for (kind, man, run_s) in manoeuvres() {
                runs.push((
                    kind,
                    adaptive(man.scenario(&inputs.scenario, APPROACH_S, run_s)),
                ));
                paths.push(surface.clone());
            }
            table = inputs.table;
        }
        for (kind, file) in [
            (RunKind::Dive, "dive-sequence-1.toml"),
            (RunKind::Float, "float-level.toml"),
        ] {
            let p = scenarios.join(file);
            if p.exists() {
                let inputs = crate::simulate::read_inputs(&p)?;
                runs.push((kind, adaptive(inputs.scenario)));
                paths.push(p);
                table = table.or(inputs.table);
            }
        }
        if runs.is_empty() {
            return Err(Error::invalid(
                scenarios,
                None,
                "expected the validation scenarios surface-rudder0.toml, dive-sequence-1.toml or float-level.toml in this folder".to_string(),
            ));
        }
        let mut bench = Bench {
            runs,
            paths,
            table,
            dive_threshold: f64::NAN,
            pull_out_at: APPROACH_S + crate::manoeuvres::PULL_OUT_TURN_S,
            rudder_sign: nominal.rudder_sign().sign,
        };
        let draw = Draw {
            coefficients: nominal.clone(),
            hoerner_share: None,
            rudder_slope_factor: 1.0,
        };
        // A scenario without a table of its own gets one made from its hull when its model is
        // built: make it once here, for every draw.
        if bench.table.is_none() {
            if let hydrosim::sim::Restoring::Table(t) = bench.model(0, &draw)?.restoring_model() {
                bench.table = Some(t.clone());
            }
        }
        // The dive-time threshold from the nominal file's dive.
        if let Some(k) = bench.index(RunKind::Dive) {
            let tr = bench.simulate(k, &draw)?;
            let deepest = tr
                .rows
                .iter()
                .map(|r| r.state.position_m[2])
                .fold(0.0, f64::max);
            bench.dive_threshold = 0.9 * deepest;
        }
        Ok(bench)
    }

    /// Only the runs of `kinds` (a Monte Carlo of fewer results costs less).
    pub fn keep(&mut self, kinds: &[RunKind]) {
        let (runs, paths) = std::mem::take(&mut self.runs)
            .into_iter()
            .zip(std::mem::take(&mut self.paths))
            .filter(|((k, _), _)| kinds.contains(k))
            .unzip();
        (self.runs, self.paths) = (runs, paths);
    }

    /// The index in `runs` of the run of `kind`.
    pub fn index(&self, kind: RunKind) -> Option<usize> {
        self.runs.iter().position(|(k, _)| *k == kind)
    }

    /// The model of run `k` under `draw`.
    pub fn model(&self, k: usize, draw: &Draw) -> Result<Model> {
        let s = &self.runs[k].1;
        let model = Model::with_table(s, Some(draw.coefficients.clone()), self.table.clone())
            .map_err(|e| Error::invalid(&self.paths[k], None, e.to_string()))?;
        let drag = hydrosim::analytic::DragModel {
            density: s.robot.density_kg_m3,
            ..s.analytic.clone()
        };
        Ok(model.with_lift(draw.lift(&s.lift, &s.robot, &drag)))
    }

    /// Run `k` simulated under `draw`.
    pub fn simulate(&self, k: usize, draw: &Draw) -> Result<Trajectory> {
        let model = self.model(k, draw)?;
        crate::simulate::run(&self.paths[k], &self.runs[k].1, &model)
    }

    /// Every run of the bench under `draw`, measured. A run that fails leaves its quantities
    /// undefined rather than stopping the Monte Carlo.
    pub fn outcome(&self, draw: &Draw) -> Outcome {
        let mut out = Outcome::undefined();
        for (k, (kind, _)) in self.runs.iter().enumerate() {
            let Ok(model) = self.model(k, draw) else {
                continue;
            };
            let tr = match hydrosim::sim::run(&self.runs[k].1, &model) {
                Ok(tr) => tr,
                Err(e) => {
                    use hydrosim::integrate::StepFailure;
                    out.over_budget += u8::from(matches!(
                        e,
                        hydrosim::sim::SimError::Step(StepFailure::Budget { .. })
                    ));
                    continue;
                }
            };
            for (q, v) in self.measure(*kind, &tr) {
                out.set(q, v);
            }
            if *kind == RunKind::Turn {
                out.unstable = straight_running_unstable(&model, &tr);
            }
        }
        out
    }

    /// The quantities of run `kind` read off its trajectory.
    pub fn measure(&self, kind: RunKind, tr: &Trajectory) -> Vec<(Quantity, Option<f64>)> {
        let depth = |r: &hydrosim::sim::Row| r.state.position_m[2];
        match kind {
            RunKind::Float => vec![(Quantity::FloatDepth, tr.rows.last().map(depth))],
            RunKind::Dive => {
                let deepest = super::peak::deepest(&tr.rows);
                let time = tr.rows.windows(2).find_map(|w| {
                    let (a, b) = (depth(&w[0]), depth(&w[1]));
                    (a < self.dive_threshold && b >= self.dive_threshold)
                        .then(|| w[0].t + (self.dive_threshold - a) / (b - a) * (w[1].t - w[0].t))
                });
                let descent = tr
                    .rows
                    .iter()
                    .map(vertical_speed)
                    .fold(f64::NEG_INFINITY, f64::max);
                vec![
                    (Quantity::DiveDepth, deepest.is_finite().then_some(deepest)),
                    (Quantity::DiveTime, time),
                    (
                        Quantity::DescentSpeed,
                        descent.is_finite().then_some(descent),
                    ),
                ]
            }
            RunKind::Turn => {
                let t = m::turning_circle(tr, APPROACH_S);
                vec![
                    (
                        Quantity::TacticalDiameter,
                        t.and_then(|t| t.tactical_diameter),
                    ),
                    (Quantity::Advance, t.and_then(|t| t.advance)),
                    (Quantity::Transfer, t.and_then(|t| t.transfer)),
                    (Quantity::SteadyDiameter, t.map(|t| t.steady_diameter)),
                ]
            }
            RunKind::ZigZag => {
                let z = m::zigzag(tr, APPROACH_S, 10.0, self.rudder_sign);
                vec![
                    (Quantity::FirstOvershoot, z.first_overshoot),
                    (Quantity::SecondOvershoot, z.second_overshoot),
                ]
            }
            RunKind::PullOut => vec![(
                Quantity::ResidualYawRate,
                m::residual_yaw_rate(tr, self.pull_out_at),
            )],
        }
    }
}

pub use super::peak::vertical_speed;

/// The straight-line criterion at the end of the approach: Some(true) when it is negative.
pub fn straight_running_unstable(model: &Model, tr: &Trajectory) -> Option<bool> {
    let at = tr.rows.iter().rev().find(|r| r.t <= APPROACH_S)?;
    let c = Commands {
        thrust_n: tr.rows.first()?.thrust_n,
        ..Commands::default()
    };
    let sr = model.straight_running(&at.state, &c).ok()?;
    Some(!sr.criterion_says_stable())
}

/// The body axis's tilt from the horizontal (rad, positive nose up) and the spin about it
/// (rad, in (-pi, pi]): the swing-twist decomposition of the attitude quaternion about body
/// x. Unlike Euler roll and pitch, neither jumps near the vertical.
pub fn tilt_spin(attitude: &[f64; 4]) -> (f64, f64) {
    let r = hydrosim::dynamics::rotation(attitude);
    let tilt = (-r[2][0]).clamp(-1.0, 1.0).asin();
    let [w, x, _, _] = *attitude;
    let mut spin = 2.0 * x.atan2(w);
    if spin > std::f64::consts::PI {
        spin -= 2.0 * std::f64::consts::PI;
    } else if spin <= -std::f64::consts::PI {
        spin += 2.0 * std::f64::consts::PI;
    }
    (tilt, spin)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hydrosim::dynamics::quaternion_from_euler;

    /// A quantity's place in an outcome is its place in `ALL`: each set value reads back
    /// under its own quantity and no other.
    #[test]
    fn an_outcome_keeps_each_quantity_in_its_own_place() {
        let mut o = Outcome::undefined();
        for (k, &q) in Quantity::ALL.iter().enumerate() {
            assert_eq!(q.index(), k, "{q:?}");
            o.set(q, Some(k as f64));
        }
        for (k, &q) in Quantity::ALL.iter().enumerate() {
            assert_eq!(o.get(q), Some(k as f64));
        }
    }

    #[test]
    fn tilt_is_the_pitch_and_spin_the_roll_of_a_level_heading_and_both_stay_smooth_at_the_vertical()
    {
        let (t, s) = tilt_spin(&quaternion_from_euler(0.3, 0.0, 0.0));
        assert!(t.abs() < 1e-12 && (s - 0.3).abs() < 1e-12, "{t} {s}");
        let (t, s) = tilt_spin(&quaternion_from_euler(0.0, 0.5, 0.0));
        assert!((t - 0.5).abs() < 1e-12 && s.abs() < 1e-12, "{t} {s}");
        // Across the vertical (pitch 89.9 to 90.1 degrees, through a rotation about body y
        // then a roll): the tilt passes 90 degrees and the spin does not jump.
        let q = |p: f64| quaternion_from_euler(0.2, p.to_radians(), 0.0);
        let (a, b) = (tilt_spin(&q(89.9)), tilt_spin(&q(90.0)));
        assert!((a.0.to_degrees() - 89.9).abs() < 1e-9 && (b.0.to_degrees() - 90.0).abs() < 1e-6);
        assert!(
            (a.1 - b.1).abs() < 1e-6 && (a.1 - 0.2).abs() < 1e-9,
            "{a:?} {b:?}"
        );
    }
}
