//! The histories of runs from solvers other than Fluent: OpenFOAM force files and case
//! folders (`crate::openfoam`) and STAR-CCM+ exports (`crate::starccm`), told apart from
//! Fluent's by their content. Each becomes the same per-component [`History`] as a Fluent
//! file, so the same judgement and fits follow; OpenFOAM's pressure, viscous and porous
//! parts are kept beside the totals for the samples table.

use super::columns::{self, COMPONENTS};
use super::config::BatchConfig;
use super::files::DirIndex;
use super::histories::{self, Histories, History, PartHistories};
use super::sample::{input_file, InputFile, RunFormat};
use crate::error::{Error, Result};
use crate::openfoam::{self, case, coefficients::References, FoamFile, Layout};
use crate::starccm::{self, StarFile};
use sha2::Digest;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Which solver wrote a file, from its first 64 KiB.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Solver {
    /// An OpenFOAM force, moment or coefficient file.
    OpenFoam,
    /// A STAR-CCM+ export.
    Star(starccm::Kind),
}

/// The solver of the file at `path` when it is not Fluent's, `None` otherwise (and when it
/// cannot be read: the Fluent readers then give the error).
fn sniff(path: &Path) -> Option<Solver> {
    let head = crate::error::read_head(path, 1 << 16)?;
    if openfoam::sniff(&head) {
        return Some(Solver::OpenFoam);
    }
    starccm::sniff(&head).map(Solver::Star)
}

/// Read one entry of a run (an OpenFOAM case folder, an OpenFOAM file, a STAR-CCM+ export,
/// or a Fluent file with its continuation files) into the histories it holds.
pub(super) fn read_part(
    dir: &Path,
    path: &Path,
    file: usize,
    cfg: &BatchConfig,
    index: &mut DirIndex,
    inputs: &mut Vec<InputFile>,
) -> Result<(RunFormat, Histories)> {
    if path.is_dir() {
        let files = folder_files(path, cfg)?;
        return read_openfoam(dir, &files, file, cfg, path, inputs);
    }
    match sniff(path) {
        Some(Solver::OpenFoam) => {
            read_openfoam(dir, &[path.to_path_buf()], file, cfg, path, inputs)
        }
        Some(Solver::Star(kind)) => read_star(dir, path, kind, file, cfg, inputs),
        None => histories::read_part(dir, path, file, cfg, index, inputs),
    }
}

/// The settings of OpenFOAM's readers from `batch.toml`.
fn foam_settings(cfg: &BatchConfig) -> case::Settings {
    let of = &cfg.openfoam;
    case::Settings {
        object: of.object.clone(),
        references: References {
            mag_u_inf_mps: of.mag_u_inf_mps,
            l_ref_m: of.l_ref_m,
            a_ref_m2: of.a_ref_m2,
        },
        density_kg_m3: cfg.density_kg_m3,
    }
}

/// The files a run's entry reads when it is an OpenFOAM case folder, in the order they
/// were written.
pub(super) fn folder_files(folder: &Path, cfg: &BatchConfig) -> Result<Vec<PathBuf>> {
    case::run_files(folder, cfg.openfoam.object.as_deref())
}

/// Read one file, hashing its bytes into `inputs`.
fn read_hashed(dir: &Path, p: &Path, inputs: &mut Vec<InputFile>) -> Result<Vec<u8>> {
    let bytes = crate::error::read_bytes(p)?;
    inputs.push(input_file(dir, p, &sha2::Sha256::digest(&bytes)));
    Ok(bytes)
}

/// The histories of OpenFOAM files (one file, or a case folder's files).
fn read_openfoam(
    dir: &Path,
    paths: &[PathBuf],
    file: usize,
    cfg: &BatchConfig,
    run_path: &Path,
    inputs: &mut Vec<InputFile>,
) -> Result<(RunFormat, Histories)> {
    let mut files = Vec::with_capacity(paths.len());
    let mut format = RunFormat::OpenFoamForces;
    for p in paths {
        let bytes = read_hashed(dir, p, inputs)?;
        let f: FoamFile = openfoam::parse_bytes(&bytes, p)?;
        if f.layout == Layout::Coefficients {
            format = RunFormat::OpenFoamCoefficients;
        }
        files.push((p.clone(), f));
    }
    let fh = case::history(files, &foam_settings(cfg), run_path)?;
    let reach = hydrosim::hull::MAX_REACH_M;
    if let Some(c) = fh.centre.filter(|c| c.iter().any(|x| x.abs() > reach)) {
        return Err(Error::format(
            run_path,
            None,
            format!(
                "its CofR {c:?} is not within {reach} m of the CFD origin: expected metres (millimetres?)"
            ),
        ));
    }
    let mut h = Histories {
        centre: fh.centre,
        notes: fh.notes,
        ..Histories::default()
    };
    let start = if cfg.convergence.skip_initial {
        fh.time.iter().take_while(|&&t| t == 0.0).count()
    } else {
        0
    };
    if fh.time.len() <= start {
        return Err(Error::format(
            run_path,
            None,
            "no data rows after the initial field",
        ));
    }
    let x: Arc<[f64]> = fh.time[start..].into();
    // The columns are moved into the histories, the initial rows drained in place.
    let history = |mut y: Vec<f64>| {
        y.drain(..start);
        History {
            x: x.clone(),
            y,
            file,
            flow_time: true,
            ..History::default()
        }
    };
    for (c, t) in fh.totals.into_iter().enumerate() {
        if let Some(y) = t {
            h.comps[c] = Some(history(y));
            h.seen.push(format!("total {}", COMPONENTS[c]));
        }
    }
    for (part, comps) in fh.parts {
        let comps = comps.map(|y| y.map(history));
        h.parts.push(PartHistories { part, comps });
    }
    Ok((format, h))
}

/// The histories of a STAR-CCM+ export: its columns (or reports) matched to components by
/// name, as a Fluent report file's are.
fn read_star(
    dir: &Path,
    path: &Path,
    kind: starccm::Kind,
    file: usize,
    cfg: &BatchConfig,
    inputs: &mut Vec<InputFile>,
) -> Result<(RunFormat, Histories)> {
    let bytes = read_hashed(dir, path, inputs)?;
    let star = starccm::parse_bytes(&bytes, kind, path)?;
    let names = match &star {
        StarFile::Monitors(m) => m.names.clone(),
        StarFile::Summary(s) => s.names.clone(),
    };
    let map = columns::find_columns(&names, cfg.columns.as_array(), path)?;
    let mut h = Histories {
        seen: names,
        ..Histories::default()
    };
    match star {
        StarFile::Monitors(m) => {
            let x: Arc<[f64]> = m.index.into();
            for (comp, cols) in map.iter().enumerate() {
                let Some(y) = summed(&m.values, cols, path, comp)? else {
                    continue;
                };
                h.comps[comp] = Some(History {
                    x: x.clone(),
                    y,
                    file,
                    flow_time: m.time_index,
                    ..History::default()
                });
            }
            if let Some(l) = m.truncated_line {
                h.notes
                    .push(format!("truncated last row at line {l} dropped"));
            }
            Ok((RunFormat::StarMonitors, h))
        }
        StarFile::Summary(s) => {
            let cols: Vec<Vec<f64>> = s.values.iter().map(|v| vec![*v]).collect();
            for (comp, idx) in map.iter().enumerate() {
                let Some(y) = summed(&cols, idx, path, comp)? else {
                    continue;
                };
                h.comps[comp] = Some(History {
                    x: vec![0.0].into(),
                    value: Some(y[0]),
                    y,
                    prints: true,
                    file,
                    flow_time: false,
                });
            }
            h.notes
                .push("a STAR-CCM+ report summary: one final value per report".into());
            Ok((RunFormat::StarSummary, h))
        }
    }
}

/// The sum of a component's columns, `None` when it has none.
fn summed(
    values: &[Vec<f64>],
    cols: &[usize],
    path: &Path,
    comp: usize,
) -> Result<Option<Vec<f64>>> {
    let Some(&first) = cols.first() else {
        return Ok(None);
    };
    let mut y = values[first].clone();
    for &c in &cols[1..] {
        if values[c].len() != y.len() {
            return Err(Error::format(
                path,
                None,
                format!("the columns of {} differ in length", COMPONENTS[comp]),
            ));
        }
        for (a, v) in y.iter_mut().zip(&values[c]) {
            *a += v;
        }
    }
    Ok(Some(y))
}
