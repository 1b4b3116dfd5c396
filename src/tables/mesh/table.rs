//! Tables over depth x pitch (x heel) from a mesh, filled by the sweep with one thread per
//! core over the attitudes, and their files: JSON and CSV of every quantity, and the
//! zero-heel slice as the simulator's [`BuoyancyTable`].

use super::model::{Attitude, Mesh, MeshBuoyancy};
use super::sweep;
use crate::error::{Error, Result};
use hydrosim::table::{BuoyancyTable, GridAxis, MeshSource, TABLE_SCHEMA, TABLE_VERSION};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// Schema name of mesh tables.
pub const MESH_TABLE_SCHEMA: &str = "hydrofit.mesh-buoyancy-table";

/// Depth x pitch x heel table of a mesh. Index `(i * theta.n + j) * heel.n + k` for depth i,
/// pitch j, heel k. Body frame, CO origin, z down.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshTable {
    /// `hydrofit.mesh-buoyancy-table`.
    pub schema: String,
    /// Schema version (1).
    pub version: u32,
    /// The mesh.
    pub mesh: MeshSource,
    /// Depth of CO below the surface, m.
    pub z0: GridAxis,
    /// Pitch, degrees (nose up positive).
    pub theta_deg: GridAxis,
    /// Heel, degrees (starboard down positive); one value, 0, unless asked for.
    pub heel_deg: GridAxis,
    /// How the table was filled.
    pub method: String,
    /// Displaced volume, m^3.
    pub volume: Vec<f64>,
    /// Centre of buoyancy, body x, m.
    pub xb: Vec<f64>,
    /// Centre of buoyancy, body y, m.
    pub yb: Vec<f64>,
    /// Centre of buoyancy, body z, m.
    pub zb: Vec<f64>,
    /// Waterplane area, m^2.
    pub waterplane_area: Vec<f64>,
    /// Centre of flotation (centroid of the waterplane), body x, m.
    pub xf: Vec<f64>,
    /// Centre of flotation, body y, m.
    pub yf: Vec<f64>,
    /// Centre of flotation, body z, m.
    pub zf: Vec<f64>,
}

/// The single-heel axis (heel 0).
pub fn upright() -> GridAxis {
    GridAxis {
        start: 0.0,
        step: 1.0,
        n: 1,
    }
}

impl MeshTable {
    /// Fill the table by one sweep per attitude, spread over `threads` threads (each
    /// attitude is computed on its own, so the result does not depend on the count).
    pub fn compute(
        mesh: &Mesh,
        source: MeshSource,
        z0: GridAxis,
        theta_deg: GridAxis,
        heel_deg: GridAxis,
        threads: usize,
    ) -> Self {
        let (nt, nh) = (theta_deg.n, heel_deg.n);
        let attitudes: Vec<(usize, usize)> =
            (0..nt).flat_map(|j| (0..nh).map(move |k| (j, k))).collect();
        let floor = sweep::waterplane_floor(mesh);
        let columns: Vec<Vec<MeshBuoyancy>> =
            crate::session::map(&attitudes, threads, |_, &(j, k)| {
                let att = Attitude::new(theta_deg.at(j).to_radians(), heel_deg.at(k).to_radians());
                sweep::column_with_floor(mesh, &att, &z0, floor)
            });
        let n = z0.n * nt * nh;
        let mut t = MeshTable {
            schema: MESH_TABLE_SCHEMA.into(),
            version: 1,
            mesh: source,
            z0,
            theta_deg,
            heel_deg,
            method: "sweep over sorted facet heights per attitude (hydrofit::tables::mesh::sweep): wholly wet facets as running polynomial sums, cut facets clipped".into(),
            volume: vec![0.0; n],
            xb: vec![0.0; n],
            yb: vec![0.0; n],
            zb: vec![0.0; n],
            waterplane_area: vec![0.0; n],
            xf: vec![0.0; n],
            yf: vec![0.0; n],
            zf: vec![0.0; n],
        };
        for (a, col) in columns.into_iter().enumerate() {
            let (j, k) = attitudes[a];
            for (i, b) in col.into_iter().enumerate() {
                let idx = (i * nt + j) * nh + k;
                t.volume[idx] = b.volume;
                [t.xb[idx], t.yb[idx], t.zb[idx]] = b.centre;
                t.waterplane_area[idx] = b.waterplane_area;
                [t.xf[idx], t.yf[idx], t.zf[idx]] = b.flotation_centre;
            }
        }
        t
    }

    /// The zero-heel slice as the simulator's table (volume, x_B, z_B); `None` when the
    /// heel axis does not hold 0.
    pub fn upright_table(&self) -> Option<BuoyancyTable> {
        let h = &self.heel_deg;
        let k = (0..h.n).find(|&k| h.at(k).abs() < 1e-12)?;
        let (nz, nt, nh) = (self.z0.n, self.theta_deg.n, h.n);
        let pick = |v: &[f64]| -> Vec<f64> {
            (0..nz)
                .flat_map(|i| (0..nt).map(move |j| (i * nt + j) * nh + k))
                .map(|idx| v[idx])
                .collect()
        };
        Some(BuoyancyTable {
            schema: TABLE_SCHEMA.into(),
            version: TABLE_VERSION,
            hull: None,
            mesh: Some(self.mesh.clone()),
            z0: self.z0,
            theta_deg: self.theta_deg,
            method: format!("{}; heel 0", self.method),
            volume: pick(&self.volume),
            xb: pick(&self.xb),
            zb: pick(&self.zb),
        })
    }

    /// Every pose as CSV: `z0_m,theta_deg,heel_deg,volume_m3,xb_m,yb_m,zb_m,
    /// waterplane_area_m2,xf_m,yf_m,zf_m`.
    pub fn csv(&self) -> String {
        let mut s = String::with_capacity(self.volume.len() * 120);
        s.push_str(
            "z0_m,theta_deg,heel_deg,volume_m3,xb_m,yb_m,zb_m,waterplane_area_m2,xf_m,yf_m,zf_m\n",
        );
        let (nt, nh) = (self.theta_deg.n, self.heel_deg.n);
        let round = |v: f64| (v * 1e6).round() / 1e6;
        for i in 0..self.z0.n {
            for j in 0..nt {
                for k in 0..nh {
                    let x = (i * nt + j) * nh + k;
                    let _ = writeln!(
                        s,
                        "{},{},{},{},{},{},{},{},{},{},{}",
                        round(self.z0.at(i)),
                        round(self.theta_deg.at(j)),
                        round(self.heel_deg.at(k)),
                        self.volume[x],
                        self.xb[x],
                        self.yb[x],
                        self.zb[x],
                        self.waterplane_area[x],
                        self.xf[x],
                        self.yf[x],
                        self.zf[x]
                    );
                }
            }
        }
        s
    }

    /// The files [`MeshTable::write`] puts beside `json`: the JSON, its CSV and the
    /// zero-heel table `<stem>-upright.json`.
    pub fn output_paths(json: &Path) -> [std::path::PathBuf; 3] {
        [
            json.to_path_buf(),
            json.with_extension("csv"),
            json.with_file_name(format!(
                "{}-upright.json",
                json.file_stem().unwrap_or_default().to_string_lossy()
            )),
        ]
    }

    /// Write the table as JSON and CSV, and the zero-heel slice as a simulator table
    /// (`<stem>-upright.json`) when the heel axis holds 0 (the paths of
    /// [`MeshTable::output_paths`]); all atomically. Returns the
    /// simulator table's path.
    pub fn write(&self, json: &Path) -> Result<Option<std::path::PathBuf>> {
        let upright = self.upright_table();
        let [_, _, up_path] = Self::output_paths(json);
        // Everything is serialised before anything is written.
        let main = to_json(self, json)?;
        let up = upright.as_ref().map(|u| to_json(u, json)).transpose()?;
        let csv = self.csv();
        crate::io::write_atomic(json, &main)?;
        crate::io::write_atomic(&json.with_extension("csv"), csv.as_bytes())?;
        if let Some(u) = up {
            crate::io::write_atomic(&up_path, &u)?;
            return Ok(Some(up_path));
        }
        Ok(None)
    }
}

/// JSON bytes with a final newline.
fn to_json<T: Serialize>(v: &T, path: &Path) -> Result<Vec<u8>> {
    let mut t = serde_json::to_string(v).map_err(|e| Error::format(path, None, e.to_string()))?;
    t.push('\n');
    Ok(t.into_bytes())
}
