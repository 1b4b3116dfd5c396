//! `hydrofit mesh-check MESH`: what loading a CAD export does to it and whether it is
//! accepted, without computing anything else.

use crate::tables::mesh;
use clap::Args;
use std::path::PathBuf;

/// `hydrofit mesh-check`.
#[derive(Debug, Args)]
pub struct MeshCheckArgs {
    /// The STL mesh (ASCII or binary).
    pub mesh: PathBuf,
}

/// Load `path` as the mesh commands do and print warnings about what was repaired.
pub(super) fn load_mesh(path: &std::path::Path) -> crate::Result<mesh::MeshBody> {
    let body = mesh::load(path)?;
    for w in body.warnings() {
        eprintln!("warning: {}: {w}", path.display());
    }
    Ok(body)
}

impl MeshCheckArgs {
    /// Print the report: facets, vertices, the weld, the repairs, the crossings accepted and
    /// their bound, the enclosed volume and the surface area. A refused mesh is an error
    /// naming the facet and its place in the file.
    pub fn run(self) -> crate::Result<()> {
        let body = mesh::load(&self.mesh)?;
        let s = &body.summary;
        let r = &body.repairs;
        println!("mesh: {}", self.mesh.display());
        println!(
            "facets: {} used of {} in the file; vertices: {} after welding",
            s.facets,
            s.facets + r.dropped_degenerate.len() + r.dropped_duplicates.len(),
            s.vertices
        );
        println!(
            "weld tolerance: {:.3e} m ({:.0e} of the bounding box's diagonal); corners welded within it: {}",
            r.weld_tolerance_m,
            mesh::repair::WELD_RELATIVE,
            r.welded_vertices
        );
        println!(
            "dropped: {} degenerate after welding, {} repeated",
            r.dropped_degenerate.len(),
            r.dropped_duplicates.len()
        );
        println!(
            "crossing facet pairs accepted: {} (bound on their effect on the volume {:.3e} m^3, {:.2e} of it; the limit is {:.0e})",
            s.crossings.len(),
            s.crossing_bound_m3(),
            s.crossing_bound_m3() / s.volume,
            mesh::check::CROSSING_RELATIVE
        );
        for w in body.warnings() {
            println!("  warning: {w}");
        }
        println!(
            "closed, consistently oriented: enclosed volume {:.6e} m^3, surface area {:.6e} m^2",
            s.volume, s.surface_area
        );
        Ok(())
    }
}
