//! The fit of combined-motion runs into manoeuvring derivatives, on synthetic batches made
//! from documented derivatives (`hydrofit synth --manoeuvring`): recovery of the lift terms,
//! the injected outlier found, the standard errors calibrated; the simulator reading the
//! measured derivatives without counting the Munk moment twice.

use crate::fit::assert_calibrated;
use hydrofit::batch;
use hydrofit::fit;
use hydrofit::synth::{self, SynthOptions, Truth};
use hydrosim::coefficients::manoeuvring::Plane;
use hydrosim::coefficients::CoefficientFile;
use hydrosim::scenario::Scenario;
use hydrosim::sim::stability::StraightRunning;
use hydrosim::sim::{initial_state, Commands, Model};
use std::collections::BTreeSet;

/// A realistic campaign (noise 0.3 % + 4 mN, unsettled and drifting single-axis runs,
/// outliers) with the 60 combined runs, fitted.
fn fitted(seed: u64) -> (CoefficientFile, Truth, fit::FitSummary) {
    let dir = tempfile::tempdir().unwrap();
    let opts = SynthOptions {
        manoeuvring: true,
        ..SynthOptions::realistic(seed)
    };
    let truth = synth::write_batch(dir.path(), &opts).unwrap();
    let b = batch::load(dir.path()).unwrap();
    let (f, summary) = fit::fit_batch(&b).unwrap();
    (f, truth, summary)
}

/// The runs any manoeuvring fit dropped.
fn dropped(f: &CoefficientFile) -> BTreeSet<String> {
    let m = f.manoeuvring.as_ref().unwrap();
    m.planes
        .iter()
        .flat_map(|p| p.fits.iter())
        .flat_map(|d| d.dropped.iter().map(|r| r.run.clone()))
        .collect()
}

#[test]
#[ignore = "statistical suite: cargo test --release --workspace -- --ignored"]
fn combined_runs_give_the_lift_derivatives_within_3_percent_with_calibrated_errors() {
    let mut z = Vec::new();
    let mut worst_lift: f64 = 0.0;
    let mut outliers_used = 0;
    for seed in [13, 29, 41, 57, 73, 101, 131, 151] {
        let (f, truth, summary) = fitted(seed);
        let m = f.manoeuvring.as_ref().expect("a manoeuvring section");
        // The drifting combined run is left out by the convergence check, and mostly an
        // unsettled one written as a force report or transcript (its three prints rarely
        // show it converged). Every other run is used, unsettled or not.
        let used: BTreeSet<String> = m.points.iter().map(|p| p.run.clone()).collect();
        let combined: Vec<_> = truth.runs.iter().filter(|r| r.motion.is_some()).collect();
        for r in &combined {
            let expected = match r.history.as_deref() {
                Some("drifts") => Some(false),
                // Its prints may or may not happen to agree.
                Some("unsettled") if r.format == "force-report" => None,
                _ => Some(true),
            };
            let what = (&r.file, &r.history, &r.format);
            if let Some(e) = expected {
                assert_eq!(used.contains(&r.file), e, "seed {seed}: {what:?}");
            }
        }
        eprintln!("seed {seed}: {} of the 60 combined runs used", used.len());
        assert!(m.includes_added_mass_coupling);
        // Every combined run is fitted, none excluded as combined.
        assert!(
            summary.excluded.iter().all(|e| !e.contains("combined")),
            "seed {seed}: {:?}",
            summary.excluded
        );
        for plane in Plane::ALL {
            assert!(m.replaces(plane), "seed {seed}: {plane:?} incomplete");
        }
        for d in &truth.derivatives {
            let Some((value, se)) = m.derivative(d.component, d.term) else {
                panic!(
                    "seed {seed}: {:?} {} not fitted",
                    d.component,
                    d.term.name()
                );
            };
            // The lift terms: force and moment of each plane on u v, u r (u w, u q). The
            // roll moment's are a rudder's small side effect (0.18 kg), fitted and
            // calibrated like the rest but not held to 3 %.
            let carries_lift =
                d.term.is_lift() && d.term.plane().lift_components().contains(&d.component);
            if carries_lift {
                let rel = ((value - d.value) / d.value).abs();
                worst_lift = worst_lift.max(rel);
                assert!(
                    rel < 0.03,
                    "seed {seed}: {:?} {} = {value} against {} ({:.2} %)",
                    d.component,
                    d.term.name(),
                    d.value,
                    100.0 * rel
                );
            }
            let zi = ((value - d.value) / se).abs();
            if zi > 3.0 || (carries_lift && ((value - d.value) / d.value).abs() > 0.01) {
                eprintln!(
                    "seed {seed}: {:?} {} = {value:.5} +- {se:.5} against {:.5}: z {zi:.2}",
                    d.component,
                    d.term.name(),
                    d.value
                );
            }
            z.push(zi);
        }
        // The one injected outlier is dropped when its run is used, and no clean run.
        let injected: BTreeSet<String> = combined
            .iter()
            .filter(|r| r.outlier.is_some())
            .map(|r| r.file.clone())
            .collect();
        assert_eq!(injected.len(), 1);
        let injected_used: BTreeSet<String> = injected.intersection(&used).cloned().collect();
        assert_eq!(dropped(&f), injected_used, "seed {seed}");
        outliers_used += injected_used.len();
    }
    eprintln!("worst lift-term error {:.3} %", 100.0 * worst_lift);
    // Most injected outliers sit on runs the fit uses.
    assert!(outliers_used >= 6, "{outliers_used} of 8");
    assert_calibrated(&z, "manoeuvring derivatives");
}

/// The robot running straight on the surface at `u` m/s with damping from `file`.
fn straight(file: CoefficientFile, u: f64) -> StraightRunning {
    let s = Scenario::default();
    let model = Model::new(&s, Some(file)).unwrap();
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
fn the_simulator_takes_measured_derivatives_without_counting_the_munk_moment_twice() {
    // The true derivatives are the simulator's default lift (Jorgensen's base lift, the
    // rudder's lifting line) and the added-mass coupling, linearised in closed form. So the
    // fitted file, whose derivatives replace the analytic lift and C_A's bilinear part, must
    // give the straight-running derivatives the analytic defaults give with the same sets.
    let (measured, _, _) = fitted(13);
    assert_eq!(
        Model::new(&Scenario::default(), Some(measured.clone()))
            .unwrap()
            .measured_planes(),
        hydrosim::coefficients::manoeuvring::Planes::BOTH
    );
    let mut analytic = measured.clone();
    analytic.manoeuvring = None;
    let (a, b) = (
        straight(measured.clone(), 1.0),
        straight(analytic.clone(), 1.0),
    );
    eprintln!("measured: {}\nanalytic: {}", a.summary(), b.summary());
    for i in 0..2 {
        for j in 0..2 {
            let (x, y) = (a.derivatives[i][j], b.derivatives[i][j]);
            assert!(
                (x - y).abs() < 0.03 * y.abs(),
                "derivative {i}{j}: measured {x}, analytic {y}"
            );
        }
    }
    // Counted twice, the Munk moment (m22 - m11) u would shift N_v by about 17 N s.
    let m = &measured.added_mass.matrix;
    let munk = m[1][1] - m[0][0];
    assert!(munk > 15.0, "{munk}");
    assert!((a.derivatives[1][0] - b.derivatives[1][0]).abs() < 0.05 * munk);
    assert_eq!(a.criterion_says_stable(), a.model_says_stable());
    assert_eq!(a.criterion_says_stable(), b.criterion_says_stable());
    // A file that says its derivatives leave the coupling out keeps all of C_A: then the
    // Munk moment is counted twice here (the derivatives hold it), about 17 N s in N_v.
    let mut without = measured.clone();
    without
        .manoeuvring
        .as_mut()
        .unwrap()
        .includes_added_mass_coupling = false;
    let twice = straight(without, 1.0);
    let shift = twice.derivatives[1][0] - a.derivatives[1][0];
    assert!(
        (shift.abs() - munk).abs() < 0.05 * munk,
        "{shift} against {munk}"
    );
    // The fit plots gain one figure per plane.
    let dir = tempfile::tempdir().unwrap();
    let files = hydrofit::report::manoeuvring_plots::write_all(
        measured.manoeuvring.as_ref().unwrap(),
        dir.path(),
    )
    .unwrap();
    assert_eq!(files.len(), 2);
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG") && bytes.len() > 20_000,
            "{f:?}"
        );
    }
    // The runs were made ahead: astern both models are the analytic one, term for term.
    let (a, b) = (straight(measured, -0.5), straight(analytic, -0.5));
    assert_eq!(a.derivatives, b.derivatives);
}

/// A realistic campaign with the combined runs, `extra_toml` appended to its `batch.toml`
/// and `extra_rows` to its `cases.csv`, loaded.
fn campaign(seed: u64, extra_toml: &str, extra_rows: &str) -> (tempfile::TempDir, Truth) {
    let dir = tempfile::tempdir().unwrap();
    let opts = SynthOptions {
        manoeuvring: true,
        ..SynthOptions::realistic(seed)
    };
    let truth = synth::write_batch(dir.path(), &opts).unwrap();
    for (name, extra) in [("batch.toml", extra_toml), ("cases.csv", extra_rows)] {
        let p = dir.path().join(name);
        let text = std::fs::read_to_string(&p).unwrap();
        std::fs::write(&p, format!("{text}{extra}")).unwrap();
    }
    (dir, truth)
}

#[test]
fn quadratic_increments_are_fitted_when_asked_and_a_mixed_plane_run_is_left_out() {
    // A drift-and-attack run on a copy of a drift run's file: no cross-plane terms exist.
    let (dir, truth) = campaign(
        29,
        "\n[fit]\nmanoeuvring_quadratic = \"always\"\n",
        "runs/mixed-rfile.out,0,x,-,0.6,3,3,0,0\n",
    );
    let runs = dir.path().join("runs");
    std::fs::copy(
        runs.join("m_r0_drift3_0.6-rfile.out"),
        runs.join("mixed-rfile.out"),
    )
    .unwrap();
    let b = batch::load(dir.path()).unwrap();
    let (f, summary) = fit::fit_batch(&b).unwrap();
    let mixed: Vec<_> = summary
        .excluded
        .iter()
        .filter(|e| e.contains("mixes the horizontal and vertical planes"))
        .collect();
    assert_eq!(mixed.len(), 1, "{:?}", summary.excluded);
    let m = f.manoeuvring.unwrap();
    assert!(m.points.len() >= 55, "{}", m.points.len());
    use hydrosim::coefficients::manoeuvring::Regressor as R;
    use hydrosim::frame::ForceComponent as C;
    // The true increments are 0; fitted beside the lift terms they are within 4 standard
    // errors of it, and the lift terms stay within 4 of theirs (their errors grow).
    for (c, t) in [
        (C::Y, R::VAbsV),
        (C::N, R::RAbsR),
        (C::Z, R::WAbsW),
        (C::M, R::QAbsQ),
    ] {
        let (v, se) = m.derivative(c, t).expect("fitted");
        assert!(v.abs() < 4.0 * se, "{c:?} {}: {v} +- {se}", t.name());
    }
    for d in truth.derivatives.iter().filter(|d| d.term.is_lift()) {
        let (v, se) = m.derivative(d.component, d.term).unwrap();
        assert!(
            (v - d.value).abs() < 4.0 * se,
            "{:?} {}",
            d.component,
            d.term.name()
        );
    }
}

#[test]
fn without_a_noise_model_the_lift_terms_come_from_ordinary_least_squares() {
    let (dir, truth) = campaign(41, "\n[fit]\nweighting = \"none\"\n", "");
    let b = batch::load(dir.path()).unwrap();
    let (f, _) = fit::fit_batch(&b).unwrap();
    assert!(f.noise_model.is_none());
    let m = f.manoeuvring.unwrap();
    for d in truth
        .derivatives
        .iter()
        .filter(|d| d.term.is_lift() && d.term.plane().lift_components().contains(&d.component))
    {
        let (v, se) = m.derivative(d.component, d.term).unwrap();
        let rel = ((v - d.value) / d.value).abs();
        eprintln!(
            "OLS {:?} {}: {v:.4} +- {se:.4} against {:.4}",
            d.component,
            d.term.name(),
            d.value
        );
        assert!(
            rel < 0.03,
            "{:?} {}: {:.2} %",
            d.component,
            d.term.name(),
            100.0 * rel
        );
        assert!(m
            .plane(d.term.plane())
            .unwrap()
            .fit_of(d.component)
            .unwrap()
            .chi2_dof
            .is_none());
    }
}

#[test]
fn version_4_files_round_trip_and_older_versions_still_read() {
    // A file with a manoeuvring section survives writing and reading unchanged.
    let (f, _, _) = fitted(57);
    let json = f.to_json().unwrap();
    let back = CoefficientFile::from_json(&json).unwrap();
    assert_eq!(back, f);
    // The committed example as older versions wrote it: version 3 as it is; version 1
    // without the per-set points and the added mass's method and convergence.
    let example = crate::root().join("coefficients/example.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(example).unwrap()).unwrap();
    v["version"] = 3.into();
    let three = CoefficientFile::from_json(&v.to_string()).unwrap();
    assert!(three.manoeuvring.is_none());
    v["version"] = 1.into();
    for s in v["sets"].as_array_mut().unwrap() {
        s.as_object_mut().unwrap().remove("points");
    }
    let am = v["added_mass"].as_object_mut().unwrap();
    am.remove("method");
    am.remove("convergence");
    let one = CoefficientFile::from_json(&v.to_string()).unwrap();
    assert_eq!(
        one.added_mass.method,
        hydrosim::added_mass::AddedMassMethod::StripTheory
    );
    assert_eq!(one.sets.len(), three.sets.len());
    // A newer version than this reader knows is refused, naming what it reads.
    v["version"] = 5.into();
    let err = CoefficientFile::from_json(&v.to_string()).unwrap_err();
    assert!(
        err.contains("version 1 to 4") && err.contains("found hydrofit.coefficients version 5"),
        "{err}"
    );
}

#[test]
fn a_turning_circle_on_measured_derivatives_matches_the_analytic_lift_they_were_made_from() {
    // The surface scenario's -10 degree turning circle, on the committed example file (no
    // derivatives: the analytic lift) and on a fitted campaign's file (derivatives made
    // from that lift, linearised). Where the linearisation holds, the turns agree.
    use hydrosim::manoeuvres::{turning_circle, Manoeuvre};
    let base = crate::root().join("hydrosim/scenarios/surface-rudder0.toml");
    let mut inputs = hydrofit::simulate::read_inputs(&base).unwrap();
    let man = Manoeuvre::TurningCircle { rudder_deg: -10.0 };
    let s = man.scenario(&inputs.scenario, 30.0, 300.0);
    let turn = |inputs: &hydrofit::simulate::Inputs| {
        let model = inputs.model(&s, &base).unwrap();
        let tr = hydrofit::simulate::run(&base, &s, &model).unwrap();
        turning_circle(&tr, 30.0).unwrap()
    };
    let analytic = turn(&inputs);
    inputs.coefficients = Some(fitted(13).0);
    let measured = turn(&inputs);
    eprintln!(
        "tactical diameter {:?} m (analytic) against {:?} m (measured); drift {:.3} against {:.3} deg",
        analytic.tactical_diameter, measured.tactical_diameter, analytic.drift_deg, measured.drift_deg
    );
    let (a, m) = (
        analytic.tactical_diameter.unwrap(),
        measured.tactical_diameter.unwrap(),
    );
    assert!((a - m).abs() < 0.03 * a, "{a} against {m}");
    assert!((analytic.drift_deg - measured.drift_deg).abs() < 0.05 * analytic.drift_deg.abs());
}

#[test]
fn a_coefficient_file_whose_positive_rudder_turns_to_port_flies_every_zig_zag() {
    // The committed example with every rudder angle's sign turned: the same CFD data as a
    // set-up whose positive rudder turns the bow to port. The zig-zags must reverse on the
    // heading change to the side the data turn, and give the example's numbers (to the
    // hull's own asymmetry at rudder 0).
    let root = crate::root();
    let mut f = CoefficientFile::read(&root.join("coefficients/example.json")).unwrap();
    assert!(f.rudder_sign().from_data && f.rudder_sign().sign == 1.0);
    for s in &mut f.sets {
        s.set.rudder_deg = -s.set.rudder_deg + 0.0;
    }
    f.sets.sort_by(|a, b| {
        (a.set.rudder_deg, a.set.axis as u8, a.set.direction as u8)
            .partial_cmp(&(b.set.rudder_deg, b.set.axis as u8, b.set.direction as u8))
            .unwrap()
    });
    assert_eq!(f.rudder_sign().sign, -1.0);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("port.json"), f.to_json().unwrap()).unwrap();
    let scenario =
        std::fs::read_to_string(root.join("hydrosim/scenarios/surface-rudder0.toml")).unwrap();
    let pages: Vec<String> = [
        ("port.json", "port.toml"),
        (
            root.join("coefficients/example.json").to_str().unwrap(),
            "starboard.toml",
        ),
    ]
    .iter()
    .map(|(coefficients, name)| {
        let text = scenario.replace("../../coefficients/example.json", coefficients);
        crate::write(dir.path(), name, &text);
        let out = dir.path().join(name.replace(".toml", ""));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_hydrofit"))
            .current_dir(dir.path())
            .args(["manoeuvres", name, "-o", out.to_str().unwrap()])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out.join("manoeuvres.md")).unwrap()
    })
    .collect();
    let zigzags = |page: &str| -> Vec<String> {
        page.split("## Zig-zags")
            .nth(1)
            .unwrap()
            .lines()
            .filter(|l| l.starts_with("| 10/"))
            .map(String::from)
            .collect()
    };
    let (port, starboard) = (zigzags(&pages[0]), zigzags(&pages[1]));
    assert_eq!(port.len(), 2, "{}", pages[0]);
    assert!(port.iter().all(|l| !l.contains("not reached")), "{port:?}");
    // The same numbers to the last printed digit but one: the rudder-0 sets are not exactly
    // symmetric (measured), and only the rudder's increment over them is mirrored, so the
    // two files' zig-zags fly the measured and the mirrored side in opposite orders.
    let numbers = |l: &String| -> Vec<f64> {
        l.split('|')
            .skip(2)
            .filter_map(|c| c.trim().parse::<f64>().ok())
            .collect()
    };
    for (p, s) in port.iter().zip(&starboard) {
        let (a, b) = (numbers(p), numbers(s));
        assert!(a.len() == b.len() && !a.is_empty(), "{p} against {s}");
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 0.011 + 0.005 * y.abs(), "{p} against {s}");
        }
    }
    assert!(pages[0].contains("turn the bow to port for a positive angle"));
}

/// `cargo test --release -- --ignored fifty`: 50 coefficient files fitted from independent
/// noise seeds of the realistic campaign (seeds 3000 to 3049, combined-motion runs
/// included), each flown through the standard manoeuvres: every one runs to completion, the
/// zig-zags reach their overshoots and the rudder turns the robot in every turning circle.
/// About two and a half minutes on two cores: a statistical suite, not in the default run.
#[test]
#[ignore = "statistical suite: cargo test --release --workspace -- --ignored"]
fn fifty_independently_fitted_files_fly_every_standard_manoeuvre() {
    let root = crate::root();
    let scenario =
        std::fs::read_to_string(root.join("hydrosim/scenarios/surface-rudder0.toml")).unwrap();
    let hydrofit = |dir: &std::path::Path, args: &[&str]| {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_hydrofit"))
            .current_dir(dir)
            .args(args)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    let fly = |seed: u64| -> String {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        let s = seed.to_string();
        hydrofit(
            d,
            &["synth", "b", "--realistic", "--manoeuvring", "--seed", &s],
        );
        hydrofit(d, &["fit", "b", "-o", "c.json", "--report-dir", "rep"]);
        let text = scenario.replace("../../coefficients/example.json", "c.json");
        crate::write(d, "s.toml", &text);
        hydrofit(d, &["manoeuvres", "s.toml", "-o", "m"]);
        std::fs::read_to_string(d.join("m/manoeuvres.md")).unwrap()
    };
    let pages: Vec<(u64, String)> = std::thread::scope(|sc| {
        let handles: Vec<_> = (0..2u64)
            .map(|t| {
                sc.spawn(move || {
                    (3000 + t..3050)
                        .step_by(2)
                        .map(|seed| (seed, fly(seed)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert_eq!(pages.len(), 50);
    for (seed, page) in &pages {
        let zig: Vec<&str> = page
            .split("## Zig-zags")
            .nth(1)
            .unwrap()
            .lines()
            .filter(|l| l.starts_with("| 10/"))
            .collect();
        assert_eq!(zig.len(), 2, "seed {seed}: {page}");
        assert!(
            zig.iter().all(|l| !l.contains("not reached")),
            "seed {seed}: {zig:?}"
        );
        let turns: Vec<&str> = page
            .lines()
            .filter(|l| l.starts_with("| -10 |") || l.starts_with("| -5 |"))
            .collect();
        assert!(turns.len() >= 2, "seed {seed}");
        assert!(
            turns.iter().all(|l| !l.contains("not reached")),
            "seed {seed}: {turns:?}"
        );
    }
}
