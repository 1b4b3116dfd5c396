//! Force coefficients back to forces and moments. OpenFOAM's `forceCoeffs` object writes
//! `C = F / (q A)` and `Cm = M / (q A l)` with `q = rho U^2 / 2`, along the directions its
//! header gives (`dragDir`, `sideDir`, `liftDir`, `rollAxis`, `pitchAxis`, `yawAxis`); the
//! reference values `magUInf`, `lRef` and `Aref` are in the header of some versions and only
//! in the case's `controlDict` for others, so `batch.toml [openfoam]` may give them. The
//! density is the batch's water density: for an incompressible solver the coefficient does
//! not depend on the `rhoInf` it was computed with.
//!
//! Columns are found by name (`Cd`, `Cs`, `Cl`, `CmRoll`, `CmPitch`, `CmYaw`, and `Cm` for
//! the pitch moment of the older files), so both column orders read the same. A component
//! the file does not determine (the older files have no side force, roll or yaw moment) is
//! left out: it is known only when every missing direction is perpendicular to its axis.

pub use super::names::Coefficient;
use super::FoamFile;
use crate::error::{Error, Result};
use std::path::Path;

/// Reference values of a coefficient file; each from the header when it has it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct References {
    /// Free-stream speed `magUInf`, m/s.
    pub mag_u_inf_mps: Option<f64>,
    /// Reference length `lRef`, m.
    pub l_ref_m: Option<f64>,
    /// Reference area `Aref`, m^2.
    pub a_ref_m2: Option<f64>,
}

/// The forces (N) and moments (N m, about the file's `CofR`) in CFD axes of a coefficient
/// file's rows, per component fx .. mz; `None` where the file does not determine it.
pub type Loads = [Option<Vec<f64>>; 6];

/// The reference value from the header, else from `fallback`, else an error naming both.
fn reference(
    file: &FoamFile,
    key: &str,
    fallback: Option<f64>,
    setting: &str,
    path: &Path,
) -> Result<f64> {
    let v = file.header.scalar(key).or(fallback).ok_or_else(|| {
        Error::format(
            path,
            None,
            format!(
                "force coefficients without the reference value {key}: the header has no \
                 '# {key} : ...' line and batch.toml sets no [openfoam] {setting} (take it \
                 from the case's controlDict); the coefficients cannot be turned into forces \
                 without it"
            ),
        )
    })?;
    if !(v > 0.0 && v.is_finite()) {
        return Err(Error::format(
            path,
            None,
            format!("the reference value {key} is {v}: expected a positive number"),
        ));
    }
    Ok(v)
}

/// The unit direction of a coefficient from the header; `None` when the header lacks it.
fn direction(file: &FoamFile, c: Coefficient, path: &Path) -> Result<Option<[f64; 3]>> {
    let Some(d) = file.header.vector(c.direction_key()) else {
        return Ok(None);
    };
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if n.is_nan() || n <= 0.0 {
        return Err(Error::format(
            path,
            None,
            format!("the header's {} is a zero vector", c.direction_key()),
        ));
    }
    Ok(Some(d.map(|x| x / n)))
}

/// Forces and moments from a coefficient file at density `rho` (kg/m^3).
pub fn loads(file: &FoamFile, refs: References, rho: f64, path: &Path) -> Result<Loads> {
    let u = reference(file, "magUInf", refs.mag_u_inf_mps, "mag_u_inf_mps", path)?;
    let area = reference(file, "Aref", refs.a_ref_m2, "a_ref_m2", path)?;
    let q_a = 0.5 * rho * u * u * area;
    let mut known: Vec<(Coefficient, [f64; 3], &[f64])> = Vec::new();
    for c in Coefficient::ALL {
        let col = file
            .header
            .columns
            .iter()
            .position(|n| Coefficient::parse(n) == Some(c));
        let Some(col) = col else { continue };
        let Some(d) = direction(file, c, path)? else {
            return Err(Error::format(
                path,
                None,
                format!(
                    "the file has the {} coefficient but its header gives no '# {} : (x y z)'",
                    file.header.columns[col],
                    c.direction_key()
                ),
            ));
        };
        known.push((c, d, &file.values[col]));
    }
    let l_ref = if known.iter().any(|k| k.0.is_moment()) {
        reference(file, "lRef", refs.l_ref_m, "l_ref_m", path)?
    } else {
        1.0
    };
    let n = file.time.len();
    let mut out: Loads = Default::default();
    for (base, moment) in [(0, false), (3, true)] {
        let group: Vec<_> = known.iter().filter(|k| k.0.is_moment() == moment).collect();
        let scale = if moment { q_a * l_ref } else { q_a };
        for axis in 0..3 {
            if !determined(&group, axis) {
                continue;
            }
            let mut v = vec![0.0; n];
            for (_, d, col) in &group {
                for (acc, c) in v.iter_mut().zip(col.iter()) {
                    *acc += scale * c * d[axis];
                }
            }
            out[base + axis] = Some(v);
        }
    }
    if out.iter().all(Option::is_none) {
        return Err(Error::format(
            path,
            None,
            "the coefficient file determines no force or moment component along the CFD axes",
        ));
    }
    Ok(out)
}

/// Whether the coefficients `group` (of one kind) determine the component along CFD axis
/// `axis`: the directions not given span a space perpendicular to it.
fn determined(group: &[&(Coefficient, [f64; 3], &[f64])], axis: usize) -> bool {
    let dirs: Vec<[f64; 3]> = group.iter().map(|k| k.1).collect();
    let e = {
        let mut e = [0.0; 3];
        e[axis] = 1.0;
        e
    };
    // The part of e_axis outside the span of the given directions must vanish.
    let mut basis: Vec<[f64; 3]> = Vec::new();
    for d in dirs {
        let mut v = d;
        for b in &basis {
            let p = dot(v, *b);
            v = [v[0] - p * b[0], v[1] - p * b[1], v[2] - p * b[2]];
        }
        let n = dot(v, v).sqrt();
        if n > 1e-9 {
            basis.push(v.map(|x| x / n));
        }
    }
    let mut r = e;
    for b in &basis {
        let p = dot(r, *b);
        r = [r[0] - p * b[0], r[1] - p * b[1], r[2] - p * b[2]];
    }
    dot(r, r).sqrt() < 1e-9
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
