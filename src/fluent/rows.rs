//! The data rows of a report file, pushed one line at a time (from a whole text or from a
//! file read in chunks) straight into columns: no line list and no map of rows, so that the
//! memory of a history is its columns. A repeated index (a restart) replaces the earlier row,
//! as Fluent's own reading of a restarted history does: the rows are put in index order, the
//! later of equal indices kept, only when the indices are not already increasing. A short or
//! unparsable last line is a truncation (a file still being written); the same line followed
//! by more data is an error.

use super::number::{field_f64, is_separator};
use crate::error::{parse_f64, Error, ErrorKind, Result};
use std::path::Path;

/// What the rows of a file are: the column names (the index first) and whether the index is
/// the flow time (kept as a column) or a step count.
pub struct RowSpec {
    /// Column names, the index first.
    pub names: Vec<String>,
    /// The index is the flow time, s.
    pub time_index: bool,
    /// The field (0-based, the index being field 0) that holds the flow time, s: the index
    /// itself for a time index, a `flow-time` column otherwise, if any.
    pub time_field: Option<usize>,
}

/// The latest flow time a row may carry, s: about 32 years, far beyond any CFD run; a larger
/// time is a corrupt print, and its square would overflow the trend's sums.
pub const MAX_FLOW_TIME_S: f64 = 1e9;

/// The parsed rows: keys (strictly increasing), columns (`values[c][r]`), the line of a
/// dropped truncated last row and how many rows a later row with the same index replaced.
pub struct ParsedRows {
    /// Ordering key of each row.
    pub keys: Vec<i64>,
    /// The values, column by column (the flow time first for a time index; the index itself
    /// left out otherwise).
    pub values: Vec<Vec<f64>>,
    /// Line of a truncated last row that was dropped.
    pub truncated_line: Option<usize>,
    /// Rows replaced by a later row with the same index.
    pub duplicates: usize,
}

/// A line that is an error unless it turns out to be the last one.
struct Deferred {
    line: usize,
    error: Error,
    /// A short row (a truncation whatever the file's end) rather than an unparsable number
    /// (a truncation only when the file does not end with a newline).
    short: bool,
}

/// Rows pushed one line at a time.
pub struct RowParser<'a> {
    spec: &'a RowSpec,
    path: &'a Path,
    keys: Vec<i64>,
    values: Vec<Vec<f64>>,
    row: Vec<f64>,
    deferred: Option<Deferred>,
}

impl<'a> RowParser<'a> {
    /// A parser of the rows of `spec` in the file `path` (named in errors).
    pub fn new(spec: &'a RowSpec, path: &'a Path) -> Self {
        let ncol = if spec.time_index {
            spec.names.len()
        } else {
            spec.names.len() - 1
        };
        RowParser {
            spec,
            path,
            keys: Vec::new(),
            values: vec![Vec::new(); ncol],
            row: Vec::with_capacity(spec.names.len()),
            deferred: None,
        }
    }

    /// Make room for about `rows` rows (from the file's size), so that the columns do not
    /// grow by doubling to twice the history's size.
    pub fn reserve(&mut self, rows: usize) {
        self.keys.reserve_exact(rows);
        for c in &mut self.values {
            c.reserve_exact(rows);
        }
    }

    /// One non-blank, trimmed line `line` at 1-based line number `ln`.
    pub fn push(&mut self, ln: usize, line: &str) -> Result<()> {
        if let Some(d) = self.deferred.take() {
            return Err(d.error);
        }
        let names = &self.spec.names;
        let nfield = names.len();
        self.row.clear();
        let mut first = "";
        let mut count = 0;
        let bytes = line.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            if is_separator(bytes[i]) {
                i += 1;
                continue;
            }
            // One pass over the field finds its end and, on the fast path, its number.
            let (fast, end) = field_f64(bytes, i);
            let f = &line[i..end];
            i = end;
            count += 1;
            if count > nfield {
                return Err(self.too_many(ln, line));
            }
            if count == 1 {
                first = f;
            }
            // The fields are trimmed already: the common case parses without the checks.
            let quick = fast
                .or_else(|| f.parse::<f64>().ok())
                .filter(|v| v.is_finite());
            match quick.map_or_else(|| parse_f64(f, self.path, ln), Ok) {
                Ok(v) => self.row.push(v),
                Err(e) => {
                    // A later field may still make the row too long: that is the error.
                    let found = line.split_ascii_whitespace().count();
                    if found > nfield {
                        return Err(self.too_many(ln, line));
                    }
                    let nan = matches!(e.kind, ErrorKind::NotANumber { .. });
                    if found < nfield {
                        self.defer_short(ln, found);
                    } else if nan {
                        self.deferred = Some(Deferred {
                            line: ln,
                            error: e,
                            short: false,
                        });
                    } else {
                        return Err(e);
                    }
                    return Ok(());
                }
            }
        }
        if count < nfield {
            self.defer_short(ln, count);
            return Ok(());
        }
        if let Some(t) = self.spec.time_field {
            self.check_time(ln, self.row[t])?;
        }
        let key = row_key(self.row[0], first, self.spec, self.path, ln)?;
        self.keys.push(key);
        let skip = usize::from(!self.spec.time_index);
        for (c, v) in self.values.iter_mut().zip(&self.row[skip..]) {
            c.push(*v);
        }
        Ok(())
    }

    /// A flow time must be a time of a run: finite, not negative, at most
    /// [`MAX_FLOW_TIME_S`].
    fn check_time(&self, ln: usize, t: f64) -> Result<()> {
        if (0.0..=MAX_FLOW_TIME_S).contains(&t) {
            return Ok(());
        }
        let name = &self.spec.names[self.spec.time_field.unwrap_or(0)];
        Err(Error::format(
            self.path,
            Some(ln),
            format!("expected a {name} from 0 to {MAX_FLOW_TIME_S:e} s, found {t:?}"),
        ))
    }

    /// The error of a row with more fields than columns.
    fn too_many(&self, ln: usize, line: &str) -> Error {
        let names = &self.spec.names;
        let found = line.split_ascii_whitespace().count();
        Error::format(
            self.path,
            Some(ln),
            format!(
                "expected {} fields ({}), found {found}",
                names.len(),
                names.join(", ")
            ),
        )
    }

    fn defer_short(&mut self, ln: usize, found: usize) {
        let nfield = self.spec.names.len();
        self.deferred = Some(Deferred {
            line: ln,
            error: Error::format(
                self.path,
                Some(ln),
                format!("expected {nfield} fields, found {found}"),
            ),
            short: true,
        });
    }

    /// The rows, after the last line; `ends_with_newline` says whether the file's last byte
    /// is a line end.
    pub fn finish(self, ends_with_newline: bool) -> Result<ParsedRows> {
        let mut truncated_line = None;
        if let Some(d) = self.deferred {
            if d.short || !ends_with_newline {
                truncated_line = Some(d.line);
            } else {
                return Err(d.error);
            }
        }
        let (keys, values, duplicates) = in_index_order(self.keys, self.values);
        Ok(ParsedRows {
            keys,
            values,
            truncated_line,
            duplicates,
        })
    }
}

/// The rows in index order, the last of equal indices kept, and how many were replaced.
fn in_index_order(keys: Vec<i64>, values: Vec<Vec<f64>>) -> (Vec<i64>, Vec<Vec<f64>>, usize) {
    if keys.windows(2).all(|w| w[0] < w[1]) {
        return (keys, values, 0);
    }
    let mut order: Vec<usize> = (0..keys.len()).collect();
    // Stable: equal keys stay in file order, so the last of each run is the latest row.
    order.sort_by_key(|&i| keys[i]);
    let mut keep: Vec<usize> = Vec::with_capacity(order.len());
    for (k, &i) in order.iter().enumerate() {
        if order.get(k + 1).is_some_and(|&j| keys[j] == keys[i]) {
            continue;
        }
        keep.push(i);
    }
    let duplicates = keys.len() - keep.len();
    let values = values
        .iter()
        .map(|c| keep.iter().map(|&i| c[i]).collect())
        .collect();
    (keep.iter().map(|&i| keys[i]).collect(), values, duplicates)
}

/// The ordering key of a row whose first field (`field`, parsed `idx`) is its index: the
/// iteration or time step, or for a flow-time index the time's bits (non-negative floats
/// order as their bits, so the rows stay in time order and a repeated time replaces the
/// earlier row, as a repeated step does).
fn row_key(idx: f64, field: &str, spec: &RowSpec, path: &Path, ln: usize) -> Result<i64> {
    let index_name = &spec.names[0];
    if spec.time_index {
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
