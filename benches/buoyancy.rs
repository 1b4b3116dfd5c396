//! Buoyancy-table benchmarks (plain harness, release build, one thread):
//! `cargo bench --bench buoyancy`.

use hydrofit::tables;
use hydrosim::hull::Hull;
use hydrosim::table::BuoyancyTable;
use std::time::Instant;

fn main() {
    let h = Hull::default();
    for (name, (z, t)) in [
        (
            "default table (1209 x 181 poses, symmetry halves the work)",
            tables::default_axes(&h),
        ),
        (
            "report grid 0-6 m x 0-90 deg (6001 x 91 = 546,091 poses)",
            tables::report_axes(),
        ),
    ] {
        let _ = BuoyancyTable::compute(&h, z, t);
        let reps = 5;
        let start = Instant::now();
        for _ in 0..reps {
            std::hint::black_box(BuoyancyTable::compute(&h, z, t));
        }
        let per = start.elapsed().as_secs_f64() / reps as f64;
        println!(
            "{name}: {:.1} ms per table, {:.0} ns per pose",
            per * 1e3,
            per * 1e9 / (z.n * t.n) as f64
        );
    }
    // Direct quadrature at one partly wet, inclined pose (the simulator's per-step cost).
    let n = 200_000;
    let start = Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        let b = hydrosim::hydrostatics::submerged(&h, 0.03 + 1e-9 * k as f64, 0.3);
        acc += b.volume;
    }
    std::hint::black_box(acc);
    println!(
        "one inclined partly wet pose: {:.0} ns",
        start.elapsed().as_secs_f64() * 1e9 / n as f64
    );
}
