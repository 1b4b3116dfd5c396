//! The numerical checks: the results' change when the RK4 step is halved, the draws'
//! adaptive integrator against the finest fixed step, and where fixed-step RK4 stops being
//! stable on the dive.

use super::checks::{manoeuvre, Check};
use super::results::{DRAW_MAX_STEP_S, DRAW_OUTPUT_HZ, DRAW_TOLERANCE, DRAW_WATCH_S};
use crate::error::Result;
use hydrosim::coefficients::CoefficientFile;
use hydrosim::manoeuvres::{self as m, Manoeuvre};
use hydrosim::scenario::IntegratorChoice;
use std::path::Path;

/// Tactical diameter, advance and the two overshoots of a configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    /// Tactical diameter of the -10 degree turn, m.
    pub tactical_diameter: f64,
    /// Its advance, m.
    pub advance: f64,
    /// First and second overshoot of the 10/10 zig-zag, degrees.
    pub overshoots: [f64; 2],
}

fn figures(
    base: &Path,
    file: Option<&CoefficientFile>,
    rudder_sign: f64,
    integ: IntegratorChoice,
    dt: f64,
    adapt: bool,
) -> Result<Figures> {
    let inputs = super::checks::inputs(base, file)?;
    let run = |man: Manoeuvre, run_s: f64| -> Result<hydrosim::sim::Trajectory> {
        if !adapt {
            return manoeuvre(base, &inputs, man, (integ, dt), run_s);
        }
        let s = super::results::adaptive(man.scenario(
            &inputs.scenario,
            super::results::APPROACH_S,
            run_s,
        ));
        let model = inputs.model(&s, base)?;
        crate::simulate::run(base, &s, &model)
    };
    use crate::manoeuvres::{TURN_10, ZIGZAG_10_10};
    let turn = run(TURN_10.manoeuvre, TURN_10.run_s)?;
    let zz = run(ZIGZAG_10_10.manoeuvre, ZIGZAG_10_10.run_s)?;
    let t = m::turning_circle(&turn, super::results::APPROACH_S);
    let z = m::zigzag(&zz, super::results::APPROACH_S, 10.0, rudder_sign);
    Ok(Figures {
        tactical_diameter: t.and_then(|t| t.tactical_diameter).unwrap_or(f64::NAN),
        advance: t.and_then(|t| t.advance).unwrap_or(f64::NAN),
        overshoots: [
            z.first_overshoot.unwrap_or(f64::NAN),
            z.second_overshoot.unwrap_or(f64::NAN),
        ],
    })
}

/// `b` against the reference `a`: tactical diameter and advance within 0.5 %, overshoots
/// within 0.2 degrees.
fn agree(name: String, what: &str, a: &Figures, b: &Figures) -> Check {
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
    let (dtd, dad) = (
        rel(b.tactical_diameter, a.tactical_diameter),
        rel(b.advance, a.advance),
    );
    let dos = [
        (b.overshoots[0] - a.overshoots[0]).abs(),
        (b.overshoots[1] - a.overshoots[1]).abs(),
    ];
    Check {
        name,
        reference: "ITTC 7.5-02-06-03: the integration method and its sensitivity documented".into(),
        value: format!(
            "{what}: tactical diameter {:.3} against {:.3} m ({:.3} %), advance {:.3} against {:.3} m ({:.3} %), overshoots {:.3}, {:.3} against {:.3}, {:.3} deg",
            b.tactical_diameter, a.tactical_diameter, 100.0 * dtd,
            b.advance, a.advance, 100.0 * dad,
            b.overshoots[0], b.overshoots[1], a.overshoots[0], a.overshoots[1]
        ),
        criterion: "tactical diameter and advance within 0.5 %, overshoots within 0.2 deg: an order finer than the spread the fitted coefficients give them".into(),
        pass: dtd < 0.005 && dad < 0.005 && dos[0] < 0.2 && dos[1] < 0.2,
    }
}

/// The convergence checks of the surface run's integrator (`step_s` its RK4 step): halving
/// the step, and the draws' adaptive settings against the halved step.
pub fn convergence(
    base: &Path,
    file: Option<&CoefficientFile>,
    step_s: f64,
    rudder_sign: f64,
) -> Result<Vec<Check>> {
    let rk4 = IntegratorChoice::Rk4;
    let coarse = figures(base, file, rudder_sign, rk4, step_s, false)?;
    let fine = figures(base, file, rudder_sign, rk4, step_s / 2.0, false)?;
    let draws = figures(base, file, rudder_sign, rk4, step_s, true)?;
    Ok(vec![
        agree(
            format!("RK4 step halved ({step_s} s to {} s)", step_s / 2.0),
            &format!("at {step_s} s"),
            &fine,
            &coarse,
        ),
        agree(
            "the Monte Carlo's integrator against RK4 at half the step".into(),
            &format!(
                "Dormand-Prince 5(4) at rtol {:e}, steps up to {DRAW_MAX_STEP_S} s, zig-zag watched down to every {DRAW_WATCH_S} s near a switch, rows at {DRAW_OUTPUT_HZ} Hz",
                DRAW_TOLERANCE[0]
            ),
            &fine,
            &draws,
        ),
    ])
}

/// The dive's end state against the RK4 step: `(step, end depth, end tilt in degrees)`, None
/// where the run fails (not finite).
pub type StepScan = Vec<(f64, Option<(f64, f64)>)>;

/// The dive `path` at RK4 steps from `steps`.
pub fn step_scan(path: &Path, file: Option<&CoefficientFile>, steps: &[f64]) -> Result<StepScan> {
    let inputs = super::checks::inputs(path, file)?;
    let items: Vec<f64> = steps.to_vec();
    let out = crate::session::map(&items, 2, |_, &dt| {
        let mut s = inputs.scenario.clone();
        s.integrator = IntegratorChoice::Rk4;
        s.step_s = dt;
        let end = inputs
            .model(&s, path)
            .ok()
            .and_then(|model| hydrosim::sim::run(&s, &model).ok())
            .and_then(|tr| tr.rows.last().copied())
            .map(|r| {
                (
                    r.state.position_m[2],
                    super::results::tilt_spin(&r.state.attitude).0.to_degrees(),
                )
            });
        (dt, end)
    });
    Ok(out)
}

/// The check on a scan: the scenarios' step is at most half the largest step whose end depth
/// is within 1 mm of the finest step's.
pub fn stability(scan: &StepScan, step_s: f64) -> Check {
    let finest = scan.first().and_then(|(_, e)| *e);
    let good: Vec<f64> = scan
        .iter()
        .take_while(|(_, e)| match (e, finest) {
            (Some((z, _)), Some((z0, _))) => (z - z0).abs() <= 1e-3,
            _ => false,
        })
        .map(|(dt, _)| *dt)
        .collect();
    let largest = good.last().copied().unwrap_or(f64::NAN);
    let failed: Vec<String> = scan
        .iter()
        .filter(|(_, e)| e.is_none())
        .map(|(dt, _)| format!("{dt}"))
        .collect();
    Check {
        name: "where fixed-step RK4 stops being stable (dive sequence 1)".into(),
        reference: "the report needed a step below 0.01 s".into(),
        value: format!(
            "end depth within 1 mm of the finest step's up to {largest} s; runs that failed at {}",
            if failed.is_empty() { "none".to_string() } else { format!("{} s", failed.join(", ")) }
        ),
        criterion: format!("the scenarios' step ({step_s} s) at most half of that: a factor of 2 of margin against the stability limit"),
        pass: step_s <= 0.5 * largest,
    }
}
