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
pub mod sweep;
pub mod table;

pub use check::{check, MeshDefect, MeshSummary};

use super::stl::Tri;
use std::collections::HashMap;

/// A triangle mesh with shared vertices (body frame, m).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Vertex positions, m.
    pub vertices: Vec<[f64; 3]>,
    /// Facets as indices into `vertices`, counter-clockwise seen from outside.
    pub facets: Vec<[u32; 3]>,
}

impl Mesh {
    /// Weld the facets' corners: corners with bit-identical coordinates become one vertex
    /// (CAD exports repeat every shared corner exactly; nothing is snapped by a tolerance).
    pub fn from_triangles(tris: &[Tri]) -> Mesh {
        let mut index: HashMap<[u64; 3], u32> = HashMap::with_capacity(tris.len());
        let mut vertices = Vec::with_capacity(tris.len() / 2 + 2);
        let facets = tris
            .iter()
            .map(|t| {
                t.map(|p| {
                    // +0.0 and -0.0 are the same corner.
                    let key = p.map(|c| (c + 0.0).to_bits());
                    *index.entry(key).or_insert_with(|| {
                        vertices.push(p);
                        (vertices.len() - 1) as u32
                    })
                })
            })
            .collect();
        Mesh { vertices, facets }
    }

    /// The corners of facet `f`.
    pub fn triangle(&self, f: usize) -> Tri {
        self.facets[f].map(|i| self.vertices[i as usize])
    }

    /// Signed enclosed volume (divergence theorem), m^3: positive when the facets face out.
    pub fn signed_volume(&self) -> f64 {
        (0..self.facets.len())
            .map(|f| {
                let [a, b, c] = self.triangle(f);
                dot(a, cross(b, c)) / 6.0
            })
            .sum()
    }

    /// Largest distance of a vertex from CO, m: at depths beyond it the mesh is fully wet
    /// or fully dry at every attitude.
    pub fn bounding_radius(&self) -> f64 {
        self.vertices
            .iter()
            .map(|p| dot(*p, *p).sqrt())
            .fold(0.0, f64::max)
    }

    /// Total surface area, m^2.
    pub fn surface_area(&self) -> f64 {
        (0..self.facets.len())
            .map(|f| {
                let [a, b, c] = self.triangle(f);
                0.5 * norm(cross(sub(b, a), sub(c, a)))
            })
            .sum()
    }
}

/// A pose of the body on or in the water.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Depth of CO below the free surface, m (positive down).
    pub z0: f64,
    /// Pitch, rad (nose up positive).
    pub theta: f64,
    /// Heel (roll), rad (starboard down positive).
    pub phi: f64,
}

/// An orientation (pitch, heel) as the rows of the body-to-world rotation `R_y(theta) R_x(phi)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude {
    /// Rows of R: world x (forward, horizontal), world y (horizontal), world z (down).
    pub rows: [[f64; 3]; 3],
}

impl Attitude {
    /// The attitude of pitch `theta` and heel `phi` (rad), yaw 0.
    pub fn new(theta: f64, phi: f64) -> Self {
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        Attitude {
            rows: [
                [ct, st * sp, st * cp],
                [0.0, cp, -sp],
                [-st, ct * sp, ct * cp],
            ],
        }
    }
    /// `R p`: a body vector in world axes.
    pub fn to_world(&self, p: [f64; 3]) -> [f64; 3] {
        self.rows.map(|r| dot(r, p))
    }
    /// `R^T w`: a world vector in body axes.
    pub fn to_body(&self, w: [f64; 3]) -> [f64; 3] {
        let r = &self.rows;
        std::array::from_fn(|j| r[0][j] * w[0] + r[1][j] * w[1] + r[2][j] * w[2])
    }
}

/// Hydrostatics of a mesh at a pose (body frame, CO origin, z down).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeshBuoyancy {
    /// Displaced volume, m^3.
    pub volume: f64,
    /// Centre of buoyancy, body frame, m (0 when nothing is wet).
    pub centre: [f64; 3],
    /// Area of the waterplane section, m^2 (0 when the body is clear of the surface).
    pub waterplane_area: f64,
    /// Centroid of the waterplane section (the centre of flotation), body frame, m (0 when
    /// the waterplane area is 0).
    pub flotation_centre: [f64; 3],
}

impl MeshBuoyancy {
    /// From world-frame sums: the volume, its first moments about CO in world axes
    /// `(int a, int b, int h)`, the waterplane area and its first moments `(int a, int b)`.
    pub(crate) fn from_world(
        att: &Attitude,
        z0: f64,
        volume: f64,
        moments: [f64; 3],
        area: f64,
        area_moments: [f64; 2],
        area_floor: f64,
    ) -> Self {
        let mut out = MeshBuoyancy::default();
        if volume > 0.0 {
            out.volume = volume;
            out.centre = att.to_body(moments.map(|m| m / volume));
        }
        if area > area_floor {
            out.waterplane_area = area;
            out.flotation_centre =
                att.to_body([area_moments[0] / area, area_moments[1] / area, -z0]);
        }
        out
    }

    /// The zero-heel values the axisymmetric tables carry: volume, x_B and z_B.
    pub fn buoyancy(&self) -> hydrosim::hydrostatics::Buoyancy {
        hydrosim::hydrostatics::Buoyancy {
            volume: self.volume,
            xb: self.centre[0],
            zb: self.centre[2],
        }
    }
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    hydrosim::frame::cross(a, b)
}

pub(crate) fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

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
    radius: f64,
}

impl MeshBody {
    /// Check `mesh` and keep it with its source; the defect otherwise.
    pub fn new(mesh: Mesh, file: &str, sha256: String) -> Result<Self, MeshDefect> {
        let summary = check(&mesh)?;
        Ok(MeshBody {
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

/// Read an STL file and check its mesh. A broken mesh is refused with the file, the first
/// bad facet and, in an ASCII file, its line.
pub fn load(path: &std::path::Path) -> crate::Result<MeshBody> {
    let bytes = std::fs::read(path).map_err(|e| crate::Error::io(path, e))?;
    let facets = super::stl::parse(&bytes, path)?;
    let mesh = Mesh::from_triangles(&facets.tris);
    MeshBody::new(
        mesh,
        &path.display().to_string(),
        crate::batch::sha256_hex(&bytes),
    )
    .map_err(|d| {
        let at = d.facet().map(|f| format!(" ({})", facets.locate(f)));
        crate::Error::invalid(
            path,
            d.facet().and_then(|f| facets.line(f)),
            format!("{d}{}", at.unwrap_or_default()),
        )
    })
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
