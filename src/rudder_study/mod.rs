//! `hydrofit rudder study`: candidate rudders flown through the standard manoeuvres with the
//! rudder model fitted from the batch scaled to each ([`hydrosim::rudder`]), a Monte Carlo
//! over the fitted covariance and the scaling's model form, the criteria
//! ([`candidates::Criteria`], IMO MSC.137(76) by default), and the smallest rudder that meets
//! them with the probability that it does.
//!
//! - `candidates`: the candidates file or grid and the criteria;
//! - `fly`: one candidate under one draw through the manoeuvres;
//! - `verdict`: each candidate's bands, pass probability, and the choice;
//! - `page`: the Markdown page and the CSVs; the plots are `report::rudder_plots`.
//!
//! Every candidate sees the same draws (draw `k` from stream `k` of the seed), so that the
//! differences between candidates are not Monte Carlo noise.

pub mod candidates;
pub mod fly;
pub mod inputs;
pub mod page;
pub mod page_text;
pub mod verdict;

use crate::error::{Error, Result};
use crate::validate::draw::Perturbation;
use candidates::{Candidate, Candidates};
use fly::{Bench, Flight};
use hydrosim::rudder::{PlanformDrag, PresentRudder, RudderDesign};
pub use inputs::{draw, rudder_draw, CandidateSource, Input, Options, DRIFT_FACTOR};
use std::path::Path;
pub use verdict::{Study, Verdict};

/// The bench of the study: the base scenario, its coefficient file (or `coefficients`), the
/// fitted rudder models and the present rudder.
pub fn bench(scenario: &Path, coefficients: Option<&Path>) -> Result<(Bench, Perturbation)> {
    let inputs = crate::simulate::read_inputs(scenario)?;
    if inputs.scenario.damping != hydrosim::scenario::DampingChoice::Cfd {
        return Err(Error::invalid(
            scenario,
            None,
            "expected damping = \"cfd\": a candidate rudder scales the coefficient file's fitted rudder model",
        ));
    }
    let file = match coefficients {
        Some(p) => crate::simulate::read_coefficients(p)?,
        None => inputs.coefficients.clone().ok_or_else(|| {
            Error::invalid(scenario, None, "expected a scenario with damping = \"cfd\" and its coefficient file (or --coefficients)".to_string())
        })?,
    };
    // The coefficient file's path, for errors about it.
    let named = match coefficients {
        Some(p) => p.to_path_buf(),
        None => scenario
            .parent()
            .unwrap_or(Path::new("."))
            .join(inputs.scenario.coefficients.as_deref().unwrap_or_default()),
    };
    let fits = file.rudder.clone();
    let Some(ahead) = fits
        .iter()
        .find(|f| f.direction == hydrosim::frame::Direction::Positive)
    else {
        return Err(Error::invalid(&named, None, "expected a coefficient file with a fitted rudder model ahead (`rudder`: surge runs at two or more rudder angles at one speed)".to_string()));
    };
    let s = &inputs.scenario;
    let position_m = s.analytic.rudder_position;
    let present = PresentRudder {
        geometry: ahead.geometry,
        position_m,
    };
    let present_design = RudderDesign {
        chord_m: ahead.geometry.chord_m,
        span_m: ahead.geometry.span_m,
        aspect_ratio: ahead.geometry.aspect_ratio,
        position_m,
        stop_deg: s.robot.rudder_limit_deg,
        rate_deg_s: s.robot.rudder_rate_deg_s,
        stall_deg: s.lift.rudder_stall_deg,
    };
    let (xa, xf) = s.robot.hull.extent();
    // A scenario without a table of its own gets one made from its hull whenever a model is
    // built: make it once here, for every flight.
    let table = match inputs.table.clone() {
        Some(t) => Some(t),
        None => match hydrosim::sim::Model::with_table(s, Some(file.clone()), None)
            .map_err(|e| Error::invalid(scenario, None, e.to_string()))?
            .restoring_model()
        {
            hydrosim::sim::Restoring::Table(t) => Some(t.clone()),
            _ => None,
        },
    };
    let bench = Bench {
        base: inputs.scenario.clone(),
        path: scenario.to_path_buf(),
        table,
        fits,
        present,
        present_design,
        drag: PlanformDrag::default(),
        length_m: xf - xa,
        rudder_sign: file.rudder_sign().sign,
    };
    let p = Perturbation::new(&file, 1.0);
    // A model that cannot be built (a file whose measured derivatives hold the rudder's lift
    // at drift) fails every flight: say so now, not as a page of undefined results.
    let present = bench.present_design.clone();
    let s = bench.scenario(fly::Run::Turn, &present);
    bench.model(&s, Some(&present), &draw(&p, 0, None, &[]))?;
    Ok((bench, p))
}

/// The candidates of `o`, with the present rudder's values for what they leave out.
pub fn candidates_of(o: &Options, present: &RudderDesign) -> Result<Candidates> {
    match &o.candidates {
        CandidateSource::File(p) => Candidates::read(p, present),
        CandidateSource::Grid(g) => Ok(Candidates {
            criteria: candidates::Criteria::default(),
            list: g
                .candidates(present)
                .map_err(|m| Error::invalid("the command line", None, m))?,
        }),
    }
}

/// Every candidate's nominal flight and its flights under the draws (candidates in order,
/// draws in order within each), on `threads` threads.
pub fn fly_all(
    bench: &Bench,
    p: &Perturbation,
    list: &[Candidate],
    o: &Options,
) -> Vec<(Flight, Vec<Flight>)> {
    let (draws, seed) = (o.draws, o.seed);
    let jobs: Vec<(usize, Option<usize>)> = (0..list.len())
        .flat_map(|c| std::iter::once((c, None)).chain((0..draws).map(move |k| (c, Some(k)))))
        .collect();
    let bar = crate::progress::Progress::new("rudder study", jobs.len(), "flights");
    let mut flights = crate::session::map(&jobs, o.threads, |_, &(c, k)| {
        let f = bench.fly(Some(&list[c]), &draw(p, seed, k, &o.drawn));
        bar.tick();
        f
    })
    .into_iter();
    bar.finish();
    list.iter()
        .map(|_| {
            let nominal = flights.next().expect("one nominal flight per candidate");
            (nominal, flights.by_ref().take(draws).collect())
        })
        .collect()
}

/// Run the study and write its page, CSVs and plots into `o.output`.
pub fn study(o: &Options) -> Result<Study> {
    let (bench, p) = bench(&o.scenario, o.coefficients.as_deref())?;
    let cands = candidates_of(o, &bench.present_design)?;
    let flown = fly_all(&bench, &p, &cands.list, o);
    let nominal = draw(&p, o.seed, None, &[]);
    let as_candidate = Candidate {
        name: "present".into(),
        design: bench.present_design.clone(),
    };
    let present = [
        bench.fly(None, &nominal),
        bench.fly(Some(&as_candidate), &nominal),
    ];
    let mut study = verdict::judge(&bench, cands, flown, present, o.draws);
    if let Some(i) = verdict::focus(&study) {
        let one = std::slice::from_ref(&study.verdicts[i].candidate);
        let per_input = Input::ALL
            .into_iter()
            .map(|input| {
                let alone = Options {
                    drawn: vec![input],
                    ..o.clone()
                };
                (input, fly_all(&bench, &p, one, &alone).remove(0).1)
            })
            .collect();
        study.narrowing = Some((i, verdict::narrowing(&study, per_input)));
    }
    page::write(&bench, &p, &study, o)?;
    Ok(study)
}
