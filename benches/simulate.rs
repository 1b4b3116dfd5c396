//! Simulation benchmark (plain harness, release build): simulated seconds per wall second for
//! a 300 s dive (iteration 5, sequence 1), RK4 at 5 ms and Dormand-Prince 5(4).
//! `cargo bench --bench simulate`.

use hydrosim::scenario::IntegratorChoice;
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let path =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("hydrosim/scenarios/dive-sequence-1.toml");
    let (mut s, m) = hydrofit::simulate::load(&path).expect("scenario loads");
    s.duration_s = 300.0;
    for (name, integ) in [
        ("RK4, 5 ms", IntegratorChoice::Rk4),
        ("Dormand-Prince 5(4), rtol 1e-7", IntegratorChoice::Dp45),
    ] {
        s.integrator = integ;
        let _ = hydrosim::sim::run(&s, &m).unwrap();
        let reps = 5;
        let t = Instant::now();
        let mut steps = 0;
        for _ in 0..reps {
            steps = std::hint::black_box(hydrosim::sim::run(&s, &m).unwrap()).steps;
        }
        let wall = t.elapsed().as_secs_f64() / reps as f64;
        println!(
            "300 s dive, {name}: {:.0} simulated s per wall s ({:.1} ms per run, {steps} steps)",
            300.0 / wall,
            wall * 1e3
        );
    }
}
