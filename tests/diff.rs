//! `diff` on campaigns of known truth: two fits of batches whose truths differ in a few
//! terms flag exactly those, over 50 pairs of independent seeds; a file against itself
//! changes nothing; the command writes its Markdown, JSON and plot.

use crate::root;
use hydrofit::batch;
use hydrofit::diff::{self, Term};
use hydrofit::fit;
use hydrofit::synth::{self, SynthOptions, Truth};
use hydrosim::coefficients::CoefficientFile;
use std::process::Command;

fn fitted(opts: &SynthOptions) -> (CoefficientFile, Truth) {
    let dir = tempfile::tempdir().unwrap();
    let truth = synth::write_batch(dir.path(), opts).unwrap();
    let b = batch::load(dir.path()).unwrap();
    (fit::fit_batch(&b).unwrap().0, truth)
}

/// One trial: (terms whose truth changed and were flagged, changed and missed with a true
/// change beyond 6 se of the change, unchanged terms flagged).
fn trial(seed: u64) -> (usize, Vec<String>, Vec<String>) {
    let (a, ta) = fitted(&SynthOptions::realistic(seed));
    let mut opts = SynthOptions::realistic(seed + 10_000);
    // Moving down, the flow meets the rudder side first: 1.03 in the truth, 1.15 here. It
    // changes the heave-down sets' Z and M quadratic terms at every rudder angle.
    let mut model = synth::truth_model();
    model.heave_down_factor = 1.15;
    opts.model = Some(model);
    let (b, tb) = fitted(&opts);
    let d = diff::compare(&a, &b, 0.05);
    let (mut hit, mut missed, mut false_flags) = (0, Vec::new(), Vec::new());
    for t in &d.terms {
        let truth = |tr: &Truth| {
            let s = tr
                .sets
                .iter()
                .find(|s| {
                    s.rudder_deg == t.set.rudder_deg
                        && s.axis == t.set.axis
                        && s.direction == t.set.direction
                })
                .unwrap();
            let i = t.component.index();
            match t.term {
                Term::Linear => s.linear[i],
                Term::Quadratic => s.quadratic[i],
            }
        };
        let delta = truth(&tb) - truth(&ta);
        let name = format!(
            "{} {}{} {} {} (z {:.2})",
            t.set.rudder_deg,
            t.set.axis,
            t.set.direction.symbol(),
            t.component,
            t.term.symbol(),
            t.z
        );
        if delta == 0.0 {
            if t.significant {
                false_flags.push(name);
            }
        } else if t.significant {
            hit += 1;
        } else if delta.abs() > 6.0 * t.se_change {
            missed.push(name);
        }
    }
    (hit, missed, false_flags)
}

/// 50 pairs (seeds 2000-2049; 54 s in release on 2 cores). Before the fits weighed the
/// choices of outliers and fitted oscillating windows (f51ce7e), 11 of 50 pairs flagged an
/// unchanged term, 5 of them from a gross error of one fit (|z| 12 to 32 against the truth);
/// now 5 of 50 (|z| 3.8 to 4.9), within the family-wise level.
#[test]
#[ignore = "statistical suite: cargo test --release --workspace -- --ignored"]
fn diff_flags_exactly_the_terms_whose_truth_changed_over_fifty_pairs_of_campaigns() {
    let seeds: Vec<u64> = (2000..2050).collect();
    let results: Vec<(usize, Vec<String>, Vec<String>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = seeds
            .chunks(25)
            .map(|c| scope.spawn(move || c.iter().map(|&s| trial(s)).collect::<Vec<_>>()))
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    let trials_with_false_flags = results.iter().filter(|r| !r.2.is_empty()).count();
    let hits: usize = results.iter().map(|r| r.0).sum();
    for (seed, r) in seeds.iter().zip(&results) {
        assert!(r.1.is_empty(), "seed {seed}: missed {:?}", r.1);
        if !r.2.is_empty() {
            eprintln!("seed {seed}: unchanged terms flagged {:?}", r.2);
        }
    }
    eprintln!(
        "50 pairs: {hits} changed terms flagged, {trials_with_false_flags} pairs with an unchanged term flagged"
    );
    // At least the four heave-down Z quadratic terms (one per rudder angle) of every pair.
    assert!(hits >= 50 * 4, "{hits} changed terms flagged");
    // Family-wise 5 %: 2.5 pairs of 50 expected; 3 binomial sd above is 7.
    assert!(
        trials_with_false_flags <= 7,
        "{trials_with_false_flags} of 50"
    );
}

#[test]
fn a_file_against_itself_changes_nothing_and_the_command_writes_markdown_json_and_a_plot() {
    let dir = tempfile::tempdir().unwrap();
    let example = root().join("coefficients/example.json");
    let run = |extra: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_hydrofit"))
            .arg("diff")
            .arg(&example)
            .arg(&example)
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let md = run(&["--plots", dir.path().to_str().unwrap()]);
    assert!(md.contains("**0 changed**"), "{md}");
    assert!(dir.path().join("changes.png").exists());
    let json: serde_json::Value = serde_json::from_str(&run(&["--json"])).unwrap();
    let terms = json["terms"].as_array().unwrap();
    assert!(terms.len() > 200);
    for t in terms {
        assert_eq!(t["change"].as_f64(), Some(0.0));
        assert_eq!(t["z"].as_f64(), Some(0.0));
        assert_eq!(t["significant"].as_bool(), Some(false));
        // Every point is shared: the two estimates are the same estimate.
        assert!(t["correlation"].as_f64().unwrap() > 1.0 - 1e-9, "{t}");
    }
}

#[test]
fn files_of_different_water_density_are_said_to_differ_in_density_with_the_ratio() {
    let a = CoefficientFile::read(&root().join("coefficients/example.json")).unwrap();
    let mut b = a.clone();
    b.density_kg_m3 = 1000.0;
    let d = diff::compare(&a, &b, 0.05);
    assert_eq!(d.density_kg_m3, [1025.0, 1000.0]);
    let md = diff::markdown(&d, "a.json", "b.json");
    // 1000 / 1025 - 1 = -2.439 %.
    assert!(
        md.contains("**Density differs**: 1025 kg/m^3 in a.json, 1000 kg/m^3 in b.json")
            && md.contains("-2.44 %"),
        "{md}"
    );
    let same = diff::markdown(&diff::compare(&a, &a, 0.05), "a.json", "a.json");
    assert!(!same.contains("Density differs"), "{same}");
}
