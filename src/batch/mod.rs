//! A CFD batch: manifest, configuration, grid completeness, converged values and the
//! transforms to the body frame, giving one [`Sample`] per run.
//!
//! Transforms (ARCHITECTURE.md, "Frames"): forces and moments are rotated from the CFD frame to the
//! SNAME body frame by the signed permutation of `batch.toml`, and moments are moved from the
//! report's moment centre C to CO: `M_CO = M_C + (r_C - r_CO) x F` with `r_CO = 0`. The body
//! velocity relative to the water is minus the inflow (unless the manifest gives it directly).

pub mod cache;
pub mod columns;
pub mod config;
pub mod convergence;
mod extract;
pub mod files;
pub mod frame;
mod histories;
mod judge;
pub mod manifest;
pub mod motion;
mod sample;
mod segment;
mod solvers;
pub mod table;

use crate::error::{Error, Result};
use config::BatchConfig;
use files::DirIndex;
use hydrosim::frame::ForceComponent;
use hydrosim::hull::Hull;
use manifest::{Case, CaseKey};
use sample::hash_file;
pub use sample::{sha256_hex, InputFile, LoadParts, RunFormat, Sample, Segment, Status, StepFound};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// A loaded batch.
#[derive(Debug, Clone)]
pub struct Batch {
    /// The batch folder.
    pub dir: PathBuf,
    /// The configuration (defaults where `batch.toml` is absent or silent).
    pub config: BatchConfig,
    /// SHA-256 of `cases.csv` and of `batch.toml` when present.
    pub meta_inputs: Vec<InputFile>,
    /// One sample per manifest row, in manifest order.
    pub samples: Vec<Sample>,
    /// Grid completeness against the expected grid.
    pub grid: GridReport,
    /// The hull of `[added_mass] hull` (the report's cylinder when absent).
    pub hull: Hull,
}

/// Grid completeness: runs missing from, and runs outside, the expected grid.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GridReport {
    /// Expected runs with no manifest row.
    pub missing: Vec<CaseKey>,
    /// Manifest runs not in the expected grid.
    pub extra: Vec<CaseKey>,
    /// Number of runs the expected grid has.
    pub expected: usize,
}

impl Batch {
    /// Whether body component `c` is measured by the batch.
    pub fn is_measured(&self, c: ForceComponent) -> bool {
        self.config.is_measured(c)
    }

    /// Samples with the given status.
    pub fn with_status(&self, s: Status) -> impl Iterator<Item = &Sample> {
        self.samples.iter().filter(move |x| x.status == s)
    }
}

/// Load a batch folder: manifest, optional `batch.toml`, every run, grid completeness.
pub fn load(dir: &Path) -> Result<Batch> {
    load_with(dir, false)
}

/// [`load`], accepting missing runs when `allow_partial` is set (as `[grid] allow_partial`
/// in `batch.toml` does), through the cache the command line chose ([`cache::dir`]).
pub fn load_with(dir: &Path, allow_partial: bool) -> Result<Batch> {
    load_in(dir, allow_partial, cache::dir().as_deref())
}

/// [`load_with`] through the cache folder `cache_dir` (`None`: every run parsed).
pub fn load_in(dir: &Path, allow_partial: bool, cache_dir: Option<&Path>) -> Result<Batch> {
    let toml_path = dir.join("batch.toml");
    let mut meta_inputs = Vec::new();
    // Absent means the defaults; anything else at that name (a folder, a FIFO, a dangling
    // link) is refused rather than taken as absent, which would silently use the defaults.
    let present = std::fs::symlink_metadata(&toml_path).is_ok();
    if present {
        crate::error::check_regular(&toml_path)?;
    }
    let mut config = if present {
        meta_inputs.push(hash_file(dir, &toml_path)?);
        BatchConfig::read(&toml_path)?
    } else {
        BatchConfig::default()
    };
    config.grid.allow_partial |= allow_partial;
    let mut index = DirIndex::new();
    let cases = manifest::read_with(dir, &mut index)?;
    meta_inputs.insert(0, hash_file(dir, &dir.join("cases.csv"))?);
    let grid = check_grid(&cases, &config);
    if !grid.missing.is_empty() && !config.grid.allow_partial {
        let list: Vec<String> = grid.missing.iter().take(10).map(|k| k.describe()).collect();
        return Err(Error::invalid(
            dir.join("cases.csv"),
            None,
            format!(
                "{} of the {} expected runs are missing ({}{}); set [grid] allow_partial = true \
                 in batch.toml, or pass --allow-partial, to accept a partial batch",
                grid.missing.len(),
                grid.expected,
                list.join("; "),
                if grid.missing.len() > 10 { "; ..." } else { "" }
            ),
        ));
    }
    let frame = config.frame_map(&toml_path)?;
    let hull = match &config.added_mass.hull {
        None => Hull::default(),
        Some(name) => {
            let path = dir.join(name);
            meta_inputs.push(hash_file(dir, &path)?);
            let hull = Hull::read(&path).map_err(|e| {
                Error::format(e.file.as_deref().unwrap_or(&path), e.line, e.message)
            })?;
            hull.input_files(&path)
                .iter()
                .for_each(|f| crate::io::note_input(f));
            // The offsets files it names are inputs too.
            let folder = path.parent().unwrap_or(dir);
            for p in &hull.pieces {
                if let hydrosim::hull::Piece::Offsets { file: Some(f), .. } = p {
                    meta_inputs.push(hash_file(dir, &folder.join(f))?);
                }
            }
            hull
        }
    };
    // The trend test's critical value (normal, two-sided), once for the batch.
    let z_trend = crate::stats::t_critical(config.convergence.trend_alpha, 1e6);
    let how = Extraction {
        dir,
        config: &config,
        frame: &frame,
        z_trend,
        cache_dir,
    };
    let samples = extract_all(&cases, &how, &index)?;
    Ok(Batch {
        dir: dir.to_path_buf(),
        config,
        meta_inputs,
        samples,
        grid,
        hull,
    })
}

/// What extracting a batch's runs shares.
struct Extraction<'a> {
    dir: &'a Path,
    config: &'a BatchConfig,
    frame: &'a frame::FrameMap,
    z_trend: f64,
    cache_dir: Option<&'a Path>,
}

/// Every run's sample, in manifest order, over the cores (each run on its own, so the
/// samples do not depend on the thread count; each thread with its own copy of the folder
/// index): at most one run per thread in flight, so memory is bounded by the threads, not
/// the batch. The first failing run in manifest order is the error. Each worker runs within
/// the command's session, so its readers (and, for a run served from the cache, the hashing
/// of its key) note the runs' files as inputs of the command.
fn extract_all(cases: &[Case], how: &Extraction, index: &DirIndex) -> Result<Vec<Sample>> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, cases.len().max(1));
    let bar = crate::progress::Progress::new("ingest", cases.len(), "runs");
    let session = crate::session::current();
    let mut done: Vec<(usize, Result<(Sample, bool)>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let (mut index, bar, session) = (index.clone(), &bar, session.as_ref());
                scope.spawn(move || {
                    crate::session::within(session, || {
                        let mine = cases.iter().enumerate().skip(t).step_by(threads);
                        mine.map(|(k, c)| {
                            let r = extract_cached(c.clone(), how, &mut index);
                            bar.tick();
                            (k, r)
                        })
                        .collect::<Vec<_>>()
                    })
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("an extraction thread panicked"))
            .collect()
    });
    bar.finish();
    done.sort_by_key(|(k, _)| *k);
    let mut samples = Vec::with_capacity(done.len());
    for (_, r) in done {
        let (s, parsed) = r?;
        if parsed {
            cache::count_parse();
        }
        samples.push(s);
    }
    Ok(samples)
}

/// One run's sample from the cache when it holds a trusted entry for the run's key, else
/// extracted from its files (and stored); whether it was parsed.
fn extract_cached(case: Case, how: &Extraction, index: &mut DirIndex) -> Result<(Sample, bool)> {
    let Extraction {
        dir,
        config,
        frame,
        z_trend,
        cache_dir,
    } = *how;
    let Some(cdir) = cache_dir else {
        return Ok((
            extract::extract(dir, case, config, frame, index, z_trend)?,
            true,
        ));
    };
    let key = cache::key(dir, &case, config, index)?;
    if let Some(s) = cache::get(cdir, &key, &case) {
        return Ok((s, false));
    }
    let s = extract::extract(dir, case, config, frame, index, z_trend)?;
    cache::put(cdir, &key, &s);
    Ok((s, true))
}

/// Compare the manifest with the expected grid.
pub fn check_grid(cases: &[Case], cfg: &BatchConfig) -> GridReport {
    let g = &cfg.grid;
    let mut expected = BTreeSet::new();
    for &r in &g.rudder_deg {
        for a in &g.axes {
            for d in &g.directions {
                for &s in &g.speeds_mps {
                    expected.insert(CaseKey::new(r, *a, *d, s));
                }
            }
        }
    }
    // The grid is the single-axis runs'; combined-motion runs are beside it.
    let have: BTreeSet<CaseKey> = cases
        .iter()
        .filter(|c| !c.motion.is_combined())
        .map(|c| c.key())
        .collect();
    GridReport {
        missing: expected.difference(&have).copied().collect(),
        extra: have.difference(&expected).copied().collect(),
        expected: expected.len(),
    }
}
