//! `hydrofit validate`: the Monte Carlo's determinism across threads, its spread against the
//! standard errors it draws from, and the page's verdicts and exit code.

use hydrofit::validate::draw::{Perturbation, Source};
use hydrofit::validate::montecarlo::{self, Settings};
use hydrofit::validate::results::{Bench, Quantity, RunKind};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn example() -> hydrosim::coefficients::CoefficientFile {
    hydrofit::simulate::read_coefficients(&root().join("coefficients/example.json")).unwrap()
}

/// The bench of the shipped scenarios with only the runs in `keep`.
pub fn bench(file: &hydrosim::coefficients::CoefficientFile, keep: &[RunKind]) -> Bench {
    let mut b = Bench::new(&root().join("hydrosim/scenarios"), file).unwrap();
    b.keep(keep);
    b
}

pub fn settings(draws: usize, threads: usize, sources: Vec<Source>, seed: u64) -> Settings {
    Settings {
        seed,
        min_draws: draws,
        max_draws: draws,
        threads,
        sources,
        rel_tol: 0.01,
    }
}

#[test]
fn a_seed_gives_the_same_draws_and_results_on_one_and_two_threads() {
    let file = example();
    let b = bench(&file, &[RunKind::Turn, RunKind::Float]);
    let p = Perturbation::new(&file, 1.0);
    let one = montecarlo::run(&b, &p, &settings(6, 1, Source::ALL.to_vec(), 11));
    let two = montecarlo::run(&b, &p, &settings(6, 2, Source::ALL.to_vec(), 11));
    assert_eq!(one.xi, two.xi);
    assert_eq!(one.outcomes, two.outcomes);
    // A different seed draws differently.
    let other = montecarlo::run(&b, &p, &settings(6, 2, Source::ALL.to_vec(), 12));
    assert_ne!(one.xi, other.xi);
}

#[test]
fn the_spread_of_the_turn_doubles_when_the_standard_errors_do() {
    let file = example();
    let b = bench(&file, &[RunKind::Turn]);
    let sd = |scale: f64, seed: u64| {
        let p = Perturbation::new(&file, scale);
        let mc = montecarlo::run(&b, &p, &settings(200, 2, vec![Source::Fitted], seed));
        [Quantity::TacticalDiameter, Quantity::SteadyDiameter].map(|q| mc.spread(q).sd)
    };
    let base = sd(1.0, 5);
    // The same random numbers: the ratio is 2 up to the response's curvature.
    let same = sd(2.0, 5);
    // Independent draws: 2 within sampling error (the ratio of two standard deviations of
    // 200 normal draws has a relative standard error of 7 %; 3.5 of them allowed).
    let other = sd(2.0, 6);
    for k in 0..2 {
        assert!(base[k] > 0.0, "{base:?}");
        let (r1, r2) = (same[k] / base[k], other[k] / base[k]);
        assert!(
            (r1 - 2.0).abs() < 0.1,
            "same seed: ratio {r1} ({base:?} {same:?})"
        );
        assert!(
            (r2 - 2.0).abs() < 0.5,
            "independent seed: ratio {r2} ({base:?} {other:?})"
        );
    }
}

#[test]
fn validate_writes_a_verdict_per_check_and_exits_1_exactly_when_one_fails() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("validation");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_hydrofit"))
        .current_dir(root())
        .args([
            "--quiet",
            "validate",
            "--draws",
            "4",
            "--max-draws",
            "4",
            "-o",
        ])
        .arg(&out)
        .status()
        .unwrap();
    let page = std::fs::read_to_string(out.join("validation.md")).unwrap();
    let rows: Vec<&str> = page.lines().filter(|l| l.ends_with("** |")).collect();
    assert!(rows.len() >= 10, "{page}");
    let failed = rows.iter().any(|l| l.ends_with("**fail** |"));
    assert_eq!(status.code(), Some(if failed { 1 } else { 0 }), "{page}");
    for png in [
        "dive-sequence-1.png",
        "turning-circle-m10.png",
        "rk4-step-scan.png",
        "band-dive-depth.png",
        "band-turn-heading.png",
        "band-turn-paths.png",
    ] {
        assert!(Path::new(&out.join(png)).exists(), "{png}");
        assert!(page.contains(png));
    }
    assert!(
        page.contains("## Monte Carlo")
            && page.contains("## Sensitivity")
            && page.contains("## Method")
    );
}
