//! The tool commands: simulation, added mass, synthetic batches.

use super::layout::{file_name_of, Layout};
use super::values;
use crate::synth::{self, SynthOptions};
use hydrosim::added_mass::{AddedMassMethod, AddedMassSettings};
use std::path::{Path, PathBuf};

/// Key figures of one validation run, for the summary table.
pub(super) struct RunFigures {
    name: String,
    description: String,
    damping: String,
    deepest: f64,
    max_descent: f64,
    max_ascent: f64,
    end_depth: f64,
    end_pitch: f64,
    wall_s: f64,
    duration: f64,
}

pub(super) fn simulate(scenario: &Path, output: Option<PathBuf>) -> crate::Result<RunFigures> {
    let (s, m) = crate::simulate::load(scenario)?;
    let out = output.unwrap_or_else(|| {
        Layout::default()
            .sim()
            .join(format!("{}.csv", file_name_of(&s.name)))
    });
    let png = out.with_extension("png");
    crate::io::plan_outputs(&[&out, &png])?;
    let t0 = std::time::Instant::now();
    let tr = crate::simulate::run(scenario, &s, &m)?;
    let wall = t0.elapsed().as_secs_f64();
    crate::io::write_atomic(&out, crate::simulate::csv(&tr).as_bytes())?;
    crate::report::sim_plots::figure(&tr, &format!("{}: {}", s.name, s.description), &png)?;
    let last = tr
        .rows
        .last()
        .map(|r| (r.state.depth_m(), r.euler[1].to_degrees()))
        .unwrap_or_default();
    let deepest = tr
        .rows
        .iter()
        .map(|r| r.state.depth_m())
        .fold(f64::MIN, f64::max);
    println!(
        "{}: {} s simulated in {:.2} s ({} steps); deepest {:.3} m; end depth {:.4} m, pitch {:.2} deg\n  {}\n  {}",
        s.name,
        s.duration_s,
        wall,
        tr.steps,
        deepest,
        last.0,
        last.1,
        out.display(),
        png.display()
    );
    let rates = tr
        .rows
        .windows(2)
        .map(|w| (w[1].state.depth_m() - w[0].state.depth_m()) / (w[1].t - w[0].t));
    let (max_ascent, max_descent) = crate::report::bounds(rates);
    Ok(RunFigures {
        name: s.name.clone(),
        description: s.description.clone(),
        damping: format!("{:?}", s.damping).to_lowercase(),
        deepest,
        max_descent,
        max_ascent: -max_ascent,
        end_depth: last.0,
        end_pitch: last.1,
        wall_s: wall,
        duration: s.duration_s,
    })
}

pub(super) fn validation_markdown(runs: &[RunFigures]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from("# Validation runs\n\nThe report's cases (iterations 4 to 7), run by `hydrofit run` from `hydrosim/scenarios/`. Depths of CO in m (positive down), vertical speeds in m/s, pitch in degrees. The report's float settles at 0.057 m, level (figures 42 and 43). The surface runs' directional stability (the straight-line criterion and the eigenvalues of the simulator's linearisation) and their standard manoeuvres are in `reports/manoeuvres/manoeuvres.md`. It says whether the surface runs turn on circles set by the rudder (criterion positive: stable) or fall into loops whatever the rudder (negative: unstable).\n\n| scenario | damping | deepest | fastest descent | fastest ascent | end depth | end pitch | simulated s per wall s | what |\n|---|---|---|---|---|---|---|---|---|\n");
    for r in runs {
        let _ = writeln!(
            s,
            "| {} | {} | {:.3} | {:.3} | {:.3} | {:.4} | {:.2} | {:.0} | {} |",
            r.name,
            r.damping,
            r.deepest,
            r.max_descent,
            r.max_ascent,
            r.end_depth,
            r.end_pitch,
            r.duration / r.wall_s.max(1e-9),
            r.description
        );
    }
    s
}

/// `hydrofit added-mass`: the hull's added mass, printed as the fit report's table.
pub(super) fn added_mass(
    hull: Option<&Path>,
    settings: hydrosim::added_mass::AddedMassSettings,
    density: f64,
    output: Option<&Path>,
) -> crate::Result<()> {
    let h = crate::tables::read_hull(hull)?;
    let am = hydrosim::added_mass::compute(&h, density, &settings).map_err(|e| {
        crate::Error::invalid(hull.unwrap_or(Path::new("hull")), None, e.to_string())
    })?;
    print!("{}", crate::fit::report::added_mass_section(&am));
    if let Some(p) = output {
        let json = serde_json::to_string_pretty(&am).unwrap_or_default() + "\n";
        crate::io::write_atomic(p, json.as_bytes())?;
        println!("  {}", p.display());
    }
    Ok(())
}

/// `hydrofit synth`: the example batch (or a realistic campaign) with the noise scaled.
fn synth(a: &SynthArgs) -> crate::Result<()> {
    let mut d = if a.realistic {
        SynthOptions::realistic(a.seed)
    } else {
        SynthOptions::default()
    };
    if let Some(r) = d.realism.as_mut() {
        r.single_print_every = a.single_print_every;
        r.persistent = a.persistent;
    } else if a.single_print_every > 0 || a.persistent > 0 {
        return Err(crate::Error::invalid(
            &a.out_dir,
            None,
            "--single-print-every and --persistent need --realistic (the example's histories are fixed)",
        ));
    }
    let opts = SynthOptions {
        seed: a.seed,
        noise_rel: d.noise_rel * a.noise_scale,
        noise_abs_force: d.noise_abs_force * a.noise_scale,
        noise_abs_moment: d.noise_abs_moment * a.noise_scale,
        manoeuvring: a.manoeuvring,
        ..d
    };
    let t = synth::write_batch(&a.out_dir, &opts)?;
    println!(
        "wrote a synthetic batch of {} runs to {} (ground truth in ground_truth.json)",
        t.runs.len(),
        a.out_dir.display()
    );
    Ok(())
}

/// Arguments of `hydrofit added-mass`.
#[derive(Debug, Clone, clap::Args)]
pub struct AddedMassArgs {
    /// Hull TOML (default: the report's cylinder).
    #[arg(long)]
    pub hull: Option<PathBuf>,
    /// `panel` or `strip-theory`.
    #[arg(long, default_value = "panel", value_parser = parse_added_mass_method)]
    pub method: AddedMassMethod,
    /// Meridian panels of the panel method (16 to 4000); half as many are solved too.
    #[arg(long, default_value_t = hydrosim::panel::DEFAULT_PANELS, value_parser = parse_panels)]
    pub panels: usize,
    /// Water density, kg/m^3.
    #[arg(long, default_value_t = 1025.0, value_parser = values::density)]
    pub density: f64,
    /// Write the entry as JSON here.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

impl AddedMassArgs {
    /// Compute, print and optionally write the added mass.
    pub fn run(self) -> crate::Result<()> {
        added_mass(
            self.hull.as_deref(),
            AddedMassSettings {
                method: self.method,
                panels: self.panels,
            },
            self.density,
            self.output.as_deref(),
        )
    }
}

/// Arguments of `hydrofit simulate`.
#[derive(Debug, Clone, clap::Args)]
pub struct SimulateArgs {
    /// Scenario TOML (see hydrosim/scenarios/).
    pub scenario: PathBuf,
    /// Output CSV (default: reports/sim/<name>.csv; the PNG goes beside it).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

impl SimulateArgs {
    /// Run the scenario; trajectory CSV and PNG.
    pub fn run(self) -> crate::Result<()> {
        simulate(&self.scenario, self.output).map(|_| ())
    }
}

/// Arguments of `hydrofit manoeuvres`.
#[derive(Debug, Clone, clap::Args)]
pub struct ManoeuvresArgs {
    /// The base scenario: its robot, damping and thrust (default the surface run at
    /// rudder 0).
    #[arg(default_value = "hydrosim/scenarios/surface-rudder0.toml")]
    pub scenario: PathBuf,
    /// Output folder (default: reports/manoeuvres).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

impl ManoeuvresArgs {
    /// The standard set and its report.
    pub fn run(self) -> crate::Result<()> {
        let out = self
            .output
            .unwrap_or_else(|| Layout::default().manoeuvres());
        let md = crate::manoeuvres::run(&self.scenario, &out)?;
        println!("{md}\n  {}", out.join("manoeuvres.md").display());
        Ok(())
    }
}

/// Arguments of `hydrofit synth`.
#[derive(Debug, Clone, clap::Args)]
pub struct SynthArgs {
    /// Output folder.
    pub out_dir: PathBuf,
    /// PRNG seed.
    #[arg(long, default_value_t = SynthOptions::default().seed)]
    pub seed: u64,
    /// Multiply the measurement noise (relative part and floors) by this factor.
    #[arg(long, default_value_t = 1.0, value_parser = parse_noise_scale)]
    pub noise_scale: f64,
    /// A realistic campaign instead of the example: noise 0.3 % + 4 mN (2 mN m), a third
    /// of the runs stopped while oscillating, 2 drifting runs, 9 outliers (5 on cross
    /// terms whose true value is 0), shuffled report-file columns.
    #[arg(long)]
    pub realistic: bool,
    /// Add 60 combined-motion runs (drift and angle of attack to 12 degrees, yaw and pitch
    /// rates to 0.3 rad/s, at 0.6 and 1.2 m/s) from documented manoeuvring derivatives,
    /// one with an outlier; their truth is in ground_truth.json's `derivatives`.
    #[arg(long)]
    pub manoeuvring: bool,
    /// With --realistic: every N-th run (manifest order) is a force report printed once at
    /// the end, as `report forces` writes it (0: none).
    #[arg(long, default_value_t = 0)]
    pub single_print_every: usize,
    /// With --realistic: this many runs oscillate to the end without decaying (2 % of each
    /// component, periods of 100 to 250 iterations).
    #[arg(long, default_value_t = 0)]
    pub persistent: usize,
    /// Write into a folder that already holds files (they may be replaced).
    #[arg(long)]
    pub force: bool,
}

impl SynthArgs {
    /// Write the batch (into an empty or new folder unless `--force`).
    pub fn run(self) -> crate::Result<()> {
        let occupied = std::fs::read_dir(&self.out_dir).is_ok_and(|mut d| d.next().is_some());
        if occupied && !self.force {
            return Err(crate::Error::invalid(
                &self.out_dir,
                None,
                "expected an empty or new folder for the synthetic batch (it would replace cases.csv, batch.toml and run files there); pass --force to write into it",
            ));
        }
        synth(&self)
    }
}

/// `--method` of `added-mass`.
fn parse_added_mass_method(s: &str) -> Result<AddedMassMethod, String> {
    match s {
        "panel" => Ok(AddedMassMethod::Panel),
        "strip-theory" => Ok(AddedMassMethod::StripTheory),
        _ => Err(format!("expected panel or strip-theory, found '{s}'")),
    }
}

/// `--panels` of `added-mass`: [`hydrosim::panel::MIN_PANELS`] to
/// [`hydrosim::panel::MAX_PANELS`].
fn parse_panels(s: &str) -> Result<usize, String> {
    use hydrosim::panel::{MAX_PANELS, MIN_PANELS};
    match s.parse::<usize>() {
        Ok(n) if (MIN_PANELS..=MAX_PANELS).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a whole number from {MIN_PANELS} to {MAX_PANELS}, found '{s}'"
        )),
    }
}

/// `--noise-scale`: a factor from 0 to 1000 of the campaign's realistic noise (beyond it
/// the noise is larger than any force it would hide).
fn parse_noise_scale(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|e| format!("{e}: expected a number, found '{s}'"))?;
    if (0.0..=1000.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!(
            "expected a factor from 0 to 1000 of the realistic noise, found {v:?}"
        ))
    }
}
