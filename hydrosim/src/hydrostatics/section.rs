//! The pieces of the section quadrature that the direct quadrature and the per-attitude
//! samples share: the Gauss-Legendre rule, the pose, the circular segment, the wet
//! integrals of a span and the bisection of a crossing.

use crate::hull::Piece;
use crate::numerics::regula_falsi;
use std::f64::consts::PI;
use std::sync::OnceLock;

pub(super) const GL_N: usize = 20;

/// A piece's radius with an offsets piece's PCHIP slopes computed once: the same numbers,
/// bit for bit, as [`Piece::radius`], which computes two slopes at every call.
#[derive(Clone, Copy)]
pub(super) struct Profile<'a> {
    /// The piece.
    pub(super) piece: &'a Piece,
    /// Its stations' slopes ([`slopes_of`]; empty for the other kinds).
    slopes: &'a [f64],
}

impl<'a> Profile<'a> {
    pub(super) fn new(piece: &'a Piece, slopes: &'a [f64]) -> Self {
        Profile { piece, slopes }
    }

    /// Radius at `x`, m (clamped to the piece), as [`Piece::radius`].
    pub(super) fn radius(&self, x: f64) -> f64 {
        match self.piece {
            Piece::Offsets { x: xs, r, .. } if self.slopes.len() == xs.len() => {
                crate::pchip::eval_with_slopes(xs, r, self.slopes, x).max(0.0)
            }
            p => p.radius(x),
        }
    }
}

/// The stations' PCHIP slopes of an offsets piece (empty for the other kinds).
pub(super) fn slopes_of(piece: &Piece) -> Vec<f64> {
    match piece {
        Piece::Offsets { x, r, .. } => crate::pchip::slopes(x, r),
        _ => Vec::new(),
    }
}

/// The 20-point Gauss-Legendre rule mapped to [0, 1].
pub(super) fn gauss_legendre() -> &'static [(f64, f64); GL_N] {
    static NODES: OnceLock<[(f64, f64); GL_N]> = OnceLock::new();
    NODES.get_or_init(|| {
        let rule = crate::quadrature::gauss_legendre(GL_N);
        std::array::from_fn(|i| (0.5 * (1.0 - rule[i].0), 0.5 * rule[i].1))
    })
}

/// Moments accumulated over x: `[V, int x A, int S_z]`.
#[derive(Default, Clone, Copy)]
pub(super) struct Acc {
    pub(super) v: f64,
    pub(super) mx: f64,
    pub(super) mz: f64,
}

pub(super) struct Pose {
    pub(super) s: f64,
    pub(super) ca: f64,
    pub(super) zsign: f64,
    pub(super) z0: f64,
}

impl Pose {
    pub(super) fn g(&self, x: f64) -> f64 {
        x * self.s - self.z0
    }
    /// +1 fully wet, -1 fully dry, 0 partly wet, for a section of radius r at x.
    pub(super) fn state(&self, x: f64, r: f64) -> i8 {
        let g = self.g(x);
        if g <= -r * self.ca {
            if g == 0.0 && self.ca == 0.0 {
                0
            } else {
                1
            }
        } else if g >= r * self.ca {
            -1
        } else {
            0
        }
    }
}

pub(super) fn segment(r: f64, h: f64) -> (f64, f64) {
    if h >= r {
        return (0.0, 0.0);
    }
    if h <= -r {
        return (PI * r * r, 0.0);
    }
    let q = (r * r - h * h).max(0.0);
    let sq = q.sqrt();
    let a = r * r * (h / r).clamp(-1.0, 1.0).acos() - h * sq;
    (a, 2.0 / 3.0 * q * sq)
}

/// The wet integrals `(int pi r^2 dx, int x pi r^2 dx)` of `piece` over `(a, b)` by the
/// 20-point rule (exact: a polynomial of degree <= 6 between stations).
pub(super) fn wet_integrals(piece: Profile, a: f64, b: f64) -> (f64, f64) {
    let mut acc = Acc::default();
    for &(t, w) in gauss_legendre().iter() {
        let x = a + (b - a) * t;
        let r = piece.radius(x);
        let da = PI * r * r * w * (b - a);
        acc.v += da;
        acc.mx += x * da;
    }
    (acc.v, acc.mx)
}

/// Samples per span of the crossing scan.
pub(super) const SCAN_N: usize = 48;

/// The crossings of `f` found by scanning its samples `sample(k) = (x_k, f(x_k))`,
/// `k = 0..=SCAN_N`: a sample at exactly 0 (inside the piece) or a sign change between two,
/// refined by bisection of `f`.
pub(super) fn scan(
    sample: impl Fn(usize) -> (f64, f64),
    f: impl Fn(f64) -> f64,
    inside: &dyn Fn(f64) -> bool,
    out: &mut Vec<f64>,
) {
    let (mut xa, mut fa) = sample(0);
    for k in 1..=SCAN_N {
        let (xb, fb) = sample(k);
        if fa == 0.0 && inside(xa) {
            out.push(xa);
        } else if fa * fb < 0.0 {
            out.push(regula_falsi(&f, (xa, xb), fa));
        }
        xa = xb;
        fa = fb;
    }
}
