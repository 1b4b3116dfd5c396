//! The validation page's plots: a dive as depth, vertical speed, tilt and spin against time
//! with its phases shaded (tilt and spin from the swing-twist decomposition, which does not
//! jump near the vertical as Euler roll and pitch do); a turning circle with its advance,
//! transfer and tactical diameter marked; the dive's end depth against the RK4 step.

use super::{bounds, padded, Area, Drawn};
use crate::error::Result;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// A time series `(t, value)`.
pub type Series = Vec<(f64, f64)>;

/// A shaded phase: start and end time, s, and its name.
pub type Phase = (f64, f64, String);

fn panel(
    cell: &Area<'_>,
    caption: &str,
    y_label: &str,
    s: &Series,
    phases: &[Phase],
    down: bool,
) -> Drawn {
    let (x0, x1) = bounds(s.iter().map(|p| p.0));
    let (y0, y1) = bounds(s.iter().map(|p| p.1));
    let yr = padded(y0, y1);
    let yr = if down { yr.end..yr.start } else { yr };
    let (ylo, yhi) = (yr.start.min(yr.end), yr.start.max(yr.end));
    let mut c = ChartBuilder::on(cell)
        .caption(caption, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(padded(x0, x1), yr)?;
    c.configure_mesh().x_desc("t [s]").y_desc(y_label).draw()?;
    let shades = [RGBColor(230, 240, 255), RGBColor(255, 240, 225)];
    for (k, (a, b, name)) in phases.iter().enumerate() {
        let col = shades[k % 2];
        c.draw_series([Rectangle::new([(*a, ylo), (*b, yhi)], col.filled())])?;
        c.draw_series([Text::new(
            name.clone(),
            (*a, if down { ylo } else { yhi }),
            ("sans-serif", 13),
        )])?;
    }
    c.draw_series(LineSeries::new(s.iter().copied(), BLUE.stroke_width(2)))?;
    Ok(())
}

/// Depth, vertical speed (positive down), tilt and spin against time, phases shaded.
pub fn dive_figure(
    title: &str,
    [depth, speed, tilt, spin]: [&Series; 4],
    phases: &[Phase],
    path: &Path,
) -> Result<PathBuf> {
    super::figure(path, (1600, 1100), title, 24, |root| {
        let cells = root.split_evenly((2, 2));
        panel(&cells[0], "depth of CO", "depth [m]", depth, phases, true)?;
        panel(
            &cells[1],
            "vertical speed (down positive)",
            "[m/s]",
            speed,
            phases,
            false,
        )?;
        panel(
            &cells[2],
            "tilt of the body axis from horizontal (nose up positive)",
            "[deg]",
            tilt,
            phases,
            false,
        )?;
        panel(
            &cells[3],
            "spin about the body axis",
            "[deg]",
            spin,
            phases,
            false,
        )?;
        Ok(())
    })
}

/// Equal east and north ranges (padded) around `(north, east)` points, so that a circle looks
/// round.
fn square<'a>(
    points: impl Iterator<Item = &'a (f64, f64)> + Clone,
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (e0, e1) = bounds(points.clone().map(|p| p.1));
    let (n0, n1) = bounds(points.map(|p| p.0));
    let half = 0.5 * (e1 - e0).max(n1 - n0).max(1e-6);
    let (ce, cn) = (0.5 * (e0 + e1), 0.5 * (n0 + n1));
    (padded(ce - half, ce + half), padded(cn - half, cn + half))
}

/// A turning circle's path (north x, east y: east to the right) with marked points.
pub fn turn_figure(
    title: &str,
    path_xy: &Series,
    marks: &[(String, f64, f64)],
    path: &Path,
) -> Result<PathBuf> {
    super::figure(path, (1100, 1000), title, 24, |root| {
        let (east, north) = square(path_xy.iter());
        let mut c = ChartBuilder::on(root)
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(east, north)?;
        c.configure_mesh()
            .x_desc("east y [m]")
            .y_desc("north x [m]")
            .draw()?;
        c.draw_series(LineSeries::new(
            path_xy.iter().map(|p| (p.1, p.0)),
            BLUE.stroke_width(2),
        ))?;
        for (name, x, y) in marks {
            c.draw_series([Circle::new((*y, *x), 6, RED.filled())])?;
            c.draw_series([Text::new(name.clone(), (*y, *x), ("sans-serif", 16))])?;
        }
        Ok(())
    })
}

/// End depth against the RK4 step (failed runs marked at the finest step's depth).
pub fn step_figure(title: &str, scan: &[(f64, Option<f64>)], path: &Path) -> Result<PathBuf> {
    super::figure(path, (1100, 700), title, 22, |root| {
        let ok: Vec<(f64, f64)> = scan
            .iter()
            .filter_map(|(d, z)| z.map(|z| (d.log10(), z)))
            .collect();
        let (x0, x1) = bounds(scan.iter().map(|(d, _)| d.log10()));
        let (y0, y1) = bounds(ok.iter().map(|p| p.1));
        let mut c = ChartBuilder::on(root)
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(padded(x0, x1), padded(y0, y1))?;
        c.configure_mesh()
            .x_desc("log10 of the RK4 step [s]")
            .y_desc("end depth [m]")
            .draw()?;
        c.draw_series(LineSeries::new(ok.iter().copied(), BLUE.stroke_width(2)))?;
        c.draw_series(ok.iter().map(|p| Circle::new(*p, 5, BLUE.filled())))?;
        let y_fail = ok.first().map_or(0.0, |p| p.1);
        for (d, z) in scan {
            if z.is_none() {
                c.draw_series([Cross::new((d.log10(), y_fail), 8, RED.stroke_width(3))])?;
            }
        }
        Ok(())
    })
}

/// The colours of the Monte Carlos in band and path plots (every source, then the fitted
/// coefficients alone).
const BAND_COLOURS: [RGBColor; 2] = [RGBColor(60, 110, 200), RGBColor(220, 110, 20)];

/// One band: its name and, at each time `t` (s), the 5 % point, the median and the 95 %
/// point.
pub struct BandLines<'a> {
    /// Its name in the legend.
    pub name: &'a str,
    /// Times, s.
    pub t: &'a [f64],
    /// 5 % points.
    pub lo: &'a [f64],
    /// Medians.
    pub median: &'a [f64],
    /// 95 % points.
    pub hi: &'a [f64],
}

/// Bands against time: each band's 5-95 % region shaded and its median drawn, with a legend;
/// below, each band's 5 and 95 % points less its median (a narrow band is visible there).
/// `down`: the y axis of the upper panel grows downwards (depth).
pub fn band_figure(
    title: &str,
    y_label: &str,
    down: bool,
    bands: &[BandLines<'_>],
    path: &Path,
) -> Result<PathBuf> {
    super::figure(path, (1400, 1100), title, 24, |root| {
        let (upper, lower) = root.split_vertically(700);
        band_panel(&upper, y_label, down, bands, true)?;
        band_panel(
            &lower,
            &format!("{y_label} less the median"),
            false,
            bands,
            false,
        )
    })
}

/// One panel of [`band_figure`]: the bands as they are (`absolute`) or less their medians.
fn band_panel(
    cell: &Area<'_>,
    y_label: &str,
    down: bool,
    bands: &[BandLines<'_>],
    absolute: bool,
) -> Drawn {
    let shift = |b: &BandLines<'_>, i: usize| if absolute { 0.0 } else { b.median[i] };
    let (x0, x1) = bounds(bands.iter().flat_map(|b| b.t.iter().copied()));
    let (y0, y1) = bounds(bands.iter().flat_map(|b| {
        (0..b.t.len()).flat_map(move |i| [b.lo[i] - shift(b, i), b.hi[i] - shift(b, i)])
    }));
    let yr = padded(y0, y1);
    let yr = if down { yr.end..yr.start } else { yr };
    let mut c = ChartBuilder::on(cell)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(padded(x0, x1), yr)?;
    c.configure_mesh().x_desc("t [s]").y_desc(y_label).draw()?;
    for (k, b) in bands.iter().enumerate() {
        let col = BAND_COLOURS[k % 2];
        let n = b.t.len();
        let ring: Vec<(f64, f64)> = (0..n)
            .map(|i| (b.t[i], b.hi[i] - shift(b, i)))
            .chain((0..n).rev().map(|i| (b.t[i], b.lo[i] - shift(b, i))))
            .collect();
        c.draw_series([Polygon::new(ring, col.mix(0.25).filled())])?;
        c.draw_series(LineSeries::new(
            (0..n).map(|i| (b.t[i], b.median[i] - shift(b, i))),
            col.stroke_width(2),
        ))?
        .label(format!("{}: median, 5-95 % shaded", b.name))
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], col.stroke_width(3)));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// Paths (north x, east y: east to the right) of several draws per Monte Carlo.
pub fn paths_figure(title: &str, sets: &[(String, Vec<Series>)], path: &Path) -> Result<PathBuf> {
    super::figure(path, (1100, 1000), title, 24, |root| {
        let (east, north) = square(sets.iter().flat_map(|(_, s)| s.iter().flatten()));
        let mut c = ChartBuilder::on(root)
            .margin(15)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(east, north)?;
        c.configure_mesh()
            .x_desc("east y [m]")
            .y_desc("north x [m]")
            .draw()?;
        for (k, (name, paths)) in sets.iter().enumerate() {
            let col = BAND_COLOURS[k % 2];
            for (i, p) in paths.iter().enumerate() {
                let s = c.draw_series(LineSeries::new(
                    p.iter().map(|q| (q.1, q.0)),
                    col.mix(0.5).stroke_width(1),
                ))?;
                if i == 0 {
                    s.label(format!("{name}: {} draws", paths.len()))
                        .legend(move |(x, y)| {
                            PathElement::new([(x, y), (x + 20, y)], col.stroke_width(3))
                        });
                }
            }
        }
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        Ok(())
    })
}
