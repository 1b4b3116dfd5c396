//! Hydrostatic particulars of a closed mesh floating at a draught, as naval architects read
//! them off a hull (definitions as in Biran & Lopez-Pulido, *Ship Hydrostatics and
//! Stability*): the waterline's length and beam, the wetted surface, the block and midship
//! coefficients, the centre of buoyancy (LCB, KB), the waterplane's area, centre (LCF) and
//! second moments (BM_T, BM_L), and for a given KG the metacentric heights, TPC and MCT.
//!
//! Everything is measured in the world frame of the pose (x forward along the waterline, y
//! to starboard, z down, the free surface at z = 0), the keel being the mesh's deepest point.
//! The displaced volume and centre of buoyancy are [`super::clip::submerged`]'s; the rest is
//! summed here over the wet parts of the facets: their areas (the wetted surface), the
//! waterline segments they cut (the waterplane's second moments by Green's theorem, and its
//! extent) and the segments where they cross the midship plane (the midship section's area
//! by the shoelace formula in y and z; the waterline closes it at z = 0, adding nothing).

use super::clip::{self, wet_polygon};
use super::model::{Attitude, Mesh, Pose};
use crate::tables::geometry::{dot, norm, sub};
use hydrosim::frame::cross;

/// The particulars at one floating position. Lengths in m, areas in m^2, volumes in m^3;
/// longitudinal positions are world x (forward) of the mesh's origin, heights above the
/// keel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Particulars {
    /// Draught: depth of the keel (the deepest point) below the surface, m.
    pub draught_m: f64,
    /// Depth of CO (the mesh origin) below the surface, m.
    pub origin_depth_m: f64,
    /// Pitch, rad (nose up positive).
    pub trim_rad: f64,
    /// Displaced volume, m^3.
    pub volume_m3: f64,
    /// Waterline length: the waterplane's extent along x, m.
    pub waterline_length_m: f64,
    /// Waterline beam: the waterplane's extent along y, m.
    pub waterline_beam_m: f64,
    /// Wetted surface: the area of the mesh below the surface, m^2.
    pub wetted_surface_m2: f64,
    /// Block coefficient `V / (L_wl B_wl T)`.
    pub block_coefficient: f64,
    /// Midship section area (at the middle of the waterline length), m^2.
    pub midship_area_m2: f64,
    /// Midship coefficient `A_M / (B_wl T)`.
    pub midship_coefficient: f64,
    /// Longitudinal centre of buoyancy, world x, m.
    pub lcb_m: f64,
    /// Centre of buoyancy above the keel, m.
    pub kb_m: f64,
    /// Waterplane area, m^2.
    pub waterplane_area_m2: f64,
    /// Longitudinal centre of flotation (the waterplane's centroid), world x, m.
    pub lcf_m: f64,
    /// Transverse metacentric radius `I_T / V`, m (`I_T` about the waterplane's centroid).
    pub bm_t_m: f64,
    /// Longitudinal metacentric radius `I_L / V`, m (`I_L` about the centre of flotation).
    pub bm_l_m: f64,
}

/// Sums over the wet parts of the facets.
#[derive(Default)]
struct WetSums {
    wetted: f64,
    /// Shoelace sums over the waterline segments: area, `int x^2`, `int y^2`.
    area: f64,
    xx: f64,
    yy: f64,
    /// Extent of the waterline points: min x, max x, min y, max y.
    extent: [f64; 4],
    /// Signed midship section sum.
    section: f64,
}

impl WetSums {
    fn new() -> Self {
        WetSums {
            extent: [
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ],
            ..WetSums::default()
        }
    }

    fn add(&mut self, w: [[f64; 3]; 3], x_mid: Option<f64>) {
        let (poly, edge) = wet_polygon(w);
        if poly.len() < 3 {
            return;
        }
        let n = cross(sub(w[1], w[0]), sub(w[2], w[0]));
        for k in 1..poly.len() - 1 {
            self.wetted += 0.5 * norm(cross(sub(poly[k], poly[0]), sub(poly[k + 1], poly[0])));
        }
        if let Some((i, j)) = edge {
            let (p, q) = (poly[i], poly[j]);
            let c = p[0] * q[1] - q[0] * p[1];
            self.area += 0.5 * c;
            self.xx += (p[0] * p[0] + p[0] * q[0] + q[0] * q[0]) * c / 12.0;
            self.yy += (p[1] * p[1] + p[1] * q[1] + q[1] * q[1]) * c / 12.0;
            for r in [p, q] {
                self.extent[0] = self.extent[0].min(r[0]);
                self.extent[1] = self.extent[1].max(r[0]);
                self.extent[2] = self.extent[2].min(r[1]);
                self.extent[3] = self.extent[3].max(r[1]);
            }
        }
        if let Some(x) = x_mid {
            self.add_section(&poly, n, x);
        }
    }

    /// The segment where the wet polygon crosses the plane world x = `x`, oriented along
    /// `e_x x n` so that every facet's segment runs the same way round the section.
    fn add_section(&mut self, poly: &[[f64; 3]], n: [f64; 3], x: f64) {
        let mut pts = Vec::with_capacity(2);
        for k in 0..poly.len() {
            let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
            if (p[0] < x) != (q[0] < x) {
                let t = (x - p[0]) / (q[0] - p[0]);
                pts.push([x, p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])]);
            }
        }
        if pts.len() != 2 {
            return;
        }
        let (mut p, mut q) = (pts[0], pts[1]);
        let tangent = [0.0, -n[2], n[1]]; // e_x x n
        if dot(sub(q, p), tangent) < 0.0 {
            std::mem::swap(&mut p, &mut q);
        }
        self.section += 0.5 * (p[1] * q[2] - q[1] * p[2]);
    }
}

/// The world positions of the mesh's vertices at pitch `trim` (heel 0), CO at depth 0.
fn world(mesh: &Mesh, att: &Attitude) -> Vec<[f64; 3]> {
    mesh.vertices.iter().map(|&p| att.to_world(p)).collect()
}

/// What the draught and the heights are measured from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Keel {
    /// The body's deepest point at the pose.
    DeepestPoint,
    /// The baseline at this body z (m, z down) under the origin: a ship's keel line, with a
    /// sonar dome or appendages below it.
    Baseline(f64),
}

/// The world depth of the keel when CO is at the surface, at pitch `trim` (rad).
pub fn keel_depth(mesh: &Mesh, trim: f64, keel: Keel) -> f64 {
    let att = Attitude::new(trim, 0.0);
    match keel {
        Keel::DeepestPoint => world(mesh, &att)
            .iter()
            .map(|p| p[2])
            .fold(f64::MIN, f64::max),
        Keel::Baseline(z) => att.to_world([0.0, 0.0, z])[2],
    }
}

/// The depth of CO that puts the keel at `draught` (m) at pitch `trim` (rad).
pub fn origin_depth(mesh: &Mesh, trim: f64, draught: f64, keel: Keel) -> f64 {
    draught - keel_depth(mesh, trim, keel)
}

/// The draughts at which the body at pitch `trim` is wholly dry and wholly wet, m.
pub fn draught_range(mesh: &Mesh, trim: f64, keel: Keel) -> (f64, f64) {
    let w = world(mesh, &Attitude::new(trim, 0.0));
    let z = w.iter().map(|p| p[2]);
    let (top, bottom) = (
        z.clone().fold(f64::MAX, f64::min),
        z.fold(f64::MIN, f64::max),
    );
    let k = keel_depth(mesh, trim, keel);
    (k - bottom, k - top)
}

/// The particulars of `mesh` with its keel at `draught` (m) and pitch `trim` (rad).
pub fn at_draught(mesh: &Mesh, draught: f64, trim: f64, keel: Keel) -> Particulars {
    let z0 = origin_depth(mesh, trim, draught, keel);
    let att = Attitude::new(trim, 0.0);
    let w: Vec<[f64; 3]> = world(mesh, &att)
        .into_iter()
        .map(|p| [p[0], p[1], p[2] + z0])
        .collect();
    let facets = || mesh.facets.iter().map(|f| f.map(|i| w[i as usize]));
    let mut first = WetSums::new();
    facets().for_each(|t| first.add(t, None));
    let x_mid = 0.5 * (first.extent[0] + first.extent[1]);
    let mut s = WetSums::new();
    facets().for_each(|t| s.add(t, Some(x_mid)));
    let b = clip::submerged(
        mesh,
        Pose {
            z0,
            theta: trim,
            phi: 0.0,
        },
    );
    let centre = att.to_world(b.centre);
    let flotation = att.to_world(b.flotation_centre);
    let sign = s.area.signum();
    let (area, xx, yy) = (s.area * sign, s.xx * sign, s.yy * sign);
    let length = (s.extent[1] - s.extent[0]).max(0.0);
    let beam = (s.extent[3] - s.extent[2]).max(0.0);
    let v = b.volume;
    let ratio = |a: f64, d: f64| if d > 0.0 { a / d } else { 0.0 };
    let midship = s.section.abs();
    Particulars {
        draught_m: draught,
        origin_depth_m: z0,
        trim_rad: trim,
        volume_m3: v,
        waterline_length_m: length,
        waterline_beam_m: beam,
        wetted_surface_m2: s.wetted,
        block_coefficient: ratio(v, length * beam * draught),
        midship_area_m2: midship,
        midship_coefficient: ratio(midship, beam * draught),
        lcb_m: centre[0],
        kb_m: draught - (centre[2] + z0),
        waterplane_area_m2: area,
        lcf_m: flotation[0],
        bm_t_m: ratio(yy - area * flotation[1].powi(2), v),
        bm_l_m: ratio(xx - area * flotation[0].powi(2), v),
    }
}

/// The draught (m, from `keel`) at which `mesh` at pitch `trim` displaces `volume` (m^3), by
/// bisection to 1e-9 of its height; `None` when the whole body displaces less.
pub fn draught_for_volume(mesh: &Mesh, volume: f64, trim: f64, keel: Keel) -> Option<f64> {
    let (dry, wet) = draught_range(mesh, trim, keel);
    let h = wet - dry;
    let v = |t: f64| {
        let z0 = origin_depth(mesh, trim, t, keel);
        clip::submerged(
            mesh,
            Pose {
                z0,
                theta: trim,
                phi: 0.0,
            },
        )
        .volume
    };
    if volume.is_nan() || volume <= 0.0 || v(wet) < volume {
        return None;
    }
    use hydrosim::numerics::{bisect, Until};
    Some(bisect(dry, wet, Until::Width(1e-9 * h), |z| v(z) < volume))
}

/// What follows from the particulars with a centre of gravity `kg_m` above the keel in
/// water of density `rho` (kg/m^3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stability {
    /// Displacement `rho V`, kg.
    pub displacement_kg: f64,
    /// Transverse metacentric height `KB + BM_T - KG`, m.
    pub gm_t_m: f64,
    /// Longitudinal metacentric height `KB + BM_L - KG`, m.
    pub gm_l_m: f64,
    /// Tonnes per centimetre immersion `rho A_WP / 100` (rho in t/m^3), t/cm.
    pub tpc_t_per_cm: f64,
    /// Moment to change trim one centimetre `Delta GM_L / (100 L_wl)` (Delta in t), t m/cm.
    pub mct_t_m_per_cm: f64,
}

impl Particulars {
    /// The metacentric heights, TPC and MCT for `kg_m` (m above the keel) and `rho`.
    pub fn stability(&self, kg_m: f64, rho: f64) -> Stability {
        let gm_l = self.kb_m + self.bm_l_m - kg_m;
        let tonnes = rho * self.volume_m3 / 1000.0;
        Stability {
            displacement_kg: rho * self.volume_m3,
            gm_t_m: self.kb_m + self.bm_t_m - kg_m,
            gm_l_m: gm_l,
            tpc_t_per_cm: rho / 1000.0 * self.waterplane_area_m2 / 100.0,
            mct_t_m_per_cm: if self.waterline_length_m > 0.0 {
                tonnes * gm_l / (100.0 * self.waterline_length_m)
            } else {
                0.0
            },
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A closed box `l x b x d` centred on CO (body frame, z down), facets facing out.
    pub(crate) fn box_mesh(l: f64, b: f64, d: f64) -> Mesh {
        let c = |i: usize| {
            [
                if i & 1 == 0 { -l / 2.0 } else { l / 2.0 },
                if i & 2 == 0 { -b / 2.0 } else { b / 2.0 },
                if i & 4 == 0 { -d / 2.0 } else { d / 2.0 },
            ]
        };
        // Faces as corner indices counter-clockwise seen from outside.
        let faces = [
            [0, 2, 3, 1], // z = -d/2 (deck, up)
            [4, 5, 7, 6], // z = +d/2 (keel)
            [0, 1, 5, 4], // y = -b/2
            [2, 6, 7, 3], // y = +b/2
            [0, 4, 6, 2], // x = -l/2
            [1, 3, 7, 5], // x = +l/2
        ];
        let tris: Vec<[[f64; 3]; 3]> = faces
            .iter()
            .flat_map(|f| [[c(f[0]), c(f[1]), c(f[2])], [c(f[0]), c(f[2]), c(f[3])]])
            .collect();
        Mesh::from_triangles(&tris)
    }

    #[test]
    fn a_box_barge_has_its_closed_form_particulars() {
        let (l, b, d, t) = (100.0, 20.0, 15.0, 6.0);
        let m = box_mesh(l, b, d);
        assert!(m.signed_volume() > 0.0, "facets face out");
        let p = at_draught(&m, t, 0.0, Keel::DeepestPoint);
        let close = |a: f64, e: f64, what: &str| {
            assert!(
                (a - e).abs() <= 1e-9 * e.abs().max(1.0),
                "{what}: {a} against {e}"
            );
        };
        close(p.volume_m3, l * b * t, "volume");
        close(p.kb_m, t / 2.0, "KB");
        close(p.bm_t_m, b * b / (12.0 * t), "BM_T");
        close(p.bm_l_m, l * l / (12.0 * t), "BM_L");
        close(p.waterplane_area_m2, l * b, "waterplane");
        close(
            p.wetted_surface_m2,
            l * b + 2.0 * (l + b) * t,
            "wetted surface",
        );
        close(p.block_coefficient, 1.0, "C_B");
        close(p.midship_area_m2, b * t, "midship area");
        close(p.midship_coefficient, 1.0, "C_M");
        close(p.waterline_length_m, l, "L_wl");
        close(p.waterline_beam_m, b, "B_wl");
        close(p.lcb_m + 1.0, 1.0, "LCB");
        close(p.lcf_m + 1.0, 1.0, "LCF");
        close(p.origin_depth_m, t - d / 2.0, "CO depth");
        let s = p.stability(5.0, 1025.0);
        close(s.gm_t_m, t / 2.0 + b * b / (12.0 * t) - 5.0, "GM_T");
        close(s.tpc_t_per_cm, 1.025 * l * b / 100.0, "TPC");
        let back = draught_for_volume(&m, l * b * t, 0.0, Keel::DeepestPoint).unwrap();
        assert!((back - t).abs() < 1e-6, "{back}");
        assert_eq!(
            draught_for_volume(&m, 2.0 * l * b * d, 0.0, Keel::DeepestPoint),
            None
        );
        // From a baseline 1 m above the keel the same waterline is 1 m less draught.
        let raised = at_draught(&m, t - 1.0, 0.0, Keel::Baseline(d / 2.0 - 1.0));
        close(raised.volume_m3, l * b * t, "volume from a baseline");
        close(raised.kb_m, t / 2.0 - 1.0, "KB from a baseline");
    }
}
