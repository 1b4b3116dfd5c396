//! The buoyancy lookup table: displaced volume and centre of buoyancy over a grid of depth
//! `z0` and pitch `theta`, with bilinear interpolation and saturation outside the grid.

use crate::hydrostatics::{submerged_at, AttitudeSamples, Buoyancy};

use crate::hull::Hull;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A uniform grid axis: `start + k * step`, `k = 0..n`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GridAxis {
    /// First value.
    pub start: f64,
    /// Spacing (> 0).
    pub step: f64,
    /// Number of points (>= 2).
    pub n: usize,
}

impl GridAxis {
    /// An axis from `start` to `end` (inclusive, rounded to whole steps).
    pub fn new(start: f64, end: f64, step: f64) -> Self {
        let n = ((end - start) / step).round() as usize + 1;
        GridAxis {
            start,
            step,
            n: n.max(2),
        }
    }
    /// Value at index k.
    pub fn at(&self, k: usize) -> f64 {
        self.start + self.step * k as f64
    }
    /// Last value.
    pub fn end(&self) -> f64 {
        self.at(self.n - 1)
    }
    /// `-0.604 to 0.604 m (1209)` style description, in `unit`.
    pub fn describe(&self, unit: &str) -> String {
        format!("{} to {} {unit} ({})", self.start, self.end(), self.n)
    }
    /// Cell index and weight of `v`, clamped to the axis (saturation).
    fn locate(&self, v: f64) -> (usize, f64) {
        let u = ((v - self.start) / self.step).clamp(0.0, (self.n - 1) as f64);
        let k = (u.floor() as usize).min(self.n - 2);
        (k, u - k as f64)
    }
}

/// Buoyancy table, row major over (z0, theta): index `i * theta.n + j`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BuoyancyTable {
    /// Schema name `hydrofit.buoyancy-table`.
    pub schema: String,
    /// Schema version: 1 (a hull always), 2 (a hull or a mesh). Both read.
    pub version: u32,
    /// The axisymmetric hull the table was made for by quadrature (`None` for a mesh).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hull: Option<Hull>,
    /// The mesh the table was made from (`None` for a hull).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshSource>,
    /// Depth of CO below the surface, m (positive down).
    pub z0: GridAxis,
    /// Pitch, degrees (nose up positive).
    pub theta_deg: GridAxis,
    /// How the table was filled (symmetry used, quadrature).
    pub method: String,
    /// Displaced volume, m^3.
    pub volume: Vec<f64>,
    /// Centre of buoyancy along body x, m.
    pub xb: Vec<f64>,
    /// Centre of buoyancy along body z, m.
    pub zb: Vec<f64>,
}

/// Schema name of the table files.
pub const TABLE_SCHEMA: &str = "hydrofit.buoyancy-table";

/// Schema version the tables are written with.
pub const TABLE_VERSION: u32 = 2;

/// Where a mesh table came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshSource {
    /// The mesh file as it was given.
    pub file: String,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
    /// Number of facets.
    pub facets: usize,
    /// Enclosed volume, m^3.
    pub volume_m3: f64,
}

/// The buoyancy at every depth of `z0` for each attitude `computed` (indices into
/// `theta_deg`), attitude `j` on thread `j % threads`.
fn columns(
    hull: &Hull,
    z0: GridAxis,
    theta_deg: GridAxis,
    computed: &[usize],
    threads: usize,
) -> Vec<(usize, Vec<Buoyancy>)> {
    crate::threads::map(computed, threads, |_, &j| {
        let samples = AttitudeSamples::new(hull, theta_deg.at(j).to_radians());
        let column = (0..z0.n)
            .map(|i| submerged_at(hull, &samples, z0.at(i)))
            .collect();
        (j, column)
    })
}

impl BuoyancyTable {
    /// Fill a table by quadrature on one thread; see [`BuoyancyTable::compute_threads`].
    pub fn compute(hull: &Hull, z0: GridAxis, theta_deg: GridAxis) -> Self {
        Self::compute_threads(hull, z0, theta_deg, 1)
    }

    /// Fill a table by quadrature, the attitudes shared among `threads` threads (the numbers
    /// do not depend on how many). Per attitude the curved pieces' crossing samples are
    /// taken once and every depth swept with them ([`crate::hydrostatics::submerged_at`], bit for
    /// bit the direct quadrature). For a fore/aft symmetric hull only theta >= 0 is computed
    /// and mirrored (V and z_B even in theta, x_B odd), which the `method` says.
    pub fn compute_threads(hull: &Hull, z0: GridAxis, theta_deg: GridAxis, threads: usize) -> Self {
        let nt = theta_deg.n;
        let mut volume = vec![0.0; z0.n * nt];
        let mut xb = vec![0.0; z0.n * nt];
        let mut zb = vec![0.0; z0.n * nt];
        let symmetric = hull.is_fore_aft_symmetric();
        // Index of the mirror column of j, if the grid holds -theta_j.
        let mirror = |j: usize| -> Option<usize> {
            let t = -theta_deg.at(j);
            let k = ((t - theta_deg.start) / theta_deg.step).round();
            (k >= 0.0 && (k as usize) < nt && (theta_deg.at(k as usize) - t).abs() < 1e-9)
                .then_some(k as usize)
        };
        let src: Vec<Option<usize>> = (0..nt)
            .map(|j| {
                if symmetric && theta_deg.at(j) < 0.0 {
                    mirror(j)
                } else {
                    None
                }
            })
            .collect();
        let used_symmetry = src.iter().any(Option::is_some);
        // Computed columns first (attitude j goes to thread j % threads), then the mirrored
        // ones.
        let computed: Vec<usize> = (0..nt).filter(|&j| src[j].is_none()).collect();
        let columns = columns(hull, z0, theta_deg, &computed, threads);
        for (j, col) in columns {
            for (i, b) in col.into_iter().enumerate() {
                let idx = i * nt + j;
                volume[idx] = b.volume;
                xb[idx] = b.xb;
                zb[idx] = b.zb;
            }
        }
        for (j, m) in src.iter().enumerate() {
            let Some(m) = *m else { continue };
            for i in 0..z0.n {
                let (idx, s) = (i * nt + j, i * nt + m);
                volume[idx] = volume[s];
                xb[idx] = -xb[s];
                zb[idx] = zb[s];
            }
        }
        let method = if used_symmetry {
            "quadrature of circular-segment sections (hydrosim::hydrostatics); fore/aft symmetric hull: theta < 0 mirrored from theta > 0 (V, z_B even, x_B odd)"
        } else {
            "quadrature of circular-segment sections (hydrosim::hydrostatics) at every pose"
        };
        BuoyancyTable {
            schema: TABLE_SCHEMA.into(),
            version: TABLE_VERSION,
            hull: Some(hull.clone()),
            mesh: None,
            z0,
            theta_deg,
            method: method.into(),
            volume,
            xb,
            zb,
        }
    }

    /// The name of what the table describes: the hull's name, or the mesh file's.
    pub fn name(&self) -> String {
        match (&self.hull, &self.mesh) {
            (Some(h), _) => h.name.clone(),
            (None, Some(m)) => Path::new(&m.file)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| m.file.clone()),
            (None, None) => "unnamed".into(),
        }
    }

    /// Parse a table file (schema versions 1 and 2) and check that its grid and values fit
    /// together; the message says what is wrong.
    pub fn from_json(text: &str) -> Result<Self, String> {
        let t: BuoyancyTable =
            serde_json::from_str(text).map_err(|e| format!("line {}: {e}", e.line()))?;
        if t.schema != TABLE_SCHEMA || !(1..=TABLE_VERSION).contains(&t.version) {
            return Err(format!(
                "expected schema {TABLE_SCHEMA} version 1 to {TABLE_VERSION}, found {} version {}",
                t.schema, t.version
            ));
        }
        for (name, a) in [("z0", &t.z0), ("theta_deg", &t.theta_deg)] {
            if a.n < 2 || a.step.is_nan() || a.step <= 0.0 || !a.start.is_finite() {
                return Err(format!(
                    "axis {name}: expected at least 2 points and a positive step, found n {} step {}",
                    a.n, a.step
                ));
            }
        }
        let n = t.z0.n * t.theta_deg.n;
        for (name, v) in [("volume", &t.volume), ("xb", &t.xb), ("zb", &t.zb)] {
            if v.len() != n {
                return Err(format!(
                    "{name}: expected {n} values ({} x {}), found {}",
                    t.z0.n,
                    t.theta_deg.n,
                    v.len()
                ));
            }
            if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                return Err(format!("{name}[{k}] is not finite"));
            }
        }
        if t.hull.is_none() && t.mesh.is_none() {
            return Err("expected a hull or a mesh the table was made for".into());
        }
        Ok(t)
    }

    /// Bilinear interpolation at depth `z0` (m) and pitch `theta` (rad); outside the grid the
    /// values saturate at its edge (fully submerged or emerged when the grid spans them).
    pub fn lookup(&self, z0: f64, theta: f64) -> Buoyancy {
        let (i, u) = self.z0.locate(z0);
        let (j, w) = self.theta_deg.locate(theta.to_degrees());
        let nt = self.theta_deg.n;
        let bl = |v: &[f64]| {
            let a = v[i * nt + j];
            let b = v[i * nt + j + 1];
            let c = v[(i + 1) * nt + j];
            let d = v[(i + 1) * nt + j + 1];
            (1.0 - u) * ((1.0 - w) * a + w * b) + u * ((1.0 - w) * c + w * d)
        };
        Buoyancy {
            volume: bl(&self.volume),
            xb: bl(&self.xb),
            zb: bl(&self.zb),
        }
    }
}
