//! STL meshes (ASCII and binary, as CAD tools export them): reading with each facet's place
//! in the file, writing, and the mesh of an axisymmetric hull. Their hydrostatics are in
//! [`super::mesh`].

use super::geometry::sub;
use crate::error::{Error, Result};
use hydrosim::frame::cross;
use hydrosim::hull::Hull;
use std::path::Path;

/// A triangle, vertices in m.
pub type Tri = [[f64; 3]; 3];

/// The facets of an STL file, with where each one is in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Facets {
    /// The triangles, vertices in m.
    pub tris: Vec<Tri>,
    /// For an ASCII file, the 1-based line where each facet starts; empty for binary.
    pub lines: Vec<usize>,
}

impl Facets {
    /// Where facet `f` (1-based) is: its line in an ASCII file, its byte offset in a binary.
    pub fn locate(&self, f: usize) -> String {
        match self.lines.get(f.wrapping_sub(1)) {
            Some(l) => format!("line {l}"),
            None => format!("bytes {} to {}", 84 + 50 * (f - 1), 84 + 50 * f),
        }
    }
    /// The line of facet `f` (1-based) in an ASCII file.
    pub fn line(&self, f: usize) -> Option<usize> {
        self.lines.get(f.wrapping_sub(1)).copied()
    }
}

/// Read an STL file: binary when its size is `84 + 50 n` for the facet count `n` in its
/// header, otherwise ASCII (`solid` ... `facet normal` ... `vertex x y z` ... `endsolid`).
pub fn read(path: &Path) -> Result<Vec<Tri>> {
    Ok(read_facets(path)?.tris)
}

/// Read an STL file (see [`read`]) with each facet's place in the file.
pub fn read_facets(path: &Path) -> Result<Facets> {
    let bytes = crate::error::read_bytes(path)?;
    parse(&bytes, path)
}

/// Parse STL bytes (see [`read`]).
pub fn parse(bytes: &[u8], path: &Path) -> Result<Facets> {
    if bytes.is_empty() {
        return Err(Error::new(path, None, crate::error::ErrorKind::Empty));
    }
    if let Some(tris) = parse_binary(bytes, path)? {
        return Ok(Facets {
            tris,
            lines: Vec::new(),
        });
    }
    // Not text (a NUL byte, or no 'solid' at the start) yet not the binary layout either: the
    // binary header's facet count disagrees with the file's length.
    let text = !bytes.contains(&0) && bytes.trim_ascii_start().starts_with(b"solid");
    if !text && bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        return Err(Error::format(
            path,
            None,
            format!(
                "a binary STL's header says {n} facets, which take 84 + 50 x {n} = {} bytes, but the file has {} bytes (truncated, or not an STL)",
                84 + 50 * n,
                bytes.len()
            ),
        ));
    }
    parse_ascii(bytes, path)
}

/// A binary STL: 80-byte header, facet count, 50 bytes per facet. `None` when the size does
/// not fit that layout (then the file is read as ASCII).
fn parse_binary(bytes: &[u8], path: &Path) -> Result<Option<Vec<Tri>>> {
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if n.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            let mut out = Vec::with_capacity(n);
            for k in 0..n {
                let base = 84 + 50 * k + 12;
                let mut t = [[0.0; 3]; 3];
                for (v, vert) in t.iter_mut().enumerate() {
                    for (c, val) in vert.iter_mut().enumerate() {
                        let o = base + 12 * v + 4 * c;
                        let f = f32::from_le_bytes([
                            bytes[o],
                            bytes[o + 1],
                            bytes[o + 2],
                            bytes[o + 3],
                        ]);
                        if !f.is_finite() {
                            return Err(Error::format(
                                path,
                                None,
                                format!("facet {}: vertex coordinate is not finite", k + 1),
                            ));
                        }
                        *val = f as f64;
                    }
                }
                out.push(t);
            }
            return Ok(Some(out));
        }
    }
    Ok(None)
}

/// An ASCII STL: `solid`, facets of `outer loop` with three `vertex x y z`.
fn parse_ascii(bytes: &[u8], path: &Path) -> Result<Facets> {
    let text = crate::error::text_from_bytes(bytes, path)?;
    let mut out = Vec::new();
    let mut lines = Vec::new();
    let mut verts: Vec<[f64; 3]> = Vec::new();
    let mut saw_solid = false;
    let mut start = 0;
    for (i, line) in text.lines().enumerate() {
        let ln = i + 1;
        let mut tok = line.split_whitespace();
        match tok.next() {
            Some("solid") => saw_solid = true,
            Some("facet") => start = ln,
            Some("vertex") => {
                if verts.is_empty() && start == 0 {
                    start = ln;
                }
                let mut v = [0.0; 3];
                for c in &mut v {
                    let Some(t) = tok.next() else {
                        return Err(Error::format(path, Some(ln), "expected 'vertex x y z'"));
                    };
                    *c = crate::error::parse_f64(t, path, ln)?;
                }
                verts.push(v);
            }
            Some("endloop") => {
                if verts.len() != 3 {
                    return Err(Error::format(
                        path,
                        Some(ln),
                        format!("expected 3 vertices in a loop, found {}", verts.len()),
                    ));
                }
                out.push([verts[0], verts[1], verts[2]]);
                lines.push(start);
                start = 0;
                verts.clear();
            }
            Some("outer") | Some("endfacet") | Some("endsolid") | None => {}
            Some(other) => {
                return Err(Error::format(
                    path,
                    Some(ln),
                    format!(
                        "expected an ASCII STL keyword (solid, facet, vertex, ...), found '{}'",
                        other.chars().take(30).collect::<String>()
                    ),
                ))
            }
        }
    }
    if !saw_solid || out.is_empty() {
        return Err(Error::format(
            path,
            None,
            "not an STL file: no 'solid' with facets, and the size does not fit a binary STL",
        ));
    }
    Ok(Facets { tris: out, lines })
}

/// Write a binary STL (atomically).
pub fn write_binary(tris: &[Tri], path: &Path, header: &str) -> Result<()> {
    let mut b = Vec::with_capacity(84 + 50 * tris.len());
    let mut h = header.as_bytes().to_vec();
    h.resize(80, b' ');
    b.extend_from_slice(&h);
    b.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        let n = normal(t);
        for c in n {
            b.extend_from_slice(&(c as f32).to_le_bytes());
        }
        for v in t {
            for c in v {
                b.extend_from_slice(&(*c as f32).to_le_bytes());
            }
        }
        b.extend_from_slice(&[0, 0]);
    }
    crate::io::write_atomic(path, &b)
}

fn normal(t: &Tri) -> [f64; 3] {
    let n = cross(sub(t[1], t[0]), sub(t[2], t[0]));
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if l > 0.0 {
        n.map(|c| c / l)
    } else {
        [0.0; 3]
    }
}

/// A closed, outward-oriented triangulation of an axisymmetric hull: `n_around` facets around
/// the axis, `n_along` rings per curved piece (cones and cylinders need one), flat end caps.
pub fn mesh_hull(hull: &Hull, n_around: usize, n_along: usize) -> Vec<Tri> {
    let mut rings: Vec<(f64, f64)> = Vec::new();
    // A radius rounding leaves a hair above zero at a closed tip is zero: no sliver facets.
    let tip = 1e-6 * hull.bounding_radius();
    for p in &hull.pieces {
        let (x0, x1) = p.span();
        let n = if p.is_affine() { 1 } else { n_along.max(1) };
        for k in 0..=n {
            let x = x0 + (x1 - x0) * k as f64 / n as f64;
            let r = p.radius(x);
            let r = if r < tip { 0.0 } else { r };
            if rings
                .last()
                .is_none_or(|l| (l.0 - x).abs() > 1e-15 || (l.1 - r).abs() > 1e-15)
            {
                rings.push((x, r));
            }
        }
    }
    // Angle k = n_around is angle 0 again, bit for bit, so the mesh closes.
    let pt = |x: f64, r: f64, k: usize| {
        let a = 2.0 * std::f64::consts::PI * (k % n_around) as f64 / n_around as f64;
        [x, r * a.cos(), r * a.sin()]
    };
    let mut tris = Vec::new();
    for w in rings.windows(2) {
        let ((xa, ra), (xb, rb)) = (w[0], w[1]);
        for k in 0..n_around {
            let (a0, a1) = (pt(xa, ra, k), pt(xa, ra, k + 1));
            let (b0, b1) = (pt(xb, rb, k), pt(xb, rb, k + 1));
            // Outward normals: counter-clockwise seen from outside.
            if ra > 0.0 {
                tris.push([a0, a1, b0]);
            }
            if rb > 0.0 {
                tris.push([a1, b1, b0]);
            }
        }
    }
    let (first, last) = (rings[0], rings[rings.len() - 1]);
    for k in 0..n_around {
        if first.1 > 0.0 {
            tris.push([
                [first.0, 0.0, 0.0],
                pt(first.0, first.1, k + 1),
                pt(first.0, first.1, k),
            ]);
        }
        if last.1 > 0.0 {
            tris.push([
                [last.0, 0.0, 0.0],
                pt(last.0, last.1, k),
                pt(last.0, last.1, k + 1),
            ]);
        }
    }
    tris
}
