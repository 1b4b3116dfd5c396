//! The words of the study's page: inputs, criteria, the present rudder, one row per
//! candidate, the choice, what a forward rudder does, and what the page does not do yet.

use super::fly::{Bench, Flight, Measure};
use super::inputs::Options;
use super::verdict::{Study, Verdict};
use hydrosim::frame::{Direction, ForceComponent};
use std::fmt::Write as _;
use std::path::PathBuf;

fn num(v: Option<f64>, digits: usize) -> String {
    v.filter(|v| v.is_finite())
        .map_or_else(|| "-".into(), |v| format!("{v:.digits$}"))
}

/// Digits a result is printed with.
fn digits(q: Measure) -> usize {
    match q {
        Measure::ResidualYawRate => 4,
        Measure::FirstOvershoot | Measure::SecondOvershoot => 1,
        _ => 2,
    }
}

/// `nominal [p5, p95]` of `q`.
fn cell(v: &Verdict, q: Measure) -> String {
    let s = v.spread(q);
    let d = digits(q);
    format!(
        "{} [{}, {}]",
        num(v.nominal.get(q), d),
        num(Some(s.p90[0]), d),
        num(Some(s.p90[1]), d)
    )
}

/// The results in the candidates' table.
const TABLE: [Measure; 8] = [
    Measure::TacticalDiameter,
    Measure::TurnHeel,
    Measure::Advance,
    Measure::InitialTurning,
    Measure::FirstOvershoot,
    Measure::SecondOvershoot,
    Measure::StraightSpeed,
    Measure::TurnSpeed,
];

fn flight_line(f: &Flight) -> String {
    TABLE
        .iter()
        .map(|&q| {
            let v = f.get(q).filter(|v| v.is_finite());
            format!(
                "{} {}",
                q.label(),
                v.map_or("not reached".into(), |v| format!("{v:.2}"))
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn inputs(out: &mut String, bench: &Bench, study: &Study, o: &Options) {
    let _ = writeln!(out, "# Choosing the rudder\n");
    let _ = writeln!(
        out,
        "Base scenario `{}`; hull length L = {:.3} m; {} candidates, each flown nominally and under the same {} Monte Carlo draws (seed {}).\n",
        o.scenario.display(),
        study.length_m,
        study.verdicts.len(),
        study.draws,
        o.seed
    );
    if let Some(f) = bench
        .fits
        .iter()
        .find(|f| f.direction == Direction::Positive)
    {
        let beta = |c: ForceComponent| f.term(c).map_or(f64::NAN, |t| t.coefficient);
        let _ = writeln!(
            out,
            "The rudder model fitted from the batch (ahead): C_Y = (1 + a_H) A_R f_alpha = {:.5} m^2, C_X = {:.5} m^2, lever C_N / C_Y = {:.3} m, on the planform {:.3} x {:.3} m (chord x span). The present rudder sits at x = {:.3} m, z = {:.3} m.\n",
            -beta(ForceComponent::Y) * bench.rudder_sign,
            -beta(ForceComponent::X),
            beta(ForceComponent::N) / beta(ForceComponent::Y),
            f.geometry.chord_m,
            f.geometry.span_m,
            bench.present.position_m[0],
            bench.present.position_m[2]
        );
    }
    let _ = writeln!(out, "How a candidate is flown: the file's sets at rudder 0, the fitted increment scaled by the candidate's own normal-force coefficient `A_R f_alpha(Lambda)`, its lift at the effective angle at its own position (the sway and yaw damping it adds under way), and the section and cross-flow drag of the planform's change (`hydrosim::rudder`). The draws move the hull's fitted coefficients, its added mass and model-form inputs as `hydrofit validate` does, each fitted rudder coefficient by its standard error, and the scaling's model form: Fujii's `f_alpha` or the lifting line's, the interaction factors kept or only the rudder's own force changed (each with probability 1/2), and the factor `gamma_R` on the drift the rudder sees, uniform in {:.1} to {:.1} (MMG's flow straightening below 1, the bare rudder's lifting line above). The nominal flight is the fit itself with Fujii's formula, the interaction kept and `gamma_R` 1.\n", super::inputs::DRIFT_FACTOR[0], super::inputs::DRIFT_FACTOR[1]);
}

fn criteria(out: &mut String, study: &Study) {
    let c = &study.criteria;
    let lim = |v: Option<f64>, imo: &str| v.map_or(imo.to_string(), |v| format!("{v}"));
    let _ = writeln!(out, "## Criteria\n");
    let _ = writeln!(out, "| criterion | limit |\n|---|---|");
    let _ = writeln!(
        out,
        "| tactical diameter at the stop angle | {} L |",
        c.tactical_diameter_l
    );
    let _ = writeln!(out, "| advance | {} L |", c.advance_l);
    let _ = writeln!(
        out,
        "| initial turning (10 degrees of heading, 10 degrees of rudder) | {} L |",
        c.initial_turning_l
    );
    let _ = writeln!(
        out,
        "| 10/10 first overshoot | {} deg |",
        lim(
            c.first_overshoot_deg,
            "IMO: 10 when L/V < 10 s, 5 + (L/V)/2 to 30 s, 20 beyond"
        )
    );
    let _ = writeln!(
        out,
        "| 10/10 second overshoot | {} deg |",
        lim(
            c.second_overshoot_deg,
            "IMO: 25 when L/V < 10 s, 17.5 + 0.75 L/V to 30 s, 40 beyond"
        )
    );
    let _ = writeln!(
        out,
        "| heel in the turning circle | {} deg (IS Code 2008, Part A 3.1, passenger ships) |",
        c.max_heel_deg
    );
    let _ = writeln!(
        out,
        "| straight-line stable | {} |",
        if c.straight_line_stable {
            "required"
        } else {
            "not required"
        }
    );
    if let Some(v) = c.min_straight_speed_mps {
        let _ = writeln!(out, "| speed at rudder 0 | at least {v} m/s |");
    }
    let _ = writeln!(out, "\nThe defaults are IMO MSC.137(76), *Standards for ship manoeuvrability* (2002), the nearest standard: it is written for ships of 100 m and more, and this robot is neither. A candidate is chosen when its nominal flight meets every criterion and at least {:.0} % of its draws do.\n", 100.0 * c.required_probability);
}

fn candidate_table(out: &mut String, study: &Study) {
    let _ = writeln!(out, "## Candidates\n");
    let _ = write!(out, "| candidate | area cm^2 | AR | x m | stop deg |");
    for q in TABLE {
        let _ = write!(out, " {} |", q.label());
    }
    let _ = writeln!(out, " stable (share) | P(all) | nominal fails |");
    let _ = writeln!(out, "|{}", "---|".repeat(TABLE.len() + 8));
    for (i, v) in study.verdicts.iter().enumerate() {
        let d = &v.candidate.design;
        let mark = if study.chosen == Some(i) {
            " **(chosen)**"
        } else {
            ""
        };
        let _ = write!(
            out,
            "| {}{mark} | {:.1} | {:.2} | {:+.2} | {} |",
            v.candidate.name,
            d.area_m2() * 1e4,
            d.lambda(),
            d.position_m[0],
            d.stop_deg
        );
        for q in TABLE {
            let _ = write!(out, " {} |", cell(v, q));
        }
        let fails = if v.nominal_fails.is_empty() {
            "none".to_string()
        } else {
            v.nominal_fails.join("; ")
        };
        let _ = writeln!(
            out,
            " {} ({:.0} %) | {:.2} | {} |",
            v.nominal
                .stable
                .map_or("-", |s| if s { "yes" } else { "no" }),
            100.0 * v.stable_share,
            v.probability,
            fails
        );
    }
    let _ = writeln!(out, "\nEach cell: nominal [5 %, 95 %] of the draws; `-` where the result is not reached (a turn that never reaches 180 degrees has no tactical diameter).\n");
}

fn choice(out: &mut String, study: &Study) {
    let _ = writeln!(out, "## The choice\n");
    match study.chosen {
        Some(i) => {
            let v = &study.verdicts[i];
            let d = &v.candidate.design;
            let _ = writeln!(out, "**{}**: chord {:.4} m, span {:.4} m (area {:.1} cm^2, aspect ratio {:.2}) at x = {:+.3} m, stop {} degrees. It meets every criterion in {:.0} % of the draws.\n", v.candidate.name, d.chord_m, d.span_m, d.area_m2() * 1e4, d.lambda(), d.position_m[0], d.stop_deg, 100.0 * v.probability);
        }
        None => {
            let best = study
                .verdicts
                .iter()
                .max_by(|a, b| a.probability.total_cmp(&b.probability));
            let _ = writeln!(out, "**No candidate qualifies.**");
            if let Some(b) = best {
                let _ = writeln!(out, " The likeliest is {} ({:.0} % of the draws meet every criterion; its nominal flight fails: {}).", b.candidate.name, 100.0 * b.probability, if b.nominal_fails.is_empty() { "none".into() } else { b.nominal_fails.join("; ") });
            }
            let _ = writeln!(out);
        }
    }
    let _ = writeln!(out, "The present rudder flown as a candidate (the fitted model, nominal scaling): {}. Its lift at drift has the fitted slope `C_Y / A_R`; on its sets the simulator gives it the lifting line's.\n", flight_line(&study.present_as_candidate));
    let _ = writeln!(out, "The present rudder flown with the file's own rudder sets (no scaling): {}; straight running {}. It fails: {}.\n", flight_line(&study.present), match study.present.stable { Some(true) => "stable", Some(false) => "unstable", None => "not evaluated" }, if study.present_fails.is_empty() { "nothing".into() } else { study.present_fails.join("; ") });
}

/// What a forward rudder does: every forward candidate against the aft one of the same
/// planform and stop, if both were flown.
fn forward(out: &mut String, study: &Study) {
    let mut lines = Vec::new();
    for f in study
        .verdicts
        .iter()
        .filter(|v| v.candidate.design.position_m[0] > 0.0)
    {
        let fd = &f.candidate.design;
        let aft = study.verdicts.iter().find(|a| {
            let ad = &a.candidate.design;
            ad.position_m[0] < 0.0
                && (ad.area_m2() - fd.area_m2()).abs() < 1e-12
                && (ad.lambda() - fd.lambda()).abs() < 1e-9
                && ad.stop_deg == fd.stop_deg
        });
        if let Some(a) = aft {
            let td = |v: &super::verdict::Verdict| {
                v.nominal
                    .get(Measure::TacticalDiameter)
                    .map_or("not reached".into(), |x| format!("{x:.2} L"))
            };
            lines.push(format!("- {} against {}: stable in {:.0} % against {:.0} % of the draws; tactical diameter {} against {}.", f.candidate.name, a.candidate.name, 100.0 * f.stable_share, 100.0 * a.stable_share, td(f), td(a)));
        }
    }
    if lines.is_empty() {
        return;
    }
    let _ = writeln!(out, "## A forward rudder\n\nA rudder ahead of CO, pushed sideways by a drift, turns the bow away from the direction of motion (the way the Munk moment does) and so increases the drift: it lowers the straight-line criterion `C = Y_v N_r' - N_v Y_r'` where an aft one raises it, and it turns the robot the other way for the same rudder angle. Forward candidates against the aft one of the same planform and stop:\n\n{}\n", lines.join("\n"));
}

/// Which inputs drive the focus candidate's uncertainty, each drawn alone.
fn narrowing(out: &mut String, study: &Study) {
    let Some((i, rows)) = &study.narrowing else {
        return;
    };
    let v = &study.verdicts[*i];
    let _ = writeln!(out, "## Which runs would narrow the choice\n\nFor {} ({}), each group of inputs drawn alone ({} draws, the others at nominal), widest tactical-diameter band first:\n", v.candidate.name, if study.chosen == Some(*i) { "the chosen rudder" } else { "the likeliest candidate" }, study.draws);
    let _ = writeln!(out, "| input | tactical diameter (L), 5-95 % | sd | P(all) | runs that would narrow it |\n|---|---|---|---|---|");
    for r in rows {
        let t = &r.tactical_diameter;
        let _ = writeln!(
            out,
            "| {} | {} to {} | {} | {:.2} | {} |",
            r.input.label(),
            num(Some(t.p90[0]), 2),
            num(Some(t.p90[1]), 2),
            num(Some(t.sd), 2),
            r.probability,
            r.input.runs()
        );
    }
    let _ = writeln!(out);
}

/// The page.
pub fn markdown(bench: &Bench, study: &Study, o: &Options, plots: &[PathBuf]) -> String {
    let mut out = String::new();
    inputs(&mut out, bench, study, o);
    criteria(&mut out, study);
    choice(&mut out, study);
    candidate_table(&mut out, study);
    forward(&mut out, study);
    narrowing(&mut out, study);
    let _ = writeln!(out, "## Not done yet\n\nThe ranking above is of groups of inputs, each drawn alone; it does not yet predict how much a given run would remove (as `hydrofit validate --target` does for the present rudder's fitted series). `gamma_R` and the rudder's effective position at drift are not fitted (no rudder-at-drift runs in the fit): the lift at the effective angle acts at the rudder's own position.\n");
    let _ = writeln!(out, "## Files\n\n- `candidates.csv`: every number of the table, with the 5, 50 and 95 % points and the share of draws where a result is undefined;\n- `draws.csv`: every flight of every draw, with its scaling;");
    for p in plots {
        let name = p
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let _ = writeln!(out, "- ![{name}]({name})");
    }
    out
}
