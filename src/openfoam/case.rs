//! A run that is an OpenFOAM case folder: its `postProcessing/<object>/` output found, its
//! time folders (`0/`, `40/`) and suffixed files (`force_0.dat` beside `force.dat`) merged
//! in the order they were written, later data winning where they overlap, and the files of
//! one object turned into one history of forces and moments.
//!
//! The folder a run names may be the case (holding `postProcessing/`), `postProcessing/`
//! itself, or one object's folder. Where several objects write forces, `[openfoam] object`
//! names the one to read; an ambiguous choice is an error listing them. Files are told apart
//! by their content (the `# Time` line and the title above it), never by their names: a
//! file of no force layout (`solverInfo.dat`, `yPlus.dat`) is not part of the history.
//!
//! A change of `CofR`, or of the columns, between the files of one history is refused: a run
//! restarted about another centre is not the same history. The files do not name the
//! object's patches, so a change of patches cannot be seen in them.

use super::coefficients::{self, References};
use super::{FoamFile, Layout, LoadKind, LoadPart};
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// What `batch.toml [openfoam]` says about a run's files.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Settings {
    /// The function object to read where a case has several (`forces_hull`).
    pub object: Option<String>,
    /// Reference values of coefficient files whose headers lack them.
    pub references: References,
    /// Water density, kg/m^3 (coefficients to forces).
    pub density_kg_m3: f64,
}

/// One history of forces and moments from OpenFOAM files.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FoamHistory {
    /// Time of each row, s (or the iteration of a steady solver), strictly increasing.
    pub time: Vec<f64>,
    /// Totals fx .. mz, CFD axes, N and N m about `centre`; `None` where not given.
    pub totals: [Option<Vec<f64>>; 6],
    /// The parts (pressure, viscous, porous) of each component, where the files give them.
    pub parts: Vec<(LoadPart, [Option<Vec<f64>>; 6])>,
    /// The centre of rotation the moments are about (`CofR`), CFD coordinates, m.
    pub centre: Option<[f64; 3]>,
    /// What was merged or left out, in words.
    pub notes: Vec<String>,
}

/// The names of a folder's entries (sorted), split into folders and regular files.
fn entries(dir: &Path) -> Result<(Vec<String>, Vec<String>)> {
    let rd = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    let (mut dirs, mut files) = (Vec::new(), Vec::new());
    for e in rd.flatten() {
        let Some(name) = e.file_name().to_str().map(str::to_string) else {
            continue;
        };
        match e.file_type() {
            Ok(t) if t.is_dir() => dirs.push(name),
            Ok(t) if t.is_file() => files.push(name),
            _ => {}
        }
    }
    dirs.sort();
    files.sort();
    Ok((dirs, files))
}

/// The layout of a file from its first 64 KiB, `None` when it is not a force file.
fn layout_of_file(path: &Path) -> Option<Layout> {
    let head = crate::error::read_head(path, 1 << 16)?;
    if !super::sniff(&head) {
        return None;
    }
    let text = String::from_utf8_lossy(&head);
    super::parse_header(&text, path).ok().map(|h| h.1)
}

/// The time folders of an object folder, by their time; the folder itself when it has none.
fn time_folders(object: &Path) -> Result<Vec<(f64, PathBuf)>> {
    let (dirs, _) = entries(object)?;
    let mut t: Vec<(f64, PathBuf)> = dirs
        .iter()
        .filter_map(|d| {
            d.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .map(|v| (v, object.join(d)))
        })
        .collect();
    t.sort_by(|a, b| a.0.total_cmp(&b.0));
    if t.is_empty() {
        t.push((f64::NEG_INFINITY, object.to_path_buf()));
    }
    Ok(t)
}

/// The force files of an object folder, in the order they were written: by time folder,
/// then the unsuffixed name before `_N` suffixes in ascending order.
fn object_files(object: &Path) -> Result<Vec<(PathBuf, Layout)>> {
    let mut out = Vec::new();
    for (_, dir) in time_folders(object)? {
        let (_, files) = entries(&dir)?;
        let mut found: Vec<(Option<u64>, String, PathBuf, Layout)> = Vec::new();
        for f in files {
            let p = dir.join(&f);
            if let Some(layout) = layout_of_file(&p) {
                found.push((suffix(&f), f, p, layout));
            }
        }
        found.sort_by(|a, b| (a.0, &a.1).cmp(&(b.0, &b.1)));
        out.extend(found.into_iter().map(|(_, _, p, l)| (p, l)));
    }
    Ok(out)
}

/// The `N` of `name_N.ext`, if any.
fn suffix(file: &str) -> Option<u64> {
    let stem = Path::new(file).file_stem()?.to_str()?;
    stem.rsplit_once('_')?.1.parse().ok()
}

/// The force files of the object a run's folder denotes (see the module's comment), in the
/// order they were written; each folder's files are sniffed once.
fn object_of(folder: &Path, object: Option<&str>) -> Result<Vec<(PathBuf, Layout)>> {
    let pp = if folder.join("postProcessing").is_dir() {
        folder.join("postProcessing")
    } else if folder.file_name().is_some_and(|n| n == "postProcessing") {
        folder.to_path_buf()
    } else {
        let obj = match object {
            Some(o) if folder.join(o).is_dir() => folder.join(o),
            _ => folder.to_path_buf(),
        };
        return object_files(&obj);
    };
    let (dirs, _) = entries(&pp)?;
    let mut with_forces: Vec<(&String, Vec<(PathBuf, Layout)>)> = Vec::new();
    for d in &dirs {
        if let Ok(files) = object_files(&pp.join(d)) {
            if !files.is_empty() {
                with_forces.push((d, files));
            }
        }
    }
    let names: Vec<&String> = with_forces.iter().map(|w| w.0).collect();
    let chosen = match object {
        Some(o) => with_forces.into_iter().find(|w| w.0 == o).ok_or_else(|| {
            Error::invalid(
                folder,
                None,
                format!(
                    "batch.toml's [openfoam] object = \"{o}\" is not among the force objects of \
                     '{}': {}",
                    pp.display(),
                    list(&names)
                ),
            )
        })?,
        None if names.len() > 1 => {
            return Err(Error::invalid(
                folder,
                None,
                format!(
                    "the case has several force objects ({}): name the one to read in \
                     batch.toml, [openfoam] object = \"{}\"",
                    list(&names),
                    names[0]
                ),
            ))
        }
        None => with_forces
            .into_iter()
            .next()
            .ok_or_else(|| no_output(folder))?,
    };
    Ok(chosen.1)
}

fn list(names: &[&String]) -> String {
    if names.is_empty() {
        return "none".into();
    }
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn no_output(folder: &Path) -> Error {
    Error::format(
        folder,
        None,
        "a folder with no OpenFOAM force output: expected a case with \
         postProcessing/<object>/<time>/ files (forces.dat, force.dat and moment.dat, or \
         coefficient.dat), or a run file",
    )
}

/// The force files of a run's folder, in the order they were written (every file the run
/// reads, for its inputs and cache key).
pub fn run_files(folder: &Path, object: Option<&str>) -> Result<Vec<PathBuf>> {
    let files = object_of(folder, object)?;
    if files.is_empty() {
        return Err(no_output(folder));
    }
    Ok(files.into_iter().map(|f| f.0).collect())
}

/// The family of a layout: files that continue one another.
fn family(l: &Layout) -> u8 {
    match l {
        Layout::Grouped { .. } => 0,
        Layout::Columns {
            kind: LoadKind::Force,
            ..
        } => 1,
        Layout::Columns {
            kind: LoadKind::Moment,
            ..
        } => 2,
        Layout::Coefficients => 3,
    }
}

/// Files of one family merged in the order given: each file's rows replace the earlier
/// rows from its first time on. The files must share their columns and `CofR`.
fn merge(parts: Vec<(PathBuf, FoamFile)>, notes: &mut Vec<String>) -> Result<FoamFile> {
    let mut it = parts.into_iter();
    let (first_path, mut acc) = it.next().expect("a family has a file");
    for (p, f) in it {
        if f.header.columns != acc.header.columns {
            return Err(Error::format(
                &p,
                Some(f.header.time_line),
                format!(
                    "its columns differ from those of '{}': not one history",
                    first_path.display()
                ),
            ));
        }
        if f.header.checked_centre(&p)? != acc.header.centre() {
            return Err(Error::format(
                &p,
                None,
                format!(
                    "its CofR {:?} differs from {:?} in '{}': a run about another centre of \
                     rotation is not the same history (make it a run of its own)",
                    f.header.centre(),
                    acc.header.centre(),
                    first_path.display()
                ),
            ));
        }
        let t0 = f.time[0];
        let keep = acc.time.partition_point(|&t| t < t0);
        let replaced = acc.time.len() - keep;
        if replaced > 0 {
            notes.push(format!(
                "{replaced} rows from t = {t0} on replaced by the later file '{}'",
                p.display()
            ));
        }
        acc.time.truncate(keep);
        acc.time.extend_from_slice(&f.time);
        for (a, v) in acc.values.iter_mut().zip(f.values) {
            a.truncate(keep);
            a.extend(v);
        }
        acc.truncated_line = f.truncated_line.or(acc.truncated_line);
        acc.duplicates_replaced += f.duplicates_replaced;
    }
    Ok(acc)
}

/// The history of a run's OpenFOAM files (one file, or a folder's files in the order they
/// were written).
pub fn history(
    files: Vec<(PathBuf, FoamFile)>,
    settings: &Settings,
    path: &Path,
) -> Result<FoamHistory> {
    let mut notes = Vec::new();
    let n_files = files.len();
    let mut families: [Vec<(PathBuf, FoamFile)>; 4] = Default::default();
    for (p, f) in files {
        f.header.checked_centre(&p)?;
        families[family(&f.layout) as usize].push((p, f));
    }
    if n_files > 1 {
        notes.push(format!(
            "{n_files} OpenFOAM files merged in the order they were written"
        ));
    }
    let mut merged: [Option<FoamFile>; 4] = Default::default();
    for (k, fam) in families.into_iter().enumerate() {
        if !fam.is_empty() {
            merged[k] = Some(merge(fam, &mut notes)?);
        }
    }
    for f in merged.iter().flatten() {
        if let Some(l) = f.truncated_line {
            notes.push(format!("truncated last row at line {l} dropped"));
        }
        if f.duplicates_replaced > 0 {
            notes.push(format!(
                "{} rows repeated by a restart (later rows kept)",
                f.duplicates_replaced
            ));
        }
    }
    let [grouped, force, moment, coeffs] = merged;
    let h = match (grouped, force, moment, coeffs) {
        (Some(g), None, None, c) => {
            if c.is_some() {
                notes.push("force coefficients beside the forces left unread".into());
            }
            grouped_history(g)
        }
        (None, f, m, c) if f.is_some() || m.is_some() => {
            if c.is_some() {
                notes.push("force coefficients beside the forces left unread".into());
            }
            columns_history(f, m)
        }
        (None, None, None, Some(c)) => {
            let loads = coefficients::loads(&c, settings.references, settings.density_kg_m3, path)?;
            FoamHistory {
                time: c.time.clone(),
                totals: loads,
                centre: c.header.centre(),
                ..FoamHistory::default()
            }
        }
        _ => {
            return Err(Error::format(
                path,
                None,
                "both the OpenFOAM.org forces.dat layout and ESI's force.dat layout in one run",
            ))
        }
    };
    Ok(FoamHistory {
        notes: [h.notes, notes].concat(),
        ..h
    })
}

/// The grouped layout: totals are the sum of the parts (the parts' columns moved, not
/// copied).
fn grouped_history(mut f: FoamFile) -> FoamHistory {
    let Layout::Grouped { parts } = &f.layout else {
        unreachable!("grouped_history takes the grouped layout")
    };
    let np = parts.len();
    let n = f.time.len();
    let mut totals: [Option<Vec<f64>>; 6] = Default::default();
    let mut out_parts = Vec::new();
    for (k, &part) in parts.iter().enumerate() {
        let comps: [Option<Vec<f64>>; 6] = std::array::from_fn(|c| {
            let (kind, axis) = (c / 3, c % 3);
            Some(std::mem::take(&mut f.values[kind * 3 * np + 3 * k + axis]))
        });
        out_parts.push((part, comps));
    }
    for (c, t) in totals.iter_mut().enumerate() {
        let mut v = vec![0.0; n];
        for (_, comps) in &out_parts {
            for (a, x) in v
                .iter_mut()
                .zip(comps[c].as_ref().expect("every part has six"))
            {
                *a += x;
            }
        }
        *t = Some(v);
    }
    FoamHistory {
        centre: f.header.centre(),
        time: f.time,
        totals,
        parts: out_parts,
        notes: Vec::new(),
    }
}

/// ESI's force and moment files: totals and parts by name, joined on their common times.
fn columns_history(force: Option<FoamFile>, moment: Option<FoamFile>) -> FoamHistory {
    let mut notes = Vec::new();
    let time: Vec<f64> = match (&force, &moment) {
        (Some(f), Some(m)) => {
            let common: Vec<f64> = f
                .time
                .iter()
                .copied()
                .filter(|t| m.time.binary_search_by(|x| x.total_cmp(t)).is_ok())
                .collect();
            let dropped = f.time.len() + m.time.len() - 2 * common.len();
            if dropped > 0 {
                notes.push(format!(
                    "{dropped} rows of the force and moment files at times the other lacks left out"
                ));
            }
            common
        }
        (Some(f), None) => f.time.clone(),
        (None, Some(m)) => m.time.clone(),
        (None, None) => Vec::new(),
    };
    let pick = |file: &FoamFile, name: &str| -> Option<Vec<f64>> {
        let col = file.column(name)?;
        let mut out = Vec::with_capacity(time.len());
        let mut i = 0;
        for t in &time {
            while file.time[i] < *t {
                i += 1;
            }
            out.push(col[i]);
        }
        Some(out)
    };
    let comp = |base: &str, c: usize| -> Option<Vec<f64>> {
        let (file, letter) = if c < 3 { (&force, 'f') } else { (&moment, 'm') };
        let axis = ["x", "y", "z"][c % 3];
        pick(file.as_ref()?, &format!("{base}_{letter}{axis}"))
    };
    let mut part_names: Vec<LoadPart> = Vec::new();
    for f in [&force, &moment].into_iter().flatten() {
        if let Layout::Columns { parts, .. } = &f.layout {
            for p in parts {
                if !part_names.contains(p) {
                    part_names.push(*p);
                }
            }
        }
    }
    let parts = part_names
        .iter()
        .map(|p| (*p, std::array::from_fn(|c| comp(p.name(), c))))
        .collect();
    // The moments are about the moment file's CofR.
    let centre = moment
        .as_ref()
        .and_then(|m| m.header.centre())
        .or_else(|| force.as_ref().and_then(|f| f.header.centre()));
    FoamHistory {
        totals: std::array::from_fn(|c| comp("total", c)),
        time,
        parts,
        centre,
        notes,
    }
}
