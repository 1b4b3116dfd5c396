//! Hydrostatics of a closed triangle mesh (an STL export of the CAD): the mesh with its
//! vertices welded, the checks it must pass, the pose and the result types, the direct
//! clipping of every facet at one pose ([`clip`]) and the sweep that gives every depth of
//! one orientation at once ([`sweep`]).
//!
//! Frames: the mesh is in the body frame (origin at CO, x forward, y starboard, z down). A
//! pose puts CO at depth `z0` below the free surface with pitch `theta` (nose up positive)
//! and heel `phi` (starboard down positive), yaw 0. A body point `p` is at world position
//! `R p + (0, 0, z0)` with `R = R_y(theta) R_x(phi)` (NED, z down), so its depth is
//! `z0 + h(p)` with `h(p) = -sin(theta) x + cos(theta) sin(phi) y + cos(theta) cos(phi) z`.

pub mod check;
pub mod clip;
pub mod model;
pub mod particulars;
pub mod repair;
pub mod shells;
pub mod stability;
pub mod sweep;
pub mod table;

pub use check::{check, MeshDefect, MeshSummary};
pub use model::{Attitude, Mesh, MeshBuoyancy, Pose};

/// A mesh that passed [`check`], with where it came from: a body for the equilibrium and
/// the cross-checks (by direct clipping at each pose), and the input of mesh tables.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshBody {
    /// The welded mesh.
    pub mesh: Mesh,
    /// File, hash, facets, volume.
    pub source: hydrosim::table::MeshSource,
    /// What the checks measured.
    pub summary: MeshSummary,
    /// What welding and the clean-up changed (empty for a mesh built in memory).
    pub repairs: repair::Repairs,
    /// The file's facet (0-based) of each mesh facet.
    pub origin: Vec<usize>,
    radius: f64,
}

impl MeshBody {
    /// Check `mesh` and keep it with its source; the defect otherwise.
    pub fn new(mesh: Mesh, file: &str, sha256: String) -> Result<Self, MeshDefect> {
        let summary = check(&mesh)?;
        Ok(MeshBody {
            repairs: repair::Repairs::default(),
            origin: (0..mesh.facets.len()).collect(),
            radius: mesh.bounding_radius(),
            source: hydrosim::table::MeshSource {
                file: file.to_string(),
                sha256,
                facets: summary.facets,
                volume_m3: summary.volume,
            },
            mesh,
            summary,
        })
    }

    /// Hydrostatics at a pose with heel, by clipping.
    pub fn at(&self, pose: Pose) -> MeshBuoyancy {
        clip::submerged(&self.mesh, pose)
    }
}

/// The farthest a mesh vertex may be from CO, m: the largest ships are under 460 m long
/// (under 250 m from their centre), so a mesh beyond this is in other units (an export in
/// millimetres is 1000 times too large: the report's robot reaches 604 m).
pub const MAX_MESH_RADIUS_M: f64 = 500.0;

/// Read an STL file and check its mesh. A broken mesh is refused with the file, the first
/// bad facet and, in an ASCII file, its line.
pub fn load(path: &std::path::Path) -> crate::Result<MeshBody> {
    let bytes = crate::error::read_bytes(path)?;
    let facets = super::stl::parse(&bytes, path)?;
    let (mesh, origin, repairs) = repair::weld(&facets.tris, repair::WELD_RELATIVE);
    let size = mesh.bounding_radius();
    if size.is_nan() || size > MAX_MESH_RADIUS_M {
        return Err(crate::Error::invalid(
            path,
            None,
            format!(
                "the mesh reaches {size:.4e} m from CO: expected a body frame in metres within {MAX_MESH_RADIUS_M} m (exported in millimetres? scale by 0.001)"
            ),
        ));
    }
    let body = MeshBody::new(
        mesh,
        &path.display().to_string(),
        crate::batch::sha256_hex(&bytes),
    )
    .map_err(|d| {
        let d = d.renumbered(&origin);
        let at = d.facet().map(|f| format!(" ({})", facets.locate(f)));
        crate::Error::invalid(
            path,
            d.facet().and_then(|f| facets.line(f)),
            format!("{d}{}", at.unwrap_or_default()),
        )
    })?;
    let mut summary = body.summary.clone();
    for c in &mut summary.crossings {
        c.facets = c.facets.map(|f| origin.get(f - 1).map_or(f, |o| o + 1));
    }
    Ok(MeshBody {
        summary,
        repairs,
        origin,
        ..body
    })
}

impl MeshBody {
    /// Warnings about what the load repaired or accepted, one line each (none for a clean
    /// mesh).
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        let r = &self.repairs;
        if r.welded_vertices > 0 {
            w.push(format!(
                "{} corner(s) welded to a vertex within {:.3e} m",
                r.welded_vertices, r.weld_tolerance_m
            ));
        }
        let list = |v: &[usize]| {
            let shown: Vec<String> = v.iter().take(8).map(|f| f.to_string()).collect();
            let more = if v.len() > 8 { ", ..." } else { "" };
            format!("{}{more}", shown.join(", "))
        };
        if !r.dropped_degenerate.is_empty() {
            w.push(format!(
                "{} facet(s) left degenerate by welding dropped (facets {})",
                r.dropped_degenerate.len(),
                list(&r.dropped_degenerate)
            ));
        }
        if !r.dropped_duplicates.is_empty() {
            w.push(format!(
                "{} repeated facet(s) dropped (facets {})",
                r.dropped_duplicates.len(),
                list(&r.dropped_duplicates)
            ));
        }
        let s = &self.summary;
        if !s.crossings.is_empty() {
            let pairs: Vec<String> = s
                .crossings
                .iter()
                .take(8)
                .map(|c| format!("{} x {}", c.facets[0], c.facets[1]))
                .collect();
            w.push(format!(
                "{} crossing facet pair(s) accepted ({}{}): their effect on the enclosed volume is at most {:.3e} m^3, {:.2e} of {:.6e} m^3",
                s.crossings.len(),
                pairs.join(", "),
                if s.crossings.len() > 8 { ", ..." } else { "" },
                s.crossing_bound_m3(),
                s.crossing_bound_m3() / s.volume,
                s.volume
            ));
        }
        w
    }
}

impl hydrosim::hydrostatics::Displacement for MeshBody {
    fn submerged(&self, z0: f64, theta: f64) -> hydrosim::hydrostatics::Buoyancy {
        self.at(Pose {
            z0,
            theta,
            phi: 0.0,
        })
        .buoyancy()
    }
    fn total_volume(&self) -> f64 {
        self.summary.volume
    }
    fn bounding_radius(&self) -> f64 {
        self.radius
    }
    /// Newton on the volume with the waterplane area as its slope, kept inside a bisection
    /// bracket.
    fn depth_for_volume(&self, theta: f64, volume: f64) -> f64 {
        let (mut lo, mut hi) = (-self.radius, self.radius);
        let mut z = 0.0;
        for _ in 0..100 {
            let b = self.at(Pose {
                z0: z,
                theta,
                phi: 0.0,
            });
            let err = b.volume - volume;
            if err.abs() <= 1e-14 * self.summary.volume || hi - lo <= 1e-14 {
                break;
            }
            if err < 0.0 {
                lo = z;
            } else {
                hi = z;
            }
            let newton = z - err / b.waterplane_area;
            z = if b.waterplane_area > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
        }
        z
    }
}
