//! The righting-arm curve: GZ against heel, the areas of the IS Code's area criteria shaded
//! (0 to 30 degrees, 30 to 40), the 0.2 m line of the GZ criterion and the initial slope GM.

use super::{bounds, padded};
use crate::error::Result;
use crate::tables::mesh::stability::GzPoint;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// GZ (m) against heel (degrees) of `curve`, with the upright `gm0` (m) as the tangent at
/// the origin, written to `path`.
pub fn gz(curve: &[GzPoint], gm0: f64, title: &str, path: &Path) -> Result<PathBuf> {
    super::figure(path, (1000, 650), title, 22, |root| {
        let pts: Vec<(f64, f64)> = curve
            .iter()
            .map(|p| (p.heel_rad.to_degrees(), p.gz_m))
            .collect();
        let (x0, x1) = bounds(pts.iter().map(|p| p.0));
        let (lo, hi) = bounds(pts.iter().map(|p| p.1).chain([0.0, 0.2]));
        let mut c = ChartBuilder::on(root)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1.max(x0 + 1.0), padded(lo, hi))?;
        c.configure_mesh()
            .x_desc("heel [deg]")
            .y_desc("GZ [m]")
            .draw()?;
        let shades = [(0.0, 30.0, BLUE.mix(0.2)), (30.0, 40.0, GREEN.mix(0.25))];
        for (a, b, colour) in shades {
            let mut band: Vec<(f64, f64)> = pts
                .iter()
                .copied()
                .filter(|p| p.0 >= a - 1e-9 && p.0 <= b + 1e-9)
                .collect();
            if band.len() >= 2 {
                let (first, last) = (band[0].0, band[band.len() - 1].0);
                band.extend([(last, 0.0), (first, 0.0)]);
                c.draw_series(std::iter::once(Polygon::new(band, colour.filled())))?
                    .label(format!("area {a}-{b} deg"))
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 20, y + 5)], colour.filled())
                    });
            }
        }
        c.draw_series(LineSeries::new(pts.iter().copied(), BLACK.stroke_width(2)))?
            .label("GZ")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        c.draw_series(LineSeries::new([(x0, 0.2), (x1, 0.2)], RED.stroke_width(1)))?
            .label("0.2 m (IS Code 2.2.2)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        // The tangent GM_0 phi, drawn until it leaves the chart.
        let end = if gm0 > 0.0 {
            x1.min((hi / gm0).to_degrees())
        } else {
            x1
        };
        c.draw_series(LineSeries::new(
            [(0.0, 0.0), (end, gm0 * end.to_radians())],
            BLUE.stroke_width(1),
        ))?
        .label("tangent GM_0 phi")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}
