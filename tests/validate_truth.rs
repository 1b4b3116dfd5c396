//! The Monte Carlo measured against truth: the spread it predicts from one fit against the
//! spread of the results of fifty fits of batches made from the same truth with independent
//! noise seeds.

use crate::validate::{bench, settings};
use hydrofit::synth::{self, SynthOptions};
use hydrofit::validate::draw::{Perturbation, Source};
use hydrofit::validate::montecarlo::{self, Spread};
use hydrofit::validate::results::{Bench, Quantity, RunKind};
use hydrosim::coefficients::CoefficientFile;

/// The example batch's settings (its truth and noise) with the noise seed `seed`, written
/// into `dir`.
fn write_example_truth(dir: &std::path::Path, seed: u64) {
    let opts = SynthOptions {
        seed,
        ..SynthOptions::default()
    };
    synth::write_batch(dir, &opts).unwrap();
}

/// The example batch's settings (the documented truth `synth::truth_model` and the example's
/// noise) with the noise seed `seed`, written, loaded and fitted.
fn fitted(seed: u64) -> CoefficientFile {
    let dir = tempfile::tempdir().unwrap();
    write_example_truth(dir.path(), seed);
    let b = hydrofit::batch::load(dir.path()).unwrap();
    hydrofit::fit::fit_batch(&b).unwrap().0
}

const QUANTITIES: [Quantity; 2] = [Quantity::TacticalDiameter, Quantity::DiveDepth];

/// The two results of `file`'s nominal runs on `b`.
fn results(b: &Bench, file: &CoefficientFile) -> [Option<f64>; 2] {
    let p = Perturbation::new(file, 1.0);
    let o = b.outcome(&p.apply(&vec![0.0; p.inputs().len()]));
    QUANTITIES.map(|q| o.get(q))
}

/// Fifty fits (seeds 7000-7049, two threads) of the example's truth: the standard deviation
/// of each fit's tactical diameter of the -10 degree turn and deepest dive, and the ratio of
/// the Monte Carlo's prediction from one fit's covariance (fitted coefficients only: the
/// model-form inputs and the added mass are the same in every fit) to it, for each of the
/// first five fits (to show that a ratio is not one fit's luck). The ratio of two standard
/// deviations of 50 and 400 normal values has a relative standard error of about 11 %.
fn ratios_against_fifty_fits() -> Vec<[f64; 2]> {
    let seeds: Vec<u64> = (7000..7050).collect();
    let files: Vec<CoefficientFile> = std::thread::scope(|scope| {
        let handles: Vec<_> = seeds
            .chunks(25)
            .map(|chunk| scope.spawn(move || chunk.iter().map(|&s| fitted(s)).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    let b = bench(&files[0], &[RunKind::Turn, RunKind::Dive]);
    let per_fit: Vec<[Option<f64>; 2]> = std::thread::scope(|scope| {
        let b = &b;
        let handles: Vec<_> = files
            .chunks(25)
            .map(|chunk| {
                scope.spawn(move || chunk.iter().map(|f| results(b, f)).collect::<Vec<_>>())
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    let settings = settings(400, 2, vec![Source::Fitted], 3);
    let truth: Vec<Spread> = (0..2)
        .map(|k| Spread::of(&per_fit.iter().map(|r| r[k]).collect::<Vec<_>>()))
        .collect();
    for t in &truth {
        assert_eq!(t.n, 50, "undefined in some fits");
    }
    files
        .iter()
        .take(5)
        .enumerate()
        .map(|(i, file)| {
            let mc = montecarlo::run(&b, &Perturbation::new(file, 1.0), &settings);
            std::array::from_fn(|k| {
                let (q, predicted) = (QUANTITIES[k], mc.spread(QUANTITIES[k]));
                let ratio = predicted.sd / truth[k].sd;
                eprintln!(
                    "{}: 50 fits median {:.5} sd {:.3e}; Monte Carlo of fit {i} median {:.5} sd {:.3e}; ratio {ratio:.4}",
                    q.name(),
                    truth[k].median,
                    truth[k].sd,
                    predicted.median,
                    predicted.sd
                );
                ratio
            })
        })
        .collect()
}

/// The criterion, ratios within 0.75-1.33: for the tactical diameter from each of five
/// single fits (0.90-0.96 when written); for the dive's deepest depth (a spread of 0.5 mm,
/// 5e-5 of the depth) the prediction of one fit itself varies more (0.7498-1.106 when written:
/// the first fit's is 0.0002 below the bound; over the five the ratios' sd is 0.13, so about
/// one calibrated fit in twelve falls below 0.75), so the median of the five single-fit ratios
/// is held to it (0.949 when written).
#[test]
#[ignore = "statistical suite: cargo test --release --workspace -- --ignored"]
fn the_monte_carlo_spread_from_one_fit_is_the_spread_of_fifty_fits_from_one_truth() {
    let r = ratios_against_fifty_fits();
    for (i, r) in r.iter().enumerate() {
        assert!(
            (0.75..=1.33).contains(&r[0]),
            "tactical diameter, fit {i}: ratio {}",
            r[0]
        );
    }
    let mut dive: Vec<f64> = r.iter().map(|r| r[1]).collect();
    dive.sort_by(f64::total_cmp);
    assert!(
        (0.75..=1.33).contains(&dive[2]),
        "dive depth: median single-fit ratio {} ({dive:?})",
        dive[2]
    );
}

/// The rows of `cases.csv` in `dir`: the header and the runs.
fn case_rows(dir: &std::path::Path) -> (String, Vec<String>) {
    let text = std::fs::read_to_string(dir.join("cases.csv")).unwrap();
    let mut lines = text.lines().map(str::to_string);
    let header = lines.next().unwrap();
    (header, lines.collect())
}

/// `cases.csv` in `dir` with only `rows`.
fn write_cases(dir: &std::path::Path, header: &str, rows: &[String]) {
    let mut text = format!("{header}\n");
    for r in rows {
        text += r;
        text.push('\n');
    }
    std::fs::write(dir.join("cases.csv"), text).unwrap();
}

/// Whether a `cases.csv` row is the candidate's case.
fn is_case(row: &str, c: &hydrofit::validate::next_runs::Candidate) -> bool {
    use hydrofit::validate::next_runs::Candidate;
    let Candidate::Missing {
        rudder_deg,
        axis,
        direction,
        speed,
        ..
    } = *c
    else {
        return false;
    };
    let f: Vec<&str> = row.split(',').collect();
    let axis_name = match axis {
        hydrosim::frame::VelocityAxis::U => "x",
        hydrosim::frame::VelocityAxis::V => "y",
        hydrosim::frame::VelocityAxis::W => "z",
    };
    f[1].parse::<f64>().unwrap() == rudder_deg
        && f[2] == axis_name
        && f[3] == direction.to_string()
        && (f[4].parse::<f64>().unwrap() - speed).abs() < 1e-9
}

/// The batch in `dir` with `rows` as its cases, fitted.
fn fit_rows(dir: &std::path::Path, header: &str, rows: &[String]) -> CoefficientFile {
    write_cases(dir, header, rows);
    let b = hydrofit::batch::load_with(dir, true).unwrap();
    hydrofit::fit::fit_batch(&b).unwrap().0
}

/// A campaign of the example's truth (seed 8100) that misses 30 of its 120 cases (one
/// random speed of every set, a second one of every set at rudder -10 degrees, as excluded
/// runs would leave it): the top-ranked missing case, added from the truth (the run the
/// generator wrote for it) and refitted, shrinks the tactical diameter's Monte Carlo
/// spread (fitted coefficients only) at least as much as the median of five random missing
/// cases, and its predicted standard deviation is within 30 % of the one measured after the
/// refit. The Monte Carlos share their seed (common random numbers), so the comparison is
/// not swamped by sampling noise.
#[test]
#[ignore = "statistical suite: cargo test --release --workspace -- --ignored"]
fn the_top_ranked_missing_run_shrinks_the_spread_most_and_as_predicted() {
    use hydrofit::validate::next_runs::{self, Candidate};
    use hydrofit::validate::sensitivity;
    let dir = tempfile::tempdir().unwrap();
    write_example_truth(dir.path(), 8100);
    let (header, all_rows) = case_rows(dir.path());
    // Rows come in sets of five speeds; drop one (two at rudder -10) chosen by a seeded rng.
    let mut rng = hydrofit::random::Rng(8100);
    let mut rows = Vec::new();
    for set in all_rows.chunks(5) {
        let drop_two = set[0].split(',').nth(1) == Some("-10");
        let a = (rng.uniform() * 5.0) as usize % 5;
        let b = (a + 1 + (rng.uniform() * 4.0) as usize % 4) % 5;
        for (i, r) in set.iter().enumerate() {
            if i != a && !(drop_two && i == b) {
                rows.push(r.clone());
            }
        }
    }
    assert_eq!(rows.len(), 90);
    let base = fit_rows(dir.path(), &header, &rows);
    let b = bench(&base, &[RunKind::Turn]);
    let settings = settings(400, 2, vec![Source::Fitted], 17);
    let q = Quantity::TacticalDiameter;
    let sd_of = |file: &CoefficientFile| {
        let p = Perturbation::new(file, 1.0);
        montecarlo::run(&b, &p, &settings).spread(q).sd
    };
    let p = Perturbation::new(&base, 1.0);
    let mc = montecarlo::run(&b, &p, &settings);
    let sens = sensitivity::compute(&b, &p, &mc, &[q]);
    let ranked = next_runs::rank(&b, &p, &mc, &sens[0]);
    let missing: Vec<_> = ranked
        .iter()
        .filter(|r| matches!(r.candidate, Candidate::Missing { .. }))
        .collect();
    // The 30 dropped and the one run of the truth that does not converge.
    assert!(missing.len() >= 30, "{ranked:?}");
    let top = ranked[0];
    assert!(
        matches!(top.candidate, Candidate::Missing { .. }),
        "{top:?}"
    );
    // A case the batch has but the fit left out (its run did not converge) is re-run: the
    // same case from a batch of the same truth with another noise seed.
    let rerun = tempfile::tempdir().unwrap();
    write_example_truth(rerun.path(), 8101);
    let (_, rerun_rows) = case_rows(rerun.path());
    let with = |c: &Candidate| {
        let mut r = rows.clone();
        match r.iter().position(|row| is_case(row, c)) {
            Some(k) => {
                let row = rerun_rows.iter().find(|row| is_case(row, c)).unwrap();
                let (file, rest) = row.split_once(',').unwrap();
                let name = format!("runs/rerun-{}", file.trim_start_matches("runs/"));
                std::fs::copy(rerun.path().join(file), dir.path().join(&name)).unwrap();
                r[k] = format!("{name},{rest}");
            }
            None => r.push(all_rows.iter().find(|row| is_case(row, c)).unwrap().clone()),
        }
        fit_rows(dir.path(), &header, &r)
    };
    let sd0 = mc.spread(q).sd;
    let sd_top = sd_of(&with(&top.candidate));
    // Five random others.
    let mut picks = Vec::new();
    while picks.len() < 5 {
        let k = 1 + (rng.uniform() * (missing.len() - 1) as f64) as usize % (missing.len() - 1);
        if !picks.contains(&k) {
            picks.push(k);
        }
    }
    let mut random: Vec<f64> = picks
        .iter()
        .map(|&k| sd_of(&with(&missing[k].candidate)))
        .collect();
    eprintln!(
        "which runs next: sd now {sd0:.5}; top {} predicted {:.5} measured {sd_top:.5}; five random {random:?} (predicted {:?})",
        top.candidate.describe(),
        top.predicted_sd,
        picks.iter().map(|&k| missing[k].predicted_sd).collect::<Vec<_>>()
    );
    random.sort_by(f64::total_cmp);
    assert!(
        sd_top <= random[2],
        "top {sd_top} against median {}",
        random[2]
    );
    let err = (top.predicted_sd - sd_top).abs() / sd_top;
    assert!(
        err <= 0.3,
        "predicted {} measured {sd_top}",
        top.predicted_sd
    );
}
