//! The sets a refit copies from the previous file as they were: a set whose points the new
//! batch did not change (same runs, values, uncertainties, bases and precisions, in the same
//! order) keeps the previous fit byte for byte, and a set borrowed from the other direction
//! is kept when its source is. The others (new sets, sets with new, repeated or replaced
//! points) are fitted again, weighted by the noise model estimated over the union.

use hydrosim::coefficients::{CoefficientFile, FittedSet, SetSource};

/// Whether two sets are the same set (rudder angle, axis, direction).
fn same_key(a: &FittedSet, b: &FittedSet) -> bool {
    a.set.rudder_deg == b.set.rudder_deg
        && a.set.axis == b.set.axis
        && a.set.direction == b.set.direction
}

/// A set in words.
fn name(s: &FittedSet) -> String {
    format!(
        "rudder {} deg, axis {}, direction {}",
        s.set.rudder_deg, s.set.axis, s.set.direction
    )
}

/// Copy into `file` every set of `prev` whose points are unchanged; returns them in words.
pub fn carry(prev: &CoefficientFile, file: &mut CoefficientFile) -> Vec<String> {
    let mut carried = vec![false; file.sets.len()];
    for (k, set) in file.sets.iter_mut().enumerate() {
        if set.source != SetSource::Cfd {
            continue;
        }
        let old = prev.sets.iter().find(|o| same_key(o, set));
        if let Some(o) = old.filter(|o| o.source == SetSource::Cfd && o.points == set.points) {
            *set = o.clone();
            carried[k] = true;
        }
    }
    // A borrowed set follows its source (the other direction of the same rudder and axis).
    for k in 0..file.sets.len() {
        if file.sets[k].source != SetSource::OtherDirection {
            continue;
        }
        let s = &file.sets[k];
        let source = file.sets.iter().position(|o| {
            o.set.rudder_deg == s.set.rudder_deg
                && o.set.axis == s.set.axis
                && o.set.direction != s.set.direction
        });
        let old = prev
            .sets
            .iter()
            .find(|o| same_key(o, s) && o.source == SetSource::OtherDirection);
        if let (Some(src), Some(o)) = (source, old) {
            if carried[src] {
                file.sets[k] = o.clone();
                carried[k] = true;
            }
        }
    }
    file.sets
        .iter()
        .zip(&carried)
        .filter(|(_, c)| **c)
        .map(|(s, _)| name(s))
        .collect()
}
