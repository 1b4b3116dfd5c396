//! Cross-checks of the quadrature: against CAD measurements (a CSV of poses) and against an
//! independent mesh computation (an STL clipped by the waterplane).

use super::stl;
use crate::error::{Error, Result};
use hydrosim::hull::Hull;
use hydrosim::hydrostatics::{submerged, total_volume, Buoyancy};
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
    /// The reference (CAD or mesh).
    pub reference: Buoyancy,
    /// The quadrature.
    pub quadrature: Buoyancy,
}

impl PoseCheck {
    /// Volume error relative to the reference volume (or to `scale` when given).
    pub fn rel_volume_error(&self, scale: f64) -> f64 {
        (self.quadrature.volume - self.reference.volume).abs() / scale.max(1e-300)
    }
    /// Largest CoB coordinate error, m.
    pub fn position_error(&self) -> f64 {
        (self.quadrature.xb - self.reference.xb)
            .abs()
            .max((self.quadrature.zb - self.reference.zb).abs())
    }
}

/// The result of a cross-check.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// What was compared.
    pub what: String,
    /// Every pose.
    pub poses: Vec<PoseCheck>,
    /// Volume scale used for relative errors: per pose (CAD) or the hull's total (mesh).
    pub volume_scale: Option<f64>,
    /// Tolerances: relative volume, absolute position (m).
    pub tolerance: (f64, f64),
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
                p.rel_volume_error(self.scale(p)) > self.tolerance.0
                    || (p.reference.volume > 1e-9 && p.position_error() > self.tolerance.1)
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
        let mut s = String::from("z0_m,theta_deg,ref_volume_m3,quad_volume_m3,rel_volume_error,ref_xb_m,quad_xb_m,abs_xb_error_m,ref_zb_m,quad_zb_m,abs_zb_error_m\n");
        for p in &self.poses {
            let _ = writeln!(
                s,
                "{},{},{},{},{},{},{},{},{},{},{}",
                p.z0,
                p.theta_deg,
                p.reference.volume,
                p.quadrature.volume,
                p.rel_volume_error(self.scale(p)),
                p.reference.xb,
                p.quadrature.xb,
                (p.quadrature.xb - p.reference.xb).abs(),
                p.reference.zb,
                p.quadrature.zb,
                (p.quadrature.zb - p.reference.zb).abs()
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
            self.tolerance.0,
            x,
            self.tolerance.1,
            if f == 0 { "pass".to_string() } else { format!("{f} poses beyond tolerance") }
        )
    }
}

/// Compare CAD measurements (`z0_m,theta_deg,volume_m3,xb_m,zb_m`; other columns ignored,
/// `#` comment lines allowed; body frame, CO origin, z down) with the quadrature.
pub fn against_cad(hull: &Hull, path: &Path, tolerance: (f64, f64)) -> Result<Report> {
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
            quadrature: submerged(hull, v[0], v[1].to_radians()),
        });
    }
    if poses.is_empty() {
        return Err(Error::format(path, None, "no poses after the header"));
    }
    Ok(Report {
        what: format!("CAD {}", path.display()),
        poses,
        volume_scale: None,
        tolerance,
    })
}

/// Compare an STL mesh of the hull (body frame) with the quadrature over a grid of poses:
/// 13 depths across the hull's bounding radius x pitch -90 to 90 at 15 degrees. Volume errors
/// are relative to the hull's total volume.
pub fn against_stl(hull: &Hull, path: &Path, tolerance: (f64, f64)) -> Result<Report> {
    let tris = stl::read(path)?;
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
                reference: stl::mesh_submerged(&tris, z0, th),
                quadrature: submerged(hull, z0, th),
            });
        }
    }
    Ok(Report {
        what: format!("mesh {} ({} facets)", path.display(), tris.len()),
        poses,
        volume_scale: Some(total_volume(hull)),
        tolerance,
    })
}
