//! Scenario files (TOML): robot parameters (the report's values as defaults), the models to
//! use, the initial state, a sequence of timed events, the duration and the output rate.
//!
//! ```toml
//! name = "dive"
//! duration_s = 400.0
//! damping = "cfd"                  # or "analytic" (the report's textbook model)
//! coefficients = "../../coefficients/example.json"   # relative to this file
//! restoring = "table"              # or "quadrature" (every step), or "none"
//! buoyancy_table = "robot-upright.json"   # optional: a table file (a mesh's), else the hull's
//! [robot.hull]                     # optional: the hull (default the report's cylinder);
//! name = "faired"                  # offsets `file`s are read beside the scenario
//! [[robot.hull.piece]]
//! kind = "offsets"
//! file = "faired.csv"
//! integrator = "rk4"               # or "dp45"
//! [lift]                           # optional: body_lift, rudder_effective_angle (true), ...
//! [initial]
//! position_m = [0.0, 0.0, 0.057]   # NED position of CO, z down
//! euler_deg = [0.0, 0.0, 0.0]      # roll, pitch (nose up +), yaw
//! [[event]]
//! t_s = 0.0
//! action = "actuator_out"          # actuator_in, water_in, water_out, hold, rudder, thrust,
//!                                  # heading, depth, pitch (autopilots; [autopilot] gains)
//! ```

use crate::added_mass::AddedMassSettings;
use crate::analytic::DragModel;
use crate::autopilot::AutopilotSettings;
use crate::lift::LiftSettings;
use crate::robot::Robot;
use serde::{Deserialize, Serialize};

pub use crate::event::{Action, ActionName, Event, EventRecord, MAX_DEPTH_M};

/// Which damping model the simulation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum DampingChoice {
    /// The fitted CFD sets of a coefficient file (with its rotational damping and added mass).
    #[default]
    Cfd,
    /// The report's textbook drag model with strip-theory rotational damping, and the added
    /// mass chosen by `[added_mass]` (default the panel method on the robot's hull).
    Analytic,
}

/// How buoyancy and its centre are found each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum RestoringChoice {
    /// Bilinear lookup in a buoyancy table made at start-up (1 mm x 1 degree, as the report).
    #[default]
    Table,
    /// Direct quadrature at every evaluation.
    Quadrature,
    /// No gravity and no buoyancy (for tests of the other terms).
    None,
}

/// The most output rows a scenario may ask for (`duration_s x output_rate_hz`): a run at
/// this cap and [`MAX_STEPS`] peaks at about 1.1 GB (the rows, their CSV and plot), measured.
pub const MAX_OUTPUT_ROWS: f64 = 1e6;

/// The most fixed steps a scenario may ask for (`duration_s / step_s` with RK4): 2e7 steps
/// are minutes of computing.
pub const MAX_STEPS: f64 = 2e7;

/// The integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum IntegratorChoice {
    /// Fixed-step classic Runge-Kutta 4.
    #[default]
    Rk4,
    /// Adaptive Dormand-Prince 5(4).
    Dp45,
}

/// The initial state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Initial {
    /// NED position of CO, m (z = depth).
    pub position_m: [f64; 3],
    /// Roll, pitch, yaw, degrees.
    pub euler_deg: [f64; 3],
    /// Body velocity `[u v w p q r]`, m/s and rad/s.
    pub velocity: [f64; 6],
    /// Ballast water, litres.
    pub ballast_l: f64,
    /// Battery position as a fraction of its travel (0 retracted, 1 extended).
    pub battery: f64,
    /// Rudder angle, degrees.
    pub rudder_deg: f64,
    /// Thrust, N.
    pub thrust_n: f64,
}

impl Initial {
    /// Each value finite and in its physical domain, the message naming its key.
    fn check(&self) -> Result<(), ScenarioError> {
        let bad = |key: &str, expected: &str, found: String| -> Result<(), ScenarioError> {
            Err(format!("initial.{key}: expected {expected}, found {found}").into())
        };
        let p = self.position_m;
        if p.iter().any(|v| !v.is_finite()) || p[0].abs() > 1e5 || p[1].abs() > 1e5 {
            return bad(
                "position_m",
                "finite north and east positions within 100 km",
                format!("{p:?}"),
            );
        }
        if !(-10.0..=MAX_DEPTH_M).contains(&p[2]) {
            return bad(
                "position_m",
                "a depth from -10 m (above the surface) to 11,000 m (the deepest ocean)",
                format!("{}", p[2]),
            );
        }
        if self
            .euler_deg
            .iter()
            .any(|v| !(v.is_finite() && v.abs() <= 360.0))
        {
            return bad(
                "euler_deg",
                "roll, pitch and yaw in degrees within +-360",
                format!("{:?}", self.euler_deg),
            );
        }
        let v = self.velocity;
        if v.iter().any(|x| !x.is_finite())
            || v[..3].iter().any(|x| x.abs() > 50.0)
            || v[3..].iter().any(|x| x.abs() > 10.0)
        {
            return bad(
                "velocity",
                "[u v w] within +-50 m/s and [p q r] within +-10 rad/s",
                format!("{v:?}"),
            );
        }
        if !(self.thrust_n.is_finite() && self.thrust_n.abs() <= crate::event::MAX_THRUST_N) {
            return bad(
                "thrust_n",
                "a thrust within +-10,000 N",
                format!("{}", self.thrust_n),
            );
        }
        if !(self.rudder_deg.is_finite() && self.rudder_deg.abs() <= 90.0) {
            return bad(
                "rudder_deg",
                "a rudder angle within +-90 degrees",
                format!("{}", self.rudder_deg),
            );
        }
        Ok(())
    }
}

impl Default for Initial {
    fn default() -> Self {
        Initial {
            position_m: [0.0, 0.0, 1.0],
            euler_deg: [0.0; 3],
            velocity: [0.0; 6],
            ballast_l: 0.0,
            battery: 0.0,
            rudder_deg: 0.0,
            thrust_n: 0.0,
        }
    }
}

/// A scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Scenario {
    /// Name (used in output file names).
    pub name: String,
    /// What the scenario reproduces, in words.
    pub description: String,
    /// Duration, s.
    pub duration_s: f64,
    /// Output rows per second.
    pub output_rate_hz: f64,
    /// Integrator.
    pub integrator: IntegratorChoice,
    /// RK4 step, s (the report: stable only below 0.01 s in Simulink); with Dormand-Prince,
    /// how often a zig-zag's heading is watched near a switch (further from it, at half the
    /// time the heading rate needs to reach the switch angle).
    pub step_s: f64,
    /// Dormand-Prince relative and absolute tolerance.
    pub tolerance: [f64; 2],
    /// Largest Dormand-Prince step, s.
    pub max_step_s: f64,
    /// The most Dormand-Prince steps (accepted and rejected) the run may try; a run that
    /// needs more fails, naming the time it reached (default and largest [`MAX_STEPS`]).
    /// What bounds the cost of a stiff or chattering model.
    pub max_steps: f64,
    /// Damping model.
    pub damping: DampingChoice,
    /// Coefficient file for `damping = "cfd"`, relative to the scenario file.
    pub coefficients: Option<String>,
    /// Parameters of the analytic model (`damping = "analytic"`). Its linear damping is
    /// [-1.5, -4, -4] N s/m by default: the report needed non-zero linear damping for the
    /// float to settle and gives no values.
    pub analytic: DragModel,
    /// How the added mass is computed with `damping = "analytic"` (default the panel method
    /// on the robot's hull); with `damping = "cfd"` the coefficient file's is used.
    pub added_mass: AddedMassSettings,
    /// Autopilot gains and design (`heading`, `depth` and `pitch` events engage them).
    pub autopilot: AutopilotSettings,
    /// The lift that single-axis runs do not measure: body lift and the rudder at its
    /// effective angle of attack ([`crate::lift`]; both on by default, analytic values).
    pub lift: LiftSettings,
    /// Restoring model.
    pub restoring: RestoringChoice,
    /// A buoyancy table file for `restoring = "table"` (written by `hydrofit buoyancy`, for
    /// a mesh its `-upright.json`), relative to the scenario file. Default: a table made at
    /// start-up from the robot's hull. The table's zero-heel centre is turned with the roll,
    /// as for an axisymmetric hull.
    pub buoyancy_table: Option<String>,
    /// The robot.
    pub robot: Robot,
    /// Initial state.
    pub initial: Initial,
    /// Events, in any order (sorted by time when run).
    #[serde(rename = "event")]
    pub events: Vec<Event>,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            name: "scenario".into(),
            description: String::new(),
            duration_s: 60.0,
            output_rate_hz: 10.0,
            integrator: IntegratorChoice::Rk4,
            step_s: 0.005,
            tolerance: [1e-7, 1e-9],
            max_step_s: 0.05,
            max_steps: MAX_STEPS,
            damping: DampingChoice::Cfd,
            coefficients: None,
            analytic: DragModel {
                linear: [-1.5, -4.0, -4.0],
                ..DragModel::default()
            },
            added_mass: AddedMassSettings::default(),
            autopilot: AutopilotSettings::default(),
            lift: LiftSettings::default(),
            restoring: RestoringChoice::Table,
            buoyancy_table: None,
            robot: Robot::default(),
            initial: Initial::default(),
            events: Vec::new(),
        }
    }
}

/// Why a scenario file is not valid: the line when the TOML parser knows it, and what was
/// expected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ScenarioError {
    /// 1-based line of the scenario text, when known.
    pub line: Option<usize>,
    /// What is wrong, in words.
    pub message: String,
}

impl ScenarioError {
    fn new(message: impl Into<String>) -> Self {
        ScenarioError {
            line: None,
            message: message.into(),
        }
    }
}

impl From<String> for ScenarioError {
    fn from(message: String) -> Self {
        ScenarioError::new(message)
    }
}

impl From<&str> for ScenarioError {
    fn from(message: &str) -> Self {
        ScenarioError::new(message)
    }
}

impl Scenario {
    /// Parse a scenario TOML and check it. A hull offsets piece that names a `file` needs
    /// [`Scenario::from_toml_in`].
    pub fn from_toml(text: &str) -> Result<Self, ScenarioError> {
        Self::from_toml_in(text, std::path::Path::new("."))
    }

    /// Parse a scenario TOML given in folder `dir`: the robot's hull offsets files are read
    /// relative to it; then check it.
    pub fn from_toml_in(text: &str, dir: &std::path::Path) -> Result<Self, ScenarioError> {
        let mut s = Self::parse(text)?;
        let locate = |mut e: ScenarioError| {
            if e.line.is_none() {
                e.line = crate::keyline::leading_key(&e.message)
                    .and_then(|k| crate::keyline::line_of(text, k));
            }
            e
        };
        s.robot.hull.read_offsets_files(dir).map_err(|e| {
            let place = match (&e.file, e.line) {
                (Some(f), Some(l)) => format!("{}:{l}: ", f.display()),
                (Some(f), None) => format!("{}: ", f.display()),
                _ => String::new(),
            };
            ScenarioError::new(format!("robot.hull: {place}{}", e.message))
        })?;
        s.validate().map_err(locate)?;
        Ok(s)
    }

    fn parse(text: &str) -> Result<Self, ScenarioError> {
        toml::from_str(text).map_err(|e| ScenarioError {
            line: e
                .span()
                .map(|sp| text[..sp.start.min(text.len())].matches('\n').count() + 1),
            message: e.message().to_string(),
        })
    }

    /// Refuse a run whose output or step count is beyond the caps ([`MAX_OUTPUT_ROWS`],
    /// [`MAX_STEPS`]), with the estimate and the setting to change, and a Dormand-Prince
    /// tolerance that is not positive.
    fn check_cost(&self) -> Result<(), ScenarioError> {
        let rows = self.duration_s * self.output_rate_hz;
        if rows.is_nan() || rows > MAX_OUTPUT_ROWS {
            return Err(format!(
                "duration_s x output_rate_hz = {rows:.3e} output rows, beyond the cap of {MAX_OUTPUT_ROWS:.0e} (about 1 GB at peak): lower output_rate_hz or duration_s"
            )
            .into());
        }
        let steps = match self.integrator {
            IntegratorChoice::Rk4 => self.duration_s / self.step_s,
            IntegratorChoice::Dp45 => 0.0,
        };
        let fewest = self.duration_s / self.max_step_s;
        if self.integrator == IntegratorChoice::Dp45 && (fewest.is_nan() || fewest > MAX_STEPS) {
            return Err(format!(
                "max_step_s: duration_s / max_step_s = {fewest:.3e} Dormand-Prince steps at least, beyond the cap of {MAX_STEPS:.0e}: raise max_step_s"
            )
            .into());
        }
        if !(self.max_steps >= 1.0 && self.max_steps <= MAX_STEPS && self.max_steps.fract() == 0.0)
        {
            return Err(format!(
                "max_steps = {}: expected a whole number of Dormand-Prince steps from 1 to {MAX_STEPS:.0e}",
                self.max_steps
            )
            .into());
        }
        if steps.is_nan() || steps > MAX_STEPS {
            return Err(format!(
                "duration_s / step_s = {steps:.3e} RK4 steps, beyond the cap of {MAX_STEPS:.0e} (minutes of computing): raise step_s (the report's cases run at 0.005 s) or use integrator = \"dp45\""
            )
            .into());
        }
        let [rtol, atol] = self.tolerance;
        if !(rtol >= 1e-12 && atol >= 1e-15 && rtol.is_finite() && atol.is_finite()) {
            return Err(format!(
                "tolerance = [{rtol}, {atol}]: the Dormand-Prince relative tolerance must be at least 1e-12 and the absolute at least 1e-15 (default [1e-7, 1e-9])"
            )
            .into());
        }
        Ok(())
    }

    /// Check ranges.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        for (key, v) in [
            ("duration_s", self.duration_s),
            ("output_rate_hz", self.output_rate_hz),
            ("step_s", self.step_s),
            ("max_step_s", self.max_step_s),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("{key} must be a finite number above 0, found {v}").into());
            }
        }
        self.check_cost()?;
        self.added_mass.check().map_err(ScenarioError::new)?;
        self.initial.check()?;
        self.robot.check().map_err(ScenarioError::new)?;
        for (k, e) in self.events.iter().enumerate() {
            if !(e.t_s >= 0.0 && e.t_s <= self.duration_s) {
                return Err(format!(
                    "event[{k}].t_s = {} is outside the duration 0..{}",
                    e.t_s, self.duration_s
                )
                .into());
            }
            let limit = self.robot.rudder_limit_deg;
            let rudder = match e.action {
                Action::Rudder { angle_rad } => Some(angle_rad),
                Action::Zigzag { rudder_rad, .. } => Some(rudder_rad),
                _ => None,
            };
            if let Some(a) = rudder.filter(|a| a.abs() > limit.to_radians()) {
                return Err(format!(
                    "{} event at {} s needs a rudder value within +-{limit} degrees, found {:?}",
                    if matches!(e.action, Action::Zigzag { .. }) {
                        "zigzag"
                    } else {
                        "rudder"
                    },
                    e.t_s,
                    a.to_degrees()
                )
                .into());
            }
        }
        if !(0.0..=1.0).contains(&self.initial.battery) {
            return Err("initial.battery must be between 0 (retracted) and 1 (extended)".into());
        }
        if self.initial.ballast_l < 0.0 || self.initial.ballast_l > self.robot.ballast_capacity_l {
            return Err("initial.ballast_l must be between 0 and the tank capacity".into());
        }
        self.robot
            .hull
            .validate()
            .map_err(|e| ScenarioError::new(format!("robot.hull: {}", e.message)))?;
        Ok(())
    }
}
