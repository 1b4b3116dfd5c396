//! The running command's session: the files it has read and the outputs it has yet to put in
//! place ([`crate::io::guarded`] opens and closes it). A leaf, so that the readers in
//! `error` and the writers in `io` can both reach it.
//!
//! The session is one value shared by every thread that works for the command: the thread
//! that opens it holds it, and [`map`] (the crate's only way of running work on other
//! threads) hands it to each worker for as long as the worker runs the command's items. A
//! reader on a worker thread notes its file and a writer there has its output deferred, as on
//! the command's own thread; no work escapes the guard by running elsewhere. The session
//! carries the command's [`Context`] (deferred renames, progress bars, the cache folder),
//! which the command line sets once: nothing else in the crate holds process-wide state.

use std::cell::RefCell;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};

/// What the command line decides for one command, and so for every thread working for it:
/// the context a guarded command runs in ([`crate::io::guarded`]). Work outside a guarded
/// command (a library caller's) runs with none: renames at once, no bars, no cache.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Context {
    /// Every rename waits for the command's success (all or nothing).
    pub defer: bool,
    /// Progress bars are drawn on stderr (when it is a terminal): `--quiet` is `false`.
    pub progress: bool,
    /// The cache of extracted runs and fits (`None`: neither read nor written).
    pub cache_dir: Option<PathBuf>,
}

impl Context {
    /// All or nothing (every rename waits for success), no bars, no cache: a library
    /// caller's guarded work.
    pub fn deferring() -> Context {
        Context {
            defer: true,
            ..Context::default()
        }
    }
}

/// What a guarded command has read and what it has yet to rename into place.
#[derive(Debug, Default)]
pub(crate) struct Session {
    /// The canonical paths of the files read.
    pub(crate) inputs: BTreeSet<PathBuf>,
    /// Temporary files and where they go, in the order written.
    pub(crate) pending: Vec<(PathBuf, PathBuf)>,
    /// What the command line decided for the command.
    pub(crate) context: Context,
    /// Reads are not noted (a check ahead of the job, whose outputs may replace them).
    pub(crate) checking: bool,
}

/// A command's session as the threads working for it share it.
#[derive(Debug, Clone)]
pub struct Handle(Arc<Mutex<Session>>);

impl Handle {
    fn lock(&self) -> MutexGuard<'_, Session> {
        // A worker that panicked holding the lock left a session that is still whole (every
        // change is one insert or push): take it as it is.
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }
}

thread_local! {
    static SESSION: RefCell<Option<Handle>> = const { RefCell::new(None) };
    pub(crate) static CLEANED: RefCell<BTreeSet<PathBuf>> = const { RefCell::new(BTreeSet::new()) };
}

/// Open a session on this thread (the start of a guarded command).
pub(crate) fn open(context: Context) {
    let h = Handle(Arc::new(Mutex::new(Session {
        context,
        ..Session::default()
    })));
    SESSION.with(|s| *s.borrow_mut() = Some(h));
}

/// Close this thread's session and return what it holds (empty when none was open).
pub(crate) fn close() -> Session {
    let h = SESSION.with(|s| s.borrow_mut().take());
    h.map(|h| std::mem::take(&mut *h.lock()))
        .unwrap_or_default()
}

/// `f` on the session of this thread, `None` when no command is guarded here.
pub(crate) fn with<T>(f: impl FnOnce(&mut Session) -> T) -> Option<T> {
    let h = SESSION.with(|s| s.borrow().clone())?;
    let mut guard = h.lock();
    Some(f(&mut guard))
}

/// Whether the running command draws progress bars (none outside a guarded command).
pub fn progress_shown() -> bool {
    with(|s| s.context.progress).unwrap_or(false)
}

/// The running command's cache folder (none outside a guarded command, or with
/// `--no-cache`).
pub fn cache_dir() -> Option<PathBuf> {
    with(|s| s.context.cache_dir.clone()).flatten()
}

/// The session of this thread, to hand to a thread that works for the same command.
pub fn current() -> Option<Handle> {
    SESSION.with(|s| s.borrow().clone())
}

/// Run `f` on this thread as part of the command whose session is `h` (none: of no
/// command), then put back what this thread had.
pub fn within<T>(h: Option<&Handle>, f: impl FnOnce() -> T) -> T {
    let before = SESSION.with(|s| std::mem::replace(&mut *s.borrow_mut(), h.cloned()));
    // Put the previous session back even when `f` panics, so that a caught panic on a
    // pool's thread does not leave the command's session behind on it.
    struct Restore(Option<Option<Handle>>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let before = self.0.take().flatten();
            SESSION.with(|s| *s.borrow_mut() = before);
        }
    }
    let _restore = Restore(Some(before));
    f()
}

/// `f(k, &items[k])` for every item on `threads` threads, in the items' order
/// (`hydrosim::threads::map`), each item run within the calling thread's session.
pub fn map<T: Sync, R: Send>(
    items: &[T],
    threads: usize,
    f: impl Fn(usize, &T) -> R + Sync,
) -> Vec<R> {
    let h = current();
    hydrosim::threads::map(items, threads, |k, x| within(h.as_ref(), || f(k, x)))
}

/// Note that the running command reads `path` (nothing outside [`crate::io::guarded`]).
pub fn note_input(path: &Path) {
    if current().is_none() {
        return;
    }
    let Ok(c) = path.canonicalize() else { return };
    with(|s| {
        if !s.checking {
            s.inputs.insert(c);
        }
    });
}

/// Run `f`, a check of inputs ahead of a job (`run` reads every scenario first), without
/// noting what it reads: the job itself may regenerate those files (the coefficient file a
/// scenario names) before it reads them again.
pub fn checking<T>(f: impl FnOnce() -> T) -> T {
    with(|s| s.checking = true);
    let out = f();
    with(|s| s.checking = false);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reader and a writer on worker threads are the command's: the file read is noted and
    /// the output waits for the command's end, where the session on the command's thread
    /// finds both.
    #[test]
    fn work_on_other_threads_belongs_to_the_command() {
        let dir = tempfile::tempdir().unwrap();
        let files: Vec<PathBuf> = (0..8).map(|k| dir.path().join(format!("in{k}"))).collect();
        for f in &files {
            std::fs::write(f, "x").unwrap();
        }
        let out = dir.path().join("out.txt");
        let seen = crate::io::guarded(Context::deferring(), || {
            map(&files, 4, |_, f| note_input(f));
            map(&[0], 2, |_, _| crate::io::write_atomic(&out, b"written"))
                .pop()
                .unwrap()?;
            // Deferred: not in place before the command ends.
            assert!(!out.exists());
            Ok(with(|s| s.inputs.len()).unwrap())
        })
        .unwrap();
        assert_eq!(seen, files.len());
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "written");
        // The workers gave the session back: nothing is guarded once the command is over.
        assert!(current().is_none());
        map(&files, 4, |_, _| assert!(current().is_none()));
    }

    /// The command line's context reaches every thread of the command and no further.
    #[test]
    fn the_context_is_the_commands_on_every_thread() {
        let context = Context {
            defer: false,
            progress: true,
            cache_dir: Some(PathBuf::from("/tmp/a-cache")),
        };
        let seen = crate::io::guarded(context.clone(), || {
            Ok(map(&[0, 1, 2, 3], 2, |_, _| {
                (cache_dir(), progress_shown())
            }))
        })
        .unwrap();
        assert!(seen.iter().all(|s| *s == (context.cache_dir.clone(), true)));
        assert_eq!((cache_dir(), progress_shown()), (None, false));
    }

    /// An input read on a worker thread is refused as an output of the same command.
    #[test]
    fn an_input_read_on_a_worker_is_not_overwritten() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("input.txt");
        std::fs::write(&f, "input").unwrap();
        let e = crate::io::guarded(Context::deferring(), || {
            map(&[0, 1], 2, |_, _| note_input(&f));
            crate::io::write_atomic(&f, b"clobbered")
        })
        .unwrap_err();
        assert!(e.to_string().contains("overwrite an input"), "{e}");
        assert_eq!(std::fs::read_to_string(&f).unwrap(), "input");
    }
}
