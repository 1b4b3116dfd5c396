//! Level changes ("steps") in a history: where a run's forces jump to another level and stay
//! there, as a switch from first- to second-order discretisation, a new relaxation factor or
//! turbulence model, or a restart from another solution makes them. A run is judged on the
//! segment after its last step ([`super::window_stats_by`] takes its start).
//!
//! The search looks at every component of a file together. At each candidate sample `k` a
//! local model with one common slope and a jump at `k` is fitted to the `w` samples before
//! and the `w'` after (`w' = min(w, n - k)`, at least [`MIN_POST`]): the jump `J` is the
//! change of level at `k` that the slope does not explain, so a ramp (a drift) or a smooth
//! decay (a start-up transient) has none, and a step has its full size. Each component's `J`
//! is scaled by its own null spread, `1.4826 MAD` of `J` (or its 60 % point where larger) over the history with the same
//! windows (robust to the steps themselves, and with an oscillation's or a correlated noise's
//! spread in it, which a white-noise estimate would miss; measured again for each shorter
//! window near the end). The statistic is the sum over components of the squared part of each scaled
//! jump beyond the local slope's change across the window (an abrupt change, not a
//! steep part of a smooth curve): a step when it exceeds the chi-square point of the
//! components at 0.1 % family-wise (Bonferroni over the `n / w` independent windows), and
//! some component's jump is at least its `min_size`. Long histories are searched on block
//! means (at most [`MAX_BLOCKS`] blocks) and the step placed to the sample within its block
//! by the split that best fits two levels. Steps closer than `w` to each other are one.

use crate::stats::chi2_upper_p;

/// The most blocks a history is searched on: longer histories are averaged in blocks.
pub const MAX_BLOCKS: usize = 4096;
/// The fewest samples (blocks) after a candidate step: a step nearer the end is not seen.
pub const MIN_POST: usize = 8;
/// The fewest samples a history needs for a search.
const MIN_SAMPLES: usize = 3 * MIN_POST;
/// Family-wise false-alarm probability of the search over one history.
const ALPHA: f64 = 1e-3;
/// The most candidates a short window's null spread is measured at.
const NULL_POSITIONS: usize = 256;

/// One level change in a history.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Index of the first sample at the new level.
    pub index: usize,
    /// Per component (in the order given), the change of level across the step, after less
    /// before, in the component's unit (N or N m).
    pub size: Vec<f64>,
}

/// The local two-level fit at one candidate: per component the jump and the slope's change
/// across the window.
struct Local {
    jump: Vec<f64>,
    slope_change: Vec<f64>,
    /// The white-noise variance factor of the jump, `var(J) / sigma^2`.
    q: f64,
}

/// Fit `a_L + b u` before `k` and `a_R + b u` from `k` (one slope `b`, `u` the sample index
/// less `k`) to each component over `[k - w, k + w')`.
fn local_fit(ys: &[Vec<f64>], k: usize, w: usize, w_post: usize) -> Local {
    let (l0, r1) = (k - w, k + w_post);
    let (nl, nr) = (w as f64, w_post as f64);
    // Means of u on each side (u = j - k), and the centred sums of squares of u.
    let ul = -(nl + 1.0) / 2.0;
    let ur = (nr - 1.0) / 2.0;
    let suu = (nl * nl - 1.0) * nl / 12.0 + (nr * nr - 1.0) * nr / 12.0;
    let mut jump = Vec::with_capacity(ys.len());
    let mut slope_change = Vec::with_capacity(ys.len());
    for y in ys {
        let (left, right) = (&y[l0..k], &y[k..r1]);
        let ml = left.iter().sum::<f64>() / nl;
        let mr = right.iter().sum::<f64>() / nr;
        let mut suy = 0.0;
        for (i, v) in left.iter().enumerate() {
            suy += ((i as f64 - w as f64) - ul) * (v - ml);
        }
        for (i, v) in right.iter().enumerate() {
            suy += (i as f64 - ur) * (v - mr);
        }
        let b = if suu > 0.0 { suy / suu } else { 0.0 };
        jump.push((mr - ml) - b * (ur - ul));
        slope_change.push(b * (nl + nr) / 2.0);
    }
    let q = 1.0 / nl + 1.0 / nr + (ur - ul) * (ur - ul) / suu.max(f64::MIN_POSITIVE);
    Local {
        jump,
        slope_change,
        q,
    }
}

/// The median of `v` (reordered).
fn median(v: &mut [f64]) -> f64 {
    let m = v.len() / 2;
    let (_, x, _) = v.select_nth_unstable_by(m, f64::total_cmp);
    *x
}

/// Block means of `y`: blocks of `b` samples aligned to the end (the first block may be
/// shorter and is dropped), and the index of the first sample of the first block.
fn blocks(y: &[f64], b: usize) -> (Vec<f64>, usize) {
    let off = y.len() % b;
    let means = y[off..]
        .chunks_exact(b)
        .map(|c| c.iter().sum::<f64>() / b as f64)
        .collect();
    (means, off)
}

/// The split in `[lo, hi)` (sample indices) that best fits one level before it and one
/// after over that range, summed over the components scaled by `scale`.
fn best_split(ys: &[&[f64]], scale: &[f64], lo: usize, hi: usize) -> usize {
    let mut best = (f64::INFINITY, lo + (hi - lo) / 2);
    let len = hi - lo;
    if len < 2 {
        return best.1;
    }
    // Per component: totals over the range, for the right side's sums.
    let tot: Vec<(f64, f64)> = ys
        .iter()
        .map(|y| {
            let s = &y[lo..hi];
            (s.iter().sum::<f64>(), s.iter().map(|v| v * v).sum::<f64>())
        })
        .collect();
    let mut left = vec![(0.0, 0.0); ys.len()];
    for p in lo + 1..hi {
        let (nl, nr) = ((p - lo) as f64, (hi - p) as f64);
        let mut cost = 0.0;
        for (c, y) in ys.iter().enumerate() {
            let v = y[p - 1];
            left[c].0 += v;
            left[c].1 += v * v;
            let (sl, ql) = left[c];
            let (sr, qr) = (tot[c].0 - sl, tot[c].1 - ql);
            let sse = (ql - sl * sl / nl) + (qr - sr * sr / nr);
            cost += sse / (scale[c] * scale[c]);
        }
        if cost < best.0 {
            best = (cost, p);
        }
    }
    best.1
}

/// The series searched: the histories themselves, or their block means of `b` samples when
/// they are longer than [`MAX_BLOCKS`]; with the index of the first sample of the first
/// block.
fn searched(ys: &[&[f64]], n: usize, b: usize) -> (Vec<Vec<f64>>, usize) {
    if b == 1 {
        return (ys.iter().map(|y| y[..n].to_vec()).collect(), 0);
    }
    let off = n % b;
    (ys.iter().map(|y| blocks(&y[..n], b).0).collect(), off)
}

/// Each component's null spread of the jump for windows of `w` before and `wp` after a
/// candidate: `1.4826 MAD` of the jumps at up to [`NULL_POSITIONS`] candidates spread over
/// the history with those windows (all of them for the full windows), at least the print
/// floor's white-noise spread (per sample `floor`, `sqrt(b)` smaller for a block mean).
/// Measured for each window length, not scaled from the full one: an oscillation's jump over
/// a short window is not white noise's.
fn null_spread(
    bm: &[Vec<f64>],
    fits: &[Local],
    w: usize,
    wp: usize,
    floor: &[f64],
    b: usize,
) -> Vec<f64> {
    let m = bm[0].len();
    let sampled: Vec<Local>;
    let at: &[Local] = if wp == w && m >= 2 * w {
        &fits[..m - 2 * w + 1]
    } else {
        let span = m + 1 - wp - w;
        // Golden-ratio positions: no period of the history aliases with them, as an even
        // stride would with an oscillation of two samples.
        let count = span.min(NULL_POSITIONS);
        sampled = (0..count)
            .map(|j| {
                let u = (j as f64 * 0.618_033_988_749_894_9).fract();
                let k = w + ((u * span as f64) as usize).min(span - 1);
                local_fit(bm, k, w, wp)
            })
            .collect();
        &sampled
    };
    let q = at[0].q;
    (0..floor.len())
        .map(|c| {
            let mut j: Vec<f64> = at.iter().map(|f| f.jump[c]).collect();
            let med = median(&mut j);
            let mut dev: Vec<f64> = j.iter().map(|v| (v - med).abs()).collect();
            dev.sort_unstable_by(f64::total_cmp);
            // 1.4826 MAD, or the 60 % point of |J - median| over its normal value (0.8416)
            // where more: MAD alone is 0 when more than half of the jumps take one value (an
            // oscillation of two samples over an odd window gives two values of J).
            let mad = 1.4826 * dev[dev.len() / 2];
            let q60 = dev[(dev.len() * 3 / 5).min(dev.len() - 1)] / 0.8416;
            mad.max(q60)
                .max(floor[c] * (q / b as f64).sqrt())
                .max(f64::MIN_POSITIVE)
        })
        .collect()
}

/// The statistic of one candidate: the squared jumps beyond the local slope's change, each
/// over its null spread `sigma`, summed over the components; 0 when no component's jump
/// reaches its `min_size`.
fn statistic(f: &Local, sigma: &[f64], min_size: &[f64]) -> f64 {
    let mut e = 0.0;
    let mut big = false;
    for c in 0..sigma.len() {
        let excess = f.jump[c].abs() - f.slope_change[c].abs();
        if excess > 0.0 {
            e += (excess / sigma[c]).powi(2);
            big |= f.jump[c].abs() >= min_size[c];
        }
    }
    if big {
        e
    } else {
        0.0
    }
}

/// The significant peaks of `stat` (candidate positions): the largest first, each
/// suppressing the candidates within `w` of it (a step's jump is seen from every candidate
/// whose window holds it); in order.
fn peaks(stat: &[f64], significant: impl Fn(f64) -> bool, w: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..stat.len()).filter(|&i| significant(stat[i])).collect();
    order.sort_by(|&a, &b| stat[b].total_cmp(&stat[a]));
    let mut out: Vec<usize> = Vec::new();
    for i in order {
        if out.iter().all(|&p| p.abs_diff(i) > w) {
            out.push(i);
        }
    }
    out.sort_unstable();
    out
}

/// The level changes of the components `ys` (one history each, all of the same length, on
/// the same samples), in order. `min_size` is per component the smallest change that counts
/// (N or N m), and `floor` the smallest null spread of a component's jump (its print
/// precision, so that a history printed with few digits is not all steps).
pub fn level_changes(ys: &[&[f64]], min_size: &[f64], floor: &[f64]) -> Vec<Step> {
    let n = ys.iter().map(|y| y.len()).min().unwrap_or(0);
    if ys.is_empty() || n < MIN_SAMPLES {
        return Vec::new();
    }
    let b = n.div_ceil(MAX_BLOCKS).max(1);
    let (bm, off) = searched(ys, n, b);
    let m = bm[0].len();
    let w = (m / 10).clamp(MIN_POST, 50);
    if m < w + MIN_POST + 1 {
        return Vec::new();
    }
    let fits: Vec<Local> = (w..=m - MIN_POST)
        .map(|k| local_fit(&bm, k, w, w.min(m - k)))
        .collect();
    // The null spreads per window length after the candidate (full, or shorter near the end).
    let spreads: Vec<Vec<f64>> = (MIN_POST..=w)
        .map(|wp| null_spread(&bm, &fits, w, wp, floor, b))
        .collect();
    let stat: Vec<f64> = fits
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let wp = w.min(m - (i + w));
            statistic(f, &spreads[wp - MIN_POST], min_size)
        })
        .collect();
    let sigma = &spreads[w - MIN_POST];
    let windows = (m as f64 / w as f64).max(1.0);
    let dof = ys.len() as f64;
    let significant = |e: f64| e > 0.0 && chi2_upper_p(e, dof) * windows < ALPHA;
    let q_full = fits[0].q;
    let scale: Vec<f64> = sigma
        .iter()
        .map(|s| s * (b as f64 / q_full).sqrt())
        .collect();
    peaks(&stat, significant, w)
        .into_iter()
        .map(|i| {
            // The candidate in samples, placed by the best two-level split around it.
            let centre = off + (i + w) * b;
            let reach = (2 * b).max(w.min(10));
            let lo = centre.saturating_sub(reach);
            let hi = (centre + reach).min(n);
            Step {
                index: best_split(ys, &scale, lo, hi),
                size: fits[i].jump.clone(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::uncertainty::normals;
    use super::*;

    fn flat(n: usize, level: f64, noise: f64, seed: u64) -> Vec<f64> {
        normals(seed, n)
            .into_iter()
            .map(|e| level + noise * e)
            .collect()
    }

    #[test]
    fn one_step_is_found_where_it_is_with_its_size() {
        let mut y = flat(501, 1.0, 0.002, 1);
        for v in &mut y[..400] {
            *v -= 0.5;
        }
        let s = level_changes(&[&y], &[1e-3], &[0.0]);
        assert_eq!(s.len(), 1, "{s:?}");
        assert_eq!(s[0].index, 400);
        assert!((s[0].size[0] - 0.5).abs() < 0.01, "{s:?}");
    }

    #[test]
    fn a_ramp_and_a_smooth_decay_are_not_steps() {
        let n = 800;
        let e = normals(2, n);
        let ramp: Vec<f64> = (0..n)
            .map(|k| 1.0 + 1e-4 * k as f64 + 1e-3 * e[k])
            .collect();
        let decay: Vec<f64> = (0..n)
            .map(|k| 1.0 + 0.8 * (-(k as f64) / 60.0).exp() + 1e-4 * e[k])
            .collect();
        for y in [&ramp, &decay] {
            let s = level_changes(&[y], &[1e-4], &[0.0]);
            assert!(s.is_empty(), "{s:?}");
        }
    }

    #[test]
    fn an_oscillation_about_a_steady_mean_is_not_a_step() {
        let n = 800;
        let e = normals(3, n);
        let y: Vec<f64> = (0..n)
            .map(|k| 3.0 + 0.04 * (k as f64 / 5.0).sin() + 1e-3 * e[k])
            .collect();
        assert!(level_changes(&[&y], &[1e-4], &[0.0]).is_empty());
    }

    #[test]
    fn a_long_history_is_searched_in_blocks_and_the_step_placed_to_the_sample() {
        let n = 1_000_000;
        let mut y = flat(n, 2.0, 1e-3, 4);
        for v in &mut y[..700_123] {
            *v += 0.02;
        }
        let s = level_changes(&[&y], &[1e-3], &[0.0]);
        assert_eq!(s.len(), 1, "{s:?}");
        assert!(s[0].index.abs_diff(700_123) <= 2, "{s:?}");
    }
}
