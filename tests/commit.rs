//! A fit with plots, failed at each of its writes, killed before each rename of its commit,
//! and killed with SIGKILL at several moments of its run: afterwards every output is the
//! previous complete file or the new one, and once the next command has written in the
//! output folder the outputs are one complete set (the new one, when the kill came after the
//! commit's journal) and no temporary or journal is left.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::outputs::snapshot as files;

pub fn copy_tree(from: &Path, to: &Path) {
    for (rel, bytes) in files(from) {
        let p = to.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, bytes).unwrap();
    }
}

const FIT: [&str; 6] = ["fit", "b", "-o", "out/c.json", "--plots", "out/plots"];

fn hydrofit(dir: &Path, args: &[&str], fault: Option<&str>) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hydrofit"));
    c.current_dir(dir).args(args);
    if let Some(f) = fault {
        c.env("HYDROFIT_FAULT", f);
    }
    c.output().unwrap()
}

/// The outputs below `out/` only.
fn outputs(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    files(&dir.join("out"))
}

/// Every output file is the previous or the new version, and there is nothing else but
/// temporaries and journals (`.NAME.tmp-PID`, `.hydrofit-journal-PID`).
fn each_old_or_new(
    got: &BTreeMap<PathBuf, Vec<u8>>,
    old: &BTreeMap<PathBuf, Vec<u8>>,
    new: &BTreeMap<PathBuf, Vec<u8>>,
    what: &str,
) {
    for (rel, bytes) in got {
        let name = rel.file_name().unwrap().to_string_lossy();
        if name.starts_with('.') {
            continue;
        }
        assert!(
            old.get(rel) == Some(bytes) || new.get(rel) == Some(bytes),
            "{what}: {} is neither the previous nor the new output",
            rel.display()
        );
    }
}

fn hidden(got: &BTreeMap<PathBuf, Vec<u8>>) -> Vec<PathBuf> {
    got.keys()
        .filter(|r| r.file_name().unwrap().to_string_lossy().starts_with('.'))
        .cloned()
        .collect()
}

#[test]
fn a_fit_failed_or_killed_anywhere_leaves_the_previous_or_the_new_outputs_complete() {
    // The previous state: a fit of the batch in out/. The new batch differs (fresh water),
    // so every coefficient changes.
    let base = tempfile::tempdir().unwrap();
    let sub = crate::example_subset("0", "x", "[grid]\nallow_partial = true\n");
    copy_tree(sub.path(), &base.path().join("b"));
    let o = hydrofit(base.path(), &FIT, None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let old = outputs(base.path());
    let toml = base.path().join("b/batch.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    let fresh = text.replace("density_kg_m3 = 1025.0", "density_kg_m3 = 1000.0");
    assert_ne!(fresh, text);
    std::fs::write(&toml, fresh).unwrap();
    let state = files(base.path());
    // The new outputs, from an uninterrupted run.
    let reference = tempfile::tempdir().unwrap();
    copy_tree(base.path(), reference.path());
    assert!(hydrofit(reference.path(), &FIT, None).status.success());
    let new = outputs(reference.path());
    assert_eq!(old.len(), new.len());
    assert!(old.len() >= 5, "{} outputs", old.len());
    assert!(old.iter().any(|(k, v)| new[k] != *v));
    let fresh_copy = || {
        let d = tempfile::tempdir().unwrap();
        copy_tree(base.path(), d.path());
        d
    };

    // A write that fails at each output: nothing changes.
    for k in 1..=new.len() {
        let d = fresh_copy();
        let o = hydrofit(d.path(), &FIT, Some(&format!("write:{k}")));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "write {k}: {err}");
        assert!(err.contains("injected write fault"), "{err}");
        assert!(files(d.path()) == state, "write {k}: the folder changed");
    }

    // Killed before each rename of the commit: each file old or new; the next command that
    // writes in out/ finishes the commit from its journal.
    for k in 1..=new.len() {
        let d = fresh_copy();
        let o = hydrofit(d.path(), &FIT, Some(&format!("rename:{k}")));
        assert!(!o.status.success(), "rename {k} did not abort");
        let got = outputs(d.path());
        each_old_or_new(&got, &old, &new, &format!("rename {k}"));
        assert!(
            hidden(&got)
                .iter()
                .any(|r| r.to_string_lossy().contains("hydrofit-journal")),
            "rename {k}: no journal"
        );
        let o = hydrofit(d.path(), &["ingest", "b", "-o", "out/s.csv"], None);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let mut after = outputs(d.path());
        assert!(after.remove(Path::new("s.csv")).is_some());
        assert!(
            hidden(&after).is_empty(),
            "rename {k}: left {:?}",
            hidden(&after)
        );
        assert!(after == new, "rename {k}: not the complete new outputs");
    }

    // SIGKILL at moments spread over the run: each file old or new; the next fit leaves no
    // temporary and the complete new set.
    let t_run = {
        let d = fresh_copy();
        let t0 = std::time::Instant::now();
        assert!(hydrofit(d.path(), &FIT, None).status.success());
        t0.elapsed()
    };
    for step in 0..12u32 {
        let d = fresh_copy();
        let mut child = Command::new(env!("CARGO_BIN_EXE_hydrofit"))
            .current_dir(d.path())
            .args(FIT)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(t_run * step / 10);
        let _ = child.kill();
        let _ = child.wait();
        each_old_or_new(&outputs(d.path()), &old, &new, &format!("kill {step}"));
        assert!(hydrofit(d.path(), &FIT, None).status.success());
        let after = outputs(d.path());
        assert!(
            hidden(&after).is_empty(),
            "kill {step}: left {:?}",
            hidden(&after)
        );
        assert!(after == new, "kill {step}: not the new outputs");
    }
}
