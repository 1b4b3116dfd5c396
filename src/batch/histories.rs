//! The histories a run's files hold: per CFD component (fx .. mz, CFD frame), the
//! iterations and values one file gives, from report files (with their continuation files),
//! XY files and force reports (vector blocks, or scalar blocks solved along three
//! directions). A run spread over several files adds them up, each component from exactly
//! one file.

use super::columns::{self, COMPONENTS};
use super::config::{BatchConfig, PrintChoice};
use super::files::DirIndex;
use super::sample::{hash_file, input_file, InputFile, RunFormat};
use crate::error::{Error, Result};
use crate::fluent::{self, force_report::Total, BlockKind, FluentFile, ForceReport, ReportFile};
use hydrosim::frame::Vec3;
use sha2::Digest;
use std::collections::BTreeMap;
use std::path::Path;

/// The history of one CFD component (fx .. mz, CFD frame) as one file gives it.
#[derive(Debug, Clone, Default)]
pub(super) struct History {
    /// Iterations (or print numbers, or flow times), ascending; shared by the components of
    /// a file.
    pub(super) x: std::sync::Arc<[f64]>,
    /// Values, N or N m.
    pub(super) y: Vec<f64>,
    /// The value to use when it is not the window mean (force reports: the chosen print).
    pub(super) value: Option<f64>,
    /// The history is a few force-report prints (checked with fewer samples).
    pub(super) prints: bool,
    /// Index of the file it came from, in the run's file list.
    pub(super) file: usize,
    /// `x` is the flow time (s), not an iteration or time-step count.
    pub(super) flow_time: bool,
}

/// What the files of a run give: per CFD component, its history if any file has it.
#[derive(Debug, Default)]
pub(super) struct Histories {
    pub(super) comps: [Option<History>; 6],
    /// Moment centre printed in a force report, CFD coordinates.
    pub(super) centre: Option<Vec3>,
    /// Every column or label seen, for the error when a component is missing.
    pub(super) seen: Vec<String>,
    /// Restarts, truncated rows, continuation files, prints.
    pub(super) notes: Vec<String>,
    /// The parts of the components (OpenFOAM's pressure, viscous and porous), where given.
    pub(super) parts: Vec<PartHistories>,
}

/// One part's histories of the components (x shared with the totals of its file).
#[derive(Debug)]
pub(super) struct PartHistories {
    /// Which part.
    pub(super) part: crate::openfoam::LoadPart,
    /// Per CFD component fx .. mz.
    pub(super) comps: [Option<History>; 6],
}

impl Histories {
    /// Add the components of one file; a component already given by another file is an
    /// error naming both.
    pub(super) fn add(
        &mut self,
        part: [Option<History>; 6],
        files: &[String],
        path: &Path,
    ) -> Result<()> {
        for (c, h) in part.into_iter().enumerate() {
            let Some(h) = h else { continue };
            if let Some(prev) = &self.comps[c] {
                return Err(Error::format(
                    path,
                    None,
                    format!(
                        "{} is in both '{}' and '{}'; name it in batch.toml [columns]",
                        COMPONENTS[c], files[prev.file], files[h.file]
                    ),
                ));
            }
            self.comps[c] = Some(h);
        }
        Ok(())
    }
}

/// Each component's values from its columns (`cols_of[comp]`, indices into the file's
/// columns) from row `start`: summed where it has several, and a column only one component
/// reads is moved out of the file, not copied (a history of 10^6 rows is then held once).
fn component_values(rf: &mut ReportFile, cols_of: &[Vec<usize>], start: usize) -> Vec<Vec<f64>> {
    let mut readers = vec![0usize; rf.values.len()];
    for &c in cols_of.iter().flatten() {
        readers[c] += 1;
    }
    let len = rf.index.len() - start;
    cols_of
        .iter()
        .map(|cols| match cols[..] {
            [] => Vec::new(),
            [c] if readers[c] == 1 && start == 0 => std::mem::take(&mut rf.values[c]),
            _ => {
                let mut y = vec![0.0; len];
                for &c in cols {
                    for (acc, v) in y.iter_mut().zip(&rf.values[c][start..]) {
                        *acc += v;
                    }
                }
                y
            }
        })
        .collect()
}

/// The histories of a report file's components (columns found by name, summed where a
/// component has several), x the flow time when the file has it, else the index.
fn from_report(
    mut rf: ReportFile,
    cfg: &BatchConfig,
    file: usize,
    path: &Path,
) -> Result<Histories> {
    let candidates: Vec<String> = rf
        .columns
        .iter()
        .filter(|c| !c.eq_ignore_ascii_case("flow-time"))
        .cloned()
        .collect();
    let map = columns::find_columns(&candidates, cfg.columns.as_array(), path)?;
    let col_of = |name: &str| rf.columns.iter().position(|c| c == name).unwrap_or(0);
    let start = if cfg.convergence.skip_initial {
        rf.index.iter().take_while(|&&k| k == 0).count()
    } else {
        0
    };
    if rf.index.len() <= start {
        return Err(Error::format(path, None, "no data rows after the header"));
    }
    // A transient run's history is in flow time when the file has it: the trend and the
    // decay fit are then least squares in time, right for unequal time steps.
    let time_col = rf
        .columns
        .iter()
        .position(|c| c.eq_ignore_ascii_case("flow-time"));
    let x: std::sync::Arc<[f64]> = match time_col {
        Some(t) => rf.values[t][start..].into(),
        None => rf.index[start..]
            .iter()
            .map(|&k| k as f64)
            .collect::<Vec<_>>()
            .into(),
    };
    let mut h = Histories {
        seen: candidates.clone(),
        ..Histories::default()
    };
    let cols_of: Vec<Vec<usize>> = map
        .iter()
        .map(|cols| cols.iter().map(|&ci| col_of(&candidates[ci])).collect())
        .collect();
    let mut ys = component_values(&mut rf, &cols_of, start);
    for (comp, cols) in map.iter().enumerate() {
        if cols.is_empty() {
            continue;
        }
        let y = std::mem::take(&mut ys[comp]);
        h.comps[comp] = Some(History {
            x: x.clone(),
            y,
            file,
            flow_time: time_col.is_some(),
            ..History::default()
        });
    }
    if let Some(l) = rf.truncated_line {
        h.notes
            .push(format!("truncated last row at line {l} dropped"));
    }
    if rf.duplicates_replaced > 0 {
        h.notes.push(format!(
            "{} rows repeated by a restart (later rows kept)",
            rf.duplicates_replaced
        ));
    }
    Ok(h)
}

fn from_xy(xy: &fluent::XyFile, cfg: &BatchConfig, file: usize, path: &Path) -> Result<Histories> {
    let labels: Vec<String> = xy.curves.iter().map(|c| c.label.clone()).collect();
    let map = columns::find_columns(&labels, cfg.columns.as_array(), path)?;
    let mut h = Histories {
        seen: labels,
        ..Histories::default()
    };
    for (comp, cols) in map.iter().enumerate() {
        if cols.is_empty() {
            continue;
        }
        if cols.len() != 1 {
            return Err(Error::format(
                path,
                None,
                format!(
                    "{} has {} curves; expected one",
                    COMPONENTS[comp],
                    cols.len()
                ),
            ));
        }
        let c = &xy.curves[cols[0]];
        // Sort by x; a repeated x keeps the later point, as for restarts.
        let mut pts: BTreeMap<u64, (f64, f64)> = BTreeMap::new();
        for (&a, &b) in c.x.iter().zip(&c.y) {
            let key = if a >= 0.0 {
                a.to_bits() ^ (1 << 63)
            } else {
                !a.to_bits()
            };
            pts.insert(key, (a, b));
        }
        h.comps[comp] = Some(History {
            x: pts.values().map(|p| p.0).collect::<Vec<_>>().into(),
            y: pts.values().map(|p| p.1).collect(),
            file,
            ..History::default()
        });
    }
    Ok(h)
}

/// Solve the 3x3 system `rows * f = t` by Cramer's rule; `None` when singular.
fn solve3(rows: [Vec3; 3], t: Vec3) -> Option<Vec3> {
    let det = |m: [Vec3; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(rows);
    if d.abs() < 1e-9 {
        return None;
    }
    Some(std::array::from_fn(|c| {
        let mut m = rows;
        for r in 0..3 {
            m[r][c] = t[r];
        }
        det(m) / d
    }))
}

/// Per-print vectors of one kind: from vector blocks, or solved from scalar blocks along
/// three independent directions (or axes). `None` when the file has no block of the kind.
fn vectors_of(
    fr: &ForceReport,
    kind: BlockKind,
    path: &Path,
) -> Result<Option<(Vec<Vec3>, Option<Vec3>)>> {
    let blocks: Vec<_> = fr.blocks.iter().filter(|b| b.kind == kind).collect();
    if blocks.is_empty() {
        return Ok(None);
    }
    let name = if kind == BlockKind::Forces {
        "Forces"
    } else {
        "Moments"
    };
    let vector: Vec<_> = blocks
        .iter()
        .filter_map(|b| match b.net.total() {
            Total::Vector(v) => Some((v, b.centre)),
            Total::Scalar(_) => None,
        })
        .collect();
    if !vector.is_empty() {
        let centre = vector.last().and_then(|v| v.1);
        if vector.iter().any(|v| v.1 != centre) {
            return Err(Error::format(
                path,
                None,
                format!("{name} blocks print different moment centres"),
            ));
        }
        return Ok(Some((vector.into_iter().map(|v| v.0).collect(), centre)));
    }
    scalar_vectors(&blocks, kind, name, path).map(Some)
}

/// Scalar blocks of one direction (forces) or moment axis (moments): the totals of its
/// prints and the moment centre they give.
struct ScalarGroup {
    direction: Vec3,
    totals: Vec<f64>,
    centre: Option<Vec3>,
}

/// The vectors of scalar blocks along (at least) three independent directions: each print's
/// totals solved for the vector, from the last three directions given.
fn scalar_vectors(
    blocks: &[&crate::fluent::force_report::ForceBlock],
    kind: BlockKind,
    name: &str,
    path: &Path,
) -> Result<(Vec<Vec3>, Option<Vec3>)> {
    let mut groups: Vec<ScalarGroup> = Vec::new();
    for b in blocks {
        let dir = if kind == BlockKind::Forces {
            b.direction
        } else {
            b.axis
        };
        let (Some(d), Total::Scalar(t)) = (dir, b.net.total()) else {
            continue;
        };
        match groups.iter_mut().find(|g| g.direction == d) {
            Some(g) => g.totals.push(t),
            None => groups.push(ScalarGroup {
                direction: d,
                totals: vec![t],
                centre: b.centre,
            }),
        }
    }
    if groups.len() < 3 {
        return Err(Error::format(
            path,
            None,
            format!(
                "expected a vector '{name}' block or scalar '{name}' blocks along three \
                 independent directions, found {} direction(s)",
                groups.len()
            ),
        ));
    }
    let centre = groups[0].centre;
    if groups.iter().any(|g| g.centre != centre) {
        return Err(Error::format(
            path,
            None,
            "Moments blocks print different moment centres",
        ));
    }
    let g = &groups[groups.len() - 3..];
    let n = g.iter().map(|g| g.totals.len()).min().unwrap_or(0);
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t = [g[0].totals[k], g[1].totals[k], g[2].totals[k]];
        let v = solve3([g[0].direction, g[1].direction, g[2].direction], t).ok_or_else(|| {
            Error::format(
                path,
                None,
                format!("the directions of the scalar '{name}' blocks are not independent"),
            )
        })?;
        out.push(v);
    }
    Ok((out, centre))
}

/// The histories of one kind's three components from force-report prints: the last (or
/// first) `force_report_prints` prints, and the chosen print as the value.
fn prints_of(v: &[Vec3], cfg: &BatchConfig, file: usize) -> [History; 3] {
    let n = v.len();
    let k = cfg.convergence.force_report_prints.min(n);
    let (pick, range) = match cfg.forces.print {
        PrintChoice::Last => (n - 1, n - k..n),
        PrintChoice::First => (0, 0..k),
    };
    let x: std::sync::Arc<[f64]> = range.clone().map(|i| i as f64).collect::<Vec<_>>().into();
    std::array::from_fn(|c| History {
        x: x.clone(),
        y: range.clone().map(|i| v[i][c]).collect(),
        value: Some(v[pick][c]),
        prints: true,
        file,
        flow_time: false,
    })
}

fn from_force_report(
    fr: &ForceReport,
    cfg: &BatchConfig,
    file: usize,
    path: &Path,
) -> Result<Histories> {
    let forces = vectors_of(fr, BlockKind::Forces, path)?;
    let moments = vectors_of(fr, BlockKind::Moments, path)?;
    let mut h = Histories {
        centre: moments.as_ref().and_then(|m| m.1),
        ..Histories::default()
    };
    // With both kinds, the prints are paired from the end (a file may start with a lone
    // block of one kind).
    let n = match (&forces, &moments) {
        (Some(f), Some(m)) => f.0.len().min(m.0.len()),
        (Some(f), None) => f.0.len(),
        (None, Some(m)) => m.0.len(),
        (None, None) => 0,
    };
    if n == 0 {
        return Err(Error::format(
            path,
            None,
            "no complete force or moment print",
        ));
    }
    for (base, kind) in [(0, &forces), (3, &moments)] {
        if let Some((v, _)) = kind {
            let v = &v[v.len() - n..];
            for (c, hist) in prints_of(v, cfg, file).into_iter().enumerate() {
                h.comps[base + c] = Some(hist);
            }
        }
    }
    if n > 1 {
        h.notes
            .push(format!("{n} prints; using the {:?} one", cfg.forces.print).to_lowercase());
    }
    Ok(h)
}

/// A report file and its continuation files, each read in chunks and hashed as it is read
/// (the text never whole in memory).
fn read_report_part(
    dir: &Path,
    path: &Path,
    file: usize,
    cfg: &BatchConfig,
    index: &mut DirIndex,
    inputs: &mut Vec<InputFile>,
) -> Result<(RunFormat, Histories)> {
    let read = |p: &Path, inputs: &mut Vec<InputFile>| -> Result<ReportFile> {
        let mut h = sha2::Sha256::new();
        let r = fluent::report_file::read_chunked(p, |b| h.update(b))?;
        inputs.push(input_file(dir, p, &h.finalize()));
        Ok(r)
    };
    let mut parts = vec![read(path, inputs)?];
    let conts = index.continuation_files(path);
    for p in &conts {
        if !fluent::report_file::starts_as_report_file(p) {
            return Err(Error::format(
                p,
                None,
                "continuation file is not a report file like its first part",
            ));
        }
        parts.push(read(p, inputs)?);
    }
    let merged = ReportFile::merge(parts, path)?;
    let mut h = from_report(merged, cfg, file, path)?;
    if !conts.is_empty() {
        h.notes
            .push(format!("joined {} continuation file(s)", conts.len()));
    }
    Ok((RunFormat::ReportFile, h))
}

/// Read one Fluent file of a run (a report file joined with its continuation files, an XY
/// file or a force report) into the histories it holds.
pub(super) fn read_part(
    dir: &Path,
    path: &Path,
    file: usize,
    cfg: &BatchConfig,
    index: &mut DirIndex,
    inputs: &mut Vec<InputFile>,
) -> Result<(RunFormat, Histories)> {
    if fluent::report_file::starts_as_report_file(path) {
        return read_report_part(dir, path, file, cfg, index, inputs);
    }
    inputs.push(hash_file(dir, path)?);
    Ok(match fluent::read(path)? {
        FluentFile::Report(_) => {
            // A report file whose first line lies beyond the first MiB: read it again, in
            // chunks, as every report file is.
            inputs.pop();
            return read_report_part(dir, path, file, cfg, index, inputs);
        }
        FluentFile::Xy(xy) => (RunFormat::Xy, from_xy(&xy, cfg, file, path)?),
        FluentFile::Forces(fr) => (
            RunFormat::ForceReport,
            from_force_report(&fr, cfg, file, path)?,
        ),
    })
}
