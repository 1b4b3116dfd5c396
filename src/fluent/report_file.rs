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
use super::rows::{ParsedRows, RowParser, RowSpec};
use crate::error::{Error, ErrorKind, Result};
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
    pub fn merge(mut parts: Vec<ReportFile>, path: &Path) -> Result<ReportFile> {
        if parts.len() == 1 {
            // One part: already in index order, one row per index.
            return Ok(parts.remove(0));
        }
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
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let head: Vec<(usize, &str)> = lines.by_ref().take(3).collect();
    let h = parse_header(&head, path)?;
    let spec = h.spec();
    let mut rows = RowParser::new(&spec, path);
    for &(ln, line) in head.iter().skip(h.data_start) {
        rows.push(ln, line)?;
    }
    for (ln, line) in lines {
        rows.push(ln, line)?;
    }
    Ok(h.file(rows.finish(text.ends_with('\n'))?))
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

impl Header {
    /// What the data rows are.
    fn spec(&self) -> RowSpec {
        let time_field = if self.time_index {
            Some(0)
        } else {
            self.names
                .iter()
                .position(|n| n.eq_ignore_ascii_case("flow-time"))
        };
        RowSpec {
            names: self.names.clone(),
            time_index: self.time_index,
            time_field,
        }
    }

    /// The file from its header and rows.
    fn file(self, r: ParsedRows) -> ReportFile {
        let columns: Vec<String> = if self.time_index {
            std::iter::once("flow-time".to_string())
                .chain(self.names[1..].iter().cloned())
                .collect()
        } else {
            self.names[1..].to_vec()
        };
        ReportFile {
            title: self.title,
            index_name: self.names[0].clone(),
            columns,
            index: r.keys,
            values: r.values,
            truncated_line: r.truncated_line,
            duplicates_replaced: r.duplicates,
        }
    }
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

/// The non-blank lines of a file read in chunks, trimmed, with their 1-based line numbers;
/// every byte read goes to `seen` first.
struct ChunkLines<'p, F: FnMut(&[u8])> {
    file: std::fs::File,
    path: &'p Path,
    buf: Vec<u8>,
    start: usize,
    ln: usize,
    eof: bool,
    last: Option<u8>,
    seen: F,
}

/// Bytes read at a time.
const CHUNK: usize = 1 << 20;

impl<F: FnMut(&[u8])> ChunkLines<'_, F> {
    /// The next non-blank line, or `None` at the end of the file.
    fn next_line(&mut self) -> Result<Option<(usize, &str)>> {
        loop {
            let rest = &self.buf[self.start..];
            let (end, next) = match memchr::memchr(b'\n', rest) {
                Some(off) => (self.start + off, self.start + off + 1),
                None if self.eof && !rest.is_empty() => (self.buf.len(), self.buf.len()),
                None if self.eof => return Ok(None),
                None => {
                    self.fill()?;
                    continue;
                }
            };
            let (from, ln) = (self.start, self.ln + 1);
            self.start = next;
            self.ln = ln;
            let bytes = &self.buf[from..end];
            if memchr::memchr(0, bytes).is_some() {
                return Err(Error::new(self.path, None, ErrorKind::Binary));
            }
            let text = if bytes.is_ascii() {
                // SAFETY: ASCII bytes are UTF-8.
                unsafe { std::str::from_utf8_unchecked(bytes) }
            } else {
                std::str::from_utf8(bytes)
                    .map_err(|_| Error::new(self.path, None, ErrorKind::Binary))?
            };
            let text = if ln == 1 {
                text.strip_prefix('\u{feff}').unwrap_or(text)
            } else {
                text
            };
            let line = text.trim();
            if !line.is_empty() {
                // Re-borrow from the buffer for the caller.
                let off = line.as_ptr() as usize - self.buf.as_ptr() as usize;
                let len = line.len();
                // SAFETY: `off..off + len` is `line`, a trimmed `str` of these very bytes,
                // checked as UTF-8 just above: it starts and ends on character boundaries.
                let s = unsafe { std::str::from_utf8_unchecked(&self.buf[off..off + len]) };
                return Ok(Some((ln, s)));
            }
        }
    }

    /// Drop the consumed bytes and read the next chunk.
    fn fill(&mut self) -> Result<()> {
        use std::io::Read;
        self.buf.drain(..self.start);
        self.start = 0;
        let len = self.buf.len();
        self.buf.resize(len + CHUNK, 0);
        let n = loop {
            match self.file.read(&mut self.buf[len..]) {
                Ok(n) => break n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(Error::io(self.path, e)),
            }
        };
        self.buf.truncate(len + n);
        if n == 0 {
            self.eof = true;
        } else {
            (self.seen)(&self.buf[len..]);
            self.last = self.buf.last().copied();
        }
        Ok(())
    }
}

/// Read a report file from disk in chunks of 1 MiB, giving every byte read to `seen` (the
/// caller's hash): the text is never held whole, so a history's memory is its columns. The
/// same file as [`parse`] gives.
pub fn read_chunked(path: &Path, seen: impl FnMut(&[u8])) -> Result<ReportFile> {
    let file = crate::error::open_input(path)?;
    let size = file.metadata().map_or(0, |m| m.len()) as usize;
    let mut lines = ChunkLines {
        file,
        path,
        buf: Vec::with_capacity(2 * CHUNK),
        start: 0,
        ln: 0,
        eof: false,
        last: None,
        seen,
    };
    let mut head: Vec<(usize, String)> = Vec::new();
    while head.len() < 3 {
        match lines.next_line()? {
            Some((ln, l)) => head.push((ln, l.to_string())),
            None => break,
        }
    }
    let borrowed: Vec<(usize, &str)> = head.iter().map(|(n, l)| (*n, l.as_str())).collect();
    let h = parse_header(&borrowed, path)?;
    let spec = h.spec();
    let mut rows = RowParser::new(&spec, path);
    for &(ln, line) in borrowed.iter().skip(h.data_start) {
        rows.push(ln, line)?;
    }
    let mut reserved = false;
    while let Some((ln, line)) = lines.next_line()? {
        if !reserved {
            // The rows the file holds if its rows are about as long as its first (2 % more).
            let est = size / (line.len() + 1);
            rows.reserve(est + est / 50 + 16);
            reserved = true;
        }
        rows.push(ln, line)?;
    }
    let ends_with_newline = lines.last == Some(b'\n');
    Ok(h.file(rows.finish(ends_with_newline)?))
}

/// Whether the file's first non-blank line (within its first MiB) opens a report file (a
/// double quote), so that [`read_chunked`] can read it; `false` when it cannot be read.
pub fn starts_as_report_file(path: &Path) -> bool {
    let Some(head) = crate::error::read_head(path, 1 << 20) else {
        return false;
    };
    let head = head.strip_prefix("\u{feff}".as_bytes()).unwrap_or(&head);
    head.iter()
        .find(|b| !b.is_ascii_whitespace())
        .is_some_and(|&b| b == b'"')
}
