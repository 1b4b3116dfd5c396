//! The meridian of a hull as straight panels: from the aft point on the axis, up the aft
//! end, along the profile (with a flat annulus wherever the radius steps between pieces),
//! and down the fore end to the fore point on the axis.

use crate::hull::{Hull, Piece};
use std::f64::consts::{FRAC_PI_2, PI};

/// One straight panel of the meridian (a conical frustum, disc or annulus once revolved),
/// in meridian coordinates `(x, r)` of the body frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Panel {
    /// Start, `(x, r)`, m.
    pub start: [f64; 2],
    /// End, `(x, r)`, m.
    pub end: [f64; 2],
}

impl Panel {
    /// Length in the meridian, m.
    pub fn length(&self) -> f64 {
        (self.end[0] - self.start[0]).hypot(self.end[1] - self.start[1])
    }

    /// Midpoint (the collocation point), `(x, r)`, m.
    pub fn midpoint(&self) -> [f64; 2] {
        [
            0.5 * (self.start[0] + self.end[0]),
            0.5 * (self.start[1] + self.end[1]),
        ]
    }

    /// Unit normal pointing out of the hull into the water, `(n_x, n_r)`. The meridian runs
    /// aft to fore over the top, so the outward normal is the tangent turned by +90 degrees.
    pub fn normal(&self) -> [f64; 2] {
        let l = self.length();
        [
            -(self.end[1] - self.start[1]) / l,
            (self.end[0] - self.start[0]) / l,
        ]
    }

    /// The point at fraction `t` in `[0, 1]` along the panel.
    pub fn at(&self, t: f64) -> [f64; 2] {
        [
            self.start[0] + t * (self.end[0] - self.start[0]),
            self.start[1] + t * (self.end[1] - self.start[1]),
        ]
    }
}

/// One smooth edge of the meridian, between two corners (or axis points).
#[derive(Debug, Clone, Copy)]
enum Edge<'a> {
    /// A curved piece's profile over `[x0, x1]` (offsets), parameterised by x.
    Profile(&'a Piece, f64, f64),
    /// A straight line.
    Straight([f64; 2], [f64; 2]),
    /// A quarter ellipse of a dome: base at `x_base` with radius `r`, tip `h` (m) further
    /// toward the nose (`toward_nose`) or the tail; traversed aft to fore.
    Dome {
        x_base: f64,
        h: f64,
        r: f64,
        toward_nose: bool,
    },
}

impl Edge<'_> {
    /// The point at parameter `u` in `[0, 1]`, aft to fore.
    fn at(&self, u: f64) -> [f64; 2] {
        match *self {
            Edge::Straight(a, b) => [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])],
            Edge::Profile(piece, x0, x1) => {
                let x = x0 + u * (x1 - x0);
                [x, piece.radius(x)]
            }
            Edge::Dome {
                x_base,
                h,
                r,
                toward_nose,
            } => {
                // Angle from the base: 0 at the base, pi/2 at the tip.
                let phi = if toward_nose { u } else { 1.0 - u } * FRAC_PI_2;
                let x = if toward_nose {
                    x_base + h * phi.sin()
                } else {
                    x_base - h * phi.sin()
                };
                [x, r * phi.cos()]
            }
        }
    }

    fn length(&self) -> f64 {
        let n = 256;
        (0..n)
            .map(|k| {
                let a = self.at(k as f64 / n as f64);
                let b = self.at((k + 1) as f64 / n as f64);
                (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .sum()
    }
}

/// The smooth edges of a hull's meridian, aft to fore.
fn edges(hull: &Hull) -> Vec<Edge<'_>> {
    let tiny = 1e-12;
    let mut out = Vec::new();
    let (x_aft, _) = hull.extent();
    let mut last = [x_aft, 0.0];
    for p in &hull.pieces {
        let (x0, x1) = p.span();
        let r0 = p.radius(x0);
        if (r0 - last[1]).abs() > tiny {
            out.push(Edge::Straight(last, [x0, r0]));
        }
        let r1 = p.radius(x1);
        match *p {
            Piece::Dome { r, fore, .. } if r > tiny => out.push(Edge::Dome {
                x_base: if fore { x0 } else { x1 },
                h: x1 - x0,
                r,
                toward_nose: fore,
            }),
            Piece::Offsets { .. } => out.push(Edge::Profile(p, x0, x1)),
            _ if r0 > tiny || r1 > tiny => out.push(Edge::Straight([x0, r0], [x1, r1])),
            _ => {}
        }
        last = [x1, r1];
    }
    if last[1] > tiny {
        out.push(Edge::Straight(last, [last[0], 0.0]));
    }
    out
}

/// Straight panels of the meridian of `hull`, about `n` in all. Each smooth edge gets a share
/// in proportion to the square root of its length (at least 4): the short flat ends, whose
/// corners make the flow singular and which carry most of the axial added mass, get far more
/// than their share of the length (on the report's cylinder this turns first-order
/// convergence in the panel count into second order). Straight and offsets edges are clustered toward
/// both ends by cosine spacing; dome edges are divided evenly in the ellipse's angle, which
/// is already fine at the tip.
pub fn panels(hull: &Hull, n: usize) -> Vec<Panel> {
    let edges = edges(hull);
    let lengths: Vec<f64> = edges.iter().map(Edge::length).collect();
    let total: f64 = lengths.iter().map(|l| l.sqrt()).sum();
    let mut out = Vec::with_capacity(n + 4 * edges.len());
    for (e, len) in edges.iter().zip(&lengths) {
        let count = ((n as f64 * len.sqrt() / total).round() as usize).max(4);
        let node = |k: usize| {
            let u = k as f64 / count as f64;
            match e {
                Edge::Straight(..) | Edge::Profile(..) => e.at(0.5 * (1.0 - (PI * u).cos())),
                Edge::Dome { .. } => e.at(u),
            }
        };
        for k in 0..count {
            out.push(Panel {
                start: node(k),
                end: node(k + 1),
            });
        }
    }
    out
}

/// The hull's wetted surface, from its meridian panels (kept here so that `hull` needs no
/// panel code).
impl Hull {
    /// Wetted surface of the fully submerged hull, m^2: the meridian revolved about the axis,
    /// flat ends and steps included (`2 pi r ds` over 20,000 straight panels of the
    /// meridian, [`panels`]: exact for cylinders, cones and flat ends,
    /// and within about 1e-8 of a curved profile's surface).
    pub fn wetted_surface(&self) -> f64 {
        panels(self, 20_000)
            .iter()
            .map(|p| 2.0 * std::f64::consts::PI * p.midpoint()[1] * p.length())
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_cylinder_is_closed_and_outward() {
        let ps = panels(&Hull::default(), 200);
        assert_eq!(ps.first().unwrap().start, [-0.6, 0.0]);
        assert_eq!(ps.last().unwrap().end, [0.6, 0.0]);
        for w in ps.windows(2) {
            assert_eq!(w[0].end, w[1].start);
        }
        // The aft disc faces -x, the side +r, the fore disc +x.
        assert_eq!(ps[0].normal(), [-1.0, 0.0]);
        assert_eq!(ps[ps.len() / 2].normal(), [0.0, 1.0]);
        assert_eq!(ps[ps.len() - 1].normal(), [1.0, 0.0]);
        // Area of the revolved panels against 2 pi r L + 2 pi r^2.
        let area: f64 = ps
            .iter()
            .map(|p| 2.0 * PI * p.midpoint()[1] * p.length())
            .sum();
        let r = 0.06875;
        let exact = 2.0 * PI * r * 1.2 + 2.0 * PI * r * r;
        assert!((area - exact).abs() < 1e-9 * exact, "{area} vs {exact}");
    }

    #[test]
    fn a_sphere_from_two_domes_has_no_flat_ends() {
        let h: Hull = Hull::from_toml(
            "name = \"s\"\n[[piece]]\nkind = \"dome\"\nx0 = -1.0\nx1 = 0.0\nr = 1.0\nfore = false\n\
             [[piece]]\nkind = \"dome\"\nx0 = 0.0\nx1 = 1.0\nr = 1.0\nfore = true\n",
        )
        .unwrap();
        let ps = panels(&h, 100);
        assert_eq!(edges(&h).len(), 2);
        for p in &ps {
            for q in [p.start, p.end] {
                assert!((q[0].hypot(q[1]) - 1.0).abs() < 1e-12);
            }
            // Outward: along the position vector.
            let m = p.midpoint();
            assert!(p.normal()[0] * m[0] + p.normal()[1] * m[1] > 0.99);
        }
    }
}
