//! The data rows of an OpenFOAM force file: numbers separated by blanks, tabs and the
//! parentheses of the grouped layout, parsed in one pass by fast-float2 (the same bits as
//! `str::parse`). A short or unparsable last line is a truncation (a file still being
//! written) and is dropped; the same line followed by more rows is an error naming it. A time
//! that does not increase (a restart appended to the same file) replaces the rows from that
//! time on.

use crate::error::{parse_f64, Error, Result};
use crate::fluent::number::{field_f64_until, is_separator};
use std::path::Path;

/// The parsed rows.
pub(super) struct Rows {
    /// Time of each row, strictly increasing.
    pub(super) time: Vec<f64>,
    /// `values[c][row]`.
    pub(super) values: Vec<Vec<f64>>,
    /// Line of a dropped truncated last row.
    pub(super) truncated_line: Option<usize>,
    /// Rows replaced by a later row at the same or an earlier time.
    pub(super) duplicates: usize,
}

#[inline(always)]
fn is_gap(c: u8) -> bool {
    is_separator(c) || c == b'(' || c == b')'
}

/// The numbers of one line into `out`; `Err(field)` with the first field that is not a
/// finite number.
fn numbers<'a>(line: &'a str, out: &mut Vec<f64>) -> std::result::Result<(), &'a str> {
    let b = line.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if is_gap(b[i]) {
            i += 1;
            continue;
        }
        match field_f64_until(b, i, is_gap) {
            (Some(v), end) if v.is_finite() => {
                out.push(v);
                i = end;
            }
            (_, end) => return Err(&line[i..end]),
        }
    }
    Ok(())
}

/// Parse the rows after the header (`first_line` is the header's last line, 1-based):
/// `1 + columns` numbers each.
pub(super) fn parse_rows(
    text: &str,
    first_line: usize,
    columns: usize,
    path: &Path,
) -> Result<Rows> {
    let mut rows = Rows {
        time: Vec::new(),
        values: vec![Vec::new(); columns],
        truncated_line: None,
        duplicates: 0,
    };
    let ends_with_newline = text.ends_with('\n');
    let mut pending: Option<(usize, Error, bool)> = None;
    let mut buf = Vec::with_capacity(columns + 1);
    for (k, raw) in text.lines().enumerate() {
        let ln = first_line + 1 + k;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if let Some((_, e, _)) = pending.take() {
            return Err(e);
        }
        buf.clear();
        let parsed = numbers(line, &mut buf);
        if let Err(field) = parsed {
            let e = parse_f64(field, path, ln)
                .err()
                .unwrap_or_else(|| Error::format(path, Some(ln), "unreadable row"));
            pending = Some((ln, e, false));
            continue;
        }
        if buf.len() != columns + 1 {
            let e = Error::format(
                path,
                Some(ln),
                format!(
                    "expected {} numbers (the time and {columns} values the header names), found {}",
                    columns + 1,
                    buf.len()
                ),
            );
            if buf.len() > columns + 1 {
                return Err(e);
            }
            pending = Some((ln, e, true));
            continue;
        }
        if rows.time.is_empty() {
            // The rows the text holds if they are about as long as this one (2 % more).
            let est = text.len() / (raw.len() + 1);
            let est = est + est / 50 + 16;
            rows.time.reserve(est);
            for v in &mut rows.values {
                v.reserve(est);
            }
        }
        push_row(&mut rows, &buf);
    }
    if let Some((ln, e, short)) = pending {
        // The last line: a truncation when short, or when unparsable with no newline after.
        if short || !ends_with_newline {
            rows.truncated_line = Some(ln);
        } else {
            return Err(e);
        }
    }
    Ok(rows)
}

/// Append one row; a time at or before the last replaces the rows from that time on.
fn push_row(rows: &mut Rows, buf: &[f64]) {
    let t = buf[0];
    if rows.time.last().is_some_and(|&last| t <= last) {
        let keep = rows.time.partition_point(|&x| x < t);
        rows.duplicates += rows.time.len() - keep;
        rows.time.truncate(keep);
        for v in &mut rows.values {
            v.truncate(keep);
        }
    }
    rows.time.push(t);
    for (v, &x) in rows.values.iter_mut().zip(&buf[1..]) {
        v.push(x);
    }
}
