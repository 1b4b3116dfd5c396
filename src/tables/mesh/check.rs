//! What a mesh must be before its hydrostatics mean anything: closed (every edge shared by
//! exactly two facets), consistently oriented (the two run the edge in opposite directions),
//! no degenerate facet, no two facets crossing beyond what changes the enclosed volume by
//! more than [`CROSSING_RELATIVE`] of it, no two outward shells overlapping
//! ([`super::shells`]), and a positive enclosed volume (facets face out).
//! Facets are numbered from 1 in the order of the mesh ([`MeshDefect::renumbered`] gives
//! the file's).

use super::model::Mesh;
use crate::tables::geometry::{dot, norm, sub};
use hydrosim::frame::cross;
use std::collections::HashMap;
use std::fmt;

/// The first defect found, naming the facet.
#[derive(Debug, Clone, PartialEq)]
pub enum MeshDefect {
    /// No facets.
    Empty,
    /// A facet with (nearly) no area: two corners coincide or all three are collinear.
    Degenerate {
        /// 1-based facet number.
        facet: usize,
        /// Its area, m^2.
        area: f64,
    },
    /// An edge that only this facet has: the mesh has a hole.
    Open {
        /// 1-based facet number.
        facet: usize,
        /// The edge's two corners, m.
        edge: [[f64; 3]; 2],
    },
    /// An edge shared by more than two facets.
    NonManifold {
        /// 1-based facet number.
        facet: usize,
        /// How many facets share the edge.
        count: usize,
    },
    /// A facet that runs its edges the same way as its neighbours: turned inside out.
    Flipped {
        /// 1-based facet number.
        facet: usize,
        /// Of its three edges, how many disagree with the neighbour's.
        edges: usize,
    },
    /// Facets that cross each other (not at a shared corner or edge) by more than the
    /// volume tolerance allows.
    SelfIntersecting {
        /// 1-based facet number (the lower of the first crossing pair).
        facet: usize,
        /// The other facet, 1-based.
        other: usize,
        /// Crossing pairs found.
        pairs: usize,
        /// The bound on their effect on the enclosed volume, m^3.
        bound_m3: f64,
        /// The enclosed volume, m^3.
        volume_m3: f64,
    },
    /// Two outward shells overlap: the solid they share would count twice in every volume.
    OverlappingShells {
        /// 1-based facet number whose inner side lies inside the other shell.
        facet: usize,
        /// Its shell and the one it lies inside (1-based, in order of their first facet).
        shells: [usize; 2],
        /// The shells of the mesh.
        count: usize,
    },
    /// Consistently oriented but facing inward: negative enclosed volume.
    InsideOut {
        /// The signed volume, m^3.
        volume: f64,
    },
}

impl MeshDefect {
    /// The defect with its facet numbers those of the file: `origin[f]` is the 0-based file
    /// facet of mesh facet `f` (facets dropped by the repairs shift the numbering).
    pub fn renumbered(mut self, origin: &[usize]) -> Self {
        let map = |f: &mut usize| {
            if let Some(o) = origin.get(*f - 1) {
                *f = o + 1;
            }
        };
        match &mut self {
            MeshDefect::Degenerate { facet, .. }
            | MeshDefect::Open { facet, .. }
            | MeshDefect::NonManifold { facet, .. }
            | MeshDefect::Flipped { facet, .. }
            | MeshDefect::OverlappingShells { facet, .. } => map(facet),
            MeshDefect::SelfIntersecting { facet, other, .. } => {
                map(facet);
                map(other);
            }
            MeshDefect::Empty | MeshDefect::InsideOut { .. } => {}
        }
        self
    }

    /// The 1-based facet the defect names, if any.
    pub fn facet(&self) -> Option<usize> {
        match *self {
            MeshDefect::Degenerate { facet, .. }
            | MeshDefect::Open { facet, .. }
            | MeshDefect::NonManifold { facet, .. }
            | MeshDefect::Flipped { facet, .. }
            | MeshDefect::SelfIntersecting { facet, .. }
            | MeshDefect::OverlappingShells { facet, .. } => Some(facet),
            MeshDefect::Empty | MeshDefect::InsideOut { .. } => None,
        }
    }
}

impl fmt::Display for MeshDefect {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeshDefect::Empty => write!(f, "the mesh has no facets"),
            MeshDefect::Degenerate { facet, area } => write!(
                f,
                "facet {facet} is degenerate (area {area:.3e} m^2): expected three distinct, non-collinear corners"
            ),
            MeshDefect::Open { facet, edge } => write!(
                f,
                "facet {facet} has an edge ({:?} to {:?}) that no other facet shares: expected a closed mesh",
                edge[0], edge[1]
            ),
            MeshDefect::NonManifold { facet, count } => write!(
                f,
                "facet {facet} has an edge shared by {count} facets: expected exactly two"
            ),
            MeshDefect::Flipped { facet, edges } => write!(
                f,
                "facet {facet} is oriented against its neighbours ({edges} of its 3 edges run the same way as theirs): expected consistently outward facets"
            ),
            MeshDefect::SelfIntersecting {
                facet,
                other,
                pairs,
                bound_m3,
                volume_m3,
            } => write!(
                f,
                "facet {facet} crosses facet {other} ({pairs} crossing pair(s), whose effect on the enclosed volume may reach {bound_m3:.3e} m^3, {:.3} % of {volume_m3:.6e} m^3, beyond {} %): expected a surface that does not intersect itself",
                100.0 * bound_m3 / volume_m3.abs().max(f64::MIN_POSITIVE),
                100.0 * CROSSING_RELATIVE
            ),
            MeshDefect::OverlappingShells {
                facet,
                shells,
                count,
            } => write!(
                f,
                "facet {facet} of shell {} of {count} lies inside shell {}: expected closed shells that do not overlap (two parts exported on top of each other, or sharing a wall, count their common solid twice); merge them into one surface",
                shells[0], shells[1]
            ),
            MeshDefect::InsideOut { volume } => write!(
                f,
                "the facets face inward (enclosed volume {volume:.6e} m^3): expected outward normals and a positive volume"
            ),
        }
    }
}

/// Crossings whose total effect on the enclosed volume stays below this fraction of it are
/// accepted with a warning (0.1 %: a sliver at a deck seam changes no displaced volume).
pub const CROSSING_RELATIVE: f64 = 1e-3;

/// Two facets that cross, accepted for their small effect.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// 1-based facet numbers (mesh order).
    pub facets: [usize; 2],
    /// The bound on its effect on the enclosed volume, m^3: the smaller facet's area times
    /// the largest distance of its corners from the other's plane.
    pub bound_m3: f64,
}

/// What a sound mesh measures.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSummary {
    /// Facets.
    pub facets: usize,
    /// Distinct vertices.
    pub vertices: usize,
    /// Enclosed volume, m^3.
    pub volume: f64,
    /// Surface area, m^2.
    pub surface_area: f64,
    /// Crossing facets accepted for their small effect (empty for a clean mesh).
    pub crossings: Vec<Crossing>,
}

impl MeshSummary {
    /// The bound on the crossings' effect on the enclosed volume, m^3.
    pub fn crossing_bound_m3(&self) -> f64 {
        self.crossings.iter().map(|c| c.bound_m3).sum()
    }
}

/// Check a mesh; the first defect in the order degenerate, open, non-manifold, flipped,
/// self-intersecting, overlapping shells, inside out.
pub fn check(mesh: &Mesh) -> Result<MeshSummary, MeshDefect> {
    if mesh.facets.is_empty() {
        return Err(MeshDefect::Empty);
    }
    degenerate(mesh)?;
    edges(mesh)?;
    let pairs = self_intersection(mesh);
    let volume = mesh.signed_volume();
    let crossings: Vec<Crossing> = pairs
        .iter()
        .map(|&(i, j)| Crossing {
            facets: [i + 1, j + 1],
            bound_m3: crossing_bound(&mesh.triangle(i), &mesh.triangle(j)),
        })
        .collect();
    let bound: f64 = crossings.iter().map(|c| c.bound_m3).sum();
    if let Some(&(i, j)) = pairs.first() {
        if bound.is_nan() || bound > CROSSING_RELATIVE * volume.abs() {
            return Err(MeshDefect::SelfIntersecting {
                facet: i + 1,
                other: j + 1,
                pairs: pairs.len(),
                bound_m3: bound,
                volume_m3: volume,
            });
        }
    }
    // Shells that cross are found above; these overlap without crossing (a shared wall, or
    // one inside the other).
    if let Some(o) = super::shells::overlap(mesh) {
        return Err(MeshDefect::OverlappingShells {
            facet: o.facet,
            shells: [o.shell, o.other],
            count: o.shells,
        });
    }
    if volume <= 0.0 {
        return Err(MeshDefect::InsideOut { volume });
    }
    Ok(MeshSummary {
        facets: mesh.facets.len(),
        vertices: mesh.vertices.len(),
        volume,
        surface_area: mesh.surface_area(),
        crossings,
    })
}

fn bounding_box(mesh: &Mesh) -> ([f64; 3], [f64; 3]) {
    mesh.vertices
        .iter()
        .fold(([f64::MAX; 3], [f64::MIN; 3]), |(lo, hi), p| {
            (
                std::array::from_fn(|k| lo[k].min(p[k])),
                std::array::from_fn(|k| hi[k].max(p[k])),
            )
        })
}

fn degenerate(mesh: &Mesh) -> Result<(), MeshDefect> {
    let (lo, hi) = bounding_box(mesh);
    let diag2 = dot(sub(hi, lo), sub(hi, lo));
    for (f, ix) in mesh.facets.iter().enumerate() {
        let [a, b, c] = mesh.triangle(f);
        let area = 0.5 * norm(cross(sub(b, a), sub(c, a)));
        if ix[0] == ix[1] || ix[1] == ix[2] || ix[0] == ix[2] || area <= 1e-14 * diag2 {
            return Err(MeshDefect::Degenerate { facet: f + 1, area });
        }
    }
    Ok(())
}

fn edges(mesh: &Mesh) -> Result<(), MeshDefect> {
    // Directed edges per undirected edge: (facets running a->b, facets running b->a).
    let mut map: HashMap<(u32, u32), (Vec<u32>, Vec<u32>)> =
        HashMap::with_capacity(3 * mesh.facets.len() / 2 + 1);
    for (f, t) in mesh.facets.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let e = map.entry((a.min(b), a.max(b))).or_default();
            if a < b {
                e.0.push(f as u32);
            } else {
                e.1.push(f as u32);
            }
        }
    }
    let mut open: Option<(usize, [[f64; 3]; 2])> = None;
    let mut crowded: Option<(usize, usize)> = None;
    let mut against = vec![0usize; mesh.facets.len()];
    for (&(a, b), (fw, bw)) in &map {
        let n = fw.len() + bw.len();
        let first = fw.iter().chain(bw).copied().min().unwrap_or(0) as usize;
        if n == 1 {
            let edge = [mesh.vertices[a as usize], mesh.vertices[b as usize]];
            if open.is_none_or(|(f, _)| first < f) {
                open = Some((first, edge));
            }
        } else if n > 2 {
            if crowded.is_none_or(|(f, _)| first < f) {
                crowded = Some((first, n));
            }
        } else if fw.len() != 1 {
            for &f in fw.iter().chain(bw) {
                against[f as usize] += 1;
            }
        }
    }
    if let Some((f, edge)) = open {
        return Err(MeshDefect::Open { facet: f + 1, edge });
    }
    if let Some((f, count)) = crowded {
        return Err(MeshDefect::NonManifold {
            facet: f + 1,
            count,
        });
    }
    // A flipped facet disagrees on all its edges, each neighbour on one: name the worst.
    if let Some((f, &n)) = against
        .iter()
        .enumerate()
        .filter(|(_, &n)| n > 0)
        .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(&a.0)))
    {
        return Err(MeshDefect::Flipped {
            facet: f + 1,
            edges: n,
        });
    }
    Ok(())
}

/// Does the open segment `p + t (q - p)`, 0 < t < 1, pass through the interior of
/// triangle `t`? (Moller-Trumbore; touching at an edge or a corner does not count.)
fn segment_crosses(p: [f64; 3], q: [f64; 3], t: &[[f64; 3]; 3]) -> bool {
    const EPS: f64 = 1e-9;
    let d = sub(q, p);
    let (e1, e2) = (sub(t[1], t[0]), sub(t[2], t[0]));
    let pv = cross(d, e2);
    let det = dot(e1, pv);
    if det.abs() <= 1e-12 * norm(e1) * norm(e2) * norm(d) {
        return false; // parallel (coplanar overlaps are not detected)
    }
    let inv = 1.0 / det;
    let s = sub(p, t[0]);
    let u = dot(s, pv) * inv;
    if u <= EPS || u >= 1.0 - EPS {
        return false;
    }
    let qv = cross(s, e1);
    let v = dot(d, qv) * inv;
    if v <= EPS || u + v >= 1.0 - EPS {
        return false;
    }
    let w = dot(e2, qv) * inv;
    w > EPS && w < 1.0 - EPS
}

fn triangles_cross(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> bool {
    // Two non-coplanar triangles meet along a segment whose ends lie on their edges, so they
    // cross exactly when an edge of one passes through the other.
    (0..3).any(|k| segment_crosses(a[k], a[(k + 1) % 3], b))
        || (0..3).any(|k| segment_crosses(b[k], b[(k + 1) % 3], a))
}

/// The facets whose cell boxes (`boxes`, inclusive integer cell ranges) touch each cell.
fn cell_members(boxes: &[([i64; 3], [i64; 3])]) -> HashMap<[i64; 3], Vec<u32>> {
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    for (f, (a, b)) in boxes.iter().enumerate() {
        for i in a[0]..=b[0] {
            for j in a[1]..=b[1] {
                for k in a[2]..=b[2] {
                    grid.entry([i, j, k]).or_default().push(f as u32);
                }
            }
        }
    }
    grid
}

/// The bound on the effect of two crossing facets on the enclosed volume, m^3: the
/// smaller of (area of one) x (largest distance of its corners from the other's plane).
fn crossing_bound(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> f64 {
    let one = |p: &[[f64; 3]; 3], q: &[[f64; 3]; 3]| {
        let n = cross(sub(q[1], q[0]), sub(q[2], q[0]));
        let len = norm(n);
        let area = 0.5 * norm(cross(sub(p[1], p[0]), sub(p[2], p[0])));
        let h = p
            .iter()
            .map(|v| (dot(sub(*v, q[0]), n) / len).abs())
            .fold(0.0, f64::max);
        area * h
    };
    one(a, b).min(one(b, a))
}

/// Pairs of facets in the same cell of a uniform grid (cell about twice the mean facet
/// size), each pair tested once, in the cell where their boxes' overlap begins: every
/// crossing pair (0-based, lower first), sorted.
fn self_intersection(mesh: &Mesh) -> Vec<(usize, usize)> {
    let nf = mesh.facets.len();
    let (lo, _) = bounding_box(mesh);
    let extent: Vec<([f64; 3], [f64; 3])> = (0..nf)
        .map(|f| {
            let t = mesh.triangle(f);
            (
                std::array::from_fn(|k| t.iter().map(|p| p[k]).fold(f64::MAX, f64::min)),
                std::array::from_fn(|k| t.iter().map(|p| p[k]).fold(f64::MIN, f64::max)),
            )
        })
        .collect();
    let cells = |cell: f64| -> Vec<([i64; 3], [i64; 3])> {
        // Clamped so that spans and products of spans stay exact in i64 and f64.
        let c = |v: f64, k: usize| ((v - lo[k]) / cell).floor().clamp(-1e15, 1e15) as i64;
        extent
            .iter()
            .map(|(a, b)| {
                (
                    std::array::from_fn(|k| c(a[k], k)),
                    std::array::from_fn(|k| c(b[k], k)),
                )
            })
            .collect()
    };
    // Cells about twice the mean facet size, coarser while a few big facets would fill the
    // grid with more than 16 entries per facet.
    let mut cell = 2.0 * (mesh.surface_area() / nf as f64).sqrt();
    let mut boxes = cells(cell);
    let entries = |b: &[([i64; 3], [i64; 3])]| -> f64 {
        b.iter()
            .map(|(a, b)| {
                (0..3)
                    .map(|k| b[k] as f64 - a[k] as f64 + 1.0)
                    .product::<f64>()
            })
            .sum()
    };
    while entries(&boxes) > 16.0 * nf as f64 + 1024.0 {
        cell *= 2.0;
        boxes = cells(cell);
    }
    let grid = cell_members(&boxes);
    let mut found: Vec<(usize, usize)> = Vec::new();
    for (c, members) in &grid {
        for (x, &fi) in members.iter().enumerate() {
            for &fj in &members[x + 1..] {
                let (i, j) = (fi as usize, fj as usize);
                let (bi, bj) = (&boxes[i], &boxes[j]);
                let start: [i64; 3] = std::array::from_fn(|k| bi.0[k].max(bj.0[k]));
                if start != *c || (0..3).any(|k| bi.1[k] < bj.0[k] || bj.1[k] < bi.0[k]) {
                    continue;
                }
                let (ti, tj) = (mesh.facets[i], mesh.facets[j]);
                if ti.iter().any(|v| tj.contains(v)) {
                    continue; // neighbours meet at a shared corner or edge
                }
                if triangles_cross(&mesh.triangle(i), &mesh.triangle(j)) {
                    found.push((i.min(j), i.max(j)));
                }
            }
        }
    }
    found.sort_unstable();
    found
}
