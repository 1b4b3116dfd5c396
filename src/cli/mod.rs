//! The command line: one argument type per command (clap derive), each with its `run`
//! ([`pipeline`]: run, ingest, fit; [`hydrostatics`]: buoyancy, cross-check, equilibrium;
//! [`tools`]: added mass, simulate, manoeuvres, synth), and a short dispatch; `run` reuses
//! the others. [`Layout`] knows where outputs go. `main.rs` only parses and calls [`run`].

mod diff;
mod export;
mod hydrostatics;
mod layout;
mod mesh_check;
mod particulars;
mod pipeline;
mod refit;
mod robot_stability;
mod rudder;
mod stability;
mod tools;
mod validate;
mod values;

pub use diff::DiffArgs;
pub use export::{ExportArgs, TargetArg};
pub use hydrostatics::{BuoyancyArgs, CrosscheckArgs, EquilibriumArgs};
pub use layout::Layout;
pub use mesh_check::MeshCheckArgs;
pub use particulars::HydrostaticsArgs;
pub use pipeline::{run_table, summary, FitArgs, IngestArgs, RunArgs, REALISTIC_SEED};
pub use refit::{RefitArgs, ReplaceArg};
pub use rudder::{RudderArgs, RudderCommand, RudderStudyArgs};
pub use stability::StabilityArgs;
pub use tools::{AddedMassArgs, ManoeuvresArgs, SimulateArgs, SynthArgs};
pub use validate::ValidateArgs;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// hydrofit: CFD results to hydrodynamic coefficients, buoyancy tables and simulations.
#[derive(Debug, Parser)]
#[command(author, version, about)]
pub struct Cli {
    /// No progress bars (they are drawn on stderr only when it is a terminal).
    #[arg(long, global = true)]
    pub quiet: bool,
    /// Parse every run and fit every batch afresh: neither read nor write the cache.
    #[arg(long, global = true)]
    pub no_cache: bool,
    /// The cache of extracted runs and fits (keyed by the files' SHA-256, the settings and
    /// the build; an entry that is not trusted is ignored and rewritten).
    #[arg(long, global = true, default_value = ".hydrofit-cache")]
    pub cache_dir: std::path::PathBuf,
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the main job on the bundled example batch (cfd_results/example): ingest, write
    /// the samples table, fit the coefficients (coefficients/<batch>.json), write the fit
    /// report and plots, the default buoyancy table with its plots, the mesh of the default
    /// hull and its cross-check, and run the validation scenarios.
    Run(RunArgs),
    /// Read a CFD batch folder, print a summary and write the samples table (CSV).
    Ingest(IngestArgs),
    /// Ingest a batch and fit the damping coefficients; write the coefficient file and the
    /// Markdown fit report.
    Fit(FitArgs),
    /// Buoyancy lookup table (displaced volume, centre of buoyancy) over depth and pitch: by
    /// quadrature of a hull, or by the sweep over a closed STL mesh (then also heel,
    /// waterplane area and centre of flotation); JSON for hydrosim and CSV beside it, plots.
    Buoyancy(BuoyancyArgs),
    /// Cross-check any two of the quadrature (--hull, default the report's cylinder), a mesh
    /// (--stl) and CAD measurements (--cad); exits with code 1 when a pose is beyond
    /// tolerance. CAD is the reference when given, else the mesh.
    Crosscheck(CrosscheckArgs),
    /// Floating equilibrium (depth of CO and trim) for a mass and centre of gravity, of a
    /// hull by quadrature or of a closed STL mesh by clipping.
    Equilibrium(EquilibriumArgs),
    /// Hydrostatic particulars of a hull or a closed STL mesh at a draught or a
    /// displacement (waterline length and beam, wetted surface, C_B, C_M, LCB, KB, waterplane
    /// area, LCF, BM_T, BM_L, TPC; GM_T, GM_L and MCT for a KG), and curves against draught.
    Hydrostatics(HydrostaticsArgs),
    /// The righting-arm (GZ) curve of a hull or a closed STL mesh at the displacement of an
    /// upright condition (free sinkage and trim) for a KG, and the IS Code 2008 general
    /// intact-stability criteria; the curve as CSV.
    Stability(StabilityArgs),
    /// Check a CAD export (STL) as the mesh commands load it: vertices welded within a
    /// tolerance relative to its size, slivers and repeated facets dropped, crossings
    /// accepted when their effect on the enclosed volume is below 0.1 % of it; the report.
    MeshCheck(MeshCheckArgs),
    /// Added mass of a hull from its geometry: the potential-flow panel method (default) at
    /// two panel counts with the estimated error, or strip theory; optionally as JSON (the
    /// coefficient file's `added_mass` entry).
    AddedMass(AddedMassArgs),
    /// Run a scenario with hydrosim: trajectory CSV and plots.
    Simulate(SimulateArgs),
    /// The standard manoeuvres (ITTC) of a surface scenario: turning circles, zig-zags, a
    /// pull-out and closed-loop heading changes; their numbers (manoeuvres.md), CSVs and PNGs.
    Manoeuvres(ManoeuvresArgs),
    /// Write a synthetic batch in real Fluent formats from the documented ground truth.
    Synth(SynthArgs),
    /// A coefficient file in another simulator's format (gz-sim's Hydrodynamics system in
    /// a model SDF, UUV Simulator's fossen model in a URDF), at one rudder angle, with every
    /// approximation printed and written into the file.
    Export(ExportArgs),
    /// Two coefficient files compared in units of their standard errors: per term the old
    /// and new value, the change, its z (with the correlation of the fits' shared points)
    /// and a family-wise flag; sets added and removed, noise model and added mass; Markdown
    /// on stdout (JSON with --json), a PNG with --plots.
    Diff(DiffArgs),
    /// Fit a new CFD batch together with the points of a previous coefficient file: new
    /// sets added, new speeds joined to their sets, repeats replaced (--replace newer,
    /// [refit] replaces) or fitted beside agreeing originals, the noise model re-estimated
    /// over the union, unchanged sets copied as they were; writes the file and its report and
    /// prints the diff against the previous file.
    Refit(RefitArgs),
    /// The report's validation cases as checks with verdicts, the Monte Carlo over the fitted
    /// covariance and the model-form ranges, sensitivity, and which CFD runs would shrink the
    /// uncertainty most; writes reports/validation/
    Validate(ValidateArgs),
    /// The rudder decided: candidate rudders flown with the rudder model fitted from the
    /// batch, with Monte Carlo bands, against the manoeuvring criteria; writes
    /// reports/rudder/
    Rudder(RudderArgs),
}

impl Command {
    /// Run the command.
    pub fn run(self) -> crate::Result<()> {
        match self {
            Command::Run(a) => a.run(),
            Command::Ingest(a) => a.run(),
            Command::Fit(a) => a.run(),
            Command::Buoyancy(a) => a.run(),
            Command::Crosscheck(a) => a.run(),
            Command::Equilibrium(a) => a.run(),
            Command::Hydrostatics(a) => a.run(),
            Command::Stability(a) => a.run(),
            Command::MeshCheck(a) => a.run(),
            Command::AddedMass(a) => a.run(),
            Command::Simulate(a) => a.run(),
            Command::Manoeuvres(a) => a.run(),
            Command::Synth(a) => a.run(),
            Command::Export(a) => a.run(),
            Command::Diff(a) => a.run(),
            Command::Validate(a) => a.run(),
            Command::Refit(a) => a.run(),
            Command::Rudder(a) => a.run(),
        }
    }
}

/// Run a parsed command line; errors are printed to stderr with a non-zero exit code.
pub fn run(cli: Cli) -> ExitCode {
    // Every command but `run` is all or nothing: its outputs are renamed into place only when
    // it succeeds. `run` is a sequence of jobs, each atomic, whose later steps read what the
    // earlier ones wrote. Every command refuses to write over what it reads.
    if !cli.no_cache {
        // A cache folder that is something else (a file, a FIFO, /dev/null) is refused, not
        // taken as "no cache".
        if let Err(e) = crate::batch::cache::check_dir(&cli.cache_dir) {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    }
    let context = crate::io::Context {
        defer: !matches!(cli.command, Command::Run(_)),
        progress: !cli.quiet,
        cache_dir: (!cli.no_cache).then(|| cli.cache_dir.clone()),
    };
    match crate::io::guarded(context, || cli.command.run()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if matches!(e.kind, crate::ErrorKind::CheckFailed(_)) => {
            eprintln!("check failed: {e}");
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
