//! Directional stability: the criterion from the sway-yaw derivatives against the
//! eigenvalues of the simulator's own linearisation, and what the body lift does to it.

use hydrosim::coefficients::CoefficientFile;
use hydrosim::lift::{BodyLift, LiftSettings};
use hydrosim::scenario::Scenario;
use hydrosim::sim::{initial_state, Commands, Model};
use std::path::PathBuf;

fn coefficients() -> CoefficientFile {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../coefficients/example.json");
    CoefficientFile::read(&p).unwrap()
}

/// The robot running straight on the surface at `u` m/s (CO at its floating depth, level).
fn straight(lift: LiftSettings, u: f64) -> hydrosim::sim::stability::StraightRunning {
    let s = Scenario {
        lift,
        ..Scenario::default()
    };
    let model = Model::new(&s, Some(coefficients())).unwrap();
    let mut y = initial_state(&s);
    y.position_m[2] = 0.057;
    y.velocity[0] = u;
    let c = Commands {
        thrust_n: 20.0,
        ..Commands::default()
    };
    model.straight_running(&y, &c).unwrap()
}

#[test]
fn the_criterion_and_the_simulators_eigenvalues_agree() {
    for (name, lift) in [
        (
            "default (Jorgensen's base lift, the rudder at its effective angle)",
            LiftSettings::default(),
        ),
        (
            "Hoerner's body lift",
            LiftSettings {
                body_lift: BodyLift::Hoerner,
                ..LiftSettings::default()
            },
        ),
        (
            "no lift",
            LiftSettings {
                body_lift: BodyLift::Off,
                rudder_effective_angle: false,
                ..LiftSettings::default()
            },
        ),
    ] {
        for u in [0.5, 1.0, 1.5] {
            let sr = straight(lift.clone(), u);
            println!("{name}, u {u}: {}", sr.summary());
            assert_eq!(
                sr.criterion_says_stable(),
                sr.model_says_stable(),
                "{name} u {u}"
            );
            // The reduced 2x2 model and the simulator's 6-DoF Jacobian agree closely: the
            // couplings the reduction drops (sway-roll through z_G) are small.
            for (a, b) in sr.reduced_eigenvalues.iter().zip(&sr.model_eigenvalues) {
                assert!(
                    (a.re - b.re).abs() < 0.05 * a.re.abs().max(0.1),
                    "{}",
                    sr.summary()
                );
            }
        }
    }
}

/// The report's robot: a flat-ended cylinder, so the default is Jorgensen's base lift.
fn base_lift() -> LiftSettings {
    LiftSettings::default()
}

fn no_body_lift() -> LiftSettings {
    LiftSettings {
        body_lift: BodyLift::Off,
        ..LiftSettings::default()
    }
}

/// The largest |r| over the last 5 s of a 30 s surface run at 20 N thrust, rudder 0, from
/// straight running at 1 m/s disturbed by v = 0.05 m/s.
fn late_yaw_rate(lift: LiftSettings) -> f64 {
    let s = Scenario {
        lift,
        duration_s: 30.0,
        initial: hydrosim::scenario::Initial {
            position_m: [0.0, 0.0, 0.057],
            velocity: [1.0, 0.05, 0.0, 0.0, 0.0, 0.0],
            thrust_n: 20.0,
            ..Default::default()
        },
        ..Scenario::default()
    };
    let model = Model::new(&s, Some(coefficients())).unwrap();
    let tr = hydrosim::sim::run(&s, &model).unwrap();
    tr.rows
        .iter()
        .filter(|r| r.t >= 25.0)
        .map(|r| r.state.velocity[5].abs())
        .fold(0.0, f64::max)
}

#[test]
fn without_its_body_lift_a_stable_robot_runs_straight_no_more() {
    // Stable with the base lift at the tail (criterion and eigenvalues), at every speed.
    for u in [0.5, 1.0, 1.5] {
        let sr = straight(base_lift(), u);
        assert!(
            sr.criterion_says_stable() && sr.model_says_stable(),
            "{}",
            sr.summary()
        );
        let bare = straight(no_body_lift(), u);
        assert!(
            !bare.criterion_says_stable() && !bare.model_says_stable(),
            "{}",
            bare.summary()
        );
        // The Munk moment is what is left: N_v < 0 (bow away from the drift).
        assert!(bare.derivatives[1][0] < 0.0);
    }
    // And in the time domain: the disturbance dies out, or grows into a loop.
    let (stable, bare) = (late_yaw_rate(base_lift()), late_yaw_rate(no_body_lift()));
    println!("late |r|: {stable:.2e} rad/s with the body lift, {bare:.3} rad/s without");
    assert!(stable < 1e-3, "{stable}");
    assert!(bare > 0.3, "{bare}");
}

#[test]
fn the_heading_autopilot_turns_90_degrees_at_1_m_s_and_settles() {
    use hydrosim::scenario::{Action, Initial};
    // 12.4 N holds about 1 m/s (20 N gives 1.268 m/s; drag goes as u^2).
    let s = Scenario {
        duration_s: 140.0,
        initial: Initial {
            position_m: [0.0, 0.0, 0.057],
            velocity: [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            thrust_n: 12.4,
            ..Default::default()
        },
        events: vec![
            event(0.0, Action::Heading { heading_rad: 0.0 }),
            event(
                20.0,
                Action::Heading {
                    heading_rad: 90f64.to_radians(),
                },
            ),
        ],
        ..Scenario::default()
    };
    s.validate().unwrap();
    let model = Model::new(&s, Some(coefficients())).unwrap();
    let tr = hydrosim::sim::run(&s, &model).unwrap();
    let at = |t: f64| tr.rows.iter().find(|r| (r.t - t).abs() < 1e-9).unwrap();
    assert!(
        (at(20.0).state.velocity[0] - 1.0).abs() < 0.03,
        "{}",
        at(20.0).state.velocity[0]
    );
    let yaw = |r: &hydrosim::sim::Row| r.euler[2].to_degrees();
    let peak = tr.rows.iter().map(yaw).fold(f64::MIN, f64::max);
    let late: Vec<_> = tr.rows.iter().filter(|r| r.t >= 110.0).collect();
    let (lo, hi) = late
        .iter()
        .map(|r| yaw(r))
        .fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
    let rudder_max = tr
        .rows
        .iter()
        .map(|r| r.state.rudder_rad.abs().to_degrees())
        .fold(0.0, f64::max);
    println!(
        "90 degree turn: overshoot {:.2} deg, last 30 s between {lo:.3} and {hi:.3} deg, largest rudder {rudder_max:.2} deg",
        peak - 90.0
    );
    assert!(peak - 90.0 < 5.0, "overshoot {}", peak - 90.0);
    assert!(lo > 89.5 && hi < 90.5, "{lo} {hi}");
    assert!(hi - lo < 0.05, "still oscillating: {lo} to {hi}");
    assert!(rudder_max <= s.robot.rudder_limit_deg + 1e-9);
}

#[test]
fn the_depth_and_pitch_holds_take_the_robot_to_1_m_level() {
    depth_and_pitch_hold(hydrosim::robot::Robot::default());
}

#[test]
fn a_robot_without_a_rudder_still_holds_depth_and_cannot_steer_by_heading() {
    // No rudder travel: no heading autopilot can be designed, the depth hold still is.
    let robot = hydrosim::robot::Robot {
        rudder_limit_deg: 0.0,
        ..Default::default()
    };
    depth_and_pitch_hold(robot.clone());
    let s = Scenario {
        robot,
        events: vec![event(
            0.0,
            hydrosim::scenario::Action::Heading {
                heading_rad: 10f64.to_radians(),
            },
        )],
        ..Scenario::default()
    };
    let e = Model::new(&s, Some(coefficients()))
        .err()
        .map(|e| e.to_string());
    assert!(
        e.as_deref()
            .is_some_and(|e| e.contains("heading autopilot") && e.contains("no yaw moment")),
        "{e:?}"
    );
}

fn depth_and_pitch_hold(robot: hydrosim::robot::Robot) {
    use hydrosim::scenario::{Action, Initial};
    let s = Scenario {
        robot,
        duration_s: 600.0,
        initial: Initial {
            position_m: [0.0, 0.0, 0.057],
            ..Default::default()
        },
        events: vec![
            event(0.0, Action::Depth { depth_m: 1.0 }),
            event(0.0, Action::Pitch { pitch_rad: 0.0 }),
        ],
        ..Scenario::default()
    };
    s.validate().unwrap();
    let model = Model::new(&s, Some(coefficients())).unwrap();
    let tr = hydrosim::sim::run(&s, &model).unwrap();
    let late: Vec<_> = tr.rows.iter().filter(|r| r.t >= 500.0).collect();
    let depth = |r: &&hydrosim::sim::Row| r.state.depth_m();
    let (lo, hi) = late
        .iter()
        .map(depth)
        .fold((f64::MAX, f64::MIN), |(a, b), d| (a.min(d), b.max(d)));
    let pitch = late
        .iter()
        .map(|r| r.euler[1].to_degrees().abs())
        .fold(0.0, f64::max);
    let water = late.last().unwrap().state.ballast_kg;
    println!("depth hold: last 100 s between {lo:.4} and {hi:.4} m, |pitch| < {pitch:.3} deg, ballast {water:.4} kg");
    assert!(lo > 0.95 && hi < 1.05, "{lo} {hi}");
    assert!(pitch < 1.0, "{pitch}");
    // Neutral at depth: the water taken in is what the robot's buoyancy margin needs.
    let margin = 1025.0 * hydrosim::hydrostatics::total_volume(&s.robot.hull)
        - s.robot.structure_mass_kg
        - s.robot.battery_mass_kg;
    assert!((water - margin).abs() < 0.02, "{water} vs {margin}");
}

/// An event.
fn event(t_s: f64, action: hydrosim::scenario::Action) -> hydrosim::scenario::Event {
    hydrosim::scenario::Event { t_s, action }
}
