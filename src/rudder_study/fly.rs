//! One candidate flown through the standard manoeuvres under one draw: the turning circle at
//! its stop angle (and the pull-out after it), the 10/10 zig-zag, and the straight running
//! at the scenario's thrust with rudder 0 (the approach of every run), with the
//! straight-line criterion there. The scenarios are the manoeuvre page's
//! ([`hydrosim::manoeuvres`]) from the study's base scenario, flown with the Monte Carlo's
//! adaptive integrator ([`crate::validate::results::adaptive`]).

use super::candidates::Candidate;
use crate::error::{Error, Result};
use crate::validate::draw::Draw;
use crate::validate::results::{adaptive, straight_running_unstable, APPROACH_S};
use hydrosim::coefficients::rudder_model::RudderFit;
use hydrosim::manoeuvres::{self as m, Manoeuvre};
use hydrosim::rudder::{CandidateRudder, PlanformDrag, PresentRudder, RudderDesign, Scaling};
use hydrosim::scenario::Scenario;
use hydrosim::sim::{Model, Trajectory};
use std::path::PathBuf;
use std::sync::Arc;

/// The turning circle's length after the approach, s (the pull-out's turn is the first
/// [`PULL_OUT_TURN_S`] of it).
pub const TURN_S: f64 = 300.0;
/// The pull-out: the turn at the stop angle for this long, then rudder 0, s.
pub const PULL_OUT_TURN_S: f64 = 90.0;
/// The pull-out's run after the rudder returns, s.
pub const PULL_OUT_AFTER_S: f64 = 150.0;
/// The zig-zag's length after the approach, s.
pub const ZIGZAG_S: f64 = 150.0;
/// The flights' output rate, Hz (the heel is read off the rows).
pub const OUTPUT_HZ: f64 = 10.0;
/// The zig-zag's rudder and switch angles, degrees.
pub const ZIGZAG_DEG: f64 = 10.0;

/// A result of one flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Measure {
    /// Tactical diameter of the turning circle at the stop angle, hull lengths.
    TacticalDiameter,
    /// Its advance, hull lengths.
    Advance,
    /// The steady speed in that turn, m/s.
    TurnSpeed,
    /// Distance run to 10 degrees of heading with 10 degrees of rudder, hull lengths.
    InitialTurning,
    /// First overshoot of the 10/10 zig-zag, degrees.
    FirstOvershoot,
    /// Its second overshoot, degrees.
    SecondOvershoot,
    /// Yaw rate left after the pull-out, rad/s (0: directionally stable).
    ResidualYawRate,
    /// Speed at the scenario's thrust with rudder 0, m/s.
    StraightSpeed,
    /// The largest heel in the turning circle, degrees (the spin about the body axis).
    TurnHeel,
}

impl Measure {
    /// Every result, in the page's order.
    pub const ALL: [Measure; 9] = [
        Measure::TacticalDiameter,
        Measure::Advance,
        Measure::TurnSpeed,
        Measure::InitialTurning,
        Measure::FirstOvershoot,
        Measure::SecondOvershoot,
        Measure::ResidualYawRate,
        Measure::StraightSpeed,
        Measure::TurnHeel,
    ];

    /// A name for tables, CSV columns and plot files.
    pub fn name(self) -> &'static str {
        match self {
            Measure::TacticalDiameter => "tactical_diameter_l",
            Measure::Advance => "advance_l",
            Measure::TurnSpeed => "turn_speed_mps",
            Measure::InitialTurning => "initial_turning_l",
            Measure::FirstOvershoot => "first_overshoot_deg",
            Measure::SecondOvershoot => "second_overshoot_deg",
            Measure::ResidualYawRate => "residual_yaw_rate_radps",
            Measure::StraightSpeed => "straight_speed_mps",
            Measure::TurnHeel => "turn_heel_deg",
        }
    }

    /// Words for the page.
    pub fn label(self) -> &'static str {
        match self {
            Measure::TacticalDiameter => "tactical diameter (L)",
            Measure::Advance => "advance (L)",
            Measure::TurnSpeed => "steady turning speed (m/s)",
            Measure::InitialTurning => "initial turning distance (L)",
            Measure::FirstOvershoot => "10/10 first overshoot (deg)",
            Measure::SecondOvershoot => "10/10 second overshoot (deg)",
            Measure::ResidualYawRate => "pull-out residual yaw rate (rad/s)",
            Measure::StraightSpeed => "speed at rudder 0 (m/s)",
            Measure::TurnHeel => "heel in the turn (deg)",
        }
    }
}

/// What one flight measured (None: not reached, or the run failed).
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    /// One value per [`Measure::ALL`].
    pub values: [Option<f64>; 9],
    /// The straight-line criterion at the end of the approach says stable (None: not run).
    pub stable: Option<bool>,
}

impl Flight {
    /// The value of `q`.
    pub fn get(&self, q: Measure) -> Option<f64> {
        self.values[q as usize]
    }

    fn set(&mut self, q: Measure, v: Option<f64>) {
        self.values[q as usize] = v;
    }
}

/// The inputs of one draw: the hull's (from [`crate::validate::draw`]), the rudder fit's
/// coefficients moved by `z` standard errors, and the scaling's model form.
#[derive(Debug, Clone)]
pub struct StudyDraw {
    /// The hull's coefficient file and model-form inputs.
    pub hull: Draw,
    /// Standard-normal moves of the fitted rudder coefficients, `[ahead, astern]` by
    /// component.
    pub z: [[f64; 6]; 2],
    /// The aspect-ratio formula and the interaction's carry-over.
    pub scaling: Scaling,
}

/// What every flight shares: the base scenario, its files and the present rudder.
#[derive(Debug, Clone)]
pub struct Bench {
    /// The surface scenario the manoeuvres start from.
    pub base: Scenario,
    /// Its path, for errors.
    pub path: PathBuf,
    /// Its buoyancy table (shared by every model).
    pub table: Option<Arc<hydrosim::table::BuoyancyTable>>,
    /// The coefficient file's fitted rudder models.
    pub fits: Vec<RudderFit>,
    /// The present rudder: the fit's planform at the scenario's rudder position.
    pub present: PresentRudder,
    /// The present rudder as a design (its stop, rate and stall from the scenario).
    pub present_design: RudderDesign,
    /// Drag of the planform's change.
    pub drag: PlanformDrag,
    /// Hull length, m.
    pub length_m: f64,
    /// +1 when a positive rudder turns the bow to starboard in the file.
    pub rudder_sign: f64,
}

/// The three runs of a flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Run {
    /// The turning circle at the stop angle, to port (the report's negative rudder).
    Turn,
    /// The pull-out after [`PULL_OUT_TURN_S`] of that turn.
    PullOut,
    /// The 10/10 zig-zag.
    ZigZag,
}

impl Bench {
    /// The scenario of `run` for `design`: the base with the design's stop and rate.
    pub fn scenario(&self, run: Run, design: &RudderDesign) -> Scenario {
        let mut base = self.base.clone();
        base.robot.rudder_limit_deg = design.stop_deg;
        base.robot.rudder_rate_deg_s = design.rate_deg_s;
        let stop = -design.stop_deg;
        let (man, run_s) = match run {
            Run::Turn => (Manoeuvre::TurningCircle { rudder_deg: stop }, TURN_S),
            Run::PullOut => (
                Manoeuvre::PullOut {
                    rudder_deg: stop,
                    turn_s: PULL_OUT_TURN_S,
                },
                PULL_OUT_TURN_S + PULL_OUT_AFTER_S,
            ),
            Run::ZigZag => (
                Manoeuvre::ZigZag {
                    rudder_deg: ZIGZAG_DEG,
                    switch_deg: ZIGZAG_DEG,
                },
                ZIGZAG_S,
            ),
        };
        let mut s = adaptive(man.scenario(&base, APPROACH_S, run_s));
        // The robot's roll swings with a period near 1.4 s: rows at 10 Hz catch its peaks.
        s.output_rate_hz = OUTPUT_HZ;
        s
    }

    /// The model of `s` with `candidate` flown under `draw` (None: the file's own rudder
    /// sets, the present rudder as measured).
    pub fn model(&self, s: &Scenario, c: Option<&RudderDesign>, draw: &StudyDraw) -> Result<Model> {
        let file = draw.hull.coefficients.clone();
        let err = |e: String| Error::invalid(&self.path, None, e);
        let drag = hydrosim::analytic::DragModel {
            density: s.robot.density_kg_m3,
            ..s.analytic.clone()
        };
        let Some(design) = c else {
            let model = Model::with_table(s, Some(file), self.table.clone())
                .map_err(|e| err(e.to_string()))?;
            return Ok(model.with_lift(draw.hull.lift(&s.lift, &s.robot, &drag)));
        };
        let rudder = CandidateRudder::new(
            &self.fits,
            self.present,
            design,
            draw.scaling,
            self.drag,
            file.density_kg_m3,
            &draw.z,
        )
        .map_err(err)?;
        let model = Model::with_candidate_rudder(s, file, self.table.clone(), rudder)
            .map_err(|e| err(e.to_string()))?;
        // The draw's body lift; the candidate holds the rudder's lift at drift.
        Ok(model.with_lift(hydrosim::lift::Lift {
            rudder: None,
            ..draw.hull.lift(&s.lift, &s.robot, &drag)
        }))
    }

    /// Run `run` of `c` (None: the present rudder's sets) under `draw`.
    pub fn trajectory(
        &self,
        run: Run,
        c: Option<&RudderDesign>,
        draw: &StudyDraw,
    ) -> Result<(Model, Trajectory)> {
        let design = c.unwrap_or(&self.present_design);
        let s = self.scenario(run, design);
        let model = self.model(&s, c, draw)?;
        let tr = hydrosim::sim::run(&s, &model)
            .map_err(|e| Error::invalid(&self.path, None, format!("{} failed: {e}", s.name)))?;
        Ok((model, tr))
    }

    /// Every result of candidate `c` (None: the present rudder's sets) under `draw`; a run
    /// that fails leaves its results undefined.
    pub fn fly(&self, c: Option<&Candidate>, draw: &StudyDraw) -> Flight {
        let design = c.map(|c| &c.design);
        let mut f = Flight {
            values: [None; 9],
            stable: None,
        };
        let l = self.length_m;
        if let Ok((model, tr)) = self.trajectory(Run::Turn, design, draw) {
            if let Some(t) = m::turning_circle(&tr, APPROACH_S) {
                f.set(
                    Measure::TacticalDiameter,
                    t.tactical_diameter.map(|d| d / l),
                );
                f.set(Measure::Advance, t.advance.map(|d| d / l));
                f.set(
                    Measure::TurnSpeed,
                    Some(t.approach_speed * (1.0 - t.speed_loss)),
                );
                f.set(Measure::StraightSpeed, Some(t.approach_speed));
            }
            f.stable = straight_running_unstable(&model, &tr).map(|u| !u);
            f.set(Measure::TurnHeel, largest_heel_deg(&tr, APPROACH_S));
        }
        if let Ok((_, tr)) = self.trajectory(Run::PullOut, design, draw) {
            let at = APPROACH_S + PULL_OUT_TURN_S;
            f.set(Measure::ResidualYawRate, m::residual_yaw_rate(&tr, at));
        }
        if let Ok((model, tr)) = self.trajectory(Run::ZigZag, design, draw) {
            // A forward rudder turns the bow the other way: the model knows the side.
            let z = m::zigzag(&tr, APPROACH_S, ZIGZAG_DEG, model.rudder_sign());
            f.set(Measure::FirstOvershoot, z.first_overshoot);
            f.set(Measure::SecondOvershoot, z.second_overshoot);
            let run = z
                .initial_turning_time
                .map(|t| distance_run(&tr, APPROACH_S, APPROACH_S + t) / l);
            f.set(Measure::InitialTurning, run);
        }
        f
    }
}

/// The horizontal distance run by CO between times `a` and `b` (s), m: the rows' chords,
/// the last one cut at `b`.
fn distance_run(tr: &Trajectory, a: f64, b: f64) -> f64 {
    let mut d = 0.0;
    for w in tr.rows.windows(2) {
        let (r0, r1) = (&w[0], &w[1]);
        if r1.t <= a || r0.t >= b {
            continue;
        }
        let f = ((b - r0.t) / (r1.t - r0.t)).min(1.0);
        let dx = r1.state.position_m[0] - r0.state.position_m[0];
        let dy = r1.state.position_m[1] - r0.state.position_m[1];
        d += f * dx.hypot(dy);
    }
    d
}

/// The largest heel after `t_e` (s), degrees: the angle of the body y axis below the
/// horizontal, `asin(R_zy)`, whatever the heading (an Euler roll or a twist about body x
/// mixes in the heading near 180 degrees).
fn largest_heel_deg(tr: &Trajectory, t_e: f64) -> Option<f64> {
    tr.rows
        .iter()
        .filter(|r| r.t >= t_e)
        .map(|r| {
            let rot = hydrosim::dynamics::rotation(&r.state.attitude);
            rot[2][1].clamp(-1.0, 1.0).asin().abs().to_degrees()
        })
        .reduce(f64::max)
}
