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
    /// PythonVehicleSimulator: a vehicle class (Python module) its main loop flies.
    Pvs,
    /// Stonefish: a scenario with the robot as a dynamic cylinder and its drag overrides.
    Stonefish,
}

impl From<TargetArg> for Target {
    fn from(t: TargetArg) -> Self {
        match t {
            TargetArg::Gz => Target::Gz,
            TargetArg::Uuv => Target::Uuv,
            TargetArg::Pvs => Target::Pvs,
            TargetArg::Stonefish => Target::Stonefish,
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
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = super::values::finite)]
    pub rudder: f64,
    /// A scenario whose [robot] gives the rigid body and hull (default: the report's robot).
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// The speed at which a drag law unlike the fitted one is matched to it (Stonefish's
    /// is cubic in the speed), m/s.
    #[arg(long, default_value_t = 1.0, value_parser = super::values::matching_speed)]
    pub speed: f64,
    /// Ballast water in the tank, litres (within the robot's capacity): part of the mass.
    #[arg(long, default_value_t = 0.0, value_parser = super::values::non_negative)]
    pub ballast_l: f64,
    /// Output file (SDF for gz, URDF for uuv, a Python module for pvs, a scenario XML for
    /// stonefish).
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
        if self.ballast_l > robot.ballast_capacity_l {
            return Err(crate::error::Error::invalid(
                self.scenario
                    .as_deref()
                    .unwrap_or(std::path::Path::new("--ballast-l")),
                None,
                format!(
                    "--ballast-l {} is more than the tank's {} litres",
                    self.ballast_l, robot.ballast_capacity_l
                ),
            ));
        }
        let body = Body::of(&robot, self.ballast_l);
        let fossen = export::reduce(&file, self.rudder, body, &self.coefficients)?;
        let target = Target::from(self.to);
        let options = export::Options {
            thruster_m: robot.thruster_position_m,
            speed_mps: self.speed,
        };
        let out = export::export(
            target,
            &fossen,
            &self.coefficients.display().to_string(),
            options,
        );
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
