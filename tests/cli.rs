//! The command line end to end: exit codes, no partial output, reproducible example batch.

use crate::{root, write};
use std::process::Command;

fn hydrofit() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hydrofit"))
}

#[test]
fn ingest_writes_the_table_and_prints_the_summary() {
    let out = tempfile::tempdir().unwrap();
    let csv = out.path().join("samples.csv");
    let o = hydrofit()
        .args([
            "ingest",
            root().join("cfd_results/example").to_str().unwrap(),
            "-o",
        ])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("120 runs read"), "{stdout}");
    assert!(stdout.contains("1 not converged"), "{stdout}");
    assert!(stdout.contains("n_eff"), "the per-run table: {stdout}");
    let df = hydrofit::batch::table::read_samples(&csv).unwrap();
    assert_eq!(df.height(), 120);
    for c in [
        "file",
        "u",
        "v",
        "w",
        "X",
        "Y",
        "Z",
        "K",
        "M",
        "N",
        "status",
        "sha256",
        "fx_std",
        "u_X",
        "u_N",
        "fx_start",
        "fx_n_eff",
        "fx_trend_t",
    ] {
        assert!(df.column(c).is_ok(), "missing column {c}");
    }
}

#[test]
fn bad_input_exits_non_zero_names_the_place_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "runs/a.out",
        "\"r\"\n\"Iteration\" \"fx\"\n(\"Iteration\" \"fx\")\n1 2\n",
    );
    write(dir.path(), "cases.csv", "file,rudder_deg,axis,direction,speed_mps\nruns/a.out,0,x,+,0.3\nruns/a.out,0,x,sideways,0.3\n");
    let csv = dir.path().join("out/samples.csv");
    let o = hydrofit()
        .arg("ingest")
        .arg(dir.path())
        .arg("-o")
        .arg(&csv)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("cases.csv:3: direction must be + or -, found 'sideways'"),
        "{err}"
    );
    assert!(!csv.exists());
    assert!(!dir.path().join("out").exists());
}

#[test]
fn synth_reproduces_the_committed_example_batch_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let o = hydrofit().arg("synth").arg(dir.path()).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let example = root().join("cfd_results/example");
    let mut n = 0;
    for entry in walk(dir.path()) {
        let rel = entry.strip_prefix(dir.path()).unwrap();
        let committed = std::fs::read(example.join(rel))
            .unwrap_or_else(|_| panic!("{} not committed", rel.display()));
        assert!(
            committed == std::fs::read(&entry).unwrap(),
            "{} differs",
            rel.display()
        );
        n += 1;
    }
    assert!(n > 120, "{n} files");
    // That was a regression (golden-file) check. The independent expectation: the batch is
    // the report's grid, written out here: rudder 0, -5, -7.5, -10 degrees, inflow along x,
    // y and z both ways, at 0.3 to 1.5 m/s: 120 runs, each once.
    let cases = std::fs::read_to_string(example.join("cases.csv")).unwrap();
    let mut rows: Vec<String> = cases
        .lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).collect::<Vec<_>>().join(","))
        .collect();
    rows.sort();
    let mut grid = Vec::new();
    for r in ["0", "-5", "-7.5", "-10"] {
        for a in ["x", "y", "z"] {
            for d in ["+", "-"] {
                for v in ["0.3", "0.6", "0.9", "1.2", "1.5"] {
                    grid.push(format!("{r},{a},{d},{v}"));
                }
            }
        }
    }
    grid.sort();
    assert_eq!(rows, grid);
    // --noise-scale multiplies the noise in the ground truth; a bad factor writes nothing.
    let four = dir.path().join("four");
    let o = hydrofit()
        .args(["synth", "--noise-scale", "4"])
        .arg(&four)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t: hydrofit::synth::Truth =
        serde_json::from_str(&std::fs::read_to_string(four.join("ground_truth.json")).unwrap())
            .unwrap();
    let d = hydrofit::synth::SynthOptions::default();
    assert_eq!(t.options.noise_rel, 4.0 * d.noise_rel);
    assert_eq!(t.options.noise_abs_moment, 4.0 * d.noise_abs_moment);
    let bad = dir.path().join("bad");
    let o = hydrofit()
        .args(["synth", "--noise-scale=-1"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--noise-scale"));
    assert!(!bad.exists());
}

#[test]
fn a_campaign_with_combined_runs_is_made_and_fitted_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let batch = dir.path().join("campaign");
    let o = hydrofit()
        .args(["synth", "--realistic", "--manoeuvring"])
        .arg(&batch)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("180 runs"));
    let coef = dir.path().join("campaign.json");
    let o = hydrofit()
        .arg("fit")
        .arg(&batch)
        .arg("-o")
        .arg(&coef)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        out.contains("manoeuvring: 5") && out.contains("horizontal (used): Y_uv -17."),
        "{out}"
    );
    let f = hydrosim::coefficients::CoefficientFile::read(&coef).unwrap();
    assert_eq!(f.version, 4);
    assert!(f.manoeuvring.is_some());
    let report = std::fs::read_to_string(dir.path().join("campaign-fit-report.md")).unwrap();
    assert!(report.contains("## Manoeuvring derivatives"));
    assert!(report.contains("| N | u v |"));
}

fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

#[test]
fn simulate_writes_the_trajectory_and_plot_and_reports_bad_scenarios() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("float.csv");
    let o = hydrofit()
        .arg("simulate")
        .arg(root().join("hydrosim/scenarios/float-level.toml"))
        .arg("-o")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    assert_eq!(&header[..4], &["t_s", "x_m", "y_m", "z_m"]);
    assert!(
        header.contains(&"pitch_deg")
            && header.contains(&"damping_N")
            && header.contains(&"buoyancy_n")
    );
    assert_eq!(text.lines().count(), 1 + 3001);
    for line in text.lines().skip(1).take(5) {
        assert_eq!(line.split(',').count(), header.len());
    }
    assert!(csv.with_extension("png").exists());
    let bad = write(
        dir.path(),
        "bad.toml",
        "name = \"x\"\nduration_s = 10\n\n[[event]]\nt_s = 1\naction = \"jump\"\n",
    );
    let o = hydrofit().arg("simulate").arg(&bad).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.toml:6:") && err.contains("jump"), "{err}");
}

#[test]
fn fit_on_a_partial_batch_with_allow_partial_says_what_is_missing() {
    let dir = crate::example_subset("-5", "x", "");
    let coef = dir.path().join("c.json");
    let run = |extra: &[&str]| {
        hydrofit()
            .arg("fit")
            .arg(dir.path())
            .arg("-o")
            .arg(&coef)
            .arg("--report-dir")
            .arg(dir.path().join("rep"))
            .args(extra)
            .output()
            .unwrap()
    };
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("110 of the 120 expected runs are missing"));
    assert!(!coef.exists());
    let o = run(&["--allow-partial"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("fit: 2 sets") && out.contains("missing: rudder -5 deg, axis v: no runs"),
        "{out}"
    );
    assert!(coef.exists() && dir.path().join("rep/fit-report.md").exists());
    // Without --report-dir the fit report goes beside the coefficient file, not into the
    // working directory's reports/, and the output says where everything went.
    let elsewhere = dir.path().join("elsewhere");
    let o = hydrofit()
        .current_dir(dir.path())
        .arg("fit")
        .arg(dir.path())
        .arg("-o")
        .arg(elsewhere.join("x.json"))
        .arg("--allow-partial")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(elsewhere.join("x.json").exists() && elsewhere.join("x-fit-report.md").exists());
    assert!(!dir.path().join("reports").exists());
    assert!(
        out.contains(&format!(
            "fit report: {}",
            elsewhere.join("x-fit-report.md").display()
        )),
        "{out}"
    );
    // A second fit into the same folder keeps the first one's report.
    let first = std::fs::read(elsewhere.join("x-fit-report.md")).unwrap();
    let o = hydrofit()
        .current_dir(dir.path())
        .arg("fit")
        .arg(dir.path())
        .arg("-o")
        .arg(elsewhere.join("y.json"))
        .arg("--allow-partial")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(elsewhere.join("y-fit-report.md").exists());
    assert_eq!(
        std::fs::read(elsewhere.join("x-fit-report.md")).unwrap(),
        first
    );
}

#[test]
fn added_mass_prints_both_panel_counts_and_writes_the_file_entry() {
    let out = tempfile::tempdir().unwrap();
    let json = out.path().join("am.json");
    let o = hydrofit()
        .args(["added-mass", "--panels", "100", "-o"])
        .arg(&json)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("| 100 panels | 50 panels |"), "{stdout}");
    let am: hydrosim::coefficients::AddedMass =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(am.convergence.unwrap().coarse_panels, 50);
    // Too few panels is an argument error (exit 2) that says what was expected, and no file.
    let bad = out.path().join("bad.json");
    let o = hydrofit()
        .args(["added-mass", "--panels", "5", "-o"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("from 16 to 4000"));
    assert!(!bad.exists());
}

#[test]
fn manoeuvres_write_their_numbers_the_stability_verdict_and_a_plot_per_run() {
    let dir = tempfile::tempdir().unwrap();
    let o = hydrofit()
        .current_dir(root())
        .args(["manoeuvres", "-o"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(dir.path().join("manoeuvres.md")).unwrap();
    for want in [
        "C = Y_v N_r' - N_v Y_r'",
        "| -10 | 1.268 |",
        "| 10/10 |",
        "## Pull-out",
        "| 90 |",
    ] {
        assert!(md.contains(want), "missing {want:?} in\n{md}");
    }
    for name in [
        "turning-circle-m10",
        "zigzag-10-10",
        "pull-out-m10",
        "heading-change-90",
    ] {
        assert!(dir.path().join(format!("{name}.png")).exists(), "{name}");
        assert!(dir.path().join(format!("{name}.csv")).exists(), "{name}");
    }
}

#[test]
fn a_set_with_no_more_points_than_terms_is_flagged_unverifiable_everywhere() {
    // Rudder -5, axis x of the example, with the u+ set cut to two of its five speeds: the
    // two-term fit goes through both points exactly, and nothing can check it.
    let dir = crate::example_subset("-5", "x", "[grid]\nallow_partial = true\n");
    let cases = std::fs::read_to_string(dir.path().join("cases.csv")).unwrap();
    let mut kept = String::from("file,rudder_deg,axis,direction,speed_mps\n");
    let mut plus = 0;
    for l in cases.lines().skip(1) {
        if l.contains(",+,") {
            plus += 1;
            if plus > 2 {
                continue;
            }
        }
        kept.push_str(l);
        kept.push('\n');
    }
    crate::write(dir.path(), "cases.csv", &kept);
    let out_json = dir.path().join("out.json");
    let o = hydrofit()
        .args([
            "fit",
            dir.path().to_str().unwrap(),
            "-o",
            out_json.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("unverifiable"), "{stdout}");
    let file = hydrosim::coefficients::CoefficientFile::read(&out_json).unwrap();
    let flagged: Vec<_> = file
        .sets
        .iter()
        .flat_map(|s| s.stats.iter().map(move |st| (s, st)))
        .filter(|(_, st)| st.unverifiable)
        .collect();
    assert!(!flagged.is_empty());
    for (s, st) in &flagged {
        assert_eq!(st.n_points, 2, "{:?}", s.set);
    }
    // The five-speed set of the other direction is not.
    assert!(file
        .sets
        .iter()
        .filter(|s| s.points.len() == 5)
        .all(|s| s.stats.iter().all(|st| !st.unverifiable)));
    let report = std::fs::read_to_string(dir.path().join("out-fit-report.md")).unwrap();
    assert!(report.contains("## Unverifiable series"), "{report}");
}

#[test]
fn the_fit_checks_a_declared_rudder_sign_against_the_data_and_says_so() {
    // The example's rudder sets (rudder 0 and -10 ahead) turn the bow to starboard for a
    // positive angle (negative rudder: bow to port, as in the report).
    let src = crate::root().join("cfd_results/example");
    let dir = crate::example_rows(|r, a| (r == "0" || r == "-10") && a == "x", "");
    let toml = std::fs::read_to_string(src.join("batch.toml")).unwrap();
    for (declared, expected) in [
        (
            "starboard",
            "turn the bow to starboard for a positive angle, as batch.toml declares",
        ),
        ("port", "AGAINST batch.toml, which declares port"),
    ] {
        crate::write(
            dir.path(),
            "batch.toml",
            &format!("{toml}\n[grid]\nallow_partial = true\n\n[fit]\nrudder_turns_bow = \"{declared}\"\n"),
        );
        let out = dir.path().join("c.json");
        let o = hydrofit()
            .args([
                "fit",
                dir.path().to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(text.contains(expected), "{declared}: {text}");
    }
}

/// Progress bars: under a pseudo-terminal (util-linux `script`) `ingest` draws one on stderr
/// with the runs done and left, the rate and the time to go; redirected, or with `--quiet`,
/// there is none. Skipped (printed) where `script` is absent.
#[test]
fn progress_bars_appear_on_a_terminal_and_never_in_redirected_output() {
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("SKIPPED: no `script` to make a pseudo-terminal");
        return;
    }
    let out = tempfile::tempdir().unwrap();
    let csv = out.path().join("samples.csv");
    let example = root().join("cfd_results/example");
    let line = |quiet: &str| {
        format!(
            "{} {quiet} ingest {} -o {}",
            env!("CARGO_BIN_EXE_hydrofit"),
            example.display(),
            csv.display()
        )
    };
    let on_tty = |quiet: &str| {
        let o = Command::new("script")
            .args(["-qec", &line(quiet), "/dev/null"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).into_owned()
    };
    let shown = on_tty("");
    assert!(
        shown.contains("ingest [") && shown.contains("/120 runs") && shown.contains("to go"),
        "no bar on a terminal: {shown}"
    );
    assert!(shown.contains("120 runs read"), "{shown}");
    let quiet = on_tty("--quiet");
    assert!(!quiet.contains("ingest ["), "a bar with --quiet: {quiet}");
    let o = hydrofit()
        .args(["ingest", example.to_str().unwrap(), "-o"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(o.status.success());
    for text in [&o.stdout, &o.stderr] {
        assert!(!String::from_utf8_lossy(text).contains("ingest ["));
    }
}
