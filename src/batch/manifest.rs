//! The manifest `cases.csv`: `file,rudder_deg,axis,direction,speed_mps`, one row per CFD run.
//! `axis` and `direction` give the inflow at the CFD inlet, in the CFD frame (or the body
//! velocity, when `batch.toml` says `velocity = "body"`). `file` is relative to the batch
//! folder and must stay inside it.
//!
//! Combined-motion runs add any of four optional columns (empty or absent: 0):
//! `drift_deg` (drift angle beta = atan2(v, u), positive when the robot moves to starboard
//! through the water), `attack_deg` (angle of attack alpha = atan2(w, u), positive when it
//! moves down), `yaw_rate_rad_s` and `pitch_rate_rad_s` (a rotating reference frame at r or
//! q: the CFD rotating-arm test). Their `axis`, `direction` and `speed_mps` give the forward
//! motion at the resultant speed U, so the body velocity is
//! `u = U cos(alpha) cos(beta)`, `v = U sin(beta)`, `w = U sin(alpha) cos(beta)`. Fluent
//! reports a rotating-frame run's forces in the rotating frame, which for a steady turn is
//! the body frame. They are read like every run, through the batch's CFD-to-body axes, about
//! the run's moment centre moved to CO. Such runs are not single-axis runs: the damping fits
//! leave them out. Any other column is refused (a misspelt one would read as 0), except a
//! free-text `note` or `notes`.

use super::files::DirIndex;
use super::frame::CfdAxis;
pub use super::motion::Motion;
use crate::error::{Error, Result};
use hydrosim::frame::Direction;
use std::collections::HashMap;
use std::path::{Component, Path, PathBuf};

/// The grid key of a run: rudder angle, axis, direction and speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CaseKey {
    /// Rudder angle in micro-degrees (exact comparison of decimal inputs).
    pub rudder_udeg: i64,
    /// The CFD axis of the inflow.
    pub axis: CfdAxis,
    /// The inflow's sense along it.
    pub direction: Direction,
    /// Speed in micrometres per second.
    pub speed_ums: i64,
}

impl CaseKey {
    /// Build the key of a case from its values.
    pub fn new(rudder_deg: f64, axis: CfdAxis, direction: Direction, speed_mps: f64) -> Self {
        CaseKey {
            rudder_udeg: (rudder_deg * 1e6).round() as i64,
            axis,
            direction,
            speed_ums: (speed_mps * 1e6).round() as i64,
        }
    }

    /// `rudder=-5 x+ 0.3 m/s` style description.
    pub fn describe(&self) -> String {
        format!(
            "rudder {} deg, inflow {}{} at {} m/s",
            self.rudder_udeg as f64 / 1e6,
            self.axis,
            self.direction.symbol(),
            self.speed_ums as f64 / 1e6
        )
    }
}

/// One manifest row.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// 1-based line in `cases.csv`.
    pub line: usize,
    /// The file as written in the manifest (relative, `/`-separated).
    pub file: String,
    /// The resolved path of the run's first file (the one errors name).
    pub path: PathBuf,
    /// Every file of the run, resolved: one, or several when the run is spread over
    /// several report definitions (`;`-separated in the manifest, or a pattern).
    pub files: Vec<PathBuf>,
    /// Rudder angle, degrees.
    pub rudder_deg: f64,
    /// The CFD axis of the inflow.
    pub axis: CfdAxis,
    /// The inflow's sense along it.
    pub direction: Direction,
    /// Speed, m/s (positive; the resultant speed of a combined-motion run).
    pub speed_mps: f64,
    /// Drift, angle of attack and rotation (all 0 for a single-axis run).
    pub motion: Motion,
}

impl Case {
    /// The grid key (of the single-axis grid; a combined-motion run shares its forward
    /// run's key).
    pub fn key(&self) -> CaseKey {
        CaseKey::new(self.rudder_deg, self.axis, self.direction, self.speed_mps)
    }

    /// What tells two runs apart: the key and the combined motion, in micro-units.
    fn identity(&self) -> (CaseKey, [i64; 4]) {
        let m = &self.motion;
        let q = |v: f64| (v * 1e6).round() as i64;
        (
            self.key(),
            [
                q(m.drift_deg),
                q(m.attack_deg),
                q(m.yaw_rate_rad_s),
                q(m.pitch_rate_rad_s),
            ],
        )
    }
}

/// The optional combined-motion columns, in [`Motion`]'s order.
const MOTION_COLUMNS: [&str; 4] = [
    "drift_deg",
    "attack_deg",
    "yaw_rate_rad_s",
    "pitch_rate_rad_s",
];

const COLUMNS: [&str; 5] = ["file", "rudder_deg", "axis", "direction", "speed_mps"];

/// Check that `rel` is a relative path that stays inside the batch folder, lexically.
fn inside(rel: &str) -> bool {
    let mut depth: i32 = 0;
    for c in Path::new(rel).components() {
        match c {
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::ParentDir => {
                depth -= 1;
                if depth < 0 {
                    return false;
                }
            }
            Component::RootDir | Component::Prefix(_) => return false,
        }
    }
    depth > 0
}

/// Read and validate `cases.csv` of the batch folder `dir`.
pub fn read(dir: &Path) -> Result<Vec<Case>> {
    read_with(dir, &mut DirIndex::new())
}

/// [`read`], listing folders through `index` (shared with the rest of the batch's loading).
pub fn read_with(dir: &Path, index: &mut DirIndex) -> Result<Vec<Case>> {
    let path = dir.join("cases.csv");
    let text = crate::error::read_text(&path)?;
    parse_with(&text, &path, dir, index)
}

/// Parse manifest text; `path` is the manifest (for errors), `dir` the batch folder.
pub fn parse(text: &str, path: &Path, dir: &Path) -> Result<Vec<Case>> {
    parse_with(text, path, dir, &mut DirIndex::new())
}

/// [`parse`] with a shared folder index. The `file` field names one file, several separated
/// by `;`, or file-name patterns (`runs/r0_x+_0.3/*-rfile.out`); each must stay inside the
/// batch folder, and no file may belong to two runs.
pub fn parse_with(text: &str, path: &Path, dir: &Path, index: &mut DirIndex) -> Result<Vec<Case>> {
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .flexible(true)
        .from_reader(text.as_bytes());
    let (headers, col) = header_columns(&mut rdr, path)?;
    let motion_col: [Option<usize>; 4] =
        MOTION_COLUMNS.map(|name| headers.iter().position(|h| h == name));
    let canon_dir = dir.canonicalize().map_err(|e| Error::io(dir, e))?;
    let mut cases: Vec<Case> = Vec::new();
    let mut seen_key: HashMap<(CaseKey, [i64; 4]), usize> = HashMap::new();
    let mut seen_file: HashMap<PathBuf, usize> = HashMap::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let line = e.position().map(|p| p.line() as usize);
            Error::format(path, line, format!("unreadable row: {e}"))
        })?;
        let line = rec.position().map(|p| p.line() as usize).unwrap_or(0);
        if rec.len() > headers.len() {
            return Err(Error::format(
                path,
                Some(line),
                format!(
                    "expected {} fields as in the header, found {}",
                    headers.len(),
                    rec.len()
                ),
            ));
        }
        let row = row_fields(&rec, headers.len(), &col, path, line)?;
        let motion = motion_fields(&rec, &motion_col, path, line)?;
        let files = index.resolve(dir, &row.file, path, line)?;
        let canons = regular_files_inside(&files, dir, &canon_dir, path, line)?;
        let case = Case {
            line,
            file: row.file,
            path: files[0].clone(),
            files,
            rudder_deg: row.rudder_deg,
            axis: row.axis,
            direction: row.direction,
            speed_mps: row.speed_mps,
            motion,
        };
        if let Some(prev) = seen_key.insert(case.identity(), line) {
            return Err(duplicate(&case, path, line, prev));
        }
        for (canon, shown) in canons {
            if let Some(prev) = seen_file.insert(canon, line) {
                return Err(Error::invalid(
                    path,
                    Some(line),
                    format!("file '{shown}' is already used on line {prev}"),
                ));
            }
        }
        cases.push(case);
    }
    if cases.is_empty() {
        return Err(Error::format(
            path,
            None,
            "no runs: expected at least one row after the header",
        ));
    }
    Ok(cases)
}

/// The error of a run whose case (and combined motion) is already on line `prev`.
fn duplicate(case: &Case, path: &Path, line: usize, prev: usize) -> Error {
    let m = case.motion.describe();
    Error::invalid(
        path,
        Some(line),
        format!(
            "duplicate run: {}{} is already on line {prev}",
            case.key().describe(),
            if m.is_empty() {
                String::new()
            } else {
                format!(", {m}")
            }
        ),
    )
}

/// The header record and the position of each of [`COLUMNS`] in it.
fn header_columns(
    rdr: &mut csv::Reader<&[u8]>,
    path: &Path,
) -> Result<(csv::StringRecord, [usize; 5])> {
    let headers = rdr
        .headers()
        .map_err(|e| Error::format(path, Some(1), format!("unreadable header: {e}")))?
        .clone();
    if headers.is_empty() || (headers.len() == 1 && headers[0].is_empty()) {
        return Err(Error::new(path, None, crate::error::ErrorKind::Empty));
    }
    let mut col = [0usize; 5];
    for (k, name) in COLUMNS.iter().enumerate() {
        col[k] = headers.iter().position(|h| h == *name).ok_or_else(|| {
            Error::format(
                path,
                Some(1),
                format!(
                    "expected the columns {}, found '{}'",
                    COLUMNS.join(","),
                    headers.iter().collect::<Vec<_>>().join(",")
                ),
            )
        })?;
    }
    if let Some((k, h)) = headers
        .iter()
        .enumerate()
        .find(|(k, h)| headers.iter().take(*k).any(|g| g == *h))
    {
        return Err(Error::format(
            path,
            Some(1),
            format!(
                "column '{h}' appears twice in the header (again as field {}): expected each column once",
                k + 1
            ),
        ));
    }
    let known = [&COLUMNS[..], &MOTION_COLUMNS, &["note", "notes"]].concat();
    if let Some(h) = headers.iter().find(|h| !known.contains(h)) {
        let optional = MOTION_COLUMNS.join(",");
        let msg = format!("unknown column '{h}': expected {}, the optional {optional} or a free-text note or notes", COLUMNS.join(","));
        return Err(Error::format(path, Some(1), msg));
    }
    Ok((headers, col))
}

/// The largest rudder angle a row may give, degrees: no rudder turns further.
pub const MAX_RUDDER_DEG: f64 = 90.0;
/// The largest speed a row may give, m/s: 50 m/s is far beyond any run of a small marine robot
/// (and of incompressible flow at model scale), so a larger value is a unit or typing error.
pub const MAX_SPEED_MPS: f64 = 50.0;
/// The largest rotation rate of a rotating-frame run, rad/s (|r| L / U about 0.1 to 0.5 in
/// practice; 10 rad/s is a degrees-for-radians error).
pub const MAX_RATE_RAD_S: f64 = 10.0;

/// One manifest row's fields, checked.
struct RowFields {
    file: String,
    rudder_deg: f64,
    axis: CfdAxis,
    direction: Direction,
    speed_mps: f64,
}

/// The fields of record `rec` on `line` (`n_header` fields in the header, `col` the
/// positions of [`COLUMNS`]).
fn row_fields(
    rec: &csv::StringRecord,
    n_header: usize,
    col: &[usize; 5],
    path: &Path,
    line: usize,
) -> Result<RowFields> {
    let get = |k: usize| -> Result<&str> {
        rec.get(col[k]).ok_or_else(|| {
            Error::format(
                path,
                Some(line),
                format!("expected {} fields, found {}", n_header, rec.len()),
            )
        })
    };
    let file = get(0)?.to_string();
    if file.is_empty() {
        return Err(Error::invalid(path, Some(line), "file must not be empty"));
    }
    if let Some(bad) = file.split(';').map(str::trim).find(|f| !inside(f)) {
        return Err(Error::invalid(
            path,
            Some(line),
            format!("file '{bad}' must be a relative path inside the batch folder"),
        ));
    }
    let rudder_deg = crate::error::parse_f64(get(1)?, path, line)?;
    if rudder_deg.abs() > MAX_RUDDER_DEG {
        return Err(Error::invalid(
            path,
            Some(line),
            format!("rudder_deg must be within +-{MAX_RUDDER_DEG} degrees (a rudder angle, in degrees), found {rudder_deg}"),
        ));
    }
    let axis_s = get(2)?;
    let axis = CfdAxis::from_name(axis_s.trim()).ok_or_else(|| {
        Error::invalid(
            path,
            Some(line),
            format!("axis must be x, y or z, found '{axis_s}'"),
        )
    })?;
    let direction = match get(3)? {
        "+" => Direction::Positive,
        "-" => Direction::Negative,
        d => {
            return Err(Error::invalid(
                path,
                Some(line),
                format!("direction must be + or -, found '{d}'"),
            ))
        }
    };
    let speed_mps = crate::error::parse_f64(get(4)?, path, line)?;
    if speed_mps > MAX_SPEED_MPS {
        return Err(Error::invalid(
            path,
            Some(line),
            format!("speed_mps must be at most {MAX_SPEED_MPS} m/s (beyond it a CFD run of a small robot is a unit error: the speed is in m/s), found {speed_mps}"),
        ));
    }
    if speed_mps <= 0.0 {
        return Err(Error::invalid(
            path,
            Some(line),
            format!("speed_mps must be positive, found {speed_mps}"),
        ));
    }
    Ok(RowFields {
        file,
        rudder_deg,
        axis,
        direction,
        speed_mps,
    })
}

/// The combined-motion fields of record `rec` (absent columns and empty cells are 0):
/// finite, angles within +-90 degrees (exclusive).
fn motion_fields(
    rec: &csv::StringRecord,
    col: &[Option<usize>; 4],
    path: &Path,
    line: usize,
) -> Result<Motion> {
    let mut v = [0.0; 4];
    for (k, c) in col.iter().enumerate() {
        let Some(text) = c.and_then(|c| rec.get(c)).filter(|t| !t.is_empty()) else {
            continue;
        };
        v[k] = crate::error::parse_f64(text, path, line)?;
        if k < 2 && v[k].abs() >= 90.0 {
            return Err(Error::invalid(
                path,
                Some(line),
                format!(
                    "{} must be within +-90 degrees (exclusive), found {:?}",
                    MOTION_COLUMNS[k], v[k]
                ),
            ));
        }
        if k >= 2 && v[k].abs() > MAX_RATE_RAD_S {
            return Err(Error::invalid(
                path,
                Some(line),
                format!(
                    "{} must be within +-{MAX_RATE_RAD_S} rad/s (a rotating-arm run turns a body length in a second or more; degrees per second?), found {:?}",
                    MOTION_COLUMNS[k], v[k]
                ),
            ));
        }
    }
    Ok(Motion {
        drift_deg: v[0],
        attack_deg: v[1],
        yaw_rate_rad_s: v[2],
        pitch_rate_rad_s: v[3],
    })
}

/// The canonical path and the shown name of each of a row's `files`, each a regular file
/// (or a folder: an OpenFOAM case, read by `batch::solvers`) inside the batch folder.
fn regular_files_inside(
    files: &[PathBuf],
    dir: &Path,
    canon_dir: &Path,
    path: &Path,
    line: usize,
) -> Result<Vec<(PathBuf, String)>> {
    let mut canons = Vec::with_capacity(files.len());
    for full in files {
        let shown = full.strip_prefix(dir).unwrap_or(full).display().to_string();
        let canon = full.canonicalize().map_err(|_| {
            Error::invalid(path, Some(line), format!("file '{shown}' does not exist"))
        })?;
        if !canon.starts_with(canon_dir) || !(canon.is_file() || canon.is_dir()) {
            return Err(Error::invalid(
                path,
                Some(line),
                format!(
                    "file '{shown}' is not a regular file (or an OpenFOAM case folder) inside the batch folder"
                ),
            ));
        }
        canons.push((canon, shown));
    }
    Ok(canons)
}
