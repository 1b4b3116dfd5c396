//! Benchmarks (plain harness, release build): `cargo bench --bench pipeline`.
//! Ingest of the 120-run example batch (read, parse, converge, transform, table).

use std::path::PathBuf;
use std::time::Instant;

fn time<T>(name: &str, reps: usize, mut f: impl FnMut() -> T) {
    let _ = f(); // warm the file cache
    let t = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(f());
    }
    let per = t.elapsed().as_secs_f64() / reps as f64;
    println!("{name}: {:.2} ms per run ({reps} runs)", per * 1e3);
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let example = root.join("cfd_results/example");
    time("ingest example batch (120 runs)", 20, || {
        hydrofit::batch::load(&example).expect("example batch loads")
    });
    let b = hydrofit::batch::load(&example).unwrap();
    let out = std::env::temp_dir().join("hydrofit-bench-samples.csv");
    time("write samples table (polars CSV)", 50, || {
        hydrofit::batch::table::write_samples(&b, &out).unwrap()
    });
}
