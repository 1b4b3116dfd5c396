//! The Monte Carlo over the fitted covariance and the model-form ranges: seeded draws, shared
//! among threads without changing a result (draw `k` takes the random stream `k` of the seed,
//! [`crate::random::Rng::stream`]), stopped adaptively once the 2.5 and 97.5 % points of
//! every result move by less than `rel_tol` between the first half of the draws and all of
//! them.

use super::draw::{Perturbation, Source, Xi};
use super::results::{Bench, Outcome, Quantity};
use crate::random::Rng;

/// How the Monte Carlo runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Master seed.
    pub seed: u64,
    /// Draws before the first convergence check (at least 200 on the page).
    pub min_draws: usize,
    /// The most draws.
    pub max_draws: usize,
    /// Threads.
    pub threads: usize,
    /// The sources drawn (the others held at nominal).
    pub sources: Vec<Source>,
    /// The 2.5 and 97.5 % points may move by this fraction of their size between N/2 and N.
    pub rel_tol: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            seed: 2026,
            min_draws: 200,
            max_draws: 800,
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            sources: Source::ALL.to_vec(),
            rel_tol: 0.01,
        }
    }
}

/// Percentiles and spread of one result over the draws where it is defined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// Median.
    pub median: f64,
    /// 5 and 95 % points.
    pub p90: [f64; 2],
    /// 2.5 and 97.5 % points.
    pub p95: [f64; 2],
    /// Standard deviation.
    pub sd: f64,
    /// Fraction of the draws where it is undefined.
    pub undefined: f64,
    /// Draws where it is defined.
    pub n: usize,
}

/// The `p` quantile (0..1) of sorted values, linear between order statistics (type 7).
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * p;
    let (lo, w) = (h.floor() as usize, h - h.floor());
    let hi = (lo + 1).min(sorted.len() - 1);
    (1.0 - w) * sorted[lo] + w * sorted[hi]
}

impl Spread {
    /// The spread of `values` (None: undefined in that draw).
    pub fn of(values: &[Option<f64>]) -> Spread {
        let mut v: Vec<f64> = values.iter().flatten().copied().collect();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let mean = v.iter().sum::<f64>() / n.max(1) as f64;
        let var =
            v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n.saturating_sub(1).max(1) as f64;
        Spread {
            median: quantile(&v, 0.5),
            p90: [quantile(&v, 0.05), quantile(&v, 0.95)],
            p95: [quantile(&v, 0.025), quantile(&v, 0.975)],
            sd: if n > 1 { var.sqrt() } else { f64::NAN },
            undefined: 1.0 - n as f64 / values.len().max(1) as f64,
            n,
        }
    }
}

/// The draws and what they gave.
#[derive(Debug, Clone)]
pub struct MonteCarlo {
    /// The settings it ran with.
    pub settings: Settings,
    /// Each draw's inputs.
    pub xi: Vec<Xi>,
    /// Each draw's results.
    pub outcomes: Vec<Outcome>,
    /// Whether every result's 95 % points settled within `rel_tol` before `max_draws`.
    pub converged: bool,
}

impl MonteCarlo {
    /// The spread of `q` over the draws.
    pub fn spread(&self, q: Quantity) -> Spread {
        let v: Vec<Option<f64>> = self.outcomes.iter().map(|o| o.get(q)).collect();
        Spread::of(&v)
    }

    /// Draws with a run stopped by its step budget.
    pub fn over_budget(&self) -> usize {
        self.outcomes.iter().filter(|o| o.over_budget > 0).count()
    }

    /// Fraction of the draws whose straight-line criterion says unstable (of those where it
    /// was evaluated).
    pub fn unstable_fraction(&self) -> f64 {
        let v: Vec<bool> = self.outcomes.iter().filter_map(|o| o.unstable).collect();
        v.iter().filter(|u| **u).count() as f64 / v.len().max(1) as f64
    }
}

/// Draws `from..to` of `seed`, in order, on `threads` threads.
fn draws(
    bench: &Bench,
    p: &Perturbation,
    s: &Settings,
    from: usize,
    to: usize,
) -> Vec<(Xi, Outcome)> {
    let idx: Vec<usize> = (from..to).collect();
    let bar = crate::progress::Progress::new("monte carlo", to - from, "draws");
    let out = crate::session::map(&idx, s.threads, |_, &k| {
        let xi = p.sample(&mut Rng::stream(s.seed, k as u64), &s.sources);
        let o = bench.outcome(&p.apply(&xi));
        bar.tick();
        (xi, o)
    });
    bar.finish();
    out
}

/// Whether the 2.5 and 97.5 % points of every result moved by less than `rel_tol` of their
/// size (or of the median's, when that is larger) between the first half of the outcomes
/// and all of them.
fn settled(outcomes: &[Outcome], rel_tol: f64) -> bool {
    unsettled(outcomes, rel_tol).is_empty()
}

/// The results whose 2.5 or 97.5 % point moved by more than `rel_tol` (see [`settled`]).
pub fn unsettled(outcomes: &[Outcome], rel_tol: f64) -> Vec<Quantity> {
    let half = &outcomes[..outcomes.len() / 2];
    Quantity::ALL
        .into_iter()
        .filter(|&q| !{
            let all: Vec<Option<f64>> = outcomes.iter().map(|o| o.get(q)).collect();
            let first: Vec<Option<f64>> = half.iter().map(|o| o.get(q)).collect();
            let (a, b) = (Spread::of(&all), Spread::of(&first));
            if a.n < 20 {
                return true;
            }
            (0..2).all(|k| {
                let scale = a.p95[k].abs().max(a.median.abs());
                (a.p95[k] - b.p95[k]).abs() <= rel_tol * scale
            })
        })
        .collect()
}

/// Run the Monte Carlo: `min_draws` draws, doubled until the percentiles settle or
/// `max_draws` is reached.
pub fn run(bench: &Bench, p: &Perturbation, s: &Settings) -> MonteCarlo {
    let mut n = s.min_draws.max(2);
    let mut got: Vec<(Xi, Outcome)> = draws(bench, p, s, 0, n);
    let converged = loop {
        let outcomes: Vec<Outcome> = got.iter().map(|(_, o)| o.clone()).collect();
        if settled(&outcomes, s.rel_tol) {
            break true;
        }
        if n >= s.max_draws {
            break false;
        }
        let next = (2 * n).min(s.max_draws);
        got.extend(draws(bench, p, s, n, next));
        n = next;
    };
    let (xi, outcomes) = got.into_iter().unzip();
    MonteCarlo {
        settings: s.clone(),
        xi,
        outcomes,
        converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&v, 0.5), 3.0);
        assert_eq!(quantile(&v, 0.25), 2.0);
        assert!((quantile(&v, 0.1) - 1.4).abs() < 1e-12);
        let s = Spread::of(&[Some(1.0), None, Some(3.0), Some(2.0)]);
        assert_eq!((s.median, s.n), (2.0, 3));
        assert!((s.undefined - 0.25).abs() < 1e-12 && (s.sd - 1.0).abs() < 1e-12);
    }
}
