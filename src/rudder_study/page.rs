//! The study's page (`rudder-study.md`), its CSVs (`candidates.csv`: every candidate's
//! nominal value and 5/50/95 % points per result; `draws.csv`: every flight of every draw)
//! and plots (each result against rudder area; the turning paths of the chosen and the
//! present rudder).

use super::fly::{Bench, Flight, Measure, Run};
use super::inputs::Options;
use super::verdict::Study;
use crate::error::Result;
use crate::report::rudder_plots::{AreaCurve, AreaPoint};
use crate::validate::draw::Perturbation;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// `candidates.csv`.
pub fn candidates_csv(study: &Study) -> String {
    let mut out = String::from(
        "name,area_m2,chord_m,span_m,aspect_ratio,x_m,y_m,z_m,stop_deg,rate_deg_s,stall_deg",
    );
    for q in Measure::ALL {
        let n = q.name();
        let _ = write!(out, ",{n},{n}_p05,{n}_p50,{n}_p95,{n}_undefined");
    }
    out.push_str(",stable,stable_share,probability,nominal_meets,chosen\n");
    for (i, v) in study.verdicts.iter().enumerate() {
        let d = &v.candidate.design;
        let _ = write!(
            out,
            "\"{}\",{},{},{},{},{},{},{},{},{},{}",
            v.candidate.name.replace('"', "'"),
            d.area_m2(),
            d.chord_m,
            d.span_m,
            d.lambda(),
            d.position_m[0],
            d.position_m[1],
            d.position_m[2],
            d.stop_deg,
            d.rate_deg_s,
            d.stall_deg
        );
        for q in Measure::ALL {
            let s = v.spread(q);
            let o = |x: Option<f64>| {
                x.filter(|v| v.is_finite())
                    .map_or(String::new(), |v| v.to_string())
            };
            let _ = write!(
                out,
                ",{},{},{},{},{}",
                o(v.nominal.get(q)),
                o(Some(s.p90[0])),
                o(Some(s.median)),
                o(Some(s.p90[1])),
                s.undefined
            );
        }
        let _ = writeln!(
            out,
            ",{},{},{},{},{}",
            v.nominal.stable.map_or(String::new(), |b| b.to_string()),
            v.stable_share,
            v.probability,
            v.nominal_fails.is_empty(),
            study.chosen == Some(i)
        );
    }
    out
}

/// `draws.csv`: every flight of every candidate and draw, with the draw's scaling.
pub fn draws_csv(study: &Study, seed: u64) -> String {
    let mut out = String::from("candidate,draw,formula,interaction");
    for q in Measure::ALL {
        let _ = write!(out, ",{}", q.name());
    }
    out.push_str(",stable,meets_all\n");
    for v in &study.verdicts {
        for (k, f) in v.draws.iter().enumerate() {
            let (_, s) = super::inputs::rudder_draw(seed, k);
            let _ = write!(
                out,
                "\"{}\",{k},{},{}",
                v.candidate.name.replace('"', "'"),
                s.formula.name(),
                s.interaction.name()
            );
            row_values(&mut out, f);
            let meets = super::verdict::fails(f, &study.criteria, study.length_m).is_empty();
            let _ = writeln!(out, ",{meets}");
        }
    }
    out
}

fn row_values(out: &mut String, f: &Flight) {
    for q in Measure::ALL {
        let _ = write!(
            out,
            ",{}",
            f.get(q).map_or(String::new(), |v| v.to_string())
        );
    }
    let _ = write!(
        out,
        ",{}",
        f.stable.map_or(String::new(), |b| b.to_string())
    );
}

/// The families of the candidates: those that share aspect ratio, position and stop, by
/// area.
fn families(study: &Study, q: Measure) -> Vec<AreaCurve> {
    let mut out: Vec<AreaCurve> = Vec::new();
    for v in &study.verdicts {
        let d = &v.candidate.design;
        let name = format!(
            "AR {:.2}, x {:+.2} m, stop {} deg",
            d.lambda(),
            d.position_m[0],
            d.stop_deg
        );
        let s = v.spread(q);
        let p = AreaPoint {
            area_cm2: d.area_m2() * 1e4,
            nominal: v.nominal.get(q).unwrap_or(f64::NAN),
            p90: s.p90,
        };
        match out.iter_mut().find(|c| c.name == name) {
            Some(c) => c.points.push(p),
            None => out.push(AreaCurve {
                name,
                points: vec![p],
            }),
        }
    }
    for c in &mut out {
        c.points.sort_by(|a, b| a.area_cm2.total_cmp(&b.area_cm2));
    }
    out
}

/// The criterion's limit of `q` (the overshoots' IMO rule at the present rudder's L/V).
fn limit_of(study: &Study, q: Measure) -> Option<f64> {
    let c = &study.criteria;
    let l_over_v = study
        .present
        .get(Measure::StraightSpeed)
        .map(|v| study.length_m / v);
    match q {
        Measure::TacticalDiameter => Some(c.tactical_diameter_l),
        Measure::Advance => Some(c.advance_l),
        Measure::InitialTurning => Some(c.initial_turning_l),
        Measure::FirstOvershoot => c
            .first_overshoot_deg
            .or(l_over_v.map(super::candidates::imo_first_overshoot_deg)),
        Measure::SecondOvershoot => c
            .second_overshoot_deg
            .or(l_over_v.map(super::candidates::imo_second_overshoot_deg)),
        Measure::StraightSpeed => c.min_straight_speed_mps,
        Measure::TurnHeel => Some(c.max_heel_deg),
        _ => None,
    }
}

/// The plots: each result against area, and the turning paths.
fn plots(bench: &Bench, p: &Perturbation, study: &Study, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for q in Measure::ALL {
        out.push(crate::report::rudder_plots::against_area(
            &format!("{} against rudder area ({} draws)", q.label(), study.draws),
            q.label(),
            &families(study, q),
            limit_of(study, q),
            &dir.join(format!("{}.png", q.name())),
        )?);
    }
    let nominal = super::inputs::draw(p, 0, None, &[]);
    let path_of = |c: Option<&hydrosim::rudder::RudderDesign>| -> Result<Vec<(f64, f64)>> {
        let (_, tr) = bench.trajectory(Run::Turn, c, &nominal)?;
        Ok(tr
            .rows
            .iter()
            .map(|r| (r.state.position_m[0], r.state.position_m[1]))
            .collect())
    };
    let mut sets = vec![(
        "present rudder (CFD sets)".to_string(),
        vec![path_of(None)?],
    )];
    if let Some(i) = study.chosen {
        let v = &study.verdicts[i];
        sets.push((
            format!("chosen: {}", v.candidate.name),
            vec![path_of(Some(&v.candidate.design))?],
        ));
    }
    out.push(crate::report::validation_plots::paths_figure(
        "turning circles at the stop angle",
        &sets,
        &dir.join("turning-paths.png"),
    )?);
    Ok(out)
}

/// Write the page, the CSVs and the plots into `o.output`.
pub fn write(bench: &Bench, p: &Perturbation, study: &Study, o: &Options) -> Result<()> {
    let dir = &o.output;
    crate::io::create_folder(dir)?;
    crate::io::write_atomic(
        &dir.join("candidates.csv"),
        candidates_csv(study).as_bytes(),
    )?;
    crate::io::write_atomic(&dir.join("draws.csv"), draws_csv(study, o.seed).as_bytes())?;
    let plots = plots(bench, p, study, dir)?;
    let page = super::page_text::markdown(bench, study, o, &plots);
    crate::io::write_atomic(&dir.join("rudder-study.md"), page.as_bytes())
}
