//! What drives each result's spread: the linearised share `g_k^2 var(xi_k)` of every input
//! (central finite differences about the nominal, `xi = +-1` for a normal input and `+-0.5`
//! for a uniform one) over the Monte Carlo's variance, summed per coefficient, and checked
//! against the rank correlation of that coefficient's linear part with the result over the
//! draws.
//!
//! Hundreds of inputs would cost hundreds of simulations each, so the Monte Carlo screens
//! them first: an input is differentiated when its rank correlation with some result is above
//! [`SCREEN`] in absolute value (a share of about 2 %; the noise of a rank correlation over
//! 200 draws is 0.07), and the model-form and numerical inputs always are. What the screen
//! leaves out is in the rest of each result's variance.

use super::draw::{Coefficient, Perturbation, Source};
use super::montecarlo::MonteCarlo;
use super::results::{Bench, Outcome, Quantity};

/// Rank correlation above which an input is differentiated.
pub const SCREEN: f64 = 0.15;
/// A coefficient carrying more than this share of a result's variance is flagged.
pub const DOMINANT: f64 = 0.5;

/// One coefficient's part in one result's spread.
#[derive(Debug, Clone, PartialEq)]
pub struct Share {
    /// The coefficient.
    pub coefficient: Coefficient,
    /// Linearised share of the Monte Carlo's variance.
    pub share: f64,
    /// Spearman rank correlation of its linear part with the result over the draws.
    pub rank_correlation: f64,
}

/// The shares of one result, largest first.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// The result.
    pub quantity: Quantity,
    /// Its shares.
    pub shares: Vec<Share>,
    /// The result's gradient along every differentiated input `(input index, d result / d
    /// xi)`.
    pub gradient: Vec<(usize, f64)>,
}

/// Average ranks (ties share their mean rank).
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        for &k in &idx[i..=j] {
            r[k] = 0.5 * (i + j) as f64;
        }
        i = j + 1;
    }
    r
}

/// Pearson correlation.
fn correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma).powi(2);
        sbb += (y - mb).powi(2);
    }
    if saa == 0.0 || sbb == 0.0 {
        0.0
    } else {
        sab / (saa * sbb).sqrt()
    }
}

/// Spearman rank correlation of `a` and `b`.
pub fn spearman(a: &[f64], b: &[f64]) -> f64 {
    correlation(&ranks(a), &ranks(b))
}

/// The draws where `q` is defined: their index and value.
fn defined(mc: &MonteCarlo, q: Quantity) -> Vec<(usize, f64)> {
    mc.outcomes
        .iter()
        .enumerate()
        .filter_map(|(d, o)| o.get(q).map(|v| (d, v)))
        .collect()
}

/// The inputs to differentiate: those the screen keeps and every model-form and numerical
/// input that was drawn.
fn screened(p: &Perturbation, mc: &MonteCarlo, quantities: &[Quantity]) -> Vec<usize> {
    (0..p.inputs().len())
        .filter(|&k| {
            let src = p.inputs()[k].coefficient.source();
            if !mc.settings.sources.contains(&src) {
                return false;
            }
            if src != Source::Fitted {
                return true;
            }
            quantities.iter().any(|&q| {
                let d = defined(mc, q);
                let xi: Vec<f64> = d.iter().map(|(i, _)| mc.xi[*i][k]).collect();
                let y: Vec<f64> = d.iter().map(|(_, v)| *v).collect();
                d.len() > 10 && spearman(&xi, &y).abs() > SCREEN
            })
        })
        .collect()
}

/// The sensitivities of `quantities` from the Monte Carlo `mc` of `p` on `bench`.
pub fn compute(
    bench: &Bench,
    p: &Perturbation,
    mc: &MonteCarlo,
    quantities: &[Quantity],
) -> Vec<Sensitivity> {
    let keep = screened(p, mc, quantities);
    let n = p.inputs().len();
    // Two runs per input: xi_k = +h and -h.
    let jobs: Vec<(usize, f64)> = keep
        .iter()
        .flat_map(|&k| {
            let h = step(p, k);
            [(k, h), (k, -h)]
        })
        .collect();
    let bar = crate::progress::Progress::new("sensitivity", jobs.len(), "runs");
    let outcomes: Vec<Outcome> = crate::session::map(&jobs, mc.settings.threads, |_, &(k, h)| {
        let mut xi = vec![0.0; n];
        xi[k] = h;
        let o = bench.outcome(&p.apply(&xi));
        bar.tick();
        o
    });
    bar.finish();
    quantities
        .iter()
        .map(|&q| {
            let gradient: Vec<(usize, f64)> = keep
                .iter()
                .enumerate()
                .filter_map(|(j, &k)| {
                    let (a, b) = (outcomes[2 * j].get(q)?, outcomes[2 * j + 1].get(q)?);
                    Some((k, (a - b) / (2.0 * step(p, k))))
                })
                .collect();
            Sensitivity {
                quantity: q,
                shares: shares(p, mc, q, &gradient),
                gradient,
            }
        })
        .collect()
}

/// The finite-difference step of input `k`: one standard deviation of a normal input, half
/// the half-range of a uniform one.
fn step(p: &Perturbation, k: usize) -> f64 {
    match p.inputs()[k].distribution {
        super::draw::Distribution::Normal => 1.0,
        super::draw::Distribution::Uniform => 0.5,
    }
}

/// The shares per coefficient, largest first.
fn shares(p: &Perturbation, mc: &MonteCarlo, q: Quantity, gradient: &[(usize, f64)]) -> Vec<Share> {
    let d = defined(mc, q);
    let y: Vec<f64> = d.iter().map(|(_, v)| *v).collect();
    let var = mc.spread(q).sd.powi(2);
    let mut groups: Vec<(Coefficient, Vec<(usize, f64)>)> = Vec::new();
    for &(k, g) in gradient {
        let c = p.inputs()[k].coefficient;
        match groups.iter_mut().find(|(gc, _)| *gc == c) {
            Some((_, v)) => v.push((k, g)),
            None => groups.push((c, vec![(k, g)])),
        }
    }
    let mut out: Vec<Share> = groups
        .into_iter()
        .map(|(coefficient, ks)| {
            let lin: f64 = ks
                .iter()
                .map(|&(k, g)| g * g * p.inputs()[k].distribution.variance())
                .sum();
            let part: Vec<f64> = d
                .iter()
                .map(|(i, _)| ks.iter().map(|&(k, g)| g * mc.xi[*i][k]).sum())
                .collect();
            Share {
                coefficient,
                share: if var > 0.0 { lin / var } else { 0.0 },
                rank_correlation: if d.len() > 2 {
                    spearman(&part, &y)
                } else {
                    f64::NAN
                },
            }
        })
        .collect();
    out.sort_by(|a, b| b.share.total_cmp(&a.share));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spearman_is_one_for_a_monotone_map_and_ranks_share_ties() {
        let a = [1.0, 2.0, 3.0, 4.0];
        let b = [1.0, 8.0, 27.0, 64.0];
        assert!((spearman(&a, &b) - 1.0).abs() < 1e-12);
        assert_eq!(ranks(&[3.0, 1.0, 3.0]), vec![1.5, 0.0, 1.5]);
        assert!((spearman(&a, &[4.0, 3.0, 2.0, 1.0]) + 1.0).abs() < 1e-12);
    }
}
