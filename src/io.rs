//! Output files are written atomically: to a temporary file in the same folder, then renamed,
//! so a failure never leaves a partial file behind.
//!
//! A command of the command line runs [`guarded`]: the files it reads are noted
//! ([`note_input`]), and an output path that is one of them is refused, so that no output
//! replaces an input of the same command; an output path that exists and is not a regular
//! file (a symlink, a FIFO, a device, a folder) is refused too. With `defer`, every rename
//! waits until the command has succeeded: a command that fails leaves no new file and every
//! file it would have replaced as it was. Temporaries of killed runs (`.NAME.tmp-PID...`
//! whose process no longer exists) are removed from a folder the first time a command
//! writes there. A command with several outputs journals its renames first
//! (`.hydrofit-journal-PID` in each destination folder), so that one killed between two
//! renames is finished by the next command that writes in one of those folders: the
//! outputs are the previous complete set or the new one, never a mixture past that.
//! `HYDROFIT_FAULT=write:K` (the K-th output fails) and `rename:K` (abort before the K-th
//! rename) let the tests fail a command at each of these points.

use crate::error::{Error, Result};
pub use crate::session::Context;
use crate::session::CLEANED;

use std::io::Write;

pub use crate::session::note_input;
use std::path::{Path, PathBuf};

/// Run `f` as one command in `context`: inputs guarded against being overwritten and, with
/// `context.defer`, all outputs renamed into place only when `f` succeeds or ends in a failed
/// check (else every temporary is removed); its progress bars and cache as `context` says,
/// on every thread working for it.
pub fn guarded<T>(context: Context, f: impl FnOnce() -> Result<T>) -> Result<T> {
    crate::session::open(context);
    let out = f();
    let session = crate::session::close();
    let pending = session.pending.into_iter();
    // A failed check (exit code 1) is a complete result: its outputs are the evidence.
    let complete = match &out {
        Ok(_) => true,
        Err(e) => matches!(e.kind, crate::error::ErrorKind::CheckFailed(_)),
    };
    if complete {
        let pending: Vec<(PathBuf, PathBuf)> = pending.collect();
        return commit(&pending).and(out);
    }
    for (tmp, _) in pending {
        let _ = std::fs::remove_file(tmp);
    }
    out
}

/// The journal of a commit in progress, in every folder it writes to: `.hydrofit-journal-PID`.
const JOURNAL: &str = ".hydrofit-journal-";

/// Put every finished temporary in place. With more than one, a journal listing them all is
/// written first (complete and synced) into each destination folder, so that a process
/// killed between two renames leaves the means to finish: the next command that writes in
/// one of those folders completes the renames ([`roll_forward`]) before anything else, and
/// the set of outputs is never left half old and half new for longer than that.
fn commit(pending: &[(PathBuf, PathBuf)]) -> Result<()> {
    let journals = if pending.len() > 1 {
        write_journals(pending)?
    } else {
        Vec::new()
    };
    let mut failed = None;
    for (k, (tmp, dest)) in pending.iter().enumerate() {
        fault(Fault::KillBeforeRename, k + 1);
        if let Err(e) = std::fs::rename(tmp, dest) {
            let _ = std::fs::remove_file(tmp);
            failed.get_or_insert(Error::io(dest, e));
        }
    }
    for j in journals {
        let _ = std::fs::remove_file(j);
    }
    failed.map_or(Ok(()), Err)
}

/// Write the journal of `pending` into each destination folder (through a `.part` file, so a
/// journal that exists is complete); returns their paths.
fn write_journals(pending: &[(PathBuf, PathBuf)]) -> Result<Vec<PathBuf>> {
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let mut folders: Vec<PathBuf> = pending
        .iter()
        .map(|(_, d)| match d.parent() {
            Some(p) if !p.as_os_str().is_empty() => abs(p),
            _ => abs(Path::new(".")),
        })
        .collect();
    folders.sort();
    folders.dedup();
    let name = format!("{JOURNAL}{}", std::process::id());
    let journals: Vec<PathBuf> = folders.iter().map(|f| f.join(&name)).collect();
    let mut text = String::new();
    for j in &journals {
        text.push_str(&format!("journal\t{}\n", j.display()));
    }
    for (tmp, dest) in pending {
        text.push_str(&format!(
            "rename\t{}\t{}\n",
            abs(tmp).display(),
            abs(dest).display()
        ));
    }
    for j in &journals {
        let part = j.with_extension("part");
        let written = (|| {
            let mut f = std::fs::File::create(&part)?;
            f.write_all(text.as_bytes())?;
            f.sync_all()?;
            std::fs::rename(&part, j)
        })();
        written.map_err(|e| Error::io(j, e))?;
    }
    Ok(journals)
}

/// Finish the commit a killed process left journalled at `journal`: rename each of its
/// temporaries that still exists, then remove every copy of the journal.
fn roll_forward(journal: &Path) {
    let Ok(text) = std::fs::read_to_string(journal) else {
        return;
    };
    let mut copies = vec![journal.to_path_buf()];
    for line in text.lines() {
        let f: Vec<&str> = line.split('\t').collect();
        match f.as_slice() {
            ["journal", p] => copies.push(PathBuf::from(p)),
            ["rename", tmp, dest] if Path::new(tmp).exists() => {
                let _ = std::fs::rename(tmp, dest);
            }
            _ => {}
        }
    }
    for c in copies {
        let _ = std::fs::remove_file(c);
    }
}

/// Where a test may make a command fail (`HYDROFIT_FAULT=write:K` or `rename:K`): the K-th
/// output fails as a full disk would, or the process aborts (as `kill -9` would end it)
/// just before the K-th rename of its commit. Unset, nothing happens.
#[derive(Clone, Copy, PartialEq)]
enum Fault {
    /// `write:K`.
    Write,
    /// `rename:K`.
    KillBeforeRename,
}

/// Whether the fault `kind` is asked for at its `k`-th occasion (a kill happens here).
fn fault(kind: Fault, k: usize) -> bool {
    let Ok(v) = std::env::var("HYDROFIT_FAULT") else {
        return false;
    };
    let want = match v.split_once(':') {
        Some(("write", n)) => (Fault::Write, n.parse::<usize>().ok()),
        Some(("rename", n)) => (Fault::KillBeforeRename, n.parse::<usize>().ok()),
        _ => return false,
    };
    let hit = want.0 == kind && want.1 == Some(k);
    if hit && kind == Fault::KillBeforeRename {
        std::process::abort();
    }
    hit
}

/// The canonical form of an output path that may not exist yet: its folder's canonical path
/// and its name.
fn canonical_output(path: &Path) -> Option<PathBuf> {
    if let Ok(c) = path.canonicalize() {
        return Some(c);
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    Some(parent.canonicalize().ok()?.join(path.file_name()?))
}

/// Whether two output paths name one file: the same canonical folder and name.
fn same_file(a: &Path, b: &Path) -> bool {
    matches!((canonical_output(a), canonical_output(b)), (Some(x), Some(y)) if x == y)
}

/// Refuse an output path that is an input of the running command, or that exists and is not
/// a regular file.
pub fn check_output(path: &Path) -> Result<()> {
    if let Ok(m) = std::fs::symlink_metadata(path) {
        if !m.file_type().is_file() {
            let what = if m.file_type().is_symlink() {
                "a symbolic link"
            } else if m.is_dir() {
                "a folder"
            } else {
                "a special file (FIFO, socket or device)"
            };
            return Err(Error::invalid(
                path,
                None,
                format!(
                    "expected a regular file to replace or a new path for an output, found {what}"
                ),
            ));
        }
    }
    let Some(c) = canonical_output(path) else {
        return Ok(());
    };
    let clash = crate::session::with(|s| s.inputs.contains(&c)).unwrap_or(false);
    if clash {
        return Err(Error::invalid(
            path,
            None,
            "this output would overwrite an input of the same command: choose another output path",
        ));
    }
    Ok(())
}

/// Put the finished temporary `tmp` at `dest`: now, or at the end of a deferring command.
pub fn finish_output(tmp: &Path, dest: &Path) -> Result<()> {
    let k = OUTPUTS.with(|n| {
        let mut n = n.borrow_mut();
        *n += 1;
        *n
    });
    if fault(Fault::Write, k) {
        let _ = std::fs::remove_file(tmp);
        return Err(Error::io(
            dest,
            std::io::Error::other("injected write fault (HYDROFIT_FAULT)"),
        ));
    }
    let deferred: bool = match crate::session::with(|s| {
        if !s.context.defer {
            return Ok(false);
        }
        // Two outputs of one command at one path (`simulate -o t.png`, whose plot is
        // t.png too): the command fails and nothing is put in place.
        let same = |d: &PathBuf| d == dest || same_file(d, dest);
        if s.pending.iter().any(|(_, d)| same(d)) {
            let _ = std::fs::remove_file(tmp);
            return Err(Error::invalid(
                    dest,
                    None,
                    "two outputs of this command would be this one file (an option's path is another's, or its derived file): choose distinct output paths",
                ));
        }
        s.pending.push((tmp.to_path_buf(), dest.to_path_buf()));
        Ok(true)
    }) {
        Some(r) => r?,
        None => false,
    };
    if !deferred {
        std::fs::rename(tmp, dest).map_err(|e| {
            let _ = std::fs::remove_file(tmp);
            Error::io(dest, e)
        })?;
    }
    Ok(())
}

thread_local! {
    /// Outputs finished by this process, for [`Fault::Write`].
    static OUTPUTS: std::cell::RefCell<usize> = const { std::cell::RefCell::new(0) };
}

/// The temporary beside `path` that this process writes it through: `.NAME.tmp-PID` plus
/// `suffix`; stale temporaries of dead processes in that folder are removed first.
pub fn temporary(path: &Path, suffix: &str) -> PathBuf {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    remove_stale_temporaries(parent);
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    parent.join(format!(".{name}.tmp-{}{suffix}", std::process::id()))
}

/// Remove `.NAME.tmp-PID...` files of processes that no longer run from `dir` (where the
/// system lists its processes in `/proc`; once per folder and process).
fn remove_stale_temporaries(dir: &Path) {
    let proc = Path::new("/proc/self");
    if !proc.exists() || !CLEANED.with(|c| c.borrow_mut().insert(dir.to_path_buf())) {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let me = std::process::id();
    let entries: Vec<_> = entries.flatten().collect();
    let dead = |pid: u32| pid != me && !Path::new(&format!("/proc/{pid}")).exists();
    // A killed commit's journal first: its temporaries are finished outputs.
    for e in &entries {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(tail) = name.strip_prefix(JOURNAL) else {
            continue;
        };
        let (pid, part) = match tail.strip_suffix(".part") {
            Some(p) => (p, true),
            None => (tail, false),
        };
        match pid.parse::<u32>() {
            Ok(pid) if dead(pid) && part => {
                let _ = std::fs::remove_file(e.path());
            }
            Ok(pid) if dead(pid) => roll_forward(&e.path()),
            _ => {}
        }
    }
    for e in entries {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(pid) = stale_pid(&name) else {
            continue;
        };
        if dead(pid) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// The process id in a temporary's name `.NAME.tmp-PID` or `.NAME.tmp-PID.png`.
fn stale_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?;
    let (_, tail) = rest.rsplit_once(".tmp-")?;
    let digits = tail.strip_suffix(".png").unwrap_or(tail);
    digits.parse().ok()
}

/// Check a command's outputs before any work: each as [`check_output`] does (not an input
/// read so far, not a link, folder or special file), and no two of them one file. A command
/// calls it once its inputs are read and its output paths known, so that a collision fails
/// at once rather than after minutes of computing.
pub fn plan_outputs(paths: &[&Path]) -> Result<()> {
    for (k, p) in paths.iter().enumerate() {
        check_output(p)?;
        if paths[..k].iter().any(|q| q == p || same_file(q, p)) {
            return Err(Error::invalid(
                p,
                None,
                "two outputs of this command would be this one file (an option's path is another's, or its derived file): choose distinct output paths",
            ));
        }
    }
    Ok(())
}

/// Create the output folder `dir` and its parents, refusing by name a part of the path that
/// exists and is not a folder (`-o man` where `man` is a file), instead of the system's
/// "File exists".
pub fn create_folder(dir: &Path) -> Result<()> {
    let mut at = Some(dir);
    while let Some(p) = at.filter(|p| !p.as_os_str().is_empty()) {
        match std::fs::metadata(p) {
            Ok(m) if m.is_dir() => break,
            Ok(_) => return Err(Error::invalid(
                p,
                None,
                "exists and is not a folder: expected a folder (or no file) here for the outputs",
            )),
            Err(_) => at = p.parent(),
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))
}

/// Write `bytes` to `path` atomically, creating the parent folder if needed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    check_output(path)?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    create_folder(parent)?;
    let tmp = temporary(path, "");
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::io(path, e));
    }
    finish_output(&tmp, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_temporaries_are_recognised_by_their_process_id() {
        assert_eq!(stale_pid(".fit-report.md.tmp-4242"), Some(4242));
        assert_eq!(stale_pid(".overview.png.tmp-17.png"), Some(17));
        assert_eq!(stale_pid("fit-report.md"), None);
        assert_eq!(stale_pid(".x.tmp-abc"), None);
    }

    #[test]
    fn a_failing_deferred_command_leaves_nothing_and_an_input_is_never_an_output() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.txt"), dir.path().join("b.txt"));
        std::fs::write(&b, "old").unwrap();
        let r: Result<()> = guarded(Context::deferring(), || {
            write_atomic(&a, b"new a")?;
            write_atomic(&b, b"new b")?;
            Err(Error::invalid(&a, None, "fails after writing"))
        });
        assert!(r.is_err());
        assert!(!a.exists());
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "old");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().flatten().collect();
        assert_eq!(names.len(), 1, "temporaries left: {names:?}");
        // The same command succeeding puts both in place.
        guarded(Context::deferring(), || {
            write_atomic(&a, b"new a")?;
            write_atomic(&b, b"new b")
        })
        .unwrap();
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "new b");
        // An input of the command is refused as an output, before anything is written.
        let e = guarded(Context::deferring(), || {
            note_input(&b);
            write_atomic(&b, b"clobbered")
        })
        .unwrap_err();
        assert!(e.to_string().contains("overwrite an input"), "{e}");
        assert_eq!(std::fs::read_to_string(&b).unwrap(), "new b");
    }
}
