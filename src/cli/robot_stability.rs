//! The report's robot on the surface, ballast empty and battery fully forward: its floating
//! position, GZ curve with free sinkage and trim, and the IS Code 2008 general criteria, as
//! a page of `hydrofit run` (`reports/stability/`).

use super::particulars::HULL_MESH;
use crate::tables::mesh::particulars::{self, Keel};
use crate::tables::mesh::stability::{self, GzPoint};
use crate::tables::mesh::Mesh;
use std::fmt::Write as _;
use std::path::Path;

/// The robot's condition and its curve.
struct Condition {
    mass_kg: f64,
    cog_m: [f64; 3],
    trim_rad: f64,
    draught_m: f64,
    kg_m: f64,
    gm0_m: f64,
    curve: Vec<GzPoint>,
}

/// The condition of `robot` with no ballast water and the battery at `battery_x` (m).
fn surface_condition(robot: &hydrosim::robot::Robot, battery_x: f64) -> Condition {
    let mp = robot.mass_properties(0.0, battery_x);
    let rho = robot.density_kg_m3;
    let tris = crate::tables::stl::mesh_hull(&robot.hull, HULL_MESH.0, HULL_MESH.1);
    let mesh = Mesh::from_triangles(&tris);
    let volume = mp.mass / rho;
    let heels: Vec<f64> = (0..=90).map(|k| f64::from(k).to_radians()).collect();
    let curve = stability::gz_curve(&mesh, volume, mp.cog, &heels, 0.0, true);
    let upright = curve[0];
    let trim = upright.trim_rad;
    let draught = upright.origin_depth_m + particulars::keel_depth(&mesh, trim, Keel::DeepestPoint);
    let p = particulars::at_draught(&mesh, draught, trim, Keel::DeepestPoint);
    let g_depth = depth_below_co(mp.cog, trim) + upright.origin_depth_m;
    let kg = draught - g_depth;
    Condition {
        mass_kg: mp.mass,
        cog_m: mp.cog,
        trim_rad: trim,
        draught_m: draught,
        kg_m: kg,
        gm0_m: p.kb_m + p.bm_t_m - kg,
        curve,
    }
}

/// World depth below CO of a body point at pitch `trim` (heel 0).
fn depth_below_co(p: [f64; 3], trim: f64) -> f64 {
    -trim.sin() * p[0] + trim.cos() * p[2]
}

/// One condition's section of the page.
fn section(s: &mut String, what: &str, c: &Condition, csv: &str, png: &str) {
    let _ = writeln!(
        s,
        "## {what}\n\n{:.3} kg, centre of gravity at x {:.4} m, z {:.4} m (body frame, CO origin, z down). It floats at a draught of {:.4} m (keel below the surface) with a trim of {:.2} degrees (nose up positive); KG {:.4} m above the keel, GM_0 {:.5} m.\n",
        c.mass_kg,
        c.cog_m[0],
        c.cog_m[2],
        c.draught_m,
        c.trim_rad.to_degrees(),
        c.kg_m,
        c.gm0_m
    );
    let slope = c.curve.get(1).map_or(0.0, |p| p.gz_m / p.heel_rad.sin());
    let mut gm = c.gm0_m;
    if c.trim_rad.abs() > 45f64.to_radians() {
        gm = slope;
        let _ = writeln!(
            s,
            "At this trim the robot stands on its nose: a heel (about the body's x axis) is then a turn about a nearly vertical axis, so the waterplane's GM_0 (about the horizontal axis) is not the curve's initial slope, {slope:.5} m, which the criteria below use; written for a ship floating near upright, they say little here.\n"
        );
    }
    if let Some(m) = c.curve.iter().max_by(|a, b| a.gz_m.total_cmp(&b.gz_m)) {
        let _ = writeln!(
            s,
            "Largest GZ {:.5} m at {:.0} degrees.\n",
            m.gz_m,
            m.heel_rad.to_degrees()
        );
    }
    let _ = writeln!(
        s,
        "| IS Code 2008, Part A 2.2 | value | at least | verdict |\n|---|---|---|---|"
    );
    for k in stability::is_code_criteria(&c.curve, gm) {
        let verdict = if k.passes() { "pass" } else { "fail" };
        let _ = writeln!(
            s,
            "| {} | {:.5} {} | {} | {verdict} |",
            k.name, k.value, k.unit, k.limit
        );
    }
    let _ = writeln!(s, "\nCurve: `{csv}`; plot: `{png}`.\n");
}

/// Write the page and each condition's curve (CSV, PNG) into `dir`: the battery retracted
/// (the report's level surface run) and at its forward stop, the ballast empty.
pub(super) fn write_page(dir: &Path) -> crate::Result<()> {
    let robot = hydrosim::robot::Robot::default();
    let md = dir.join("robot-surface.md");
    let cases = [
        (
            "battery-retracted",
            "Battery retracted",
            robot.battery_x_range_m[0],
        ),
        (
            "battery-forward",
            "Battery forward",
            robot.battery_x_range_m[1],
        ),
    ];
    let files: Vec<_> = cases
        .iter()
        .flat_map(|(stem, _, _)| {
            [
                dir.join(format!("{stem}-gz.csv")),
                dir.join(format!("{stem}-gz.png")),
            ]
        })
        .collect();
    let mut outs = vec![md.as_path()];
    outs.extend(files.iter().map(|p| p.as_path()));
    crate::io::plan_outputs(&outs)?;
    let mut s = String::from("# The robot on the surface: stability with the ballast empty\n\nThe report's robot (`hydrosim::robot::Robot` defaults) with no ballast water, its battery retracted and at its forward stop. Each GZ curve is at the condition's displacement with free sinkage and trim (`hydrofit stability`'s method, the hull meshed with 1440 facets around). The IS Code's criteria are written for ships; for a 17.5 kg robot whose righting arm is millimetres they are the nearest published standard, not a rule: what they show is how little it takes to heel it on the surface.\n\n");
    for (stem, what, x) in cases {
        let c = surface_condition(&robot, x);
        let (csv, png) = (format!("{stem}-gz.csv"), format!("{stem}-gz.png"));
        crate::io::write_atomic(
            &dir.join(&csv),
            super::stability::curve_csv(&c.curve).as_bytes(),
        )?;
        let title = format!("the robot on the surface, {}", what.to_lowercase());
        crate::report::stability_plots::gz(&c.curve, c.gm0_m, &title, &dir.join(&png))?;
        section(&mut s, what, &c, &csv, &png);
    }
    crate::io::write_atomic(&md, s.as_bytes())?;
    println!("surface stability of the robot: {}", md.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_floats_level_with_gm_the_cog_below_the_axis_and_nose_down_with_the_battery_forward(
    ) {
        let robot = hydrosim::robot::Robot::default();
        // Retracted: G on the axis' vertical 5 mm below it, level; a circular section's
        // metacentre is its centre, so GM_0 = r - KG = the CoG's depth below the axis.
        let c = surface_condition(&robot, robot.battery_x_range_m[0]);
        assert!(c.trim_rad.abs() < 1e-6, "{}", c.trim_rad);
        let below_axis = c.cog_m[2];
        assert!(
            (c.gm0_m - below_axis).abs() < 1e-4 * below_axis.max(1e-3),
            "{} {below_axis}",
            c.gm0_m
        );
        let slope = c.curve[1].gz_m / 1f64.to_radians().sin();
        assert!(
            (slope - c.gm0_m).abs() < 0.01 * c.gm0_m,
            "slope {slope}, GM_0 {}",
            c.gm0_m
        );
        // Forward: the bow goes down, far.
        let f = surface_condition(&robot, robot.battery_x_range_m[1]);
        eprintln!(
            "battery forward: trim {:.2} degrees, draught {:.4} m",
            f.trim_rad.to_degrees(),
            f.draught_m
        );
        assert!(
            f.trim_rad < -5f64.to_radians() && f.curve[0].gz_m.abs() < 1e-9,
            "{}",
            f.trim_rad
        );
    }
}
