//! The samples table: one row per run, written as CSV with polars.

use super::{Batch, Sample};
use crate::error::{Error, Result};
use polars::prelude::*;
use polars_io::prelude::{CsvReadOptions, CsvWriter, SerReader, SerWriter};
use std::path::Path;

/// Column names of the samples table, in order (besides the per-component diagnostics).
pub const KEY_COLUMNS: [&str; 5] = ["file", "rudder_deg", "axis", "direction", "speed_mps"];

fn polars_err(path: &Path, e: PolarsError) -> Error {
    Error::format(path, None, format!("samples table: {e}"))
}

/// Build the samples table of a batch: case keys, body velocity `u v w` (m/s) (and, when a
/// run has combined motion, the rates `p q r` (rad/s), `drift_deg` and `attack_deg`), converged
/// `X Y Z K M N` (N, N m; body frame about CO), status, diagnostics per raw CFD component
/// (`<c>_std`, `<c>_half_range`, `<c>_drift`, `<c>_n`, window `<c>_start`, effective
/// samples `<c>_n_eff`, trend `<c>_trend_t`), the uncertainties `u_X` .. `u_N` (N, N m),
/// the judged segment's first index (`segment_start`: iteration, time step or flow time;
/// empty without a step) and every level change found (`steps`: `at (relative size
/// component)`), notes, input files and SHA-256.
pub fn samples_frame(samples: &[Sample]) -> PolarsResult<DataFrame> {
    let s = samples;
    let mut cols: Vec<Column> = vec![
        text(s, "file", |x| x.case.file.clone()),
        real(s, "rudder_deg", |x| x.case.rudder_deg),
        text(s, "axis", |x| x.case.axis.name().into()),
        text(s, "direction", |x| x.case.direction.symbol().into()),
        real(s, "speed_mps", |x| x.case.speed_mps),
    ];
    for (i, n) in ["u", "v", "w"].iter().enumerate() {
        cols.push(real(s, n, |x| x.velocity[i]));
    }
    // Rotation rates only when a run has them: a single-axis table keeps its columns.
    if s.iter().any(|x| x.case.motion.is_combined()) {
        for (i, n) in ["p", "q", "r"].iter().enumerate() {
            cols.push(real(s, n, |x| x.rates[i]));
        }
        cols.push(real(s, "drift_deg", |x| x.case.motion.drift_deg));
        cols.push(real(s, "attack_deg", |x| x.case.motion.attack_deg));
    }
    for (i, n) in hydrosim::frame::FORCE_NAMES.iter().enumerate() {
        cols.push(real(s, n, |x| x.tau[i]));
    }
    for (i, n) in hydrosim::frame::FORCE_NAMES.iter().enumerate() {
        cols.push(real(s, &format!("u_{n}"), |x| x.uncertainty[i]));
    }
    push_parts(s, &mut cols);
    cols.push(text(s, "status", |x| x.status.name().into()));
    cols.push(text(s, "format", |x| x.format.name().into()));
    cols.push(real(s, "rel_half_range", |x| x.rel_half_range));
    cols.push(real(s, "rel_drift", |x| x.rel_drift));
    cols.push(real(s, "rel_uncertainty", |x| x.rel_uncertainty));
    cols.push(Column::new(
        "segment_start".into(),
        s.iter()
            .map(|x| x.segment.start)
            .collect::<Vec<Option<f64>>>(),
    ));
    cols.push(text(s, "steps", |x| x.segment.describe()));
    for (c, name) in super::columns::COMPONENTS.iter().enumerate() {
        cols.push(real(s, &format!("{name}_std"), |x| x.stats[c].std));
        cols.push(real(s, &format!("{name}_half_range"), |x| {
            x.stats[c].half_range
        }));
        cols.push(real(s, &format!("{name}_drift"), |x| x.stats[c].drift));
        cols.push(count(s, &format!("{name}_n"), |x| x.stats[c].n));
        cols.push(count(s, &format!("{name}_start"), |x| x.stats[c].start));
        cols.push(real(s, &format!("{name}_n_eff"), |x| x.stats[c].n_eff));
        cols.push(real(s, &format!("{name}_trend_t"), |x| x.stats[c].trend_t));
    }
    cols.push(text(s, "notes", |x| x.notes.join("; ")));
    cols.push(text(s, "inputs", |x| {
        let files: Vec<&str> = x.inputs.iter().map(|i| i.file.as_str()).collect();
        files.join(";")
    }));
    cols.push(text(s, "sha256", |x| {
        let sums: Vec<&str> = x.inputs.iter().map(|i| i.sha256.as_str()).collect();
        sums.join(";")
    }));
    DataFrame::new_infer_height(cols)
}

/// The parts' columns `X_pressure` .. `N_porous` (N, N m, body frame about CO), only when a
/// run has parts (OpenFOAM); empty for a run without that part.
fn push_parts(s: &[Sample], cols: &mut Vec<Column>) {
    let mut parts: Vec<crate::openfoam::LoadPart> = s
        .iter()
        .flat_map(|x| x.parts.iter().map(|p| p.part))
        .collect();
    parts.sort();
    parts.dedup();
    for part in parts {
        for (i, n) in hydrosim::frame::FORCE_NAMES.iter().enumerate() {
            cols.push(Column::new(
                format!("{n}_{}", part.name()).into(),
                s.iter()
                    .map(|x| x.parts.iter().find(|p| p.part == part).map(|p| p.tau[i]))
                    .collect::<Vec<Option<f64>>>(),
            ));
        }
    }
}

/// A column of floats, one per sample.
fn real(s: &[Sample], name: &str, f: impl Fn(&Sample) -> f64) -> Column {
    Column::new(name.into(), s.iter().map(f).collect::<Vec<f64>>())
}

/// A column of counts, one per sample.
fn count(s: &[Sample], name: &str, f: impl Fn(&Sample) -> usize) -> Column {
    Column::new(
        name.into(),
        s.iter().map(|x| f(x) as u64).collect::<Vec<u64>>(),
    )
}

/// A column of text, one per sample.
fn text(s: &[Sample], name: &str, f: impl Fn(&Sample) -> String) -> Column {
    Column::new(name.into(), s.iter().map(f).collect::<Vec<String>>())
}

/// Write the samples table of `batch` as CSV to `path`, atomically.
pub fn write_samples(batch: &Batch, path: &Path) -> Result<()> {
    let mut df = samples_frame(&batch.samples).map_err(|e| polars_err(path, e))?;
    let mut buf = Vec::new();
    CsvWriter::new(&mut buf)
        .include_header(true)
        .finish(&mut df)
        .map_err(|e| polars_err(path, e))?;
    crate::io::write_atomic(path, &buf)
}

/// Read a samples table back (for tools and tests).
pub fn read_samples(path: &Path) -> Result<DataFrame> {
    CsvReadOptions::default()
        .with_has_header(true)
        .try_into_reader_with_file_path(Some(path.into()))
        .and_then(|r| r.finish())
        .map_err(|e| polars_err(path, e))
}
