//! Cross-checks between any two of the three ways to know a body's hydrostatics: the
//! quadrature of an axisymmetric hull, the clipping of a closed mesh, and CAD measurements
//! (a CSV of poses). CAD is the reference when it is one of the two; otherwise the mesh is.

use super::mesh::MeshBody;
use crate::error::{Error, Result};
use hydrosim::hull::Hull;
use hydrosim::hydrostatics::{total_volume, Buoyancy, Displacement};
use std::fmt::Write as _;
use std::path::Path;

/// One compared pose.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseCheck {
    /// 1-based line in the CAD file (0 for generated poses).
    pub line: usize,
    /// Depth of CO, m.
    pub z0: f64,
    /// Pitch, degrees.
    pub theta_deg: f64,
    /// The reference (CAD, or the mesh against the quadrature).
    pub reference: Buoyancy,
    /// The method checked against it (the quadrature, or the mesh against CAD).
    pub computed: Buoyancy,
}

impl PoseCheck {
    /// Volume error relative to the reference volume (or to `scale` when given).
    pub fn rel_volume_error(&self, scale: f64) -> f64 {
        (self.computed.volume - self.reference.volume).abs() / scale.max(1e-300)
    }
    /// Largest CoB coordinate error, m.
    pub fn position_error(&self) -> f64 {
        (self.computed.xb - self.reference.xb)
            .abs()
            .max((self.computed.zb - self.reference.zb).abs())
    }
}

/// The result of a cross-check.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// What was compared.
    pub what: String,
    /// The name of the checked method's columns in the CSV (`quad` or `mesh`).
    pub computed_name: String,
    /// Every pose.
    pub poses: Vec<PoseCheck>,
    /// Volume scale used for relative errors: per pose (CAD) or the hull's total (mesh).
    pub volume_scale: Option<f64>,
    /// Tolerances.
    pub tolerance: Tolerance,
}

/// How far a checked pose may be from its reference.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Displaced volume, relative to the report's volume scale.
    pub volume_rel: f64,
    /// Centre of buoyancy, m.
    pub position_m: f64,
}

impl Default for Tolerance {
    /// 1e-3 of the volume, 1 mm.
    fn default() -> Self {
        Tolerance {
            volume_rel: 1e-3,
            position_m: 1e-3,
        }
    }
}

impl Report {
    fn scale(&self, p: &PoseCheck) -> f64 {
        self.volume_scale.unwrap_or(p.reference.volume)
    }

    /// Poses beyond tolerance (positions are compared where something is wet).
    pub fn failures(&self) -> Vec<&PoseCheck> {
        self.poses
            .iter()
            .filter(|p| {
                p.rel_volume_error(self.scale(p)) > self.tolerance.volume_rel
                    || (p.reference.volume > 1e-9 && p.position_error() > self.tolerance.position_m)
            })
            .collect()
    }

    /// Largest relative volume error and largest position error.
    pub fn worst(&self) -> (f64, f64) {
        self.poses.iter().fold((0.0f64, 0.0f64), |a, p| {
            let pe = if p.reference.volume > 1e-9 {
                p.position_error()
            } else {
                0.0
            };
            (a.0.max(p.rel_volume_error(self.scale(p))), a.1.max(pe))
        })
    }

    /// CSV of every pose with both values and the errors.
    pub fn csv(&self) -> String {
        let c = &self.computed_name;
        let mut s = format!("z0_m,theta_deg,ref_volume_m3,{c}_volume_m3,rel_volume_error,ref_xb_m,{c}_xb_m,abs_xb_error_m,ref_zb_m,{c}_zb_m,abs_zb_error_m\n");
        for p in &self.poses {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{}",
                p.z0,
                p.theta_deg,
                p.reference.volume,
                p.computed.volume,
                p.rel_volume_error(self.scale(p)),
                p.reference.xb,
                p.computed.xb,
                (p.computed.xb - p.reference.xb).abs(),
                p.reference.zb,
                p.computed.zb,
                (p.computed.zb - p.reference.zb).abs()
            );
        }
        s
    }

    /// A short printed summary.
    pub fn summary(&self) -> String {
        let (v, x) = self.worst();
        let f = self.failures().len();
        format!(
            "{}: {} poses, worst volume error {:.3e} (tolerance {:.1e}), worst centre-of-buoyancy error {:.3e} m (tolerance {:.1e} m): {}",
            self.what,
            self.poses.len(),
            v,
            self.tolerance.volume_rel,
            x,
            self.tolerance.position_m,
            if f == 0 { "pass".to_string() } else { format!("{f} poses beyond tolerance") }
        )
    }
}

/// The method a comparison checks, with its name in the CSV.
pub enum Computed<'a> {
    /// The quadrature of an axisymmetric hull.
    Quadrature(&'a Hull),
    /// The direct clipping of a checked mesh.
    Mesh(&'a MeshBody),
}

impl Computed<'_> {
    fn body(&self) -> &dyn Displacement {
        match self {
            Computed::Quadrature(h) => *h,
            Computed::Mesh(m) => *m,
        }
    }
    fn name(&self) -> &'static str {
        match self {
            Computed::Quadrature(_) => "quad",
            Computed::Mesh(_) => "mesh",
        }
    }
    fn describe(&self) -> String {
        match self {
            Computed::Quadrature(h) => format!("quadrature of hull {}", h.name),
            Computed::Mesh(m) => format!("mesh {} ({} facets)", m.source.file, m.source.facets),
        }
    }
}

/// Compare CAD measurements (`z0_m,theta_deg,volume_m3,xb_m,zb_m`; other columns ignored,
/// `#` comment lines allowed; body frame, CO origin, z down) with the quadrature or a mesh.
pub fn against_cad(computed: Computed<'_>, path: &Path, tolerance: Tolerance) -> Result<Report> {
    let body = computed.body();
    let text = crate::error::read_text(path)?;
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers = rdr
        .headers()
        .map_err(|e| Error::format(path, Some(1), e.to_string()))?
        .clone();
    let want = ["z0_m", "theta_deg", "volume_m3", "xb_m", "zb_m"];
    let mut idx = [0usize; 5];
    for (k, w) in want.iter().enumerate() {
        idx[k] = headers.iter().position(|h| h == *w).ok_or_else(|| {
            Error::format(
                path,
                None,
                format!(
                    "expected the columns {}, found '{}'",
                    want.join(","),
                    headers.iter().collect::<Vec<_>>().join(",")
                ),
            )
        })?;
    }
    let mut poses = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            Error::format(path, e.position().map(|p| p.line() as usize), e.to_string())
        })?;
        let line = rec.position().map(|p| p.line() as usize).unwrap_or(0);
        let mut v = [0.0; 5];
        for k in 0..5 {
            let f = rec.get(idx[k]).ok_or_else(|| {
                Error::format(path, Some(line), format!("missing field {}", want[k]))
            })?;
            v[k] = crate::error::parse_f64(f, path, line)?;
        }
        poses.push(PoseCheck {
            line,
            z0: v[0],
            theta_deg: v[1],
            reference: Buoyancy {
                volume: v[2],
                xb: v[3],
                zb: v[4],
            },
            computed: body.submerged(v[0], v[1].to_radians()),
        });
    }
    if poses.is_empty() {
        return Err(Error::format(path, None, "no poses after the header"));
    }
    Ok(Report {
        what: format!("CAD {} against the {}", path.display(), computed.describe()),
        computed_name: computed.name().into(),
        poses,
        volume_scale: None,
        tolerance,
    })
}

/// Compare a mesh of the hull (body frame) with the quadrature over a grid of poses:
/// 13 depths across the hull's bounding radius x pitch -90 to 90 at 15 degrees. Volume errors
/// are relative to the hull's total volume.
pub fn against_mesh(hull: &Hull, mesh: &MeshBody, tolerance: Tolerance) -> Report {
    let rb = hull.bounding_radius();
    let mut poses = Vec::new();
    for i in 0..13 {
        let z0 = -rb + 2.0 * rb * i as f64 / 12.0;
        for k in -6..=6 {
            let deg = 15.0 * k as f64;
            let th = deg.to_radians();
            poses.push(PoseCheck {
                line: 0,
                z0,
                theta_deg: deg,
                reference: mesh.submerged(z0, th),
                computed: hull.submerged(z0, th),
            });
        }
    }
    Report {
        what: format!(
            "mesh {} ({} facets) against the quadrature of hull {}",
            mesh.source.file, mesh.source.facets, hull.name
        ),
        computed_name: "quad".into(),
        poses,
        volume_scale: Some(total_volume(hull)),
        tolerance,
    }
}
