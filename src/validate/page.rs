//! The validation page: the checks run on the nominal scenarios and the figures they refer
//! to, computed without writing anything (`checks`); then the figures drawn (`render`) and
//! the Markdown of checks, Monte Carlo and sensitivities.

use super::checks::{self, Check, Nominal};
use super::draw::{Perturbation, Source};
use super::montecarlo::MonteCarlo;
use super::numerics;
use super::outcome::Validation;
use super::results::{tilt_spin, vertical_speed, Quantity, APPROACH_S};
use crate::error::Result;
use crate::report::validation_plots as plots;
use hydrosim::coefficients::CoefficientFile;
use hydrosim::manoeuvres::Manoeuvre;
use hydrosim::scenario::IntegratorChoice;
use std::fmt::Write as _;
use std::path::Path;

/// RK4 steps of the stability scan, s.
pub const SCAN_STEPS: [f64; 7] = [0.0025, 0.005, 0.01, 0.02, 0.04, 0.08, 0.16];

/// The phases of a scenario from its events: `(start, end, name)`.
fn phases(n: &Nominal) -> Vec<plots::Phase> {
    let ev = &n.scenario.events;
    let end = n.scenario.duration_s;
    ev.iter()
        .enumerate()
        .map(|(k, e)| {
            let rec = hydrosim::event::EventRecord::from(*e);
            let name = serde_json::to_value(rec.action)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default();
            (e.t_s, ev.get(k + 1).map_or(end, |x| x.t_s), name)
        })
        .collect()
}

/// A figure of the page, as computed: what its plot draws, before anything is written.
#[derive(Debug, Clone)]
pub enum Figure {
    /// A dive sequence: depth of CO (m), vertical speed (m/s), tilt and spin (deg) against
    /// time (s), over the scenario's phases.
    Dive {
        /// The scenario's name (the plot's file stem).
        name: String,
        /// Depth, vertical speed, tilt, spin.
        series: [plots::Series; 4],
        /// The phases from the scenario's events.
        phases: Vec<plots::Phase>,
    },
    /// The -10 degree turning circle's path (x, y in m, NED) with the points where the
    /// rudder was put over and the heading had turned 90 and 180 degrees.
    Turn {
        /// The path, m.
        xy: plots::Series,
        /// Named points of the path, m.
        marks: Vec<(String, f64, f64)>,
    },
    /// The dive sequence's end depth (m) against the RK4 step (s); `None` where the run
    /// failed.
    StepScan(Vec<(f64, Option<f64>)>),
}

fn dive_figure(name: &str, n: &Nominal) -> Figure {
    let rows = &n.trajectory.rows;
    let s = |f: &dyn Fn(&hydrosim::sim::Row) -> f64| -> plots::Series {
        rows.iter().map(|r| (r.t, f(r))).collect()
    };
    let depth = s(&|r| r.state.position_m[2]);
    let speed = s(&vertical_speed);
    let tilt = s(&|r| tilt_spin(&r.state.attitude).0.to_degrees());
    let spin = s(&|r| tilt_spin(&r.state.attitude).1.to_degrees());
    Figure::Dive {
        name: name.to_string(),
        series: [depth, speed, tilt, spin],
        phases: phases(n),
    }
}

fn turn_figure(tr: &hydrosim::sim::Trajectory) -> Figure {
    let xy: plots::Series = tr
        .rows
        .iter()
        .map(|r| (r.state.position_m[0], r.state.position_m[1]))
        .collect();
    let mut marks = Vec::new();
    if let Some(e) = tr.rows.iter().find(|r| r.t >= APPROACH_S) {
        marks.push((
            "rudder".to_string(),
            e.state.position_m[0],
            e.state.position_m[1],
        ));
        let psi0 = e.euler[2];
        // The rows where the heading has turned 90 and 180 degrees (unwrapped).
        let mut turned = 0.0;
        let mut prev = psi0;
        let mut want = [(90.0, "advance, transfer"), (180.0, "tactical diameter")]
            .into_iter()
            .peekable();
        for r in tr.rows.iter().filter(|r| r.t >= APPROACH_S) {
            turned += hydrosim::autopilot::angle_error(r.euler[2], prev).to_degrees();
            prev = r.euler[2];
            if let Some(&(level, name)) = want.peek() {
                if turned.abs() >= level {
                    marks.push((
                        name.to_string(),
                        r.state.position_m[0],
                        r.state.position_m[1],
                    ));
                    want.next();
                }
            }
        }
    }
    Figure::Turn { xy, marks }
}

/// The surface run's checks: turning circles, symmetry, zig-zag and the integrator's
/// convergence (`base` the surface scenario).
fn surface_checks(
    base: &Path,
    file: Option<&CoefficientFile>,
    fitted: &MonteCarlo,
    out_checks: &mut Vec<Check>,
    figs: &mut Vec<Figure>,
) -> Result<()> {
    let base = base.to_path_buf();
    let sp = |q: Quantity| Some(fitted.spread(q)).filter(|s| s.n > 1);
    if base.exists() {
        let inputs = checks::inputs(&base, file)?;
        let (integ, dt) = (inputs.scenario.integrator, inputs.scenario.step_s);
        let sign = inputs
            .coefficients
            .as_ref()
            .map_or(1.0, |c| c.rudder_sign().sign);
        let mut runs = Vec::new();
        // The report's rudder angles and the opposite of the largest, for the symmetry check.
        for d in crate::manoeuvres::TURN_RUDDERS_DEG
            .into_iter()
            .chain([10.0])
        {
            let tr = checks::manoeuvre(
                &base,
                &inputs,
                Manoeuvre::TurningCircle { rudder_deg: d },
                (integ, dt),
                crate::manoeuvres::TURN_S,
            )?;
            if d == -10.0 {
                figs.push(turn_figure(&tr));
            }
            runs.push((d, tr));
        }
        out_checks.extend(checks::turns(
            &checks::Turns {
                runs,
                rudder_sign: sign,
            },
            sp(Quantity::TacticalDiameter).as_ref(),
        ));
        let zz = checks::manoeuvre(
            &base,
            &inputs,
            crate::manoeuvres::ZIGZAG_10_10.manoeuvre,
            (integ, dt),
            crate::manoeuvres::ZIGZAG_10_10.run_s,
        )?;
        out_checks.push(checks::zigzag(
            &zz,
            sign,
            sp(Quantity::FirstOvershoot).as_ref(),
        ));
        if integ == IntegratorChoice::Rk4 {
            out_checks.extend(numerics::convergence(&base, file, dt, sign)?);
        }
    }
    Ok(())
}

/// The checks on the nominal scenarios of `scenarios` (with `file` in place of their
/// coefficient file when given), and the figures they refer to, computed: nothing is
/// written ([`render`] draws the figures).
pub fn checks(
    scenarios: &Path,
    file: Option<&CoefficientFile>,
    fitted: &MonteCarlo,
) -> Result<(Vec<Check>, Vec<Figure>)> {
    let mut out_checks = Vec::new();
    let mut figs = Vec::new();
    let sp = |q: Quantity| Some(fitted.spread(q)).filter(|s| s.n > 1);
    for (name, fig) in [("float-level", 42), ("float-vertical", 43)] {
        let p = scenarios.join(format!("{name}.toml"));
        if p.exists() {
            let n = checks::nominal(&p, file, |_| {})?;
            out_checks.push(checks::float(
                name,
                fig,
                &n,
                sp(Quantity::FloatDepth).as_ref(),
            ));
        }
    }
    let mut dive1 = None;
    for name in ["dive-sequence-1", "dive-sequence-2"] {
        let p = scenarios.join(format!("{name}.toml"));
        if p.exists() {
            let n = checks::nominal(&p, file, |_| {})?;
            out_checks.push(checks::dive(name, &n, sp(Quantity::DiveDepth).as_ref()));
            figs.push(dive_figure(name, &n));
            if dive1.is_none() {
                dive1 = Some(n);
            }
        }
    }
    let analytic = scenarios.join("dive-sequence-1-analytic.toml");
    if let (Some(cfd), true) = (&dive1, analytic.exists()) {
        let a = checks::nominal(&analytic, None, |_| {})?;
        out_checks.push(checks::iteration7(
            cfd,
            &a,
            sp(Quantity::DescentSpeed).as_ref(),
        ));
    }
    surface_checks(
        &scenarios.join("surface-rudder0.toml"),
        file,
        fitted,
        &mut out_checks,
        &mut figs,
    )?;
    let dive_path = scenarios.join("dive-sequence-1.toml");
    if dive_path.exists() {
        let scan = numerics::step_scan(&dive_path, file, &SCAN_STEPS)?;
        let step = checks::inputs(&dive_path, file)?.scenario.step_s;
        out_checks.push(numerics::stability(&scan, step));
        figs.push(Figure::StepScan(
            scan.iter().map(|(d, e)| (*d, e.map(|e| e.0))).collect(),
        ));
    }
    Ok((out_checks, figs))
}

/// Draw `figures` into `out`: their file names, in order.
pub fn render(figures: &[Figure], out: &Path) -> Result<Vec<String>> {
    figures
        .iter()
        .map(|f| {
            let file = match f {
                Figure::Dive {
                    name,
                    series: [depth, speed, tilt, spin],
                    phases,
                } => {
                    let file = format!("{name}.png");
                    plots::dive_figure(name, [depth, speed, tilt, spin], phases, &out.join(&file))?;
                    file
                }
                Figure::Turn { xy, marks } => {
                    let file = "turning-circle-m10.png".to_string();
                    plots::turn_figure(
                        "turning circle at -10 deg (advance and transfer at 90 deg, tactical diameter at 180 deg)",
                        xy,
                        marks,
                        &out.join(&file),
                    )?;
                    file
                }
                Figure::StepScan(pts) => {
                    let file = "rk4-step-scan.png".to_string();
                    plots::step_figure(
                        "dive sequence 1: end depth against the RK4 step (crosses: the run failed)",
                        pts,
                        &out.join(&file),
                    )?;
                    file
                }
            };
            Ok(file)
        })
        .collect()
}

fn fmt(v: f64) -> String {
    if !v.is_finite() {
        return "-".into();
    }
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

/// The Markdown page.
pub fn markdown(v: &Validation, p: &Perturbation, plots: &[String]) -> String {
    let mut md = String::new();
    let pass = v.checks.iter().filter(|c| c.pass).count();
    let _ = write!(
        md,
        "# Validation\n\nCoefficient file `{}`. {} of {} checks pass.\n\n## Checks\n\n| check | the report | ours | criterion (and why) | verdict |\n|---|---|---|---|---|\n",
        v.file_path.display(),
        pass,
        v.checks.len()
    );
    for c in &v.checks {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | **{}** |",
            c.name,
            c.reference,
            c.value,
            c.criterion,
            if c.pass { "pass" } else { "fail" }
        );
    }
    md.push_str("\nIntervals in the checks are the 2.5 and 97.5 % points of the Monte Carlo over the fitted coefficients alone.\n\nPlots: ");
    md.push_str(
        &plots
            .iter()
            .map(|f| format!("[{f}]({f})"))
            .collect::<Vec<_>>()
            .join(", "),
    );
    md.push_str("\n\n");
    monte_carlo_section(&mut md, v);
    sensitivity_section(&mut md, v, p);
    next_runs_section(&mut md, v);
    method_section(&mut md, v, p);
    md
}

/// The candidate CFD runs for the target, under both Monte Carlos.
fn next_runs_section(md: &mut String, v: &Validation) {
    md.push_str("## Which runs next

Candidate CFD runs ranked by the predicted fall of the target's variance: a missing grid case adds a point to each component's series of its set (the series' covariance updated with the point's variance from the noise model, carried to the result by the sensitivity's gradients); a pair of drift runs at +-beta replaces the body-lift model by fitted derivatives (the model-form share it carries, less what the pair would leave). The predicted standard deviation is the Monte Carlo's less the predicted fall.\n\n");
    for n in &v.next_runs {
        let _ = write!(
            md,
            "### {} (over {}: sd {} {})\n\n",
            n.quantity.name(),
            n.over,
            fmt(n.sd),
            n.quantity.unit()
        );
        if n.ranked.is_empty() {
            md.push_str("No candidates: every set has every speed of the grid, and the file has manoeuvring derivatives or no surface run.\n\n");
        } else {
            md.push_str(&super::next_runs::table(n.quantity, n.sd, &n.ranked, 8));
            md.push('\n');
        }
    }
}

fn monte_carlo_section(md: &mut String, v: &Validation) {
    let _ = write!(
        md,
        "## Monte Carlo\n\n{} draws over the fitted coefficients alone ({}), {} over every source ({}); seed {}. Directionally unstable (straight-line criterion negative at the approach): {:.1} % of the fitted draws, {:.1} % of all.\n\n",
        v.fitted.outcomes.len(),
        if v.fitted.converged { "settled" } else { "not settled within the draws allowed" },
        v.all.outcomes.len(),
        if v.all.converged { "settled" } else { "not settled within the draws allowed" },
        v.all.settings.seed,
        100.0 * v.fitted.unstable_fraction(),
        100.0 * v.all.unstable_fraction(),
    );
    let _ = writeln!(
        md,
        "Each run of a draw may try at most {:.0} integration steps (the draw's cost bound): {} fitted and {} all-source draws had a run stopped there, its results undefined{}.\n",
        super::results::DRAW_MAX_STEPS,
        v.fitted.over_budget(),
        v.all.over_budget(),
        if v.fitted.over_budget() + v.all.over_budget() > 0 {
            " (a stiff or chattering model: the runs' undefined share below says which results it took)"
        } else {
            ""
        }
    );
    for (name, mc) in [("fitted", &v.fitted), ("all-source", &v.all)] {
        let u = super::montecarlo::unsettled(&mc.outcomes, mc.settings.rel_tol);
        if !u.is_empty() {
            let names: Vec<&str> = u.iter().map(|q| q.name()).collect();
            let _ = writeln!(
                md,
                "Not settled in the {name} Monte Carlo (a 2.5 or 97.5 % point moved by more than {:.0} % of its size between the first half of the draws and all of them): {}. A point near zero or in a long tail needs far more draws to be known to 1 %; read those as rough.\n",
                100.0 * mc.settings.rel_tol,
                names.join(", ")
            );
        }
    }
    md.push_str("| result | unit | nominal | fitted: median | 5-95 % | 2.5-97.5 % | all sources: median | 5-95 % | 2.5-97.5 % | fitted share of the variance | undefined (fitted, all) |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for q in Quantity::ALL {
        let (f, a) = (v.fitted.spread(q), v.all.spread(q));
        let share = f.sd.powi(2) / a.sd.powi(2);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} to {} | {} to {} | {} | {} to {} | {} to {} | {} | {:.1} %, {:.1} % |",
            q.name(),
            q.unit(),
            v.nominal.get(q).map_or("-".into(), fmt),
            fmt(f.median),
            fmt(f.p90[0]),
            fmt(f.p90[1]),
            fmt(f.p95[0]),
            fmt(f.p95[1]),
            fmt(a.median),
            fmt(a.p90[0]),
            fmt(a.p90[1]),
            fmt(a.p95[0]),
            fmt(a.p95[1]),
            if share.is_finite() { format!("{:.1} %", 100.0 * share.min(1.0)) } else { "-".into() },
            100.0 * f.undefined,
            100.0 * a.undefined
        );
    }
    md.push('\n');
}

fn sensitivity_section(md: &mut String, v: &Validation, p: &Perturbation) {
    md.push_str("## Sensitivity\n\nLinearised share of each result's variance (central differences about the nominal, over the variance of the Monte Carlo named; the draws' rank correlation of the coefficient's linear part with the result beside it: near 1 when the linearisation holds). Shares above 50 % are flagged. A share far above 100 % means the result is far from linear in that input over its range.\n\n");
    for (which, list) in [
        ("every source", &v.sensitivity),
        ("the fitted coefficients alone", &v.sensitivity_fitted),
    ] {
        for s in list.iter() {
            let _ = write!(md, "### {} (over {which})\n\n| coefficient | source | share | rank correlation |\n|---|---|---|---|\n", s.quantity.name());
            for sh in s.shares.iter().take(8) {
                let _ = writeln!(
                    md,
                    "| {}{} | {} | {:.1} % | {:.2} |",
                    sh.coefficient.label(p.nominal_file()),
                    if sh.share > super::sensitivity::DOMINANT {
                        " **(over half)**"
                    } else {
                        ""
                    },
                    sh.coefficient.source().name(),
                    100.0 * sh.share,
                    sh.rank_correlation
                );
            }
            md.push('\n');
        }
    }
}

fn method_section(md: &mut String, v: &Validation, p: &Perturbation) {
    let count = |s: Source| {
        p.inputs()
            .iter()
            .filter(|i| i.coefficient.source() == s)
            .count()
    };
    let _ = write!(
        md,
        "## Method\n\n- Nominal runs: the scenarios' own integrator (fixed-step classic Runge-Kutta 4 at their `step_s`, 0.005 s for the report's cases). Monte Carlo draws: Dormand-Prince 5(4), rtol {:e}, atol {:e}, steps up to {} s, a zig-zag's heading watched at half the time its rate needs to reach the switch angle, down to {} s near it, rows at {} Hz; the convergence checks above compare both with RK4 at half the step.\n- Inputs: {} fitted (each set's series along the two columns of its `[L, Q]` covariance's Cholesky factor, the file's standard errors as they are, inflated where a series is inconsistent; manoeuvring derivatives by their covariance, drawn independently of the sets they were fitted against), {} numerical (the panel added mass `M + xi (M - M_coarse)`, xi uniform on -1..1), {} model form: the body lift between Jorgensen's and Hoerner's models (share of Hoerner's uniform on 0..1), the rudder's lifting-line slope +-{:.0} %, the analytic rotational damping +-{:.0} % (uniform). Diagonal damping terms stay dissipative.\n- Draw k takes the random stream k of the seed, so the results do not depend on the number of threads. The Monte Carlo stops when the 2.5 and 97.5 % points of every result move by less than {:.0} % between the first half of the draws and all of them, from {} draws, doubling up to {}.\n- Results: the -10 deg turning circle (advance and transfer at 90 deg, tactical diameter at 180 deg, steady diameter from the last tenth), the 10/10 zig-zag, the pull-out after {} s of the -10 deg turn (mean yaw rate over the last tenth), dive sequence 1 (deepest, the time to 90 % of the nominal deepest, the fastest descent) and the level float (end depth).\n",
        super::results::DRAW_TOLERANCE[0],
        super::results::DRAW_TOLERANCE[1],
        super::results::DRAW_MAX_STEP_S,
        super::results::DRAW_WATCH_S,
        super::results::DRAW_OUTPUT_HZ,
        count(Source::Fitted),
        count(Source::Numerical),
        count(Source::ModelForm),
        100.0 * super::draw::RUDDER_SLOPE_RANGE,
        100.0 * super::draw::ROTATIONAL_DAMPING_RANGE,
        100.0 * v.all.settings.rel_tol,
        v.all.settings.min_draws,
        v.all.settings.max_draws,
        crate::manoeuvres::PULL_OUT_TURN_S,
    );
}
