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

/// `G = (X' W X)^-1 X' W` of a series at velocities `nu` with point variances `var`, one
/// column per point; `None` when `X' W X` is singular.
fn gain(nu: &[f64], var: &[f64]) -> Option<Vec<[f64; 2]>> {
    let rows: Vec<([f64; 2], f64)> = nu
        .iter()
        .zip(var)
        .map(|(&v, &s2)| ([v, v * v.abs()], 1.0 / s2))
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

/// One fit of a series: its kept points, their variances and the fit's gain.
struct Fit<'a> {
    points: Vec<&'a PointRecord>,
    var: Vec<f64>,
    gain: Option<Vec<[f64; 2]>>,
}

impl<'a> Fit<'a> {
    fn of(f: &CoefficientFile, s: &'a FittedSet, i: usize) -> Self {
        let points = kept(s, i);
        let var: Vec<f64> = points.iter().map(|p| variance(f, s, p, i)).collect();
        let nu: Vec<f64> = points.iter().map(|p| p.nu).collect();
        let gain = gain(&nu, &var);
        Fit { points, var, gain }
    }

    /// The variance of estimate `t` (0: L, 1: Q) by the gain.
    fn variance_of(&self, g: &[[f64; 2]], t: usize) -> f64 {
        g.iter()
            .zip(&self.var)
            .map(|(gk, v)| gk[t] * gk[t] * v)
            .sum()
    }
}

/// The correlation of series `i` of set `x` (file `a`) and set `y` (file `b`).
pub fn correlation(
    a: &CoefficientFile,
    x: &FittedSet,
    b: &CoefficientFile,
    y: &FittedSet,
    i: usize,
) -> Shared {
    let (fa, fb) = (Fit::of(a, x, i), Fit::of(b, y, i));
    let pairs: Vec<(usize, usize)> = fa
        .points
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            fb.points
                .iter()
                .position(|q| q.run == p.run && q.nu == p.nu && q.tau == p.tau)
                .map(|l| (k, l))
        })
        .collect();
    let none = Shared {
        correlation: [0.0; 2],
        shared: pairs.len(),
    };
    let (Some(ga), Some(gb)) = (&fa.gain, &fb.gain) else {
        return none;
    };
    if pairs.is_empty() {
        return none;
    }
    let correlation = [0, 1].map(|t| {
        // A shared point's variance is the first file's.
        let cov: f64 = pairs
            .iter()
            .map(|&(k, l)| ga[k][t] * gb[l][t] * fa.var[k])
            .sum();
        let d = (fa.variance_of(ga, t) * fb.variance_of(gb, t)).sqrt();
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
