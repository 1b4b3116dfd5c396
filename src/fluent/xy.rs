//! XY-plot files (`.xy`), as written by Fluent's plot panels and by monitors in XY format:
//!
//! ```text
//! (title "Drag History")
//! (labels "Iteration" "fx")
//!
//! ((xy/key/label "fx")
//! 1    -0.52
//! 2    -0.51
//! )
//! ```
//!
//! Several blocks, tab or space separated, x not necessarily monotonic, one-point blocks.

use super::names::quoted_names;
use crate::error::{parse_f64, Error, Result};
use std::path::Path;

/// One curve (`((xy/key/label "...")` block).
#[derive(Debug, Clone, PartialEq)]
pub struct XyCurve {
    /// The curve's label.
    pub label: String,
    /// 1-based line of the block's opening.
    pub line: usize,
    /// x values, in file order.
    pub x: Vec<f64>,
    /// y values, in file order.
    pub y: Vec<f64>,
}

/// A parsed XY-plot file.
#[derive(Debug, Clone, PartialEq)]
pub struct XyFile {
    /// `(title "...")`, when present.
    pub title: Option<String>,
    /// `(labels "x" "y")`, when present.
    pub labels: Vec<String>,
    /// The curves in file order.
    pub curves: Vec<XyCurve>,
}

/// One `x y` line of the open block `c` (line `ln`).
fn add_point(c: &mut XyCurve, line: &str, ln: usize, path: &Path) -> Result<()> {
    let f: Vec<&str> = line.split_whitespace().collect();
    if f.len() != 2 {
        return Err(Error::format(
            path,
            Some(ln),
            format!(
                "expected two numbers (x y) or ')' closing the block of line {}, found {} fields",
                c.line,
                f.len()
            ),
        ));
    }
    c.x.push(parse_f64(f[0], path, ln)?);
    c.y.push(parse_f64(f[1], path, ln)?);
    Ok(())
}

/// The block that `((xy/key/label "name")` on line `ln` opens (`rest` follows the prefix).
fn open_block(rest: &str, ln: usize, path: &Path) -> Result<XyCurve> {
    let label = match quoted_names(rest).as_deref() {
        Some([l]) if rest.trim_end().ends_with(')') => l.clone(),
        _ => {
            return Err(Error::format(
                path,
                Some(ln),
                "expected ((xy/key/label \"name\")",
            ))
        }
    };
    Ok(XyCurve {
        label,
        line: ln,
        x: Vec::new(),
        y: Vec::new(),
    })
}

/// Parse the text of an XY-plot file.
pub fn parse(text: &str, path: &Path) -> Result<XyFile> {
    let mut title = None;
    let mut labels = Vec::new();
    let mut curves: Vec<XyCurve> = Vec::new();
    let mut open: Option<XyCurve> = None;
    for (i, raw) in text.lines().enumerate() {
        let ln = i + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(c) = open.as_mut() {
            if line == ")" {
                curves.push(open.take().expect("open block"));
                continue;
            }
            add_point(c, line, ln, path)?;
            continue;
        }
        if let Some(rest) = line.strip_prefix("((xy/key/label") {
            open = Some(open_block(rest, ln, path)?);
        } else if let Some(rest) = line.strip_prefix("(title") {
            title = quoted_names(rest).and_then(|v| v.into_iter().next());
        } else if let Some(rest) = line.strip_prefix("(labels") {
            labels = quoted_names(rest).unwrap_or_default();
        } else {
            return Err(Error::format(
                path,
                Some(ln),
                format!(
                    "expected '(title', '(labels' or '((xy/key/label' outside a block, found '{}'",
                    line.chars().take(40).collect::<String>()
                ),
            ));
        }
    }
    if let Some(c) = open {
        return Err(Error::format(
            path,
            Some(c.line),
            format!("the block '{}' is not closed by ')'", c.label),
        ));
    }
    if curves.is_empty() {
        return Err(Error::format(
            path,
            None,
            "no ((xy/key/label ...) block found",
        ));
    }
    Ok(XyFile {
        title,
        labels,
        curves,
    })
}
