//! The closed shells of a mesh (its facets connected through shared vertices) and whether
//! two of them overlap: a point just inside one outward shell that lies inside another
//! outward shell (winding number of the other shells about 1) means the solid is counted
//! twice by every volume integral, as for two parts exported on top of each other or two
//! boxes sharing a wall. A cavity (an inward-facing shell inside an outward one) is a
//! legitimate hollow and is not refused.

use super::model::Mesh;
use crate::tables::geometry::{dot, norm, sub};
use hydrosim::frame::cross;

/// Sample facets per shell tested against the others.
const SAMPLES: usize = 16;

/// Two shells that overlap: `facet` (1-based, of shell `shell`) lies inside shell `other`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overlap {
    /// 1-based facet number whose inner side lies inside another shell.
    pub facet: usize,
    /// 1-based shell numbers (in order of their first facet).
    pub shell: usize,
    /// The shell it lies inside.
    pub other: usize,
    /// The shells of the mesh.
    pub shells: usize,
}

/// The shell (0-based, numbered in order of first facet) of every facet, and their count.
pub fn shells(mesh: &Mesh) -> (Vec<usize>, usize) {
    let mut parent: Vec<usize> = (0..mesh.vertices.len()).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for t in &mesh.facets {
        let a = find(&mut parent, t[0] as usize);
        for &v in &t[1..] {
            let b = find(&mut parent, v as usize);
            parent[b] = a;
        }
    }
    let mut id = vec![usize::MAX; mesh.vertices.len()];
    let mut n = 0;
    let of: Vec<usize> = mesh
        .facets
        .iter()
        .map(|t| {
            let r = find(&mut parent, t[0] as usize);
            if id[r] == usize::MAX {
                id[r] = n;
                n += 1;
            }
            id[r]
        })
        .collect();
    (of, n)
}

/// The solid angle of triangle `t` seen from `p` (Van Oosterom and Strackee 1983), sr.
fn solid_angle(p: [f64; 3], t: &[[f64; 3]; 3]) -> f64 {
    let (a, b, c) = (sub(t[0], p), sub(t[1], p), sub(t[2], p));
    let (la, lb, lc) = (norm(a), norm(b), norm(c));
    let num = dot(a, cross(b, c));
    let den = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    2.0 * num.atan2(den)
}

/// The first overlap of two outward shells, if any.
pub fn overlap(mesh: &Mesh) -> Option<Overlap> {
    let (of, n) = shells(mesh);
    if n < 2 {
        return None;
    }
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (f, &s) in of.iter().enumerate() {
        members[s].push(f);
    }
    let volume = |s: usize| -> f64 {
        members[s]
            .iter()
            .map(|&f| {
                let [a, b, c] = mesh.triangle(f);
                dot(a, cross(b, c)) / 6.0
            })
            .sum()
    };
    let boxes: Vec<([f64; 3], [f64; 3])> = (0..n)
        .map(|s| {
            members[s].iter().flat_map(|&f| mesh.triangle(f)).fold(
                ([f64::MAX; 3], [f64::MIN; 3]),
                |(lo, hi), p| {
                    (
                        std::array::from_fn(|k| lo[k].min(p[k])),
                        std::array::from_fn(|k| hi[k].max(p[k])),
                    )
                },
            )
        })
        .collect();
    let diag = boxes
        .iter()
        .map(|(lo, hi)| norm(sub(*hi, *lo)))
        .fold(0.0, f64::max);
    let eps = 1e-6 * diag;
    for s in (0..n).filter(|&s| volume(s) > 0.0) {
        let m = &members[s];
        for k in 0..SAMPLES.min(m.len()) {
            let f = m[k * m.len() / SAMPLES.min(m.len())];
            let t = mesh.triangle(f);
            let nrm = cross(sub(t[1], t[0]), sub(t[2], t[0]));
            let len = norm(nrm);
            let centroid: [f64; 3] = std::array::from_fn(|i| (t[0][i] + t[1][i] + t[2][i]) / 3.0);
            let p: [f64; 3] = std::array::from_fn(|i| centroid[i] - eps * nrm[i] / len);
            for o in (0..n).filter(|&o| o != s) {
                let (lo, hi) = boxes[o];
                if (0..3).any(|i| p[i] < lo[i] || p[i] > hi[i]) {
                    continue;
                }
                let w: f64 = members[o]
                    .iter()
                    .map(|&g| solid_angle(p, &mesh.triangle(g)))
                    .sum::<f64>()
                    / (4.0 * std::f64::consts::PI);
                if w > 0.5 {
                    return Some(Overlap {
                        facet: f + 1,
                        shell: s + 1,
                        other: o + 1,
                        shells: n,
                    });
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An axis-aligned cube from `o` with side `s`, facets outward (or inward).
    fn cube(o: [f64; 3], s: f64, outward: bool) -> Vec<[[f64; 3]; 3]> {
        let v: Vec<[f64; 3]> = (0..8)
            .map(|i| {
                let (x, y, z) = ((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64);
                [o[0] + s * x, o[1] + s * y, o[2] + s * z]
            })
            .collect();
        // Corners by bits (x, y, z): faces -z, +z, -y, +y, -x, +x, outward.
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        quads
            .iter()
            .flat_map(|q| {
                let t = [[q[0], q[1], q[2]], [q[0], q[2], q[3]]];
                t.map(|t| {
                    let t = t.map(|i| v[i]);
                    if outward {
                        t
                    } else {
                        [t[0], t[2], t[1]]
                    }
                })
            })
            .collect()
    }

    #[test]
    fn overlapping_shells_are_found_and_apart_or_hollow_ones_are_not() {
        let a = cube([0.0; 3], 0.2, true);
        assert!(Mesh::from_triangles(&a).signed_volume() > 0.0);
        let apart = [a.clone(), cube([0.5, 0.0, 0.0], 0.2, true)].concat();
        assert_eq!(overlap(&Mesh::from_triangles(&apart)), None);
        let hollow = [a.clone(), cube([0.05; 3], 0.1, false)].concat();
        assert_eq!(overlap(&Mesh::from_triangles(&hollow)), None);
        // Sharing the walls y = 0 and z = 0 and half of the solid.
        let shared = [a.clone(), cube([0.1, 0.0, 0.0], 0.2, true)].concat();
        let o = overlap(&Mesh::from_triangles(&shared)).expect("an overlap");
        assert_eq!((o.shells, o.other + o.shell), (2, 3));
        // One inside the other, not touching.
        let nested = [a, cube([0.05; 3], 0.1, true)].concat();
        assert!(overlap(&Mesh::from_triangles(&nested)).is_some());
    }
}
