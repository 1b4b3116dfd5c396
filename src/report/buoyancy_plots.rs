//! Buoyancy plots: V, x_B and z_B over (depth, pitch) as heat maps, and as curves against the
//! depth at a few pitch angles; and the error plot of a cross-check.

use super::{bounds, padded};
use crate::error::Result;
use crate::tables::crosscheck::Report;
use hydrosim::table::BuoyancyTable;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Five-stop viridis approximation for t in [0, 1].
fn viridis(t: f64) -> RGBColor {
    const S: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } * 4.0;
    let k = (t.floor() as usize).min(3);
    let f = t - k as f64;
    let (a, b) = (S[k], S[k + 1]);
    let m = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

/// The table's three quantities with their labels.
fn quantities(t: &BuoyancyTable) -> [(&'static str, &Vec<f64>); 3] {
    [
        ("displaced volume [m^3]", &t.volume),
        ("x_B [m]", &t.xb),
        ("z_B [m]", &t.zb),
    ]
}

/// Heat maps of V, x_B, z_B (one figure, three panels).
pub fn heat_maps(t: &BuoyancyTable, path: &Path) -> Result<PathBuf> {
    super::figure(
        path,
        (1800, 700),
        &format!("buoyancy table of {} ({})", t.name(), "body frame, z down"),
        24,
        |root| {
            let nt = t.theta_deg.n;
            // Downsample depth to at most 300 cells.
            let step_i = (t.z0.n / 300).max(1);
            let names = quantities(t);
            for (cell, (name, v)) in root.split_evenly((1, 3)).iter().zip(names) {
                let (lo, hi) = bounds(v.iter().copied());
                let mut c = ChartBuilder::on(cell)
                    .caption(format!("{name}: {lo:.4} to {hi:.4}"), ("sans-serif", 16))
                    .margin(8)
                    .x_label_area_size(35)
                    .y_label_area_size(50)
                    .build_cartesian_2d(
                        t.theta_deg.start..t.theta_deg.end(),
                        t.z0.end()..t.z0.start,
                    )?;
                c.configure_mesh()
                    .x_desc("pitch [deg]")
                    .y_desc("depth of CO [m]")
                    .disable_mesh()
                    .draw()?;
                let span = (hi - lo).max(1e-300);
                let mut rects = Vec::new();
                let mut i = 0;
                while i + step_i < t.z0.n {
                    for j in 0..nt - 1 {
                        let val = v[i * nt + j];
                        rects.push(Rectangle::new(
                            [
                                (t.theta_deg.at(j), t.z0.at(i)),
                                (t.theta_deg.at(j + 1), t.z0.at(i + step_i)),
                            ],
                            viridis((val - lo) / span).filled(),
                        ));
                    }
                    i += step_i;
                }
                c.draw_series(rects)?;
            }
            Ok(())
        },
    )
}

/// V, x_B and z_B against depth at pitch 0, 30, 60 and 90 degrees (where in the grid).
pub fn curves(t: &BuoyancyTable, path: &Path) -> Result<PathBuf> {
    super::figure(
        path,
        (1800, 650),
        &format!("buoyancy of {} against depth", t.name()),
        24,
        |root| {
            let nt = t.theta_deg.n;
            let cols: Vec<(f64, usize)> = [0.0, 30.0, 60.0, 90.0]
                .iter()
                .filter_map(|&a| {
                    let k = ((a - t.theta_deg.start) / t.theta_deg.step).round();
                    (k >= 0.0 && (k as usize) < nt).then_some((a, k as usize))
                })
                .collect();
            let colors = [BLUE, RED, GREEN, BLACK];
            let names = quantities(t);
            for (cell, (name, v)) in root.split_evenly((1, 3)).iter().zip(names) {
                let (lo, hi) = bounds(v.iter().copied());
                let mut c = ChartBuilder::on(cell)
                    .caption(name, ("sans-serif", 16))
                    .margin(8)
                    .x_label_area_size(35)
                    .y_label_area_size(60)
                    .build_cartesian_2d(t.z0.start..t.z0.end(), padded(lo, hi))?;
                c.configure_mesh().x_desc("depth of CO [m]").draw()?;
                for (k, &(a, j)) in cols.iter().enumerate() {
                    let color = colors[k % 4];
                    c.draw_series(LineSeries::new(
                        (0..t.z0.n).map(|i| (t.z0.at(i), v[i * nt + j])),
                        color.stroke_width(2),
                    ))?
                    .label(format!("pitch {a} deg"))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                }
                c.configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .draw()?;
            }
            Ok(())
        },
    )
}

/// Errors of a cross-check per pose: volume (relative) and centre of buoyancy (m).
pub fn crosscheck(r: &Report, path: &Path) -> Result<PathBuf> {
    super::figure(path, (1400, 600), &r.what, 20, |root| {
        let scale =
            |p: &crate::tables::crosscheck::PoseCheck| r.volume_scale.unwrap_or(p.reference.volume);
        let ev: Vec<f64> = r
            .poses
            .iter()
            .map(|p| p.rel_volume_error(scale(p)))
            .collect();
        let ep: Vec<f64> = r
            .poses
            .iter()
            .map(|p| {
                if p.reference.volume > 1e-9 {
                    p.position_error()
                } else {
                    0.0
                }
            })
            .collect();
        let n = r.poses.len() as f64;
        for (cell, (name, e, tol)) in root.split_evenly((1, 2)).iter().zip([
            ("volume error (relative)", &ev, r.tolerance.volume_rel),
            ("centre of buoyancy error [m]", &ep, r.tolerance.position_m),
        ]) {
            let hi = e.iter().fold(tol, |a, &v| a.max(v));
            let mut c = ChartBuilder::on(cell)
                .caption(name, ("sans-serif", 16))
                .margin(8)
                .x_label_area_size(35)
                .y_label_area_size(70)
                .build_cartesian_2d(0.0..n, 0.0..hi * 1.1)?;
            c.configure_mesh().x_desc("pose").draw()?;
            c.draw_series(
                e.iter()
                    .enumerate()
                    .map(|(k, &v)| Circle::new((k as f64 + 0.5, v), 3, BLUE.filled())),
            )?;
            c.draw_series(LineSeries::new(
                vec![(0.0, tol), (n, tol)],
                RED.stroke_width(2),
            ))?
            .label("tolerance")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
            c.configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
        }
        Ok(())
    })
}
