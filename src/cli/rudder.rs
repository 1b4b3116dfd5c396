//! `hydrofit rudder study`: candidate rudders flown with the fitted rudder model scaled to
//! each, with Monte Carlo bands, against the manoeuvring criteria.

use crate::rudder_study::candidates::Grid;
use crate::rudder_study::{CandidateSource, Options};
use std::path::PathBuf;

/// The default grid's areas, m^2: the present 28 cm^2, 5 and 9 times it.
pub const DEFAULT_AREA: &str = "0.0028:0.0252:3";
/// The default grid's aspect ratios: the present 0.571 and 1.5.
pub const DEFAULT_ASPECT: &str = "0.571,1.5";
/// The default grid's positions, body x m: the present aft one and the report's forward one.
pub const DEFAULT_POSITION: &str = "-0.6,0.6";
/// The default grid's stop angle, degrees: the default stall angle.
pub const DEFAULT_STOP: &str = "30";

/// Arguments of `hydrofit rudder`.
#[derive(Debug, Clone, clap::Args)]
pub struct RudderArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: RudderCommand,
}

/// The rudder commands.
#[derive(Debug, Clone, clap::Subcommand)]
pub enum RudderCommand {
    /// Fly candidate rudders (a candidates file, or a grid of areas, aspect ratios,
    /// positions and stop angles) through the turning circle at the stop angle, the 10/10
    /// zig-zag, the pull-out and straight running, with Monte Carlo bands; the smallest that
    /// meets the criteria (IMO MSC.137(76) by default) with the probability that it does.
    /// Writes rudder-study.md, candidates.csv, draws.csv and plots.
    Study(RudderStudyArgs),
}

/// Arguments of `hydrofit rudder study`.
#[derive(Debug, Clone, clap::Args)]
pub struct RudderStudyArgs {
    /// The coefficient file (default: the one the scenario names); it needs a fitted rudder
    /// model (`rudder`).
    #[arg(long)]
    pub coefficients: Option<PathBuf>,
    /// The surface scenario the manoeuvres start from (its robot, thrust, damping and
    /// present rudder).
    #[arg(long, default_value = "hydrosim/scenarios/surface-rudder0.toml")]
    pub scenario: PathBuf,
    /// A candidates file (TOML: `[criteria]` and `[[candidate]]` tables); instead of the grid.
    #[arg(long, conflicts_with_all = ["area", "aspect", "position", "stop_deg"])]
    pub candidates: Option<PathBuf>,
    /// Rudder areas, m^2: `first:last:count` or a list.
    #[arg(long, default_value = DEFAULT_AREA, value_parser = super::values::number_range)]
    pub area: super::values::Numbers,
    /// Aspect ratios span / chord, a list.
    #[arg(long, default_value = DEFAULT_ASPECT, value_parser = super::values::number_list)]
    pub aspect: super::values::Numbers,
    /// Body x of the rudder's centre of pressure, m (negative aft), a list.
    #[arg(long, default_value = DEFAULT_POSITION, allow_hyphen_values = true, value_parser = super::values::number_list)]
    pub position: super::values::Numbers,
    /// Stop angles, degrees, a list.
    #[arg(long, default_value = DEFAULT_STOP, value_parser = super::values::number_list)]
    pub stop_deg: super::values::Numbers,
    /// Monte Carlo draws per candidate (every candidate sees the same draws).
    #[arg(long, default_value_t = 100, value_parser = super::values::draws)]
    pub draws: usize,
    /// Seed of the Monte Carlo.
    #[arg(long, default_value_t = 2026)]
    pub seed: u64,
    /// Threads (default: the cores), 1 to 1024.
    #[arg(long, value_parser = super::values::threads)]
    pub threads: Option<usize>,
    /// Output folder.
    #[arg(short, long, default_value = "reports/rudder")]
    pub output: PathBuf,
}

impl RudderStudyArgs {
    /// The default grid's study of `scenario` with `draws` draws into `output`.
    pub fn default_grid(scenario: PathBuf, draws: usize, output: PathBuf) -> Self {
        use super::values::{number_list, number_range};
        let parsed = |r: Result<super::values::Numbers, String>| {
            r.unwrap_or(super::values::Numbers(Vec::new()))
        };
        RudderStudyArgs {
            coefficients: None,
            scenario,
            candidates: None,
            area: parsed(number_range(DEFAULT_AREA)),
            aspect: parsed(number_list(DEFAULT_ASPECT)),
            position: parsed(number_list(DEFAULT_POSITION)),
            stop_deg: parsed(number_list(DEFAULT_STOP)),
            draws,
            seed: 2026,
            threads: None,
            output,
        }
    }

    /// The study's options.
    pub fn options(&self) -> Options {
        let candidates = match &self.candidates {
            Some(p) => CandidateSource::File(p.clone()),
            None => CandidateSource::Grid(Grid {
                areas_m2: self.area.0.clone(),
                aspects: self.aspect.0.clone(),
                positions_x_m: self.position.0.clone(),
                stops_deg: self.stop_deg.0.clone(),
            }),
        };
        Options {
            coefficients: self.coefficients.clone(),
            scenario: self.scenario.clone(),
            candidates,
            output: self.output.clone(),
            draws: self.draws,
            seed: self.seed,
            threads: self
                .threads
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
            drawn: crate::rudder_study::Input::ALL.to_vec(),
        }
    }

    /// Run it and print the choice.
    pub fn run(self) -> crate::Result<()> {
        let o = self.options();
        let study = crate::rudder_study::study(&o)?;
        match study.chosen {
            Some(i) => {
                let v = &study.verdicts[i];
                println!(
                    "chosen rudder: {} (meets every criterion in {:.0} % of {} draws)",
                    v.candidate.name,
                    100.0 * v.probability,
                    study.draws
                );
            }
            None => println!("no candidate meets every criterion"),
        }
        println!("page {}", o.output.join("rudder-study.md").display());
        Ok(())
    }
}

impl RudderArgs {
    /// Run the subcommand.
    pub fn run(self) -> crate::Result<()> {
        match self.command {
            RudderCommand::Study(a) => a.run(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[test]
    fn the_default_grid_is_what_the_command_line_parses_by_default() {
        let cli = crate::cli::Cli::try_parse_from(["hydrofit", "rudder", "study"]).unwrap();
        let crate::cli::Command::Rudder(RudderArgs {
            command: RudderCommand::Study(parsed),
        }) = cli.command
        else {
            panic!("not parsed as rudder study");
        };
        let made = RudderStudyArgs::default_grid(
            parsed.scenario.clone(),
            parsed.draws,
            parsed.output.clone(),
        );
        assert_eq!(made.options().candidates, parsed.options().candidates);
        let CandidateSource::Grid(g) = made.options().candidates else {
            panic!("a grid");
        };
        assert_eq!(
            g.areas_m2.len() * g.aspects.len() * g.positions_x_m.len() * g.stops_deg.len(),
            12
        );
    }
}
