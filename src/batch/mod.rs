//! A CFD batch: manifest, configuration, grid completeness, converged values and the
//! transforms to the body frame, giving one [`Sample`] per run.
//!
//! Transforms (DESIGN.md section 3): forces and moments are rotated from the CFD frame to the
//! SNAME body frame by the signed permutation of `batch.toml`, and moments are moved from the
//! report's moment centre C to CO: `M_CO = M_C + (r_C - r_CO) x F` with `r_CO = 0`. The body
//! velocity relative to the water is minus the inflow (unless the manifest gives it directly).

pub mod columns;
pub mod config;
pub mod convergence;
pub mod manifest;
pub mod table;

use crate::error::{Error, Result};
use crate::fluent::{self, force_report::Total, BlockKind, FluentFile, ForceReport, ReportFile};
use config::{BatchConfig, FrameMap, PrintChoice, VelocityMeaning};
use convergence::{window_stats, WindowStats};
use hydrosim::frame::{cross, Vec3};
use manifest::{Case, CaseKey};
use sha2::{Digest, Sha256};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// How a run's convergence came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    /// Every component is steady over the window.
    Converged,
    /// Only a final value (fewer force-report prints than needed): not assessed.
    Unchecked,
    /// A component drifts or oscillates beyond tolerance, or the history is too short.
    NotConverged,
}

impl Status {
    /// `converged`, `unchecked` or `not_converged`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Converged => "converged",
            Status::Unchecked => "unchecked",
            Status::NotConverged => "not_converged",
        }
    }
}

/// One input file with its SHA-256 (hex).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct InputFile {
    /// Path relative to the batch folder, `/`-separated.
    pub file: String,
    /// SHA-256 of the file's bytes, lower-case hex.
    pub sha256: String,
}

/// The converged result of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// The manifest row.
    pub case: Case,
    /// `report-file`, `force-report` or `xy`.
    pub format: &'static str,
    /// The files read for this run (a report file and its continuation files).
    pub inputs: Vec<InputFile>,
    /// Body velocity relative to the water `[u v w]`, m/s, body frame.
    pub velocity: Vec3,
    /// Converged `[X Y Z K M N]`, N and N m, body frame about CO.
    pub tau: [f64; 6],
    /// Window statistics of the raw CFD components fx fy fz mx my mz (CFD frame, about the
    /// report's moment centre).
    pub stats: [WindowStats; 6],
    /// Largest half-range relative to the run's scale, over the components.
    pub rel_half_range: f64,
    /// Largest |drift| relative to the run's scale, over the components.
    pub rel_drift: f64,
    /// Convergence status.
    pub status: Status,
    /// Why the status is not `Converged`, and other notes (restarts, truncated rows).
    pub notes: Vec<String>,
}

/// A loaded batch.
#[derive(Debug, Clone)]
pub struct Batch {
    /// The batch folder.
    pub dir: PathBuf,
    /// The configuration (defaults where `batch.toml` is absent or silent).
    pub config: BatchConfig,
    /// SHA-256 of `cases.csv` and of `batch.toml` when present.
    pub meta_inputs: Vec<InputFile>,
    /// One sample per manifest row, in manifest order.
    pub samples: Vec<Sample>,
    /// Grid completeness against the expected grid.
    pub grid: GridReport,
}

/// Grid completeness: runs missing from, and runs outside, the expected grid.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GridReport {
    /// Expected runs with no manifest row.
    pub missing: Vec<CaseKey>,
    /// Manifest runs not in the expected grid.
    pub extra: Vec<CaseKey>,
    /// Number of runs the expected grid has.
    pub expected: usize,
}

impl Batch {
    /// Samples with the given status.
    pub fn with_status(&self, s: Status) -> impl Iterator<Item = &Sample> {
        self.samples.iter().filter(move |x| x.status == s)
    }
}

/// SHA-256 of bytes, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let d = Sha256::digest(bytes);
    d.iter().map(|b| format!("{b:02x}")).collect()
}

fn hash_file(dir: &Path, path: &Path) -> Result<InputFile> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let rel = path
        .strip_prefix(dir)
        .unwrap_or(path)
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/");
    Ok(InputFile {
        file: rel,
        sha256: sha256_hex(&bytes),
    })
}

/// Load a batch folder: manifest, optional `batch.toml`, every run, grid completeness.
pub fn load(dir: &Path) -> Result<Batch> {
    load_with(dir, false)
}

/// [`load`], accepting missing runs when `allow_partial` is set (as `[grid] allow_partial`
/// in `batch.toml` does).
pub fn load_with(dir: &Path, allow_partial: bool) -> Result<Batch> {
    let toml_path = dir.join("batch.toml");
    let mut meta_inputs = Vec::new();
    let mut config = if toml_path.is_file() {
        meta_inputs.push(hash_file(dir, &toml_path)?);
        BatchConfig::read(&toml_path)?
    } else {
        BatchConfig::default()
    };
    config.grid.allow_partial |= allow_partial;
    let cases = manifest::read(dir)?;
    meta_inputs.insert(0, hash_file(dir, &dir.join("cases.csv"))?);
    let grid = check_grid(&cases, &config);
    if !grid.missing.is_empty() && !config.grid.allow_partial {
        let list: Vec<String> = grid.missing.iter().take(10).map(|k| k.describe()).collect();
        return Err(Error::invalid(
            dir.join("cases.csv"),
            None,
            format!(
                "{} of the {} expected runs are missing ({}{}); set [grid] allow_partial = true \
                 in batch.toml, or pass --allow-partial, to accept a partial batch",
                grid.missing.len(),
                grid.expected,
                list.join("; "),
                if grid.missing.len() > 10 { "; ..." } else { "" }
            ),
        ));
    }
    let frame = config.frame_map(&toml_path)?;
    let samples = cases
        .into_iter()
        .map(|c| extract(dir, c, &config, &frame))
        .collect::<Result<Vec<_>>>()?;
    Ok(Batch {
        dir: dir.to_path_buf(),
        config,
        meta_inputs,
        samples,
        grid,
    })
}

/// Compare the manifest with the expected grid.
pub fn check_grid(cases: &[Case], cfg: &BatchConfig) -> GridReport {
    let g = &cfg.grid;
    let mut expected = BTreeSet::new();
    for &r in &g.rudder_deg {
        for a in &g.axes {
            for d in &g.directions {
                for &s in &g.speeds_mps {
                    let axis = config::parse_axis(a).unwrap_or(0);
                    expected.insert(CaseKey::new(r, axis, if d == "-" { -1 } else { 1 }, s));
                }
            }
        }
    }
    let have: BTreeSet<CaseKey> = cases.iter().map(|c| c.key()).collect();
    GridReport {
        missing: expected.difference(&have).copied().collect(),
        extra: have.difference(&expected).copied().collect(),
        expected: expected.len(),
    }
}

/// Continuation files of a report file `dir/stem.ext`: `stem_N.ext`, `stem_N_M.ext`, ...,
/// ordered by their numeric suffixes (the order Fluent writes them in).
pub fn continuation_files(path: &Path) -> Vec<PathBuf> {
    let (Some(parent), Some(stem)) = (path.parent(), path.file_stem().and_then(|s| s.to_str()))
    else {
        return Vec::new();
    };
    let ext = path.extension().and_then(|e| e.to_str());
    let Ok(rd) = std::fs::read_dir(parent) else {
        return Vec::new();
    };
    let mut found: Vec<(Vec<u64>, PathBuf)> = Vec::new();
    for entry in rd.flatten() {
        let p = entry.path();
        if !p.is_file() || p.extension().and_then(|e| e.to_str()) != ext {
            continue;
        }
        let Some(s) = p.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        let Some(rest) = s.strip_prefix(stem).and_then(|r| r.strip_prefix('_')) else {
            continue;
        };
        let nums: Option<Vec<u64>> = rest.split('_').map(|t| t.parse().ok()).collect();
        if let Some(nums) = nums.filter(|n| !n.is_empty()) {
            found.push((nums, p));
        }
    }
    found.sort();
    found.into_iter().map(|(_, p)| p).collect()
}

/// Per-component histories `(x, y)` in the CFD frame, before statistics.
struct Histories {
    x: [Vec<f64>; 6],
    y: [Vec<f64>; 6],
    /// The value to use, when it is not the window mean (force reports: the chosen print).
    value: Option<[f64; 6]>,
    /// Moment centre printed in the file, CFD coordinates.
    centre: Option<Vec3>,
    /// Whether the histories are force-report prints (checked with fewer samples).
    prints: bool,
    format: &'static str,
    notes: Vec<String>,
}

fn from_report(rf: &ReportFile, cfg: &BatchConfig, path: &Path) -> Result<Histories> {
    let candidates: Vec<String> = rf
        .columns
        .iter()
        .filter(|c| !c.eq_ignore_ascii_case("flow-time"))
        .cloned()
        .collect();
    let map = columns::map_columns(&candidates, cfg.columns.as_array(), path)?;
    let col_of = |name: &str| rf.columns.iter().position(|c| c == name).unwrap_or(0);
    let start = if cfg.convergence.skip_initial {
        rf.index.iter().take_while(|&&k| k == 0).count()
    } else {
        0
    };
    if rf.index.len() <= start {
        return Err(Error::format(path, None, "no data rows after the header"));
    }
    let x: Vec<f64> = rf.index[start..].iter().map(|&k| k as f64).collect();
    let mut ys: [Vec<f64>; 6] = Default::default();
    for (comp, cols) in map.iter().enumerate() {
        let mut y = vec![0.0; x.len()];
        for &ci in cols {
            let c = col_of(&candidates[ci]);
            for (acc, v) in y.iter_mut().zip(&rf.values[c][start..]) {
                *acc += v;
            }
        }
        ys[comp] = y;
    }
    let mut notes = Vec::new();
    if let Some(l) = rf.truncated_line {
        notes.push(format!("truncated last row at line {l} dropped"));
    }
    if rf.duplicates_replaced > 0 {
        notes.push(format!(
            "{} rows repeated by a restart (later rows kept)",
            rf.duplicates_replaced
        ));
    }
    Ok(Histories {
        x: std::array::from_fn(|_| x.clone()),
        y: ys,
        value: None,
        centre: None,
        prints: false,
        format: "report-file",
        notes,
    })
}

fn from_xy(xy: &fluent::XyFile, cfg: &BatchConfig, path: &Path) -> Result<Histories> {
    let labels: Vec<String> = xy.curves.iter().map(|c| c.label.clone()).collect();
    let map = columns::map_columns(&labels, cfg.columns.as_array(), path)?;
    let mut xs: [Vec<f64>; 6] = Default::default();
    let mut ys: [Vec<f64>; 6] = Default::default();
    for (comp, cols) in map.iter().enumerate() {
        if cols.len() != 1 {
            return Err(Error::format(
                path,
                None,
                format!(
                    "{} has {} curves; expected one",
                    columns::COMPONENTS[comp],
                    cols.len()
                ),
            ));
        }
        let c = &xy.curves[cols[0]];
        // Sort by x; a repeated x keeps the later point, as for restarts.
        let mut pts: BTreeMap<u64, (f64, f64)> = BTreeMap::new();
        for (&a, &b) in c.x.iter().zip(&c.y) {
            let key = if a >= 0.0 {
                a.to_bits() ^ (1 << 63)
            } else {
                !a.to_bits()
            };
            pts.insert(key, (a, b));
        }
        xs[comp] = pts.values().map(|p| p.0).collect();
        ys[comp] = pts.values().map(|p| p.1).collect();
    }
    Ok(Histories {
        x: xs,
        y: ys,
        value: None,
        centre: None,
        prints: false,
        format: "xy",
        notes: Vec::new(),
    })
}

/// Solve the 3x3 system `rows * f = t` by Cramer's rule; `None` when singular.
fn solve3(rows: [Vec3; 3], t: Vec3) -> Option<Vec3> {
    let det = |m: [Vec3; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(rows);
    if d.abs() < 1e-9 {
        return None;
    }
    Some(std::array::from_fn(|c| {
        let mut m = rows;
        for r in 0..3 {
            m[r][c] = t[r];
        }
        det(m) / d
    }))
}

/// Per-print vectors of one kind: from vector blocks, or solved from scalar blocks along
/// three independent directions (or axes). Returns (prints, centre).
fn vectors_of(fr: &ForceReport, kind: BlockKind, path: &Path) -> Result<(Vec<Vec3>, Option<Vec3>)> {
    let blocks: Vec<_> = fr.blocks.iter().filter(|b| b.kind == kind).collect();
    let name = if kind == BlockKind::Forces {
        "Forces"
    } else {
        "Moments"
    };
    let vector: Vec<_> = blocks
        .iter()
        .filter_map(|b| match b.net.total() {
            Total::Vector(v) => Some((v, b.centre)),
            Total::Scalar(_) => None,
        })
        .collect();
    if !vector.is_empty() {
        let centre = vector.last().and_then(|v| v.1);
        if vector.iter().any(|v| v.1 != centre) {
            return Err(Error::format(
                path,
                None,
                format!("{name} blocks print different moment centres"),
            ));
        }
        return Ok((vector.into_iter().map(|v| v.0).collect(), centre));
    }
    // Scalar blocks grouped by their direction (forces) or axis (moments).
    let mut groups: Vec<(Vec3, Vec<f64>, Option<Vec3>)> = Vec::new();
    for b in &blocks {
        let dir = if kind == BlockKind::Forces {
            b.direction
        } else {
            b.axis
        };
        let (Some(d), Total::Scalar(t)) = (dir, b.net.total()) else {
            continue;
        };
        match groups.iter_mut().find(|g| g.0 == d) {
            Some(g) => g.1.push(t),
            None => groups.push((d, vec![t], b.centre)),
        }
    }
    if groups.len() < 3 {
        return Err(Error::format(
            path,
            None,
            format!(
                "expected a vector '{name}' block or scalar '{name}' blocks along three \
                 independent directions, found {} direction(s)",
                groups.len()
            ),
        ));
    }
    let centre = groups[0].2;
    if groups.iter().any(|g| g.2 != centre) {
        return Err(Error::format(
            path,
            None,
            "Moments blocks print different moment centres",
        ));
    }
    let g = &groups[groups.len() - 3..];
    let n = g.iter().map(|g| g.1.len()).min().unwrap_or(0);
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t = [g[0].1[k], g[1].1[k], g[2].1[k]];
        let v = solve3([g[0].0, g[1].0, g[2].0], t).ok_or_else(|| {
            Error::format(
                path,
                None,
                format!("the directions of the scalar '{name}' blocks are not independent"),
            )
        })?;
        out.push(v);
    }
    Ok((out, centre))
}

fn from_force_report(fr: &ForceReport, cfg: &BatchConfig, path: &Path) -> Result<Histories> {
    let (f, _) = vectors_of(fr, BlockKind::Forces, path)?;
    let (m, centre) = vectors_of(fr, BlockKind::Moments, path)?;
    let n = f.len().min(m.len());
    let pick = match cfg.forces.print {
        PrintChoice::Last => n - 1,
        PrintChoice::First => 0,
    };
    let k = cfg.convergence.force_report_prints.min(n);
    let range = match cfg.forces.print {
        PrintChoice::Last => n - k..n,
        PrintChoice::First => 0..k,
    };
    let (f, m) = (&f[f.len() - n..], &m[m.len() - n..]);
    let x: Vec<f64> = range.clone().map(|i| i as f64).collect();
    let ys: [Vec<f64>; 6] = std::array::from_fn(|c| {
        range
            .clone()
            .map(|i| if c < 3 { f[i][c] } else { m[i][c - 3] })
            .collect()
    });
    let value = std::array::from_fn(|c| if c < 3 { f[pick][c] } else { m[pick][c - 3] });
    Ok(Histories {
        x: std::array::from_fn(|_| x.clone()),
        y: ys,
        value: Some(value),
        centre,
        prints: true,
        format: "force-report",
        notes: if n > 1 {
            vec![format!("{n} prints; using the {:?} one", cfg.forces.print).to_lowercase()]
        } else {
            Vec::new()
        },
    })
}

/// Read one run and reduce it to a sample.
fn extract(dir: &Path, case: Case, cfg: &BatchConfig, frame: &FrameMap) -> Result<Sample> {
    let path = case.path.clone();
    let file = fluent::read(&path)?;
    let mut inputs = vec![hash_file(dir, &path)?];
    let h = match &file {
        FluentFile::Report(first) => {
            let conts = continuation_files(&path);
            let mut parts = vec![first.clone()];
            for p in &conts {
                match fluent::read(p)? {
                    FluentFile::Report(r) => parts.push(r),
                    _ => {
                        return Err(Error::format(
                            p,
                            None,
                            "continuation file is not a report file like its first part",
                        ))
                    }
                }
                inputs.push(hash_file(dir, p)?);
            }
            let merged = ReportFile::merge(parts, &path)?;
            let mut h = from_report(&merged, cfg, &path)?;
            if !conts.is_empty() {
                h.notes
                    .push(format!("joined {} continuation file(s)", conts.len()));
            }
            h
        }
        FluentFile::Xy(xy) => from_xy(xy, cfg, &path)?,
        FluentFile::Forces(fr) => from_force_report(fr, cfg, &path)?,
    };
    let conv = &cfg.convergence;
    let min_samples = if h.prints { 1 } else { conv.min_samples };
    let fraction = if h.prints { 1.0 } else { conv.window_fraction };
    let mut stats = [WindowStats::default(); 6];
    for (c, st) in stats.iter_mut().enumerate() {
        *st = window_stats(&h.x[c], &h.y[c], fraction, min_samples).ok_or_else(|| {
            Error::format(
                &path,
                None,
                format!("no values for {}", columns::COMPONENTS[c]),
            )
        })?;
    }
    let raw: [f64; 6] = h.value.unwrap_or(std::array::from_fn(|c| stats[c].mean));
    // Scales: the run's largest force, and moments at least force scale x reference length.
    let f_scale = stats[..3]
        .iter()
        .map(|s| s.mean.abs())
        .fold(1e-12, f64::max);
    let m_scale = stats[3..]
        .iter()
        .map(|s| s.mean.abs())
        .fold(f_scale * conv.reference_length_m, f64::max);
    let mut notes = h.notes;
    let mut status = Status::Converged;
    let (mut rel_hr, mut rel_dr) = (0.0f64, 0.0f64);
    let mut worst: Option<(f64, usize, f64, f64)> = None;
    for (c, s) in stats.iter().enumerate() {
        let scale = if c < 3 { f_scale } else { m_scale };
        let (hr, dr) = (s.half_range / scale, s.drift.abs() / scale);
        rel_hr = rel_hr.max(hr);
        rel_dr = rel_dr.max(dr);
        let excess = hr.max(dr);
        if excess > conv.tolerance && worst.is_none_or(|w| excess > w.0) {
            worst = Some((excess, c, hr, dr));
        }
    }
    if let Some((_, c, hr, dr)) = worst {
        status = Status::NotConverged;
        notes.push(format!(
            "worst {}: half-range {:.2} % and drift {:.2} % of the run's scale, tolerance {:.2} %",
            columns::COMPONENTS[c],
            100.0 * hr,
            100.0 * dr,
            100.0 * conv.tolerance
        ));
    }
    let n = stats.iter().map(|s| s.n).min().unwrap_or(0);
    if h.prints && n < conv.force_report_prints && status == Status::Converged {
        status = Status::Unchecked;
        notes.push(format!(
            "only {n} print(s), {} needed to check convergence",
            conv.force_report_prints
        ));
    } else if !h.prints && n < conv.min_samples {
        status = Status::NotConverged;
        notes.push(format!(
            "window has {n} samples, fewer than {}",
            conv.min_samples
        ));
    }
    // Transform to the body frame about CO.
    let centre_cfd = h.centre.or(cfg.moments.centre_m).unwrap_or([0.0; 3]);
    let f_b = frame.to_body([raw[0], raw[1], raw[2]]);
    let m_c = frame.to_body([raw[3], raw[4], raw[5]]);
    let r_c = frame.point_to_body(centre_cfd);
    let shift = cross(r_c, f_b);
    let tau = [
        f_b[0],
        f_b[1],
        f_b[2],
        m_c[0] + shift[0],
        m_c[1] + shift[1],
        m_c[2] + shift[2],
    ];
    let mut v_cfd = [0.0; 3];
    v_cfd[case.axis] = case.direction as f64 * case.speed_mps;
    let v_b = frame.to_body(v_cfd);
    let velocity = match cfg.velocity {
        VelocityMeaning::Inflow => v_b.map(|v| if v == 0.0 { 0.0 } else { -v }),
        VelocityMeaning::Body => v_b,
    };
    Ok(Sample {
        case,
        format: h.format,
        inputs,
        velocity,
        tau,
        stats,
        rel_half_range: rel_hr,
        rel_drift: rel_dr,
        status,
        notes,
    })
}
