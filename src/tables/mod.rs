//! Buoyancy tables over grids of depth and pitch, the STL mesh hydrostatics, and the
//! cross-checks against CAD measurements and meshes. The quadrature itself lives in
//! [`hydrosim::hydrostatics`], so the simulator can call it at every step.

pub mod crosscheck;
mod geometry;
pub mod grid;
pub mod mesh;
pub mod stl;

use crate::error::{Error, Result};
use hydrosim::hull::Hull;
use hydrosim::table::{BuoyancyTable, GridAxis};
use std::fmt::Write as _;
use std::path::Path;

/// A hull error as an error of the file that holds the problem (the hull TOML at `path`,
/// or the offsets CSV it names), with the line where known.
pub fn hull_error(path: &Path, e: hydrosim::hull::HullError) -> Error {
    let file = e.file.as_deref().unwrap_or(path);
    Error::format(file, e.line, e.message)
}

/// Read a hull TOML (with any offsets CSV it names), or the report's cylinder when `path`
/// is `None`.
pub fn read_hull(path: Option<&Path>) -> Result<Hull> {
    match path {
        None => Ok(Hull::default()),
        Some(p) => {
            let hull = Hull::read(p).map_err(|e| hull_error(p, e))?;
            hull.input_files(p)
                .iter()
                .for_each(|f| crate::io::note_input(f));
            Ok(hull)
        }
    }
}

/// The default grid of a hull: depth from fully emerged to fully submerged at every
/// attitude at a step that fits its size ([`grid::fitted_depth_axis`]: 1 mm for the
/// report's robot), pitch -90 to 90 degrees at 1.
pub fn default_axes(hull: &Hull) -> (GridAxis, GridAxis) {
    (
        grid::fitted_depth_axis(hull.bounding_radius()),
        grid::default_pitch_axis(),
    )
}

/// The report's grid: depth 0 to 6 m at 1 mm, pitch 0 to 90 degrees at 1 (6001 x 91).
pub fn report_axes() -> (GridAxis, GridAxis) {
    (
        GridAxis::new(0.0, 6.0, 0.001),
        GridAxis::new(0.0, 90.0, 1.0),
    )
}

/// The table as CSV: `z0_m,theta_deg,volume_m3,xb_m,zb_m` (body frame, CO origin, z down).
pub fn table_csv(t: &BuoyancyTable) -> String {
    let mut s = String::with_capacity(t.volume.len() * 48);
    s.push_str("z0_m,theta_deg,volume_m3,xb_m,zb_m\n");
    let nt = t.theta_deg.n;
    for i in 0..t.z0.n {
        // Grid values are rounded to the grid's own precision to print cleanly.
        let z0 = (t.z0.at(i) * 1e6).round() / 1e6;
        for j in 0..nt {
            let th = (t.theta_deg.at(j) * 1e6).round() / 1e6;
            let k = i * nt + j;
            let _ = writeln!(s, "{z0},{th},{},{},{}", t.volume[k], t.xb[k], t.zb[k]);
        }
    }
    s
}

/// Write the table as JSON (for `hydrosim`) and CSV (for other tools), atomically.
pub fn write_table(t: &BuoyancyTable, json: &Path, csv: Option<&Path>) -> Result<()> {
    let mut text =
        serde_json::to_string(t).map_err(|e| Error::format(json, None, e.to_string()))?;
    text.push('\n');
    crate::io::write_atomic(json, text.as_bytes())?;
    if let Some(c) = csv {
        crate::io::write_atomic(c, table_csv(t).as_bytes())?;
    }
    Ok(())
}

/// Read a table written by [`write_table`] or by a mesh's [`mesh::table::MeshTable::write`]
/// (its `-upright.json`).
pub fn read_table(path: &Path) -> Result<BuoyancyTable> {
    let text = crate::error::read_text(path)?;
    BuoyancyTable::from_json(&text).map_err(|e| Error::format(path, None, e))
}
