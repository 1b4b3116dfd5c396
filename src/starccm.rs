//! Readers for STAR-CCM+ exports, detected from the content:
//!
//! - monitor and plot exports (File > Export of a monitor plot): CSV with a quoted header,
//!   `"Iteration","Fx Monitor: Force (N)",...`, one row per iteration, or per time step
//!   with `"Physical Time: Physical Time (s)"` first for an unsteady run ([`Monitors`]);
//! - report summaries: `Report Name, Value, Unit, ` and one row per report, often with an
//!   empty unit and a trailing comma ([`Summary`]).
//!
//! A column's name is its report's (the text before `:`, `Fx Monitor`); its unit is taken
//! from the header (`(N)`, `(kN)`, `(lbf)`, `(N-m)`, ...) and the values are converted to N
//! and N m. A unit that is not a force or moment unit is refused, naming it.

use crate::error::{parse_f64, text_from_bytes, Error, ErrorKind, Result};
use std::path::Path;

/// The kind of a STAR-CCM+ export.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A monitor or plot export (a history).
    Monitors,
    /// A report summary (one value per report).
    Summary,
}

/// The first non-blank line of a text, without a byte-order mark.
fn first_line(text: &str) -> Option<&str> {
    text.trim_start_matches('\u{feff}')
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
}

/// The kind of STAR-CCM+ export `bytes` (a file's beginning) is, if it is one.
pub fn sniff(bytes: &[u8]) -> Option<Kind> {
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(1 << 16)]);
    let line = first_line(&text)?;
    let unquoted = line.replace('"', "");
    if unquoted
        .split(',')
        .next()
        .is_some_and(|f| f.trim().eq_ignore_ascii_case("report name"))
    {
        return Some(Kind::Summary);
    }
    (line.starts_with('"') && line.contains("\",\"")).then_some(Kind::Monitors)
}

/// What a column's unit makes of its values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// The factor to N or N m (1 for SI and for no unit).
    pub to_si: f64,
    /// The unit as written (empty for none).
    pub written: &'static str,
}

/// The factor to SI of a force or moment unit as STAR-CCM+ writes it; `None` for another.
pub fn unit_factor(unit: &str) -> Option<f64> {
    const LBF: f64 = 4.448_221_615_260_5;
    let u: String = unit
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect::<String>()
        .replace(['*', '.', '-', '·'], "");
    Some(match u.as_str() {
        "" | "N" | "Nm" => 1.0,
        "mN" => 1e-3,
        "kN" | "kNm" => 1e3,
        "lbf" => LBF,
        "lbfft" | "ftlbf" => LBF * 0.3048,
        "lbfin" | "inlbf" => LBF * 0.0254,
        _ => return None,
    })
}

/// A header field split into its report name and unit: `Fx Monitor: Force (N)` ->
/// (`Fx Monitor`, `N`).
pub fn name_and_unit(field: &str) -> (String, String) {
    let f = field.trim().trim_matches('"').trim();
    let (body, unit) = match (f.rfind('('), f.ends_with(')')) {
        (Some(i), true) => (f[..i].trim(), f[i + 1..f.len() - 1].trim()),
        _ => (f, ""),
    };
    let name = body.split(':').next().unwrap_or(body).trim();
    (name.to_string(), unit.to_string())
}

/// A monitor or plot export.
#[derive(Debug, Clone, PartialEq)]
pub struct Monitors {
    /// The first column's name (`Iteration`, `Physical Time`).
    pub index_name: String,
    /// The first column is the physical time, s (else an iteration or time-step count).
    pub time_index: bool,
    /// The report name of each value column.
    pub names: Vec<String>,
    /// The unit of each value column as written.
    pub units: Vec<String>,
    /// The first column of each row.
    pub index: Vec<f64>,
    /// `values[c][row]`, converted to N and N m.
    pub values: Vec<Vec<f64>>,
    /// The line of a truncated last row that was dropped.
    pub truncated_line: Option<usize>,
}

fn split_csv(line: &str) -> Vec<&str> {
    let mut out: Vec<&str> = line.split(',').map(|f| f.trim()).collect();
    while out.last().is_some_and(|f| f.is_empty()) {
        out.pop();
    }
    out
}

/// The header of a monitor export: the columns' names and units, and each column's factor
/// to SI.
fn parse_header(header: &str, line: usize, path: &Path) -> Result<(Monitors, Vec<f64>)> {
    let fields = split_csv(header);
    if fields.len() < 2 {
        return Err(Error::format(
            path,
            Some(line),
            "a STAR-CCM+ export header with no value column",
        ));
    }
    let (index_name, index_unit) = name_and_unit(fields[0]);
    let time_index = index_name.to_ascii_lowercase().contains("time")
        && !index_name.to_ascii_lowercase().contains("step");
    if time_index && !(index_unit.is_empty() || index_unit == "s") {
        return Err(Error::format(
            path,
            Some(line),
            format!("the time column's unit is '{index_unit}': expected s"),
        ));
    }
    let mut names = Vec::new();
    let mut units = Vec::new();
    let mut factors = Vec::new();
    for f in &fields[1..] {
        let (n, u) = name_and_unit(f);
        let k = unit_factor(&u).ok_or_else(|| {
            Error::format(
                path,
                Some(line),
                format!(
                    "the column '{}' has the unit '{u}': expected a force or moment unit (N, kN, lbf, N-m, kN-m, lbf-ft)",
                    f.trim_matches('"')
                ),
            )
        })?;
        names.push(n);
        units.push(u);
        factors.push(k);
    }
    let m = Monitors {
        index_name,
        time_index,
        values: vec![Vec::new(); names.len()],
        names,
        units,
        index: Vec::new(),
        truncated_line: None,
    };
    Ok((m, factors))
}

/// Parse a monitor or plot export.
pub fn parse_monitors(text: &str, path: &Path) -> Result<Monitors> {
    let mut lines = text
        .trim_start_matches('\u{feff}')
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((h_ln, header)) = lines.next() else {
        return Err(Error::new(path, None, ErrorKind::Empty));
    };
    let (mut m, factors) = parse_header(header, h_ln + 1, path)?;
    let rows: Vec<(usize, &str)> = lines.collect();
    for (k, &(ln, line)) in rows.iter().enumerate() {
        let f = split_csv(line);
        let last = k + 1 == rows.len();
        if f.len() != factors.len() + 1 {
            if last && f.len() < factors.len() + 1 {
                m.truncated_line = Some(ln + 1);
                break;
            }
            return Err(Error::format(
                path,
                Some(ln + 1),
                format!(
                    "expected {} fields as the header has, found {}",
                    factors.len() + 1,
                    f.len()
                ),
            ));
        }
        let idx = match parse_f64(f[0].trim_matches('"'), path, ln + 1) {
            Ok(v) => v,
            Err(_) if last && !text.ends_with('\n') => {
                m.truncated_line = Some(ln + 1);
                break;
            }
            Err(e) => return Err(e),
        };
        if m.index.last().is_some_and(|&p| idx <= p) {
            return Err(Error::format(
                path,
                Some(ln + 1),
                format!(
                    "the {} {idx} does not follow the previous row's",
                    m.index_name
                ),
            ));
        }
        let mut row = Vec::with_capacity(factors.len());
        for (v, k) in f[1..].iter().zip(&factors) {
            row.push(parse_f64(v.trim_matches('"'), path, ln + 1)? * k);
        }
        m.index.push(idx);
        for (col, v) in m.values.iter_mut().zip(row) {
            col.push(v);
        }
    }
    if m.index.is_empty() {
        return Err(Error::format(path, None, "no data rows after the header"));
    }
    Ok(m)
}

/// A report summary: one value per report.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Report names.
    pub names: Vec<String>,
    /// Values, converted to N and N m.
    pub values: Vec<f64>,
    /// Units as written.
    pub units: Vec<String>,
}

/// Parse a report summary (`Report Name, Value, Unit,` rows).
pub fn parse_summary(text: &str, path: &Path) -> Result<Summary> {
    let mut s = Summary {
        names: Vec::new(),
        values: Vec::new(),
        units: Vec::new(),
    };
    let body = text.trim_start_matches('\u{feff}');
    for (k, line) in body
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .skip(1)
    {
        let ln = k + 1;
        let f: Vec<&str> = split_csv(line)
            .into_iter()
            .map(|x| x.trim_matches('"').trim())
            .collect();
        if f.len() < 2 || f.len() > 3 {
            return Err(Error::format(
                path,
                Some(ln),
                format!(
                    "expected 'Report Name, Value, Unit,' fields, found {} field(s)",
                    f.len()
                ),
            ));
        }
        let unit = f.get(2).copied().unwrap_or("");
        let to_si = unit_factor(unit).ok_or_else(|| {
            Error::format(
                path,
                Some(ln),
                format!("the report '{}' has the unit '{unit}': expected a force or moment unit (N, kN, lbf, N-m, kN-m, lbf-ft) or none", f[0]),
            )
        })?;
        s.values.push(parse_f64(f[1], path, ln)? * to_si);
        s.names.push(f[0].to_string());
        s.units.push(unit.to_string());
    }
    if s.names.is_empty() {
        return Err(Error::format(
            path,
            None,
            "a report summary with no report rows",
        ));
    }
    Ok(s)
}

/// Parse either kind from raw bytes (binary content refused).
pub fn parse_bytes(bytes: &[u8], kind: Kind, path: &Path) -> Result<StarFile> {
    let text = text_from_bytes(bytes, path)?;
    Ok(match kind {
        Kind::Monitors => StarFile::Monitors(parse_monitors(&text, path)?),
        Kind::Summary => StarFile::Summary(parse_summary(&text, path)?),
    })
}

/// One parsed STAR-CCM+ export.
#[derive(Debug, Clone, PartialEq)]
pub enum StarFile {
    /// A monitor or plot export.
    Monitors(Monitors),
    /// A report summary.
    Summary(Summary),
}
