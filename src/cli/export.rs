//! `hydrofit export`: a coefficient file in another simulator's format.

use crate::export::{self, Body, Target};
use std::path::PathBuf;

/// The target simulator, as the command line names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TargetArg {
    /// gz-sim's Hydrodynamics system, in a minimal model SDF.
    Gz,
    /// UUV Simulator's `fossen` hydrodynamic model, in a URDF.
    Uuv,
}

impl From<TargetArg> for Target {
    fn from(t: TargetArg) -> Self {
        match t {
            TargetArg::Gz => Target::Gz,
            TargetArg::Uuv => Target::Uuv,
        }
    }
}

/// Arguments of `hydrofit export`.
#[derive(Debug, Clone, clap::Args)]
pub struct ExportArgs {
    /// The target simulator.
    #[arg(long = "to", value_enum)]
    pub to: TargetArg,
    /// The coefficient file.
    pub coefficients: PathBuf,
    /// Rudder angle whose damping sets are exported, degrees (interpolated between the
    /// fitted angles).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub rudder: f64,
    /// A scenario whose [robot] gives the rigid body and hull (default: the report's robot).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Output file (SDF for gz, URDF for uuv).
    #[arg(short, long)]
    pub output: PathBuf,
}

impl ExportArgs {
    /// Reduce the file, write the target's file and print what was approximated.
    pub fn run(self) -> crate::Result<()> {
        let file = crate::simulate::read_coefficients(&self.coefficients)?;
        let robot = match &self.scenario {
            Some(p) => crate::simulate::load(p)?.0.robot,
            None => hydrosim::robot::Robot::default(),
        };
        let fossen = export::reduce(&file, self.rudder, Body::of(&robot), &self.coefficients)?;
        let target = Target::from(self.to);
        let out = export::export(target, &fossen, &self.coefficients.display().to_string());
        crate::io::write_atomic(&self.output, out.text.as_bytes())?;
        eprintln!(
            "export to {} at rudder {} deg; approximations (also in the file):",
            target.name(),
            self.rudder
        );
        for n in &out.notes {
            eprintln!("  - {n}");
        }
        println!("{}", self.output.display());
        Ok(())
    }
}
