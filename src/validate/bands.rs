//! Bands over time: the dive's depth and the turn's heading at each output time, as the 5,
//! 50 and 95 % points over the first draws of a Monte Carlo, and the turn's paths of the
//! first draws (a band on a path has no natural time-free form, so the paths are drawn).

use super::draw::Perturbation;
use super::montecarlo::{quantile, MonteCarlo};
use super::results::{Bench, RunKind};
use crate::error::Result;
use crate::report::validation_plots::{self as plots, Series};
use std::path::Path;

/// Draws per Monte Carlo behind the bands (the first ones: the 5 and 95 % points of 100
/// draws have a standard error of about 2 % of the draws' spread).
pub const BAND_DRAWS: usize = 100;
/// Turn paths drawn per Monte Carlo.
pub const PATHS: usize = 40;

/// The 5, 50 and 95 % points of a quantity at each output time.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Band {
    /// Times, s.
    pub t: Vec<f64>,
    /// 5 % points.
    pub lo: Vec<f64>,
    /// Medians.
    pub median: Vec<f64>,
    /// 95 % points.
    pub hi: Vec<f64>,
}

impl Band {
    /// The band of `runs` (each a series on the same output times): at every row that at
    /// least half of the runs reach.
    pub fn of(runs: &[Series]) -> Band {
        let mut b = Band::default();
        let rows = runs.iter().map(Vec::len).max().unwrap_or(0);
        for k in 0..rows {
            let mut v: Vec<f64> = runs.iter().filter_map(|r| r.get(k).map(|p| p.1)).collect();
            if 2 * v.len() < runs.len() {
                break;
            }
            v.sort_by(f64::total_cmp);
            let t = runs
                .iter()
                .find_map(|r| r.get(k).map(|p| p.0))
                .unwrap_or(0.0);
            b.t.push(t);
            b.lo.push(quantile(&v, 0.05));
            b.median.push(quantile(&v, 0.5));
            b.hi.push(quantile(&v, 0.95));
        }
        b
    }
}

/// Heading in degrees, unwrapped (continuous through +-180).
fn heading(tr: &hydrosim::sim::Trajectory) -> Series {
    let mut out: Series = Vec::with_capacity(tr.rows.len());
    let mut last = f64::NAN;
    let mut turns = 0.0;
    for r in &tr.rows {
        let psi = r.euler[2].to_degrees();
        if last.is_finite() {
            let d = psi - last;
            if d > 180.0 {
                turns -= 360.0;
            } else if d < -180.0 {
                turns += 360.0;
            }
        }
        last = psi;
        out.push((r.t, psi + turns));
    }
    out
}

/// The dive's depth, the turn's heading and path of each of the first `n` draws of `mc`.
fn trajectories(bench: &Bench, p: &Perturbation, mc: &MonteCarlo, n: usize) -> Vec<[Series; 3]> {
    let draws: Vec<usize> = (0..mc.xi.len().min(n)).collect();
    let (dive, turn) = (bench.index(RunKind::Dive), bench.index(RunKind::Turn));
    crate::session::map(&draws, mc.settings.threads, |_, &i| {
        let d = p.apply(&mc.xi[i]);
        let run = |k: Option<usize>| k.and_then(|k| bench.simulate(k, &d).ok());
        let depth = run(dive).map_or_else(Vec::new, |tr| {
            tr.rows
                .iter()
                .map(|r| (r.t, r.state.position_m[2]))
                .collect()
        });
        let (head, path) = run(turn).map_or_else(Default::default, |tr| {
            let xy = tr
                .rows
                .iter()
                .map(|r| (r.state.position_m[0], r.state.position_m[1]))
                .collect();
            (heading(&tr), xy)
        });
        [depth, head, path]
    })
}

/// The plot's view of named bands.
fn lines(bands: &[(String, Band)]) -> Vec<plots::BandLines<'_>> {
    bands
        .iter()
        .map(|(name, b)| plots::BandLines {
            name,
            t: &b.t,
            lo: &b.lo,
            median: &b.median,
            hi: &b.hi,
        })
        .collect()
}

/// The runs the band plots draw, per Monte Carlo (its name, and for each of its first draws
/// the dive sequence's depth, the turn's heading and the turn's path).
#[derive(Debug, Clone)]
pub struct BandRuns(Vec<(String, Vec<[Series; 3]>)>);

/// Fly the first draws of the Monte Carlos `mcs` (name, Monte Carlo) for the band plots;
/// nothing is written.
pub fn compute(bench: &Bench, p: &Perturbation, mcs: &[(&str, &MonteCarlo)]) -> BandRuns {
    BandRuns(
        mcs.iter()
            .map(|(name, mc)| (name.to_string(), trajectories(bench, p, mc, BAND_DRAWS)))
            .collect(),
    )
}

/// The band plots of `runs`, written into `out`; their file names.
pub fn write(runs: &BandRuns, out: &Path) -> Result<Vec<String>> {
    let runs = &runs.0;
    let band = |k: usize| -> Vec<(String, Band)> {
        runs.iter()
            .map(|(name, r)| {
                let s: Vec<Series> = r
                    .iter()
                    .map(|x| x[k].clone())
                    .filter(|s| !s.is_empty())
                    .collect();
                (name.clone(), Band::of(&s))
            })
            .filter(|(_, b)| !b.t.is_empty())
            .collect()
    };
    let mut files = Vec::new();
    for (k, title, label, down, file) in [
        (
            0,
            "dive sequence 1: depth of CO, 5-95 % of the draws",
            "depth [m]",
            true,
            "band-dive-depth.png",
        ),
        (
            1,
            "-10 deg turning circle: heading, 5-95 % of the draws",
            "heading [deg]",
            false,
            "band-turn-heading.png",
        ),
    ] {
        let b = band(k);
        if !b.is_empty() {
            plots::band_figure(title, label, down, &lines(&b), &out.join(file))?;
            files.push(file.to_string());
        }
    }
    if runs.iter().any(|(_, r)| r.iter().any(|x| !x[2].is_empty())) {
        let paths: Vec<(String, Vec<Series>)> = runs
            .iter()
            .map(|(name, r)| {
                let s = r
                    .iter()
                    .take(PATHS)
                    .map(|x| x[2].clone())
                    .filter(|s| !s.is_empty())
                    .collect();
                (name.clone(), s)
            })
            .collect();
        plots::paths_figure(
            "-10 deg turning circle: paths of the first draws",
            &paths,
            &out.join("band-turn-paths.png"),
        )?;
        files.push("band-turn-paths.png".to_string());
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_band_takes_the_points_of_each_row_and_stops_where_most_runs_have_ended() {
        // Runs 0..20 of value k at every time; the third row only in 5 of them.
        let runs: Vec<Series> = (0..20)
            .map(|k| {
                let n = if k < 5 { 3 } else { 2 };
                (0..n).map(|i| (i as f64, k as f64)).collect()
            })
            .collect();
        let b = Band::of(&runs);
        assert_eq!(b.t, vec![0.0, 1.0]);
        assert!((b.median[0] - 9.5).abs() < 1e-12);
        assert!((b.lo[0] - 0.95).abs() < 1e-12 && (b.hi[0] - 18.05).abs() < 1e-12);
    }
}
