//! Benchmarks (plain harness, release build): `cargo bench --bench pipeline`.
//! Ingest of the 120-run example batch (read, parse, converge, transform, table), the fits,
//! and the fit plots, as separate figures; then the same stages on a 1,200-run batch (ten
//! example batches of other seeds in one folder, 40 rudder angles) against the 120-run one,
//! as ratios: the cost must grow with the runs, not faster. And the cost of the manoeuvring
//! fit: a realistic campaign fitted with and without its 60 combined-motion runs, and the
//! manoeuvring fit alone on 60 and on 600 combined runs (ten campaigns' runs pooled).

use std::path::{Path, PathBuf};
use std::time::Instant;

/// A batch of `copies` synthetic 120-run batches (seeds 1..) in one `runs/` folder, each
/// copy's rudder angles shifted by 0.1 deg times its index, so that every copy is its own
/// sets; `batch.toml` lists the 40 angles. Returns the folder.
fn big_batch(dir: &Path, copies: usize) -> PathBuf {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir.join("runs")).unwrap();
    let mut cases = String::from("file,rudder_deg,axis,direction,speed_mps\n");
    let mut angles = Vec::new();
    for k in 0..copies {
        let one = dir.join(format!("copy{k}"));
        let opts = hydrofit::synth::SynthOptions {
            seed: 1 + k as u64,
            ..hydrofit::synth::SynthOptions::default()
        };
        hydrofit::synth::write_batch(&one, &opts).unwrap();
        for e in std::fs::read_dir(one.join("runs")).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_str().unwrap().to_string();
            std::fs::rename(&p, dir.join("runs").join(format!("b{k}_{name}"))).unwrap();
        }
        let text = std::fs::read_to_string(one.join("cases.csv")).unwrap();
        for line in text.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            let r: f64 = f[1].parse::<f64>().unwrap() - 0.1 * k as f64;
            let r = (r * 10.0).round() / 10.0;
            if !angles.contains(&r) {
                angles.push(r);
            }
            let file = f[0].replacen("runs/", &format!("runs/b{k}_"), 1);
            cases.push_str(&format!("{file},{r},{},{},{}\n", f[2], f[3], f[4]));
        }
        if k == 0 {
            let toml = std::fs::read_to_string(one.join("batch.toml")).unwrap();
            std::fs::write(
                dir.join("batch.toml"),
                format!("{toml}\n[grid]\nrudder_deg = {angles:?}\n"),
            )
            .unwrap();
        }
        std::fs::remove_dir_all(&one).unwrap();
    }
    // The grid now lists every angle.
    let toml = std::fs::read_to_string(dir.join("batch.toml")).unwrap();
    let head = toml.split("\n[grid]").next().unwrap().to_string();
    std::fs::write(
        dir.join("batch.toml"),
        format!("{head}\n[grid]\nrudder_deg = {angles:?}\n"),
    )
    .unwrap();
    std::fs::write(dir.join("cases.csv"), cases).unwrap();
    dir.to_path_buf()
}

/// Seconds per repetition of `f` (after one warm-up call).
fn seconds<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    let _ = f();
    let t = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(f());
    }
    t.elapsed().as_secs_f64() / reps as f64
}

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
    time("ingest + fit (144 component fits)", 10, || {
        let b = hydrofit::batch::load(&example).unwrap();
        hydrofit::fit::fit_batch(&b).unwrap()
    });
    let b = hydrofit::batch::load(&example).unwrap();
    time("fit only (pooled weights, default)", 20, || {
        hydrofit::fit::fit_batch(&b).unwrap()
    });
    let mut ols = b.clone();
    ols.config.fit.weighting = hydrofit::fit::Weighting::None;
    time("fit only (weighting = none)", 20, || {
        hydrofit::fit::fit_batch(&ols).unwrap()
    });
    let (coef, _) = hydrofit::fit::fit_batch(&b).unwrap();
    let plots = std::env::temp_dir().join("hydrofit-bench-plots");
    time("fit plots (31 PNG files)", 3, || {
        hydrofit::report::fit_plots::write_all(&coef, &plots).unwrap()
    });
    let out = std::env::temp_dir().join("hydrofit-bench-samples.csv");
    time("write samples table (polars CSV)", 50, || {
        hydrofit::batch::table::write_samples(&b, &out).unwrap()
    });
    // The manoeuvring fit: a realistic campaign with its 60 combined-motion runs, fitted
    // with and without them.
    let mdir = std::env::temp_dir().join("hydrofit-bench-manoeuvring");
    let _ = std::fs::remove_dir_all(&mdir);
    let mopts = hydrofit::synth::SynthOptions {
        manoeuvring: true,
        ..hydrofit::synth::SynthOptions::realistic(13)
    };
    hydrofit::synth::write_batch(&mdir, &mopts).unwrap();
    let mb = hydrofit::batch::load(&mdir).unwrap();
    let mut single = mb.clone();
    single.samples.retain(|s| !s.case.motion.is_combined());
    let with = seconds(5, || hydrofit::fit::fit_batch(&mb).unwrap());
    let without = seconds(5, || hydrofit::fit::fit_batch(&single).unwrap());
    println!(
        "fit of a realistic campaign: 120 single-axis runs {:.1} ms, with 60 combined runs {:.1} ms, ratio {:.2}",
        without * 1e3,
        with * 1e3,
        with / without
    );
    manoeuvring_scaling(&mdir, &single);
    // Scaling: 1,200 runs against 120, ingest and fit each.
    let big = big_batch(&std::env::temp_dir().join("hydrofit-bench-1200"), 10);
    let small_ingest = seconds(10, || hydrofit::batch::load(&example).unwrap());
    let big_ingest = seconds(3, || hydrofit::batch::load(&big).unwrap());
    let bb = hydrofit::batch::load(&big).unwrap();
    assert_eq!(bb.samples.len(), 1200);
    let small_fit = seconds(10, || hydrofit::fit::fit_batch(&b).unwrap());
    let big_fit = seconds(3, || hydrofit::fit::fit_batch(&bb).unwrap());
    println!(
        "ingest: 120 runs {:.1} ms, 1200 runs {:.1} ms, ratio {:.2}",
        small_ingest * 1e3,
        big_ingest * 1e3,
        big_ingest / small_ingest
    );
    println!(
        "fit: 120 runs {:.1} ms, 1200 runs {:.1} ms, ratio {:.2}",
        small_fit * 1e3,
        big_fit * 1e3,
        big_fit / small_fit
    );
    cache_figures(&example, &big);
}

/// `hydrofit fit` (the command, as a user runs it) of a batch, first with an empty cache and
/// then again with the cache it wrote: seconds of each, the median of three.
fn fit_twice(batch: &Path) -> (f64, f64) {
    let tmp = std::env::temp_dir().join("hydrofit-bench-cache");
    let run = |cache: &Path| {
        let t = Instant::now();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_hydrofit"))
            .arg("--quiet")
            .arg("--cache-dir")
            .arg(cache)
            .arg("fit")
            .arg(batch)
            .arg("--allow-partial")
            .arg("-o")
            .arg(tmp.join("out/c.json"))
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        t.elapsed().as_secs_f64()
    };
    let (mut first, mut second) = (Vec::new(), Vec::new());
    for k in 0..3 {
        let cache = tmp.join(format!("cache{k}"));
        let _ = std::fs::remove_dir_all(&cache);
        first.push(run(&cache));
        second.push(run(&cache));
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[1]
    };
    let _ = std::fs::remove_dir_all(&tmp);
    (median(first), median(second))
}

/// The cache: a second `hydrofit fit` of an unchanged batch against the first.
fn cache_figures(example: &Path, big: &Path) {
    for (name, b) in [("example (120 runs)", example), ("1,200-run batch", big)] {
        let (first, second) = fit_twice(b);
        println!(
            "hydrofit fit of the {name}: first {:.1} ms, second (cached) {:.1} ms, ratio {:.1}",
            first * 1e3,
            second * 1e3,
            first / second
        );
    }
}

/// The manoeuvring fit alone (against the single-axis file of `single`) on the 60 combined
/// runs of the campaign in `mdir` and on 600: those and the combined runs of nine more
/// realistic campaigns of other seeds (independent noise, the same truth), pooled.
fn manoeuvring_scaling(mdir: &Path, single: &hydrofit::batch::Batch) {
    let (file, _) = hydrofit::fit::fit_batch(single).unwrap();
    let small = hydrofit::batch::load(mdir).unwrap();
    let mut big = small.clone();
    for seed in 1..10u64 {
        let dir = std::env::temp_dir().join(format!("hydrofit-bench-manoeuvring-{seed}"));
        let _ = std::fs::remove_dir_all(&dir);
        let opts = hydrofit::synth::SynthOptions {
            manoeuvring: true,
            ..hydrofit::synth::SynthOptions::realistic(13 + 100 * seed)
        };
        hydrofit::synth::write_batch(&dir, &opts).unwrap();
        let other = hydrofit::batch::load(&dir).unwrap();
        big.samples.extend(
            other
                .samples
                .into_iter()
                .filter(|s| s.case.motion.is_combined())
                .map(|mut s| {
                    s.case.file = format!("seed{seed}/{}", s.case.file);
                    s
                }),
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
    let count = |b: &hydrofit::batch::Batch| {
        b.samples
            .iter()
            .filter(|s| s.case.motion.is_combined())
            .count()
    };
    assert_eq!((count(&small), count(&big)), (60, 600));
    let fit = |b: &hydrofit::batch::Batch| {
        let mut excluded = Vec::new();
        hydrofit::fit::manoeuvring::fit_manoeuvring(b, &file, &mut excluded).unwrap()
    };
    let t60 = seconds(10, || fit(&small));
    let t600 = seconds(3, || fit(&big));
    println!(
        "manoeuvring fit alone: 60 combined runs {:.1} ms, 600 combined runs {:.1} ms, ratio {:.2}",
        t60 * 1e3,
        t600 * 1e3,
        t600 / t60
    );
}
