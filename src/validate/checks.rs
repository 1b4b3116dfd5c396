//! The checks of the validation page: each the report's statement (with its figure), our
//! value, the criterion and why, and a verdict. Nominal runs use the scenarios' own
//! integrator (RK4 at their step); the numerical checks vary it.

use super::montecarlo::Spread;
use super::results::{tilt_spin, vertical_speed, APPROACH_S};
use crate::error::Result;
use hydrosim::manoeuvres::{self as m, Manoeuvre};
use hydrosim::scenario::{IntegratorChoice, Scenario};
use hydrosim::sim::Trajectory;
use std::path::Path;

/// The float depth the report's figures 42 and 43 settle at, m.
pub const REPORT_FLOAT_DEPTH_M: f64 = 0.057;
/// The resolution of the report's table of depths, m.
pub const REPORT_RESOLUTION_M: f64 = 0.001;

/// One check and its verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// What is checked.
    pub name: String,
    /// What the report says, with its figure or page.
    pub reference: String,
    /// Our value (with its 95 % interval where the Monte Carlo gives one).
    pub value: String,
    /// The criterion and why it is the right one.
    pub criterion: String,
    /// Whether it holds.
    pub pass: bool,
}

/// A nominal run of a scenario file: its scenario, trajectory and what it names.
pub struct Nominal {
    /// The scenario.
    pub scenario: Scenario,
    /// Its trajectory.
    pub trajectory: Trajectory,
}

/// The scenario file `path` with its files, its coefficient file replaced by `file` when the
/// scenario uses CFD damping and `file` is given.
pub fn inputs(
    path: &Path,
    file: Option<&hydrosim::coefficients::CoefficientFile>,
) -> Result<crate::simulate::Inputs> {
    let mut inputs = crate::simulate::read_inputs(path)?;
    if let (Some(f), true) = (file, inputs.coefficients.is_some()) {
        inputs.coefficients = Some(f.clone());
    }
    Ok(inputs)
}

/// Run the scenario file `path` (with `file` for its coefficients, see [`inputs`]) with
/// `change` applied to it.
pub fn nominal(
    path: &Path,
    file: Option<&hydrosim::coefficients::CoefficientFile>,
    change: impl FnOnce(&mut Scenario),
) -> Result<Nominal> {
    let inputs = inputs(path, file)?;
    let mut s = inputs.scenario.clone();
    change(&mut s);
    let model = inputs.model(&s, path)?;
    let trajectory = crate::simulate::run(path, &s, &model)?;
    Ok(Nominal {
        scenario: s,
        trajectory,
    })
}

fn tilt_deg(r: &hydrosim::sim::Row) -> f64 {
    tilt_spin(&r.state.attitude).0.to_degrees()
}

fn interval(s: Option<&Spread>, digits: usize) -> String {
    match s {
        Some(s) if s.n > 1 => format!(
            " (95 % of draws {:.digits$} to {:.digits$})",
            s.p95[0], s.p95[1]
        ),
        _ => String::new(),
    }
}

/// The float released at 1 m, level or nose up at 90 degrees: settles at the report's
/// depth, level.
pub fn float(name: &str, figure: u32, n: &Nominal, spread: Option<&Spread>) -> Check {
    let last = n.trajectory.rows.last();
    let z = last.map_or(f64::NAN, |r| r.state.position_m[2]);
    let tilt = last.map_or(f64::NAN, tilt_deg);
    Check {
        name: format!("{name}: settles at 0.057 m, level"),
        reference: format!("settles at 0.057 m, neutral (figure {figure})"),
        value: format!(
            "end depth {z:.4} m{}, tilt {tilt:.2} deg",
            interval(spread, 4)
        ),
        criterion: "depth within 1 mm of 0.057 m (the report's table resolution) and tilt within 1 deg: the float is a hydrostatic result, so it must agree to the data's resolution".into(),
        pass: (z - REPORT_FLOAT_DEPTH_M).abs() <= REPORT_RESOLUTION_M && tilt.abs() <= 1.0,
    }
}

/// The phases of a dive sequence and its checks: tilt, floor, return.
pub fn dive(name: &str, n: &Nominal, floor_spread: Option<&Spread>) -> Check {
    let rows = &n.trajectory.rows;
    let depth = |r: &hydrosim::sim::Row| r.state.position_m[2];
    let max_tilt = rows.iter().map(|r| tilt_deg(r).abs()).fold(0.0, f64::max);
    let deepest = rows.iter().map(depth).fold(f64::NEG_INFINITY, f64::max);
    let at_floor = rows
        .iter()
        .find(|r| depth(r) >= deepest - 0.01)
        .map(|r| r.t);
    let end = rows.last();
    let (z_end, tilt_end) = end.map_or((f64::NAN, f64::NAN), |r| (depth(r), tilt_deg(r)));
    // Back on the surface: the last time the depth came within 1 mm of where it ends.
    let surfaced = rows
        .iter()
        .rposition(|r| (depth(r) - z_end).abs() > REPORT_RESOLUTION_M)
        .and_then(|k| rows.get(k + 1))
        .map(|r| r.t);
    let level = rows
        .iter()
        .rposition(|r| tilt_deg(r).abs() > 1.0)
        .and_then(|k| rows.get(k + 1))
        .map(|r| r.t);
    let events: Vec<String> = n
        .scenario
        .events
        .iter()
        .map(|e| {
            let rec = hydrosim::event::EventRecord::from(*e);
            let name = serde_json::to_value(rec.action)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default();
            format!("{name} at {:.0} s", e.t_s)
        })
        .collect();
    let t = |v: Option<f64>| v.map_or("never".to_string(), |t| format!("{t:.1} s"));
    let pass = max_tilt >= 85.0
        && deepest > 1.0
        && (z_end - REPORT_FLOAT_DEPTH_M).abs() <= REPORT_RESOLUTION_M
        && tilt_end.abs() <= 1.0;
    Check {
        name: format!("{name}: tilts, dives, returns level"),
        reference: "the tilt reaches almost 87 deg (iteration 4, p. 12); the robot descends, the released water brings it back to the surface and level (iterations 5 and 7, figures 44-48)".into(),
        value: format!(
            "largest tilt {max_tilt:.1} deg; deepest {deepest:.3} m{} at {}; back within 1 mm of the surface at {}, level within 1 deg from {}; end depth {z_end:.4} m, tilt {tilt_end:.2} deg. Events: {}",
            interval(floor_spread, 3),
            t(at_floor),
            t(surfaced),
            t(level),
            events.join(", ")
        ),
        criterion: "tilt at least 85 deg (the report's 87 less a margin for its rounding), deeper than 1 m, ends within 1 mm of 0.057 m and within 1 deg of level: the sequence's purpose, as the report states it".into(),
        pass,
    }
}

/// Iteration 7: CFD damping against the textbook damping on dive sequence 1.
pub fn iteration7(cfd: &Nominal, analytic: &Nominal, speed: Option<&Spread>) -> Check {
    let fastest = |n: &Nominal| {
        n.trajectory
            .rows
            .iter()
            .map(vertical_speed)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (a, b) = (fastest(cfd), fastest(analytic));
    let sd = speed.map_or(f64::NAN, |s| s.sd);
    let diff = a - b;
    Check {
        name: "iteration 7: the CFD damping dives faster than the textbook damping".into(),
        reference: "\"greater depths are achieved in this case thus indicating lesser damping forces than estimated\" (results and discussion, 3)".into(),
        value: format!(
            "fastest descent {a:.4} m/s with the CFD damping, {b:.4} m/s with the textbook damping: difference {diff:+.4} m/s, {:.1} standard deviations of the CFD value's spread over the fitted coefficients ({sd:.2e} m/s)",
            diff / sd
        ),
        criterion: "faster by more than 2 standard deviations of the Monte Carlo over the fitted coefficients: the floor at 10 m stops both dives at the same depth, so the descent speed (set by the axial damping) is what \"less damping\" changes; a difference within the spread is not a finding".into(),
        pass: diff > 2.0 * sd,
    }
}

/// The turning circles of the standard set at the report's rudder angles and their
/// mirrored -10 degree turn.
pub struct Turns {
    /// `(rudder_deg, trajectory)` for 0, -5, -7.5, -10 and +10 degrees.
    pub runs: Vec<(f64, Trajectory)>,
    /// The coefficient file's rudder sign (`hydrosim::coefficients::rudder_sign::RudderSign`): +1 when a
    /// positive angle turns the bow to starboard (the report's convention), -1 to port.
    pub rudder_sign: f64,
}

/// The turning-circle checks: every rudder turns the bow to its side, tighter with more
/// rudder; port and starboard agree.
pub fn turns(t: &Turns, td: Option<&Spread>) -> Vec<Check> {
    let circle = |d: f64| {
        t.runs
            .iter()
            .find(|(r, _)| *r == d)
            .and_then(|(_, tr)| m::turning_circle(tr, APPROACH_S))
    };
    let tds: Vec<(f64, Option<f64>)> = [-5.0, -7.5, -10.0]
        .into_iter()
        .map(|d| (d, circle(d).and_then(|c| c.tactical_diameter)))
        .collect();
    let ordered = tds.iter().all(|(_, v)| v.is_some()) && tds.windows(2).all(|w| w[1].1 < w[0].1);
    // A negative rudder turns the bow to port (yaw rate < 0) in the report's convention,
    // to starboard in a file whose rudder sets say the opposite.
    let to_its_side = [-5.0, -7.5, -10.0]
        .into_iter()
        .all(|d| circle(d).is_some_and(|c| c.yaw_rate * t.rudder_sign < 0.0));
    let side = if t.rudder_sign < 0.0 {
        "starboard (the file's rudder sets turn the bow to port for a positive angle)"
    } else {
        "port"
    };
    let list: Vec<String> = tds
        .iter()
        .map(|(d, v)| {
            format!(
                "{d} deg: {}",
                v.map_or("not reached".into(), |v| format!("{v:.2} m"))
            )
        })
        .collect();
    let (minus, plus) = (
        circle(-10.0).and_then(|c| c.tactical_diameter),
        circle(10.0).and_then(|c| c.tactical_diameter),
    );
    let asym = match (minus, plus) {
        (Some(a), Some(b)) => (a - b).abs() / a.max(b),
        _ => f64::NAN,
    };
    vec![
        Check {
            name: "turning circles at -5, -7.5, -10 deg".into(),
            reference: "\"the surface navigation model demonstrates the turning on the surface brought about by a combination of thruster and rudder\"; no diameters are given (iteration 6)".into(),
            value: format!("tactical diameters {}{}", list.join(", "), interval(td, 2)),
            criterion: format!("every negative rudder turns the bow to {side}, the tactical diameter shrinking as the rudder grows: the only quantitative statement the report allows"),
            pass: ordered && to_its_side,
        },
        Check {
            name: "port and starboard symmetry at 10 deg".into(),
            reference: "the hull and its CFD sets are symmetric port to starboard".into(),
            value: format!(
                "tactical diameter {} m at -10 deg, {} m at +10 deg: {:.3} % apart",
                minus.map_or("-".into(), |v| format!("{v:.2}")),
                plus.map_or("-".into(), |v| format!("{v:.2}")),
                100.0 * asym
            ),
            criterion: "within 2 % (ITTC 7.5-04-02-01 reports both sides; a symmetric hull must turn alike)".into(),
            pass: asym <= 0.02,
        },
    ]
}

/// The 10/10 zig-zag against IMO MSC.137(76)'s criteria.
pub fn zigzag(tr: &Trajectory, rudder_sign: f64, first: Option<&Spread>) -> Check {
    let z = m::zigzag(tr, APPROACH_S, 10.0, rudder_sign);
    let (a, b) = (
        z.first_overshoot.unwrap_or(f64::NAN),
        z.second_overshoot.unwrap_or(f64::NAN),
    );
    Check {
        name: "10/10 zig-zag overshoots".into(),
        reference: "not in the report; IMO MSC.137(76) 5.4: first overshoot at most 10 deg when L/V < 10 s, second at most 25 deg".into(),
        value: format!(
            "first {a:.2} deg{}, second {b:.2} deg",
            interval(first, 2)
        ),
        criterion: "the IMO criteria for ships, the nearest standard for yaw checking: the robot's L/V is 0.95 s".into(),
        pass: a <= 10.0 && b <= 25.0,
    }
}

/// The scenario of `man` from the surface run `base` (read once into `inputs`, see
/// [`inputs`]), with the integrator `integ` at step `dt`.
pub fn manoeuvre(
    base: &Path,
    inputs: &crate::simulate::Inputs,
    man: Manoeuvre,
    (integ, dt): (IntegratorChoice, f64),
    run_s: f64,
) -> Result<Trajectory> {
    let mut s = man.scenario(&inputs.scenario, APPROACH_S, run_s);
    s.integrator = integ;
    s.step_s = dt;
    let model = inputs.model(&s, base)?;
    crate::simulate::run(base, &s, &model)
}
