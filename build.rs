//! The source identity of this build: SHA-256 over the sources of hydrofit and hydrosim and
//! the lock file, as `HYDROFIT_SOURCE_HASH`. The cache (`.hydrofit-cache/`) keys every entry
//! with it, so an entry written by other code is never read.

use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            files(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("manifest dir"));
    let mut all = Vec::new();
    for d in ["src", "hydrosim/src"] {
        files(&root.join(d), &mut all);
        println!("cargo:rerun-if-changed={d}");
    }
    for f in ["Cargo.lock", "Cargo.toml", "hydrosim/Cargo.toml"] {
        all.push(root.join(f));
        println!("cargo:rerun-if-changed={f}");
    }
    all.sort();
    let mut h = Sha256::new();
    for p in &all {
        let rel = p.strip_prefix(&root).unwrap_or(p);
        h.update(rel.to_string_lossy().as_bytes());
        h.update([0]);
        h.update(std::fs::read(p).unwrap_or_default());
        h.update([0]);
    }
    let hex: String = h.finalize().iter().map(|b| format!("{b:02x}")).collect();
    println!("cargo:rustc-env=HYDROFIT_SOURCE_HASH={hex}");
}
