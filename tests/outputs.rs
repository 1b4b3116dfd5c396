//! Outputs never touch inputs, and a failing command leaves nothing: each case runs the
//! command line in a folder of real inputs, expects exit code 2 with an error naming the
//! file and what was expected, and finds every file of the folder as it was (contents
//! compared byte for byte) and no new file.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Every file below `dir` with its bytes.
pub(crate) fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            let t = std::fs::symlink_metadata(&p).unwrap().file_type();
            if t.is_dir() {
                // The cache is not an output: a failed command may leave entries there, each
                // whole and checked before use (tests/cache.rs).
                if p.file_name().is_some_and(|n| n == ".hydrofit-cache") {
                    continue;
                }
                stack.push(p);
            } else {
                let bytes = if t.is_file() {
                    std::fs::read(&p).unwrap()
                } else {
                    b"<special>".to_vec()
                };
                out.insert(p.strip_prefix(dir).unwrap().to_path_buf(), bytes);
            }
        }
    }
    out
}

/// A folder with a batch (`b/`, rudder 0 surge runs of the example), a scenario whose
/// coefficient file is beside it, a hull, an STL mesh and a CAD table.
pub(crate) fn inputs() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let sub = crate::example_subset("0", "x", "[grid]\nallow_partial = true\n");
    let copy = |from: &Path, to: &Path| {
        std::fs::create_dir_all(to.parent().unwrap()).unwrap();
        std::fs::copy(from, to).unwrap();
    };
    for (rel, _) in snapshot(sub.path()) {
        copy(&sub.path().join(&rel), &dir.path().join("b").join(&rel));
    }
    let root = crate::root();
    copy(
        &root.join("coefficients/example.json"),
        &dir.path().join("example.json"),
    );
    let scenario = std::fs::read_to_string(root.join("hydrosim/scenarios/float-level.toml"))
        .unwrap()
        .replace("../../coefficients/example.json", "example.json")
        .replace("duration_s = 300.0", "duration_s = 2.0");
    crate::write(dir.path(), "s.toml", &scenario);
    crate::write(
        dir.path(),
        "h.toml",
        "name = \"h\"\n[[piece]]\nkind = \"cylinder\"\nx0 = -0.6\nx1 = 0.6\nr = 0.06875\n",
    );
    copy(
        &root.join("coefficients/hull-report-cylinder.stl"),
        &dir.path().join("m.stl"),
    );
    copy(
        &root.join("tests/fixtures/cad-closed-form.csv"),
        &dir.path().join("c.csv"),
    );
    dir
}

/// Run `hydrofit args` in `dir` (paths relative to it).
fn run(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hydrofit"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn an_output_that_is_an_input_or_not_a_regular_file_is_refused_and_nothing_changes() {
    let overwrite = "overwrite an input of the same command";
    let cases: [(&[&str], &str, &str); 12] = [
        (
            &["ingest", "b", "-o", "b/cases.csv"],
            "b/cases.csv",
            overwrite,
        ),
        (
            &["fit", "b", "-o", "b/batch.toml"],
            "b/batch.toml",
            overwrite,
        ),
        (&["fit", "b", "-o", "b/cases.csv"], "b/cases.csv", overwrite),
        (&["simulate", "s.toml", "-o", "s.toml"], "s.toml", overwrite),
        (
            &["simulate", "s.toml", "-o", "example.json"],
            "example.json",
            overwrite,
        ),
        (
            &["buoyancy", "--stl", "m.stl", "-o", "m.stl"],
            "m.stl",
            overwrite,
        ),
        (
            &["buoyancy", "--hull", "h.toml", "-o", "h.toml"],
            "h.toml",
            overwrite,
        ),
        (
            &["added-mass", "--hull", "h.toml", "-o", "h.toml"],
            "h.toml",
            overwrite,
        ),
        (
            &["crosscheck", "--cad", "c.csv", "-o", "c.csv"],
            "c.csv",
            overwrite,
        ),
        (
            &["ingest", "b", "-o", "link.csv"],
            "link.csv",
            "found a symbolic link",
        ),
        (&["ingest", "b", "-o", "b"], "b", "found a folder"),
        (&["synth", "b"], "b", "pass --force"),
    ];
    for (args, named, expected) in cases {
        let dir = inputs();
        std::os::unix::fs::symlink(dir.path().join("b/cases.csv"), dir.path().join("link.csv"))
            .unwrap();
        let before = snapshot(dir.path());
        let o = run(dir.path(), args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(named) && err.contains(expected),
            "{args:?}: {err}"
        );
        let after = snapshot(dir.path());
        assert!(before == after, "{args:?} changed the folder: {err}");
    }
}

/// A run's report file, read on one of the ingest's worker threads, is an input of the
/// command like any other: an output over it is refused, whether the run is parsed or served
/// from the cache (whose key hashes it), and nothing changes.
#[test]
fn an_output_over_a_run_file_read_on_a_worker_thread_is_refused() {
    let dir = inputs();
    let cache = tempfile::tempdir().unwrap();
    let cache_dir = cache.path().to_str().unwrap();
    let warm = cache.path().join("warm.csv");
    let o = run(
        dir.path(),
        &[
            "--cache-dir",
            cache_dir,
            "ingest",
            "b",
            "-o",
            warm.to_str().unwrap(),
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut runs: Vec<PathBuf> = std::fs::read_dir(dir.path().join("b/runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    runs.sort();
    let target = format!("b/runs/{}", runs[0].file_name().unwrap().to_str().unwrap());
    for cached in [false, true] {
        let mut args = if cached {
            vec!["--cache-dir", cache_dir]
        } else {
            vec!["--no-cache"]
        };
        args.extend(["ingest", "b", "-o", target.as_str()]);
        let before = snapshot(dir.path());
        let o = run(dir.path(), &args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("overwrite an input"), "{args:?}: {err}");
        assert!(
            before == snapshot(dir.path()),
            "{args:?} changed the folder"
        );
    }
}

#[test]
fn a_fifo_is_not_replaced_by_a_regular_file() {
    let dir = inputs();
    let fifo = dir.path().join("pipe.csv");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available here");
        return;
    }
    let before = snapshot(dir.path());
    let o = run(dir.path(), &["ingest", "b", "-o", "pipe.csv"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("special file"), "{err}");
    assert!(before == snapshot(dir.path()));
}

#[test]
fn a_fit_whose_plots_cannot_be_written_leaves_no_coefficient_file_and_no_report() {
    // `--plots` names a regular file, so no plot folder can be made: the command fails
    // after the coefficient file and the report were ready, and neither appears; a previous
    // coefficient file at the output path stays as it was.
    let dir = inputs();
    crate::write(dir.path(), "not-a-folder", "x");
    crate::write(dir.path(), "out/coefficients.json", "previous");
    let before = snapshot(dir.path());
    let o = run(
        dir.path(),
        &[
            "fit",
            "b",
            "-o",
            "out/coefficients.json",
            "--plots",
            "not-a-folder/p",
        ],
    );
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        before == snapshot(dir.path()),
        "the failed fit left or changed files"
    );
    // The same fit with a writable plot folder writes all of it.
    let o = run(
        dir.path(),
        &[
            "fit",
            "b",
            "-o",
            "out/coefficients.json",
            "--plots",
            "plots",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        std::fs::read_to_string(dir.path().join("out/coefficients.json"))
            .unwrap()
            .contains("hydrofit.coefficients")
    );
    assert!(dir.path().join("out/coefficients-fit-report.md").exists());
    assert!(dir.path().join("plots").read_dir().unwrap().count() > 5);
}

#[test]
fn a_name_cannot_put_a_default_output_outside_the_reports_folder() {
    // A hull named "a/../../../../escape-hydrofit-test" tabulated with the default output
    // path: taken as a path, `reports/tables/buoyancy-<name>.json` would land beside the
    // test's folder. Sanitised, every new file is a plain `buoyancy-*` file directly in
    // reports/tables/, and nothing appears outside the folder.
    let dir = inputs();
    crate::write(
        dir.path(),
        "evil.toml",
        "name = \"a/../../../../escape-hydrofit-test\"\n[[piece]]\nkind = \"cylinder\"\nx0 = -0.6\nx1 = 0.6\nr = 0.06875\n",
    );
    let outside = ["json", "csv"].map(|x| {
        let p = dir
            .path()
            .parent()
            .unwrap()
            .join(format!("escape-hydrofit-test.{x}"));
        let _ = std::fs::remove_file(&p);
        p
    });
    let before = snapshot(dir.path());
    let o = run(dir.path(), &["buoyancy", "--hull", "evil.toml"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let escaped = outside.iter().any(|p| p.exists());
    outside.iter().for_each(|p| {
        let _ = std::fs::remove_file(p);
    });
    assert!(!escaped, "the default output left the folder");
    let after = snapshot(dir.path());
    let new: Vec<&PathBuf> = after.keys().filter(|k| !before.contains_key(*k)).collect();
    assert!(new
        .iter()
        .any(|p| p.extension().is_some_and(|x| x == "json")));
    for p in new {
        assert_eq!(
            p.parent(),
            Some(Path::new("reports/tables")),
            "{}",
            p.display()
        );
        let name = p.file_name().unwrap().to_string_lossy();
        assert!(name.starts_with("buoyancy-"), "{name}");
    }
}

#[test]
fn a_killed_runs_temporaries_are_removed_by_the_next_run() {
    // A temporary of a process that no longer exists (pid 2^22 + 1 is beyond the kernel's
    // default maximum) beside a fresh output is removed when the next command writes there.
    let dir = inputs();
    let stale = dir.path().join("out/.samples.csv.tmp-4194305");
    crate::write(dir.path(), "out/.samples.csv.tmp-4194305", "half");
    let o = run(dir.path(), &["ingest", "b", "-o", "out/samples.csv"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!stale.exists());
    assert!(dir.path().join("out/samples.csv").exists());
}

#[test]
fn run_with_a_bad_scenario_stops_before_writing_anything() {
    // A scenario folder with one good scenario and one whose event has no value: `run`
    // refuses it, naming the file and the line, before the first step writes a file.
    let dir = inputs();
    let root = crate::root();
    let good = std::fs::read_to_string(root.join("hydrosim/scenarios/float-level.toml"))
        .unwrap()
        .replace("../../coefficients/example.json", "../example.json");
    crate::write(dir.path(), "sc/a.toml", &good);
    crate::write(
        dir.path(),
        "sc/z.toml",
        "name = \"z\"\nduration_s = 5.0\n[[event]]\nt_s = 1.0\naction = \"heading\"\n",
    );
    let before = snapshot(dir.path());
    let o = run(
        dir.path(),
        &["run", "--batch", "b", "--reports", "r", "--scenarios", "sc"],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("z.toml") && err.contains("needs a value"),
        "{err}"
    );
    assert!(
        before == snapshot(dir.path()),
        "run wrote files before refusing"
    );
}

#[test]
fn absurd_values_and_readers_that_would_guess_are_refused_with_the_place() {
    // Each case edits one input of the folder (or passes one option), runs the command, and
    // expects exit 2, the message, and no new or changed file besides the edit itself.
    let frp = "Forces - Direction Vector (1 0 0)\n   Forces [lbf]\nZone  Pressure Viscous Total\nhull 1 2 3\n-----\nNet 1 2 3\n";
    let cases: [(&str, &str, &[&str], &str); 11] = [
        (
            "cases.csv",
            "0,x,+,0.3\n=>1e300,x,+,0.3",
            &["ingest", "b", "-o", "s.csv"],
            "rudder_deg must be within +-90",
        ),
        (
            "cases.csv",
            "0,x,+,0.3\n=>0,x,+,1e300",
            &["ingest", "b", "-o", "s.csv"],
            "speed_mps must be at most 50",
        ),
        (
            "batch.toml",
            "density_kg_m3 = 1e300\n",
            &["ingest", "b", "-o", "s.csv"],
            "density_kg_m3 must be a water density",
        ),
        (
            "batch.toml",
            "[added_mass]\npanels = 100000000\n",
            &["fit", "b", "-o", "c.json"],
            "added_mass.panels must be 16 to 4000",
        ),
        (
            "",
            "",
            &["equilibrium", "--mass", "nan"],
            "expected a finite number",
        ),
        ("", "", &["equilibrium", "--mass=-5"], "above 0"),
        (
            "",
            "",
            &["equilibrium", "--density", "1e300"],
            "water density",
        ),
        (
            "",
            "",
            &["added-mass", "--density", "nan", "-o", "a.json"],
            "expected a finite number",
        ),
        (
            "",
            "",
            &[
                "crosscheck",
                "--cad",
                "c.csv",
                "--tol-volume",
                "nan",
                "-o",
                "x.csv",
            ],
            "expected a finite number",
        ),
        (
            "frp",
            frp,
            &["ingest", "b", "-o", "s.csv"],
            "Forces in 'lbf': expected N",
        ),
        (
            "stl",
            "",
            &["buoyancy", "--stl", "m.stl", "-o", "t.json"],
            "header says",
        ),
    ];
    for (file, edit, args, expected) in cases {
        let dir = inputs();
        match file {
            "cases.csv" => {
                // "A=>B": replace the row ending "A" with the row "B" (same file column).
                let (from, to) = edit.split_once("=>").unwrap();
                let p = dir.path().join("b/cases.csv");
                let text = std::fs::read_to_string(&p).unwrap();
                let line = text.lines().find(|l| l.ends_with(from.trim())).unwrap();
                let name = line.split(',').next().unwrap();
                let new = text.replacen(line, &format!("{name},{to}"), 1);
                std::fs::write(&p, new).unwrap();
            }
            "batch.toml" => {
                // The example's own density line replaced, or a table added at the end.
                let p = dir.path().join("b/batch.toml");
                let text = std::fs::read_to_string(&p).unwrap();
                let new = if edit.starts_with("density") {
                    text.replace("density_kg_m3 = 1025.0\n", edit)
                } else {
                    format!("{text}\n{edit}")
                };
                assert_ne!(new, text);
                std::fs::write(&p, new).unwrap();
            }
            "frp" => {
                let p = dir.path().join("b/cases.csv");
                let text = std::fs::read_to_string(&p).unwrap();
                let first = text
                    .lines()
                    .nth(1)
                    .unwrap()
                    .split(',')
                    .next()
                    .unwrap()
                    .to_string();
                std::fs::write(dir.path().join("b").join(&first), edit).unwrap();
            }
            "stl" => {
                // A binary STL cut short: its count says more facets than it holds.
                let p = dir.path().join("m.stl");
                let bytes = std::fs::read(&p).unwrap();
                std::fs::write(&p, &bytes[..bytes.len() - 50]).unwrap();
            }
            _ => {}
        }
        let before = snapshot(dir.path());
        let o = run(dir.path(), args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(
            before == snapshot(dir.path()),
            "{args:?} left or changed files"
        );
    }
}

#[test]
fn jobs_beyond_their_caps_are_refused_with_the_estimate_and_the_setting_to_change() {
    let dir = inputs();
    let scenario = std::fs::read_to_string(dir.path().join("s.toml")).unwrap();
    let cases = [
        (
            scenario.replace("output_rate_hz = 10.0", "output_rate_hz = 1e7"),
            "output rows",
        ),
        (
            scenario.replace("duration_s = 2.0", "duration_s = 1e12"),
            "lower output_rate_hz or duration_s",
        ),
        (
            scenario.replace("step_s = 0.005", "step_s = 1e-8"),
            "raise step_s",
        ),
        (
            scenario.replace(
                "integrator = \"rk4\"",
                "integrator = \"dp45\"\ntolerance = [0.0, 0.0]",
            ),
            "relative tolerance must be at least",
        ),
    ];
    for (text, expected) in cases {
        assert_ne!(text, scenario, "{expected}: the edit did not apply");
        crate::write(dir.path(), "cap.toml", &text);
        let before = snapshot(dir.path());
        let o = run(dir.path(), &["simulate", "cap.toml", "-o", "t.csv"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{expected}: {err}");
        assert!(err.contains("cap.toml") && err.contains(expected), "{err}");
        assert!(before == snapshot(dir.path()));
    }
    // A heel axis of a thousandth of a degree over a full turn: 360,001 heels.
    let o = run(
        dir.path(),
        &[
            "buoyancy",
            "--stl",
            "m.stl",
            "--heel-deg",
            "-180",
            "180",
            "0.001",
            "-o",
            "t.json",
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("poses, beyond the cap") && err.contains("--heel-deg"),
        "{err}"
    );
    // The report's cylinder exported in millimetres: refused with the hint.
    let mm: Vec<[[f64; 3]; 3]> =
        hydrofit::tables::stl::mesh_hull(&hydrosim::hull::Hull::default(), 64, 4)
            .iter()
            .map(|t| t.map(|p| p.map(|c| 1000.0 * c)))
            .collect();
    hydrofit::tables::stl::write_binary(&mm, &dir.path().join("mm.stl"), "mm").unwrap();
    let o = run(dir.path(), &["buoyancy", "--stl", "mm.stl", "-o", "t.json"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("millimetres?"), "{err}");
    assert!(!dir.path().join("t.json").exists());
}
