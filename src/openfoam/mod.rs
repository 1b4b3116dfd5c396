//! Readers for OpenFOAM's force function objects, detected from the content (the `# Time`
//! header line and the title above it), never from the file name or the version banner:
//!
//! - the Foundation's `forces.dat` (OpenFOAM.org 2.x to 11): `# Time forces(pressure
//!   viscous) moments(pressure viscous)`, vectors in parentheses, and the 4.x and later
//!   form with a third `porous` vector in each group ([`Layout::Grouped`]);
//! - ESI's (openfoam.com v1906 and later) `force.dat` and `moment.dat`: `# Force` or
//!   `# Moment` and `# Time total_x total_y total_z pressure_x ... viscous_z` (the total
//!   first; [`Layout::Columns`]);
//! - force coefficients, `forceCoeffs.dat` (`Cm Cd Cl Cl(f) Cl(r)`) and `coefficient.dat`
//!   in either column order (v2006 `Cd Cs Cl CmRoll CmPitch CmYaw ...`, v2312 `Cd Cd(f)
//!   Cd(r) Cl ...`), columns found by name ([`Layout::Coefficients`], [`coefficients`]).
//!
//! [`case`] turns a case's `postProcessing/<object>/` folder (time folders, `_N` files) into
//! one history.

pub mod case;
pub mod coefficients;
mod names;
mod rows;

use crate::error::{Error, ErrorKind, Result};
use std::path::Path;

/// A part of a force or moment that OpenFOAM writes apart.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum LoadPart {
    /// The pressure force on the patches.
    Pressure,
    /// The viscous (wall shear) force.
    Viscous,
    /// The force of porous zones (OpenFOAM 4.x and later, zero without porosity).
    Porous,
}

impl LoadPart {
    /// `pressure`, `viscous` or `porous`, as the files name them.
    pub fn name(self) -> &'static str {
        match self {
            LoadPart::Pressure => "pressure",
            LoadPart::Viscous => "viscous",
            LoadPart::Porous => "porous",
        }
    }

    fn parse(s: &str) -> Option<LoadPart> {
        match s.to_ascii_lowercase().as_str() {
            "pressure" => Some(LoadPart::Pressure),
            "viscous" => Some(LoadPart::Viscous),
            "porous" => Some(LoadPart::Porous),
            _ => None,
        }
    }
}

/// Forces or moments.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LoadKind {
    /// Forces, N.
    Force,
    /// Moments about the file's `CofR`, N m.
    Moment,
}

/// What a file's columns are.
#[derive(Debug, Clone, PartialEq)]
pub enum Layout {
    /// The Foundation's `forces.dat`: per row a group of force vectors and a group of moment
    /// vectors, one vector per part; the total is their sum.
    Grouped {
        /// The parts of each group, in order.
        parts: Vec<LoadPart>,
    },
    /// ESI's `force.dat` or `moment.dat`: a total vector first, then one per part.
    Columns {
        /// Forces or moments.
        kind: LoadKind,
        /// The parts after the total, in order.
        parts: Vec<LoadPart>,
    },
    /// A force-coefficient file: named coefficient columns.
    Coefficients,
}

impl Layout {
    /// The layout in words, for notes and errors.
    pub fn describe(&self) -> String {
        let names = |p: &[LoadPart]| p.iter().map(|p| p.name()).collect::<Vec<_>>().join(" ");
        match self {
            Layout::Grouped { parts } => format!("OpenFOAM.org forces ({})", names(parts)),
            Layout::Columns { kind, parts } => format!(
                "OpenFOAM (ESI) {} (total {})",
                if *kind == LoadKind::Force {
                    "force"
                } else {
                    "moment"
                },
                names(parts)
            ),
            Layout::Coefficients => "OpenFOAM force coefficients".into(),
        }
    }
}

/// The header of a file: its title, the `key : value` lines and the `# Time` line's column
/// names.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Header {
    /// The first comment line (`Force`, `Moment`, `Forces`, `Force coefficients`).
    pub title: String,
    /// `key : value` comment lines, in order (`CofR`, `magUInf`, `dragDir`, ...), with
    /// their 1-based lines.
    pub entries: Vec<(String, String, usize)>,
    /// The data columns after the time, as named by the `# Time` line (vectors of the
    /// grouped layout flattened to `pressure_x`, ...; see [`Layout`]).
    pub columns: Vec<String>,
    /// The 1-based line of the `# Time` line.
    pub time_line: usize,
}

impl Header {
    /// The value of a `key : value` line, if any.
    pub fn entry(&self, key: &str) -> Option<&str> {
        self.entries
            .iter()
            .rev()
            .find(|(k, _, _)| k.eq_ignore_ascii_case(key))
            .map(|(_, v, _)| v.as_str())
    }

    /// A vector entry `(x y z)`, if present and well formed.
    pub fn vector(&self, key: &str) -> Option<[f64; 3]> {
        parse_vector(self.entry(key)?)
    }

    /// A scalar entry, if present and a finite number.
    pub fn scalar(&self, key: &str) -> Option<f64> {
        self.entry(key)?
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
    }

    /// The centre of rotation the moments are about (`CofR`, or `centreOfRotation`), m.
    pub fn centre(&self) -> Option<[f64; 3]> {
        self.vector("CofR")
            .or_else(|| self.vector("centreOfRotation"))
    }

    /// [`Header::centre`], with a `CofR` line that is not three finite numbers refused
    /// (naming its line) rather than taken as absent.
    pub fn checked_centre(&self, path: &Path) -> Result<Option<[f64; 3]>> {
        for (k, v, line) in self.entries.iter().rev() {
            if k.eq_ignore_ascii_case("CofR") || k.eq_ignore_ascii_case("centreOfRotation") {
                return parse_vector(v).map(Some).ok_or_else(|| {
                    Error::format(
                        path,
                        Some(*line),
                        format!("the centre of rotation '{v}': expected three numbers, (x y z) in metres"),
                    )
                });
            }
        }
        Ok(None)
    }
}

/// `(x y z)` as three numbers.
pub fn parse_vector(s: &str) -> Option<[f64; 3]> {
    let t = s.trim().strip_prefix('(')?.strip_suffix(')')?;
    let v: Vec<f64> = t
        .split_ascii_whitespace()
        .map(|x| x.parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .ok()?;
    match v[..] {
        [x, y, z] if v.iter().all(|a| a.is_finite()) => Some([x, y, z]),
        _ => None,
    }
}

/// One parsed OpenFOAM force-output file.
#[derive(Debug, Clone, PartialEq)]
pub struct FoamFile {
    /// What the columns are.
    pub layout: Layout,
    /// The header.
    pub header: Header,
    /// Time of each row (s of flow time, or the iteration of a steady solver), increasing.
    pub time: Vec<f64>,
    /// The data columns (`values[c][row]`), named by `header.columns`.
    pub values: Vec<Vec<f64>>,
    /// The line of a truncated last row that was dropped.
    pub truncated_line: Option<usize>,
    /// Rows whose time repeats an earlier row's (a restart within one file), the later kept.
    pub duplicates_replaced: usize,
}

impl FoamFile {
    /// The column named `name`, if any.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.header.columns.iter().position(|c| c == name)?;
        Some(&self.values[i])
    }
}

/// Whether `bytes` (a file's beginning) looks like an OpenFOAM force-output file: its first
/// non-blank line is a `#` comment (no Fluent or STAR-CCM+ export begins so); [`parse`]
/// then says what its header lacks.
pub fn sniff(bytes: &[u8]) -> bool {
    let text = String::from_utf8_lossy(&bytes[..bytes.len().min(1 << 16)]);
    let first = text
        .trim_start_matches('\u{feff}')
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty());
    first.is_some_and(|l| l.starts_with('#'))
}

/// The names after `Time` of a `# Time ...` line, if it is one.
fn time_line_names(line: &str) -> Option<&str> {
    let rest = line.trim().strip_prefix('#')?.trim_start();
    let word = rest.split_ascii_whitespace().next()?;
    word.eq_ignore_ascii_case("time")
        .then(|| rest[word.len()..].trim())
}

/// The layout and flattened column names of a `# Time` line; `title` tells forces from
/// moments in ESI's files.
fn layout_of(names: &str, title: &str, path: &Path, line: usize) -> Result<(Layout, Vec<String>)> {
    let lower = names.to_ascii_lowercase();
    if lower.starts_with("forces(") || lower.starts_with("force(") {
        return grouped_layout(names, path, line);
    }
    let tokens: Vec<&str> = names
        .split(|c: char| c.is_ascii_whitespace() || c == ',')
        .filter(|t| !t.is_empty())
        .collect();
    if tokens
        .first()
        .is_some_and(|t| t.eq_ignore_ascii_case("total_x"))
    {
        return columns_layout(&tokens, title, path, line);
    }
    if tokens
        .iter()
        .any(|t| names::Coefficient::parse(t).is_some())
    {
        return Ok((
            Layout::Coefficients,
            tokens.iter().map(|t| t.to_string()).collect(),
        ));
    }
    Err(Error::format(
        path,
        Some(line),
        format!(
            "an OpenFOAM header line '# Time {}' of no known layout: expected \
             'forces(pressure viscous [porous]) moment(...)' (OpenFOAM.org forces.dat), \
             'total_x total_y total_z pressure_x ...' (ESI force.dat or moment.dat) or \
             coefficient names (Cd Cs Cl CmRoll CmPitch CmYaw, or Cm Cd Cl)",
            names.chars().take(80).collect::<String>()
        ),
    ))
}

/// `forces(pressure viscous porous) moment(pressure viscous porous)`.
fn grouped_layout(names: &str, path: &Path, line: usize) -> Result<(Layout, Vec<String>)> {
    let mut groups: Vec<(String, Vec<LoadPart>)> = Vec::new();
    let mut rest = names;
    while let Some(open) = rest.find('(') {
        let close = rest[open..].find(')').map(|k| open + k).ok_or_else(|| {
            Error::format(path, Some(line), "an unclosed '(' in the '# Time' line")
        })?;
        let word = rest[..open].trim().to_ascii_lowercase();
        let parts: Option<Vec<LoadPart>> = rest[open + 1..close]
            .split(|c: char| c.is_ascii_whitespace() || c == ',')
            .filter(|t| !t.is_empty())
            .map(LoadPart::parse)
            .collect();
        let parts = parts.filter(|p| !p.is_empty()).ok_or_else(|| {
            Error::format(
                path,
                Some(line),
                format!(
                    "the group '{}' names parts other than pressure, viscous and porous",
                    &rest[..=close].trim()
                ),
            )
        })?;
        groups.push((word, parts));
        rest = &rest[close + 1..];
    }
    let ok = groups.len() == 2
        && groups[0].0.starts_with("force")
        && groups[1].0.starts_with("moment")
        && groups[0].1 == groups[1].1;
    if !ok {
        return Err(Error::format(
            path,
            Some(line),
            "expected a forces group and a moment group with the same parts, \
             'forces(pressure viscous) moment(pressure viscous)'",
        ));
    }
    let parts = groups.swap_remove(0).1;
    let mut cols = Vec::new();
    for kind in ["f", "m"] {
        for p in &parts {
            for a in ["x", "y", "z"] {
                cols.push(format!("{}_{kind}{a}", p.name()));
            }
        }
    }
    Ok((Layout::Grouped { parts }, cols))
}

/// `total_x total_y total_z pressure_x pressure_y pressure_z viscous_x ...`.
fn columns_layout(
    tokens: &[&str],
    title: &str,
    path: &Path,
    line: usize,
) -> Result<(Layout, Vec<String>)> {
    let kind = match title.to_ascii_lowercase().as_str() {
        t if t.starts_with("moment") => LoadKind::Moment,
        t if t.starts_with("force") => LoadKind::Force,
        _ => {
            return Err(Error::format(
                path,
                Some(line),
                format!(
                    "an ESI force or moment file whose title line is '# {title}': expected \
                     '# Force' or '# Moment' above the '# Time' line (forces and moments \
                     share the column names, so the title tells them apart)"
                ),
            ))
        }
    };
    let bad = || {
        Error::format(
            path,
            Some(line),
            format!(
                "expected vectors 'total_x total_y total_z', then 'pressure_x ...', \
                 'viscous_x ...' (and 'porous_x ...'), found '{}'",
                tokens.join(" ")
            ),
        )
    };
    if tokens.len() % 3 != 0 {
        return Err(bad());
    }
    let mut parts = Vec::new();
    for (k, chunk) in tokens.chunks(3).enumerate() {
        let base = chunk[0].strip_suffix("_x").ok_or_else(bad)?;
        if chunk[1] != format!("{base}_y") || chunk[2] != format!("{base}_z") {
            return Err(bad());
        }
        match (k, LoadPart::parse(base)) {
            (0, _) if base.eq_ignore_ascii_case("total") => {}
            (k, Some(p)) if k > 0 && !parts.contains(&p) => parts.push(p),
            _ => return Err(bad()),
        }
    }
    let letter = if kind == LoadKind::Force { "f" } else { "m" };
    let cols = tokens
        .chunks(3)
        .flat_map(|c| {
            let base = c[0].trim_end_matches("_x").to_string();
            ["x", "y", "z"].map(|a| format!("{base}_{letter}{a}"))
        })
        .collect();
    Ok((Layout::Columns { kind, parts }, cols))
}

/// The header of the text: title, entries and the `# Time` line, and where data begins.
fn parse_header(text: &str, path: &Path) -> Result<(Header, Layout, usize)> {
    let mut header = Header::default();
    let mut offset = 0;
    for (k, raw) in text.split_inclusive('\n').enumerate() {
        offset += raw.len();
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        let Some(comment) = line.strip_prefix('#') else {
            break;
        };
        if let Some(names) = time_line_names(line) {
            header.time_line = k + 1;
            let (layout, cols) = layout_of(names, &header.title, path, k + 1)?;
            header.columns = cols;
            return Ok((header, layout, offset));
        }
        let c = comment.trim();
        if let Some((key, value)) = c.split_once(':') {
            header
                .entries
                .push((key.trim().to_string(), value.trim().to_string(), k + 1));
        } else if header.title.is_empty() && header.entries.is_empty() {
            header.title = c.to_string();
        }
    }
    Err(Error::format(
        path,
        None,
        "an OpenFOAM force file without its '# Time ...' header line: expected the column \
         names above the first data row",
    ))
}

/// Parse an OpenFOAM force-output file from its bytes (binary content refused).
pub fn parse_bytes(bytes: &[u8], path: &Path) -> Result<FoamFile> {
    // The text is read in place: a history of 10^6 rows is not copied.
    let binary = || Error::new(path, None, ErrorKind::Binary);
    if bytes.contains(&0) {
        return Err(binary());
    }
    let text = std::str::from_utf8(bytes).map_err(|_| binary())?;
    parse(text.strip_prefix('\u{feff}').unwrap_or(text), path)
}

/// Parse an OpenFOAM force-output file.
pub fn parse(text: &str, path: &Path) -> Result<FoamFile> {
    if text.trim().is_empty() {
        return Err(Error::new(path, None, ErrorKind::Empty));
    }
    let (header, layout, data_start) = parse_header(text, path)?;
    let rows = rows::parse_rows(
        &text[data_start..],
        header.time_line,
        header.columns.len(),
        path,
    )?;
    if rows.time.is_empty() {
        return Err(Error::format(
            path,
            None,
            "no data rows after the '# Time' header line",
        ));
    }
    Ok(FoamFile {
        layout,
        header,
        time: rows.time,
        values: rows.values,
        truncated_line: rows.truncated_line,
        duplicates_replaced: rows.duplicates,
    })
}

/// Read and parse an OpenFOAM force-output file from disk.
pub fn read(path: &Path) -> Result<FoamFile> {
    parse_bytes(&crate::error::read_bytes(path)?, path)
}

#[cfg(test)]
mod tests;
