//! Fit-quality plots: per (rudder angle, axis, direction) the six components with data,
//! fitted curve, dropped points and residuals; an overview per rudder angle; and every
//! coefficient against the rudder angle with error bars (one standard error).

use super::{bounds, padded};
use crate::error::Result;
use hydrosim::coefficients::{CoefficientFile, FittedSet, NoiseModel, SetSource};
use hydrosim::frame::{Direction, VelocityAxis, FORCE_NAMES};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// (rudder angle, value, standard error).
type Bar = (f64, f64, f64);

const UNITS: [&str; 6] = ["N", "N", "N", "N m", "N m", "N m"];

/// The points a set was fitted from, as the fit recorded them: (nu_j, tau).
fn points(set: &FittedSet) -> Vec<(f64, [f64; 6])> {
    set.points.iter().map(|p| (p.nu, p.tau)).collect()
}

fn curve(set: &FittedSet, i: usize, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    (0..=60)
        .map(|k| {
            let v = lo + (hi - lo) * k as f64 / 60.0;
            (v, set.set.force(v)[i])
        })
        .collect()
}

fn is_dropped(set: &FittedSet, i: usize, nu: f64) -> bool {
    set.stats
        .get(i)
        .is_some_and(|st| st.dropped.iter().any(|d| d.nu == nu))
}

/// One figure for a set: six components, each with data + fit above and residuals below;
/// with a noise model the residual panels show its +-2 sigma band (orange).
pub fn set_figure(set: &FittedSet, noise: Option<&NoiseModel>, path: &Path) -> Result<PathBuf> {
    let pts = points(set);
    let title = format!(
        "rudder {} deg, velocity {} {} (source: {})",
        set.set.rudder_deg, set.set.axis, set.set.direction, set.source
    );
    super::figure(path, (1800, 1000), &title, 26, |root| {
        let span = pts
            .iter()
            .fold((0.0f64, 0.0f64), |a, p| (a.0.min(p.0), a.1.max(p.0)));
        for (i, cell) in root.split_evenly((2, 3)).iter().enumerate() {
            let h = cell.dim_in_pixel().1;
            let (top, bottom) = cell.split_vertically(h * 7 / 10);
            data_panel(&top, set, i, &pts, span)?;
            residual_panel(&bottom, set, i, &pts, noise, span)?;
        }
        Ok(())
    })
}

/// Component `i`: the points (dropped ones as red crosses) and the fitted curve over the
/// velocity span `(nmin, nmax)`.
fn data_panel(
    top: &super::Area<'_>,
    set: &FittedSet,
    i: usize,
    pts: &[(f64, [f64; 6])],
    (nmin, nmax): (f64, f64),
) -> super::Drawn {
    let ys: Vec<f64> = pts.iter().map(|p| p.1[i]).collect();
    let fit_line = curve(set, i, nmin, nmax);
    let (lo, hi) = bounds(ys.iter().copied().chain(fit_line.iter().map(|p| p.1)));
    let st = set.stats.get(i);
    let cap = match st {
        Some(s) => format!(
            "{}  L={:.3e} Q={:.3e}  R2={:.4}{}",
            FORCE_NAMES[i],
            set.set.linear[i],
            set.set.quadratic[i],
            s.r2,
            if s.noise_dominated { "  noise" } else { "" }
        ),
        None => format!("{} (copied)", FORCE_NAMES[i]),
    };
    let mut c = ChartBuilder::on(top)
        .caption(cap, ("sans-serif", 16))
        .margin(6)
        .x_label_area_size(20)
        .y_label_area_size(70)
        .build_cartesian_2d(padded(nmin, nmax), padded(lo, hi))?;
    c.configure_mesh()
        .y_desc(format!("{} [{}]", FORCE_NAMES[i], UNITS[i]))
        .label_style(("sans-serif", 12))
        .draw()?;
    c.draw_series(LineSeries::new(fit_line, BLUE.stroke_width(2)))?;
    c.draw_series(
        pts.iter()
            .filter(|p| !is_dropped(set, i, p.0))
            .map(|p| Circle::new((p.0, p.1[i]), 4, BLACK.filled())),
    )?;
    c.draw_series(
        pts.iter()
            .filter(|p| is_dropped(set, i, p.0))
            .map(|p| Cross::new((p.0, p.1[i]), 7, RED.stroke_width(3))),
    )?;
    Ok(())
}

/// Component `i`'s residuals, with the noise model's +-2 sigma band when there is one.
fn residual_panel(
    bottom: &super::Area<'_>,
    set: &FittedSet,
    i: usize,
    pts: &[(f64, [f64; 6])],
    noise: Option<&NoiseModel>,
    (nmin, nmax): (f64, f64),
) -> super::Drawn {
    let res: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| (p.0, p.1[i] - set.set.force(p.0)[i]))
        .collect();
    // +-2 sigma of the noise model along the fitted curve.
    let band: Vec<(f64, f64)> = noise
        .map(|m| {
            curve(set, i, nmin, nmax)
                .into_iter()
                .map(|(x, f)| (x, 2.0 * m.sigma(hydrosim::frame::ForceComponent::ALL[i], f)))
                .collect()
        })
        .unwrap_or_default();
    let rmax = res
        .iter()
        .map(|r| r.1.abs())
        .chain(band.iter().map(|b| b.1))
        .fold(1e-12f64, f64::max);
    let mut r = ChartBuilder::on(bottom)
        .margin(6)
        .x_label_area_size(28)
        .y_label_area_size(70)
        .build_cartesian_2d(padded(nmin, nmax), padded(-rmax, rmax))?;
    r.configure_mesh()
        .x_desc(format!("{} [m/s]", set.set.axis))
        .y_desc("residual")
        .label_style(("sans-serif", 11))
        .draw()?;
    r.draw_series(LineSeries::new(
        vec![(nmin, 0.0), (nmax, 0.0)],
        BLACK.mix(0.4),
    ))?;
    for sign in [1.0, -1.0] {
        r.draw_series(LineSeries::new(
            band.iter().map(|&(x, b)| (x, sign * b)),
            RGBColor(230, 120, 0).stroke_width(2),
        ))?;
    }
    r.draw_series(res.iter().map(|&(x, y)| {
        let color = if is_dropped(set, i, x) { RED } else { BLACK };
        Circle::new((x, y), 3, color.filled())
    }))?;
    Ok(())
}

/// Overview of one rudder angle: 3 axes x 6 components, both directions.
pub fn overview_figure(file: &CoefficientFile, rudder_deg: f64, path: &Path) -> Result<PathBuf> {
    super::figure(
        path,
        (2000, 1100),
        &format!("rudder {rudder_deg} deg: data and fits"),
        26,
        |root| {
            let cells = root.split_evenly((3, 6));
            for axis in VelocityAxis::ALL {
                let sets: Vec<&FittedSet> = file
                    .sets
                    .iter()
                    .filter(|s| s.set.rudder_deg == rudder_deg && s.set.axis == axis)
                    .collect();
                let pts: Vec<(f64, [f64; 6], bool)> = sets
                    .iter()
                    .flat_map(|s| {
                        points(s)
                            .into_iter()
                            .map(move |p| (p.0, p.1, s.source == SetSource::Cfd))
                    })
                    .collect();
                for i in 0..6 {
                    let cell = &cells[axis.index() * 6 + i];
                    let lines: Vec<Vec<(f64, f64)>> = sets
                        .iter()
                        .map(|s| {
                            let e = 1.5 * s.set.direction.sign();
                            curve(s, i, 0.0, e)
                        })
                        .collect();
                    let all = pts
                        .iter()
                        .map(|p| p.1[i])
                        .chain(lines.iter().flatten().map(|p| p.1));
                    let (lo, hi) = bounds(all);
                    let mut c = ChartBuilder::on(cell)
                        .caption(
                            format!("{} from {axis}", FORCE_NAMES[i]),
                            ("sans-serif", 14),
                        )
                        .margin(4)
                        .x_label_area_size(20)
                        .y_label_area_size(55)
                        .build_cartesian_2d(-1.6..1.6, padded(lo, hi))?;
                    c.configure_mesh().label_style(("sans-serif", 10)).draw()?;
                    for l in lines {
                        c.draw_series(LineSeries::new(l, BLUE.stroke_width(2)))?;
                    }
                    c.draw_series(
                        pts.iter()
                            .map(|p| Circle::new((p.0, p.1[i]), 3, BLACK.filled())),
                    )?;
                }
            }
            Ok(())
        },
    )
}

/// The rudder-angle axis of the coefficients' plot, degrees: the angles' range, or a degree
/// each side of a single angle, so that the directions' bars (drawn 0.1 degree either side)
/// stay on the plot.
fn rudder_axis(angles: &[f64]) -> (f64, f64) {
    let (a0, a1) = (
        angles.first().copied().unwrap_or(-10.0),
        angles.last().copied().unwrap_or(0.0),
    );
    if a1 - a0 < 1.0 {
        (a0 - 1.0, a1 + 1.0)
    } else {
        (a0, a1)
    }
}

/// Every coefficient of one axis against the rudder angle, with +-1 standard error bars.
pub fn rudder_figure(file: &CoefficientFile, axis: VelocityAxis, path: &Path) -> Result<PathBuf> {
    super::figure(path, (1800, 1000), &format!("coefficients from velocity {axis} against the rudder angle, +-1 se (blue: {axis} > 0, red: {axis} < 0)"), 24, |root| {
        let cells = root.split_evenly((2, 6));
        let angles = file.rudder_angles();
        let (a0, a1) = rudder_axis(&angles);
        for term in 0..2 {
            for i in 0..6 {
                let cell = &cells[term * 6 + i];
                let mut series: Vec<(Direction, Vec<Bar>)> = Vec::new();
                for dir in [Direction::Positive, Direction::Negative] {
                    let v: Vec<(f64, f64, f64)> = file
                        .sets
                        .iter()
                        .filter(|s| {
                            s.set.axis == axis
                                && s.set.direction == dir
                                && s.source == SetSource::Cfd
                        })
                        .map(|s| {
                            let val = if term == 0 {
                                s.set.linear[i]
                            } else {
                                s.set.quadratic[i]
                            };
                            let se = s.stats.get(i).map(|t| t.std_error[term]).unwrap_or(0.0);
                            (s.set.rudder_deg, val, se)
                        })
                        .collect();
                    series.push((dir, v));
                }
                let bars = series.iter().flat_map(|s| s.1.iter());
                let (lo, hi) = bounds(bars.flat_map(|p| [p.1 - p.2, p.1 + p.2]));
                let name = format!(
                    "{} {}{}",
                    if term == 0 { "L" } else { "Q" },
                    FORCE_NAMES[i],
                    axis
                );
                let mut c = ChartBuilder::on(cell)
                    .caption(name, ("sans-serif", 15))
                    .margin(5)
                    .x_label_area_size(25)
                    .y_label_area_size(60)
                    .build_cartesian_2d(padded(a0, a1), padded(lo, hi))?;
                c.configure_mesh()
                    .x_desc("rudder [deg]")
                    .x_labels(5)
                    .label_style(("sans-serif", 10))
                    .draw()?;
                for (dir, v) in &series {
                    let color = if *dir == Direction::Positive {
                        BLUE
                    } else {
                        RED
                    };
                    let shift = if *dir == Direction::Positive {
                        -0.1
                    } else {
                        0.1
                    };
                    c.draw_series(v.iter().map(|&(x, y, e)| {
                        ErrorBar::new_vertical(x + shift, y - e, y, y + e, color.filled(), 6)
                    }))?;
                    c.draw_series(LineSeries::new(
                        v.iter().map(|&(x, y, _)| (x + shift, y)),
                        color,
                    ))?;
                }
            }
        }
        Ok(())
    })
}

/// All fit plots of a batch into `dir`; returns the files written.
pub fn write_all(file: &CoefficientFile, dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for s in &file.sets {
        let name = format!(
            "fit_r{}_{}{}.png",
            s.set.rudder_deg,
            s.set.axis,
            if s.set.direction == Direction::Positive {
                "pos"
            } else {
                "neg"
            }
        );
        out.push(set_figure(s, file.noise_model.as_ref(), &dir.join(name))?);
    }
    for r in file.rudder_angles() {
        out.push(overview_figure(
            file,
            r,
            &dir.join(format!("overview_r{r}.png")),
        )?);
    }
    for axis in VelocityAxis::ALL {
        out.push(rudder_figure(
            file,
            axis,
            &dir.join(format!("coefficients_vs_rudder_{axis}.png")),
        )?);
    }
    if let Some(m) = &file.manoeuvring {
        out.extend(super::manoeuvring_plots::write_all(m, dir)?);
    }
    Ok(out)
}
