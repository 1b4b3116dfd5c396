//! The rudder study's plots: a result against rudder area, one curve per family of candidates
//! (aspect ratio, position and stop), with its 5-95 % band and the criterion as a line.

use super::{bounds, padded, Drawn};
use crate::error::Result;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One candidate's point on a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AreaPoint {
    /// Rudder area, cm^2.
    pub area_cm2: f64,
    /// The nominal flight's value.
    pub nominal: f64,
    /// The draws' 5 and 95 % points.
    pub p90: [f64; 2],
}

/// The candidates of one family, by area.
#[derive(Debug, Clone, PartialEq)]
pub struct AreaCurve {
    /// The family's name (what its candidates share).
    pub name: String,
    /// Its points, by area.
    pub points: Vec<AreaPoint>,
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
];

/// `y_label` against rudder area: each curve's nominal values joined, its 5-95 % band
/// shaded, and the criterion `limit` (if any) as a red line.
pub fn against_area(
    title: &str,
    y_label: &str,
    curves: &[AreaCurve],
    limit: Option<f64>,
    path: &Path,
) -> Result<PathBuf> {
    super::figure(path, (1200, 800), title, 22, |root| {
        draw(root, y_label, curves, limit)
    })
}

fn draw(root: &super::Area<'_>, y_label: &str, curves: &[AreaCurve], limit: Option<f64>) -> Drawn {
    let pts = || curves.iter().flat_map(|c| c.points.iter());
    let (x0, x1) = bounds(pts().map(|p| p.area_cm2));
    let finite = |v: f64| v.is_finite().then_some(v);
    let (y0, y1) = bounds(
        pts()
            .flat_map(|p| [p.nominal, p.p90[0], p.p90[1]])
            .chain(limit)
            .filter_map(finite),
    );
    let mut c = ChartBuilder::on(root)
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(padded(x0, x1), padded(y0, y1))?;
    c.configure_mesh()
        .x_desc("rudder area [cm^2]")
        .y_desc(y_label)
        .draw()?;
    for (k, curve) in curves.iter().enumerate() {
        let col = COLOURS[k % COLOURS.len()];
        let ok: Vec<&AreaPoint> = curve
            .points
            .iter()
            .filter(|p| p.p90.iter().all(|v| v.is_finite()))
            .collect();
        if ok.len() > 1 {
            let ring: Vec<(f64, f64)> = ok
                .iter()
                .map(|p| (p.area_cm2, p.p90[1]))
                .chain(ok.iter().rev().map(|p| (p.area_cm2, p.p90[0])))
                .collect();
            c.draw_series([Polygon::new(ring, col.mix(0.2).filled())])?;
        }
        for p in &ok {
            c.draw_series([PathElement::new(
                [(p.area_cm2, p.p90[0]), (p.area_cm2, p.p90[1])],
                col.stroke_width(1),
            )])?;
        }
        // The nominal values joined between neighbours only: a candidate whose result is
        // undefined (a turn that never reaches 180 degrees) breaks the line.
        let runs: Vec<Vec<(f64, f64)>> = curve
            .points
            .split(|p| !p.nominal.is_finite())
            .filter(|r| !r.is_empty())
            .map(|r| r.iter().map(|p| (p.area_cm2, p.nominal)).collect())
            .collect();
        for (k, run) in runs.iter().enumerate() {
            let s = c.draw_series(LineSeries::new(run.clone(), col.stroke_width(2)))?;
            if k == 0 {
                s.label(format!("{}: nominal, 5-95 % shaded", curve.name))
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], col.stroke_width(3))
                    });
            }
            c.draw_series(run.iter().map(|&q| Circle::new(q, 4, col.filled())))?;
        }
    }
    if let Some(l) = limit.filter(|l| l.is_finite()) {
        let (a, b) = (padded(x0, x1).start, padded(x0, x1).end);
        c.draw_series([PathElement::new([(a, l), (b, l)], RED.stroke_width(2))])?
            .label(format!("criterion {l:.3}"))
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], RED.stroke_width(3)));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}
