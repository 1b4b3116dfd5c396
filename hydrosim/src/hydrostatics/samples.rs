//! The crossing samples of one attitude: where the waterline can touch the sections of a
//! curved piece depends on the pitch alone up to the depth `z0`, so a table that sweeps the
//! depths of one attitude samples each curved span (the 48 intervals that
//! `curved_crossings` scans) once. Per depth a span is skipped when `z0` lies outside the
//! range its samples give (no sign change possible), and scanned, with the same numbers as
//! the direct scan, when it does not: the results are bit for bit those of
//! [`super::submerged`].

use super::section::{scan, slopes_of, wet_integrals, Pose, Profile, SCAN_N as N};
use crate::hull::{Hull, Piece};

/// One curved span at one attitude: its sample abscissae and radii, and per sign of the
/// crossing condition the range of `x s -+ r |cos|` over the samples.
pub(super) struct Span {
    x: [f64; N + 1],
    r: [f64; N + 1],
    /// `(min, max)` of `x s - sg r |cos|` for `sg = +1, -1`.
    range: [(f64, f64); 2],
    /// Largest `|x s| + |r cos|` of the samples: the scale of their rounding.
    scale: f64,
}

/// An offsets piece's stations and each station interval's `(int pi r^2 dx, int x pi r^2 dx)`
/// and radius at its middle.
type StationIntegrals = (Vec<f64>, Vec<Whole>);

/// What a whole station interval of an offsets piece holds at every depth of an attitude:
/// its wet integrals `(int pi r^2 dx, int x pi r^2 dx)` and its radius at the middle (where
/// the quadrature decides whether it is wet, dry or cut), m.
#[derive(Debug, Clone, Copy)]
pub(super) struct Whole {
    pub(super) wet: (f64, f64),
    pub(super) r_mid: f64,
}

/// The crossing samples of every curved piece of a hull at pitch `theta`.
pub struct AttitudeSamples {
    /// Pitch, rad.
    pub theta: f64,
    pieces: Vec<Vec<Span>>,
    /// Per piece, an offsets piece's stations and each station interval's wet integrals
    /// `(int pi r^2 dx, int x pi r^2 dx)`.
    wet: Vec<Option<StationIntegrals>>,
    /// Beyond this depth of CO every section is wet, at minus it every one dry: `(largest
    /// |x|) |sin| + (largest r) |cos|`, m.
    pub(super) bound: f64,
    /// The buoyancy `[V, x_B, z_B]` of the wholly wet hull at this attitude (as the
    /// quadrature gives it at any depth beyond `bound`: nothing there depends on the depth).
    pub(super) full: Option<[f64; 3]>,
    /// Per piece, an offsets piece's PCHIP slopes at its stations (empty for the others).
    pub(super) slopes: Vec<Vec<f64>>,
}

/// The spans of `piece` that the crossing scan samples (none for an affine piece).
fn spans_of(piece: &Piece) -> Vec<(f64, f64)> {
    if piece.is_affine() {
        return Vec::new();
    }
    match piece {
        Piece::Offsets { x, .. } => x.windows(2).map(|w| (w[0], w[1])).collect(),
        _ => vec![piece.span()],
    }
}

impl AttitudeSamples {
    /// Sample every curved span of `hull` at pitch `theta` (rad), without the wholly wet
    /// buoyancy (`AttitudeSamples::new` adds it).
    pub(super) fn sampled(hull: &Hull, theta: f64) -> Self {
        let ca = theta.cos().abs();
        let s = theta.sin();
        let slopes: Vec<Vec<f64>> = hull.pieces.iter().map(slopes_of).collect();
        let pieces = hull
            .pieces
            .iter()
            .zip(&slopes)
            .map(|(piece, d)| {
                let prof = Profile::new(piece, d);
                spans_of(piece)
                    .into_iter()
                    .map(|(x0, x1)| {
                        // The abscissae exactly as the direct scan computes them.
                        let x: [f64; N + 1] = std::array::from_fn(|k| {
                            if k == 0 {
                                x0
                            } else {
                                x0 + (x1 - x0) * k as f64 / N as f64
                            }
                        });
                        let r = x.map(|x| prof.radius(x));
                        let range = [1.0, -1.0].map(|sg: f64| {
                            (0..=N)
                                .map(|k| x[k] * s - sg * r[k] * ca)
                                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), g| {
                                    (lo.min(g), hi.max(g))
                                })
                        });
                        let scale = (0..=N)
                            .map(|k| (x[k] * s).abs() + (r[k] * ca).abs())
                            .fold(0.0, f64::max);
                        Span { x, r, range, scale }
                    })
                    .collect()
            })
            .collect();
        let wet = hull
            .pieces
            .iter()
            .zip(&slopes)
            .map(|(piece, d)| match piece {
                Piece::Offsets { x, .. } => Some((
                    x.clone(),
                    x.windows(2)
                        .map(|w| {
                            let prof = Profile::new(piece, d);
                            Whole {
                                wet: wet_integrals(prof, w[0], w[1]),
                                r_mid: prof.radius(0.5 * (w[0] + w[1])),
                            }
                        })
                        .collect(),
                )),
                _ => None,
            })
            .collect();
        let (aft, fore) = hull.extent();
        let bound = aft.abs().max(fore.abs()) * s.abs() + hull.max_radius() * ca;
        AttitudeSamples {
            theta,
            pieces,
            wet,
            bound,
            full: None,
            slopes,
        }
    }

    /// The wet integrals of piece `k` over `(a, b)` when that is one whole station interval.
    pub(super) fn wet(&self, k: usize, a: f64, b: f64) -> Option<Whole> {
        let (x, w) = self.wet[k].as_ref()?;
        let i = x.partition_point(|&v| v < a);
        (x.get(i) == Some(&a) && x.get(i + 1) == Some(&b)).then(|| w[i])
    }

    /// The sampled spans of piece `k`.
    pub(super) fn spans(&self, k: usize) -> &[Span] {
        &self.pieces[k]
    }
}

/// The crossings on `span` at `pose`, as `curved_crossings` finds them.
pub(super) fn sampled_crossings(
    piece: Profile,
    pose: &Pose,
    span: &Span,
    inside: &dyn Fn(f64) -> bool,
    out: &mut Vec<f64>,
) {
    for (i, sg) in [1.0, -1.0].into_iter().enumerate() {
        // Every sample's f = g - sg r ca = (x s - sg r ca) - z0 to within a few ulps of
        // the scale: outside the range by more than that, f keeps one sign.
        let margin = 1e-12 * (1.0 + span.scale + pose.z0.abs());
        let (lo, hi) = span.range[i];
        if pose.z0 < lo - margin || pose.z0 > hi + margin {
            continue;
        }
        let f = |x: f64| pose.g(x) - sg * piece.radius(x) * pose.ca;
        let sample = |k: usize| (span.x[k], pose.g(span.x[k]) - sg * span.r[k] * pose.ca);
        scan(sample, f, inside, out);
    }
}
