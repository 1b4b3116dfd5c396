//! The welded mesh, a pose, an attitude and the buoyancy of a mesh at a pose (body frame).

use crate::tables::geometry::{dot, norm, sub};
use crate::tables::stl::Tri;
use hydrosim::frame::cross;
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
