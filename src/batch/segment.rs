//! A run's last steady segment: the level changes of its histories (the components of each
//! file searched together, [`super::convergence::steps`]) and where the segment after the
//! last of them starts in each component's history. Force-report prints are too few to
//! search and are judged whole.

use super::config::BatchConfig;
use super::convergence::print_precision;
use super::convergence::steps::level_changes;
use super::histories::Histories;
use super::sample::{Segment, StepFound};
use hydrosim::frame::ForceComponent;

/// The smallest level change that counts, as a fraction of the convergence tolerance (of the
/// run's scale): a tenth, so that a step that could bias the value by a tenth of what the
/// tolerance allows is cut off, and one below it is left to the window's uncertainty.
const MIN_STEP_OF_TOLERANCE: f64 = 0.1;

/// The run's force and moment scales from the ends of its histories: the largest |mean| of
/// a component's last tenth, and for moments at least the force scale times the reference
/// length (as `judge` scales a run).
fn scales(h: &Histories, need: [bool; 6], cfg: &BatchConfig) -> [f64; 2] {
    let mut s = [0.0f64; 2];
    for (c, hist) in h.comps.iter().enumerate() {
        let Some(hist) = hist.as_ref().filter(|_| need[c]) else {
            continue;
        };
        let n = hist.y.len();
        let tail = &hist.y[n - n.div_ceil(10)..];
        let mean = tail.iter().sum::<f64>() / tail.len().max(1) as f64;
        let kind = ForceComponent::ALL[c].kind().index();
        s[kind] = s[kind].max(mean.abs());
    }
    s[0] = s[0].max(1e-12);
    s[1] = s[1].max(s[0] * cfg.convergence.reference_length_m);
    s
}

/// The last steady segment of the needed histories, and per CFD component the index of its
/// segment's first sample in its history (0 for a history without steps, and for prints).
pub(super) fn last_segment(
    h: &Histories,
    need: [bool; 6],
    cfg: &BatchConfig,
) -> (Segment, [usize; 6]) {
    let mut seg = Segment::default();
    let searched: Vec<usize> = (0..6)
        .filter(|&c| need[c] && h.comps[c].as_ref().is_some_and(|x| !x.prints))
        .collect();
    if searched.is_empty() {
        return (seg, [0; 6]);
    }
    let scale = scales(h, need, cfg);
    let scale_of = |c: usize| scale[ForceComponent::ALL[c].kind().index()];
    // The components of one file share their samples: each group is searched together.
    let mut done = [false; 6];
    for &c0 in &searched {
        if done[c0] {
            continue;
        }
        let Some(first) = h.comps[c0].as_ref() else {
            continue;
        };
        let group: Vec<usize> = searched
            .iter()
            .copied()
            .filter(|&c| {
                h.comps[c].as_ref().is_some_and(|x| {
                    std::sync::Arc::ptr_eq(&x.x, &first.x) && x.y.len() == first.y.len()
                })
            })
            .collect();
        for &c in &group {
            done[c] = true;
        }
        seg.flow_time |= first.flow_time;
        let ys: Vec<&[f64]> = group
            .iter()
            .filter_map(|&c| h.comps[c].as_ref().map(|x| x.y.as_slice()))
            .collect();
        let min_size: Vec<f64> = group
            .iter()
            .map(|&c| MIN_STEP_OF_TOLERANCE * cfg.convergence.tolerance * scale_of(c))
            .collect();
        let floor: Vec<f64> = ys.iter().map(|y| print_precision(y)).collect();
        for step in level_changes(&ys, &min_size, &floor) {
            let (k, rel) = step
                .size
                .iter()
                .enumerate()
                .map(|(k, d)| (k, d / scale_of(group[k])))
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
                .unwrap_or((0, 0.0));
            seg.steps.push(StepFound {
                at: first.x[step.index.min(first.x.len() - 1)],
                rel_size: rel,
                component: group[k],
            });
        }
    }
    seg.steps.sort_by(|a, b| a.at.total_cmp(&b.at));
    let mut starts = [0usize; 6];
    if let Some(last) = seg.steps.last() {
        seg.start = Some(last.at);
        for &c in &searched {
            if let Some(x) = h.comps[c].as_ref() {
                starts[c] = x.x.partition_point(|v| *v < last.at);
            }
        }
    }
    (seg, starts)
}
