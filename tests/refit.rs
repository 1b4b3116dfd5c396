//! `hydrofit refit`: a new batch fitted together with a previous file's points. Adding a
//! rudder angle leaves every other set as it was and, with `--refit-all`, gives the fit of the
//! union; repeats that disagree are refused naming both files, replaced on request with the
//! provenance of every point, or fitted beside agreeing originals.

use crate::{root, write};
use hydrofit::batch::{self, Sample};
use hydrofit::synth::{self, SynthOptions, Truth};
use hydrosim::coefficients::{CoefficientFile, FittedSet};
use hydrosim::frame::{Direction, VelocityAxis};
use std::path::Path;
use std::process::{Command, Output};

fn hydrofit(args: &[&dyn AsRef<std::ffi::OsStr>]) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hydrofit"));
    c.arg("--quiet");
    for a in args {
        c.arg(a);
    }
    c.output().unwrap()
}

/// `hydrofit refit NEW --previous PREVIOUS -o OUT EXTRA...`.
fn refit(new: &Path, previous: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> =
        vec![&"refit", &new, &"--previous", &previous, &"-o", &out];
    for e in extra {
        args.push(e);
    }
    hydrofit(&args)
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn read(p: &Path) -> CoefficientFile {
    CoefficientFile::read(p).unwrap()
}

fn set(f: &CoefficientFile, rudder: f64, axis: VelocityAxis, d: Direction) -> &FittedSet {
    f.sets
        .iter()
        .find(|s| s.set.rudder_deg == rudder && s.set.axis == axis && s.set.direction == d)
        .unwrap()
}

/// A batch folder `name` holding the runs of the batch in `src` whose samples pass `keep`
/// (its `batch.toml` and the run files as they are; `cases.csv` cut to those rows).
fn subset(src: &Path, name: &str, keep: impl Fn(&Sample) -> bool) -> (tempfile::TempDir, usize) {
    let b = batch::load(src).unwrap();
    let lines: Vec<String> = std::fs::read_to_string(src.join("cases.csv"))
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    let mut cases = format!("{}\n", lines[0]);
    let mut n = 0;
    for s in b.samples.iter().filter(|s| keep(s)) {
        cases.push_str(&lines[s.case.line - 1]);
        cases.push('\n');
        n += 1;
    }
    let parent = tempfile::tempdir().unwrap();
    let dir = parent.path().join(name);
    std::fs::create_dir_all(dir.join("runs")).unwrap();
    // Every file a run read (its continuation files too).
    for s in &b.samples {
        for f in &s.inputs {
            std::fs::copy(src.join(&f.file), dir.join(&f.file)).unwrap();
        }
    }
    write(&dir, "cases.csv", &cases);
    std::fs::copy(src.join("batch.toml"), dir.join("batch.toml")).unwrap();
    (parent, n)
}

/// A synthetic batch of the example's quirks at `seed`, from the truth with the heave-down
/// drag factor `heave_down` (1.03 in the example's truth).
fn synthetic(seed: u64, heave_down: Option<f64>) -> (tempfile::TempDir, Truth) {
    let dir = tempfile::tempdir().unwrap();
    let mut opts = SynthOptions {
        seed,
        ..SynthOptions::default()
    };
    if let Some(h) = heave_down {
        let mut m = synth::truth_model();
        m.heave_down_factor = h;
        opts.model = Some(m);
    }
    let truth = synth::write_batch(dir.path(), &opts).unwrap();
    (dir, truth)
}

/// A set without its points' origins (what a refit adds to the points it fits again).
fn without_origins(s: &FittedSet) -> FittedSet {
    let mut s = s.clone();
    s.points.iter_mut().for_each(|p| p.origin = None);
    s
}

#[test]
fn adding_a_rudder_angle_leaves_every_other_set_byte_identical_and_refit_all_fits_the_union() {
    let out = tempfile::tempdir().unwrap();
    let example = root().join("cfd_results/example");
    // Every file of the runs, continuation files included.
    let (old_parent, _) = subset(&example, "old", |s| s.case.rudder_deg != -10.0);
    let (new_parent, n) = subset(&example, "new", |s| s.case.rudder_deg == -10.0);
    assert_eq!(n, 30);
    let (old, new) = (old_parent.path().join("old"), new_parent.path().join("new"));
    let (prev, carried, all, full) = (
        out.path().join("old.json"),
        out.path().join("carried.json"),
        out.path().join("all.json"),
        out.path().join("full.json"),
    );
    ok(&hydrofit(&[&"fit", &old, &"--allow-partial", &"-o", &prev]));
    let text = ok(&refit(&new, &prev, &carried, &[]));
    assert!(text.contains("Sets added: rudder -10 deg, u+"), "{text}");
    assert!(text.contains("**0 changed**"), "{text}");
    let (p, c) = (read(&prev), read(&carried));
    assert_eq!(p.sets.len(), 18);
    assert_eq!(c.sets.len(), 24);
    for s in &p.sets {
        let t = set(&c, s.set.rudder_deg, s.set.axis, s.set.direction);
        assert_eq!(
            serde_json::to_string(s).unwrap(),
            serde_json::to_string(t).unwrap(),
            "rudder {} {} {}",
            s.set.rudder_deg,
            s.set.axis,
            s.set.direction
        );
    }
    let rec = c.provenance.refit.as_ref().unwrap();
    assert_eq!(rec.carried_sets.len(), 18);
    assert_eq!(rec.previous.len(), 1);
    let bytes = std::fs::read(&prev).unwrap();
    assert_eq!(rec.previous[0].sha256, batch::sha256_hex(&bytes));
    // The new sets' points name their batch and files with SHA-256, matching the run files.
    for s in c
        .sets
        .iter()
        .filter(|s| s.set.rudder_deg == -10.0 && !s.points.is_empty())
    {
        for pt in &s.points {
            let o = pt.origin.as_ref().unwrap();
            assert_eq!(o.inputs.len(), 1, "{}", pt.run);
            let bytes = std::fs::read(new.join(&o.inputs[0].file)).unwrap();
            assert_eq!(o.inputs[0].sha256, batch::sha256_hex(&bytes));
        }
    }
    // A refit of the refit keeps the chain, and the first batch's points (no origin) keep
    // their files, found under the chain's first batch.
    let again = out.path().join("again.json");
    ok(&refit(&new, &carried, &again, &["--replace", "newer"]));
    let g = read(&again);
    let chain = &g.provenance.refit.as_ref().unwrap().previous;
    assert_eq!(
        chain.iter().map(|p| p.batch.as_str()).collect::<Vec<_>>(),
        ["old", "new"]
    );
    let first_batch = |f: &CoefficientFile| {
        f.provenance
            .inputs
            .iter()
            .filter(|i| i.batch.as_deref() == Some("old") && i.file.starts_with("runs/"))
            .count()
    };
    assert!(first_batch(&c) >= 80, "{}", first_batch(&c));
    assert_eq!(first_batch(&g), first_batch(&c));
    // Every set fitted again gives the fit of the whole batch: the same points, the same
    // noise model (re-estimated over the union), the same coefficients.
    ok(&refit(&new, &prev, &all, &["--refit-all"]));
    ok(&hydrofit(&[&"fit", &example, &"-o", &full]));
    let (a, f) = (read(&all), read(&full));
    assert_eq!(a.noise_model, f.noise_model);
    assert_eq!(a.sets.len(), f.sets.len());
    for s in &f.sets {
        let t = set(&a, s.set.rudder_deg, s.set.axis, s.set.direction);
        assert_eq!(without_origins(t), *s);
    }
}

#[test]
fn repeats_that_disagree_are_refused_naming_both_files_and_replace_newer_records_each_points_origin(
) {
    let out = tempfile::tempdir().unwrap();
    let prev = out.path().join("example.json");
    ok(&hydrofit(&[
        &"fit",
        &root().join("cfd_results/example"),
        &"-o",
        &prev,
    ]));
    // The same cases, from a truth whose heave-down drag is 15 % higher than the example's
    // 1.03: moving down (w > 0) at rudder 0 and -5 deg, ten runs.
    let (src, tb) = synthetic(31, Some(1.15));
    let (parent, n) = subset(src.path(), "remeshed", |s| {
        s.velocity[2] > 0.0 && (s.case.rudder_deg == 0.0 || s.case.rudder_deg == -5.0)
    });
    assert_eq!(n, 10);
    let new = parent.path().join("remeshed");
    let refused = refit(&new, &prev, &out.path().join("x.json"), &[]);
    assert_eq!(refused.status.code(), Some(2));
    let err = String::from_utf8_lossy(&refused.stderr);
    assert!(
        err.contains(&new.join("cases.csv").display().to_string()),
        "{err}"
    );
    assert!(err.contains(&prev.display().to_string()), "{err}");
    assert!(
        err.contains("10 run(s) repeat a case of the previous file and disagree"),
        "{err}"
    );
    assert!(!out.path().join("x.json").exists());
    let replaced = out.path().join("replaced.json");
    let text = ok(&refit(&new, &prev, &replaced, &["--replace", "newer"]));
    assert!(text.contains("10 point(s) replaced"), "{text}");
    let f = read(&replaced);
    let rec = f.provenance.refit.as_ref().unwrap();
    assert_eq!(rec.replaced.len(), 10);
    assert!(rec
        .replaced
        .iter()
        .all(|r| r.reason == "newer" && r.old_batch == "example" && r.new_batch == "remeshed"));
    for rudder in [0.0, -5.0] {
        let s = set(&f, rudder, VelocityAxis::W, Direction::Positive);
        assert_eq!(s.points.len(), 5);
        assert!(s
            .points
            .iter()
            .all(|p| p.origin.as_ref().unwrap().batch == "remeshed"));
        // The heave-down Z quadratic is now the new truth's.
        let truth = tb
            .sets
            .iter()
            .find(|t| {
                t.rudder_deg == rudder
                    && t.axis == VelocityAxis::W
                    && t.direction == Direction::Positive
            })
            .unwrap();
        let (q, se) = (s.set.quadratic[2], s.stats[2].std_error[1]);
        assert!(
            (q - truth.quadratic[2]).abs() < 4.0 * se,
            "{q} +- {se} against {}",
            truth.quadratic[2]
        );
        let old = set(&read(&prev), rudder, VelocityAxis::W, Direction::Positive)
            .set
            .quadratic[2];
        assert!((q - old).abs() > 20.0 * se, "{q} against the old {old}");
        // The other directions' points stay the example's, without an origin.
        let up = set(&f, rudder, VelocityAxis::W, Direction::Negative);
        assert!(up.points.iter().all(|p| p.origin.is_none()));
    }
    // Every input is listed under its batch.
    let batches: std::collections::BTreeSet<_> = f
        .provenance
        .inputs
        .iter()
        .map(|i| i.batch.clone().unwrap())
        .collect();
    assert_eq!(
        batches.into_iter().collect::<Vec<_>>(),
        ["example", "remeshed"]
    );
}

#[test]
fn repeats_that_agree_are_fitted_beside_their_originals_and_a_listed_run_must_repeat_a_case() {
    let out = tempfile::tempdir().unwrap();
    let prev = out.path().join("example.json");
    ok(&hydrofit(&[
        &"fit",
        &root().join("cfd_results/example"),
        &"-o",
        &prev,
    ]));
    // The example's truth at another seed: the surge-ahead runs at rudder 0 deg again.
    let (src, _) = synthetic(32, None);
    let keep = |s: &Sample| s.velocity[0] > 0.0 && s.case.rudder_deg == 0.0;
    let (parent, n) = subset(src.path(), "repeat", keep);
    assert_eq!(n, 5);
    let new = parent.path().join("repeat");
    let both = out.path().join("both.json");
    let text = ok(&refit(&new, &prev, &both, &[]));
    assert!(
        text.contains("5 repeat(s) fitted beside their originals"),
        "{text}"
    );
    let f = read(&both);
    let s = set(&f, 0.0, VelocityAxis::U, Direction::Positive);
    assert_eq!(s.points.len(), 10);
    assert_eq!(s.points.iter().filter(|p| p.origin.is_some()).count(), 5);
    // Twice the runs: the standard errors fall.
    let old = set(&read(&prev), 0.0, VelocityAxis::U, Direction::Positive).stats[0].std_error[1];
    assert!(
        s.stats[0].std_error[1] < old,
        "{} against {old}",
        s.stats[0].std_error[1]
    );
    // A run listed as replacing must repeat a previous case.
    let toml = std::fs::read_to_string(new.join("batch.toml")).unwrap();
    std::fs::write(
        new.join("batch.toml"),
        toml.replacen(
            "[frame]",
            "[refit]\nreplaces = [\"runs/nothing.out\"]\n\n[frame]",
            1,
        ),
    )
    .unwrap();
    let o = refit(&new, &prev, &out.path().join("y.json"), &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("batch.toml") && err.contains("[refit] replaces 'runs/nothing.out'"),
        "{err}"
    );
    // Listed runs replace their cases.
    let first = std::fs::read_to_string(new.join("cases.csv")).unwrap();
    let run = first
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .to_string();
    std::fs::write(
        new.join("batch.toml"),
        toml.replacen(
            "[frame]",
            &format!("[refit]\nreplaces = [\"{run}\"]\n\n[frame]"),
            1,
        ),
    )
    .unwrap();
    let listed = out.path().join("listed.json");
    ok(&refit(&new, &prev, &listed, &[]));
    let rec = read(&listed).provenance.refit.unwrap();
    assert_eq!(rec.replaced.len(), 1);
    assert_eq!(rec.replaced[0].reason, "listed");
    assert_eq!(rec.repeats.len(), 4);
    // Points at another water density are not fitted together.
    std::fs::write(new.join("batch.toml"), toml.replacen("1025.0", "998.0", 1)).unwrap();
    let o = refit(&new, &prev, &out.path().join("z.json"), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("density"));
}

/// A batch refitted onto a file that already holds its runs (the same SHA-256) is refused,
/// naming the new manifest's line, the previous file and the run: fitted again, each run
/// would count twice (a set of 5 points became 10 and its standard error fell by about
/// sqrt(2)). Nothing is written.
#[test]
fn a_batch_refitted_onto_a_file_that_holds_its_runs_is_refused() {
    let out = tempfile::tempdir().unwrap();
    let example = root().join("cfd_results/example");
    let (parent, _) = subset(&example, "b", |s| s.case.rudder_deg == -10.0);
    let b = parent.path().join("b");
    let (prev, again) = (out.path().join("prev.json"), out.path().join("again.json"));
    ok(&hydrofit(&[&"fit", &b, &"--allow-partial", &"-o", &prev]));
    let o = refit(&b, &prev, &again, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("cases.csv:"), "{err}");
    assert!(err.contains("already points of"), "{err}");
    assert!(err.contains("prev.json"), "{err}");
    assert!(err.contains("(same SHA-256)"), "{err}");
    assert!(!again.exists());
}
