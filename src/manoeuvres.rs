//! The standard manoeuvres of a surface scenario (ITTC 7.5-04-02-01): turning circles at
//! the report's rudder angles, zig-zags, a pull-out and closed-loop heading changes, run with
//! [`hydrosim::manoeuvres`]; their numbers as Markdown, and each run's trajectory as CSV and
//! PNG. The straight-line stability criterion at the approach speed says whether the robot
//! runs straight at all, and so how the open-loop runs are to be read.

use crate::error::Result;
use hydrosim::manoeuvres::{self as m, Manoeuvre};
use hydrosim::sim::Commands;
use std::fmt::Write as _;
use std::path::Path;

/// Straight approach before each manoeuvre, s (the autopilot holds the heading).
pub const APPROACH_S: f64 = 30.0;

/// A standard manoeuvre and how long it runs after the approach, s: the one definition the
/// manoeuvre page, validation's checks and draws and their page text read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Standard {
    /// The manoeuvre.
    pub manoeuvre: Manoeuvre,
    /// Its run after the approach, s.
    pub run_s: f64,
}

/// The turning circles' run after the approach, s (long enough for the steady turn).
pub const TURN_S: f64 = 400.0;
/// The report's rudder angles, degrees (negative turns the bow to port in its convention).
pub const TURN_RUDDERS_DEG: [f64; 4] = [0.0, -5.0, -7.5, -10.0];
/// The -10 degree turning circle: validation's turn.
pub const TURN_10: Standard = Standard {
    manoeuvre: Manoeuvre::TurningCircle { rudder_deg: -10.0 },
    run_s: TURN_S,
};
/// The 10/10 zig-zag (IMO MSC.137(76)).
pub const ZIGZAG_10_10: Standard = Standard {
    manoeuvre: Manoeuvre::ZigZag {
        rudder_deg: 10.0,
        switch_deg: 10.0,
    },
    run_s: 120.0,
};
/// The 10/20 zig-zag (the rudder stops at 10 degrees, so no 20/20).
pub const ZIGZAG_10_20: Standard = Standard {
    manoeuvre: Manoeuvre::ZigZag {
        rudder_deg: 10.0,
        switch_deg: 20.0,
    },
    run_s: 160.0,
};
/// How long the pull-out turns at -10 degrees before the rudder returns to 0, s.
pub const PULL_OUT_TURN_S: f64 = 90.0;
/// The pull-out after [`PULL_OUT_TURN_S`] of the -10 degree turn.
pub const PULL_OUT_10: Standard = Standard {
    manoeuvre: Manoeuvre::PullOut {
        rudder_deg: -10.0,
        turn_s: PULL_OUT_TURN_S,
    },
    run_s: 240.0,
};
/// The closed-loop heading changes, degrees, and their run, s.
pub const HEADING_CHANGES_DEG: [f64; 2] = [90.0, 180.0];
/// The heading changes' run after the approach, s.
pub const HEADING_CHANGE_S: f64 = 150.0;

/// The manoeuvres run: turning circles at the report's rudder angles (the report's sign:
/// negative turns the bow to port), 10/10 and 10/20 zig-zags (the rudder stops at 10
/// degrees, so no 20/20), a pull-out after the 10 degree turn, and closed-loop heading
/// changes of 90 and 180 degrees.
pub fn standard_set() -> Vec<(Manoeuvre, f64)> {
    let mut v: Vec<(Manoeuvre, f64)> = TURN_RUDDERS_DEG
        .into_iter()
        .map(|d| (Manoeuvre::TurningCircle { rudder_deg: d }, TURN_S))
        .collect();
    for s in [ZIGZAG_10_10, ZIGZAG_10_20, PULL_OUT_10] {
        v.push((s.manoeuvre, s.run_s));
    }
    for c in HEADING_CHANGES_DEG {
        v.push((Manoeuvre::HeadingChange { change_deg: c }, HEADING_CHANGE_S));
    }
    v
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "not reached".into())
}

/// Run the standard set from the scenario at `base` and write `manoeuvres.md`, and a CSV and
/// a PNG per manoeuvre, into `out`. Returns the Markdown.
pub fn run(base: &Path, out: &Path) -> Result<String> {
    let inputs = crate::simulate::read_inputs(base)?;
    run_with(base, &inputs, None, out)
}

/// Where the model's lift comes from, in words.
fn lift_source(model: &hydrosim::sim::Model) -> String {
    let planes = model.measured_planes();
    let measured: Vec<&str> = hydrosim::coefficients::manoeuvring::Plane::ALL
        .into_iter()
        .filter(|p| planes.contains(*p))
        .map(|p| p.name())
        .collect();
    if measured.is_empty() {
        "Lift: analytic (the scenario's `[lift]`: body lift and the rudder at its effective angle); the coefficient file has no measured manoeuvring derivatives.".into()
    } else {
        format!(
            "Lift: the coefficient file's measured manoeuvring derivatives in the {} plane(s), ahead; they include the added-mass coupling, which is left out of C_A there. Elsewhere, and astern, the analytic lift of `[lift]`.",
            measured.join(" and ")
        )
    }
}

/// [`run`] with the scenario's files already read; `coefficients` names the coefficient
/// file when it replaces the scenario's own (for the page's header).
pub fn run_with(
    base: &Path,
    inputs: &crate::simulate::Inputs,
    coefficients: Option<&Path>,
    out: &Path,
) -> Result<String> {
    let b = &inputs.scenario;
    let with = coefficients.map_or_else(String::new, |c| {
        format!(" with the coefficient file `{}`", c.display())
    });
    let mut md = format!(
        "# Standard manoeuvres\n\nITTC 7.5-04-02-01 definitions, run by `hydrofit run` from `{}`{with} ({} damping, its thrust and robot). Each starts with a {APPROACH_S} s straight approach on the heading autopilot; the manoeuvre is executed at t = {APPROACH_S} s. Rudder angles in the report's sign (negative: bow to port). Lengths in m, angles in degrees, times in s.\n\n",
        base.display(),
        format!("{:?}", b.damping).to_lowercase()
    );
    let base_model = inputs.model(b, base)?;
    let _ = write!(md, "{}\n\n", lift_source(&base_model));
    let rudder_sign = base_model.rudder_sign();
    let from_data = inputs
        .coefficients
        .as_ref()
        .is_some_and(|c| c.rudder_sign().from_data);
    let _ = write!(
        md,
        "Rudder sign: {}\n\n",
        match (from_data, rudder_sign > 0.0) {
            (true, true) => "the coefficient file's rudder sets turn the bow to starboard for a positive angle (this crate's convention).",
            (true, false) => "the coefficient file's rudder sets turn the bow to port for a positive angle: the zig-zags reverse on the heading change to that side, and the rudder lift takes the angle in this crate's sign.",
            (false, _) => "a positive rudder angle turns the bow to starboard (this crate's convention; the coefficient file, if any, has no rudder sets to say otherwise).",
        }
    );
    let mut rows = Vec::new();
    let set = standard_set();
    let bar = crate::progress::Progress::new("manoeuvres", set.len(), "manoeuvres");
    for (man, run_s) in set {
        let s = man.scenario(b, APPROACH_S, run_s);
        let model = inputs.model(&s, base)?;
        let tr = crate::simulate::run(base, &s, &model)?;
        let csv = out.join(format!("{}.csv", s.name));
        crate::io::write_atomic(&csv, crate::simulate::csv(&tr).as_bytes())?;
        crate::report::sim_plots::figure(&tr, &s.description, &csv.with_extension("png"))?;
        if rows.is_empty() {
            // Straight running at the approach's steady speed.
            let at = tr
                .rows
                .iter()
                .rev()
                .find(|r| r.t <= APPROACH_S)
                .map(|r| r.state)
                .unwrap_or_default();
            let c = Commands {
                thrust_n: tr.rows.first().map(|r| r.thrust_n).unwrap_or(0.0),
                ..Commands::default()
            };
            let sr = model
                .straight_running(&at, &c)
                .map_err(|e| crate::Error::invalid(base, None, e.to_string()))?;
            let verdict = if sr.criterion_says_stable() {
                "C > 0: the robot is directionally stable. It runs straight with the rudder at 0, and a turn ends when the rudder returns to 0 (pull-out below)."
            } else {
                "C < 0: the robot is directionally unstable. With the rudder at 0 a small disturbance grows into a turn, and the open-loop runs end in loops whatever the rudder: that, not the rudder, sets their radius. Only feedback runs it straight."
            };
            let _ = write!(
                md,
                "## Straight-line stability\n\n{}\n\n{verdict}\n\n",
                sr.summary()
            );
        }
        rows.push((man, tr));
        bar.tick();
    }
    bar.finish();
    write_tables(&mut md, &rows, rudder_sign);
    crate::io::write_atomic(&out.join("manoeuvres.md"), md.as_bytes())?;
    Ok(md)
}

/// The tables of the page; `rudder_sign` +1 when a positive rudder turns the bow to
/// starboard, -1 to port.
fn write_tables(
    md: &mut String,
    rows: &[(Manoeuvre, hydrosim::sim::Trajectory)],
    rudder_sign: f64,
) {
    md.push_str("## Turning circles (open loop)\n\n| rudder | approach speed | advance | transfer | tactical diameter | steady turning diameter | drift angle | speed loss | steady yaw rate (rad/s) |\n|---|---|---|---|---|---|---|---|---|\n");
    for (man, tr) in rows {
        if let Manoeuvre::TurningCircle { rudder_deg } = man {
            // A rudder that turns less than 90 degrees in the run (rudder 0, or a small
            // asymmetry of a fitted zero-rudder set) shows "not reached" and its slow
            // steady circle: no threshold decides what counts as straight.
            if let Some(t) = m::turning_circle(tr, APPROACH_S) {
                let _ = writeln!(
                    md,
                    "| {rudder_deg} | {:.3} | {} | {} | {} | {:.2} | {:.2} | {:.1} % | {:.2e} |",
                    t.approach_speed,
                    opt(t.advance, 2),
                    opt(t.transfer, 2),
                    opt(t.tactical_diameter, 2),
                    t.steady_diameter,
                    t.drift_deg,
                    100.0 * t.speed_loss,
                    t.yaw_rate
                );
            }
        }
    }
    md.push_str("\n## Zig-zags (open loop)\n\n| rudder / heading | initial turning time | first overshoot | second overshoot | time to the second overshoot's extreme |\n|---|---|---|---|---|\n");
    for (man, tr) in rows {
        if let Manoeuvre::ZigZag {
            rudder_deg,
            switch_deg,
        } = man
        {
            let z = m::zigzag(
                tr,
                APPROACH_S,
                *switch_deg,
                rudder_deg.signum() * rudder_sign,
            );
            let _ = writeln!(
                md,
                "| {rudder_deg}/{switch_deg} | {} | {} | {} | {} |",
                opt(z.initial_turning_time, 1),
                opt(z.first_overshoot, 2),
                opt(z.second_overshoot, 2),
                opt(z.time_to_second_extreme, 1)
            );
        }
    }
    md.push_str("\nThe rudder stops at 10 degrees (and the CFD sets at 10), so the 20/20 zig-zag is run as 10/20.\n\n## Pull-out\n\n| rudder during the turn | turn | residual yaw rate (rad/s) |\n|---|---|---|\n");
    for (man, tr) in rows {
        if let Manoeuvre::PullOut { rudder_deg, turn_s } = man {
            let r = m::residual_yaw_rate(tr, APPROACH_S + turn_s)
                .map_or_else(|| "the run ends in the turn".into(), |r| format!("{r:.2e}"));
            let _ = writeln!(md, "| {rudder_deg} | {turn_s} s | {r} |");
        }
    }
    md.push_str("\nA residual yaw rate of 0 after the rudder returns to 0 is the test of directional stability.\n\n## Heading changes (closed loop, heading autopilot)\n\n| change | overshoot | time to stay within 1 degree |\n|---|---|---|\n");
    for (man, tr) in rows {
        if let Manoeuvre::HeadingChange { change_deg } = man {
            let h = m::heading_change(tr, APPROACH_S, *change_deg);
            let _ = writeln!(
                md,
                "| {change_deg} | {:.2} | {} |",
                h.overshoot_deg,
                opt(h.settling_time, 1)
            );
        }
    }
}
