//! The optional `batch.toml` of a CFD batch. Every key has a default, so a batch folder with
//! only `cases.csv` and the run files is complete.

use super::convergence::WindowRule;
use super::frame::{axis_index, FrameMap};
use crate::error::{Error, Result};
use crate::fit_config::FitConfig;
use hydrosim::frame::{ForceComponent, Vec3};
use serde::{Deserialize, Serialize};
use std::path::Path;

mod added_mass;
mod grid;
mod openfoam;
mod refit;
pub use added_mass::AddedMassConfig;
pub use grid::GridConfig;
pub use openfoam::OpenFoamConfig;
pub use refit::{RefitConfig, ReplacePolicy};

/// What the manifest's `axis` and `direction` describe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum VelocityMeaning {
    /// The inflow as set at the CFD inlet: the body velocity relative to the water is its
    /// opposite (default).
    #[default]
    Inflow,
    /// The body velocity relative to the water itself.
    Body,
}

/// Which print of a force report is used when a file holds several.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum PrintChoice {
    /// The last print (default): the most converged one.
    #[default]
    Last,
    /// The first print.
    First,
}

/// The whole `batch.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BatchConfig {
    /// Fluid density, kg/m^3 (default 1025, seawater).
    pub density_kg_m3: f64,
    /// Whether the manifest gives the inflow (default) or the body velocity.
    pub velocity: VelocityMeaning,
    /// The map from the CFD frame to the body frame.
    pub frame: FrameConfig,
    /// Moment centre of the CFD reports.
    pub moments: MomentConfig,
    /// Column names, when the automatic recognition does not find them.
    pub columns: ColumnConfig,
    /// Converged-value window and tolerance.
    pub convergence: ConvergenceConfig,
    /// Force-report options.
    pub forces: ForcesConfig,
    /// The expected grid of runs.
    pub grid: GridConfig,
    /// Fit settings.
    pub fit: FitConfig,
    /// The body-frame components the runs measure (default all six, `["X", "Y", "Z", "K",
    /// "M", "N"]`); only these are read and fitted, and the coefficient file records the
    /// others as absent. A batch of drag and lift reports only says `["X", "Y"]`.
    pub measured: Vec<ForceComponent>,
    /// How the coefficient file's added mass is computed, and on which hull.
    pub added_mass: AddedMassConfig,
    /// How `hydrofit refit` treats this batch's repeats of a previous file's cases.
    pub refit: RefitConfig,
    /// The rudder's planform, for the factors of the rudder model the runs cannot give.
    pub rudder: hydrosim::coefficients::rudder_model::RudderGeometry,
    /// OpenFOAM runs: the force object to read and the coefficient files' reference values.
    pub openfoam: OpenFoamConfig,
}

impl Default for BatchConfig {
    fn default() -> Self {
        BatchConfig {
            density_kg_m3: 1025.0,
            velocity: VelocityMeaning::Inflow,
            frame: FrameConfig::default(),
            moments: MomentConfig::default(),
            columns: ColumnConfig::default(),
            convergence: ConvergenceConfig::default(),
            forces: ForcesConfig::default(),
            grid: GridConfig::default(),
            fit: FitConfig::default(),
            measured: ForceComponent::ALL.to_vec(),
            added_mass: AddedMassConfig::default(),
            refit: RefitConfig::default(),
            rudder: Default::default(),
            openfoam: OpenFoamConfig::default(),
        }
    }
}

/// `[frame]`: each body axis as a signed CFD axis, e.g. `body_z = "-y"` when the CFD y axis
/// points up. Must be a proper rotation (a reflection would flip the moments).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrameConfig {
    /// Body x (forward) as a signed CFD axis, default `+x`.
    pub body_x: String,
    /// Body y (starboard) as a signed CFD axis, default `+y`.
    pub body_y: String,
    /// Body z (down) as a signed CFD axis, default `+z`.
    pub body_z: String,
    /// Position of the CFD origin in the body frame (relative to CO), m.
    pub cfd_origin_m: Vec3,
}

impl Default for FrameConfig {
    fn default() -> Self {
        FrameConfig {
            body_x: "+x".into(),
            body_y: "+y".into(),
            body_z: "+z".into(),
            cfd_origin_m: [0.0; 3],
        }
    }
}

/// `[moments]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MomentConfig {
    /// Moment centre of report files and XY files, CFD coordinates, m. Default: the CFD
    /// origin. Force reports use the centre printed in their `Moment Center` title.
    pub centre_m: Option<Vec3>,
}

/// `[columns]`: the CFD column (or XY label) of each component, overriding recognition.
/// A per-zone report definition may be named by its base name (`fx` for `fx(hull)` and
/// `fx(rudder)`); its zone columns are summed.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ColumnConfig {
    /// Force along CFD x, N.
    pub fx: Option<String>,
    /// Force along CFD y, N.
    pub fy: Option<String>,
    /// Force along CFD z, N.
    pub fz: Option<String>,
    /// Moment about CFD x, N m.
    pub mx: Option<String>,
    /// Moment about CFD y, N m.
    pub my: Option<String>,
    /// Moment about CFD z, N m.
    pub mz: Option<String>,
}

impl ColumnConfig {
    /// The overrides in component order fx fy fz mx my mz.
    pub fn as_array(&self) -> [Option<&str>; 6] {
        [&self.fx, &self.fy, &self.fz, &self.mx, &self.my, &self.mz].map(|o| o.as_deref())
    }
}

/// `[convergence]`: the converged value is the mean over a trailing window of the history.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ConvergenceConfig {
    /// Window as a fraction of the history (default 0.1: the last 10 %).
    pub window_fraction: f64,
    /// Least samples in the window (default 50); shorter histories are flagged.
    pub min_samples: usize,
    /// Tolerance on half-range and on drift across the window, relative to the run's force
    /// scale (largest |mean force|) or moment scale (default 0.005).
    pub tolerance: f64,
    /// Reference length for the moment scale, m: moment scale = max(largest |mean moment|,
    /// force scale x this length). Default 1.2 m, the hull length.
    pub reference_length_m: f64,
    /// Drop the step-0 row (initial field) of report files (default true).
    pub skip_initial: bool,
    /// How many of the last prints of a force report are compared (default 3); with fewer
    /// prints the run's convergence is "unchecked".
    pub force_report_prints: usize,
    /// Whether non-converged runs are excluded from fits (default true).
    pub exclude_non_converged: bool,
    /// Whether runs whose convergence cannot be checked (a force report with fewer prints
    /// than `force_report_prints`) are fitted, with the tolerance as a uniform bound on their
    /// error (default true: the fit's leave-one-out test is their check; false leaves them
    /// out).
    pub use_unchecked: bool,
    /// Whether runs that oscillate about a well-defined mean (no significant drift) with an
    /// uncertainty above `tolerance` are fitted with that uncertainty (default true): with
    /// rule `mser`, a history without significant drift; for force-report prints, whose
    /// half-range and drift are within `max_uncertainty`, with (half-range + drift) / sqrt(3).
    pub use_uncertain: bool,
    /// The largest uncertainty, relative to the run's scale, with which a run still carries
    /// information (default 0.05): beyond it the run is not converged.
    pub max_uncertainty: f64,
    /// How the steady window is chosen and a run judged (default `mser`: MSER-5 window, used
    /// when the value's uncertainty is within `tolerance` of the run's scale and it has no
    /// significant drift beyond it; `fixed-window`: the last `window_fraction`, used when
    /// half-range and drift are within `tolerance`).
    pub rule: WindowRule,
    /// Significance of the trend test of the `mser` rule (default 0.001, two-sided): a
    /// slope this significant whose change across the window exceeds `tolerance` is drift.
    pub trend_alpha: f64,
}

impl Default for ConvergenceConfig {
    fn default() -> Self {
        ConvergenceConfig {
            window_fraction: 0.1,
            min_samples: 50,
            tolerance: 0.005,
            reference_length_m: 1.2,
            skip_initial: true,
            force_report_prints: 3,
            exclude_non_converged: true,
            use_unchecked: true,
            use_uncertain: true,
            max_uncertainty: 0.05,
            rule: WindowRule::Mser,
            trend_alpha: 0.001,
        }
    }
}

/// `[forces]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForcesConfig {
    /// Which print of a force report is used (default `last`).
    pub print: PrintChoice,
}

impl BatchConfig {
    /// Whether body component `c` is measured by the batch's runs.
    pub fn is_measured(&self, c: ForceComponent) -> bool {
        self.measured.contains(&c)
    }

    /// Read `batch.toml`; errors name the file and line.
    pub fn read(path: &Path) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        Self::parse(&text, path)
    }

    /// Parse `batch.toml` text and validate it.
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let cfg: BatchConfig =
            toml::from_str(text).map_err(|e| crate::error::toml_error(path, text, &e))?;
        cfg.validate(path).map_err(|mut e| {
            if e.line.is_none() {
                if let crate::error::ErrorKind::Invalid(m) | crate::error::ErrorKind::Format(m) =
                    &e.kind
                {
                    e.line = hydrosim::keyline::leading_key(m)
                        .and_then(|k| hydrosim::keyline::line_of(text, k));
                }
            }
            e
        })?;
        Ok(cfg)
    }

    fn validate(&self, path: &Path) -> Result<()> {
        let bad = |m: String| Err(Error::invalid(path, None, m));
        if !(self.density_kg_m3.is_finite() && (500.0..=2000.0).contains(&self.density_kg_m3)) {
            return bad(format!(
                "density_kg_m3 must be a water density from 500 to 2000 kg/m^3 (fresh water 1000, sea water 1025), found {:?}",
                self.density_kg_m3
            ));
        }
        if let Err(m) = self.added_mass.settings().check() {
            return bad(m);
        }
        if let Err(m) = self.rudder.check() {
            return bad(m);
        }
        if let Err(m) = self.openfoam.check() {
            return bad(m);
        }
        self.frame_map(path)?;
        for (key, v) in [
            ("frame.cfd_origin_m", Some(self.frame.cfd_origin_m)),
            ("moments.centre_m", self.moments.centre_m),
        ] {
            let Some(v) = v else { continue };
            // One reach for batch.toml's points and a force report's Moment Center.
            const _: () =
                assert!(crate::fluent::force_report::MAX_CENTRE_M == hydrosim::hull::MAX_REACH_M);
            let reach = hydrosim::hull::MAX_REACH_M;
            if v.iter().any(|x| !(x.is_finite() && x.abs() <= reach)) {
                return bad(format!(
                    "{key} must be a point within {reach} m of the CFD origin, in metres (no hull reaches further: millimetres?), found {v:?}"
                ));
            }
        }
        let c = &self.convergence;
        if !(c.window_fraction > 0.0 && c.window_fraction <= 1.0) {
            return bad(format!(
                "convergence.window_fraction must be in (0, 1], found {:?}",
                c.window_fraction
            ));
        }
        if !(c.tolerance.is_finite() && c.tolerance > 0.0) {
            return bad(format!(
                "convergence.tolerance must be positive, found {:?}",
                c.tolerance
            ));
        }
        if !(c.max_uncertainty.is_finite() && c.max_uncertainty >= c.tolerance) {
            return bad(format!(
                "convergence.max_uncertainty must be at least the tolerance ({:?}), found {:?}",
                c.tolerance, c.max_uncertainty
            ));
        }
        validate_fit(&self.fit, path)?;
        if !(c.trend_alpha > 0.0 && c.trend_alpha < 1.0) {
            return bad(format!(
                "convergence.trend_alpha must be in (0, 1), found {:?}",
                c.trend_alpha
            ));
        }
        if self.measured.is_empty() {
            return bad("measured: name at least one component (X Y Z K M N)".into());
        }
        if c.min_samples < 2 || c.force_report_prints < 2 {
            return bad(
                "convergence.min_samples and force_report_prints must be at least 2".into(),
            );
        }
        if let Err(m) = self.grid.check() {
            return bad(m);
        }
        Ok(())
    }

    /// The validated CFD-to-body frame map.
    pub fn frame_map(&self, path: &Path) -> Result<FrameMap> {
        let f = &self.frame;
        let mut index = [0; 3];
        let mut sign = [1.0; 3];
        for (i, (key, s)) in [
            ("body_x", &f.body_x),
            ("body_y", &f.body_y),
            ("body_z", &f.body_z),
        ]
        .into_iter()
        .enumerate()
        {
            let t = s.trim();
            let (sg, ax) = match t.chars().next() {
                Some('+') => (1.0, &t[1..]),
                Some('-') => (-1.0, &t[1..]),
                _ => (1.0, t),
            };
            let Some(ax) = axis_index(ax) else {
                return Err(Error::invalid(
                    path,
                    None,
                    format!("frame.{key}: expected a signed CFD axis such as \"+x\" or \"-z\", found '{s}'"),
                ));
            };
            index[i] = ax;
            sign[i] = sg;
        }
        let mut seen = [false; 3];
        for &i in &index {
            seen[i] = true;
        }
        if seen.iter().any(|s| !s) {
            return Err(Error::invalid(
                path,
                None,
                "frame: body_x, body_y and body_z must use each CFD axis once",
            ));
        }
        // Determinant of the signed permutation: parity times the product of the signs.
        let parity = {
            let mut p = index;
            let mut swaps = 0;
            for i in 0..3 {
                while p[i] != i {
                    let j = p[i];
                    p.swap(i, j);
                    swaps += 1;
                }
            }
            if swaps % 2 == 0 {
                1.0
            } else {
                -1.0
            }
        };
        if parity * sign[0] * sign[1] * sign[2] < 0.0 {
            return Err(Error::invalid(
                path,
                None,
                "frame: the map is a reflection (determinant -1); flip the sign of one body axis \
                 so that it is a rotation",
            ));
        }
        if f.cfd_origin_m.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid(
                path,
                None,
                "frame.cfd_origin_m must be finite",
            ));
        }
        Ok(FrameMap {
            index,
            sign,
            origin: f.cfd_origin_m,
        })
    }
}

/// The `[fit]` settings' domains.
/// The most points `[fit] min_points` may ask for: a series of more speeds than that is no
/// CFD campaign, and a larger value would leave every set unfitted.
pub const MAX_MIN_POINTS: usize = 1000;

fn validate_fit(f: &crate::fit_config::FitConfig, path: &Path) -> Result<()> {
    let bad = |m: String| Err(Error::invalid(path, None, m));
    for (key, a) in [
        ("fit.outlier_alpha", f.outlier_alpha),
        ("fit.noise_alpha", f.noise_alpha),
        ("fit.consistency_alpha", f.consistency_alpha),
    ] {
        if !(a > 0.0 && a < 1.0) {
            return bad(format!(
                "{key} must be a significance level in (0, 1), found {a:?}"
            ));
        }
    }
    if !(3..=MAX_MIN_POINTS).contains(&f.min_points) {
        return bad(format!(
            "fit.min_points must be 3 to {MAX_MIN_POINTS} (a linear + quadratic fit needs 3; more than a campaign's speeds leaves every set unfitted), found {}",
            f.min_points
        ));
    }
    let d = f.outlier_min_deviation;
    if !(d.is_finite() && d >= 0.0) {
        return bad(format!(
            "fit.outlier_min_deviation must be a finite number >= 0, found {d:?}"
        ));
    }
    if let Some(z) = f
        .zero
        .iter()
        .find(|z| z.component.index() == z.axis.index())
    {
        return bad(format!(
            "fit.zero: '{}' is the diagonal damping of the {} sets, which they exist to fit: expected off-diagonal terms only (such as \"K:u\")",
            String::from(*z),
            z.axis.name()
        ));
    }
    let (rate, width) = (f.outlier_rate, f.outlier_width);
    if !(rate > 0.0 && rate < 0.5 && width > 1.0 && width < 1e6) {
        return bad(format!("fit.outlier_rate must be in (0, 0.5) and fit.outlier_width in (1, 1e6), found {rate:?} and {width:?}"));
    }
    if let Some(l) = f.prime_length_m {
        if !(l.is_finite() && l > 0.0 && l <= 1000.0) {
            return bad(format!(
                "fit.prime_length_m must be a length in metres in (0, 1000], found {l:?}"
            ));
        }
    }
    Ok(())
}
