//! Report-definition files (`*.out`, `*-rfile.out`).
//!
//! Layout: line 1 the quoted report-file name; line 2 an abbreviated header (ignored: it is
//! only `"Iteration" "first-column etc.."`); line 3 the authoritative column list
//! `("Iteration" "fx" "fy(hull)" "flow-time")`; then one whitespace-separated row per
//! iteration or time step. A legacy monitor history (`"Convergence history of ..."` then
//! `"Iteration" "name"`, no line 3) is accepted too, and so is a monitor written to file
//! against flow time (`"Drag Convergence"` then `"Flow Time" "cd"`, tab- or space-separated,
//! no line 3): its flow time becomes the `flow-time` column and the rows are ordered by it.
//!
//! Handled: names with spaces and parentheses, `flow-time` anywhere or absent, `%.16g` and
//! 7-digit numbers, a step-0 row (kept; callers decide), restarts that repeat indices (the
//! later row wins), a truncated last row (dropped and reported), CRLF line ends.

use super::names::quoted_names;
use crate::error::{parse_f64, Error, ErrorKind, Result};
use std::collections::BTreeMap;
use std::path::Path;

/// A parsed report-definition file: a history sorted by index, one row per index.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportFile {
    /// The report-file name on line 1 (may differ from the file name).
    pub title: String,
    /// Name of the index column: `Iteration`, `Time Step` or `Flow Time`.
    pub index_name: String,
    /// The other column names, in file order (`flow-time` included when present; first when
    /// the index is the flow time).
    pub columns: Vec<String>,
    /// The index of each row, strictly increasing: the iteration or time step, or for a
    /// flow-time index an ordering key (the time's bits; 0 at time 0).
    pub index: Vec<i64>,
    /// `values[c][r]`: column `c` at row `r`.
    pub values: Vec<Vec<f64>>,
    /// Line number of a truncated last row that was dropped, if any.
    pub truncated_line: Option<usize>,
    /// How many rows were replaced by a later row with the same index (restarts).
    pub duplicates_replaced: usize,
}

impl ReportFile {
    /// The values of the column called `name` (exact match), if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .position(|c| c == name)
            .map(|i| self.values[i].as_slice())
    }

    /// Join a file and its continuation files (`x.out`, `x_2.out`, ...), given in the order they
    /// were written: rows of later parts replace rows of earlier parts with the same index.
    /// All parts must have the same columns; `path` names the first part in errors.
    pub fn merge(parts: Vec<ReportFile>, path: &Path) -> Result<ReportFile> {
        let mut iter = parts.into_iter();
        let Some(first) = iter.next() else {
            return Err(Error::new(path, None, ErrorKind::Empty));
        };
        let mut rows: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
        let ncol = first.columns.len();
        let mut out = ReportFile {
            values: Vec::new(),
            index: Vec::new(),
            ..first.clone()
        };
        let insert = |p: &ReportFile, rows: &mut BTreeMap<i64, Vec<f64>>| -> usize {
            let mut dup = 0;
            for (r, &k) in p.index.iter().enumerate() {
                let row: Vec<f64> = (0..ncol).map(|c| p.values[c][r]).collect();
                if rows.insert(k, row).is_some() {
                    dup += 1;
                }
            }
            dup
        };
        insert(&first, &mut rows);
        for p in iter {
            if p.columns != first.columns || p.index_name != first.index_name {
                return Err(Error::format(
                    path,
                    None,
                    format!(
                        "continuation file '{}' has columns {:?}, expected {:?} as in the first part",
                        p.title, p.columns, first.columns
                    ),
                ));
            }
            out.duplicates_replaced += p.duplicates_replaced + insert(&p, &mut rows);
            if p.truncated_line.is_some() {
                out.truncated_line = p.truncated_line;
            }
        }
        out.values = vec![Vec::with_capacity(rows.len()); ncol];
        for (k, row) in rows {
            out.index.push(k);
            for (c, v) in row.into_iter().enumerate() {
                out.values[c].push(v);
            }
        }
        Ok(out)
    }
}

/// Parse the text of a report-definition file.
pub fn parse(text: &str, path: &Path) -> Result<ReportFile> {
    // (line number, trimmed content) of the non-blank lines; `lines()` strips `\n` and `\r\n`.
    let lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty())
        .collect();
    let h = parse_header(&lines, path)?;
    let data = &lines[h.data_start.min(lines.len())..];
    let r = parse_rows(data, &h, path, text.ends_with('\n'))?;
    let columns: Vec<String> = if h.time_index {
        std::iter::once("flow-time".to_string())
            .chain(h.names[1..].iter().cloned())
            .collect()
    } else {
        h.names[1..].to_vec()
    };
    let mut index = Vec::with_capacity(r.rows.len());
    let mut values = vec![Vec::with_capacity(r.rows.len()); columns.len()];
    for (k, row) in r.rows {
        index.push(k);
        for (c, v) in row.into_iter().enumerate() {
            values[c].push(v);
        }
    }
    Ok(ReportFile {
        title: h.title,
        index_name: h.names[0].clone(),
        columns,
        index,
        values,
        truncated_line: r.truncated_line,
        duplicates_replaced: r.duplicates,
    })
}

/// The header of a report file: its title, the column names (the index first) and where
/// the data begin (an index into the non-blank lines).
struct Header {
    title: String,
    names: Vec<String>,
    data_start: usize,
    /// The index is the flow time, s (a real number), not a step count.
    time_index: bool,
}

/// Title line, quoted header line and (optionally) the parenthesised column list.
fn parse_header(lines: &[(usize, &str)], path: &Path) -> Result<Header> {
    let Some(&(l1, title_line)) = lines.first() else {
        return Err(Error::new(path, None, ErrorKind::Empty));
    };
    let title = match quoted_names(title_line).as_deref() {
        Some([t]) if title_line.starts_with('"') && title_line.ends_with('"') => t.clone(),
        _ => {
            return Err(Error::format(
                path,
                Some(l1),
                "expected the report-file name in double quotes on the first line",
            ))
        }
    };
    let Some(&(l2, line2)) = lines.get(1) else {
        return Err(Error::format(
            path,
            None,
            "file ends after the title: expected a quoted header on the next line",
        ));
    };
    if !line2.starts_with('"') {
        return Err(Error::format(
            path,
            Some(l2),
            "expected a quoted header such as \"Iteration\" \"report-def\"",
        ));
    }
    // Line 3, when it is a parenthesised list, is the authoritative header.
    let (header_line, names, data_start) = match lines.get(2) {
        Some(&(l3, line3)) if line3.starts_with('(') => {
            if !line3.ends_with(')') {
                return Err(Error::format(
                    path,
                    Some(l3),
                    "expected the column list in parentheses, e.g. (\"Iteration\" \"fx\"), \
                     found an unclosed list",
                ));
            }
            let names = quoted_names(&line3[1..line3.len() - 1]);
            (l3, names, 3)
        }
        _ => (l2, quoted_names(line2), 2),
    };
    let names = match names {
        Some(n) if !n.is_empty() => n,
        _ => {
            return Err(Error::format(
                path,
                Some(header_line),
                "expected a list of double-quoted column names",
            ))
        }
    };
    let index_name = names[0].clone();
    let idx_lower = index_name.to_ascii_lowercase();
    let time_index = matches!(idx_lower.as_str(), "flow time" | "flow-time" | "time");
    if idx_lower != "iteration" && idx_lower != "time step" && !time_index {
        return Err(Error::format(
            path,
            Some(header_line),
            format!(
                "expected the index column 'Iteration', 'Time Step' or 'Flow Time', found '{index_name}'"
            ),
        ));
    }
    Ok(Header {
        title,
        names,
        data_start,
        time_index,
    })
}

/// The data rows by index (a repeated index replaces the earlier row), how many were
/// replaced, and the line of a truncated last row.
struct Rows {
    rows: BTreeMap<i64, Vec<f64>>,
    duplicates: usize,
    truncated_line: Option<usize>,
}

/// The data lines after the header; `names` are the columns, the index first.
fn parse_rows(
    data: &[(usize, &str)],
    h: &Header,
    path: &Path,
    ends_with_newline: bool,
) -> Result<Rows> {
    let names = &h.names;
    let nfield = names.len();
    let mut rows: BTreeMap<i64, Vec<f64>> = BTreeMap::new();
    let mut duplicates = 0;
    let mut truncated_line = None;
    for (k, &(ln, line)) in data.iter().enumerate() {
        let is_last = k + 1 == data.len();
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.len() > nfield {
            return Err(Error::format(
                path,
                Some(ln),
                format!(
                    "expected {nfield} fields ({}), found {}",
                    names.join(", "),
                    fields.len()
                ),
            ));
        }
        if fields.len() < nfield {
            if is_last {
                truncated_line = Some(ln);
                break;
            }
            return Err(Error::format(
                path,
                Some(ln),
                format!("expected {nfield} fields, found {}", fields.len()),
            ));
        }
        let parsed: Result<Vec<f64>> = fields.iter().map(|f| parse_f64(f, path, ln)).collect();
        let parsed = match parsed {
            Ok(p) => p,
            // A partially written number on an unterminated last line is a truncation.
            Err(e)
                if is_last
                    && !ends_with_newline
                    && matches!(e.kind, ErrorKind::NotANumber { .. }) =>
            {
                truncated_line = Some(ln);
                break;
            }
            Err(e) => return Err(e),
        };
        let key = row_key(parsed[0], fields[0], h, path, ln)?;
        let row = if h.time_index {
            parsed
        } else {
            parsed[1..].to_vec()
        };
        if rows.insert(key, row).is_some() {
            duplicates += 1;
        }
    }
    Ok(Rows {
        rows,
        duplicates,
        truncated_line,
    })
}

/// The ordering key of a row whose first field (`field`, parsed `idx`) is its index: the
/// iteration or time step, or for a flow-time index the time's bits (non-negative floats
/// order as their bits, so the rows stay in time order and a repeated time replaces the
/// earlier row, as a repeated step does).
fn row_key(idx: f64, field: &str, h: &Header, path: &Path, ln: usize) -> Result<i64> {
    let index_name = &h.names[0];
    if h.time_index {
        if !(idx.is_finite() && idx >= 0.0) {
            return Err(Error::format(
                path,
                Some(ln),
                format!(
                    "expected a non-negative {index_name} (s) in the first field, found '{field}'"
                ),
            ));
        }
        return Ok((idx + 0.0).to_bits() as i64);
    }
    if idx < 0.0 || idx.fract() != 0.0 || idx > 1e15 {
        return Err(Error::format(
            path,
            Some(ln),
            format!(
                "expected a whole non-negative {index_name} in the first field, found '{field}'"
            ),
        ));
    }
    Ok(idx as i64)
}
