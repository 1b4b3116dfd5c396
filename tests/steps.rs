//! Runs whose history changes level (a scheme switch, a new relaxation factor, a restart from
//! another solution) are judged on the segment after the last change: fifty seeds of each
//! shape, read from report files as a batch is read. The truth of every history is the
//! generator's below, not the code under test.

use crate::write;
use hydrofit::batch::{self, Sample, Status};
use hydrofit::random::Rng;
use std::fmt::Write as _;

/// The converged values of a run's six CFD components (N, N m) at speed `u`.
fn values(u: f64, rng: &mut Rng) -> [f64; 6] {
    let base = [-3.1, 0.2, 0.4, 0.05, -0.3, 0.02];
    std::array::from_fn(|c| base[c] * u * u * (0.7 + 0.6 * rng.uniform()))
}

/// How a history after its (last) step behaves.
#[derive(Clone, Copy, PartialEq)]
enum Tail {
    /// Flat with noise.
    Flat,
    /// Drifts by 3 % of the run's scale across the tail.
    Drifts,
    /// A transient of 40 % of the step that decays with a time constant of 5-30 samples.
    Decays,
}

/// One history: `n` samples, a start-up transient, a step of 1-50 % of each component's
/// value at 30-85 % of the run (and a second one before it when `two`), then `tail`. White
/// noise of 5e-4 of the run's scale (correlated noise meets a known limit of the window's
/// batch means, ARCHITECTURE.md). Returns the rows, the true tail value and the sample
/// index of the last step.
struct Made {
    rows: Vec<[f64; 6]>,
    truth: [f64; 6],
    step_at: usize,
}

fn history(rng: &mut Rng, u: f64, n: usize, two: bool, tail: Tail) -> Made {
    let truth = values(u, rng);
    let scale = truth[..3].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let rel = |rng: &mut Rng, c: usize| {
        let sign = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
        let size = 0.01 + 0.49 * rng.uniform();
        sign * size * truth[c].abs().max(0.01 * scale)
    };
    // The last step leaves at least 100 samples after it.
    let latest = (0.85 * n as f64).min((n - 100) as f64);
    let at = (0.30 * n as f64 + (latest - 0.30 * n as f64) * rng.uniform()) as usize;
    let d1: [f64; 6] = std::array::from_fn(|c| rel(rng, c));
    let first = if two {
        let a0 = (0.15 * n as f64 + (at as f64 - 0.15 * n as f64 - 60.0) * rng.uniform()) as usize;
        Some((a0, std::array::from_fn::<f64, 6, _>(|c| rel(rng, c))))
    } else {
        None
    };
    let tau = 5.0 + 25.0 * rng.uniform();
    let mut ar = [0.0f64; 6];
    let rows = (0..n)
        .map(|k| {
            std::array::from_fn(|c| {
                ar[c] = 5e-4 * scale * rng.normal();
                let mut y = truth[c] + ar[c] + 0.8 * truth[c] * (-(k as f64) / 40.0).exp();
                if k < at {
                    y -= d1[c];
                    if let Some((a0, d0)) = first {
                        if k < a0 {
                            y -= d0[c];
                        }
                    }
                } else {
                    let t = (k - at) as f64;
                    match tail {
                        Tail::Flat => {}
                        Tail::Drifts => y += 0.03 * scale * (t / (n - at) as f64 - 1.0),
                        Tail::Decays => y -= 0.4 * d1[c] * (-t / tau).exp(),
                    }
                }
                y
            })
        })
        .collect();
    Made {
        rows,
        truth,
        step_at: at,
    }
}

/// A report file of `rows`; with `times`, a transient run's (time step index and a
/// flow-time column).
fn report_file(rows: &[[f64; 6]], times: Option<&[f64]>) -> String {
    let mut s = String::from("\"force-mom-rfile\"\n\"Iteration\" \"force-x etc..\"\n");
    let names = "\"force-x\" \"force-y\" \"force-z\" \"moment-x\" \"moment-y\" \"moment-z\"";
    match times {
        Some(_) => writeln!(s, "(\"Time Step\" {names} \"flow-time\")").unwrap(),
        None => writeln!(s, "(\"Iteration\" {names})").unwrap(),
    }
    for (k, r) in rows.iter().enumerate() {
        write!(s, "{}", k + 1).unwrap();
        for v in r {
            write!(s, " {v:.9e}").unwrap();
        }
        if let Some(t) = times {
            write!(s, " {:.9e}", t[k]).unwrap();
        }
        s.push('\n');
    }
    s
}

/// Fifty runs of one shape (seeds 1-50) read as one batch: the samples and what was made.
fn fifty(two: bool, tail: Tail, transient: bool) -> (Vec<Sample>, Vec<(Made, Vec<f64>)>) {
    let dir = tempfile::tempdir().unwrap();
    let mut cases = String::from("file,rudder_deg,axis,direction,speed_mps\n");
    let mut made = Vec::new();
    for seed in 1..=50u64 {
        let mut rng = Rng::stream(7_000 + u64::from(two) * 100 + tail as u64 * 10, seed);
        let u = 0.1 * seed as f64;
        let n = 700 + (800.0 * rng.uniform()) as usize;
        let m = history(&mut rng, 1.0 + u, n, two, tail);
        // Unequal time steps of 0.5 to 1.5 ms for a transient run, else the iteration.
        let x: Vec<f64> = if transient {
            let mut t = 0.0;
            (0..n)
                .map(|_| {
                    t += 1e-3 * (0.5 + rng.uniform());
                    t
                })
                .collect()
        } else {
            (1..=n).map(|k| k as f64).collect()
        };
        let name = format!("runs/r{seed}.out");
        let times = transient.then_some(x.as_slice());
        write(dir.path(), &name, &report_file(&m.rows, times));
        writeln!(cases, "{name},0,x,+,{u:.1}").unwrap();
        made.push((m, x));
    }
    write(dir.path(), "cases.csv", &cases);
    write(dir.path(), "batch.toml", "[grid]\nallow_partial = true\n");
    let b = batch::load(dir.path()).unwrap();
    (b.samples, made)
}

/// Every run used, each component within 3 of its own uncertainties of the tail's true
/// value, and the last step reported within 3 samples of where it is.
fn assert_used_and_right(what: &str, samples: &[Sample], made: &[(Made, Vec<f64>)]) {
    let mut worst = 0.0f64;
    for (k, (s, (m, x))) in samples.iter().zip(made).enumerate() {
        assert!(
            matches!(s.status, Status::Converged | Status::Uncertain),
            "{what}, seed {}: {:?} {:?}",
            k + 1,
            s.status,
            s.notes
        );
        for c in 0..6 {
            let st = &s.stats[c];
            let z = (st.mean - m.truth[c]).abs() / st.uncertainty;
            worst = worst.max(z);
            assert!(
                z <= 3.0,
                "{what}, seed {}, component {c}: {z:.2} u, {st:?}",
                k + 1
            );
        }
        let last = s.segment.steps.last().expect("a step is reported");
        let found = x.partition_point(|v| *v < last.at);
        assert!(
            found.abs_diff(m.step_at) <= 3,
            "{what}, seed {}: step at sample {found}, made at {}: {:?}",
            k + 1,
            m.step_at,
            s.segment
        );
        assert_eq!(s.segment.start, Some(last.at));
    }
    eprintln!("{what}: 50 runs used, largest |error| / u {worst:.2}");
}

#[test]
fn fifty_histories_with_one_step_and_a_flat_tail_are_judged_on_the_tail() {
    let (s, m) = fifty(false, Tail::Flat, false);
    assert_used_and_right("one step", &s, &m);
}

#[test]
fn fifty_histories_with_two_steps_are_judged_after_the_second() {
    let (s, m) = fifty(true, Tail::Flat, false);
    assert_used_and_right("two steps", &s, &m);
    let both = s.iter().filter(|x| x.segment.steps.len() >= 2).count();
    assert!(both >= 45, "both steps reported in {both} of 50");
}

#[test]
fn fifty_histories_with_a_transient_after_the_step_are_judged_once_it_decays() {
    let (s, m) = fifty(false, Tail::Decays, false);
    assert_used_and_right("step, then a transient", &s, &m);
}

#[test]
fn fifty_transient_runs_with_unequal_time_steps_are_judged_on_the_tail() {
    let (s, m) = fifty(false, Tail::Flat, true);
    assert_used_and_right("unequal time steps", &s, &m);
    assert!(s.iter().all(|x| x.segment.flow_time));
}

#[test]
fn fifty_histories_that_drift_after_their_step_are_left_out() {
    let (s, _) = fifty(false, Tail::Drifts, false);
    for (k, x) in s.iter().enumerate() {
        assert_eq!(
            x.status,
            Status::NotConverged,
            "seed {}: {:?}",
            k + 1,
            x.notes
        );
    }
}

/// The run: 501 iterations, a step of 0.5 N on every component at iteration 401,
/// noise of 2 mN after it; and the same step 24 iterations before the end, excluded with
/// the reason.
#[test]
fn a_step_near_the_end_leaves_too_short_a_tail_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let mut rng = Rng::stream(99, 1);
    let base = [-3.1, 0.2, 0.4, 0.05, -0.3, 0.02];
    let make = |at: usize, rng: &mut Rng| -> Vec<[f64; 6]> {
        (1..=501)
            .map(|k| {
                std::array::from_fn(|c| {
                    base[c] - if k < at { 0.5 } else { 0.0 } + 2e-3 * rng.normal()
                })
            })
            .collect()
    };
    let ok = make(401, &mut rng);
    let short = make(478, &mut rng);
    write(dir.path(), "runs/ok.out", &report_file(&ok, None));
    write(dir.path(), "runs/short.out", &report_file(&short, None));
    write(
        dir.path(),
        "cases.csv",
        "file,rudder_deg,axis,direction,speed_mps\nruns/ok.out,0,x,+,1.2\nruns/short.out,0,x,+,1.5\n",
    );
    write(dir.path(), "batch.toml", "[grid]\nallow_partial = true\n");
    let b = batch::load(dir.path()).unwrap();
    let (a, s) = (&b.samples[0], &b.samples[1]);
    assert_eq!(a.status, Status::Converged, "{:?}", a.notes);
    assert_eq!(a.segment.start, Some(401.0));
    assert!((a.stats[0].mean + 3.1).abs() < 3.0 * a.stats[0].uncertainty);
    assert_eq!(s.status, Status::NotConverged);
    assert_eq!(s.segment.start, Some(478.0));
    assert!(
        s.notes
            .iter()
            .any(|n| n == "24 samples after the step at iteration 478, 50 needed"),
        "{:?}",
        s.notes
    );
}
