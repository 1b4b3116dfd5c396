//! The cache of extracted runs (`.hydrofit-cache/` in the working folder, which `.gitignore`
//! lists): a run whose files, case and reading settings are unchanged is not parsed again.
//!
//! A run's key is the SHA-256 of the build's source hash (`build.rs`), the cache format, the
//! settings that affect reading and extraction (`velocity`, `[frame]`, `[moments]`,
//! `[columns]`, `[convergence]`, `[forces]`, `measured`), the case (rudder angle, axis,
//! direction, speed, combined motion) and every file the run may read (its files and their
//! continuation files) by name and SHA-256. The entry holds the extracted values (the whole
//! `Sample` but its case); the parsed histories are not kept, since nothing after the
//! extraction reads them. An entry is JSON with its key and the SHA-256 of its payload: one
//! that does not parse, names another key or fails its checksum is ignored and rewritten,
//! never trusted. Writes go to a unique temporary name and are renamed, so concurrent
//! commands never read half an entry; a failed write only loses the entry (and its
//! temporary file).
//!
//! Entries live in a folder per build (the first 16 hex digits of its source hash): no
//! other build can ever hit them, since every key holds the source hash. The first write of
//! a command sweeps the cache: other builds' folders untouched for [`STALE_BUILD_DAYS`] days,
//! entries of the flat layout before the folders, and temporary files a killed command left
//! over an hour ago are removed. So the cache holds the builds in use, not every build ever
//! run.

use super::config::BatchConfig;
use super::convergence::WindowStats;
use super::files::DirIndex;
use super::manifest::Case;
use super::sample::{sha256_hex, InputFile, RunFormat, Sample, Segment, Status};
use crate::error::{Error, Result};
use hydrosim::frame::Vec3;
use serde::{Deserialize, Serialize};
use std::cell::Cell;
use std::path::{Path, PathBuf};

/// The schema of an entry.
const SCHEMA: &str = "hydrofit.cache";
/// Bumped when an entry's payload changes shape.
const FORMAT: u32 = 1;
/// The source identity of this build.
pub const SOURCE_HASH: &str = env!("HYDROFIT_SOURCE_HASH");

thread_local! {
    static PARSES: Cell<usize> = const { Cell::new(0) };
}

/// Refuse a cache folder path that exists and is not a folder (after following links),
/// naming what it is: the cache would otherwise be silently off.
pub fn check_dir(dir: &Path) -> Result<()> {
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => Ok(()),
        Ok(_) => Err(Error::invalid(
            dir,
            None,
            "--cache-dir: expected a folder (or a path that does not exist yet), found a file or a special file; give a folder or --no-cache",
        )),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            if std::fs::symlink_metadata(dir).is_ok() {
                return Err(Error::invalid(
                    dir,
                    None,
                    "--cache-dir: a symbolic link to nothing, expected a folder",
                ));
            }
            Ok(())
        }
        Err(e) => Err(Error::io(dir, e)),
    }
}

/// The cache folder of the running command, if any (its context's: the command line sets
/// it; none outside a command, where `load_in` and `fit_cached_in` take one explicitly).
pub fn dir() -> Option<PathBuf> {
    crate::session::cache_dir()
}

/// Runs parsed (extracted from their files, not read from the cache) on this thread so far.
pub fn parses() -> usize {
    PARSES.with(Cell::get)
}

/// Count one parse.
pub(super) fn count_parse() {
    PARSES.with(|p| p.set(p.get() + 1));
}

/// An entry on disk.
#[derive(Serialize, Deserialize)]
struct Entry {
    schema: String,
    key: String,
    sha256: String,
    payload: String,
}

/// Days after which another build's folder of entries is removed.
pub const STALE_BUILD_DAYS: u64 = 7;

/// This build's folder of entries in the cache `dir`.
pub fn build_dir(dir: &Path) -> PathBuf {
    dir.join(&SOURCE_HASH[..16.min(SOURCE_HASH.len())])
}

/// Whether `p` was last modified more than `age` ago.
fn older_than(p: &Path, age: std::time::Duration) -> bool {
    std::fs::metadata(p)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| t.elapsed().ok())
        .is_some_and(|e| e > age)
}

/// Whether `s` is `n` lower-case hex digits.
fn is_hex(s: &str, n: usize) -> bool {
    s.len() == n
        && s.bytes()
            .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
}

/// What the cache itself names a file: an entry `KEY.json`, or the temporary
/// `.KEY.PID.N.tmp` it is written through (KEY 64 hex digits).
#[derive(PartialEq)]
enum CacheFile {
    Entry,
    Temporary,
}

fn cache_file(name: &str) -> Option<CacheFile> {
    if name.strip_suffix(".json").is_some_and(|k| is_hex(k, 64)) {
        return Some(CacheFile::Entry);
    }
    let parts: Vec<&str> = name
        .strip_prefix('.')?
        .strip_suffix(".tmp")?
        .split('.')
        .collect();
    let numbers = |t: &&str| !t.is_empty() && t.bytes().all(|b| b.is_ascii_digit());
    (parts.len() == 3 && is_hex(parts[0], 64) && parts[1..].iter().all(numbers))
        .then_some(CacheFile::Temporary)
}

/// The files of folder `d` with what the cache names them (`None`: not the cache's).
fn files_of(d: &Path) -> Vec<(PathBuf, Option<CacheFile>)> {
    std::fs::read_dir(d)
        .map(|it| {
            it.flatten()
                .map(|e| (e.path(), cache_file(&e.file_name().to_string_lossy())))
                .collect()
        })
        .unwrap_or_default()
}

/// The start of every entry as [`write_entry`] serialises it (`schema` is its first field).
const ENTRY_PREFIX: &str = "{\"schema\":\"hydrofit.cache\",";

/// Whether the file at `p`, named as the cache names `kind`, was written by the cache: an
/// entry must parse with its schema, name the key of its file name and pass its payload's
/// checksum; a temporary (perhaps cut short by a kill) must be a regular file starting as
/// every entry starts. A file of the user's that only follows the naming is neither.
fn written_by_cache(p: &Path, kind: &CacheFile) -> bool {
    let regular = std::fs::symlink_metadata(p).is_ok_and(|m| m.file_type().is_file());
    // The cache's own files are not inputs of the command: read without noting them.
    let Some(bytes) = regular.then(|| hydrosim::input::read(p).ok()).flatten() else {
        return false;
    };
    match kind {
        CacheFile::Temporary => bytes.starts_with(ENTRY_PREFIX.as_bytes()),
        CacheFile::Entry => {
            let key = p.file_stem().map(|k| k.to_string_lossy().into_owned());
            serde_json::from_slice::<Entry>(&bytes).is_ok_and(|e| {
                e.schema == SCHEMA
                    && Some(&e.key) == key.as_ref()
                    && sha256_hex(e.payload.as_bytes()) == e.sha256
            })
        }
    }
}

/// Whether every file of folder `d` was written by the cache (and it holds no folder).
fn only_cache_files(d: &Path) -> bool {
    files_of(d)
        .iter()
        .all(|(p, k)| k.as_ref().is_some_and(|k| written_by_cache(p, k)))
}

/// Remove from the cache `dir` what no command can use any more (best effort): other
/// builds' folders untouched for [`STALE_BUILD_DAYS`] days, entries and temporary files of
/// the flat layout, and this build's temporary files older than an hour. Only files the
/// cache wrote are removed, by their content (an entry's checksum, a temporary's start;
/// see [`written_by_cache`]), and a build folder only when it holds nothing else, so a
/// `--cache-dir` pointed at a folder of the user's own files deletes none of them, even
/// those named like the cache's.
pub fn sweep(dir: &Path) {
    let day = std::time::Duration::from_secs(86_400);
    let hour = std::time::Duration::from_secs(3_600);
    let here = build_dir(dir);
    for (p, kind) in files_of(dir) {
        let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
        let is_dir = std::fs::symlink_metadata(&p).is_ok_and(|m| m.is_dir());
        if is_dir {
            let build = name.is_some_and(|n| is_hex(&n, 16));
            let stale = p != here && build && older_than(&p, day * STALE_BUILD_DAYS as u32);
            if stale && only_cache_files(&p) {
                let _ = std::fs::remove_dir_all(&p);
            }
        } else if kind.is_some_and(|k| written_by_cache(&p, &k)) {
            let _ = std::fs::remove_file(&p);
        }
    }
    for (p, kind) in files_of(&here) {
        let temporary = kind == Some(CacheFile::Temporary);
        if temporary && older_than(&p, hour) && written_by_cache(&p, &CacheFile::Temporary) {
            let _ = std::fs::remove_file(&p);
        }
    }
}

/// Read the payload stored under `key` in `dir`; `None` when absent or not to be trusted.
pub fn read_entry(dir: &Path, key: &str) -> Option<String> {
    let text =
        String::from_utf8(hydrosim::input::read(&build_dir(dir).join(format!("{key}.json"))).ok()?)
            .ok()?;
    let e: Entry = serde_json::from_str(&text).ok()?;
    (e.schema == SCHEMA && e.key == key && sha256_hex(e.payload.as_bytes()) == e.sha256)
        .then_some(e.payload)
}

/// The text of the entry that stores `payload` under `key`: its schema, key, the payload's
/// SHA-256 and the payload, as JSON.
pub fn entry_text(key: &str, payload: String) -> Option<String> {
    let e = Entry {
        schema: SCHEMA.into(),
        key: key.into(),
        sha256: sha256_hex(payload.as_bytes()),
        payload,
    };
    serde_json::to_string(&e).ok()
}

/// Store `payload` under `key` in `dir` (best effort).
pub fn write_entry(dir: &Path, key: &str, payload: String) {
    static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let Some(text) = entry_text(key, payload) else {
        return;
    };
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    if n == 0 {
        sweep(dir);
    }
    let here = build_dir(dir);
    let tmp = here.join(format!(".{key}.{}.{n}.tmp", std::process::id()));
    let stored = std::fs::create_dir_all(&here).is_ok()
        && std::fs::write(&tmp, text).is_ok()
        && std::fs::rename(&tmp, here.join(format!("{key}.json"))).is_ok();
    if !stored {
        let _ = std::fs::remove_file(&tmp);
    }
}

/// What the cache keeps of a run: its sample but the case.
#[derive(Serialize, Deserialize)]
struct Extracted {
    format: RunFormat,
    inputs: Vec<InputFile>,
    velocity: Vec3,
    rates: Vec3,
    tau: [f64; 6],
    uncertainty: [f64; 6],
    precision: [f64; 6],
    measured: [bool; 6],
    stats: [WindowStats; 6],
    rel_half_range: f64,
    rel_drift: f64,
    rel_uncertainty: f64,
    status: Status,
    notes: Vec<String>,
    segment: Segment,
    parts: Vec<super::sample::LoadParts>,
}

/// SHA-256 (hex) of a file's bytes, read 1 MiB at a time (a 10^6-row history is never
/// held whole for its key).
fn sha256_of_file(p: &Path) -> Result<String> {
    use sha2::Digest;
    use std::io::Read;
    let mut f = crate::error::open_input(p)?;
    let mut h = sha2::Sha256::new();
    let mut buf = vec![0u8; 1 << 20];
    loop {
        match f.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => h.update(&buf[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(Error::io(p, e)),
        }
    }
    Ok(super::sample::hex(&h.finalize()))
}

/// The key of a run (see the module's comment); reads and hashes its files.
pub(super) fn key(
    dir: &Path,
    case: &Case,
    cfg: &BatchConfig,
    index: &mut DirIndex,
) -> Result<String> {
    let mut files = Vec::new();
    for p in &case.files {
        if p.is_dir() {
            // An OpenFOAM case folder: every force file it reads.
            files.extend(super::solvers::folder_files(p, cfg)?);
            continue;
        }
        files.push(p.clone());
        files.extend(index.continuation_files(p));
    }
    let mut hashed = Vec::new();
    for p in &files {
        let rel = p
            .strip_prefix(dir)
            .unwrap_or(p)
            .to_string_lossy()
            .into_owned();
        hashed.push((rel, sha256_of_file(p)?));
    }
    let m = &case.motion;
    let k = serde_json::json!({
        "source": SOURCE_HASH,
        "format": FORMAT,
        "settings": {
            "velocity": cfg.velocity,
            "frame": cfg.frame,
            "moments": cfg.moments,
            "columns": cfg.columns,
            "convergence": cfg.convergence,
            "forces": cfg.forces,
            // Coefficient files become forces at these reference values and density.
            "openfoam": cfg.openfoam,
            "density_kg_m3": cfg.density_kg_m3,
            "measured": cfg.measured,
        },
        "case": [case.rudder_deg, case.axis.index() as f64, case.direction.sign(), case.speed_mps,
                 m.drift_deg, m.attack_deg, m.yaw_rate_rad_s, m.pitch_rate_rad_s],
        "files": hashed,
    });
    Ok(sha256_hex(k.to_string().as_bytes()))
}

/// The cached sample of `case` under `key`, if there is a trusted one.
pub(super) fn get(dir: &Path, key: &str, case: &Case) -> Option<Sample> {
    let x: Extracted = serde_json::from_str(&read_entry(dir, key)?).ok()?;
    Some(Sample {
        case: case.clone(),
        format: x.format,
        inputs: x.inputs,
        velocity: x.velocity,
        rates: x.rates,
        tau: x.tau,
        uncertainty: x.uncertainty,
        precision: x.precision,
        measured: x.measured,
        stats: x.stats,
        rel_half_range: x.rel_half_range,
        rel_drift: x.rel_drift,
        rel_uncertainty: x.rel_uncertainty,
        status: x.status,
        notes: x.notes,
        segment: x.segment,
        origin: None,
        parts: x.parts,
    })
}

/// Store a run's sample under `key`.
pub(super) fn put(dir: &Path, key: &str, s: &Sample) {
    let x = Extracted {
        format: s.format,
        inputs: s.inputs.clone(),
        velocity: s.velocity,
        rates: s.rates,
        tau: s.tau,
        uncertainty: s.uncertainty,
        precision: s.precision,
        measured: s.measured,
        stats: s.stats,
        rel_half_range: s.rel_half_range,
        rel_drift: s.rel_drift,
        rel_uncertainty: s.rel_uncertainty,
        status: s.status,
        notes: s.notes.clone(),
        segment: s.segment.clone(),
        parts: s.parts.clone(),
    };
    if let Ok(text) = serde_json::to_string(&x) {
        write_entry(dir, key, text);
    }
}
