//! Ingest at the speed of the disk (plain harness, release build): `cargo bench --bench
//! ingest`. Two batches, each timed as `hydrofit --no-cache ingest` as a user runs it, with
//! its peak resident memory (`/usr/bin/time -f %M`), the median of three: MB/s over the
//! files' bytes and the peak in MB.
//!
//! - Decaying oscillations: four report files of 10^6 rows each (iteration and six force and
//!   moment columns at 17 significant digits, as Fluent's `%.16g` writes them, 155 MB each,
//!   620 MB in all); then the same with the cache on, first and second read.
//! - Realistic: six report files of 10^6 rows of a converged value with noise printed as
//!   `%.9g` (about 90 MB each), one of them with a level change at 60 % of its run.
//! - The same six runs as OpenFOAM.org `forces.dat` files (the same values split 90 % /
//!   10 % into pressure and viscous vectors in parentheses, time in seconds): the seconds per
//!   run of the two solvers' batches, and their ratio.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

const ROWS: usize = 1_000_000;
const RUNS: usize = 4;

/// One report file of `ROWS` rows: a decaying oscillation about a mean per column.
fn write_run(path: &Path, seed: u64) -> u64 {
    let mut w = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(path).unwrap());
    writeln!(w, "\"force-mom-rfile\"").unwrap();
    writeln!(w, "\"Iteration\" \"force-x etc..\"").unwrap();
    writeln!(
        w,
        "(\"Iteration\" \"force-x\" \"force-y\" \"force-z\" \"moment-x\" \"moment-y\" \"moment-z\")"
    )
    .unwrap();
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut noise = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let means = [2.9, 0.14, 0.21, 0.28, 0.22, 0.13];
    for i in 1..=ROWS {
        let t = i as f64;
        write!(w, "{i}").unwrap();
        for (c, m) in means.iter().enumerate() {
            let v = m * (1.0 + 0.05 * (-t / 2e4).exp() * (t / (30.0 + c as f64)).sin())
                + 1e-4 * noise();
            write!(w, " {v:.16e}").unwrap();
        }
        writeln!(w).unwrap();
    }
    w.flush().unwrap();
    std::fs::metadata(path).unwrap().len()
}

/// `v` as C's `%.9g` prints it: nine significant digits, trailing zeros dropped, an
/// exponent only for very small or large values.
fn g9(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let e = v.abs().log10().floor() as i32;
    if !(-4..9).contains(&e) {
        return format!("{v:.8e}");
    }
    let s = format!("{v:.*}", (8 - e).max(0) as usize);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// One realistic report file of `ROWS` rows: each column a converged value with noise of
/// 2e-4 of it, `%.9g`; with `step`, the values 5 % lower before row `0.6 ROWS`.
fn write_realistic(path: &Path, seed: u64, step: bool) -> u64 {
    write_realistic_as(path, seed, step, Solver::Fluent)
}

/// Which solver's layout a realistic run is written in.
#[derive(Clone, Copy, PartialEq)]
enum Solver {
    Fluent,
    OpenFoam,
}

/// [`write_realistic`] in the layout of `solver`.
fn write_realistic_as(path: &Path, seed: u64, step: bool, solver: Solver) -> u64 {
    let mut w = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(path).unwrap());
    if solver == Solver::Fluent {
        writeln!(w, "\"force-mom-rfile\"").unwrap();
        writeln!(w, "\"Iteration\" \"force-x etc..\"").unwrap();
        writeln!(
            w,
            "(\"Iteration\" \"force-x\" \"force-y\" \"force-z\" \"moment-x\" \"moment-y\" \"moment-z\")"
        )
        .unwrap();
    } else {
        writeln!(w, "# Forces\n# CofR        : (0.000000e+00 0.000000e+00 0.000000e+00)\n# Time        forces(pressure viscous)\tmoments(pressure viscous)").unwrap();
    }
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut noise = || {
        // The sum of four uniforms: near enough to a normal of sd 0.577.
        let mut t = 0.0;
        for _ in 0..4 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            t += (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        }
        t
    };
    let means: [f64; 6] = [-3.1, 0.21, 0.43, 0.052, -0.31, 0.024];
    let at = ROWS * 3 / 5;
    for i in 1..=ROWS {
        let v = means.map(|m| {
            let level = if step && i < at { 0.95 * m } else { m };
            level + 3.5e-4 * m.abs() * noise()
        });
        if solver == Solver::Fluent {
            write!(w, "{i}").unwrap();
            for x in v {
                write!(w, " {}", g9(x)).unwrap();
            }
        } else {
            let (p, q) = (v.map(|x| 0.9 * x), v.map(|x| 0.1 * x));
            write!(w, "{}\t", g9(i as f64 * 1e-3)).unwrap();
            for k in [0, 3] {
                write!(
                    w,
                    "(({} {} {}) ({} {} {})){}",
                    g9(p[k]),
                    g9(p[k + 1]),
                    g9(p[k + 2]),
                    g9(q[k]),
                    g9(q[k + 1]),
                    g9(q[k + 2]),
                    if k == 0 { " " } else { "" }
                )
                .unwrap();
            }
        }
        writeln!(w).unwrap();
    }
    w.flush().unwrap();
    std::fs::metadata(path).unwrap().len()
}

/// Write the files just made to disk before timing, so that their write-back does not
/// compete with the command measured.
fn settle() {
    let _ = std::process::Command::new("sync").status();
}

/// Seconds and peak resident MB of one `hydrofit` command.
fn measure(args: &[&dyn AsRef<std::ffi::OsStr>]) -> (f64, f64) {
    let t = Instant::now();
    let mut c = std::process::Command::new("/usr/bin/time");
    c.arg("-f")
        .arg("%M")
        .arg(env!("CARGO_BIN_EXE_hydrofit"))
        .arg("--quiet");
    for a in args {
        c.arg(a);
    }
    let o = c.output().unwrap();
    let secs = t.elapsed().as_secs_f64();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let kb: f64 = err.trim().lines().last().unwrap().trim().parse().unwrap();
    (secs, kb / 1024.0)
}

fn median(mut v: Vec<(f64, f64)>) -> (f64, f64) {
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v[v.len() / 2]
}

fn main() {
    if !Path::new("/usr/bin/time").exists() {
        println!("ingest bench skipped: /usr/bin/time is not installed");
        return;
    }
    let (dir, mb) = batch("hydrofit-bench-ingest", RUNS, |p, k| {
        write_run(p, k as u64 + 1)
    });
    let out = dir.join("samples.csv");
    let cache = dir.join("cache");
    let fresh = fresh(&dir, &out);
    println!(
        "ingest of {RUNS} report files, {mb:.0} MB, no cache: {:.2} s, {:.0} MB/s, peak {:.0} MB",
        fresh.0,
        mb / fresh.0,
        fresh.1
    );
    let first = measure(&[&"--cache-dir", &cache, &"ingest", &dir, &"-o", &out]);
    let second = measure(&[&"--cache-dir", &cache, &"ingest", &dir, &"-o", &out]);
    println!(
        "with the cache: first {:.2} s ({:.0} MB/s, peak {:.0} MB), second {:.2} s ({:.0} MB/s, peak {:.0} MB)",
        first.0,
        mb / first.0,
        first.1,
        second.0,
        mb / second.0,
        second.1
    );
    if std::env::var_os("HYDROFIT_BENCH_KEEP").is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
    realistic();
}

/// A batch folder `name` under the temporary folder of `runs` report files written by
/// `write(path, k)` (which returns the file's bytes), flushed to disk; its size in MB.
fn batch(name: &str, runs: usize, write: impl Fn(&Path, usize) -> u64) -> (PathBuf, f64) {
    batch_named(name, runs, "out", write)
}

/// [`batch`] with run files ending in `ext`.
fn batch_named(
    name: &str,
    runs: usize,
    ext: &str,
    write: impl Fn(&Path, usize) -> u64,
) -> (PathBuf, f64) {
    let dir = std::env::temp_dir().join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("runs")).unwrap();
    let mut cases = String::from("file,rudder_deg,axis,direction,speed_mps\n");
    let mut bytes = 0;
    for k in 0..runs {
        let name = format!("runs/r0_xpos_{k}.{ext}");
        bytes += write(&dir.join(&name), k);
        cases.push_str(&format!("{name},0,x,+,{}\n", 0.3 * (k + 1) as f64));
    }
    std::fs::write(dir.join("cases.csv"), cases).unwrap();
    std::fs::write(dir.join("batch.toml"), "[grid]\nallow_partial = true\n").unwrap();
    settle();
    (dir, bytes as f64 / 1e6)
}

/// The median seconds and peak MB of three `--no-cache ingest` runs of `dir`.
fn fresh(dir: &Path, out: &Path) -> (f64, f64) {
    median(
        (0..3)
            .map(|_| measure(&[&"--no-cache", &"ingest", &dir, &"-o", &out]))
            .collect(),
    )
}

/// The realistic batch: six runs of a converged value with noise, one with a step.
fn realistic() {
    let (dir, mb) = batch("hydrofit-bench-ingest-realistic", 6, |p, k| {
        write_realistic(p, k as u64 + 11, k == 2)
    });
    let out = dir.join("samples.csv");
    let fresh = fresh(&dir, &out);
    println!(
        "ingest of 6 realistic report files (%.9g, one with a step), {mb:.0} MB, no cache: {:.2} s, {:.0} MB/s, peak {:.0} MB",
        fresh.0,
        mb / fresh.0,
        fresh.1
    );
    if std::env::var_os("HYDROFIT_BENCH_KEEP").is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
    let (dir, of_mb) = batch_named("hydrofit-bench-ingest-openfoam", 6, "dat", |p, k| {
        write_realistic_as(p, k as u64 + 11, k == 2, Solver::OpenFoam)
    });
    let of = self::fresh(&dir, &dir.join("samples.csv"));
    println!(
        "ingest of the same 6 runs as OpenFOAM forces.dat files, {of_mb:.0} MB, no cache: {:.2} s, {:.0} MB/s, peak {:.0} MB; OpenFOAM / Fluent time {:.2}",
        of.0,
        of_mb / of.0,
        of.1,
        of.0 / fresh.0
    );
    if std::env::var_os("HYDROFIT_BENCH_KEEP").is_none() {
        let _ = std::fs::remove_dir_all(&dir);
    }
}
