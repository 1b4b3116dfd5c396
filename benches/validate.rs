//! Monte Carlo benchmark (plain harness, release build): draws per second of the validation
//! set (the -10 degree turning circle, the 10/10 zig-zag, the pull-out, dive sequence 1 and
//! the level float, every source drawn) on 1 and 2 threads, over 200 draws. `cargo bench --bench validate`.

use hydrofit::validate::draw::{Perturbation, Source};
use hydrofit::validate::montecarlo::{self, Settings};
use hydrofit::validate::results::{Bench, RunKind};
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let file = hydrofit::simulate::read_coefficients(&root.join("coefficients/example.json"))
        .expect("the example's coefficient file");
    let bench = Bench::new(&root.join("hydrosim/scenarios"), &file).expect("the scenarios");
    let p = Perturbation::new(&file, 1.0);
    // Where a draw's time goes: each run alone, one thread.
    for kind in [
        RunKind::Float,
        RunKind::Dive,
        RunKind::Turn,
        RunKind::ZigZag,
        RunKind::PullOut,
    ] {
        let mut b = bench.clone();
        b.keep(&[kind]);
        let s = Settings {
            seed: 1,
            min_draws: 20,
            max_draws: 20,
            threads: 1,
            sources: Source::ALL.to_vec(),
            rel_tol: 0.01,
        };
        let t = Instant::now();
        montecarlo::run(&b, &p, &s);
        println!(
            "{kind:?}: {:.1} ms per draw (one thread)",
            1e3 * t.elapsed().as_secs_f64() / 20.0
        );
    }
    // What a draw's inputs cost: the coefficient file cloned whole (its points included)
    // and perturbed, against the draw's flights.
    let mut rng = hydrofit::random::Rng::stream(1, 0);
    let xis: Vec<_> = (0..200).map(|_| p.sample(&mut rng, &Source::ALL)).collect();
    let t = Instant::now();
    let mut points = 0;
    for xi in &xis {
        points += std::hint::black_box(p.apply(xi)).coefficients.sets.len();
    }
    println!(
        "a draw's inputs (Perturbation::apply, the file cloned whole): {:.1} microseconds ({} sets a draw)",
        1e6 * t.elapsed().as_secs_f64() / xis.len() as f64,
        points / xis.len()
    );
    // 200 draws, as many as `hydrofit validate` takes at least: over fewer, the slowest
    // draws (twice the median) leave one thread idle at the end.
    for threads in [1, 2] {
        let draws = 200;
        let s = Settings {
            seed: 1,
            min_draws: draws,
            max_draws: draws,
            threads,
            sources: Source::ALL.to_vec(),
            rel_tol: 0.01,
        };
        let t = Instant::now();
        let mc = montecarlo::run(&bench, &p, &s);
        let wall = t.elapsed().as_secs_f64();
        println!(
            "{threads} thread(s): {:.1} draws of the validation set per second ({} draws in {wall:.2} s)",
            mc.outcomes.len() as f64 / wall,
            mc.outcomes.len()
        );
    }
}
