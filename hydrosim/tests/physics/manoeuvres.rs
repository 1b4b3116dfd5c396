//! The standard manoeuvres: the measurements against a trajectory drawn by hand (a circle),
//! and the robot's own turning circles, zig-zags and pull-outs.

use hydrosim::coefficients::CoefficientFile;
use hydrosim::lift::{BodyLift, LiftSettings};
use hydrosim::manoeuvres::{self, Manoeuvre};
use hydrosim::scenario::Scenario;
use hydrosim::sim::{Forces, Model, Row, Trajectory};
use hydrosim::state::State;
use std::path::PathBuf;

fn coefficients() -> CoefficientFile {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../coefficients/example.json");
    CoefficientFile::read(&p).unwrap()
}

/// Straight north for 10 s at `u`, then a circle of radius `r_c` to starboard, drift `beta`.
fn drawn(u: f64, r_c: f64, beta: f64) -> Trajectory {
    let w = u / r_c;
    let mut rows = Vec::new();
    for k in 0..=4000 {
        let t = 0.05 * k as f64;
        let (pos, psi, r) = if t <= 10.0 {
            ([u * t, 0.0, 0.0], 0.0, 0.0)
        } else {
            let a = w * (t - 10.0);
            ([10.0 * u + r_c * a.sin(), r_c * (1.0 - a.cos()), 0.0], a, w)
        };
        // The velocity in the body frame: speed u at drift beta (bow inside the turn).
        let (uu, vv) = if t <= 10.0 {
            (u, 0.0)
        } else {
            (u * beta.cos(), -u * beta.sin())
        };
        rows.push(Row {
            t,
            state: State {
                position_m: pos,
                attitude: [1.0, 0.0, 0.0, 0.0],
                velocity: [uu, vv, 0.0, 0.0, 0.0, r],
                ..State::default()
            },
            euler: [0.0, 0.0, hydrosim::autopilot::angle_error(psi, 0.0)],
            thrust_n: 0.0,
            forces: Forces::default(),
        });
    }
    Trajectory { rows, steps: 0 }
}

#[test]
fn the_turning_circle_of_a_drawn_circle_has_its_geometry() {
    let tc = manoeuvres::turning_circle(&drawn(1.0, 5.0, 0.1), 10.0).unwrap();
    // Entering the circle at once: advance = transfer = R, tactical diameter = 2R.
    assert!((tc.advance.unwrap() - 5.0).abs() < 1e-3, "{tc:?}");
    assert!((tc.transfer.unwrap() - 5.0).abs() < 1e-3, "{tc:?}");
    assert!(
        (tc.tactical_diameter.unwrap() - 10.0).abs() < 1e-3,
        "{tc:?}"
    );
    assert!((tc.steady_diameter - 10.0).abs() < 1e-9, "{tc:?}");
    assert!((tc.drift_deg - 0.1f64.to_degrees()).abs() < 1e-9 && tc.speed_loss.abs() < 1e-12);
}

fn base() -> Scenario {
    Scenario {
        initial: hydrosim::scenario::Initial {
            position_m: [0.0, 0.0, 0.057],
            velocity: [1.2, 0.0, 0.0, 0.0, 0.0, 0.0],
            thrust_n: 20.0,
            ..Default::default()
        },
        ..Scenario::default()
    }
}

fn run(s: &Scenario) -> Trajectory {
    hydrosim::sim::run(s, &Model::new(s, Some(coefficients())).unwrap()).unwrap()
}

#[test]
fn port_and_starboard_turning_circles_mirror_and_the_steady_turn_is_a_circle() {
    let circle = |d: f64| {
        let s = Manoeuvre::TurningCircle { rudder_deg: d }.scenario(&base(), 30.0, 300.0);
        let tc = manoeuvres::turning_circle(&run(&s), 30.0).unwrap();
        println!("turning circle at {d} deg: {tc:?}");
        tc
    };
    let (stbd, port) = (circle(10.0), circle(-10.0));
    // The robot is port/starboard symmetric but for its rudder below the axis: the two
    // circles agree closely and turn opposite ways.
    let (ds, dp) = (
        stbd.tactical_diameter.unwrap(),
        port.tactical_diameter.unwrap(),
    );
    assert!((stbd.steady_diameter - port.steady_diameter).abs() < 0.02 * stbd.steady_diameter);
    assert!((ds - dp).abs() < 0.05 * ds, "{ds} {dp}");
    assert!(stbd.yaw_rate > 0.0 && port.yaw_rate < 0.0);
    // A slow, wide turn: the tactical diameter is about the steady diameter.
    assert!((ds / stbd.steady_diameter - 1.0).abs() < 0.25, "{stbd:?}");
    assert!(
        stbd.advance.unwrap() > 0.0 && stbd.speed_loss > 0.0 && stbd.speed_loss < 0.2,
        "{stbd:?}"
    );
}

#[test]
fn a_zigzag_reverses_at_its_switch_heading_and_overshoots() {
    let s = Manoeuvre::ZigZag {
        rudder_deg: 10.0,
        switch_deg: 10.0,
    }
    .scenario(&base(), 30.0, 200.0);
    let tr = run(&s);
    let z = manoeuvres::zigzag(&tr, 30.0, 10.0, 1.0);
    println!("10/10 zig-zag: {z:?}");
    let (o1, o2) = (z.first_overshoot.unwrap(), z.second_overshoot.unwrap());
    assert!(o1 > 0.0 && o2 > 0.0 && o1 < 10.0 && o2 < 20.0, "{z:?}");
    assert!(z.initial_turning_time.unwrap() > 0.0);
    // The rudder really reversed: it reached both sides.
    let (lo, hi) = tr.rows.iter().fold((0.0f64, 0.0f64), |(a, b), r| {
        (a.min(r.state.rudder_rad), b.max(r.state.rudder_rad))
    });
    assert!((hi.to_degrees() - 10.0).abs() < 1e-6 && (lo.to_degrees() + 10.0).abs() < 1e-6);
}

#[test]
fn the_pull_out_tells_the_stable_robot_from_the_unstable_one() {
    let pull = |lift: LiftSettings| {
        let s = Scenario {
            lift,
            ..Manoeuvre::PullOut {
                rudder_deg: 10.0,
                turn_s: 60.0,
            }
            .scenario(&base(), 30.0, 180.0)
        };
        manoeuvres::residual_yaw_rate(&run(&s), 90.0).unwrap()
    };
    let stable = pull(LiftSettings::default());
    let hoerner = pull(LiftSettings {
        body_lift: BodyLift::Hoerner,
        ..LiftSettings::default()
    });
    println!("residual yaw rate after the pull-out: {stable:.2e} rad/s (default), {hoerner:.3} rad/s (Hoerner)");
    assert!(stable.abs() < 1e-3, "{stable}");
    assert!(hoerner.abs() > 0.3, "{hoerner}");
}

#[test]
fn a_drawn_heading_change_has_its_overshoot_and_settling_time() {
    // 0 to 95 degrees in 10 s, back to 90 by 15 s, then held: overshoot 5 degrees, within 1
    // degree from t = 14 s.
    let rows = (0..=400)
        .map(|k| {
            let t = 0.05 * k as f64;
            let deg = if t <= 10.0 {
                9.5 * t
            } else if t <= 15.0 {
                95.0 - (t - 10.0)
            } else {
                90.0
            };
            let r = if t <= 10.0 {
                0.166
            } else if t <= 15.0 {
                -0.017
            } else {
                0.0
            };
            Row {
                t,
                state: State {
                    velocity: [1.0, 0.0, 0.0, 0.0, 0.0, r],
                    ..State::default()
                },
                euler: [0.0, 0.0, f64::to_radians(deg)],
                thrust_n: 0.0,
                forces: Forces::default(),
            }
        })
        .collect();
    let h = manoeuvres::heading_change(&Trajectory { rows, steps: 0 }, 0.0, 90.0);
    assert!((h.overshoot_deg - 5.0).abs() < 1e-9, "{h:?}");
    assert!((h.settling_time.unwrap() - 14.0).abs() < 0.051, "{h:?}");
}

#[test]
fn measurements_of_runs_too_short_for_them_say_so_and_never_panic() {
    let empty = Trajectory {
        rows: Vec::new(),
        steps: 0,
    };
    assert_eq!(manoeuvres::residual_yaw_rate(&empty, 0.0), None);
    assert!(manoeuvres::turning_circle(&empty, 0.0).is_none());
    let tr = drawn(1.0, 5.0, 0.0);
    assert_eq!(manoeuvres::residual_yaw_rate(&tr, 1e6), None);
    let z = manoeuvres::zigzag(&empty, 0.0, 10.0, 1.0);
    assert!(z.first_overshoot.is_none() && z.initial_turning_time.is_none());
    let h = manoeuvres::heading_change(&empty, 0.0, 90.0);
    assert!(h.settling_time.is_none());
}
