//! The correlation of two fits of one series through the points they share.

use hydrosim::coefficients::{CoefficientFile, FittedSet, PointRecord};

/// The correlations of `[L, Q]` between two fits and the points they share.
pub struct Shared {
    /// Correlation of the linear and of the quadratic estimates.
    pub correlation: [f64; 2],
    /// Shared points.
    pub shared: usize,
}

/// The points a series kept (the set's points less the series' dropped ones).
fn kept(s: &FittedSet, i: usize) -> Vec<&PointRecord> {
    let dropped = &s.stats[i].dropped;
    s.points
        .iter()
        .filter(|p| !dropped.iter().any(|d| d.nu == p.nu && d.value == p.tau[i]))
        .collect()
}

/// The variance of point `p`'s component `i` under file `f`'s noise model at the fitted
/// value (1 without a model: ordinary least squares).
fn variance(f: &CoefficientFile, s: &FittedSet, p: &PointRecord, i: usize) -> f64 {
    let c = hydrosim::frame::ForceComponent::ALL[i];
    f.noise_model.as_ref().map_or(1.0, |m| {
        let fitted = s.set.force(p.nu)[i];
        let u = m.uncertainty_factor(p.basis, c.kind()) * p.uncertainty[i];
        m.sigma(c, fitted).powi(2) + u * u
    })
}

/// `G = (X' W X)^-1 X' W` of a series, one column per kept point; `None` when `X' W X` is
/// singular.
fn gain(
    f: &CoefficientFile,
    s: &FittedSet,
    pts: &[&PointRecord],
    i: usize,
) -> Option<Vec<[f64; 2]>> {
    let rows: Vec<([f64; 2], f64)> = pts
        .iter()
        .map(|p| ([p.nu, p.nu * p.nu.abs()], 1.0 / variance(f, s, p, i)))
        .collect();
    let mut a = [[0.0; 2]; 2];
    for (x, w) in &rows {
        for r in 0..2 {
            for c in 0..2 {
                a[r][c] += w * x[r] * x[c];
            }
        }
    }
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if det.abs() <= 1e-12 * (a[0][0] * a[1][1]).abs() || det == 0.0 {
        return None;
    }
    let inv = [
        [a[1][1] / det, -a[0][1] / det],
        [-a[1][0] / det, a[0][0] / det],
    ];
    Some(
        rows.iter()
            .map(|(x, w)| {
                [
                    w * (inv[0][0] * x[0] + inv[0][1] * x[1]),
                    w * (inv[1][0] * x[0] + inv[1][1] * x[1]),
                ]
            })
            .collect(),
    )
}

/// The correlation of series `i` of set `x` (file `a`) and set `y` (file `b`).
pub fn correlation(
    a: &CoefficientFile,
    x: &FittedSet,
    b: &CoefficientFile,
    y: &FittedSet,
    i: usize,
) -> Shared {
    let (pa, pb) = (kept(x, i), kept(y, i));
    let pairs: Vec<(usize, usize)> = pa
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            pb.iter()
                .position(|q| q.run == p.run && q.nu == p.nu && q.tau == p.tau)
                .map(|l| (k, l))
        })
        .collect();
    let none = Shared {
        correlation: [0.0; 2],
        shared: pairs.len(),
    };
    if pairs.is_empty() {
        return none;
    }
    let (Some(ga), Some(gb)) = (gain(a, x, &pa, i), gain(b, y, &pb, i)) else {
        return none;
    };
    let var =
        |g: &[[f64; 2]], f: &CoefficientFile, s: &FittedSet, pts: &[&PointRecord], t: usize| {
            g.iter()
                .zip(pts)
                .map(|(gk, p)| gk[t] * gk[t] * variance(f, s, p, i))
                .sum::<f64>()
        };
    let correlation = [0, 1].map(|t| {
        let cov: f64 = pairs
            .iter()
            .map(|&(k, l)| ga[k][t] * gb[l][t] * variance(a, x, pa[k], i))
            .sum();
        let d = (var(&ga, a, x, &pa, t) * var(&gb, b, y, &pb, t)).sqrt();
        if d > 0.0 {
            (cov / d).clamp(-1.0, 1.0)
        } else {
            0.0
        }
    });
    Shared {
        correlation,
        shared: pairs.len(),
    }
}
