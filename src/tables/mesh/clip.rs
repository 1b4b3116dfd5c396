//! Direct clipping: every facet of the mesh cut by the waterplane at one pose. O(facets) per
//! pose; the reference the sweep is tested against, and what a single pose (an equilibrium
//! iteration) uses.
//!
//! In world coordinates (z down, free surface z = 0) the fields `(0, 0, z)`, `(0, 0, x z)`,
//! `(0, 0, y z)` and `(0, 0, z^2 / 2)` have divergences 1, x, y and z and vanish on the
//! waterplane, so the wet volume and its first moments are integrals over the wet parts of
//! the facets alone, with no lid. The integrands are at most quadratic on a flat facet, so the
//! edge-midpoint rule is exact. The waterplane is the polygon the cut segments close; its
//! area and centroid come from the shoelace formula over those segments.

use super::model::{Attitude, Mesh, MeshBuoyancy, Pose};
use crate::tables::geometry::sub;
use hydrosim::frame::cross;

/// Displaced volume, centre of buoyancy, waterplane area and centre of flotation of `mesh`
/// at `pose`, by clipping every facet.
pub fn submerged(mesh: &Mesh, pose: Pose) -> MeshBuoyancy {
    let att = Attitude::new(pose.theta, pose.phi);
    let world: Vec<[f64; 3]> = mesh
        .vertices
        .iter()
        .map(|&p| {
            let w = att.to_world(p);
            [w[0], w[1], w[2] + pose.z0]
        })
        .collect();
    let mut s = Sums::default();
    for f in &mesh.facets {
        let w = f.map(|i| world[i as usize]);
        s.add_clipped(w);
    }
    // The moments are about the world origin above CO; CO is at (0, 0, z0).
    let moments = [s.mx, s.my, s.mz - pose.z0 * s.v];
    MeshBuoyancy::from_world(&att, pose.z0, s.v, moments, s.area, [s.ax, s.ay], 0.0)
}

/// Volume and moment sums of the wet surface, and shoelace sums of the cut segments.
#[derive(Default)]
struct Sums {
    v: f64,
    mx: f64,
    my: f64,
    mz: f64,
    area: f64,
    ax: f64,
    ay: f64,
}

impl Sums {
    fn add_clipped(&mut self, w: [[f64; 3]; 3]) {
        let (poly, edge) = wet_polygon(w);
        if poly.len() < 3 {
            return;
        }
        for k in 1..poly.len() - 1 {
            self.add_triangle([poly[0], poly[k], poly[k + 1]]);
        }
        // The polygon edge between the two cut points lies in the waterplane.
        if let Some((i, j)) = edge {
            let (p, q) = (poly[i], poly[j]);
            let c = p[0] * q[1] - q[0] * p[1];
            self.area += 0.5 * c;
            self.ax += (p[0] + q[0]) * c / 6.0;
            self.ay += (p[1] + q[1]) * c / 6.0;
        }
    }

    fn add_triangle(&mut self, t: [[f64; 3]; 3]) {
        let n = cross(sub(t[1], t[0]), sub(t[2], t[0])); // 2 * area * unit normal
        let k = n[2] / 6.0; // area * n_z / 3
        for (a, b) in [(0, 1), (1, 2), (2, 0)] {
            let m = [
                0.5 * (t[a][0] + t[b][0]),
                0.5 * (t[a][1] + t[b][1]),
                0.5 * (t[a][2] + t[b][2]),
            ];
            self.v += k * m[2];
            self.mx += k * m[0] * m[2];
            self.my += k * m[1] * m[2];
            self.mz += k * 0.5 * m[2] * m[2];
        }
    }
}

/// The wet part of a world triangle (z >= 0) as a polygon, with the index pair of its
/// waterline edge when the surface cuts it (Sutherland-Hodgman on z >= 0: the two cut
/// points are consecutive; the edge runs from the first to the second, or back when the
/// first is the polygon's last vertex).
pub(super) fn wet_polygon(w: [[f64; 3]; 3]) -> (Vec<[f64; 3]>, Option<(usize, usize)>) {
    let wet = w.map(|p| p[2] > 0.0);
    let mut poly = Vec::with_capacity(4);
    let mut cut = Vec::with_capacity(2);
    for i in 0..3 {
        let (p, q) = (w[i], w[(i + 1) % 3]);
        if wet[i] {
            poly.push(p);
        }
        if wet[i] != wet[(i + 1) % 3] {
            let t = p[2] / (p[2] - q[2]);
            cut.push(poly.len());
            poly.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), 0.0]);
        }
    }
    let edge = (cut.len() == 2).then(|| {
        let (i, j) = (cut[0], cut[1]);
        if j == i + 1 {
            (i, j)
        } else {
            (j, i)
        }
    });
    (poly, edge)
}
