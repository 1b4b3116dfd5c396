//! A prediction across rudder sizes, checked against the generator: fit a realistic campaign
//! made with the present rudder (the MMG truth of `tests/rudder.rs`), predict with the study
//! the tactical diameter and the first overshoot of a rudder of 1.5 times the area at aspect
//! ratio 1.2, make a second campaign with that rudder, fit it and fly it on its own sets.
//!
//! How the generator's physics differs from the study's scaling:
//! - the generator's rudder lift slope is Helmbold's `2 pi a / (2 + sqrt(a^2 + 4))`
//!   (`DragModel`'s default): 0.879 per radian at the present 0.571, 1.740 at 1.2, so the
//!   true force ratio is 1.5 x 1.740 / 0.879 = 2.97; the study scales by Fujii's (2.58) or
//!   the lifting line's (2.49);
//! - the second campaign's sets hold its own rudder's section and cross-flow drag
//!   (`C_D` 0.01 and 1.17 in the generator; the study adds the change at 0.016 and 1.1);
//! - flown on its sets, the second rudder's lift at drift is the simulator's lifting line on
//!   its planform (2.26 per radian times 42 cm^2, no interaction); the study's is the fitted
//!   `C_Y` scaled (Fujii: 2.58 x 0.0028 x 1.25 x 0.879 = 0.0079 m^2 against 0.0095) times
//!   `gamma_R`.

use crate::root;
use hydrofit::rudder_study::candidates::Grid;
use hydrofit::rudder_study::fly::{Bench, Flight, Measure};
use hydrofit::rudder_study::{self, draw, CandidateSource, Input, Options};
use hydrofit::synth::{self, SynthOptions};
use hydrosim::analytic::DragModel;
use hydrosim::rudder::RudderDesign;
use std::path::{Path, PathBuf};

/// Synthesise, ingest and fit a realistic campaign of `model` into `dir`: the coefficient
/// file's path.
fn fitted(dir: &Path, seed: u64, model: DragModel) -> PathBuf {
    let batch = dir.join("batch");
    synth::write_batch(
        &batch,
        &SynthOptions {
            model: Some(model),
            ..SynthOptions::realistic(seed)
        },
    )
    .unwrap();
    let b = hydrofit::batch::load(&batch).unwrap();
    let file = hydrofit::fit::fit_batch(&b).unwrap().0;
    let path = dir.join("coefficients.json");
    std::fs::write(&path, serde_json::to_string(&file).unwrap()).unwrap();
    path
}

/// The example's surface scenario on the coefficient file `coefficients`, with `analytic`
/// appended (the rudder the simulator's lift at drift is given).
fn scenario(dir: &Path, coefficients: &Path, analytic: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("hydrosim/scenarios/surface-rudder0.toml"))
        .unwrap()
        .replace(
            "../../coefficients/example.json",
            &coefficients.display().to_string(),
        );
    crate::write(dir, "surface.toml", &format!("{text}\n{analytic}"))
}

/// Where `v` lies in the band `[lo, hi]`, in band units from its middle (0.5: at an edge).
fn in_band(v: f64, lo: f64, hi: f64) -> f64 {
    (v - 0.5 * (lo + hi)) / (hi - lo)
}

fn band(flights: &[Flight], q: Measure) -> [f64; 2] {
    let v: Vec<Option<f64>> = flights.iter().map(|f| f.get(q)).collect();
    hydrofit::validate::montecarlo::Spread::of(&v).p95
}

#[test]
fn a_rudder_of_one_and_a_half_times_the_area_flies_within_the_studys_band() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let truth = crate::rudder::mmg_truth();
    let file_a = fitted(&a, 4101, truth.clone());
    let scen_a = scenario(&a, &file_a, "");
    let (bench_a, p_a) = rudder_study::bench(&scen_a, None).unwrap();
    // The candidate: 1.5 times the area at aspect ratio 1.2, hung like the present rudder,
    // the stop at 10 degrees (the second campaign's sets reach 10 degrees).
    let area = 1.5 * bench_a.present_design.area_m2();
    let grid = Grid {
        areas_m2: vec![area],
        aspects: vec![1.2],
        positions_x_m: vec![-0.6],
        stops_deg: vec![10.0],
    };
    let list = grid.candidates(&bench_a.present_design).unwrap();
    let d: &RudderDesign = &list[0].design;
    let opts = |drawn: Vec<Input>| Options {
        coefficients: None,
        scenario: scen_a.clone(),
        candidates: CandidateSource::Grid(grid.clone()),
        output: PathBuf::new(),
        draws: 200,
        seed: 2026,
        threads: 2,
        drawn,
    };
    // The hull's model-form inputs (its body lift, its rotational damping) are the same in
    // the study and in the second campaign's flight: held at nominal for the check, and
    // reported with them drawn too.
    let known_hull: Vec<Input> = Input::ALL
        .into_iter()
        .filter(|i| *i != Input::HullModelForm)
        .collect();
    let checked = rudder_study::fly_all(&bench_a, &p_a, &list, &opts(known_hull));
    let every = rudder_study::fly_all(&bench_a, &p_a, &list, &opts(Input::ALL.to_vec()));
    // The second campaign: the generator with the candidate's planform, place and its own
    // lift slope at aspect ratio 1.2.
    let a_r = d.lambda();
    let model_b = DragModel {
        rudder_chord: d.chord_m,
        rudder_span: d.span_m,
        rudder_position: d.position_m,
        rudder_cl_delta: 2.0 * std::f64::consts::PI * a_r / (2.0 + (a_r * a_r + 4.0).sqrt()),
        ..truth
    };
    let file_b = fitted(&b, 4102, model_b);
    let analytic = format!(
        "[analytic]\nrudder_chord = {}\nrudder_span = {}\nrudder_position = [{}, {}, {}]\n",
        d.chord_m, d.span_m, d.position_m[0], d.position_m[1], d.position_m[2]
    );
    let scen_b = scenario(&b, &file_b, &analytic);
    let (bench_b, p_b): (Bench, _) = rudder_study::bench(&scen_b, None).unwrap();
    let flown = bench_b.fly(None, &draw(&p_b, 0, None, &[]));
    let mut report = Vec::new();
    let mut outside = Vec::new();
    for q in [Measure::TacticalDiameter, Measure::FirstOvershoot] {
        let v = flown.get(q).unwrap();
        let nominal = checked[0].0.get(q).unwrap();
        let [lo, hi] = band(&checked[0].1, q);
        let [elo, ehi] = band(&every[0].1, q);
        let (u, eu) = (in_band(v, lo, hi), in_band(v, elo, ehi));
        report.push(format!(
            "{}: flown {v:.3}, predicted {nominal:.3}, 95 % band [{lo:.3}, {hi:.3}] (at {u:+.2} of its width from the middle); with the hull's model form drawn too [{elo:.3}, {ehi:.3}] (at {eu:+.2})",
            q.name()
        ));
        if !(lo..=hi).contains(&v) {
            outside.push(q.name());
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(
        outside.is_empty(),
        "outside the study's 95 % band: {outside:?}\n{}",
        report.join("\n")
    );
}
