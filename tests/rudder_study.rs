//! `hydrofit rudder study` on the example: the present rudder flown as a candidate turns as
//! the CFD sets do, a larger rudder turns tighter and heels more, a forward rudder lowers the
//! straight-line criterion, the linearised side force of a candidate follows the fitted
//! coefficient, the candidates file, and the command's files (same bytes on 1 and 2 threads).

use crate::root;
use hydrofit::rudder_study::candidates::{Candidate, Candidates, Grid};
use hydrofit::rudder_study::fly::{Bench, Measure, Run};
use hydrofit::rudder_study::{self, draw};
use hydrosim::frame::ForceComponent;
use hydrosim::rudder::RudderDesign;
use hydrosim::sim::Commands;

fn example() -> (Bench, hydrofit::validate::draw::Perturbation) {
    rudder_study::bench(
        &root().join("hydrosim/scenarios/surface-rudder0.toml"),
        None,
    )
    .unwrap()
}

fn named(design: RudderDesign) -> Candidate {
    Candidate {
        name: "c".into(),
        design,
    }
}

/// The present planform scaled in area by `k` at its aspect ratio, at body x `x`, stop 10.
fn scaled(bench: &Bench, k: f64, x: f64) -> RudderDesign {
    let g = Grid {
        areas_m2: vec![k * bench.present_design.area_m2()],
        aspects: vec![bench.present_design.lambda()],
        positions_x_m: vec![x],
        stops_deg: vec![10.0],
    };
    g.candidates(&bench.present_design)
        .unwrap()
        .remove(0)
        .design
}

#[test]
fn the_present_rudder_flown_as_a_candidate_turns_as_the_cfd_sets_do() {
    let (bench, p) = example();
    let nominal = draw(&p, 0, None, &[]);
    let cand = bench.fly(Some(&named(bench.present_design.clone())), &nominal);
    // The sets interpolate the CFD forces between rudder angles and add the lifting line's
    // lift at drift; the candidate is the MMG form fitted to the sets, whose lift at drift
    // has the fitted slope C_Y / A_R. Given the same slope at drift (the lifting line's
    // scaled to C_Y / A_R, worked out here), the two agree within 1.5 % on the turn and 0.2
    // degrees on the zig-zag.
    let fit = &bench.fits[0];
    let c_y = -fit.term(ForceComponent::Y).unwrap().coefficient;
    let g = fit.geometry;
    let ll = 1.0
        / (1.0 / (2.0 * std::f64::consts::PI * 0.9)
            + 1.0 / (std::f64::consts::PI * g.span_m / g.chord_m));
    let mut same_slope = nominal.clone();
    same_slope.hull.rudder_slope_factor = c_y / g.area_m2() / ll;
    let sets = bench.fly(None, &same_slope);
    for q in [
        Measure::TacticalDiameter,
        Measure::Advance,
        Measure::StraightSpeed,
    ] {
        let (a, b) = (sets.get(q).unwrap(), cand.get(q).unwrap());
        assert!(
            (a - b).abs() <= 0.015 * a,
            "{}: sets {a}, candidate {b}",
            q.name()
        );
    }
    let (a, b) = (
        sets.get(Measure::FirstOvershoot).unwrap(),
        cand.get(Measure::FirstOvershoot).unwrap(),
    );
    assert!(
        (a - b).abs() < 0.2,
        "first overshoot: sets {a}, candidate {b}"
    );
    assert_eq!((sets.stable, cand.stable), (Some(true), Some(true)));
    // With the lifting line's own slope (1.36 per radian against the fitted 0.89) the sets
    // damp the yaw more: the turn is wider. The report's 48 m turning circle at -10 degrees
    // is 40 hull lengths.
    let td = bench
        .fly(None, &nominal)
        .get(Measure::TacticalDiameter)
        .unwrap();
    assert!((38.0..42.0).contains(&td), "{td}");
    assert!(td > 1.1 * cand.get(Measure::TacticalDiameter).unwrap());
}

#[test]
fn a_larger_rudder_turns_tighter_and_heels_more() {
    let (bench, p) = example();
    let nominal = draw(&p, 0, None, &[]);
    let flights: Vec<_> = [1.0, 2.0, 3.0]
        .map(|k| bench.fly(Some(&named(scaled(&bench, k, -0.6))), &nominal))
        .into();
    for w in flights.windows(2) {
        let td = |i: usize| w[i].get(Measure::TacticalDiameter).unwrap();
        let heel = |i: usize| w[i].get(Measure::TurnHeel).unwrap();
        assert!(td(1) < td(0), "tactical diameter {} then {}", td(0), td(1));
        assert!(heel(1) > heel(0), "heel {} then {}", heel(0), heel(1));
        let speed = |i: usize| w[i].get(Measure::StraightSpeed).unwrap();
        // More section drag: no faster.
        assert!(
            speed(1) <= speed(0) + 1e-9,
            "speed {} then {}",
            speed(0),
            speed(1)
        );
    }
}

/// The criterion and sway-yaw derivatives at the end of the approach of candidate `d`'s
/// turn, and its surge speed alone and times `cos^2` of the rudder angle the autopilot
/// holds there (`d sin(alpha_R) cos(delta) / dv = cos^2(delta) / u` at `v = 0`).
fn derivatives(
    bench: &Bench,
    p: &hydrofit::validate::draw::Perturbation,
    d: &RudderDesign,
) -> (f64, [[f64; 2]; 2], (f64, f64)) {
    let nominal = draw(p, 0, None, &[]);
    let (model, tr) = bench.trajectory(Run::Turn, Some(d), &nominal).unwrap();
    let at = tr.rows.iter().rev().find(|r| r.t <= 30.0).unwrap();
    let c = Commands {
        thrust_n: tr.rows[0].thrust_n,
        ..Commands::default()
    };
    let sr = model.straight_running(&at.state, &c).unwrap();
    let u = at.state.velocity[0];
    (
        sr.criterion,
        sr.derivatives,
        (u, u * at.state.rudder_rad.cos().powi(2)),
    )
}

#[test]
fn a_forward_rudder_lowers_the_straight_line_criterion_and_the_side_force_slope_follows_the_fit() {
    let (bench, p) = example();
    let (c_aft, d_aft, _) = derivatives(&bench, &p, &scaled(&bench, 4.0, -0.6));
    let (c_fore, d_fore, _) = derivatives(&bench, &p, &scaled(&bench, 4.0, 0.6));
    assert!(c_fore < c_aft, "C forward {c_fore} against aft {c_aft}");
    // Forward, the rudder's side force turns the bow away from the motion (the Munk
    // moment's way): N_v falls.
    assert!(
        d_fore[1][0] < d_aft[1][0],
        "N_v forward {} aft {}",
        d_fore[1][0],
        d_aft[1][0]
    );
    // Y_v of the rudder at drift: Y = beta_Y' 1/2 rho U^2 sin(atan(v / u)), so
    // dY/dv = 1/2 rho u beta_Y' at v = 0, with beta_Y' = k beta_Y (Fujii's f_alpha, the
    // interaction kept) for an area k times the present one at its aspect ratio, times
    // cos^2 of the angle the heading autopilot holds. Two areas differ in Y_v by
    // 1/2 rho beta_Y (k_2 u_2 - k_1 u_1), each at its own speed and angle; the larger
    // rudder's drag slows the robot, and the hull's own Y_v changes with the speed through
    // Jorgensen's base lift, -rho A_b u (the blunt tail's area A_b); the cross-flow drag
    // adds no slope at v = 0.
    let (_, d1, u1) = derivatives(&bench, &p, &scaled(&bench, 1.0, -0.6));
    let (_, d3, u3) = derivatives(&bench, &p, &scaled(&bench, 3.0, -0.6));
    let beta_y = bench.fits[0].term(ForceComponent::Y).unwrap().coefficient;
    let rho = bench.base.robot.density_kg_m3;
    let hull = &bench.base.robot.hull;
    let a_b = std::f64::consts::PI * hull.radius(hull.extent().0).powi(2);
    let (s1, s3) = (u1.1, u3.1);
    let want = 0.5 * rho * beta_y * (3.0 * s3 - s1) - rho * a_b * (u3.0 - u1.0);
    let got = d3[0][0] - d1[0][0];
    assert!(
        (got - want).abs() < 0.002 * want.abs(),
        "Y_v change {got} against {want}"
    );
}

#[test]
fn a_candidates_file_takes_the_present_rudder_for_what_it_leaves_out_and_names_bad_lines() {
    let (bench, _) = example();
    let present = &bench.present_design;
    let text = "[criteria]\nadvance_l = inf\n\n[[candidate]]\nchord_m = 0.1\nspan_m = 0.08\n\n[[candidate]]\nname = \"fore\"\nchord_m = 0.07\nspan_m = 0.04\nposition_m = [0.6, 0.0, 0.09]\nstop_deg = 20\n";
    let c = Candidates::parse(text, std::path::Path::new("c.toml"), present).unwrap();
    assert!(c.criteria.advance_l.is_infinite() && c.criteria.tactical_diameter_l == 5.0);
    let first = &c.list[0].design;
    // Hung like the present rudder: the root stays, the centre moves down by half of the
    // extra 0.04 m of span.
    assert!((first.position_m[2] - (present.position_m[2] + 0.02)).abs() < 1e-12);
    assert_eq!(
        (first.stop_deg, first.stall_deg),
        (present.stop_deg, present.stall_deg)
    );
    assert_eq!(c.list[1].name, "fore");
    assert_eq!(c.list[1].design.stop_deg, 20.0);
    for (bad, line) in [
        ("[[candidate]]\nchord_m = 0.1\nspan_m = 0.08\n\n[[candidate]]\nchord_m = 0.1\nspan_m = 0.08\nstop_deg = 0\n", 8),
        ("[criteria]\nrequired_probability = 1.5\n[[candidate]]\nchord_m = 0.1\nspan_m = 0.08\n", 2),
        ("[[candidate]]\nchord_m = 0.1\nspan_m = 0.08\ncolour = 1\n", 4),
    ] {
        let e = Candidates::parse(bad, std::path::Path::new("c.toml"), present).unwrap_err();
        assert_eq!(e.line, Some(line), "{bad}: {e}");
    }
    let e = Candidates::parse("", std::path::Path::new("c.toml"), present).unwrap_err();
    assert!(e.to_string().contains("[[candidate]]"), "{e}");
}

#[test]
fn the_study_writes_its_files_and_the_same_bytes_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let run = |threads: &str, out: &str| {
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_hydrofit"))
            .current_dir(root())
            .args([
                "--quiet",
                "rudder",
                "study",
                "--area",
                "0.0028:0.0056:2",
                "--aspect",
                "0.571",
                "--position",
                "-0.6",
                "--stop-deg",
                "10",
                "--draws",
                "6",
                "--threads",
                threads,
                "-o",
            ])
            .arg(dir.path().join(out))
            .status()
            .unwrap();
        assert!(status.success());
    };
    run("1", "a");
    run("2", "b");
    for f in ["candidates.csv", "draws.csv", "rudder-study.md"] {
        let a = std::fs::read(dir.path().join("a").join(f)).unwrap();
        let b = std::fs::read(dir.path().join("b").join(f)).unwrap();
        assert!(a == b, "{f} differs between 1 and 2 threads");
    }
    let csv = std::fs::read_to_string(dir.path().join("a/candidates.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    let draws = std::fs::read_to_string(dir.path().join("a/draws.csv")).unwrap();
    assert_eq!(draws.lines().count(), 1 + 2 * 6);
    for png in [
        "tactical_diameter_l.png",
        "turn_heel_deg.png",
        "turning-paths.png",
    ] {
        assert!(dir.path().join("a").join(png).exists(), "{png}");
    }
}
