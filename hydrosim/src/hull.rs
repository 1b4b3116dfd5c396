//! Hull geometry: an axisymmetric body about the body x axis, given as a piecewise profile
//! `r(x)` from aft to fore (body frame, CO at x = 0): cylinders, cones, ellipsoidal domes and
//! tables of offsets (inline, or a CSV named by `file`, interpolated by a monotone cubic).
//! The report's hull is the default: a cylinder 1.2 m long and 0.1375 m in diameter with
//! flat ends (chapter 4.a).
//!
//! ```toml
//! name = "faired"
//! [[piece]]
//! kind = "offsets"            # a faired tail: stations x (m) and radii r (m)
//! x = [-0.6, -0.55, -0.45, -0.3]
//! r = [0.02, 0.045, 0.063, 0.06875]
//! [[piece]]
//! kind = "cylinder"
//! x0 = -0.3
//! x1 = 0.5
//! r = 0.06875
//! [[piece]]
//! kind = "dome"               # or: kind = "offsets", file = "nose.csv" (x_m,r_m rows)
//! x0 = 0.5
//! x1 = 0.6
//! r = 0.06875
//! fore = true
//! ```

use serde::{Deserialize, Serialize};

/// One piece of the profile, over `[x0, x1]` (m, body x, x0 < x1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Piece {
    /// Constant radius `r`.
    Cylinder {
        /// Aft end, m.
        x0: f64,
        /// Fore end, m.
        x1: f64,
        /// Radius, m.
        r: f64,
    },
    /// Radius varying linearly from `r0` at `x0` to `r1` at `x1`.
    Cone {
        /// Aft end, m.
        x0: f64,
        /// Fore end, m.
        x1: f64,
        /// Radius at x0, m.
        r0: f64,
        /// Radius at x1, m.
        r1: f64,
    },
    /// Half an ellipsoid of revolution: radius `r` at its base, closing to 0 at its tip.
    /// `fore = true`: base at x0, tip at x1 (a nose dome); false: tip at x0 (a tail dome).
    /// A hemisphere when `x1 - x0 = r`.
    Dome {
        /// Aft end, m.
        x0: f64,
        /// Fore end, m.
        x1: f64,
        /// Base radius, m.
        r: f64,
        /// Whether the dome closes toward +x.
        fore: bool,
    },
    /// A table of offsets: radii `r` at stations `x` (strictly increasing, at least two),
    /// interpolated by a monotone cubic (PCHIP, Fritsch-Carlson), so that between stations the
    /// radius is a cubic in x and never overshoots the offsets.
    Offsets {
        /// Stations, m (body x, increasing).
        #[serde(default)]
        x: Vec<f64>,
        /// Radii at the stations, m.
        #[serde(default)]
        r: Vec<f64>,
        /// Instead of `x` and `r`: a CSV file of `x_m,r_m` rows (an optional header line
        /// first), relative to the hull file, read by [`Hull::read`].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        file: Option<String>,
    },
}

impl Piece {
    /// `(x0, x1)`.
    pub fn span(&self) -> (f64, f64) {
        match self {
            Piece::Cylinder { x0, x1, .. }
            | Piece::Cone { x0, x1, .. }
            | Piece::Dome { x0, x1, .. } => (*x0, *x1),
            Piece::Offsets { x, .. } => (x[0], x[x.len() - 1]),
        }
    }

    /// Radius at `x` (clamped to the piece).
    pub fn radius(&self, x: f64) -> f64 {
        match *self {
            Piece::Offsets {
                x: ref xs, ref r, ..
            } => crate::pchip::eval(xs, r, x).max(0.0),
            Piece::Cylinder { r, .. } => r,
            Piece::Cone { x0, x1, r0, r1 } => {
                let t = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
                r0 + (r1 - r0) * t
            }
            Piece::Dome { x0, x1, r, fore } => {
                let t = if fore {
                    (x - x0) / (x1 - x0)
                } else {
                    (x1 - x) / (x1 - x0)
                };
                let t = t.clamp(0.0, 1.0);
                r * (1.0 - t * t).max(0.0).sqrt()
            }
        }
    }

    /// Whether the radius is affine in x (cylinder, cone): crossings have closed forms.
    pub fn is_affine(&self) -> bool {
        matches!(self, Piece::Cylinder { .. } | Piece::Cone { .. })
    }
}

/// An axisymmetric hull.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hull {
    /// Name, used in file names (`buoyancy-<name>.csv`).
    pub name: String,
    /// Pieces from aft to fore, contiguous.
    #[serde(rename = "piece")]
    pub pieces: Vec<Piece>,
}

impl Default for Hull {
    fn default() -> Self {
        Hull::cylinder("report-cylinder", 1.2, 0.1375)
    }
}

/// Stations and radii from a CSV of `x_m,r_m` rows; a first line that is not two numbers
/// is a header. Blank lines and `#` comments are skipped. Each row must hold a finite
/// station beyond the previous one and a finite radius >= 0; errors name the CSV and line.
fn read_offsets_csv(path: &std::path::Path) -> Result<(Vec<f64>, Vec<f64>), HullError> {
    let at = |line: Option<usize>, message: String| HullError {
        file: Some(path.to_path_buf()),
        line,
        message,
    };
    let text = crate::input::read_to_string(path).map_err(|e| at(None, e.to_string()))?;
    let (mut x, mut r) = (Vec::new(), Vec::new());
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let numbers: Option<Vec<f64>> = fields.iter().map(|f| f.parse().ok()).collect();
        match numbers.as_deref() {
            Some(&[a, b]) => {
                let prev = x.last().copied();
                let problem = if !(a.is_finite() && b.is_finite()) {
                    Some(format!("expected finite numbers x_m,r_m, found '{line}'"))
                } else if b < 0.0 {
                    Some(format!("expected a radius >= 0 m, found {b}"))
                } else if prev.is_some_and(|p| a <= p) {
                    Some(format!(
                        "expected stations strictly increasing from aft to fore, found x = {a} after {}",
                        prev.unwrap_or_default()
                    ))
                } else {
                    None
                };
                if let Some(m) = problem {
                    return Err(at(Some(i + 1), m));
                }
                x.push(a);
                r.push(b);
            }
            _ if x.is_empty() && i == 0 => {} // header
            _ => {
                return Err(at(
                    Some(i + 1),
                    format!("expected two numbers x_m,r_m, found '{line}'"),
                ))
            }
        }
    }
    if x.len() < 2 {
        return Err(at(
            None,
            format!("expected at least two stations, found {}", x.len()),
        ));
    }
    Ok((x, r))
}

/// The line (1-based) of byte offset `at` of `text`.
fn line_at(text: &str, at: usize) -> usize {
    text[..at.min(text.len())].matches('\n').count() + 1
}

/// A TOML parse error as a hull error with its line.
fn toml_error(text: &str, e: toml::de::Error) -> HullError {
    HullError {
        file: None,
        line: e.span().map(|s| line_at(text, s.start)),
        message: e.message().trim().to_string(),
    }
}

/// The line of the `[[piece]]` header of piece `k` (1-based) of `text`.
fn piece_line(text: &str, k: usize) -> Option<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with("[[piece]]"))
        .nth(k.checked_sub(1)?)
        .map(|(i, _)| i + 1)
}

/// A validation error located: `piece N: ...` at its `[[piece]]` line.
fn locate(text: &str, mut e: HullError) -> HullError {
    if e.line.is_none() && e.file.is_none() {
        let k = e
            .message
            .strip_prefix("piece ")
            .and_then(|r| r.split([':', ' ']).next())
            .and_then(|n| n.parse::<usize>().ok());
        e.line = k.and_then(|k| piece_line(text, k));
    }
    e
}

/// Offsets must have as many radii as stations, at least two, strictly increasing and
/// finite (radii are checked with every piece's).
fn check_offsets(k: usize, x: &[f64], r: &[f64]) -> Result<(), HullError> {
    let piece = k + 1;
    if x.len() != r.len() {
        return Err(HullError::new(format!(
            "piece {piece}: offsets need one radius per station, found {} stations and {} radii",
            x.len(),
            r.len()
        )));
    }
    if x.len() < 2 {
        return Err(HullError::new(format!(
            "piece {piece}: offsets need at least two stations, found {}",
            x.len()
        )));
    }
    if let Some(i) =
        (1..x.len()).find(|&i| !(x[i].is_finite() && x[i - 1].is_finite() && x[i] > x[i - 1]))
    {
        return Err(HullError::new(format!(
            "piece {piece}: stations must be finite and strictly increasing, found x = {} after {}",
            x[i],
            x[i - 1]
        )));
    }
    Ok(())
}

/// The farthest a hull may reach from CO, m: a 500 m hull is larger than any ship; beyond it
/// the numbers are almost surely in millimetres.
pub const MAX_REACH_M: f64 = 500.0;

/// The most offsets stations a hull may have, over all its pieces: a buoyancy table's cost
/// grows with them (about 8 ms per station for the default table on 2 busy cores, so 40 s
/// at the cap), and a faired profile needs a few hundred at most: resample a denser one.
pub const MAX_STATIONS: usize = 5000;

/// Why a hull description is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct HullError {
    /// The file that holds the problem when it is not the hull file itself (an offsets CSV).
    pub file: Option<std::path::PathBuf>,
    /// The line of the problem in that file (or in the hull file), when known.
    pub line: Option<usize>,
    /// What is wrong and what was expected.
    pub message: String,
}

impl HullError {
    /// A problem of the hull description, without a place.
    pub fn new(message: impl Into<String>) -> Self {
        HullError {
            file: None,
            line: None,
            message: message.into(),
        }
    }
}

impl Hull {
    /// A flat-ended cylinder of `length` and `diameter`, centred on CO.
    pub fn cylinder(name: &str, length: f64, diameter: f64) -> Self {
        Hull {
            name: name.into(),
            pieces: vec![Piece::Cylinder {
                x0: -0.5 * length,
                x1: 0.5 * length,
                r: 0.5 * diameter,
            }],
        }
    }

    /// Read a hull TOML file: [`Hull::from_toml`], with the offsets of every piece that names
    /// a `file` read from that CSV (relative to the hull file's folder). Errors in an offsets
    /// file name it and the line; errors in the hull file itself are the TOML parser's (with
    /// its line) or the validation's.
    pub fn read(path: &std::path::Path) -> Result<Self, HullError> {
        let text = crate::input::read_to_string(path).map_err(|e| HullError::new(e.to_string()))?;
        let mut h: Hull = toml::from_str(&text).map_err(|e| toml_error(&text, e))?;
        h.read_offsets_files(path.parent().unwrap_or(std::path::Path::new(".")))?;
        h.validate().map_err(|e| locate(&text, e))?;
        Ok(h)
    }

    /// Read the offsets of every piece that names a `file`, relative to `dir` (the folder of
    /// the file the hull was given in: a hull TOML, or a scenario).
    pub fn read_offsets_files(&mut self, dir: &std::path::Path) -> Result<(), HullError> {
        for p in &mut self.pieces {
            if let Piece::Offsets {
                x,
                r,
                file: Some(f),
            } = p
            {
                if !x.is_empty() || !r.is_empty() {
                    return Err(HullError::new(
                        "an offsets piece takes either x and r or a file, not both",
                    ));
                }
                (*x, *r) = read_offsets_csv(&dir.join(f.as_str()))?;
            }
        }
        Ok(())
    }

    /// Parse a hull TOML (`name = ...` and `[[piece]]` tables) and validate it.
    pub fn from_toml(text: &str) -> Result<Self, HullError> {
        let h: Hull = toml::from_str(text).map_err(|e| toml_error(text, e))?;
        h.validate().map_err(|e| locate(text, e))?;
        Ok(h)
    }

    /// Check spans, radii and contiguity.
    pub fn validate(&self) -> Result<(), HullError> {
        if self.pieces.is_empty() {
            return Err(HullError::new("a hull needs at least one [[piece]]"));
        }
        let stations: usize = self
            .pieces
            .iter()
            .map(|p| match p {
                Piece::Offsets { x, .. } => x.len(),
                _ => 0,
            })
            .sum();
        if stations > MAX_STATIONS {
            return Err(HullError::new(format!(
                "the hull has {stations} offsets stations: expected at most {MAX_STATIONS} (a buoyancy table costs about 8 ms per station here, so this one about {:.0} s; resample the profile)",
                stations as f64 * 0.008
            )));
        }
        for (k, p) in self.pieces.iter().enumerate() {
            if let Piece::Offsets { x, r, file } = p {
                if let (Some(f), true) = (file, x.is_empty()) {
                    return Err(HullError::new(format!(
                        "piece {}: the offsets file '{f}' was not read: load the hull with Hull::read",
                        k + 1
                    )));
                }
                check_offsets(k, x, r)?;
            }
            let (x0, x1) = p.span();
            if !(x0.is_finite() && x1.is_finite() && x1 > x0) {
                return Err(HullError::new(format!(
                    "piece {}: expected x0 < x1, found {x0} and {x1}",
                    k + 1
                )));
            }
            let radii = match p {
                Piece::Cylinder { r, .. } | Piece::Dome { r, .. } => vec![*r],
                Piece::Cone { r0, r1, .. } => vec![*r0, *r1],
                Piece::Offsets { r, .. } => r.clone(),
            };
            if radii.iter().any(|r| !(r.is_finite() && *r >= 0.0)) {
                return Err(HullError::new(format!(
                    "piece {}: radii must be finite and >= 0",
                    k + 1
                )));
            }
            if k > 0 {
                let prev = self.pieces[k - 1].span().1;
                if (prev - x0).abs() > 1e-12 {
                    return Err(HullError::new(format!(
                        "piece {} starts at x = {x0} but piece {} ends at x = {prev}: the profile must be contiguous",
                        k + 1,
                        k
                    )));
                }
            }
        }
        if self.max_radius() <= 0.0 {
            return Err(HullError::new(
                "every radius is 0: the hull encloses no volume (expected a radius > 0 somewhere)",
            ));
        }
        let reach = self.bounding_radius();
        if reach > MAX_REACH_M {
            return Err(HullError::new(format!(
                "the hull reaches {reach} m from CO: expected a body frame in metres within {MAX_REACH_M} m (given in millimetres? scale by 0.001)"
            )));
        }
        Ok(())
    }

    /// The files a hull read from `path` came from: `path` and the offsets CSVs its pieces
    /// name (relative to it).
    pub fn input_files(&self, path: &std::path::Path) -> Vec<std::path::PathBuf> {
        let dir = path.parent().unwrap_or(std::path::Path::new("."));
        std::iter::once(path.to_path_buf())
            .chain(self.pieces.iter().filter_map(|p| match p {
                Piece::Offsets { file: Some(f), .. } => Some(dir.join(f)),
                _ => None,
            }))
            .collect()
    }

    /// Aft and fore ends, m.
    pub fn extent(&self) -> (f64, f64) {
        (
            self.pieces[0].span().0,
            self.pieces[self.pieces.len() - 1].span().1,
        )
    }

    /// Largest radius, m.
    pub fn max_radius(&self) -> f64 {
        self.pieces
            .iter()
            .map(|p| {
                let (x0, x1) = p.span();
                (0..=64)
                    .map(|k| p.radius(x0 + (x1 - x0) * k as f64 / 64.0))
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    }

    /// Largest distance of a hull point from CO, m: beyond this depth the hull is fully
    /// submerged (or emerged) at every attitude.
    pub fn bounding_radius(&self) -> f64 {
        let (a, f) = self.extent();
        let mut best: f64 = 0.0;
        for p in &self.pieces {
            let (x0, x1) = p.span();
            for k in 0..=256 {
                let x = x0 + (x1 - x0) * k as f64 / 256.0;
                best = best.max((x * x + p.radius(x).powi(2)).sqrt());
            }
        }
        best.max(a.abs()).max(f.abs())
    }

    /// Whether the profile is symmetric about x = 0 (then V(Z0, -theta) = V(Z0, theta),
    /// x_B(Z0, -theta) = -x_B(Z0, theta) and z_B(Z0, -theta) = z_B(Z0, theta)).
    pub fn is_fore_aft_symmetric(&self) -> bool {
        let (a, f) = self.extent();
        if (a + f).abs() > 1e-12 {
            return false;
        }
        (0..=200).all(|k| {
            let x = a + (f - a) * k as f64 / 200.0;
            (self.radius(x) - self.radius(-x)).abs() < 1e-12
        })
    }

    /// Radius at body x (0 outside the hull).
    pub fn radius(&self, x: f64) -> f64 {
        self.pieces
            .iter()
            .find(|p| {
                let (x0, x1) = p.span();
                x >= x0 && x <= x1
            })
            .map_or(0.0, |p| p.radius(x))
    }
}
