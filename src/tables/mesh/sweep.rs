//! Every depth of one orientation in one sweep.
//!
//! Fix the attitude. In rotated coordinates `q = R p = (a, b, h)` a point's depth is
//! `d = z0 + h`, and a facet is dry while `z0 <= -h_max`, cut while `-h_max < z0 < -h_min`,
//! and wholly wet once `z0 >= -h_min`. With the lid-free fields of [`super::clip`] a wholly
//! wet facet adds to the volume and its moments polynomials in `z0` whose coefficients are
//! the facet's own integrals of 1, h, a, b, a h, b h, h^2 (times its area-weighted normal
//! `N_z`): so between two consecutive sorted vertex heights the displaced volume is a
//! polynomial of the plane offset, and the wholly wet facets enter it through seven running
//! sums. Only the facets the plane cuts at a depth are clipped there. Sorting the facets by
//! their two thresholds and walking the depths upward costs `O(F log F)` per orientation plus
//! the cut facets per depth, instead of `O(F)` per pose.
//!
//! The cut facets are not folded into per-interval polynomials: a sliver whose two corners
//! lie at nearly the same height has a cubic piece with a huge leading coefficient over a
//! tiny interval, and summing such coefficients in a monomial basis loses everything to
//! cancellation. Evaluating them where they are cut keeps the results within rounding of
//! direct clipping.
//!
//! The waterplane follows from the divergence theorem for divergence-free fields: with the
//! lid closing the wet region, `A_wp = sum over the wet surface of int n_z dA`, and
//! `A_wp a_f = sum int a n_z dA` (likewise b), so it costs nothing extra.

use super::model::{Attitude, Mesh, MeshBuoyancy};
use hydrosim::table::GridAxis;

/// Integrals of one (part of a) facet in rotated coordinates: `N_z` times the means of
/// 1, h, a, b, a h, b h, h^2 over it (a product's mean on a triangle is
/// `(sum f_i g_i + sum f_i sum g_i) / 12`).
#[derive(Debug, Clone, Copy, Default)]
struct Coefficients {
    n: f64,
    h: f64,
    a: f64,
    b: f64,
    ah: f64,
    bh: f64,
    hh: f64,
}

impl Coefficients {
    fn of(t: [[f64; 3]; 3]) -> Self {
        let [p, q, r] = t;
        let n = 0.5 * ((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
        let mean = |k: usize| (p[k] + q[k] + r[k]) / 3.0;
        let mean2 = |i: usize, j: usize| {
            (p[i] * p[j] + q[i] * q[j] + r[i] * r[j])
                + (p[i] + q[i] + r[i]) * (p[j] + q[j] + r[j])
        } / 12.0;
        Coefficients {
            n,
            h: n * mean(2),
            a: n * mean(0),
            b: n * mean(1),
            ah: n * mean2(0, 2),
            bh: n * mean2(1, 2),
            hh: n * mean2(2, 2),
        }
    }
    fn add(&mut self, o: &Coefficients) {
        self.n += o.n;
        self.h += o.h;
        self.a += o.a;
        self.b += o.b;
        self.ah += o.ah;
        self.bh += o.bh;
        self.hh += o.hh;
    }
    /// `[V, int a, int b, int h, A_wp, int_wp a, int_wp b]` at depth `z0` of a wet set with
    /// these sums. With `d = z0 + h`: V = z0 N + H, int a dV = z0 A + AH, int h dV =
    /// (HH - z0^2 N) / 2 (from the field (0, 0, (h^2 - z0^2) / 2), which vanishes on the lid).
    fn at(&self, z0: f64) -> [f64; 7] {
        [
            z0 * self.n + self.h,
            z0 * self.a + self.ah,
            z0 * self.b + self.bh,
            0.5 * (self.hh - z0 * z0 * self.n),
            self.n,
            self.a,
            self.b,
        ]
    }
}

/// The wet part of a facet cut by the plane `h = -z0`, as up to two triangles (the facet's
/// orientation kept).
fn clip_wet(t: [[f64; 3]; 3], z0: f64, out: &mut Vec<[[f64; 3]; 3]>) {
    out.clear();
    let d = t.map(|p| z0 + p[2]);
    let mut poly: [[f64; 3]; 4] = [[0.0; 3]; 4];
    let mut n = 0;
    for i in 0..3 {
        let j = (i + 1) % 3;
        if d[i] > 0.0 {
            poly[n] = t[i];
            n += 1;
        }
        if (d[i] > 0.0) != (d[j] > 0.0) {
            let s = d[i] / (d[i] - d[j]);
            let (p, q) = (t[i], t[j]);
            poly[n] = [p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1]), -z0];
            n += 1;
        }
    }
    for k in 1..n.saturating_sub(1) {
        out.push([poly[0], poly[k], poly[k + 1]]);
    }
}

/// Hydrostatics of `mesh` at every depth of `z0` (ascending grid) for one attitude.
pub fn column(mesh: &Mesh, att: &Attitude, z0: &GridAxis) -> Vec<MeshBuoyancy> {
    column_with_floor(mesh, att, z0, waterplane_floor(mesh))
}

/// The waterplane area below which a body counts as clear of the surface (fully wet or
/// dry: the wet facets' `N_z` then cancel to rounding), m^2.
pub fn waterplane_floor(mesh: &Mesh) -> f64 {
    1e-10 * mesh.surface_area()
}

/// [`column`] with the waterplane floor computed once for all attitudes.
pub fn column_with_floor(
    mesh: &Mesh,
    att: &Attitude,
    z0: &GridAxis,
    area_floor: f64,
) -> Vec<MeshBuoyancy> {
    let q: Vec<[f64; 3]> = mesh.vertices.iter().map(|&p| att.to_world(p)).collect();
    let tri = |f: usize| mesh.facets[f].map(|i| q[i as usize]);
    let nf = mesh.facets.len();
    let mut enter = Vec::with_capacity(nf); // -h_max: the facet starts to get wet
    let mut full = Vec::with_capacity(nf); // -h_min: the facet is wholly wet
    for f in 0..nf {
        let t = tri(f);
        let (lo, hi) = t.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            (lo.min(p[2]), hi.max(p[2]))
        });
        enter.push(-hi);
        full.push(-lo);
    }
    let mut by_enter: Vec<u32> = (0..nf as u32).collect();
    by_enter.sort_unstable_by(|&i, &j| enter[i as usize].total_cmp(&enter[j as usize]));
    let mut by_full: Vec<u32> = (0..nf as u32).collect();
    by_full.sort_unstable_by(|&i, &j| full[i as usize].total_cmp(&full[j as usize]));
    let (mut pe, mut pf) = (0, 0);
    let mut wet = Coefficients::default();
    let mut cut: Vec<u32> = Vec::new();
    let mut pieces = Vec::with_capacity(2);
    let mut out = Vec::with_capacity(z0.n);
    for i in 0..z0.n {
        let z = z0.at(i);
        while pf < nf && full[by_full[pf] as usize] <= z {
            wet.add(&Coefficients::of(tri(by_full[pf] as usize)));
            pf += 1;
        }
        while pe < nf && enter[by_enter[pe] as usize] < z {
            cut.push(by_enter[pe]);
            pe += 1;
        }
        cut.retain(|&f| full[f as usize] > z);
        let mut part = Coefficients::default();
        for &f in &cut {
            clip_wet(tri(f as usize), z, &mut pieces);
            for t in &pieces {
                part.add(&Coefficients::of(*t));
            }
        }
        let (w, p) = (wet.at(z), part.at(z));
        let s: [f64; 7] = std::array::from_fn(|k| w[k] + p[k]);
        out.push(MeshBuoyancy::from_world(
            att,
            z,
            s[0],
            [s[1], s[2], s[3]],
            s[4],
            [s[5], s[6]],
            area_floor,
        ));
    }
    out
}
