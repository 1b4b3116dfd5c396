//! hydrosim embedded in a program of your own: load a scenario file (with the coefficient
//! file it names), run it, and read the trajectory. `cargo run -p hydrosim --example embed
//! [SCENARIO.toml]`; without an argument, the report's surface run at 20 N of thrust.

use hydrosim::Simulation;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/surface-rudder0.toml")
        });
    let sim = Simulation::load(&path)?;
    let trajectory = sim.run()?;
    let last = trajectory.rows.last().ok_or("no rows")?;
    // Body velocity [u v w p q r] (m/s, rad/s, SNAME); NED position of CO (m).
    println!(
        "{}: after {:.0} s, surge {:.3} m/s at depth {:.4} m, {:.1} m along",
        sim.scenario().name,
        last.t,
        last.state.velocity[0],
        last.state.depth_m(),
        last.state.position_m[0],
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    /// `cargo test` runs the example as it is.
    #[test]
    fn the_example_runs() {
        super::main().unwrap();
    }
}
