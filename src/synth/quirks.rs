//! The runs of a synthetic batch and the example's quirks, as a table: which runs are
//! written in which Fluent format, which carry an outlier or fail to converge, and which
//! leave the file layouts real campaigns leave (continuation files, a restart, a truncated
//! last row, a per-zone report, CRLF line ends, a step-0 row, a single force-report print).
//! Each quirk is a rule that matches runs by rudder angle, inflow axis, direction and
//! speed; for the format, the first matching rule wins.

use super::history::{History, LevelStep};
use super::realism::OutlierKind;
use crate::batch::frame::{CfdAxis, CfdVec, FrameMap};
use hydrosim::frame::{Direction, Vec3};

/// The rudder angles of the example, degrees.
pub(super) const RUDDERS_DEG: [f64; 4] = [0.0, -5.0, -7.5, -10.0];
/// The inflow speeds of the example, m/s.
pub(super) const SPEEDS_MPS: [f64; 5] = [0.3, 0.6, 0.9, 1.2, 1.5];

/// One run of the grid: rudder angle, inflow along a CFD axis in a direction, speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct RunKey {
    /// Rudder angle, degrees (as the manifest writes it).
    pub rudder_deg: f64,
    /// The CFD axis of the inflow.
    pub axis: CfdAxis,
    /// The inflow's direction along it.
    pub inflow: Direction,
    /// Inflow speed, m/s.
    pub speed_mps: f64,
}

/// What the file writers need of a run besides its values: the file stem and the speed
/// (for a transcript's reference force).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct RunName {
    /// File stem, e.g. `r-7.5_zpos_0.3`.
    pub stem: String,
    /// Speed, m/s.
    pub speed_mps: f64,
}

impl RunKey {
    /// The run's name for the writers.
    pub fn name(&self) -> RunName {
        RunName {
            stem: self.stem(),
            speed_mps: self.speed_mps,
        }
    }

    /// Every run of the example grid, in manifest order.
    pub fn grid() -> Vec<RunKey> {
        let mut out = Vec::new();
        for rudder_deg in RUDDERS_DEG {
            for axis in [CfdAxis::X, CfdAxis::Y, CfdAxis::Z] {
                for inflow in [Direction::Positive, Direction::Negative] {
                    for speed_mps in SPEEDS_MPS {
                        out.push(RunKey {
                            rudder_deg,
                            axis,
                            inflow,
                            speed_mps,
                        });
                    }
                }
            }
        }
        out
    }

    /// `x`, `y` or `z`.
    pub fn axis_name(&self) -> &'static str {
        ["x", "y", "z"][self.axis.index()]
    }

    /// File stem, e.g. `r-7.5_zpos_0.3`.
    pub fn stem(&self) -> String {
        let d = match self.inflow {
            Direction::Positive => "pos",
            Direction::Negative => "neg",
        };
        format!(
            "r{}_{}{}_{:.1}",
            self.rudder_deg,
            self.axis_name(),
            d,
            self.speed_mps
        )
    }

    /// Body velocity relative to the water, m/s: the opposite of the inflow, in body axes.
    pub fn velocity(&self, frame: &FrameMap) -> Vec3 {
        let mut inflow_cfd = [0.0; 3];
        inflow_cfd[self.axis.index()] = self.inflow.sign() * self.speed_mps;
        frame
            .to_body(CfdVec(inflow_cfd))
            .map(|v| if v == 0.0 { 0.0 } else { -v })
    }
}

/// The Fluent format a run is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Format {
    /// Report file, full precision.
    Full,
    /// Report file, seven significant digits (Fluent's default).
    Seven,
    /// Force report (`.frp`): vector blocks.
    ForceReport,
    /// Transcript (`.trn`): scalar blocks between residual lines.
    Transcript,
    /// XY plot file.
    Xy,
}

impl Format {
    /// The file name's ending after the stem.
    pub fn suffix(self) -> &'static str {
        match self {
            Format::Full | Format::Seven => "-rfile.out",
            Format::ForceReport => ".frp",
            Format::Transcript => ".trn",
            Format::Xy => ".xy",
        }
    }

    /// The format's name in `ground_truth.json`.
    pub fn truth_name(self) -> &'static str {
        match self {
            Format::Full | Format::Seven => "report-file",
            Format::Xy => "xy",
            Format::ForceReport | Format::Transcript => "force-report",
        }
    }
}

/// How a report file is laid out across files.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Layout {
    /// Resumed once: the second half in a `_2` continuation file.
    Continued,
    /// Resumed twice: thirds in `_1` and `_1_1` continuation files.
    ContinuedTwice,
    /// Resumed from an older data file: iterations repeat, the later rows win.
    Restarted,
    /// A crash mid-write left a truncated last row.
    Truncated,
}

/// An outlier of the example: component of `[X Y Z K M N]`, how, and its note in the truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Outlier {
    pub component: usize,
    pub kind: OutlierKind,
    pub note: &'static str,
}

/// What one quirk does.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Quirk {
    Format(Format),
    Outlier(Outlier),
    History(History),
    Layout(Layout),
    PerZone,
    StepZero,
    Crlf,
    SinglePrint,
}

/// Which runs a rule matches; `None` matches every value.
#[derive(Debug, Clone, Copy)]
struct Runs {
    rudder_deg: Option<f64>,
    axis: Option<CfdAxis>,
    inflow: Option<Direction>,
    speed_mps: Option<f64>,
}

impl Runs {
    fn matches(&self, k: &RunKey) -> bool {
        let near = |a: f64, b: f64| (a - b).abs() < 1e-9;
        self.rudder_deg.is_none_or(|r| near(r, k.rudder_deg))
            && self.axis.is_none_or(|a| a == k.axis)
            && self.inflow.is_none_or(|d| d == k.inflow)
            && self.speed_mps.is_none_or(|s| near(s, k.speed_mps))
    }
}

const fn runs(
    rudder_deg: Option<f64>,
    axis: Option<CfdAxis>,
    inflow: Option<Direction>,
    speed_mps: Option<f64>,
) -> Runs {
    Runs {
        rudder_deg,
        axis,
        inflow,
        speed_mps,
    }
}

use CfdAxis::{X, Y, Z};
use Direction::{Negative as NEG, Positive as POS};

/// The example's quirks. The outliers and the two non-converged runs are the example's
/// own; a realistic batch replaces them by its plan and keeps the rest.
const EXAMPLE: [(Runs, Quirk); 18] = [
    // Formats, first match wins; the default is a full-precision report file.
    (
        runs(Some(-7.5), Some(Z), None, Some(0.3)),
        Quirk::Format(Format::Transcript),
    ),
    (
        runs(Some(-7.5), Some(Z), None, None),
        Quirk::Format(Format::ForceReport),
    ),
    (
        runs(Some(-5.0), Some(Z), Some(POS), None),
        Quirk::Format(Format::Xy),
    ),
    (
        runs(Some(-5.0), None, None, None),
        Quirk::Format(Format::Seven),
    ),
    (
        runs(Some(-7.5), None, None, None),
        Quirk::Format(Format::Seven),
    ),
    // Outliers: surge astern (body u = -0.9) +25 % in X; heave down (w = 0.6) -20 % in Z;
    // surge ahead (u = 1.2) +0.5 N m in N.
    (
        runs(Some(-5.0), Some(X), Some(POS), Some(0.9)),
        Quirk::Outlier(Outlier {
            component: 0,
            kind: OutlierKind::Scale(1.25),
            note: "X x 1.25",
        }),
    ),
    (
        runs(Some(-7.5), Some(Y), Some(POS), Some(0.6)),
        Quirk::Outlier(Outlier {
            component: 2,
            kind: OutlierKind::Scale(0.8),
            note: "Z x 0.8",
        }),
    ),
    (
        runs(Some(-10.0), Some(X), Some(NEG), Some(1.2)),
        Quirk::Outlier(Outlier {
            component: 5,
            kind: OutlierKind::Add(0.5),
            note: "N + 0.5 N m",
        }),
    ),
    // Non-converged: sway (v = 1.5) oscillates; heave up (w = -1.2) drifts.
    (
        runs(Some(-10.0), Some(Z), Some(NEG), Some(1.5)),
        Quirk::History(History::Oscillates),
    ),
    (
        runs(Some(0.0), Some(Y), Some(NEG), Some(1.2)),
        Quirk::History(History::Drifts),
    ),
    // Layouts of report files.
    (
        runs(Some(0.0), Some(X), Some(POS), Some(0.6)),
        Quirk::Layout(Layout::Continued),
    ),
    (
        runs(Some(0.0), Some(X), Some(POS), Some(0.9)),
        Quirk::Layout(Layout::ContinuedTwice),
    ),
    (
        runs(Some(0.0), Some(Y), Some(NEG), Some(0.6)),
        Quirk::Layout(Layout::Restarted),
    ),
    (
        runs(Some(-5.0), Some(X), Some(NEG), Some(1.5)),
        Quirk::Layout(Layout::Truncated),
    ),
    (runs(Some(-10.0), Some(Z), None, None), Quirk::PerZone),
    (runs(Some(-5.0), Some(Y), None, None), Quirk::StepZero),
    (runs(Some(-10.0), Some(X), Some(NEG), None), Quirk::Crlf),
    // Force reports and transcripts at the highest speed have a single print.
    (runs(None, None, None, Some(1.5)), Quirk::SinglePrint),
];

/// What a run is, after the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Quirks {
    pub format: Format,
    pub outlier: Option<Outlier>,
    pub history: History,
    pub layout: Option<Layout>,
    pub per_zone: bool,
    pub step_zero: bool,
    pub crlf: bool,
    pub single_print: bool,
    /// A level change in the history (realistic campaigns).
    pub step: Option<LevelStep>,
}

/// The example's quirks of one run.
pub(super) fn example(k: &RunKey) -> Quirks {
    let mut q = Quirks {
        format: Format::Full,
        outlier: None,
        history: History::Settles,
        layout: None,
        per_zone: false,
        step_zero: false,
        crlf: false,
        single_print: false,
        step: None,
    };
    let mut format = None;
    for (_, quirk) in EXAMPLE.iter().filter(|(r, _)| r.matches(k)) {
        match *quirk {
            Quirk::Format(f) => {
                format.get_or_insert(f);
            }
            Quirk::Outlier(o) => q.outlier = Some(o),
            Quirk::History(h) => q.history = h,
            Quirk::Layout(l) => q.layout = Some(l),
            Quirk::PerZone => q.per_zone = true,
            Quirk::StepZero => q.step_zero = true,
            Quirk::Crlf => q.crlf = true,
            Quirk::SinglePrint => q.single_print = true,
        }
    }
    q.format = format.unwrap_or(Format::Full);
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_example_grid_has_the_formats_and_quirks_the_rules_give() {
        let grid = RunKey::grid();
        assert_eq!(grid.len(), 4 * 3 * 2 * 5);
        let count = |f: Format| grid.iter().filter(|k| example(k).format == f).count();
        // By hand from the rules: -7.5 deg z runs are force reports (2 x 5), of which the
        // two at 0.3 m/s transcripts; -5 deg z+ runs are XY files; the other -5 and -7.5
        // deg runs seven-digit report files; the rest (0 and -10 deg) full precision.
        assert_eq!(count(Format::Transcript), 2);
        assert_eq!(count(Format::ForceReport), 8);
        assert_eq!(count(Format::Xy), 5);
        assert_eq!(count(Format::Seven), 25 + 20);
        assert_eq!(count(Format::Full), 60);
        let q: Vec<Quirks> = grid.iter().map(example).collect();
        assert_eq!(q.iter().filter(|q| q.outlier.is_some()).count(), 3);
        assert_eq!(
            q.iter().filter(|q| q.history != History::Settles).count(),
            2
        );
        assert_eq!(q.iter().filter(|q| q.layout.is_some()).count(), 4);
        assert_eq!(q.iter().filter(|q| q.per_zone).count(), 10);
        assert_eq!(q.iter().filter(|q| q.crlf).count(), 5);
    }

    #[test]
    fn velocities_are_the_opposite_of_the_inflow_in_body_axes() {
        let frame = FrameMap {
            index: [0, 2, 1],
            sign: [1.0, 1.0, -1.0],
            origin: [0.6, 0.0, 0.0],
        };
        let k = |axis, inflow| RunKey {
            rudder_deg: 0.0,
            axis,
            inflow,
            speed_mps: 0.9,
        };
        // Inflow +x: the body moves astern. Inflow +y (CFD up): the body moves down (+z).
        // Inflow +z (body +y): the body moves to port (-y).
        assert_eq!(k(X, POS).velocity(&frame), [-0.9, 0.0, 0.0]);
        assert_eq!(k(Y, POS).velocity(&frame), [0.0, 0.0, 0.9]);
        assert_eq!(k(Z, POS).velocity(&frame), [0.0, -0.9, 0.0]);
        assert_eq!(k(Z, NEG).stem(), "r0_zneg_0.9");
    }
}
