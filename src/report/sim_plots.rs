//! Simulation plots: x-z path, x-y path, velocities and pitch against time.

use super::{bounds, padded};
use crate::error::Result;
use hydrosim::sim::Trajectory;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

type Series = Vec<(f64, f64)>;

/// One panel of the figure.
struct Panel {
    caption: &'static str,
    x_label: &'static str,
    y_label: &'static str,
    /// Named curves and their colours.
    curves: Vec<(&'static str, RGBColor, Series)>,
    /// Whether the y axis points down (depth).
    y_down: bool,
    /// Whether a metre is as long on both axes (the horizontal path: circles stay round).
    equal_aspect: bool,
}

fn range(s: &[Series], k: usize) -> (f64, f64) {
    bounds(s.iter().flatten().map(|p| if k == 0 { p.0 } else { p.1 }))
}

/// x-z path (depth down), x-y path, body velocities, pitch and roll.
fn panels(tr: &Trajectory) -> [Panel; 4] {
    let rows = &tr.rows;
    let curve = |f: &dyn Fn(&hydrosim::sim::Row) -> (f64, f64)| rows.iter().map(f).collect();
    [
        Panel {
            caption: "path in the x-z plane",
            x_label: "x [m]",
            y_label: "depth [m]",
            curves: vec![(
                "CO",
                BLUE,
                curve(&|r| (r.state.position_m[0], r.state.position_m[2])),
            )],
            y_down: true,
            equal_aspect: false,
        },
        Panel {
            caption: "path in the x-y plane",
            x_label: "x [m]",
            y_label: "y [m]",
            curves: vec![(
                "CO",
                BLUE,
                curve(&|r| (r.state.position_m[0], r.state.position_m[1])),
            )],
            y_down: false,
            equal_aspect: true,
        },
        Panel {
            caption: "body velocities",
            x_label: "t [s]",
            y_label: "[m/s]",
            curves: vec![
                ("u", BLUE, curve(&|r| (r.t, r.state.velocity[0]))),
                ("v", GREEN, curve(&|r| (r.t, r.state.velocity[1]))),
                ("w", RED, curve(&|r| (r.t, r.state.velocity[2]))),
            ],
            y_down: false,
            equal_aspect: false,
        },
        Panel {
            caption: "pitch and roll",
            x_label: "t [s]",
            y_label: "[deg]",
            curves: vec![
                ("pitch", BLUE, curve(&|r| (r.t, r.euler[1].to_degrees()))),
                ("roll", RED, curve(&|r| (r.t, r.euler[0].to_degrees()))),
            ],
            y_down: false,
            equal_aspect: false,
        },
    ]
}

/// Draw one panel into `cell`.
fn draw_panel(cell: &super::Area<'_>, p: Panel) -> super::Drawn {
    let ss: Vec<Series> = p.curves.iter().map(|s| s.2.clone()).collect();
    let (mut x0, mut x1) = range(&ss, 0);
    let (mut y0, mut y1) = range(&ss, 1);
    if p.equal_aspect {
        // The plotting area: the cell less the label areas, the caption and the margins.
        let (w, h) = cell.dim_in_pixel();
        let (pw, ph) = ((w as f64 - 90.0).max(1.0), (h as f64 - 85.0).max(1.0));
        let (dx, dy) = ((x1 - x0).max(1e-9), (y1 - y0).max(1e-9));
        let scale = (dx / pw).max(dy / ph);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        (x0, x1) = (cx - 0.5 * scale * pw, cx + 0.5 * scale * pw);
        (y0, y1) = (cy - 0.5 * scale * ph, cy + 0.5 * scale * ph);
    }
    let yr = padded(y0, y1);
    let yr = if p.y_down { yr.end..yr.start } else { yr };
    let mut c = ChartBuilder::on(cell)
        .caption(p.caption, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(padded(x0, x1), yr)?;
    c.configure_mesh()
        .x_desc(p.x_label)
        .y_desc(p.y_label)
        .draw()?;
    for (name, color, s) in p.curves {
        c.draw_series(LineSeries::new(s, color.stroke_width(2)))?
            .label(name)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// Four panels: x-z path (depth down), x-y path, body velocities, pitch and roll.
pub fn figure(tr: &Trajectory, title: &str, path: &Path) -> Result<PathBuf> {
    super::figure(path, (1600, 1100), title, 24, |root| {
        for (cell, panel) in root.split_evenly((2, 2)).iter().zip(panels(tr)) {
            draw_panel(cell, panel)?;
        }
        Ok(())
    })
}
