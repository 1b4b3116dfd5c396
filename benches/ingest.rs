//! Ingest at the speed of the disk (plain harness, release build): `cargo bench --bench
//! ingest`. Writes a batch of four transient report files of 10^6 rows each (iteration and
//! six force and moment columns at 17 significant digits, as Fluent's `%.16g` writes them,
//! 155 MB each, 620 MB in all), then times `hydrofit --no-cache ingest` of it as a user runs
//! it, with its peak resident memory (`/usr/bin/time -f %M`), the median of three: MB/s over
//! the files' bytes and the peak in MB. Then the same with the cache on, first and second
//! read.

use std::io::Write;
use std::path::Path;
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
    let dir = std::env::temp_dir().join("hydrofit-bench-ingest");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("runs")).unwrap();
    let mut cases = String::from("file,rudder_deg,axis,direction,speed_mps\n");
    let mut bytes = 0;
    for k in 0..RUNS {
        let name = format!("runs/r0_xpos_{k}.out");
        bytes += write_run(&dir.join(&name), k as u64 + 1);
        cases.push_str(&format!("{name},0,x,+,{}\n", 0.3 * (k + 1) as f64));
    }
    std::fs::write(dir.join("cases.csv"), cases).unwrap();
    std::fs::write(dir.join("batch.toml"), "[grid]\nallow_partial = true\n").unwrap();
    let mb = bytes as f64 / 1e6;
    let out = dir.join("samples.csv");
    let cache = dir.join("cache");
    let fresh = median(
        (0..3)
            .map(|_| measure(&[&"--no-cache", &"ingest", &dir, &"-o", &out]))
            .collect(),
    );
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
}
