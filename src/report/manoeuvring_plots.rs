//! Plots of the manoeuvring fit: per plane, one panel per fitted component and term, the
//! partial residuals of the combined runs against the term's regressor with the fitted
//! line; dropped runs as red crosses.

use super::{bounds, padded};
use crate::error::Result;
use hydrosim::coefficients::manoeuvring::{DerivativeFit, Manoeuvring, PlaneFit, Regressor};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// `(regressor, partial residual, dropped)` of every run of the plane whose regressor is
/// not 0: `tau - single_axis` less the other fitted terms.
fn partial_residuals(
    m: &Manoeuvring,
    p: &PlaneFit,
    d: &DerivativeFit,
    k: usize,
) -> Vec<(f64, f64, bool)> {
    let i = d.component.index();
    let t = d.terms[k];
    m.points
        .iter()
        .filter(|pt| pt.plane == p.plane && t.value(pt.nu) != 0.0)
        .map(|pt| {
            let others: f64 = d
                .terms
                .iter()
                .zip(&d.values)
                .enumerate()
                .filter(|(j, _)| *j != k)
                .map(|(_, (r, v))| v * r.value(pt.nu))
                .sum();
            let dropped = d.dropped.iter().any(|r| r.run == pt.run);
            (
                t.value(pt.nu),
                pt.tau[i] - pt.single_axis[i] - others,
                dropped,
            )
        })
        .collect()
}

/// One panel: component `d` on its term `k`.
fn panel(
    area: &super::Area<'_>,
    m: &Manoeuvring,
    p: &PlaneFit,
    d: &DerivativeFit,
    k: usize,
) -> super::Drawn {
    let pts = partial_residuals(m, p, d, k);
    let t: Regressor = d.terms[k];
    let (xlo, xhi) = bounds(pts.iter().map(|q| q.0).chain([0.0]));
    let line = [(xlo, d.values[k] * xlo), (xhi, d.values[k] * xhi)];
    let (ylo, yhi) = bounds(pts.iter().map(|q| q.1).chain(line.iter().map(|q| q.1)));
    let unit = d.component.kind().unit();
    let cap = format!(
        "{} on {}: {:.4} +- {:.4} {}",
        d.component.name(),
        t.name(),
        d.values[k],
        d.std_error[k],
        t.unit(d.component)
    );
    let mut c = ChartBuilder::on(area)
        .caption(cap, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(70)
        .build_cartesian_2d(padded(xlo, xhi), padded(ylo, yhi))?;
    c.configure_mesh()
        .x_desc(t.name())
        .y_desc(format!("{} increment [{unit}]", d.component.name()))
        .label_style(("sans-serif", 12))
        .draw()?;
    c.draw_series(LineSeries::new(line, BLUE.stroke_width(2)))?;
    c.draw_series(
        pts.iter()
            .filter(|q| !q.2)
            .map(|q| Circle::new((q.0, q.1), 4, BLACK.filled())),
    )?;
    c.draw_series(
        pts.iter()
            .filter(|q| q.2)
            .map(|q| Cross::new((q.0, q.1), 7, RED.stroke_width(3))),
    )?;
    Ok(())
}

/// The figure of one plane: a row per fitted component, a column per term.
pub fn plane_figure(m: &Manoeuvring, p: &PlaneFit, path: &Path) -> Result<PathBuf> {
    let rows = p.fits.len().max(1);
    let cols = p
        .fits
        .iter()
        .map(|d| d.terms.len())
        .max()
        .unwrap_or(1)
        .max(1);
    let title = format!(
        "manoeuvring derivatives, {} plane: partial residuals of the combined runs (red: dropped)",
        p.plane.name()
    );
    let size = (560 * cols as u32, 330 * rows as u32 + 40);
    super::figure(path, size, &title, 22, |root| {
        let cells = root.split_evenly((rows, cols));
        for (r, d) in p.fits.iter().enumerate() {
            for k in 0..d.terms.len() {
                panel(&cells[r * cols + k], m, p, d, k)?;
            }
        }
        Ok(())
    })
}

/// Every plane's figure into `dir` (`manoeuvring_<plane>.png`); returns the files written.
pub fn write_all(m: &Manoeuvring, dir: &Path) -> Result<Vec<PathBuf>> {
    m.planes
        .iter()
        .map(|p| {
            plane_figure(
                m,
                p,
                &dir.join(format!("manoeuvring_{}.png", p.plane.name())),
            )
        })
        .collect()
}
