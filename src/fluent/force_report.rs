//! Force and moment text reports: `.frp` files written by `/report/forces/wall-forces` and
//! `wall-moments`, and console transcripts (`.trn`) holding GUI prints.
//!
//! A block is a title line, a group line, a `Zone` line, one row per wall zone, a dashed
//! rule and the `Net` row:
//!
//! ```text
//! Forces - Direction Vector (1 0 0)            scalar: Pressure Viscous Total [coefficients]
//! Forces                                       vector: (x y z) triplets
//! Moments - Moment Center (0.6 0 0)            vector moments about the centre
//! Moments - Moment Center (0 0 0) Moment Axis (0 0 1)   scalar moment about the axis
//! ```
//!
//! Group lines `Forces [N]` and the older `Forces (n)` are both accepted. A file may hold many
//! blocks (one per print); unrelated lines between blocks are skipped.

use crate::error::{parse_f64, Error, Result};
use std::path::Path;

/// Whether a block reports forces or moments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlockKind {
    /// `Forces ...` block, values in N.
    Forces,
    /// `Moments ...` block, values in N m.
    Moments,
}

/// The numbers of one row (zone or `Net`).
#[derive(Debug, Clone, PartialEq)]
pub enum ZoneValues {
    /// Scalar form: Pressure, Viscous, Total, then optionally the three coefficients.
    Scalar(Vec<f64>),
    /// Vector form: Pressure, Viscous, Total `(x y z)` triplets, then optionally coefficients.
    Vector(Vec<[f64; 3]>),
}

/// One printed block.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceBlock {
    /// Forces or moments.
    pub kind: BlockKind,
    /// 1-based line of the title.
    pub line: usize,
    /// `Direction Vector (x y z)` of a scalar force block, in the CFD frame.
    pub direction: Option<[f64; 3]>,
    /// `Moment Center (x y z)` of a moment block, CFD frame, m.
    pub centre: Option<[f64; 3]>,
    /// `Moment Axis (x y z)` of a scalar moment block.
    pub axis: Option<[f64; 3]>,
    /// The group line as printed (`Forces [N] ... Coefficients`).
    pub group: String,
    /// One row per wall zone: name and values.
    pub zones: Vec<(String, ZoneValues)>,
    /// The `Net` row.
    pub net: ZoneValues,
}

/// The dimensional total of a row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Total {
    /// Total along the block's direction or axis.
    Scalar(f64),
    /// Total vector.
    Vector([f64; 3]),
}

impl ZoneValues {
    /// The dimensional total: the third group (Total) when printed, else Pressure + Viscous.
    pub fn total(&self) -> Total {
        match self {
            ZoneValues::Scalar(v) => Total::Scalar(match v.len() {
                0 => 0.0,
                1 => v[0],
                2 => v[0] + v[1],
                _ => v[2],
            }),
            ZoneValues::Vector(v) => Total::Vector(match v.len() {
                0 => [0.0; 3],
                1 => v[0],
                2 => [v[0][0] + v[1][0], v[0][1] + v[1][1], v[0][2] + v[1][2]],
                _ => v[2],
            }),
        }
    }
}

/// A parsed force/moment report: all blocks in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceReport {
    /// The blocks, in the order they were printed.
    pub blocks: Vec<ForceBlock>,
}

/// A block's title line: what it reports and the vectors it names (CFD frame).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Title {
    kind: BlockKind,
    /// A force block's direction vector.
    direction: Option<[f64; 3]>,
    /// A moment block's moment centre, m.
    centre: Option<[f64; 3]>,
    /// A moment block's moment axis.
    axis: Option<[f64; 3]>,
}

impl Title {
    fn of(kind: BlockKind) -> Self {
        Title {
            kind,
            direction: None,
            centre: None,
            axis: None,
        }
    }
}

fn triplet(s: &str) -> Option<([f64; 3], &str)> {
    let s = s.trim_start();
    let body = s.strip_prefix('(')?;
    let end = body.find(')')?;
    let nums: Vec<f64> = body[..end]
        .split_whitespace()
        .map(|t| t.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<Vec<_>>>()?;
    let v = match nums.as_slice() {
        [x, y, z] => [*x, *y, *z],
        _ => return None,
    };
    Some((v, &body[end + 1..]))
}

/// Parse a block title line; `None` when the line is not one.
fn parse_title(line: &str) -> Option<Title> {
    let t = line.trim();
    let (kind, rest) = if let Some(r) = t.strip_prefix("Forces") {
        (BlockKind::Forces, r)
    } else if let Some(r) = t.strip_prefix("Moments") {
        (BlockKind::Moments, r)
    } else {
        return None;
    };
    let rest = rest.trim();
    if rest.is_empty() {
        return Some(Title::of(kind));
    }
    let rest = rest.strip_prefix('-')?.trim_start();
    match kind {
        BlockKind::Forces => {
            let (d, tail) = triplet(rest.strip_prefix("Direction Vector")?)?;
            tail.trim().is_empty().then_some(Title {
                direction: Some(d),
                ..Title::of(kind)
            })
        }
        BlockKind::Moments => {
            let (c, tail) = triplet(rest.strip_prefix("Moment Center")?)?;
            let tail = tail.trim();
            if tail.is_empty() {
                return Some(Title {
                    centre: Some(c),
                    ..Title::of(kind)
                });
            }
            let (a, tail) = triplet(tail.strip_prefix("Moment Axis")?)?;
            tail.trim().is_empty().then_some(Title {
                centre: Some(c),
                axis: Some(a),
                ..Title::of(kind)
            })
        }
    }
}

fn word(kind: BlockKind) -> &'static str {
    match kind {
        BlockKind::Forces => "Forces",
        BlockKind::Moments => "Moments",
    }
}

fn next_nonblank<'a>(lines: &[&'a str], from: usize) -> Option<(usize, &'a str)> {
    (from..lines.len())
        .map(|i| (i, lines[i].trim()))
        .find(|(_, l)| !l.is_empty())
}

/// Whether `text` holds at least one force or moment block (title followed by its group line).
pub fn has_block(text: &str) -> bool {
    let lines: Vec<&str> = text.lines().collect();
    lines.iter().enumerate().any(|(i, l)| {
        parse_title(l).is_some_and(|t| {
            next_nonblank(&lines, i + 1).is_some_and(|(_, g)| g.starts_with(word(t.kind)))
        })
    })
}

fn parse_row(rest: &str, path: &Path, ln: usize) -> Result<ZoneValues> {
    if rest.contains('(') {
        let mut out = Vec::new();
        let mut s = rest.trim();
        while !s.is_empty() {
            let Some((v, tail)) = triplet(s) else {
                return Err(Error::format(
                    path,
                    Some(ln),
                    format!(
                        "expected '(x y z)' triplets of numbers, found '{}'",
                        s.chars().take(40).collect::<String>()
                    ),
                ));
            };
            out.push(v);
            s = tail.trim();
        }
        Ok(ZoneValues::Vector(out))
    } else {
        let v: Result<Vec<f64>> = rest
            .split_whitespace()
            .map(|f| parse_f64(f, path, ln))
            .collect();
        let v = v?;
        if v.is_empty() {
            return Err(Error::format(
                path,
                Some(ln),
                "expected numbers after the zone name",
            ));
        }
        Ok(ZoneValues::Scalar(v))
    }
}

/// Refuse a group line whose unit (`[N]`, `(n)`, `[N-m]` ...) is not SI: a report in
/// `lbf` or `kgf` would otherwise be read as newtons.
fn check_unit(group: &str, kind: BlockKind, path: &Path, line: usize) -> Result<()> {
    let rest = &group[word(kind).len()..];
    let open = rest.find(['[', '(']);
    let Some(o) = open else { return Ok(()) };
    let close = rest[o + 1..].find([']', ')']).map(|c| o + 1 + c);
    let Some(c) = close else { return Ok(()) };
    let unit = rest[o + 1..c].trim().to_ascii_lowercase().replace(' ', "");
    let ok = match kind {
        BlockKind::Forces => unit == "n",
        BlockKind::Moments => matches!(unit.as_str(), "n-m" | "nm" | "n*m" | "n.m"),
    };
    if ok {
        return Ok(());
    }
    Err(Error::invalid(
        path,
        Some(line),
        format!(
            "{} in '{}': expected {} (SI); export the report in SI units",
            word(kind),
            &rest[o + 1..c],
            match kind {
                BlockKind::Forces => "N",
                BlockKind::Moments => "N-m",
            }
        ),
    ))
}

/// Refuse line `i` when it starts a block (its group line follows) but its title's vector
/// is not three numbers: a centre `(-0.6 0)` would otherwise be skipped with its block, or
/// read with a guessed third value.
fn malformed_title(lines: &[&str], i: usize, path: &Path) -> Result<()> {
    let t = lines[i].trim();
    for kind in [BlockKind::Forces, BlockKind::Moments] {
        let opens = t
            .strip_prefix(word(kind))
            .is_some_and(|r| r.trim_start().starts_with('-'));
        if opens && next_nonblank(lines, i + 1).is_some_and(|(_, g)| g.starts_with(word(kind))) {
            return Err(Error::format(
                path,
                Some(i + 1),
                format!(
                    "expected '{}' with three numbers in its parentheses, found '{t}'",
                    match kind {
                        BlockKind::Forces => "Forces - Direction Vector (x y z)",
                        BlockKind::Moments =>
                            "Moments - Moment Center (x y z) [Moment Axis (x y z)]",
                    }
                ),
            ));
        }
    }
    Ok(())
}

/// The farthest a `Moment Center` may be from the CFD origin, m: the reach of any hull
/// hydrofit takes (`hydrosim::hull::MAX_REACH_M`, which this module may not import).
pub const MAX_CENTRE_M: f64 = 500.0;

/// Refuse a `Moment Center` beyond [`MAX_CENTRE_M`] of the CFD origin: no hull reaches that
/// far, so the numbers are in other units (`(-600 0 0)`: millimetres).
fn check_centre(centre: Option<[f64; 3]>, path: &Path, line: usize) -> Result<()> {
    let reach = MAX_CENTRE_M;
    match centre {
        Some(c) if c.iter().any(|x| x.abs() > reach) => Err(Error::invalid(
            path,
            Some(line),
            format!(
                "Moment Center ({} {} {}): expected a point within {reach} m of the CFD origin, in metres (no hull reaches further: millimetres?)",
                c[0], c[1], c[2]
            ),
        )),
        _ => Ok(()),
    }
}

/// A block's zone rows (name and values) and its `Net` row.
type ZoneRows = (Vec<(String, ZoneValues)>, ZoneValues);

/// The zone rows of a block from line index `from` to its `Net` row, and the index of the
/// line after it.
fn zone_rows(
    lines: &[&str],
    from: usize,
    title_ln: usize,
    path: &Path,
) -> Result<(ZoneRows, usize)> {
    let mut zones = Vec::new();
    let mut j = from;
    loop {
        let Some((k, row)) = next_nonblank(lines, j) else {
            return Err(Error::format(
                path,
                Some(lines.len()),
                format!("the block at line {title_ln} ends before its 'Net' row"),
            ));
        };
        j = k + 1;
        if row.starts_with("---") {
            continue;
        }
        let (name, rest) = row.split_once(char::is_whitespace).unwrap_or((row, ""));
        let vals = parse_row(rest, path, k + 1)?;
        if name == "Net" {
            return Ok(((zones, vals), j));
        }
        zones.push((name.to_string(), vals));
    }
}

/// Parse every force and moment block of a report or transcript.
pub fn parse(text: &str, path: &Path) -> Result<ForceReport> {
    let lines: Vec<&str> = text.lines().collect();
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let Some(Title {
            kind,
            direction,
            centre,
            axis,
        }) = parse_title(lines[i])
        else {
            malformed_title(&lines, i, path)?;
            i += 1;
            continue;
        };
        let title_ln = i + 1;
        check_centre(centre, path, title_ln)?;
        let Some((g, group)) =
            next_nonblank(&lines, i + 1).filter(|(_, g)| g.starts_with(word(kind)))
        else {
            i += 1;
            continue;
        };
        check_unit(group, kind, path, g + 1)?;
        let Some((z, zone_hdr)) = next_nonblank(&lines, g + 1) else {
            return Err(Error::format(
                path,
                Some(g + 1),
                "block ends after its group line: expected a 'Zone' header",
            ));
        };
        if !zone_hdr.starts_with("Zone") {
            return Err(Error::format(
                path,
                Some(z + 1),
                format!("expected the 'Zone' header line of the block at line {title_ln}"),
            ));
        }
        let ((zones, net), j) = zone_rows(&lines, z + 1, title_ln, path)?;
        blocks.push(ForceBlock {
            kind,
            line: title_ln,
            direction,
            centre,
            axis,
            group: group.to_string(),
            zones,
            net,
        });
        i = j;
    }
    if blocks.is_empty() {
        return Err(Error::format(
            path,
            None,
            "no 'Forces' or 'Moments' block with its group line was found",
        ));
    }
    Ok(ForceReport { blocks })
}
