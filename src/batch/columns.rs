//! Which CFD column is which force or moment component.
//!
//! Recognised case-insensitively: `fx fy fz mx my mz`, `force-x`, `x-force`, `moment-x`,
//! `mom-x`, `f_x`, with separators `-`, `_`, `.` or spaces, and with suffixes such as
//! `-body`, `-total`, `_1`. A per-zone column `fx(hull)` belongs to its base name `fx`; the
//! zone columns of one base name are summed. `batch.toml` `[columns]` overrides recognition.

use crate::error::{Error, Result};
use std::path::Path;

/// CFD component names in order.
pub const COMPONENTS: [&str; 6] = ["fx", "fy", "fz", "mx", "my", "mz"];

/// Tokens that qualify a name without changing which component it is.
const QUALIFIERS: [&str; 9] = [
    "body", "total", "net", "report", "def", "rfile", "monitor", "mon", "cfd",
];

/// The base name of a column: the part before a per-zone `(zone)` suffix.
pub fn base_name(name: &str) -> &str {
    let t = name.trim();
    match (t.rfind('('), t.ends_with(')')) {
        (Some(i), true) if i > 0 => &t[..i],
        _ => t,
    }
}

/// The component index 0..6 (fx fy fz mx my mz) a column name denotes, if any.
pub fn recognise(name: &str) -> Option<usize> {
    let lower = base_name(name).to_ascii_lowercase();
    let joined: String = lower
        .split(|c: char| c == '-' || c == '_' || c == '.' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .filter(|t| !t.chars().all(|c| c.is_ascii_digit()))
        .filter(|t| !QUALIFIERS.contains(t))
        .collect();
    let (kind, axis) = if let Some(a) = joined
        .strip_prefix("force")
        .or_else(|| joined.strip_prefix('f'))
    {
        (0, a.to_string())
    } else if let Some(a) = joined
        .strip_prefix("moment")
        .or_else(|| joined.strip_prefix("mom"))
        .or_else(|| joined.strip_prefix('m'))
    {
        (3, a.to_string())
    } else if let Some(a) = joined.strip_suffix("force") {
        (0, a.to_string())
    } else if let Some(a) = joined.strip_suffix("moment") {
        (3, a.to_string())
    } else {
        return None;
    };
    match axis.as_str() {
        "x" => Some(kind),
        "y" => Some(kind + 1),
        "z" => Some(kind + 2),
        _ => None,
    }
}

/// The columns of every component that a file has (empty where it has none); an error only
/// when a component is ambiguous.
pub fn find_columns(
    columns: &[String],
    overrides: [Option<&str>; 6],
    path: &Path,
) -> Result<[Vec<usize>; 6]> {
    let mut out: [Vec<usize>; 6] = Default::default();
    for comp in 0..6 {
        let matches: Vec<usize> = match overrides[comp] {
            Some(want) => columns
                .iter()
                .enumerate()
                .filter(|(_, c)| c.as_str() == want || base_name(c) == want)
                .map(|(i, _)| i)
                .collect(),
            None => columns
                .iter()
                .enumerate()
                .filter(|(_, c)| recognise(c) == Some(comp))
                .map(|(i, _)| i)
                .collect(),
        };
        let mut bases: Vec<&str> = matches.iter().map(|&i| base_name(&columns[i])).collect();
        bases.sort_unstable();
        bases.dedup();
        if bases.len() > 1 {
            let what = format!(
                "{} is ambiguous: {} all match",
                COMPONENTS[comp],
                bases
                    .iter()
                    .map(|b| format!("'{b}'"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            return Err(column_error(&what, columns, path));
        }
        out[comp] = matches;
    }
    Ok(out)
}

/// The error for a component that no column provides.
pub fn missing_column(comp: usize, columns: &[String], path: &Path) -> Error {
    if columns.is_empty() {
        // A force report or transcript: blocks, not columns.
        let block = if comp < 3 {
            "a 'Forces - Direction Vector (x y z)' block"
        } else {
            "a 'Moments - Moment Center (x y z)' block"
        };
        return Error::format(
            path,
            None,
            format!(
                "no value for {}: expected {block} giving it, or batch.toml's `measured` leaving that component out (`measured = [\"X\", \"Y\"]` for drag and lift alone)",
                COMPONENTS[comp]
            ),
        );
    }
    column_error(
        &format!("no column for {}", COMPONENTS[comp]),
        columns,
        path,
    )
}

fn column_error(what: &str, columns: &[String], path: &Path) -> Error {
    Error::format(
        path,
        None,
        format!(
            "{what}; columns found: {}. Name the columns in batch.toml, for example:\n\
                     [columns]\n{}",
            columns
                .iter()
                .map(|c| format!("'{c}'"))
                .collect::<Vec<_>>()
                .join(", "),
            COMPONENTS
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    let guess = columns
                        .iter()
                        .find(|n| recognise(n) == Some(k))
                        .map(|n| base_name(n).to_string())
                        .unwrap_or_else(|| "<column name>".into());
                    format!("{c} = \"{guess}\"")
                })
                .collect::<Vec<_>>()
                .join("\n")
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn usual_names_are_recognised() {
        for (name, comp) in [
            ("fx", 0),
            ("FY", 1),
            ("force-z", 2),
            ("moment-x", 3),
            ("my-body", 4),
            ("Mz_1", 5),
            ("fx(hull)", 0),
            ("x-force", 0),
            ("mom_y", 4),
            ("force x total", 0),
        ] {
            assert_eq!(recognise(name), Some(comp), "{name}");
        }
        for name in [
            "flow-time",
            "drag_force",
            "cd",
            "fx-1-stabaxis",
            "mass",
            "f",
            "max-temp",
        ] {
            assert_eq!(recognise(name), None, "{name}");
        }
    }
}
