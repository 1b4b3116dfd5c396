//! The changes between two coefficient files against the rudder angle: each diagonal term's
//! change with +-2 standard errors of the change (blue: positive direction, red: negative;
//! a filled dot where the change is flagged).

use super::{bounds, figure, padded};
use crate::diff::{Diff, Term};
use crate::error::Result;
use hydrosim::frame::{Direction, VelocityAxis};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The figure, written to `path`.
pub fn changes_figure(d: &Diff, path: &Path) -> Result<PathBuf> {
    let title = "change of the diagonal terms against the rudder angle, +-2 se of the change (blue: + direction, red: -; filled: flagged)";
    figure(path, (1500, 800), title, 20, |root| {
        let cells = root.split_evenly((2, 3));
        for (row, term) in [Term::Linear, Term::Quadratic].into_iter().enumerate() {
            for axis in VelocityAxis::ALL {
                let cell = &cells[row * 3 + axis.index()];
                let pts: Vec<_> = d
                    .terms
                    .iter()
                    .filter(|t| {
                        t.term == term && t.set.axis == axis && t.component.index() == axis.index()
                    })
                    .collect();
                let (x0, x1) = bounds(pts.iter().map(|t| t.set.rudder_deg));
                let (y0, y1) = bounds(
                    pts.iter()
                        .flat_map(|t| [t.change - 2.0 * t.se_change, t.change + 2.0 * t.se_change])
                        .chain([0.0]),
                );
                let mut c = ChartBuilder::on(cell)
                    .caption(
                        format!("{}: {} from {axis}", term.symbol(), axis),
                        ("sans-serif", 15),
                    )
                    .margin(6)
                    .x_label_area_size(28)
                    .y_label_area_size(60)
                    .build_cartesian_2d(padded(x0, x1), padded(y0, y1))?;
                c.configure_mesh()
                    .x_desc("rudder [deg]")
                    .label_style(("sans-serif", 11))
                    .draw()?;
                c.draw_series(LineSeries::new(
                    [(x0 - 1.0, 0.0), (x1 + 1.0, 0.0)],
                    BLACK.mix(0.4),
                ))?;
                for dir in [Direction::Positive, Direction::Negative] {
                    let (color, shift) = if dir == Direction::Positive {
                        (BLUE, -0.1)
                    } else {
                        (RED, 0.1)
                    };
                    let mine = pts.iter().filter(|t| t.set.direction == dir);
                    c.draw_series(mine.clone().map(|t| {
                        let (x, y, e) = (t.set.rudder_deg + shift, t.change, 2.0 * t.se_change);
                        ErrorBar::new_vertical(x, y - e, y, y + e, color.filled(), 6)
                    }))?;
                    c.draw_series(mine.filter(|t| t.significant).map(|t| {
                        Circle::new((t.set.rudder_deg + shift, t.change), 5, color.filled())
                    }))?;
                }
            }
        }
        Ok(())
    })
}
