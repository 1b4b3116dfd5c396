//! Simulator: invariants, integrator order, the report's float and every shipped scenario.

#![allow(clippy::needless_range_loop)]

use hydrosim::coefficients::CoefficientFile;
use hydrosim::dynamics;
use hydrosim::integrate::{self, Tolerances};
use hydrosim::scenario::{DampingChoice, RestoringChoice, Scenario};
use hydrosim::sim::{self, Model};
use std::path::{Path, PathBuf};

fn scenarios_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

fn load(path: &Path) -> (Scenario, Model) {
    let s = Scenario::from_toml(&std::fs::read_to_string(path).unwrap()).unwrap();
    let coef = s
        .coefficients
        .as_ref()
        .map(|c| CoefficientFile::read(&path.parent().unwrap().join(c)).unwrap());
    let m = Model::new(&s, coef).unwrap();
    (s, m)
}

#[test]
fn the_float_settles_at_57_mm_level_from_level_and_from_vertical() {
    for name in ["float-level.toml", "float-vertical.toml"] {
        let (s, m) = load(&scenarios_dir().join(name));
        let tr = sim::run(&s, &m).unwrap();
        let last = tr.rows.last().unwrap();
        let z = last.state.depth_m();
        let pitch = last.euler[1].to_degrees();
        eprintln!(
            "{name}: z = {z:.5} m, pitch {pitch:.4} deg, w = {:.2e}",
            last.state.velocity[2]
        );
        assert!((z - 0.057).abs() < 1e-3, "{name}: settles at {z}");
        assert!(pitch.abs() < 0.5, "{name}: pitch {pitch}");
        // Settled: the last 20 s move by less than 1 mm.
        let early = &tr.rows[tr.rows.len() - 201];
        assert!((early.state.depth_m() - z).abs() < 1e-3);
    }
}

fn depth_and_pitch(tr: &sim::Trajectory) -> (f64, f64) {
    let max_depth = tr
        .rows
        .iter()
        .map(|r| r.state.depth_m())
        .fold(f64::MIN, f64::max);
    let min_pitch = tr
        .rows
        .iter()
        .map(|r| r.euler[1].to_degrees())
        .fold(f64::MAX, f64::min);
    (max_depth, min_pitch)
}

#[test]
fn both_dive_sequences_reach_the_floor_dive_nose_down_and_come_back_level() {
    for name in [
        "dive-sequence-1.toml",
        "dive-sequence-2.toml",
        "dive-sequence-1-analytic.toml",
    ] {
        let (s, m) = load(&scenarios_dir().join(name));
        let tr = sim::run(&s, &m).unwrap();
        let (max_depth, min_pitch) = depth_and_pitch(&tr);
        let last = tr.rows.last().unwrap();
        eprintln!("{name}: deepest {max_depth:.3} m, steepest pitch {min_pitch:.1} deg, end depth {:.3} m pitch {:.2} deg", last.state.depth_m(), last.euler[1].to_degrees());
        // The floor at 10 m stops the descent: CO within a hull length of it, never below.
        assert!(max_depth > 9.0 && max_depth < 10.0, "{name}: {max_depth}");
        // The battery forward tilts the robot nose down to about -86 degrees.
        assert!(min_pitch < -80.0, "{name}: {min_pitch}");
        assert!(
            (last.state.depth_m() - 0.057).abs() < 0.01,
            "{name}: ends at {}",
            last.state.depth_m()
        );
        assert!(last.euler[1].to_degrees().abs() < 2.0);
        // Ballast and battery ended where the events put them.
        assert_eq!(last.state.ballast_kg, 0.0);
        assert_eq!(last.state.battery_x_m, s.robot.battery_x_range_m[0]);
    }
}

/// Heading change (rad, unwrapped) over the rows with t <= `until`.
fn heading_change(tr: &sim::Trajectory, until: f64) -> f64 {
    let mut psi = 0.0;
    for w in tr.rows.windows(2).filter(|w| w[1].t <= until) {
        let mut d = w[1].euler[2] - w[0].euler[2];
        if d > std::f64::consts::PI {
            d -= 2.0 * std::f64::consts::PI;
        } else if d < -std::f64::consts::PI {
            d += 2.0 * std::f64::consts::PI;
        }
        psi += d;
    }
    psi
}

#[test]
fn surface_runs_turn_with_the_rudder_in_the_report_sense() {
    // The superposition model is directionally unstable (the Munk moment of the slender hull
    // is not balanced: the rudder's lift from the drift angle is in no single-axis CFD run),
    // so after a few seconds every run ends in the same tight loop, as the report saw
    // ("continuous loops"). The rudder's effect shows in the first seconds.
    let mut turns = Vec::new();
    for d in ["0", "-5", "-7.5", "-10"] {
        let (s, m) = load(&scenarios_dir().join(format!("surface-rudder{d}.toml")));
        let tr = sim::run(&s, &m).unwrap();
        let last = tr.rows.last().unwrap();
        let psi = heading_change(&tr, 3.0);
        eprintln!("rudder {d}: heading change in 3 s {:.2} deg; after 60 s u = {:.3} m/s, r = {:.3} rad/s", psi.to_degrees(), last.state.velocity[0], last.state.velocity[5]);
        assert!(last.state.velocity[0] > 0.5, "moves ahead");
        assert!(
            (last.state.depth_m() - 0.057).abs() < 0.02,
            "stays on the surface"
        );
        turns.push(psi);
    }
    assert!(
        turns[0].abs() < 0.5f64.to_radians(),
        "straight at 0: {}",
        turns[0]
    );
    // delta < 0 gives Y_R > 0 at the tail and so N < 0: the heading decreases, more so with
    // a larger rudder angle.
    assert!(
        turns[1] < -1f64.to_radians() && turns[2] < turns[1] && turns[3] < turns[2],
        "{turns:?}"
    );
}

#[test]
fn rk4_has_order_4_and_dormand_prince_order_5() {
    // y'' = -y, y(0) = 1, y'(0) = 0: y = cos t.
    let mut f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
    let t_end = 2.0;
    let err = |h: f64, dp: bool, f: &mut dyn FnMut(f64, &[f64; 2]) -> [f64; 2]| {
        let n = (t_end / h).round() as usize;
        let mut y = [1.0, 0.0];
        let mut g = |t: f64, y: &[f64; 2]| f(t, y);
        for k in 0..n {
            let t = k as f64 * h;
            y = if dp {
                integrate::dp45_step(&mut g, t, &y, h).0
            } else {
                integrate::rk4_step(&mut g, t, &y, h)
            };
        }
        // The norm of the state error: the error of y alone can pass through zero.
        (y[0] - t_end.cos()).hypot(y[1] + t_end.sin())
    };
    let r4 = err(0.1, false, &mut f) / err(0.05, false, &mut f);
    let r5 = err(0.2, true, &mut f) / err(0.1, true, &mut f);
    eprintln!("error ratios for a halved step: RK4 {r4:.2}, DP5 {r5:.2}");
    assert!((r4 - 16.0).abs() < 1.0, "RK4 ratio {r4}");
    assert!((r5 - 32.0).abs() < 3.0, "DP5 ratio {r5}");
    // The adaptive integrator meets its tolerance.
    let tol = Tolerances {
        rtol: 1e-9,
        atol: 1e-12,
        h_max: 1.0,
        h_min: 1e-12,
        max_steps: usize::MAX,
    };
    let mut h = 0.1;
    let (y, steps) = integrate::dp45(&mut f, 0.0, 10.0, [1.0, 0.0], &mut h, &tol).unwrap();
    assert!(
        (y[0] - 10f64.cos()).abs() < 1e-7 && steps > 10,
        "{y:?} in {steps} steps"
    );
    // With a budget below what the interval needs, it stops there and says where.
    let tight = Tolerances {
        max_steps: steps / 2,
        ..tol
    };
    let mut h = 0.1;
    match integrate::dp45(&mut f, 0.0, 10.0, [1.0, 0.0], &mut h, &tight) {
        Err(integrate::StepFailure::Budget { t, steps: tried }) => {
            assert!(tried == steps / 2 && t > 0.0 && t < 10.0, "{t} {tried}")
        }
        other => panic!("expected the budget to stop it, got {other:?}"),
    }
}

fn base_scenario() -> Scenario {
    Scenario::from_toml("name = \"t\"\nduration_s = 60.0\ndamping = \"analytic\"\n").unwrap()
}

#[test]
fn without_thrust_and_restoring_the_kinetic_energy_never_increases() {
    let mut s = base_scenario();
    s.restoring = RestoringChoice::None;
    s.initial.velocity = [0.8, -0.3, 0.4, 0.5, -0.2, 0.6];
    let m = Model::new(&s, None).unwrap();
    assert!(matches!(s.damping, DampingChoice::Analytic));
    let tr = sim::run(&s, &m).unwrap();
    let energy = |r: &sim::Row| {
        let mp = s
            .robot
            .mass_properties(r.state.ballast_kg, r.state.battery_x_m);
        let mut mm = dynamics::rigid_body_mass(mp.mass, mp.cog, mp.inertia);
        for i in 0..6 {
            for j in 0..6 {
                mm[i][j] += m.added_mass()[i][j];
            }
        }
        let nu = r.state.velocity;
        0.5 * (0..6)
            .map(|i| nu[i] * dynamics::mat_vec(&mm, &nu)[i])
            .sum::<f64>()
    };
    let e: Vec<f64> = tr.rows.iter().map(energy).collect();
    for w in e.windows(2) {
        assert!(
            w[1] <= w[0] * (1.0 + 1e-12),
            "energy rose from {} to {}",
            w[0],
            w[1]
        );
    }
    assert!(
        e[e.len() - 1] < 0.5 * e[0],
        "damping removed energy: {} -> {}",
        e[0],
        e[e.len() - 1]
    );
}

#[test]
fn a_neutrally_buoyant_body_at_rest_stays_at_rest() {
    let mut s = base_scenario();
    s.restoring = RestoringChoice::Quadrature;
    let v = hydrosim::hydrostatics::total_volume(&s.robot.hull);
    let r = &mut s.robot;
    r.structure_mass_kg = r.density_kg_m3 * v - r.battery_mass_kg;
    r.structure_cog_m[0] = r.battery_mass_kg * r.battery_x_range_m[1] / r.structure_mass_kg;
    s.initial.position_m = [0.0, 0.0, 5.0];
    let m = Model::new(&s, None).unwrap();
    let tr = sim::run(&s, &m).unwrap();
    let last = tr.rows.last().unwrap();
    let speed = last
        .state
        .velocity
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(speed < 1e-9, "moves at {speed}");
    assert!((last.state.depth_m() - 5.0).abs() < 1e-9 && last.state.position_m[0].abs() < 1e-9);
}

#[test]
fn the_quaternion_keeps_unit_norm_and_both_integrators_agree_on_a_dive() {
    let (mut s, m) = load(&scenarios_dir().join("dive-sequence-1.toml"));
    s.duration_s = 300.0;
    let rk = sim::run(&s, &m).unwrap();
    s.integrator = hydrosim::scenario::IntegratorChoice::Dp45;
    let dp = sim::run(&s, &m).unwrap();
    let mut worst_norm: f64 = 0.0;
    let mut worst_diff: f64 = 0.0;
    for (a, b) in rk.rows.iter().zip(&dp.rows) {
        let n = (a.state.attitude.iter().map(|v| v * v).sum::<f64>()).sqrt();
        worst_norm = worst_norm.max((n - 1.0).abs());
        worst_diff = worst_diff.max((a.state.depth_m() - b.state.depth_m()).abs());
    }
    eprintln!("quaternion norm error {worst_norm:.1e}; RK4 vs DP45 depth difference {worst_diff:.1e} m; steps {} vs {}", rk.steps, dp.steps);
    assert!(worst_norm < 1e-9, "{worst_norm}");
    assert!(worst_diff < 5e-3, "{worst_diff}");
    // A step budget below what the dive needs stops it there, with the steps counted over
    // every interval before the one it stopped in.
    s.max_steps = (dp.steps / 3) as f64;
    match sim::run(&s, &m) {
        Err(sim::SimError::Step(hydrosim::integrate::StepFailure::Budget { t, steps })) => {
            assert!(
                steps == dp.steps / 3 && t > 0.0 && t < s.duration_s,
                "{t} {steps}"
            )
        }
        other => panic!("expected the step budget to stop the dive, got {other:?}"),
    }
    s.max_steps = 0.0;
    let e = s.validate().unwrap_err().to_string();
    assert!(e.contains("max_steps = 0"), "{e}");
    // A budget of a step and a half is not a number of steps: refused, not truncated.
    s.max_steps = 1.5;
    let e = s.validate().unwrap_err().to_string();
    assert!(
        e.contains("max_steps = 1.5") && e.contains("whole number"),
        "{e}"
    );
}

#[test]
fn a_blown_up_state_is_an_error_not_a_panic() {
    // (A singular mass matrix cannot be built from a scenario: M_RB is positive definite and
    // a file's M_A semi-definite. `sim::run`'s unit test sets one inside the crate.)
    // A surge speed whose square overflows: the quadratic drag is infinite, so the state
    // is no longer finite after the first output interval (0.1 s).
    let mut s = base_scenario();
    s.restoring = RestoringChoice::None;
    s.initial.velocity = [1e200, 0.0, 0.0, 0.0, 0.0, 0.0];
    let m = Model::new(&s, None).unwrap();
    match sim::run(&s, &m) {
        Err(sim::SimError::NotFinite(t)) => assert!((t - 0.1).abs() < 1e-12, "t = {t}"),
        Err(sim::SimError::Singular(_)) => panic!("overflow reported as a singular matrix"),
        other => panic!(
            "expected a non-finite state, got {:?}",
            other.map(|t| t.steps)
        ),
    }
}

#[test]
fn scenario_errors_carry_the_line() {
    let e = Scenario::from_toml("name = \"t\"\nduration_s = \"long\"\n").unwrap_err();
    assert_eq!(e.line, Some(2), "{e}");
    // A range error, found after parsing, carries the line of its key too, and says what
    // was expected.
    let e = Scenario::from_toml("name = \"t\"\n\nduration_s = -1.0\n").unwrap_err();
    assert_eq!(e.line, Some(3));
    assert!(
        e.message
            .contains("duration_s must be a finite number above 0"),
        "{e}"
    );
    let e = Scenario::from_toml("[initial]\nposition_m = [0.0, 0.0, 1e6]\n").unwrap_err();
    assert_eq!(e.line, Some(2), "{e}");
    assert!(e.message.starts_with("initial.position_m"), "{e}");
}

#[test]
fn an_event_value_that_is_missing_not_finite_or_out_of_range_is_refused_with_its_line() {
    // Each event is the third table of the file: its `[[event]]` header is on line 3 and the
    // error points into it.
    let with =
        |event: &str| format!("name = \"t\"\nduration_s = 10.0\n[[event]]\nt_s = 1.0\n{event}");
    for (event, expected) in [
        ("action = \"thrust\"\nvalue = nan\n", "finite"),
        ("action = \"thrust\"\nvalue = inf\n", "finite"),
        ("action = \"heading\"\n", "needs a value in degrees"),
        ("action = \"depth\"\nvalue = -2.0\n", "from 0 to 11000 m"),
        ("action = \"depth\"\nvalue = 2e4\n", "from 0 to 11000 m"),
        (
            "action = \"heading\"\nvalue = 1e300\n",
            "within +-360 degrees",
        ),
        ("action = \"pitch\"\nvalue = 95.0\n", "within +-90"),
        ("action = \"zigzag\"\nvalue = 0.0\n", "not 0"),
        (
            "action = \"zigzag\"\nvalue = 10.0\nswitch_deg = 180.0\n",
            "switch_deg",
        ),
    ] {
        let e = Scenario::from_toml(&with(event)).unwrap_err();
        assert!(e.line.is_some_and(|l| l >= 3), "{event}: {e}");
        assert!(e.message.contains(expected), "{event}: {e}");
    }
    // A rudder beyond the robot's travel is refused against the robot (no line: it is the
    // pair of values that disagrees).
    let e = Scenario::from_toml(&with("action = \"rudder\"\nvalue = 12.0\n")).unwrap_err();
    assert!(e.message.contains("within +-10"), "{e}");
    // The values arrive in the code's units: radians, N, m.
    let s = Scenario::from_toml(&with("action = \"rudder\"\nvalue = -10.0\n")).unwrap();
    assert_eq!(
        s.events[0].action,
        hydrosim::scenario::Action::Rudder {
            angle_rad: (-10.0f64).to_radians()
        }
    );
}
