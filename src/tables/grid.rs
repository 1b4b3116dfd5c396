//! The grids of a buoyancy table: the default that fits the body (a fixed number of depth
//! intervals over the depths at which it is partly wet, whatever its size), the grids a user
//! gives (`--depth-m`, `--pitch-deg`, `--heel-deg`), and the cap on the number of poses with
//! the grid that would fit under it.

use hydrosim::table::GridAxis;

/// At least this many depth intervals span the depths from fully emerged to fully
/// submerged (`2 rb`, the body's bounding radius about CO) in the default grid.
pub const DEPTH_INTERVALS: f64 = 1000.0;

/// The most poses a table may have (depths x pitches x heels): a mesh table at this cap
/// takes about 45 s on two cores and peaks at 4.7 GB (the poses, their JSON and CSV),
/// measured; a hull table (three numbers a pose) has the same cap, about 16 s and 1.9 GB.
pub const MAX_POSES: f64 = 1.5e7;

/// A step of 1, 2 or 5 times a power of ten, held as its mantissa and decimal exponent so
/// that multiples of it are computed exactly as `k m / 10^-e` (0.001 is `1 / 1000`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct NiceStep {
    mantissa: f64,
    exponent: i32,
}

impl NiceStep {
    /// The largest 1-2-5 step not above `v` (> 0).
    fn floor(v: f64) -> Self {
        let exponent = v.log10().floor() as i32;
        let unit = 10f64.powi(exponent);
        let mantissa = [5.0, 2.0, 1.0]
            .into_iter()
            .find(|m| m * unit <= v * (1.0 + 1e-12))
            .unwrap_or(1.0);
        NiceStep { mantissa, exponent }
    }

    /// The smallest 1-2-5 step not below `v` (> 0).
    fn ceil(v: f64) -> Self {
        let exponent = v.log10().floor() as i32;
        let unit = 10f64.powi(exponent);
        match [1.0, 2.0, 5.0]
            .into_iter()
            .find(|m| m * unit >= v * (1.0 - 1e-12))
        {
            Some(mantissa) => NiceStep { mantissa, exponent },
            None => NiceStep {
                mantissa: 1.0,
                exponent: exponent + 1,
            },
        }
    }

    /// `k` steps, m.
    fn times(self, k: f64) -> f64 {
        if self.exponent < 0 {
            k * self.mantissa / 10f64.powi(-self.exponent)
        } else {
            k * self.mantissa * 10f64.powi(self.exponent)
        }
    }

    fn value(self) -> f64 {
        self.times(1.0)
    }
}

/// The default depth axis of a body of bounding radius `rb` (m, about CO): from fully
/// emerged to fully submerged at every attitude, at the largest 1-2-5 step that gives at
/// least [`DEPTH_INTERVALS`] intervals, the ends rounded out to whole steps. For the
/// report's robot (`rb` 0.604 m) that is 1 mm, -0.604 to 0.604 m; for a 150 m ship 0.2 m.
pub fn fitted_depth_axis(rb: f64) -> GridAxis {
    let step = NiceStep::floor((2.0 * rb / DEPTH_INTERVALS).max(1e-9));
    let end = step.times((rb / step.value()).ceil());
    GridAxis::new(-end, end, step.value())
}

/// The default pitch axis: -90 to 90 degrees at 1 (every body size).
pub fn default_pitch_axis() -> GridAxis {
    GridAxis::new(-90.0, 90.0, 1.0)
}

/// How many values a user's axis may have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisUse {
    /// Interpolated between its values (depth, pitch): at least two, `END > START`.
    Interpolated,
    /// Swept value by value (heel): `END == START` gives that one value.
    Listed,
}

/// The axis of `--NAME START END STEP` (`unit` for messages), or why it cannot be one: all
/// finite, `STEP > 0`, `END > START` (or equal for a [`AxisUse::Listed`] axis: one value),
/// every value within `limit` in size, at most [`MAX_POSES`] points.
pub fn user_axis(
    name: &str,
    v: &[f64],
    unit: &str,
    limit: f64,
    axis: AxisUse,
) -> Result<GridAxis, String> {
    let &[a, b, step] = v else {
        return Err(format!("--{name}: expected START END STEP, found {v:?}"));
    };
    let finite = a.is_finite() && b.is_finite() && step.is_finite();
    let (order_ok, order) = match axis {
        AxisUse::Interpolated => (
            b > a,
            "END > START (a table interpolates between two values at least)",
        ),
        AxisUse::Listed => (b >= a, "END >= START"),
    };
    if !finite || step <= 0.0 || !order_ok {
        return Err(format!(
            "--{name}: expected START END STEP with STEP > 0 and {order}, found {v:?}"
        ));
    }
    if b == a {
        return Ok(GridAxis {
            start: a,
            step,
            n: 1,
        });
    }
    if a.abs() > limit || b.abs() > limit {
        return Err(format!(
            "--{name}: expected values within +-{limit} {unit}, found {a} to {b}"
        ));
    }
    if (b - a) / step + 1.0 > MAX_POSES {
        return Err(format!(
            "--{name}: {:.3e} points from {a} to {b} {unit} at {step}, beyond the cap of {MAX_POSES:.1e} poses",
            (b - a) / step + 1.0
        ));
    }
    Ok(GridAxis::new(a, b, step))
}

/// Which grid options a command has, for the cap's advice.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GridOptions {
    /// `--depth-m` and `--pitch-deg` (a hull table).
    DepthPitch,
    /// `--depth-m`, `--pitch-deg` and `--heel-deg` (a mesh table).
    DepthPitchHeel,
}

/// Why a table of `depth x pitch x heels` poses is refused, with the depth step and the
/// pitch step that would bring it under [`MAX_POSES`] (and the heels' for a mesh), as
/// options to type; `Ok` under the cap. `cost` describes the cap's time and memory.
pub fn check_poses(
    depth: &GridAxis,
    pitch: &GridAxis,
    heels: usize,
    options: GridOptions,
    cost: &str,
) -> Result<(), String> {
    let poses = depth.n as f64 * pitch.n as f64 * heels as f64;
    if poses <= MAX_POSES {
        return Ok(());
    }
    let allowed_depths = (MAX_POSES / (pitch.n as f64 * heels as f64)).floor();
    let mut advice = Vec::new();
    if allowed_depths >= 2.0 {
        let span = depth.end() - depth.start;
        let step = NiceStep::ceil(span / (allowed_depths - 1.0)).value();
        let n = (span / step).round() + 1.0;
        advice.push(format!(
            "--depth-m {} {} {step} ({n} depths)",
            tidy(depth.start),
            tidy(depth.end())
        ));
    }
    let allowed_pitches = (MAX_POSES / (depth.n as f64 * heels as f64)).floor();
    if allowed_pitches >= 2.0 {
        let span = pitch.end() - pitch.start;
        let step = NiceStep::ceil(span / (allowed_pitches - 1.0)).value();
        advice.push(format!(
            "--pitch-deg {} {} {step} ({} pitches)",
            tidy(pitch.start),
            tidy(pitch.end()),
            (span / step).round() + 1.0
        ));
    }
    if options == GridOptions::DepthPitchHeel && heels > 1 {
        let allowed = (MAX_POSES / (depth.n as f64 * pitch.n as f64)).floor();
        advice.push(format!("a --heel-deg step giving at most {allowed} heels"));
    }
    let advice = if advice.is_empty() {
        "coarser --depth-m and --pitch-deg steps together".to_string()
    } else {
        advice.join(", or ")
    };
    let heels = match options {
        GridOptions::DepthPitch => String::new(),
        GridOptions::DepthPitchHeel => format!(" x {heels} heels"),
    };
    Err(format!(
        "the table has {} depths x {} pitches{heels} = {poses:.3e} poses, beyond the cap of {MAX_POSES:.1e} ({cost}): use {advice}",
        depth.n, pitch.n
    ))
}

/// A grid value as typed: rounded to 9 decimals (`0.6000000000000002` is 0.6).
fn tidy(v: f64) -> f64 {
    (v * 1e9).round() / 1e9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_depth_step_is_the_robots_millimetre_and_scales_with_the_body() {
        // The report's cylinder: 1.2 m x 0.1375 m, bounding radius sqrt(0.6^2 + 0.06875^2).
        let robot = fitted_depth_axis((0.36f64 + 0.06875 * 0.06875).sqrt());
        assert_eq!((robot.start, robot.step, robot.n), (-0.604, 0.001, 1209));
        let ship = fitted_depth_axis(153.0);
        assert_eq!((ship.step, ship.start, ship.n), (0.2, -153.0, 1531));
        let tiny = fitted_depth_axis(0.02);
        assert!(
            (tiny.step - 2e-5).abs() < 1e-18 && tiny.n == 2001,
            "{tiny:?}"
        );
    }

    #[test]
    fn nice_steps_round_to_one_two_five() {
        let f = |v| NiceStep::floor(v).value();
        let c = |v| NiceStep::ceil(v).value();
        assert_eq!(
            [f(0.0012), f(0.306), f(4.9), f(5.0), f(70.0)],
            [0.001, 0.2, 2.0, 5.0, 50.0]
        );
        assert_eq!(
            [c(0.0012), c(0.306), c(5.0), c(5.1), c(0.95)],
            [0.002, 0.5, 5.0, 10.0, 1.0]
        );
    }

    #[test]
    fn the_cap_names_a_grid_that_fits_under_it() {
        let depth = GridAxis::new(-153.0, 153.0, 0.001);
        let pitch = default_pitch_axis();
        let e = check_poses(&depth, &pitch, 1, GridOptions::DepthPitchHeel, "x").unwrap_err();
        assert!(e.contains("--depth-m -153 153 0.005 (61201 depths)"), "{e}");
        assert!(check_poses(
            &GridAxis::new(-153.0, 153.0, 0.005),
            &pitch,
            1,
            GridOptions::DepthPitch,
            "x"
        )
        .is_ok());
        let i = AxisUse::Interpolated;
        assert!(user_axis("depth-m", &[1.0, 0.0, 0.1], "m", 1e5, i).is_err());
        assert!(user_axis("depth-m", &[1.0, 1.0, 0.1], "m", 1e5, i).is_err());
        assert!(user_axis("depth-m", &[0.0, 1.0, f64::NAN], "m", 1e5, i).is_err());
        assert!(user_axis("pitch-deg", &[-200.0, 0.0, 1.0], "degrees", 180.0, i).is_err());
        assert!(user_axis("depth-m", &[0.0, 1e5, 1e-6], "m", 1e5, i).is_err());
        let one = user_axis(
            "heel-deg",
            &[180.0, 180.0, 1.0],
            "degrees",
            180.0,
            AxisUse::Listed,
        );
        assert_eq!(one.map(|a| (a.start, a.n)), Ok((180.0, 1)));
    }
}
