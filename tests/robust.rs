//! Trustworthy on batches unlike the example: realistic campaigns (undecayed start-up
//! oscillations, drifting runs, outliers on true-zero cross terms), a one-series batch made
//! from a real published tow-tank series, an inconsistent series, runs spread over several
//! files and forces-only batches, on real Fluent files.

use crate::fit::{agreement, assert_calibrated, dropped_and_injected};
use crate::{root, write};
use hydrofit::batch::{self, Batch, Status};
use hydrofit::fit;
use hydrofit::synth::{self, Realism, SynthOptions, Truth};
use hydrosim::coefficients::CoefficientFile;
use hydrosim::frame::{Direction, ForceComponent, VelocityAxis};

/// A realistic batch (noise 0.3 % + 4 mN / 2 mN m; a third of the runs stopped while their
/// oscillation is still about 1 % of the scale; 2 drifting runs; 9 outliers, 5 of them on
/// cross terms whose true value is 0), loaded.
fn realistic(opts: &SynthOptions) -> (tempfile::TempDir, Batch, Truth) {
    let dir = tempfile::tempdir().unwrap();
    let truth = synth::write_batch(dir.path(), opts).unwrap();
    let b = batch::load(dir.path()).unwrap();
    (dir, b, truth)
}

/// The runs a fit used: the manifest names of every set's points.
fn fitted_runs(f: &CoefficientFile) -> std::collections::BTreeSet<String> {
    f.sets
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.run.clone()))
        .collect()
}

#[test]
fn realistic_batches_keep_good_runs_find_every_outlier_and_stay_calibrated() {
    let mut z_true = Vec::new();
    let mut z_own = Vec::new();
    for seed in [13, 29, 101] {
        let (_dir, b, truth) = realistic(&SynthOptions::realistic(seed));
        let (f, _) = fit::fit_batch(&b).unwrap();
        let used = fitted_runs(&f);
        let drifting: Vec<_> = truth
            .runs
            .iter()
            .filter(|r| r.history.as_deref() == Some("drifts"))
            .collect();
        assert_eq!(drifting.len(), 2);
        for r in &drifting {
            // A force report printed once cannot show its drift: it is used, unchecked,
            // with the tolerance as its bound, and the leave-one-out test is its check.
            let sample = b.samples.iter().find(|s| s.case.file == r.file).unwrap();
            assert!(
                !used.contains(&r.file) || sample.status == Status::Unchecked,
                "seed {seed}: drifting {} used ({})",
                r.file,
                sample.status.name()
            );
        }
        let others = truth.runs.len() - drifting.len();
        let kept = truth
            .runs
            .iter()
            .filter(|r| r.history.as_deref() != Some("drifts") && used.contains(&r.file))
            .count();
        eprintln!("seed {seed}: {kept} of the {others} runs that do not drift are used");
        assert!(kept >= 110, "seed {seed}: only {kept} of {others} used");
        // Every injected outlier on a used run is found, and no clean point is dropped.
        let (dropped, mut injected) = dropped_and_injected(&f, &truth);
        let all = injected.len();
        injected.retain(|&(rudder, j, nu, _)| {
            truth
                .runs
                .iter()
                .any(|r| r.rudder_deg == rudder && r.velocity[j] == nu && used.contains(&r.file))
        });
        eprintln!(
            "seed {seed}: {all} outliers injected, {} on runs the fit uses; {} dropped",
            injected.len(),
            dropped.len()
        );
        assert!(injected.len() >= 7, "seed {seed}: {injected:?}");
        assert_eq!(dropped, injected, "seed {seed}");
        let a = agreement(&f, &truth);
        eprintln!(
            "seed {seed}: diagonal Q {:.4}, L {:.4}, force {:.4}",
            a.diag_q, a.diag_l, a.diag_force
        );
        assert!(
            a.diag_q < 0.02,
            "seed {seed}: diagonal Q error {}",
            a.diag_q
        );
        z_true.extend(a.z_true);
        z_own.extend(a.z_own);
        // The runs' own uncertainties cover the extraction error.
        let (mut within, mut total) = (0, 0);
        for (s, t) in b.samples.iter().zip(&truth.runs) {
            if s.status != Status::Converged {
                continue;
            }
            for i in 0..6 {
                total += 1;
                let err = (s.tau[i] - t.tau_written[i]).abs();
                if err < 3.0 * s.uncertainty[i] {
                    within += 1;
                }
            }
        }
        let frac = within as f64 / total as f64;
        eprintln!("seed {seed}: {within} of {total} run components within 3 uncertainties");
        assert!(frac >= 0.99, "seed {seed}: {frac}");
    }
    assert_calibrated(&z_true, "realistic, true se");
    assert_calibrated(&z_own, "realistic, own se");
}

#[test]
fn a_batch_whose_every_fourth_run_is_a_single_print_force_report_uses_them_and_stays_calibrated() {
    // `report forces` once at the end of a run is the most common export: its value is exact
    // to its printed digits but nothing checks its convergence. Used by default with the
    // tolerance as a uniform bound, 30 of the 120 runs are such prints here.
    let mut z_own = Vec::new();
    for seed in [7, 41] {
        let mut opts = SynthOptions::realistic(seed);
        opts.realism.as_mut().unwrap().single_print_every = 4;
        let (_dir, b, truth) = realistic(&opts);
        let unchecked = b.with_status(Status::Unchecked).count();
        assert!(unchecked >= 29, "seed {seed}: {unchecked} unchecked runs");
        let (f, summary) = fit::fit_batch(&b).unwrap();
        let used = fitted_runs(&f);
        let others: Vec<_> = truth
            .runs
            .iter()
            .filter(|r| r.history.as_deref() != Some("drifts"))
            .collect();
        let kept = others.iter().filter(|r| used.contains(&r.file)).count();
        eprintln!(
            "seed {seed}: {unchecked} single prints; {kept} of the {} runs that do not drift used",
            others.len()
        );
        assert!(kept >= 110, "seed {seed}: only {kept} used");
        assert!(summary
            .used_unconfirmed
            .iter()
            .any(|r| r.ends_with("(unchecked)")));
        let a = agreement(&f, &truth);
        eprintln!("seed {seed}: diagonal Q error {:.4}", a.diag_q);
        z_own.extend(a.z_own);
    }
    assert_calibrated(&z_own, "every fourth run a single print, own se");
}

/// What one realistic campaign of the fifty gives: the terms' |error| / own se, whether a
/// standard error is 0, and the runs excluded by their truth (drifting or not).
struct Campaign {
    z: Vec<f64>,
    zero_se: usize,
    drifting_excluded: usize,
    drifting_used: Vec<String>,
    steady_excluded: usize,
    /// Runs made with a level change in a history (not prints), and of those the runs whose
    /// samples report a step.
    stepped: usize,
    stepped_found: usize,
}

fn campaign(opts: &SynthOptions) -> Campaign {
    let (_dir, b, truth) = realistic(opts);
    let (f, _) = fit::fit_batch(&b).unwrap();
    let z = agreement(&f, &truth).z_own;
    let zero_se = f
        .sets
        .iter()
        .flat_map(|s| s.stats.iter())
        .filter(|st| !st.fixed_zero && !st.constrained)
        .map(|st| st.std_error.iter().filter(|v| **v == 0.0).count())
        .sum();
    let mut c = Campaign {
        z,
        zero_se,
        drifting_excluded: 0,
        drifting_used: Vec::new(),
        steady_excluded: 0,
        stepped: 0,
        stepped_found: 0,
    };
    for (s, r) in b.samples.iter().zip(&truth.runs) {
        assert_eq!(s.case.file, r.file);
        let excluded = s.status == Status::NotConverged;
        if r.step.is_some() && s.format != hydrofit::batch::RunFormat::ForceReport {
            c.stepped += 1;
            c.stepped_found += usize::from(!s.segment.steps.is_empty());
        }
        match (r.history.as_deref() == Some("drifts"), excluded) {
            (true, true) => c.drifting_excluded += 1,
            (true, false) => c
                .drifting_used
                .push(format!("{} ({})", r.file, s.status.name())),
            (false, true) => c.steady_excluded += 1,
            (false, false) => {}
        }
    }
    c
}

/// The campaigns `make(seed)` for seeds 1000-1049 (or from the seed in
/// `HYDROFIT_CAMPAIGN_SEEDS`, to run the same check on other seeds), two threads.
fn fifty(make: fn(u64) -> SynthOptions) -> (Vec<u64>, Vec<Campaign>) {
    let first: u64 = std::env::var("HYDROFIT_CAMPAIGN_SEEDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1000);
    let seeds: Vec<u64> = (first..first + 50).collect();
    let results = std::thread::scope(|scope| {
        let handles: Vec<_> = seeds
            .chunks(25)
            .map(|chunk| {
                scope.spawn(move || {
                    chunk
                        .iter()
                        .map(|&s| campaign(&make(s)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    (seeds, results)
}

/// Over all the campaigns' fitted terms against the truth: within 2 standard errors at
/// least 93 %, the largest |z| under 5.5, no standard error of 0; at most one run that does
/// not drift left out per campaign, and no drifting run used unless it is a single print.
fn assert_fifty_calibrated(what: &str, seeds: &[u64], results: &[Campaign]) {
    let z: Vec<f64> = results.iter().flat_map(|c| c.z.iter().copied()).collect();
    let n = z.len() as f64;
    let within2 = z.iter().filter(|v| **v <= 2.0).count() as f64 / n;
    let max = z.iter().copied().fold(0.0, f64::max);
    let zero_se: usize = results.iter().map(|c| c.zero_se).sum();
    let drifting_excluded: usize = results.iter().map(|c| c.drifting_excluded).sum();
    let steady_excluded: Vec<usize> = results.iter().map(|c| c.steady_excluded).collect();
    let stepped: usize = results.iter().map(|c| c.stepped).sum();
    let found: usize = results.iter().map(|c| c.stepped_found).sum();
    eprintln!(
        "{what}: {} terms, within 2 se {within2:.4}, largest |z| {max:.2}, se of 0: {zero_se}; drifting runs left out {drifting_excluded}, runs that do not drift left out per campaign {steady_excluded:?}; histories with a level change {stepped}, their step found in {found}",
        z.len()
    );
    // One run in ten has a level change: nearly every one in a history is seen.
    assert!(
        found as f64 >= 0.9 * stepped as f64,
        "{what}: steps found in {found} of {stepped} histories"
    );
    assert!(within2 >= 0.93, "{what}: within 2 se {within2}");
    assert!(max < 5.5, "{what}: largest |z| {max}");
    assert_eq!(zero_se, 0, "{what}");
    for (seed, c) in seeds.iter().zip(results) {
        assert!(
            c.steady_excluded <= 1,
            "{what}, seed {seed}: {} runs that do not drift left out",
            c.steady_excluded
        );
        for r in &c.drifting_used {
            assert!(
                r.ends_with("(unchecked)"),
                "{what}, seed {seed}: drifting {r} used"
            );
        }
    }
}

#[test]
#[ignore = "statistical suite: cargo test --release --workspace -- --ignored"]
fn fifty_realistic_campaigns_from_one_truth_leave_out_only_drifting_runs_and_stay_calibrated() {
    // Fifty independent seeds of the realistic campaign (runs stopped while their start-up
    // oscillation is still visible, drifting runs, outliers): a failure in one batch of
    // thirty hides in three.
    let (seeds, results) = fifty(SynthOptions::realistic);
    assert_fifty_calibrated("50 campaigns", &seeds, &results);
    let drifting_excluded: usize = results.iter().map(|c| c.drifting_excluded).sum();
    assert!(
        drifting_excluded >= 95,
        "{drifting_excluded} of 100 drifting runs left out"
    );
}

/// The same fifty campaigns with every fourth run a force report printed once (the most
/// common export): at most one run that does not drift is left out per campaign (at least
/// 117 of the 118 used, where the criterion asks 110), and the terms stay calibrated.
/// Before the oscillations were fitted and the outlier choices weighed, the largest |z| was
/// 16 and 5 terms were beyond 5.5.
#[test]
#[ignore = "statistical suite: cargo test --release --workspace -- --ignored"]
fn fifty_campaigns_with_single_prints_use_their_runs_and_stay_calibrated() {
    fn make(seed: u64) -> SynthOptions {
        let mut o = SynthOptions::realistic(seed);
        if let Some(r) = o.realism.as_mut() {
            r.single_print_every = 4;
        }
        o
    }
    let (seeds, results) = fifty(make);
    assert_fifty_calibrated(
        "50 campaigns, every fourth run a single print",
        &seeds,
        &results,
    );
}

/// A realistic batch without injected outliers or drifting runs, to place one outlier in.
fn clean_realistic() -> (tempfile::TempDir, Batch, Truth) {
    let mut opts = SynthOptions::realistic(41);
    opts.realism = Some(Realism {
        drifting: 0,
        zero_term_outliers: 0,
        other_outliers: 0,
        ..Realism::campaign()
    });
    realistic(&opts)
}

#[test]
fn an_outlier_on_a_true_zero_cross_term_is_found_at_every_speed_and_sign() {
    let (_dir, b, truth) = clean_realistic();
    let (f, _) = fit::fit_batch(&b).unwrap();
    let none: usize = f
        .sets
        .iter()
        .flat_map(|s| s.stats.iter())
        .map(|st| st.dropped.len())
        .sum();
    assert_eq!(none, 0, "the clean batch loses no point");
    // Sway force Y from surge at rudder 0, moving ahead: zero by the x-z symmetry.
    let y = ForceComponent::Y.index();
    let runs: Vec<usize> = truth
        .runs
        .iter()
        .enumerate()
        .filter(|(_, r)| r.rudder_deg == 0.0 && r.velocity[0] > 0.0)
        .map(|(k, _)| k)
        .collect();
    assert_eq!(runs.len(), 5);
    for &k in &runs {
        assert_eq!(truth.runs[k].tau_model[y], 0.0, "a true-zero term");
        for sign in [1.0, -1.0] {
            let mut bad = b.clone();
            // 0.1 N, the size of the realistic campaign's outliers on true-zero terms: about
            // 25 times the 4 mN noise floor.
            bad.samples[k].tau[y] += sign * 0.1;
            let (f, _) = fit::fit_batch(&bad).unwrap();
            let mut dropped = Vec::new();
            for s in &f.sets {
                for (i, st) in s.stats.iter().enumerate() {
                    for d in &st.dropped {
                        dropped.push((s.set.rudder_deg, s.set.axis, s.set.direction, i, d.nu));
                    }
                }
            }
            let want = (
                0.0,
                VelocityAxis::U,
                Direction::Positive,
                y,
                truth.runs[k].velocity[0],
            );
            assert_eq!(
                dropped,
                vec![want],
                "outlier {sign:+} at run {}",
                truth.runs[k].file
            );
        }
    }
}

#[test]
fn an_inconsistent_series_is_flagged_and_its_standard_errors_scaled() {
    let (_dir, mut b, truth) = clean_realistic();
    let (f0, _) = fit::fit_batch(&b).unwrap();
    // Surge force X from sway at rudder -5, v > 0: a small cross term. Three times the
    // noise floor, alternating: a scatter the noise model cannot explain, but no single
    // point far enough out to be dropped.
    let x = ForceComponent::X.index();
    let mut sign = 1.0;
    let mut touched = 0;
    for (s, t) in b.samples.iter_mut().zip(&truth.runs) {
        if t.rudder_deg == -5.0 && t.velocity[1] > 0.0 {
            s.tau[x] += sign * 3.0 * 0.004;
            sign = -sign;
            touched += 1;
        }
    }
    assert_eq!(touched, 5);
    let (f, _) = fit::fit_batch(&b).unwrap();
    let pick = |f: &CoefficientFile| {
        f.sets
            .iter()
            .find(|s| {
                s.set.rudder_deg == -5.0
                    && s.set.axis == VelocityAxis::V
                    && s.set.direction == Direction::Positive
            })
            .unwrap()
            .stats[x]
            .clone()
    };
    let st = pick(&f);
    assert!(st.dropped.is_empty(), "{:?}", st.dropped);
    assert!(st.inconsistent, "chi2/dof {:?}", st.chi2_dof);
    assert!(!pick(&f0).inconsistent);
    // Scaled by sqrt(chi2/dof): the se is at least twice the clean batch's.
    let c = st.chi2_dof.unwrap();
    assert!(c > 5.0, "{c}");
    assert!(st.std_error[1] > 2.0 * pick(&f0).std_error[1]);
    // Flagged in the fit report too.
    let md = fit::report::markdown(&f, &[]);
    assert!(md.contains("inconsistent with the noise model"), "{md}");
    assert!(md.contains("rudder -5 deg, axis v, direction +, X"), "{md}");
    let flagged: usize = f
        .sets
        .iter()
        .flat_map(|s| s.stats.iter())
        .filter(|s| s.inconsistent)
        .count();
    assert!(flagged <= 3, "{flagged} series flagged");
}

/// Residuary resistance of the parent hull of the Delft Systematic Yacht Hull Series
/// (Gerritsma, Onnink & Versluis 1981, "Geometry, resistance and stability of the Delft
/// Systematic Yacht Hull Series", International Shipbuilding Progress 28(328); as published in
/// the UCI Machine Learning Repository data set "Yacht Hydrodynamics", its first 14 rows:
/// LCB -2.3, Cp 0.568, L/D 4.78, B/Dr 3.99, L/B 3.17): Froude number and residuary resistance
/// per unit weight of displacement, times 1000, measured in the Delft towing tank.
const DELFT_HULL_1: [(f64, f64); 14] = [
    (0.125, 0.11),
    (0.150, 0.27),
    (0.175, 0.47),
    (0.200, 0.78),
    (0.225, 1.18),
    (0.250, 1.82),
    (0.275, 2.61),
    (0.300, 3.76),
    (0.325, 4.99),
    (0.350, 7.16),
    (0.375, 11.93),
    (0.400, 20.11),
    (0.425, 32.75),
    (0.450, 49.49),
];

#[test]
fn a_one_series_batch_of_a_real_towing_tank_series_gives_the_ordinary_standard_errors() {
    // A model of 1000 N displacement weight, so the resistance in N is the tabulated value;
    // speed V = Fn sqrt(g L) for a 2 m waterline length (the Delft models are about 2 m).
    let dir = tempfile::tempdir().unwrap();
    let mut cases = String::from("file,rudder_deg,axis,direction,speed_mps\n");
    let mut speeds = Vec::new();
    let (mut nu, mut y) = (Vec::new(), Vec::new());
    for (k, (fn_, r)) in DELFT_HULL_1.iter().enumerate() {
        let v = fn_ * (9.81f64 * 2.0).sqrt();
        let v = (v * 1e6).round() / 1e6;
        speeds.push(v);
        let mut run = String::from(
            "\"delft\"\n\"Iteration\" \"fx etc..\"\n(\"Iteration\" \"fx\" \"fy\" \"fz\" \"mx\" \"my\" \"mz\")\n",
        );
        for it in 1..=100 {
            run.push_str(&format!("{it} {} 0 0 0 0 0\n", -r));
        }
        write(dir.path(), &format!("runs/v{k}.out"), &run);
        cases.push_str(&format!("runs/v{k}.out,0,x,+,{v}\n"));
        nu.push(v);
        y.push(-r);
    }
    write(dir.path(), "cases.csv", &cases);
    write(
        dir.path(),
        "batch.toml",
        &format!(
            "velocity = \"body\"\n[grid]\nrudder_deg = [0]\naxes = [\"x\"]\ndirections = [\"+\"]\nspeeds_mps = {speeds:?}\n"
        ),
    );
    let b = batch::load(dir.path()).unwrap();
    let (f, _) = fit::fit_batch(&b).unwrap();
    // The exact zeros carry no information about the noise: no pooled model is estimated
    // from one series' 12 degrees of freedom, so the fit is ordinary least squares.
    assert!(f.noise_model.is_none(), "{:?}", f.noise_model);
    let set = f
        .sets
        .iter()
        .find(|s| s.set.axis == VelocityAxis::U && s.set.direction == Direction::Positive)
        .unwrap();
    let st = &set.stats[0];
    assert!(st.dropped.is_empty(), "{st:?}");
    let (beta, se) = crate::ols_by_hand(&nu, &y);
    if beta[0] > 0.0 {
        // The residuary resistance grows faster than u^2, so the unconstrained L is
        // positive (propulsive): the dissipativity constraint fixes L at 0 and the free Q
        // is ordinary least squares of y = Q u^2. The standard errors stay those of the
        // unconstrained fit (a term held at its bound is not known better for it), never 0.
        assert!(st.constrained, "{st:?}");
        let sxx: f64 = nu.iter().map(|v| v.powi(4)).sum();
        let q = nu.iter().zip(&y).map(|(v, t)| v * v * t).sum::<f64>() / sxx;
        assert_eq!(set.set.linear[0], 0.0);
        assert!((set.set.quadratic[0] - q).abs() < 1e-9 * q.abs());
        for (got, want) in st.std_error.iter().zip(se) {
            assert!(
                (got - want).abs() < 0.01 * want && want > 0.0,
                "se {got} vs {want}"
            );
        }
    } else {
        for k in 0..2 {
            let got = [set.set.linear[0], set.set.quadratic[0]][k];
            assert!(
                (got - beta[k]).abs() < 1e-9 * beta[k].abs(),
                "{got} vs {}",
                beta[k]
            );
            assert!(
                (st.std_error[k] - se[k]).abs() < 0.01 * se[k],
                "se {} vs {}",
                st.std_error[k],
                se[k]
            );
        }
    }
    // The unconstrained standard errors are what ordinary least squares gives too: the
    // same series fitted as a cross term (no constraint).
    let (_, free) = fit::fit_series(&nu, &y, fit::Term::Cross, &fit::FitConfig::default());
    for (got, want) in free.std_error.iter().zip(se) {
        assert!((got - want).abs() < 0.01 * want, "{free:?}");
    }
    assert!(st.chi2_dof.is_none());
    // The zero components fit to exactly zero.
    for i in 1..6 {
        assert_eq!((set.set.linear[i], set.set.quadratic[i]), (0.0, 0.0));
    }
}

/// The real airfoil case: one report definition per file.
fn airfoil() -> std::path::PathBuf {
    root().join("tests/fixtures/airfoil-fluent-2022r2")
}

#[test]
fn a_run_spread_over_real_report_files_one_definition_each_is_read_and_fitted() {
    let dir = tempfile::tempdir().unwrap();
    for f in ["drag-rfile.out", "lift-rfile.out"] {
        std::fs::create_dir_all(dir.path().join("runs")).unwrap();
        std::fs::copy(airfoil().join(f), dir.path().join("runs").join(f)).unwrap();
    }
    write(
        dir.path(),
        "cases.csv",
        "file,rudder_deg,axis,direction,speed_mps\nruns/drag-rfile.out;runs/lift-rfile.out,0,x,+,1\n",
    );
    let toml = "measured = [\"X\", \"Y\"]\nvelocity = \"body\"\n[columns]\nfx = \"drag\"\nfy = \"lift\"\n[grid]\nrudder_deg = [0]\naxes = [\"x\"]\ndirections = [\"+\"]\nspeeds_mps = [1]\n";
    write(dir.path(), "batch.toml", toml);
    let b = batch::load(dir.path()).unwrap();
    let s = &b.samples[0];
    assert_eq!(s.inputs.len(), 2, "{:?}", s.inputs);
    assert_eq!(s.status, Status::Converged, "{:?}", s.notes);
    // drag-rfile.out ends 0.04407213, 0.04407207, 0.0440721 and lift-rfile.out near 2.036.
    assert!((s.tau[0] - 0.044072).abs() < 1e-5, "{:?}", s.tau);
    assert!((s.tau[1] - 2.036).abs() < 0.01, "{:?}", s.tau);
    assert!(
        s.uncertainty[0] > 0.0 && s.uncertainty[0] < 1e-5,
        "{:?}",
        s.uncertainty
    );
    assert_eq!(&s.tau[2..], &[0.0; 4]);
    // The same files named by a pattern give the same run.
    write(
        dir.path(),
        "cases.csv",
        "file,rudder_deg,axis,direction,speed_mps\nruns/*-rfile.out,0,x,+,1\n",
    );
    let b2 = batch::load(dir.path()).unwrap();
    assert_eq!(b2.samples[0].tau, s.tau);
    // Fitted (one speed: the quadratic term alone); the absent components are null.
    let (f, _) = fit::fit_batch(&b).unwrap();
    assert_eq!(
        f.absent,
        vec![
            ForceComponent::Z,
            ForceComponent::K,
            ForceComponent::M,
            ForceComponent::N
        ]
    );
    let set = &f.sets[0];
    assert!((set.set.quadratic[0] - s.tau[0]).abs() < 1e-12);
    let p = dir.path().join("c.json");
    fit::write_coefficients(&f, &p).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert!(v["sets"][0]["linear"][3].is_null(), "K is written as null");
    assert!(v["sets"][0]["points"][0]["tau"][2].is_null());
    let back = CoefficientFile::read(&p).unwrap();
    assert_eq!(back, f);
}

#[test]
fn a_real_transcript_with_forces_and_no_moments_is_a_forces_only_run() {
    let dir = tempfile::tempdir().unwrap();
    let name = "fluent-20230309-022545-12564.trn";
    std::fs::create_dir_all(dir.path().join("runs")).unwrap();
    std::fs::copy(airfoil().join(name), dir.path().join("runs").join(name)).unwrap();
    write(
        dir.path(),
        "cases.csv",
        &format!("file,rudder_deg,axis,direction,speed_mps\nruns/{name},0,x,+,1\n"),
    );
    let toml = "measured = [\"X\", \"Y\", \"Z\"]\nvelocity = \"body\"\n[convergence]\nuse_unchecked = true\n[grid]\nrudder_deg = [0]\naxes = [\"x\"]\ndirections = [\"+\"]\nspeeds_mps = [1]\n";
    write(dir.path(), "batch.toml", toml);
    let b = batch::load(dir.path()).unwrap();
    let s = &b.samples[0];
    // The Net Total of the last vector Forces block: (-193.77163 4019.3729 0).
    assert_eq!(&s.tau[..3], &[-193.77163, 4019.3729, 0.0]);
    assert_eq!(s.status, Status::Unchecked, "two prints: {:?}", s.notes);
    let (f, _) = fit::fit_batch(&b).unwrap();
    assert_eq!(f.absent.len(), 3);
    assert_eq!(f.sets[0].set.quadratic[1], 4019.3729);
    // Without moments measured, the same file is refused when moments are asked for.
    write(
        dir.path(),
        "batch.toml",
        "velocity = \"body\"\n[grid]\nrudder_deg = [0]\naxes = [\"x\"]\ndirections = [\"+\"]\nspeeds_mps = [1]\n",
    );
    let e = batch::load(dir.path()).unwrap_err().to_string();
    assert!(
        e.contains(name) && e.contains("no value for mx") && e.contains("Moment Center"),
        "{e}"
    );
}

/// The example's report-file runs at rudder 0 along CFD x, each split into a forces file and
/// a moments file: the fit is the one of the single files, to the last bit.
#[test]
fn runs_split_into_force_and_moment_files_fit_as_the_single_files_do() {
    let whole = crate::example_subset("0", "x", "[grid]\nrudder_deg = [0]\naxes = [\"x\"]\n");
    let split = tempfile::tempdir().unwrap();
    let mut cases = String::from("file,rudder_deg,axis,direction,speed_mps\n");
    let manifest = std::fs::read_to_string(whole.path().join("cases.csv")).unwrap();
    for line in manifest.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let text = std::fs::read_to_string(whole.path().join(f[0])).unwrap();
        if f[0].ends_with("_0.6-rfile.out") || f[0].ends_with("_0.9-rfile.out") {
            // Runs with continuation files: keep them whole.
            for p in std::fs::read_dir(whole.path().join("runs")).unwrap() {
                let p = p.unwrap().path();
                let name = p.file_name().unwrap().to_str().unwrap().to_string();
                let stem = f[0].trim_start_matches("runs/").trim_end_matches(".out");
                if name.starts_with(stem) {
                    std::fs::create_dir_all(split.path().join("runs")).unwrap();
                    std::fs::copy(&p, split.path().join("runs").join(&name)).unwrap();
                }
            }
            cases.push_str(line);
            cases.push('\n');
            continue;
        }
        let lines: Vec<&str> = text.lines().collect();
        let mut parts = [String::new(), String::new()];
        for (k, part) in parts.iter_mut().enumerate() {
            let cols = if k == 0 { 1..4 } else { 4..7 };
            let names: Vec<&str> = lines[2]
                .trim_matches(|c| c == '(' || c == ')')
                .split("\" \"")
                .map(|s| s.trim_matches('"'))
                .collect();
            part.push_str(&format!(
                "\"{}\"\n",
                if k == 0 { "forces" } else { "moments" }
            ));
            part.push_str(&format!("\"Iteration\" \"{} etc..\"\n", names[cols.start]));
            let quoted: Vec<String> = names[cols.clone()]
                .iter()
                .map(|n| format!("\"{n}\""))
                .collect();
            part.push_str(&format!("(\"Iteration\" {})\n", quoted.join(" ")));
            for row in &lines[3..] {
                let t: Vec<&str> = row.split_whitespace().collect();
                if t.len() < 7 {
                    continue;
                }
                part.push_str(&format!("{} {}\n", t[0], t[cols.clone()].join(" ")));
            }
        }
        let base = f[0].trim_end_matches(".out");
        let (ff, mf) = (format!("{base}-forces.out"), format!("{base}-moments.out"));
        write(split.path(), &ff, &parts[0]);
        write(split.path(), &mf, &parts[1]);
        cases.push_str(&format!("{ff};{mf},{}\n", f[1..].join(",")));
    }
    write(split.path(), "cases.csv", &cases);
    std::fs::copy(
        whole.path().join("batch.toml"),
        split.path().join("batch.toml"),
    )
    .unwrap();
    let a = batch::load(whole.path()).unwrap();
    let b = batch::load(split.path()).unwrap();
    let two = b.samples.iter().filter(|s| s.inputs.len() == 2).count();
    assert!(two >= 6, "{two} runs read from two files");
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!(x.tau, y.tau, "{}", x.case.file);
        assert_eq!(x.uncertainty, y.uncertainty, "{}", x.case.file);
    }
    let (fa, _) = fit::fit_batch(&a).unwrap();
    let (fb, _) = fit::fit_batch(&b).unwrap();
    for (x, y) in fa.sets.iter().zip(&fb.sets) {
        assert_eq!(x.set, y.set);
    }
}

#[test]
fn a_forces_only_batch_is_fitted_and_records_the_moments_as_absent() {
    let grid = "[grid]\nrudder_deg = [-5]\naxes = [\"y\"]\n";
    let dir = crate::example_subset("-5", "y", grid);
    // `measured` is a top-level key: it goes before the tables.
    let text = std::fs::read_to_string(dir.path().join("batch.toml")).unwrap();
    write(
        dir.path(),
        "batch.toml",
        &format!("measured = [\"X\", \"Y\", \"Z\"]\n{text}"),
    );
    let b = batch::load(dir.path()).unwrap();
    assert!(b.samples.iter().all(|s| s.tau[3..] == [0.0; 3]));
    let (f, _) = fit::fit_batch(&b).unwrap();
    assert_eq!(
        f.absent,
        vec![ForceComponent::K, ForceComponent::M, ForceComponent::N]
    );
    // The forces are fitted as in a batch that measures all six (the moments' noise model
    // aside): the diagonal Z from w within 1 %.
    let all = crate::example_subset("-5", "y", grid);
    let (g, _) = fit::fit_batch(&batch::load(all.path()).unwrap()).unwrap();
    for (x, y) in f.sets.iter().zip(&g.sets) {
        let (a, b) = (x.set.quadratic[2], y.set.quadratic[2]);
        assert!((a - b).abs() < 0.01 * b.abs(), "{a} vs {b}");
        assert!(x.stats[3].fixed_zero && x.set.linear[3] == 0.0);
    }
}

/// Masking in realistic campaigns: two outliers on a true-zero term in one series outvote
/// its good points and a good point is dropped instead. In seed 2000 (rudder 0, surge astern,
/// K: outliers at 0.3 and 0.6 m/s, the good 0.9 and 1.5 m/s dropped) and seed 3000 (rudder 0,
/// surge ahead, M: outliers at 0.6 and 1.2 m/s of four runs, the good 1.5 m/s dropped) the
/// fitted L and Q were 38 and 52 standard errors from the truth (0) without the posterior over
/// the choices of outliers. With it, the other choice is listed (posterior at least 0.05) and
/// its spread is in the standard errors: both within 3 of them.
#[test]
fn masked_outliers_of_realistic_campaigns_are_in_the_standard_errors() {
    for (seed, axis, dir, comp) in [
        (
            2000,
            VelocityAxis::U,
            Direction::Negative,
            ForceComponent::K,
        ),
        (
            3000,
            VelocityAxis::U,
            Direction::Positive,
            ForceComponent::M,
        ),
    ] {
        let (_dir, b, truth) = realistic(&SynthOptions::realistic(seed));
        let (f, _) = fit::fit_batch(&b).unwrap();
        let s = f
            .sets
            .iter()
            .find(|s| s.set.rudder_deg == 0.0 && s.set.axis == axis && s.set.direction == dir)
            .unwrap();
        let t = truth
            .sets
            .iter()
            .find(|t| t.rudder_deg == 0.0 && t.axis == axis && t.direction == dir)
            .unwrap();
        let i = comp.index();
        let st = &s.stats[i];
        let a = st.outlier_ambiguity.as_ref().expect("ambiguity recorded");
        assert!(a.probability >= 0.05, "seed {seed}: {a:?}");
        for (k, (fit, want)) in [
            (s.set.linear[i], t.linear[i]),
            (s.set.quadratic[i], t.quadratic[i]),
        ]
        .into_iter()
        .enumerate()
        {
            let z = (fit - want) / st.std_error[k];
            assert!(z.abs() < 3.0, "seed {seed} term {k}: z {z}");
        }
    }
}
