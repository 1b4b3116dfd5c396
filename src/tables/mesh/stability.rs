//! The righting-arm (GZ) curve of a closed mesh at constant displacement, with free sinkage
//! and (optionally) free trim, and the general intact-stability criteria of the IMO IS Code
//! 2008, Part A 2.2.
//!
//! At each heel `phi` (starboard down positive) the mesh is sunk until it displaces the
//! upright volume and, with free trim, pitched until its centre of buoyancy is on the
//! vertical through the centre of gravity `G` (no trimming moment). The righting arm is the
//! horizontal distance, across the heel, from `G` to the line of action of buoyancy:
//! `GZ = y_B - y_G` in world axes (y to starboard), positive when it rights the body.

use super::clip;
use super::model::{Attitude, Mesh, Pose};

/// The largest trim the free-trim search goes to, rad (89 degrees).
const MAX_TRIM_RAD: f64 = 1.5533430342749532;

/// One point of the GZ curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GzPoint {
    /// Heel, rad (starboard down positive).
    pub heel_rad: f64,
    /// Righting arm, m.
    pub gz_m: f64,
    /// Pitch at which the body floats there, rad (nose up positive).
    pub trim_rad: f64,
    /// Depth of CO below the surface, m.
    pub origin_depth_m: f64,
}

/// The depth of CO (m) at which `mesh` at pitch `theta` and heel `phi` displaces `volume`,
/// by bisection over the body's reach (to 1e-10 of it).
pub fn sink_to(mesh: &Mesh, volume: f64, theta: f64, phi: f64) -> f64 {
    let r = mesh.bounding_radius();
    use hydrosim::numerics::{bisect, Until};
    bisect(-r, r, Until::Width(1e-10 * r), |z0| {
        clip::submerged(mesh, Pose { z0, theta, phi }).volume < volume
    })
}

/// World positions of the centres of buoyancy and gravity at a pose: `(B, G)`.
fn centres(mesh: &Mesh, g: [f64; 3], pose: Pose) -> ([f64; 3], [f64; 3]) {
    let att = Attitude::new(pose.theta, pose.phi);
    let b = clip::submerged(mesh, pose);
    let bw = att.to_world(b.centre);
    let gw = att.to_world(g);
    (bw, gw)
}

/// The trimming lever `x_B - x_G` (m, world) at pitch `theta`, heel `phi`, sunk to `volume`.
fn trim_lever(mesh: &Mesh, volume: f64, g: [f64; 3], theta: f64, phi: f64) -> f64 {
    let z0 = sink_to(mesh, volume, theta, phi);
    let (b, gw) = centres(mesh, g, Pose { z0, theta, phi });
    b[0] - gw[0]
}

/// The pitch (rad, within +-89 degrees) at which the trimming lever vanishes, by the secant
/// method from `start` (bisection once bracketed); `start` itself when the lever does not
/// change with pitch.
fn free_trim(mesh: &Mesh, volume: f64, g: [f64; 3], phi: f64, start: f64) -> f64 {
    let f = |t: f64| trim_lever(mesh, volume, g, t, phi);
    let (mut a, mut fa) = (start, f(start));
    let mut b = start + 0.01;
    let mut fb = f(b);
    for _ in 0..100 {
        if fa.abs() < 1e-12 {
            return a;
        }
        let next = if fa * fb < 0.0 {
            0.5 * (a + b)
        } else if fb != fa {
            b - fb * (b - a) / (fb - fa)
        } else {
            return a;
        };
        let next = next.clamp(-MAX_TRIM_RAD, MAX_TRIM_RAD);
        let fnext = f(next);
        if fa * fnext < 0.0 {
            (b, fb) = (next, fnext);
        } else {
            (a, fa) = (next, fnext);
        }
        if (b - a).abs() < 1e-12 {
            break;
        }
    }
    if fa.abs() <= fb.abs() {
        a
    } else {
        b
    }
}

/// The GZ curve of `mesh` displacing `volume` (m^3) with its centre of gravity at `g` (body
/// frame, m) at each heel (rad): free sinkage always, free trim when `free_trim` (else at
/// pitch `trim`, rad).
pub fn gz_curve(
    mesh: &Mesh,
    volume: f64,
    g: [f64; 3],
    heels: &[f64],
    trim: f64,
    free: bool,
) -> Vec<GzPoint> {
    let mut theta = trim;
    heels
        .iter()
        .map(|&phi| {
            if free {
                theta = free_trim(mesh, volume, g, phi, theta);
            }
            let z0 = sink_to(mesh, volume, theta, phi);
            let (b, gw) = centres(mesh, g, Pose { z0, theta, phi });
            GzPoint {
                heel_rad: phi,
                gz_m: b[1] - gw[1],
                trim_rad: theta,
                origin_depth_m: z0,
            }
        })
        .collect()
}

/// One criterion of the IS Code 2008, Part A 2.2, with its value and limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    /// What is measured, in words with its paragraph.
    pub name: &'static str,
    /// The curve's value (m rad, m, degrees or m, as `unit`).
    pub value: f64,
    /// The required least value.
    pub limit: f64,
    /// Unit of value and limit.
    pub unit: &'static str,
}

impl Criterion {
    /// Whether the value meets the limit.
    pub fn passes(&self) -> bool {
        self.value >= self.limit
    }
}

/// The area under the curve from 0 to `to` (rad) by the trapezoidal rule over its points
/// (the curve is interpolated linearly at `to`), m rad.
fn area(curve: &[GzPoint], to: f64) -> f64 {
    let mut s = 0.0;
    for w in curve.windows(2) {
        let (a, b) = (w[0], w[1]);
        if a.heel_rad >= to {
            break;
        }
        let end = b.heel_rad.min(to);
        let gz_end = a.gz_m + (b.gz_m - a.gz_m) * (end - a.heel_rad) / (b.heel_rad - a.heel_rad);
        s += 0.5 * (a.gz_m + gz_end) * (end - a.heel_rad);
    }
    s
}

/// The general criteria of the IS Code 2008, Part A 2.2, from a curve that starts upright
/// and reaches at least 40 degrees, and the upright `GM_0` (m): areas to 30 and 40 degrees
/// and between them, GZ at 30 degrees or more, the angle of the largest GZ, and `GM_0`.
/// The flooding angle is taken beyond 40 degrees.
pub fn is_code_criteria(curve: &[GzPoint], gm0: f64) -> Vec<Criterion> {
    let deg = |d: f64| d.to_radians();
    let a30 = area(curve, deg(30.0));
    let a40 = area(curve, deg(40.0));
    let gz30 = curve
        .iter()
        .filter(|p| p.heel_rad >= deg(30.0) - 1e-12)
        .map(|p| p.gz_m)
        .fold(f64::MIN, f64::max);
    let max = curve
        .iter()
        .copied()
        .max_by(|a, b| a.gz_m.total_cmp(&b.gz_m));
    vec![
        Criterion {
            name: "area under GZ from 0 to 30 degrees (2.2.1)",
            value: a30,
            limit: 0.055,
            unit: "m rad",
        },
        Criterion {
            name: "area under GZ from 0 to 40 degrees (2.2.1)",
            value: a40,
            limit: 0.09,
            unit: "m rad",
        },
        Criterion {
            name: "area under GZ from 30 to 40 degrees (2.2.1)",
            value: a40 - a30,
            limit: 0.03,
            unit: "m rad",
        },
        Criterion {
            name: "GZ at 30 degrees or more (2.2.2)",
            value: gz30,
            limit: 0.2,
            unit: "m",
        },
        Criterion {
            name: "heel of the largest GZ (2.2.3)",
            value: max.map_or(0.0, |p| p.heel_rad.to_degrees()),
            limit: 25.0,
            unit: "degrees",
        },
        Criterion {
            name: "initial metacentric height GM_0 (2.2.4)",
            value: gm0,
            limit: 0.15,
            unit: "m",
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tables::mesh::particulars::tests::box_mesh;

    #[test]
    fn a_box_barge_rights_itself_as_the_wall_sided_formula_says() {
        // Biran & Lopez-Pulido: before the deck edge immerses or the bilge emerges (here
        // tan(phi) < 2 T / B = 0.6, 31 degrees), GZ = sin(phi) (KB + BM_T (1 + tan^2(phi)/2) - KG).
        // Depth 15 m: the bilge emerges first (31 degrees); depth 10 m: the deck edge
        // immerses first (tan(phi) = (D - T) / (B / 2), 21.8 degrees).
        for (d, last) in [(15.0, 30), (10.0, 21)] {
            wall_sided(d, last);
        }
    }

    fn wall_sided(d: f64, last: i32) {
        let (l, b, t, kg) = (100.0, 20.0, 6.0, 5.0);
        let m = box_mesh(l, b, d);
        let keel = d / 2.0;
        let g = [0.0, 0.0, keel - kg];
        let heels: Vec<f64> = (0..=last).map(|k| f64::from(k).to_radians()).collect();
        for free in [false, true] {
            let curve = gz_curve(&m, l * b * t, g, &heels, 0.0, free);
            for p in &curve {
                let (s, tn) = (p.heel_rad.sin(), p.heel_rad.tan());
                let bm = b * b / (12.0 * t);
                let expect = s * (t / 2.0 + bm * (1.0 + tn * tn / 2.0) - kg);
                assert!(
                    (p.gz_m - expect).abs() < 1e-7,
                    "{free}: {p:?} against {expect}"
                );
                assert!(
                    p.trim_rad.abs() < 1e-9,
                    "a symmetric box does not trim: {p:?}"
                );
            }
        }
    }

    #[test]
    fn the_criteria_of_a_sine_curve_are_its_integrals() {
        // The criteria from the closed form's curve: GM_0 = KB + BM_T - KG.
        let curve: Vec<GzPoint> = (0..=40)
            .map(|k| {
                let phi = f64::from(k).to_radians();
                GzPoint {
                    heel_rad: phi,
                    gz_m: phi.sin(),
                    trim_rad: 0.0,
                    origin_depth_m: 0.0,
                }
            })
            .collect();
        let c = is_code_criteria(&curve, 1.0);
        // int_0^30 sin = 1 - cos 30 = 0.13397; to 40: 0.23396 (trapezoid at 1 degree).
        assert!(
            (c[0].value - (1.0 - 30f64.to_radians().cos())).abs() < 2e-5,
            "{c:?}"
        );
        assert!(
            (c[1].value - (1.0 - 40f64.to_radians().cos())).abs() < 2e-5,
            "{c:?}"
        );
        assert!((c[3].value - 40f64.to_radians().sin()).abs() < 1e-12);
        assert_eq!(c[4].value, 40.0);
        assert!(c.iter().all(Criterion::passes));
    }
}
