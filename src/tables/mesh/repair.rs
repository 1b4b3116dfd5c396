//! What a CAD export needs before its checks: corners equal only to their last digits
//! welded within a tolerance relative to the mesh size, and the facets that leaves
//! degenerate (slivers whose corners merged) or repeated (duplicate facets; a facet and its
//! reverse, an internal double wall) dropped. Facet numbers stay the file's, 1-based.

use super::model::Mesh;
use crate::tables::stl::Tri;
use std::collections::HashMap;

/// The default weld tolerance, relative to the diagonal of the mesh's bounding box: 1e-7
/// (0.1 mm on a 1 km box, 0.2 um on the report's robot), far below any feature and above
/// the last digits of single-precision exports.
pub const WELD_RELATIVE: f64 = 1e-7;

/// What welding and the clean-up did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Repairs {
    /// The weld tolerance used, m.
    pub weld_tolerance_m: f64,
    /// Corners merged into a vertex at a distance within the tolerance (beyond the
    /// bit-identical ones).
    pub welded_vertices: usize,
    /// File facets (1-based) dropped as degenerate after welding (two corners merged).
    pub dropped_degenerate: Vec<usize>,
    /// File facets (1-based) dropped as repeats of another facet (or, with their reverse,
    /// as an internal double wall).
    pub dropped_duplicates: Vec<usize>,
}

/// Weld `tris` within `relative` times the bounding box's diagonal and drop what that
/// leaves degenerate or repeated: the mesh, the file facet (0-based) of each of its facets,
/// and what was done.
pub fn weld(tris: &[Tri], relative: f64) -> (Mesh, Vec<usize>, Repairs) {
    let (lo, hi) = tris
        .iter()
        .flatten()
        .fold(([f64::MAX; 3], [f64::MIN; 3]), |(lo, hi), p| {
            (
                std::array::from_fn(|k| lo[k].min(p[k])),
                std::array::from_fn(|k| hi[k].max(p[k])),
            )
        });
    let diag = (0..3).map(|k| (hi[k] - lo[k]).powi(2)).sum::<f64>().sqrt();
    let tol = if diag.is_finite() && diag > 0.0 {
        relative * diag
    } else {
        0.0
    };
    let mut repairs = Repairs {
        weld_tolerance_m: tol,
        ..Repairs::default()
    };
    let mut exact: HashMap<[u64; 3], u32> = HashMap::with_capacity(tris.len());
    let mut cells: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut vertices: Vec<[f64; 3]> = Vec::with_capacity(tris.len() / 2 + 2);
    let cell_of = |p: [f64; 3]| -> [i64; 3] {
        if tol > 0.0 {
            p.map(|c| (c / tol).floor().clamp(-1e15, 1e15) as i64)
        } else {
            [0; 3]
        }
    };
    let mut vertex = |p: [f64; 3], repairs: &mut Repairs| -> u32 {
        // +0.0 and -0.0 are the same corner.
        let key = p.map(|c| (c + 0.0).to_bits());
        if let Some(&i) = exact.get(&key) {
            return i;
        }
        let c = cell_of(p);
        if tol > 0.0 {
            for d in 0..27i64 {
                let n = [c[0] + d % 3 - 1, c[1] + (d / 3) % 3 - 1, c[2] + d / 9 - 1];
                for &i in cells.get(&n).into_iter().flatten() {
                    let q = vertices[i as usize];
                    if (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>() <= tol * tol {
                        repairs.welded_vertices += 1;
                        exact.insert(key, i);
                        return i;
                    }
                }
            }
        }
        vertices.push(p);
        let i = (vertices.len() - 1) as u32;
        exact.insert(key, i);
        cells.entry(c).or_default().push(i);
        i
    };
    let mut facets = Vec::with_capacity(tris.len());
    let mut origin = Vec::with_capacity(tris.len());
    for (f, t) in tris.iter().enumerate() {
        let ix = t.map(|p| vertex(p, &mut repairs));
        if ix[0] == ix[1] || ix[1] == ix[2] || ix[0] == ix[2] {
            repairs.dropped_degenerate.push(f + 1);
            continue;
        }
        facets.push(ix);
        origin.push(f);
    }
    let (facets, origin) = drop_repeats(facets, origin, &mut repairs);
    (Mesh { vertices, facets }, origin, repairs)
}

/// Drop facets that repeat another (same corners in the same cyclic order) and pairs of a
/// facet and its reverse.
fn drop_repeats(
    facets: Vec<[u32; 3]>,
    origin: Vec<usize>,
    repairs: &mut Repairs,
) -> (Vec<[u32; 3]>, Vec<usize>) {
    // The cyclic rotation starting at the smallest corner: the same for a repeat.
    let canon = |t: [u32; 3]| -> [u32; 3] {
        let k = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
        [t[k], t[(k + 1) % 3], t[(k + 2) % 3]]
    };
    let mut seen: HashMap<[u32; 3], usize> = HashMap::with_capacity(facets.len());
    let mut keep = vec![true; facets.len()];
    for (f, &t) in facets.iter().enumerate() {
        let c = canon(t);
        let reverse = canon([t[0], t[2], t[1]]);
        if seen.contains_key(&c) {
            keep[f] = false;
        } else if let Some(&g) = seen.get(&reverse) {
            if keep[g] {
                keep[g] = false;
                keep[f] = false;
            }
        } else {
            seen.insert(c, f);
        }
    }
    let mut out = (Vec::new(), Vec::new());
    for (f, (t, o)) in facets.into_iter().zip(origin).enumerate() {
        if keep[f] {
            out.0.push(t);
            out.1.push(o);
        } else {
            repairs.dropped_duplicates.push(o + 1);
        }
    }
    repairs.dropped_duplicates.sort_unstable();
    out
}
