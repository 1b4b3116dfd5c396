//! One integration-test harness (one binary to link): readers, batch loading, CLI, properties.

mod architecture;
mod bad_inputs;
mod batch;
mod cache;
mod captive;
mod cli;
mod commit;
mod diff;
mod export;
mod fit;
mod manoeuvring;
mod mesh;
mod mesh_cli;
mod openfoam;
mod outputs;
mod props;
mod readers;
mod refit;
mod robust;
mod rudder;
mod rudder_prediction;
mod rudder_study;
mod steps;
mod tables;
mod validate;
mod validate_truth;

use std::path::{Path, PathBuf};

/// Write `text` to `dir/name`, creating folders.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::fs::write(&p, text).unwrap();
    p
}

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A batch folder holding the example batch's runs at one rudder angle and CFD axis, with
/// the example's `batch.toml` followed by `extra_toml`.
pub fn example_subset(rudder: &str, axis: &str, extra_toml: &str) -> tempfile::TempDir {
    example_rows(
        |rudder_deg, a| rudder_deg == rudder && a == axis,
        extra_toml,
    )
}

/// A batch folder holding the example batch's runs whose manifest rudder angle and CFD axis
/// (as written) pass `keep`, with the example's `batch.toml` followed by `extra_toml`.
pub fn example_rows(keep: impl Fn(&str, &str) -> bool, extra_toml: &str) -> tempfile::TempDir {
    let src = root().join("cfd_results/example");
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("runs")).unwrap();
    let mut cases = String::from("file,rudder_deg,axis,direction,speed_mps\n");
    for line in std::fs::read_to_string(src.join("cases.csv"))
        .unwrap()
        .lines()
        .skip(1)
    {
        let f: Vec<&str> = line.split(',').collect();
        if keep(f[1], f[2]) {
            cases.push_str(line);
            cases.push('\n');
            std::fs::copy(src.join(f[0]), dir.path().join(f[0])).unwrap();
            // Its continuation files (`name_2.out`, `name_1_1.out`: Fluent's restarts).
            let (stem, ext) = f[0].rsplit_once('.').unwrap_or((f[0], ""));
            for e in std::fs::read_dir(src.join("runs")).unwrap() {
                let name = format!("runs/{}", e.unwrap().file_name().to_string_lossy());
                let suffix = name
                    .strip_prefix(stem)
                    .and_then(|r| r.strip_suffix(&format!(".{ext}")))
                    .and_then(|r| r.strip_prefix('_'));
                let numbered = |r: &str| r.split('_').all(|t| t.parse::<u64>().is_ok());
                if suffix.is_some_and(numbered) {
                    std::fs::copy(src.join(&name), dir.path().join(&name)).unwrap();
                }
            }
        }
    }
    write(dir.path(), "cases.csv", &cases);
    let toml = std::fs::read_to_string(src.join("batch.toml")).unwrap();
    write(dir.path(), "batch.toml", &format!("{toml}\n{extra_toml}"));
    dir
}

/// Ordinary least squares of `y = L nu + Q nu |nu|` by the normal equations, worked out
/// here: `[L, Q]` and their standard errors with `n - 2` degrees of freedom.
pub fn ols_by_hand(nu: &[f64], y: &[f64]) -> ([f64; 2], [f64; 2]) {
    let (mut a, mut b, mut c, mut p, mut q) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (&v, &t) in nu.iter().zip(y) {
        let (x1, x2) = (v, v * v.abs());
        a += x1 * x1;
        b += x1 * x2;
        c += x2 * x2;
        p += x1 * t;
        q += x2 * t;
    }
    let det = a * c - b * b;
    let beta = [(c * p - b * q) / det, (a * q - b * p) / det];
    let rss: f64 = nu
        .iter()
        .zip(y)
        .map(|(&v, &t)| {
            let r = t - beta[0] * v - beta[1] * v * v.abs();
            r * r
        })
        .sum();
    let s2 = rss / (nu.len() as f64 - 2.0);
    (beta, [(s2 * c / det).sqrt(), (s2 * a / det).sqrt()])
}
