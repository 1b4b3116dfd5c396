//! Rudder-study benchmark (plain harness, release build): the time per candidate of
//! `hydrofit rudder study`'s default grid (12 candidates: areas 28, 140 and 252 cm^2, aspect
//! ratios 0.571 and 1.5, aft and forward, stop 30 degrees), each flown nominally and under
//! 100 draws, on 1 and 2 threads; and one flight's runs alone. `cargo bench --bench rudder`.

use hydrofit::rudder_study::candidates::Grid;
use hydrofit::rudder_study::fly::Run;
use hydrofit::rudder_study::{self, draw, CandidateSource, Options};
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let scenario = root.join("hydrosim/scenarios/surface-rudder0.toml");
    let (bench, p) = rudder_study::bench(&scenario, None).expect("the example's scenario");
    let grid = Grid {
        areas_m2: vec![0.0028, 0.014, 0.0252],
        aspects: vec![0.571, 1.5],
        positions_x_m: vec![-0.6, 0.6],
        stops_deg: vec![30.0],
    };
    let list = grid.candidates(&bench.present_design).expect("the grid");
    // One flight's three runs, nominal, one thread: the present planform at 30 degrees.
    let nominal = draw(&p, 0, None, &[]);
    for run in [Run::Turn, Run::PullOut, Run::ZigZag] {
        let n = 20;
        let t = Instant::now();
        for _ in 0..n {
            bench
                .trajectory(run, Some(&list[0].design), &nominal)
                .expect("a flight");
        }
        println!(
            "{run:?}: {:.1} ms per run (one thread)",
            1e3 * t.elapsed().as_secs_f64() / n as f64
        );
    }
    for threads in [1, 2] {
        let o = Options {
            coefficients: None,
            scenario: scenario.clone(),
            candidates: CandidateSource::Grid(grid.clone()),
            output: PathBuf::new(),
            draws: 100,
            seed: 2026,
            threads,
            drawn: rudder_study::Input::ALL.to_vec(),
        };
        let t = Instant::now();
        let flown = rudder_study::fly_all(&bench, &p, &list, &o);
        let wall = t.elapsed().as_secs_f64();
        println!(
            "{threads} thread(s): {:.2} s per candidate of 101 flights ({} candidates in {wall:.1} s)",
            wall / flown.len() as f64,
            flown.len()
        );
    }
}
