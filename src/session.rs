//! The running command's session: the files it has read and the outputs it has yet to put in
//! place ([`crate::io::guarded`] opens and closes it). A leaf, so that the readers in
//! `error` and the writers in `io` can both reach it.

use std::cell::RefCell;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// What a guarded command has read and what it has yet to rename into place.
#[derive(Debug, Default)]
pub(crate) struct Session {
    /// The canonical paths of the files read.
    pub(crate) inputs: BTreeSet<PathBuf>,
    /// Temporary files and where they go, in the order written.
    pub(crate) pending: Vec<(PathBuf, PathBuf)>,
    /// Renames wait for the end of the command.
    pub(crate) defer: bool,
    /// Reads are not noted (a check ahead of the job, whose outputs may replace them).
    pub(crate) checking: bool,
}

thread_local! {
    pub(crate) static SESSION: RefCell<Option<Session>> = const { RefCell::new(None) };
    pub(crate) static CLEANED: RefCell<BTreeSet<PathBuf>> = const { RefCell::new(BTreeSet::new()) };
}

/// Note that the running command reads `path` (nothing outside [`crate::io::guarded`]).
pub fn note_input(path: &Path) {
    let Ok(c) = path.canonicalize() else { return };
    SESSION.with(|s| {
        if let Some(s) = s.borrow_mut().as_mut().filter(|s| !s.checking) {
            s.inputs.insert(c);
        }
    });
}

/// Run `f`, a check of inputs ahead of a job (`run` reads every scenario first), without
/// noting what it reads: the job itself may regenerate those files (the coefficient file a
/// scenario names) before it reads them again.
pub fn checking<T>(f: impl FnOnce() -> T) -> T {
    let set = |on: bool| {
        SESSION.with(|s| {
            if let Some(s) = s.borrow_mut().as_mut() {
                s.checking = on;
            }
        })
    };
    set(true);
    let out = f();
    set(false);
    out
}
