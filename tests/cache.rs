//! The cache of extracted runs and fits: a second read of an unchanged batch parses
//! nothing, a changed file is parsed again, an entry that is corrupted, tampered with or
//! stored under another key is ignored and rewritten, and a cached fit writes the same bytes
//! as a fresh one; the sweep removes what no build can use.

use crate::commit::copy_tree;
use crate::root;
use hydrofit::batch::{self, cache};
use std::path::Path;
use std::process::Command;

/// Runs parsed by `f` (on this thread).
fn parses(f: impl FnOnce()) -> usize {
    let before = cache::parses();
    f();
    cache::parses() - before
}

#[test]
fn the_cache_skips_unchanged_runs_parses_changed_ones_and_distrusts_bad_entries() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("example");
    copy_tree(&root().join("cfd_results/example"), &dir);
    let c = tmp.path().join("cache");
    let load = || batch::load_in(&dir, false, Some(&c)).unwrap();
    let fresh = batch::load_in(&dir, false, None).unwrap();
    let mut first = None;
    assert_eq!(parses(|| first = Some(load())), 120);
    let mut second = None;
    assert_eq!(parses(|| second = Some(load())), 0);
    // Cached samples are the parsed ones, exactly.
    assert_eq!(first.unwrap().samples, fresh.samples);
    assert_eq!(second.unwrap().samples, fresh.samples);
    // Entries: garbage, a payload changed without its checksum, another run's entry under
    // this key. Each is ignored (the run parsed again) and rewritten.
    let mut entries: Vec<_> = std::fs::read_dir(cache::build_dir(&c))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    entries.sort();
    assert_eq!(entries.len(), 120);
    std::fs::write(&entries[0], "{ not json").unwrap();
    let e1 = std::fs::read_to_string(&entries[1]).unwrap();
    let tampered = e1.replacen("\\\"tau\\\":[", "\\\"tau\\\":[1", 1);
    assert_ne!(tampered, e1);
    std::fs::write(&entries[1], tampered).unwrap();
    std::fs::copy(&entries[3], &entries[2]).unwrap();
    let mut fourth = None;
    assert_eq!(parses(|| fourth = Some(load())), 3);
    assert_eq!(fourth.unwrap().samples, fresh.samples);
    assert_eq!(parses(|| drop(load())), 0, "the bad entries were rewritten");
    // One run's file changes in its last printed digit: that run alone is parsed again.
    let run = dir.join("runs/r0_xpos_0.6-rfile.out");
    let text = std::fs::read_to_string(&run).unwrap();
    let last = text.trim_end().rsplit_once('\n').unwrap().1.to_string();
    let changed = last.replacen('1', "2", 1);
    assert_ne!(changed, last);
    std::fs::write(&run, text.replacen(&last, &changed, 1)).unwrap();
    let mut third = None;
    assert_eq!(parses(|| third = Some(load())), 1);
    let third = third.unwrap();
    assert_eq!(
        third.samples,
        batch::load_in(&dir, false, None).unwrap().samples
    );
}

#[test]
fn a_cached_fit_writes_the_same_bytes_as_a_fresh_one() {
    let tmp = tempfile::tempdir().unwrap();
    let c = tmp.path().join("cache");
    // The example, and a realistic campaign with single prints and combined-motion runs.
    let campaign = tmp.path().join("campaign");
    let opts = hydrofit::synth::SynthOptions {
        manoeuvring: true,
        realism: Some(hydrofit::synth::Realism {
            single_print_every: 4,
            ..hydrofit::synth::Realism::campaign()
        }),
        ..hydrofit::synth::SynthOptions::realistic(77)
    };
    hydrofit::synth::write_batch(&campaign, &opts).unwrap();
    for (name, b) in [
        ("example", root().join("cfd_results/example")),
        ("campaign", campaign),
    ] {
        let fit = |cache: Option<&Path>, out: &str| {
            let o = tmp.path().join(out);
            let mut cmd = Command::new(env!("CARGO_BIN_EXE_hydrofit"));
            cmd.arg("--quiet");
            match cache {
                Some(c) => cmd.arg("--cache-dir").arg(c),
                None => cmd.arg("--no-cache"),
            };
            let r = cmd
                .arg("fit")
                .arg(&b)
                .arg("-o")
                .arg(o.join("c.json"))
                .output()
                .unwrap();
            assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
            (
                std::fs::read(o.join("c.json")).unwrap(),
                std::fs::read(o.join("c-fit-report.md")).unwrap(),
            )
        };
        let fresh = fit(None, &format!("{name}-fresh"));
        let stored = fit(Some(&c), &format!("{name}-first"));
        let cached = fit(Some(&c), &format!("{name}-second"));
        assert!(fresh == stored, "{name}: the first cached fit differs");
        assert!(
            fresh == cached,
            "{name}: the fit read from the cache differs"
        );
    }
}

/// Set `p`'s modification time `days` days back.
fn age(p: &Path, days: u64) {
    let t = std::time::SystemTime::now() - std::time::Duration::from_secs(days * 86_400);
    std::fs::File::open(p).unwrap().set_modified(t).unwrap();
}

#[test]
fn the_cache_sweeps_other_builds_stale_folders_the_flat_layout_and_old_temporary_files() {
    let tmp = tempfile::tempdir().unwrap();
    let c = tmp.path().join("cache");
    let here = cache::build_dir(&c);
    std::fs::create_dir_all(&here).unwrap();
    let key = |d: char| d.to_string().repeat(64);
    // What the cache writes: an entry of its key, with its payload's checksum.
    let real = |k: &str| cache::entry_text(k, format!("payload of {k}")).unwrap();
    // Another build's folder untouched for 8 days, one used yesterday, a stale one that
    // also holds a file of the user's, and a stale one of files that only look like
    // entries (the name, not the content).
    let (stale, recent, mixed, lookalike) = (
        c.join("0123456789abcdef"),
        c.join("fedcba9876543210"),
        c.join("00000000ffffffff"),
        c.join("abababababababab"),
    );
    for d in [&stale, &recent, &mixed] {
        std::fs::create_dir_all(d).unwrap();
        std::fs::write(d.join(format!("{}.json", key('a'))), real(&key('a'))).unwrap();
    }
    std::fs::create_dir_all(&lookalike).unwrap();
    std::fs::write(lookalike.join(format!("{}.json", key('a'))), "{}").unwrap();
    std::fs::write(mixed.join("notes.txt"), "mine").unwrap();
    for d in [&stale, &mixed, &lookalike] {
        age(d, cache::STALE_BUILD_DAYS + 1);
    }
    age(&recent, 1);
    // The flat layout's entry and temporary file (cut short by a kill); this build's
    // temporary files, one from a command killed two days ago and one being written now;
    // one of this build's entries; files of the user's that only look alike, by name
    // (a JSON named as an entry, a temporary's name) or by content (an entry of another
    // key, a payload that fails its checksum).
    let (flat, flat_tmp) = (
        c.join(format!("{}.json", key('b'))),
        c.join(format!(".{}.1.0.tmp", key('b'))),
    );
    std::fs::write(&flat, real(&key('b'))).unwrap();
    std::fs::write(&flat_tmp, &real(&key('b'))[..40]).unwrap();
    let (killed, writing) = (
        here.join(format!(".{}.1.0.tmp", key('c'))),
        here.join(format!(".{}.2.0.tmp", key('c'))),
    );
    std::fs::write(&killed, &real(&key('c'))[..50]).unwrap();
    std::fs::write(&writing, &real(&key('c'))[..50]).unwrap();
    age(&killed, 2);
    let entry = here.join(format!("{}.json", key('d')));
    std::fs::write(&entry, real(&key('d'))).unwrap();
    let forged = real(&key('f')).replace("payload of", "payload changed");
    let mine = [
        c.join("example.json"),
        c.join(".draft.tmp"),
        c.join(format!("{}.json", key('e'))),
        c.join(format!(".{}.3.0.tmp", key('e'))),
        c.join(format!("{}.json", key('9'))),
        c.join(format!("{}.json", key('f'))),
    ];
    for p in &mine[..4] {
        std::fs::write(p, "mine").unwrap();
    }
    std::fs::write(&mine[4], real(&key('8'))).unwrap();
    std::fs::write(&mine[5], forged).unwrap();
    cache::sweep(&c);
    assert!(!stale.exists(), "a stale build's folder is removed");
    assert!(
        recent.join(format!("{}.json", key('a'))).exists(),
        "a build in use keeps its entries"
    );
    assert!(!flat.exists() && !flat_tmp.exists());
    assert!(
        !killed.exists(),
        "a killed command's temporary file is removed"
    );
    assert!(writing.exists() && entry.exists());
    assert!(
        mine.iter().all(|p| p.exists())
            && mixed.join("notes.txt").exists()
            && lookalike.join(format!("{}.json", key('a'))).exists(),
        "a file the cache did not write is never removed, whatever its name"
    );
    // A cache that does not exist yet is no error.
    cache::sweep(&tmp.path().join("none"));
}
