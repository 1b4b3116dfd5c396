//! Each candidate judged: the bands of its results over the draws, whether its nominal flight
//! meets every criterion, the probability that it does (the share of the draws that do), and
//! the choice: the smallest candidate whose nominal flight meets every criterion with at
//! least the required probability.

use super::candidates::{self, Candidate, Candidates, Criteria};
use super::fly::{Bench, Flight, Measure};
use crate::validate::montecarlo::Spread;

/// One candidate's results.
#[derive(Debug, Clone)]
pub struct Verdict {
    /// The candidate.
    pub candidate: Candidate,
    /// Its nominal flight (the fit itself, Fujii's formula, the interaction kept).
    pub nominal: Flight,
    /// Its flights under the draws.
    pub draws: Vec<Flight>,
    /// The criteria its nominal flight fails (empty: it meets them all).
    pub nominal_fails: Vec<String>,
    /// Share of the draws that meet every criterion.
    pub probability: f64,
    /// Share of the draws whose straight running is stable.
    pub stable_share: f64,
}

impl Verdict {
    /// The spread of `q` over the draws.
    pub fn spread(&self, q: Measure) -> Spread {
        let v: Vec<Option<f64>> = self.draws.iter().map(|f| f.get(q)).collect();
        Spread::of(&v)
    }
}

/// What one group of inputs alone does to a candidate: drawn with the others at nominal.
#[derive(Debug, Clone)]
pub struct Narrowing {
    /// The group.
    pub input: super::inputs::Input,
    /// The tactical diameter's spread with only it drawn, L.
    pub tactical_diameter: Spread,
    /// The share of those draws meeting every criterion.
    pub probability: f64,
}

/// A study's findings.
#[derive(Debug, Clone)]
pub struct Study {
    /// What the rudders must achieve.
    pub criteria: Criteria,
    /// One per candidate, in the candidates' order.
    pub verdicts: Vec<Verdict>,
    /// The index in `verdicts` of the chosen rudder (None: no candidate qualifies).
    pub chosen: Option<usize>,
    /// The present rudder flown with the coefficient file's own rudder sets.
    pub present: Flight,
    /// The criteria the present rudder fails.
    pub present_fails: Vec<String>,
    /// The present rudder flown as a candidate (the fitted model, nominal scaling): how far
    /// the study's own flight of it is from the sets'.
    pub present_as_candidate: Flight,
    /// The candidate the ranking of inputs is for (the chosen one, else the likeliest) and
    /// its inputs one at a time, widest tactical-diameter band first.
    pub narrowing: Option<(usize, Vec<Narrowing>)>,
    /// Draws per candidate.
    pub draws: usize,
    /// Hull length, m.
    pub length_m: f64,
}

/// The criteria flight `f` fails; an undefined result fails its criterion (a turn that never
/// reaches 180 degrees has no tactical diameter).
pub fn fails(f: &Flight, c: &Criteria, length_m: f64) -> Vec<String> {
    let mut out = Vec::new();
    let mut at_most = |q: Measure, limit: f64| {
        if limit.is_finite() && !f.get(q).is_some_and(|v| v <= limit) {
            out.push(format!("{} <= {limit:.3}", q.label()));
        }
    };
    at_most(Measure::TacticalDiameter, c.tactical_diameter_l);
    at_most(Measure::Advance, c.advance_l);
    at_most(Measure::InitialTurning, c.initial_turning_l);
    at_most(Measure::TurnHeel, c.max_heel_deg);
    let l_over_v = f.get(Measure::StraightSpeed).map(|v| length_m / v);
    let limit = |given: Option<f64>, imo: fn(f64) -> f64| {
        given.or(l_over_v.map(imo)).unwrap_or(f64::NEG_INFINITY)
    };
    at_most(
        Measure::FirstOvershoot,
        limit(c.first_overshoot_deg, candidates::imo_first_overshoot_deg),
    );
    at_most(
        Measure::SecondOvershoot,
        limit(c.second_overshoot_deg, candidates::imo_second_overshoot_deg),
    );
    if c.straight_line_stable && f.stable != Some(true) {
        out.push("straight-line stable".into());
    }
    if let Some(v) = c.min_straight_speed_mps.filter(|v| v.is_finite()) {
        if !f.get(Measure::StraightSpeed).is_some_and(|s| s >= v) {
            out.push(format!("{} >= {v:.3}", Measure::StraightSpeed.label()));
        }
    }
    out
}

/// The candidate the inputs are ranked for: the chosen one, else the likeliest (among
/// equals, the one whose nominal flight fails fewest criteria).
pub fn focus(study: &Study) -> Option<usize> {
    study.chosen.or_else(|| {
        (0..study.verdicts.len()).max_by(|&a, &b| {
            let (va, vb) = (&study.verdicts[a], &study.verdicts[b]);
            va.probability
                .total_cmp(&vb.probability)
                .then(vb.nominal_fails.len().cmp(&va.nominal_fails.len()))
                .then(b.cmp(&a))
        })
    })
}

/// The narrowing of each input from flights of one candidate with it alone drawn.
pub fn narrowing(
    study: &Study,
    per_input: Vec<(super::inputs::Input, Vec<Flight>)>,
) -> Vec<Narrowing> {
    let mut out: Vec<Narrowing> = per_input
        .into_iter()
        .map(|(input, flights)| {
            let v: Vec<Option<f64>> = flights
                .iter()
                .map(|f| f.get(Measure::TacticalDiameter))
                .collect();
            let n = flights.len().max(1) as f64;
            let ok = flights
                .iter()
                .filter(|f| fails(f, &study.criteria, study.length_m).is_empty())
                .count();
            Narrowing {
                input,
                tactical_diameter: Spread::of(&v),
                probability: ok as f64 / n,
            }
        })
        .collect();
    let width = |n: &Narrowing| {
        let w = n.tactical_diameter.p90[1] - n.tactical_diameter.p90[0];
        if w.is_finite() {
            w
        } else {
            f64::INFINITY
        }
    };
    out.sort_by(|a, b| width(b).total_cmp(&width(a)));
    out
}

/// Judge every candidate and choose: among those whose nominal flight meets every criterion
/// with at least the required probability, the smallest area (then the smaller stop angle,
/// then the first listed).
pub fn judge(
    bench: &Bench,
    cands: Candidates,
    flown: Vec<(Flight, Vec<Flight>)>,
    present: [Flight; 2],
    draws: usize,
) -> Study {
    let [present, present_as_candidate] = present;
    let l = bench.length_m;
    let crit = cands.criteria;
    let verdicts: Vec<Verdict> = cands
        .list
        .into_iter()
        .zip(flown)
        .map(|(candidate, (nominal, draws))| {
            let n = draws.len().max(1) as f64;
            let probability = draws
                .iter()
                .filter(|f| fails(f, &crit, l).is_empty())
                .count() as f64
                / n;
            let stable_share = draws.iter().filter(|f| f.stable == Some(true)).count() as f64 / n;
            Verdict {
                nominal_fails: fails(&nominal, &crit, l),
                candidate,
                nominal,
                draws,
                probability,
                stable_share,
            }
        })
        .collect();
    let chosen = (0..verdicts.len())
        .filter(|&i| {
            let v = &verdicts[i];
            v.nominal_fails.is_empty() && v.probability >= crit.required_probability
        })
        .min_by(|&a, &b| {
            let (da, db) = (&verdicts[a].candidate.design, &verdicts[b].candidate.design);
            da.area_m2()
                .total_cmp(&db.area_m2())
                .then(da.stop_deg.total_cmp(&db.stop_deg))
                .then(a.cmp(&b))
        });
    Study {
        present_fails: fails(&present, &crit, l),
        criteria: crit,
        verdicts,
        chosen,
        present,
        present_as_candidate,
        narrowing: None,
        draws,
        length_m: l,
    }
}
