//! Displaced volume and centre of buoyancy of an axisymmetric hull at a pose, by numeric
//! quadrature along the hull axis of closed-form circular-segment sections; hydrostatic
//! equilibrium.
//!
//! Pose: depth `z0` of CO below the free surface (m, positive down) and pitch `theta`
//! (rad, nose up positive), zero roll. A body point `(x, y, z)` is at world depth
//! `z0 - x sin(theta) + z cos(theta)`, so the section at `x` (a disc of radius `r(x)` in the
//! body y-z plane) is wet where `z cos(theta) > g(x) = x sin(theta) - z0`: a circular segment
//! `z > h` with `h = g / cos(theta)`, of area `A = r^2 acos(h/r) - h sqrt(r^2 - h^2)` and
//! first moment `S_z = 2/3 (r^2 - h^2)^(3/2)`. Then `V = int A dx`,
//! `x_B V = int x A dx`, `z_B V = int S_z dx` (body frame, `y_B = 0`).
//!
//! The interval is split where the waterline enters or leaves a section (`g = +- r cos`),
//! closed-form for cylinders and cones, and at every station of an offsets piece; on fully
//! wet or dry pieces the integrand is `pi r^2`
//! or 0, integrated exactly; on a partly wet piece Gauss-Legendre runs after the substitution
//! `x = a + (b - a) t^2 (3 - 2t)`, which smooths the `(x - a)^(3/2)` behaviour at a crossing.
//! Nothing divides by `cos(theta)` unless the section is partly wet, which needs
//! `|g| < r |cos(theta)|`, so theta = +-90 degrees (and anything near it) is exact.

mod samples;
mod section;

use crate::hull::{Hull, Piece};
pub use samples::AttitudeSamples;
use samples::{Span, Whole};
use section::{gauss_legendre, segment, slopes_of, Acc, Pose, Profile};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Displaced volume and centre of buoyancy in the body frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Buoyancy {
    /// Displaced volume, m^3.
    pub volume: f64,
    /// Centre of buoyancy along body x, m from CO (0 when nothing is wet).
    pub xb: f64,
    /// Centre of buoyancy along body z (down), m from CO.
    pub zb: f64,
}

/// Add the moments of `piece` over `(a, b)` at `pose`; `whole`, when given, is what the
/// span holds computed beforehand (a whole station interval: its wet integrals and its
/// radius at the middle, the same numbers the quadrature would compute).
fn integrate(piece: Profile, pose: &Pose, (a, b): (f64, f64), whole: Option<Whole>, acc: &mut Acc) {
    let mid = 0.5 * (a + b);
    let r_mid = whole.map_or_else(|| piece.radius(mid), |w| w.r_mid);
    let state = pose.state(mid, r_mid);
    let wet = whole.map(|w| w.wet);
    let gl = gauss_legendre();
    match state {
        -1 => {}
        1 if wet.is_some() => {
            let (v, mx) = wet.unwrap_or_default();
            acc.v += v;
            acc.mx += mx;
        }
        1 => {
            // pi r^2 is a polynomial of degree <= 6 in x on every piece kind (offsets: cubic
            // radius between the stations cut here): 20-point Gauss is exact.
            for &(t, w) in gl.iter() {
                let x = a + (b - a) * t;
                let r = piece.radius(x);
                let da = PI * r * r * w * (b - a);
                acc.v += da;
                acc.mx += x * da;
            }
        }
        _ => {
            if pose.ca == 0.0 {
                // Vertical and exactly on the waterline: half of each section is wet.
                for &(t, w) in gl.iter() {
                    let x = a + (b - a) * t;
                    let r = piece.radius(x);
                    let da = 0.5 * PI * r * r * w * (b - a);
                    acc.v += da;
                    acc.mx += x * da;
                }
                return;
            }
            for &(t, w) in gl.iter() {
                let phi = t * t * (3.0 - 2.0 * t);
                let dphi = 6.0 * t * (1.0 - t);
                let x = a + (b - a) * phi;
                let r = piece.radius(x);
                let h = pose.g(x) / pose.ca;
                let (area, sz) = segment(r, h);
                let dx = w * (b - a) * dphi;
                acc.v += area * dx;
                acc.mx += x * area * dx;
                acc.mz += pose.zsign * sz * dx;
            }
        }
    }
}

/// x in (x0, x1) where the waterline touches the section's edge: `g(x) = +- r(x) |cos|`;
/// `spans`, when given, are the piece's curved spans sampled at this attitude.
fn crossings(prof: Profile, pose: &Pose, out: &mut Vec<f64>, spans: Option<&[Span]>) {
    let piece = prof.piece;
    let (x0, x1) = piece.span();
    let inside = |x: f64| x > x0 && x < x1;
    if piece.is_affine() {
        // r = alpha + beta x on the piece.
        let (r0, r1) = (piece.radius(x0), piece.radius(x1));
        let beta = (r1 - r0) / (x1 - x0);
        let alpha = r0 - beta * x0;
        for sg in [1.0, -1.0] {
            // x s - z0 = sg (alpha + beta x) ca
            let den = pose.s - sg * beta * pose.ca;
            if den != 0.0 {
                let x = (pose.z0 + sg * alpha * pose.ca) / den;
                if inside(x) {
                    out.push(x);
                }
            }
        }
    } else if let Some(spans) = spans {
        for span in spans {
            samples::sampled_crossings(prof, pose, span, &inside, out);
        }
    } else if let Piece::Offsets { x, .. } = piece {
        // Every station interval is one cubic.
        for w in x.windows(2) {
            curved_crossings(prof, pose, (w[0], w[1]), &inside, out);
        }
    } else {
        curved_crossings(prof, pose, (x0, x1), &inside, out);
    }
}

/// Crossings on a smooth span `(x0, x1)` of a curved piece: sign changes of
/// `g(x) -+ r(x) |cos|` on 48 samples, refined by bisection.
fn curved_crossings(
    piece: Profile,
    pose: &Pose,
    (x0, x1): (f64, f64),
    inside: &dyn Fn(f64) -> bool,
    out: &mut Vec<f64>,
) {
    for sg in [1.0, -1.0] {
        let f = |x: f64| pose.g(x) - sg * piece.radius(x) * pose.ca;
        let n = section::SCAN_N as f64;
        let sample = |k: usize| {
            let x = if k == 0 {
                x0
            } else {
                x0 + (x1 - x0) * k as f64 / n
            };
            (x, f(x))
        };
        section::scan(sample, f, inside, out);
    }
}

/// Displaced volume and centre of buoyancy of `hull` with CO at depth `z0` (m, down) and
/// pitch `theta` (rad, nose up), zero roll.
pub fn submerged(hull: &Hull, z0: f64, theta: f64) -> Buoyancy {
    submerged_with(hull, z0, theta, None)
}

/// [`submerged`] at pitch `samples.theta` with the curved pieces' crossing samples of that
/// attitude computed once ([`AttitudeSamples`]): the same numbers, bit for bit, at a
/// fraction of the cost when a table sweeps the depths of one attitude.
pub fn submerged_at(hull: &Hull, samples: &AttitudeSamples, z0: f64) -> Buoyancy {
    // Wholly wet or dry: the same as the quadrature there, which does not depend on z0.
    if z0 > samples.bound + 1e-9 {
        if let Some([volume, xb, zb]) = samples.full {
            return Buoyancy { volume, xb, zb };
        }
    } else if z0 < -samples.bound - 1e-9 {
        return Buoyancy::default();
    }
    submerged_with(hull, z0, samples.theta, Some(samples))
}

impl AttitudeSamples {
    /// Sample every curved span of `hull` at pitch `theta` (rad), with its stations' wet
    /// integrals and the wholly wet buoyancy.
    pub fn new(hull: &Hull, theta: f64) -> Self {
        let mut a = AttitudeSamples::sampled(hull, theta);
        let b = submerged_at(hull, &a, a.bound + 1.0);
        a.full = Some([b.volume, b.xb, b.zb]);
        a
    }
}

fn submerged_with(hull: &Hull, z0: f64, theta: f64, samples: Option<&AttitudeSamples>) -> Buoyancy {
    let (s, c) = theta.sin_cos();
    let pose = Pose {
        s,
        ca: c.abs(),
        zsign: if c < 0.0 { -1.0 } else { 1.0 },
        z0,
    };
    let mut acc = Acc::default();
    let mut cuts = Vec::with_capacity(4);
    // Only an offsets piece has slopes: a hull without one allocates nothing here (the
    // simulator's quadrature restoring calls this at every step).
    let computed: Vec<Vec<f64>>;
    let slopes: &[Vec<f64>] = match samples {
        Some(a) => &a.slopes,
        None if hull
            .pieces
            .iter()
            .any(|p| matches!(p, Piece::Offsets { .. })) =>
        {
            computed = hull.pieces.iter().map(slopes_of).collect();
            &computed
        }
        None => &[],
    };
    for (k, piece) in hull.pieces.iter().enumerate() {
        let prof = Profile::new(piece, slopes.get(k).map_or(&[], Vec::as_slice));
        let (x0, x1) = piece.span();
        cuts.clear();
        cuts.push(x0);
        if let Piece::Offsets { x, .. } = piece {
            // Every station: between them the radius is one cubic.
            cuts.extend_from_slice(&x[1..x.len() - 1]);
        }
        crossings(prof, &pose, &mut cuts, samples.map(|a| a.spans(k)));
        cuts.push(x1);
        cuts.sort_by(f64::total_cmp);
        for w in cuts.windows(2) {
            if w[1] > w[0] {
                let wet = samples.and_then(|a| a.wet(k, w[0], w[1]));
                integrate(prof, &pose, (w[0], w[1]), wet, &mut acc);
            }
        }
    }
    if acc.v > 0.0 {
        Buoyancy {
            volume: acc.v,
            xb: acc.mx / acc.v,
            zb: acc.mz / acc.v,
        }
    } else {
        Buoyancy::default()
    }
}

/// Total volume of the hull, m^3.
pub fn total_volume(hull: &Hull) -> f64 {
    submerged(hull, 2.0 * hull.bounding_radius() + 1.0, 0.0).volume
}

/// A floating equilibrium: depth of CO and pitch at which buoyancy balances weight and the
/// centre of buoyancy is vertically in line with the centre of gravity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// Depth of CO below the surface, m.
    pub z0: f64,
    /// Pitch, rad (nose up positive).
    pub theta: f64,
    /// Displaced volume and centre of buoyancy there.
    pub buoyancy: Buoyancy,
}

/// Why no floating equilibrium exists.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    /// The weight exceeds the buoyancy of the fully submerged hull: it sinks.
    #[error(
        "the hull sinks: {mass} kg needs {needed} m^3 but the hull displaces at most {total} m^3"
    )]
    Sinks {
        /// Mass, kg.
        mass: f64,
        /// Volume needed, m^3.
        needed: f64,
        /// Total volume, m^3.
        total: f64,
    },
    /// No stable pitch was found in [-90, 90] degrees.
    #[error("no stable pitch equilibrium between -90 and 90 degrees")]
    NoStablePitch,
}

/// A body whose displaced volume and centre of buoyancy are known at any pose (depth of CO
/// `z0` in m, pitch `theta` in rad, heel 0): an axisymmetric [`Hull`] by quadrature, a mesh
/// by clipping (in hydrofit), a table by interpolation.
pub trait Displacement {
    /// Displaced volume and centre of buoyancy (body frame) at the pose.
    fn submerged(&self, z0: f64, theta: f64) -> Buoyancy;
    /// Volume of the whole body, m^3.
    fn total_volume(&self) -> f64;
    /// Largest distance of the body's surface from CO, m.
    fn bounding_radius(&self) -> f64;
    /// The depth at which the body at pitch `theta` displaces `volume` (bisection to the
    /// last bit, V being non-decreasing in depth). Bodies that know their waterplane area
    /// may converge faster.
    fn depth_for_volume(&self, theta: f64, volume: f64) -> f64 {
        let rb = self.bounding_radius();
        crate::numerics::bisect(-rb, rb, crate::numerics::Until::Steps(100), |m| {
            self.submerged(m, theta).volume < volume
        })
    }
}

impl Displacement for Hull {
    fn submerged(&self, z0: f64, theta: f64) -> Buoyancy {
        submerged(self, z0, theta)
    }
    fn total_volume(&self) -> f64 {
        total_volume(self)
    }
    fn bounding_radius(&self) -> f64 {
        Hull::bounding_radius(self)
    }
}

/// The depth at which the hull at pitch `theta` displaces `volume`.
pub fn depth_for_volume(hull: &Hull, theta: f64, volume: f64) -> f64 {
    Displacement::depth_for_volume(hull, theta, volume)
}

/// The stable floating equilibrium of a body of `mass` (kg) with its centre of gravity at
/// body `(x_g, z_g)` (m) in water of `density` (kg/m^3). Among several stable pitches, the one
/// closest to level.
pub fn equilibrium<B: Displacement + ?Sized>(
    body: &B,
    density: f64,
    mass: f64,
    cog: [f64; 2],
) -> Result<Equilibrium, EquilibriumError> {
    let needed = mass / density;
    let total = body.total_volume();
    if needed >= total {
        return Err(EquilibriumError::Sinks {
            mass,
            needed,
            total,
        });
    }
    // Horizontal offset (world x) of CoB from CoG: positive pitches the nose up.
    let offset = |theta: f64| {
        let z0 = body.depth_for_volume(theta, needed);
        let b = body.submerged(z0, theta);
        (b.xb - cog[0]) * theta.cos() + (b.zb - cog[1]) * theta.sin()
    };
    let deg = PI / 180.0;
    let mut best: Option<f64> = None;
    let mut prev = (-90.0 * deg, offset(-90.0 * deg));
    for k in -89..=90 {
        let t = k as f64 * deg;
        let f = offset(t);
        // Stable: the offset falls through zero as theta increases.
        if prev.1 > 0.0 && f <= 0.0 {
            let root = crate::numerics::bisect(prev.0, t, crate::numerics::Until::Steps(60), |m| {
                offset(m) > 0.0
            });
            if best.is_none_or(|b| root.abs() < b.abs()) {
                best = Some(root);
            }
        }
        prev = (t, f);
    }
    let theta = best.ok_or(EquilibriumError::NoStablePitch)?;
    let z0 = body.depth_for_volume(theta, needed);
    Ok(Equilibrium {
        z0,
        theta,
        buoyancy: body.submerged(z0, theta),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let s: f64 = gauss_legendre().iter().map(|(t, w)| w * t.powi(19)).sum();
        assert!((s - 1.0 / 20.0).abs() < 1e-15);
        let s: f64 = gauss_legendre().iter().map(|(_, w)| w).sum();
        assert!((s - 1.0).abs() < 1e-15);
    }
}
