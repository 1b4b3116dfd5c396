//! A synthetic CFD batch in real Fluent formats, made from a documented ground truth.
//!
//! Ground truth: the report's textbook drag model ([`hydrosim::analytic::DragModel`]) with
//! the additions a real hull shows in CFD (see [`truth_model`]): fore/aft asymmetry, a
//! cross-flow centre of pressure aft of CO, rudder lift that grows with the rudder angle,
//! the rudder plate's cross-flow drag, and linear damping. Each run's converged forces are the
//! model's forces at the run's body velocity plus Gaussian "measurement" noise; a few
//! outliers are injected on purpose, and two runs are made non-converged (one oscillating,
//! one drifting). Everything is seeded, so the same options give the same bytes.
//!
//! The CFD frame of the example is Fluent's usual "y up": body x = CFD x, body y = CFD z,
//! body z = -CFD y, with the CFD origin at the nose (body x = +0.6 m), read from the batch's
//! own `batch.toml` as the pipeline reads it ([`crate::batch::frame::FrameMap`]). Report
//! files print moments about the CFD origin; force reports about CO
//! (`Moment Center (-0.6 0 0)`).
//!
//! Parts: `quirks` (the runs, and the table of which run has which format, outlier, history
//! or file layout), `formats` (one writer per Fluent format), `history` (convergence
//! histories), `realism` (where a realistic campaign puts its quirks). The generator stays
//! in the library rather than its own crate: `hydrofit synth` is a user command (a new user
//! makes a realistic campaign to try the pipeline on), and tests and benchmarks use it.

mod formats;
mod history;
pub mod manoeuvring;
mod options;
mod quirks;
mod realism;

use crate::batch::config::BatchConfig;
use crate::batch::frame::FrameMap;
use crate::error::Result;
use crate::io::write_atomic;
use history::History;
use hydrosim::analytic::DragModel;
use hydrosim::coefficients::DampingSet;
use hydrosim::frame::{Direction, Vec3, VelocityAxis};
use options::Rng;
pub use options::{Realism, SynthOptions};
use quirks::{Outlier, Quirks, RunKey, RUDDERS_DEG};
use realism::{OutlierKind, RealismPlan};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;
use std::path::Path;

/// Schema name of `ground_truth.json`.
pub const TRUTH_SCHEMA: &str = "hydrofit.synthetic-truth";

/// One synthetic run as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TruthRun {
    /// File relative to the batch folder.
    pub file: String,
    /// Rudder angle, degrees.
    pub rudder_deg: f64,
    /// CFD inflow axis `x`, `y` or `z`.
    pub axis: String,
    /// Inflow direction `+` or `-`.
    pub direction: String,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Body velocity `[u v w]`, m/s.
    pub velocity: Vec3,
    /// Model forces `[X Y Z K M N]` at that velocity, body frame about CO (no noise).
    pub tau_model: [f64; 6],
    /// The converged value the history settles to (model + noise + outlier), body frame.
    pub tau_written: [f64; 6],
    /// Injected outlier: which component and how (None for a clean run).
    pub outlier: Option<String>,
    /// Whether the history was made to settle (false: oscillating or drifting).
    pub converged: bool,
    /// How the history was made, for realistic batches: `settles`, `unsettled` (stopped
    /// while oscillating), `drifts`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub history: Option<String>,
    /// File format written.
    pub format: String,
    /// A level change in the history, for realistic batches: where (fraction of the run's
    /// iterations) and how large (relative to each component's value).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<[f64; 2]>,
    /// Rotation rates `[p q r]` of a rotating-frame run, rad/s (absent: 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rates: Option<Vec3>,
    /// A combined run's motion in words (absent: a single-axis run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<String>,
}

/// `ground_truth.json`: the model, the coefficient sets it implies, and every run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Truth {
    /// [`TRUTH_SCHEMA`].
    pub schema: String,
    /// Schema version.
    pub version: u32,
    /// Units and frames.
    pub conventions: String,
    /// Generator options.
    pub options: SynthOptions,
    /// The drag model the batch was made from.
    pub model: DragModel,
    /// The exact coefficient sets of the model, per rudder angle, axis and direction.
    pub sets: Vec<DampingSet>,
    /// Every run.
    pub runs: Vec<TruthRun>,
    /// The true manoeuvring derivatives of the combined runs (absent: none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub derivatives: Vec<manoeuvring::TrueDerivative>,
}

/// The ground-truth model: the report's textbook model plus documented asymmetries.
pub fn truth_model() -> DragModel {
    DragModel {
        // Blunt tail (thruster, rudder) first when moving astern.
        astern_factor: 1.15,
        // Rudder under the hull: moving down, the flow meets the rudder side first.
        heave_down_factor: 1.03,
        // Thruster and rudder put the lateral centre of pressure aft of CO.
        cross_flow_cp_x: -0.03,
        // Flat plate normal to the flow.
        rudder_cd_cross: 1.17,
        // The rudder works poorly in reversed flow.
        rudder_astern_factor: 0.5,
        // Linear damping (skin friction scale), N s/m; the report gives none.
        linear: [-1.5, -4.0, -4.0],
        ..DragModel::default()
    }
}

/// The example's CFD frame, from its own `batch.toml`: body x = CFD x, body y = CFD z,
/// body z = -CFD y, CFD origin at the nose.
fn example_frame() -> Result<FrameMap> {
    let path = Path::new("batch.toml");
    BatchConfig::parse(BATCH_TOML, path)?.frame_map(path)
}

/// The exact coefficient sets of `model`, per rudder angle, axis and direction.
fn truth_sets(model: &DragModel) -> Vec<DampingSet> {
    let mut sets = Vec::new();
    for r in RUDDERS_DEG {
        for axis in VelocityAxis::ALL {
            for direction in [Direction::Positive, Direction::Negative] {
                let c = model.axis_coefficients(f64::to_radians(r), axis, direction);
                sets.push(DampingSet {
                    rudder_deg: r,
                    axis,
                    direction,
                    linear: c.linear,
                    quadratic: c.quadratic,
                });
            }
        }
    }
    sets
}

/// The quirks of run `idx`: the example's table, with the outlier and the history from the
/// realistic plan when there is one.
fn run_quirks(key: &RunKey, idx: usize, plan: Option<&RealismPlan>) -> (Quirks, Option<String>) {
    let mut q = quirks::example(key);
    let Some(p) = plan else {
        return (q, q.outlier.map(|o| o.note.to_string()));
    };
    q.history = p.history[idx];
    q.step = p.step[idx];
    q.outlier = None;
    if p.single_print[idx] {
        q.format = quirks::Format::ForceReport;
        q.single_print = true;
        q.layout = None;
    }
    let note = p.outlier[idx].map(|(c, kind)| {
        let name = hydrosim::frame::FORCE_NAMES[c];
        q.outlier = Some(Outlier {
            component: c,
            kind,
            note: "",
        });
        match kind {
            OutlierKind::Add(a) => format!("{name} + {a:.4} (true value 0)"),
            OutlierKind::Scale(f) => format!("{name} x {f:.3}"),
        }
    });
    (q, note)
}

/// The model's forces with the measurement noise of `opts`: `relative |tau| + floor` standard
/// deviation per component.
fn measured(tau_model: &[f64; 6], opts: &SynthOptions, rng: &mut Rng) -> [f64; 6] {
    std::array::from_fn(|i| {
        let abs = if i < 3 {
            opts.noise_abs_force
        } else {
            opts.noise_abs_moment
        };
        tau_model[i] + (opts.noise_rel * tau_model[i].abs() + abs) * rng.normal()
    })
}

/// Write a synthetic batch into `dir` (created if needed) and return its ground truth.
pub fn write_batch(dir: &Path, opts: &SynthOptions) -> Result<Truth> {
    let model = opts.model.clone().unwrap_or_else(truth_model);
    let frame = example_frame()?;
    let mut rng = Rng(opts.seed);
    let keys = RunKey::grid();
    let plan = opts.realism.as_ref().map(|re| {
        let taus: Vec<[f64; 6]> = keys
            .iter()
            .map(|k| model.force(k.rudder_deg.to_radians(), k.velocity(&frame)))
            .collect();
        realism::plan_realism(re, opts, &taus)
    });
    let (mut cases, single_axis_motion) = cases_header(opts.manoeuvring);
    let mut runs = Vec::new();
    for (idx, key) in keys.iter().enumerate() {
        let vel = key.velocity(&frame);
        let tau_model = model.force(key.rudder_deg.to_radians(), vel);
        let mut tau = measured(&tau_model, opts, &mut rng);
        let (q, outlier) = run_quirks(key, idx, plan.as_ref());
        if let Some(o) = q.outlier {
            match o.kind {
                OutlierKind::Add(a) => tau[o.component] += a,
                OutlierKind::Scale(f) => tau[o.component] *= f,
            }
        }
        let order = plan
            .as_ref()
            .map_or([0, 1, 2, 3, 4, 5], |p| p.column_order[idx]);
        let files = formats::write_run(&mut rng, &key.name(), &q, tau, opts, &frame, order);
        for (f, text) in &files {
            write_atomic(&dir.join(f), text.as_bytes())?;
        }
        let file = files[0].0.clone();
        let (r, axis, d, speed) = (
            key.rudder_deg,
            key.axis_name(),
            key.inflow.symbol(),
            key.speed_mps,
        );
        let _ = writeln!(cases, "{file},{r},{axis},{d},{speed}{single_axis_motion}");
        runs.push(TruthRun {
            file,
            rudder_deg: r,
            axis: axis.to_string(),
            direction: d.to_string(),
            speed_mps: speed,
            velocity: vel,
            tau_model,
            tau_written: tau,
            outlier,
            converged: !matches!(q.history, History::Oscillates | History::Drifts),
            history: plan.as_ref().map(|_| q.history.name().to_string()),
            format: q.format.truth_name().into(),
            step: q.step.map(|s| [s.at_fraction, s.size]),
            rates: None,
            motion: None,
        });
    }
    let derivatives = if opts.manoeuvring {
        write_combined(dir, opts, &model, &frame, &mut rng, &mut cases, &mut runs)?
    } else {
        Vec::new()
    };
    write_atomic(&dir.join("cases.csv"), cases.as_bytes())?;
    write_atomic(&dir.join("batch.toml"), BATCH_TOML.as_bytes())?;
    let truth = Truth {
        schema: TRUTH_SCHEMA.into(),
        version: 1,
        conventions: TRUTH_CONVENTIONS.into(),
        options: opts.clone(),
        model: model.clone(),
        sets: truth_sets(&model),
        runs,
        derivatives,
    };
    write_truth(dir, &truth)?;
    Ok(truth)
}

/// The header of `cases.csv` and the motion columns of a single-axis run (with the
/// combined-motion columns when the batch has combined runs).
fn cases_header(manoeuvring: bool) -> (String, &'static str) {
    if manoeuvring {
        (
            "file,rudder_deg,axis,direction,speed_mps,drift_deg,attack_deg,yaw_rate_rad_s,pitch_rate_rad_s\n".into(),
            ",0,0,0,0",
        )
    } else {
        ("file,rudder_deg,axis,direction,speed_mps\n".into(), "")
    }
}

/// The conventions `ground_truth.json` states.
const TRUTH_CONVENTIONS: &str = "SI units; body frame SNAME (x forward, y starboard, z down), origin CO at the hull's geometric centre; tau = [X Y Z K M N] about CO; velocity = body velocity relative to the water; tau_i = L_i nu_j + Q_i nu_j |nu_j|";

/// `ground_truth.json` in `dir`.
fn write_truth(dir: &Path, truth: &Truth) -> Result<()> {
    let mut json = serde_json::to_string_pretty(truth)
        .map_err(|e| crate::error::Error::format(dir, None, e.to_string()))?;
    json.push('\n');
    write_atomic(&dir.join("ground_truth.json"), json.as_bytes())
}

/// Write the combined-motion runs (files, `cases.csv` rows, truth) and return the true
/// derivatives.
fn write_combined(
    dir: &Path,
    opts: &SynthOptions,
    model: &DragModel,
    frame: &FrameMap,
    rng: &mut Rng,
    cases: &mut String,
    runs: &mut Vec<TruthRun>,
) -> Result<Vec<manoeuvring::TrueDerivative>> {
    let added_mass = hydrosim::added_mass::compute(
        &hydrosim::hull::Hull::default(),
        model.density,
        &hydrosim::added_mass::AddedMassSettings::default(),
    )
    .map_err(|e| crate::error::Error::invalid(dir, None, format!("added mass: {e}")))?;
    let derivatives = manoeuvring::true_derivatives(model, &added_mass.matrix);
    let plan = manoeuvring::plan();
    let layout = manoeuvring::Layout::plan(opts.seed, opts.realism.as_ref(), &plan);
    let (bad, component, factor) = layout.outlier;
    for (idx, run) in plan.iter().enumerate() {
        let tau_model = manoeuvring::true_force(model, &derivatives, run);
        let mut tau = measured(&tau_model, opts, rng);
        let mut outlier = None;
        if idx == bad {
            tau[component] *= factor;
            outlier = Some(format!(
                "{} x {factor:.3}",
                hydrosim::frame::FORCE_NAMES[component]
            ));
        }
        let q = layout.quirks(idx);
        let files = formats::write_run(rng, &run.name(), &q, tau, opts, frame, [0, 1, 2, 3, 4, 5]);
        for (f, text) in &files {
            write_atomic(&dir.join(f), text.as_bytes())?;
        }
        let file = files[0].0.clone();
        let m = run.motion;
        let (r, speed) = (run.rudder_deg, run.speed_mps);
        let _ = writeln!(
            cases,
            "{file},{r},x,-,{speed},{},{},{},{}",
            m.drift_deg, m.attack_deg, m.yaw_rate_rad_s, m.pitch_rate_rad_s
        );
        let nu = run.nu();
        runs.push(TruthRun {
            file,
            rudder_deg: r,
            axis: "x".into(),
            direction: "-".into(),
            speed_mps: speed,
            velocity: [nu[0], nu[1], nu[2]],
            tau_model,
            tau_written: tau,
            outlier,
            converged: !matches!(q.history, History::Oscillates | History::Drifts),
            history: opts.realism.as_ref().map(|_| q.history.name().to_string()),
            format: q.format.truth_name().into(),
            step: None,
            rates: Some([nu[3], nu[4], nu[5]]),
            motion: Some(m.describe()),
        });
    }
    Ok(derivatives)
}

/// The `batch.toml` of the synthetic batch.
pub const BATCH_TOML: &str = r#"# Batch configuration of the synthetic example batch (written by `hydrofit synth`).
# Every key has a default; see src/batch/config.rs for all of them.

# Fluid density, kg/m^3 (seawater).
density_kg_m3 = 1025.0

# cases.csv gives the inflow at the CFD inlet; the body velocity is its opposite.
velocity = "inflow"

# The CFD frame has y up (Fluent's usual set-up): body x = CFD x, body y = CFD z,
# body z = -CFD y. Its origin is at the nose, 0.6 m ahead of CO.
[frame]
body_x = "+x"
body_y = "+z"
body_z = "-y"
cfd_origin_m = [0.6, 0.0, 0.0]

# Report files print moments about the CFD origin (the nose). Force reports print their own
# centre in the 'Moments - Moment Center (...)' title, which is used for them.
[moments]
centre_m = [0.0, 0.0, 0.0]

[convergence]
window_fraction = 0.1
min_samples = 50
tolerance = 0.005
"#;
