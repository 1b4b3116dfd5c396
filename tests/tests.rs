//! One integration-test harness (one binary to link): readers, batch loading, CLI, properties.

mod batch;
mod cli;
mod fit;
mod props;
mod readers;
mod tables;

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
