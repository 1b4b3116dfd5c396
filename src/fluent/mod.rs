//! Readers for ANSYS Fluent exports, detected from the content, never from the extension.
//!
//! - [`report_file`]: report-definition files (`*.out`, `*-rfile.out`): a history of named
//!   columns indexed by `Iteration` or `Time Step`.
//! - [`force_report`]: force and moment text reports (`.frp` files and console transcripts
//!   `.trn`), one or several printed blocks.
//! - [`xy`]: XY-plot files (`.xy`), one block per curve.
//!
//! Anything else (for example an ASCII solution export, which also ends in `.out`) is refused
//! with an error that says what was found.

pub mod force_report;
mod names;
pub mod number;
pub mod report_file;
mod rows;
pub mod xy;

use crate::error::{read_text, text_from_bytes, Error, ErrorKind, Result};
use std::path::Path;

pub use force_report::{BlockKind, ForceBlock, ForceReport, ZoneValues};
pub use report_file::ReportFile;
pub use xy::{XyCurve, XyFile};

/// The kind of a Fluent export, as detected from its content.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Report-definition file (or a legacy monitor history with a quoted header).
    ReportFile,
    /// Force/moment text report or console transcript.
    ForceReport,
    /// XY-plot file.
    Xy,
}

/// One parsed Fluent export.
#[derive(Debug, Clone, PartialEq)]
pub enum FluentFile {
    /// A report-definition file.
    Report(ReportFile),
    /// A force/moment report.
    Forces(ForceReport),
    /// An XY-plot file.
    Xy(XyFile),
}

/// Detect the kind of a Fluent export from its text. `path` is only used in the error.
pub fn detect(text: &str, path: &Path) -> Result<Kind> {
    let mut lines = text.lines().map(|l| l.trim()).filter(|l| !l.is_empty());
    let Some(first) = lines.next() else {
        return Err(Error::new(path, None, ErrorKind::Empty));
    };
    if first.starts_with('"') {
        return Ok(Kind::ReportFile);
    }
    if first.starts_with("(title") || first.starts_with("(labels") || first.starts_with("((xy/") {
        return Ok(Kind::Xy);
    }
    let lower = first.to_ascii_lowercase();
    if lower.starts_with("cellnumber") || lower.starts_with("nodenumber") {
        return Err(Error::format(
            path,
            Some(1),
            "this is a Fluent ASCII solution export (cellnumber/nodenumber columns), not a \
             force history; export a report file, a force report or an XY plot instead",
        ));
    }
    if force_report::has_block(text) {
        return Ok(Kind::ForceReport);
    }
    Err(Error::format(
        path,
        Some(1),
        format!(
            "not a Fluent report file (quoted header), force/moment report ('Forces' or \
             'Moments' block) or XY-plot file ('(title ...' / '((xy/key/label ...'); first line \
             is '{}'",
            first.chars().take(60).collect::<String>()
        ),
    ))
}

/// Parse Fluent text of any accepted kind.
pub fn parse(text: &str, path: &Path) -> Result<FluentFile> {
    Ok(match detect(text, path)? {
        Kind::ReportFile => FluentFile::Report(report_file::parse(text, path)?),
        Kind::ForceReport => FluentFile::Forces(force_report::parse(text, path)?),
        Kind::Xy => FluentFile::Xy(xy::parse(text, path)?),
    })
}

/// Parse raw bytes (refusing binary content) of any accepted kind.
pub fn parse_bytes(bytes: &[u8], path: &Path) -> Result<FluentFile> {
    parse(&text_from_bytes(bytes, path)?, path)
}

/// Read and parse a Fluent export from disk.
pub fn read(path: &Path) -> Result<FluentFile> {
    parse(&read_text(path)?, path)
}
