//! Where a realistic campaign puts its quirks: drifting and unsettled runs, outliers (on
//! true-zero terms and scaled values) and the column order of report files, drawn from a
//! second random stream so that the measurement noise stays that of the same seed.

use super::history::{History, LevelStep};
use super::options::{Realism, Rng, SynthOptions};

/// Where a realistic batch puts its quirks: per run (in manifest order) the history, an
/// outlier (component and how it is applied) and the column order of report files.
pub(super) struct RealismPlan {
    pub history: Vec<History>,
    pub outlier: Vec<Option<(usize, OutlierKind)>>,
    pub column_order: Vec<[usize; 6]>,
    /// Whether the run is written as a single-print force report.
    pub single_print: Vec<bool>,
    /// The run's level change, if it has one.
    pub step: Vec<Option<LevelStep>>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum OutlierKind {
    /// Added to a true-zero term, N or N m.
    Add(f64),
    /// The value scaled by this factor.
    Scale(f64),
}

/// `k` distinct indices out of `pool`, drawn by partial Fisher-Yates.
fn choose(rng: &mut Rng, pool: &mut Vec<usize>, k: usize) -> Vec<usize> {
    let mut out = Vec::new();
    for _ in 0..k.min(pool.len()) {
        let j = (rng.uniform() * pool.len() as f64) as usize % pool.len();
        out.push(pool.swap_remove(j));
    }
    out
}

/// Place the realistic batch's quirks. Outliers that scale a value (by 15 to 30 %) go only
/// where they stand at least 10 noise standard deviations out, `0.15 |tau| >= 10 sigma(tau)`
/// for the noise `opts` injects: a smaller deviation is not an outlier but noise.
pub(super) fn plan_realism(
    r: &Realism,
    opts: &SynthOptions,
    tau_model: &[[f64; 6]],
) -> RealismPlan {
    let n = tau_model.len();
    let mut rng = Rng(opts.seed ^ 0x005E_ED0F_C0FF_EE00);
    let mut pool: Vec<usize> = (0..n).collect();
    let mut history = vec![History::Settles; n];
    for i in choose(&mut rng, &mut pool, r.drifting) {
        history[i] = History::Drifts;
    }
    let mut settled_pool = pool.clone();
    for i in choose(&mut rng, &mut settled_pool, r.persistent) {
        history[i] = History::Persistent {
            amplitude: r.persistent_amplitude,
            period: 100.0 + 150.0 * rng.uniform(),
        };
    }
    let unsettled = (r.unsettled_fraction * n as f64).round() as usize;
    for i in choose(&mut rng, &mut settled_pool, unsettled) {
        history[i] = History::Unsettled {
            amplitude: r.unsettled_amplitude,
            period: 20.0 + 40.0 * rng.uniform(),
        };
    }
    let outlier = place_outliers(r, opts, tau_model, &pool, &mut rng);
    let column_order = (0..n)
        .map(|_| {
            let mut order = [0, 1, 2, 3, 4, 5];
            for k in (1..6).rev() {
                let j = (rng.uniform() * (k + 1) as f64) as usize % (k + 1);
                order.swap(k, j);
            }
            order
        })
        .collect();
    let single_print = (0..n)
        .map(|i| r.single_print_every > 0 && i % r.single_print_every == r.single_print_every - 1)
        .collect();
    // Drawn last, so that every other quirk of a seed is what it was without steps.
    let mut step = vec![None; n];
    let mut all: Vec<usize> = (0..n).collect();
    for i in choose(
        &mut rng,
        &mut all,
        (r.step_fraction * n as f64).round() as usize,
    ) {
        let size = 0.01 + 0.49 * rng.uniform();
        let at_fraction = 0.30 + 0.55 * rng.uniform();
        let factor = std::array::from_fn(|_| {
            let sign = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
            sign * (0.5 + 0.5 * rng.uniform())
        });
        let settle = if rng.uniform() < 0.5 {
            5.0 + 15.0 * rng.uniform()
        } else {
            0.0
        };
        step[i] = Some(LevelStep {
            at_fraction,
            size,
            factor,
            settle,
        });
    }
    RealismPlan {
        history,
        outlier,
        column_order,
        single_print,
        step,
    }
}

/// Outliers on the runs of `pool` (those that do not drift), one per run: true-zero terms
/// first, then values scaled where that stands 10 noise standard deviations out.
fn place_outliers(
    r: &Realism,
    opts: &SynthOptions,
    tau_model: &[[f64; 6]],
    pool: &[usize],
    rng: &mut Rng,
) -> Vec<Option<(usize, OutlierKind)>> {
    let smallest = |abs: f64| {
        let d = 0.15 - 10.0 * opts.noise_rel;
        if d > 0.0 {
            10.0 * abs / d
        } else {
            f64::INFINITY
        }
    };
    let min_scaled = [
        smallest(opts.noise_abs_force),
        smallest(opts.noise_abs_moment),
    ];
    let mut outlier = vec![None; tau_model.len()];
    let candidates = |keep: &dyn Fn(usize, usize) -> bool| -> Vec<(usize, usize)> {
        pool.iter()
            .flat_map(|&i| (0..6).map(move |c| (i, c)))
            .filter(|&(i, c)| keep(i, c))
            .collect()
    };
    let mut zero_pool = candidates(&|i, c| tau_model[i][c] == 0.0);
    let mut other_pool = candidates(&|i, c| tau_model[i][c].abs() >= min_scaled[c / 3].max(0.05));
    for (want, zero) in [(r.zero_term_outliers, true), (r.other_outliers, false)] {
        let list = if zero {
            &mut zero_pool
        } else {
            &mut other_pool
        };
        let mut placed = 0;
        while placed < want && !list.is_empty() {
            let j = (rng.uniform() * list.len() as f64) as usize % list.len();
            let (i, c) = list.swap_remove(j);
            if outlier[i].is_some() {
                continue;
            }
            let sign = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
            let kind = if zero {
                // A spurious force on a true-zero term is what a misalignment of the model
                // of a few tenths of a degree gives: 0.3 % of the run's force (moment)
                // scale, on top of the fixed size.
                let f_scale = tau_model[i][..3].iter().fold(0.0f64, |a, v| a.max(v.abs()));
                let m_scale = tau_model[i][3..]
                    .iter()
                    .fold(1.2 * f_scale, |a, v| a.max(v.abs()));
                let size = if c < 3 {
                    r.zero_outlier_size + 0.003 * f_scale
                } else {
                    0.5 * r.zero_outlier_size + 0.003 * m_scale
                };
                OutlierKind::Add(sign * size)
            } else {
                OutlierKind::Scale(1.0 + sign * (0.15 + 0.15 * rng.uniform()))
            };
            outlier[i] = Some((c, kind));
            placed += 1;
        }
    }
    outlier
}
