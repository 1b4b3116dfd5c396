//! The coefficient file: damping sets keyed by velocity axis, direction and rudder angle,
//! with fit statistics, the analytic rotational damping and added mass, and provenance.
//!
//! A set holds, for motion along one body-velocity axis `j` (u, v or w) in one direction
//! (the sign of `nu_j`) at one rudder angle, the six-vectors `L` and `Q` of
//! `tau_i = L_i nu_j + Q_i nu_j |nu_j|`, `tau = [X Y Z K M N]` in the body frame about CO.
//! The translational damping at a velocity is the sum over the three axes (superposition,
//! as in the report), plus the rotational terms `K_p p + K_|p|p p|p|` etc.
//!
//! Rudder angles between measured sets are interpolated linearly; an angle outside the
//! measured range whose opposite is inside uses the hull's mirror symmetry in the x-z plane:
//! `tau(delta, nu) = S tau(-delta, S nu)` with `S = diag(1, -1, 1, -1, 1, -1)` (v, p, r and
//! Y, K, N change sign). When rudder 0 is measured, only the rudder's increment over the set
//! at 0 is mirrored, `tau(delta, nu) = tau(0, nu) + S (tau(-delta, S nu) - tau(0, S nu))`:
//! the set at 0 is never exactly symmetric, and mirroring it whole made the force jump where
//! the rudder crosses 0 (an autopilot holding a heading chattered about it, at a
//! thousandth of the integrator's usual step).

pub mod added_mass;
pub mod basis;
mod check;
mod json;
pub mod locate;
pub mod manoeuvring;
pub mod origin;
pub mod prime;
pub mod rudder_index;
pub mod rudder_model;
pub mod rudder_sign;
pub mod terms;

use crate::frame::{Direction, ForceComponent, LoadKind, VelocityAxis};
pub use added_mass::{AddedMass, AddedMassConvergence, AddedMassMethod};
pub use basis::UncertaintyBasis;
pub use manoeuvring::Manoeuvring;
pub use origin::{Input, PointOrigin, PreviousFile, RefitRecord, Replacement};
use serde::{Deserialize, Serialize};

/// Schema name written in every coefficient file.
pub const SCHEMA: &str = "hydrofit.coefficients";
/// Schema version written. Version 2 adds, all optional: `points` per set (every run a set
/// was fitted from, with its uncertainty: the provenance per point), `inconsistent` per term,
/// and `absent` (components the batch did not measure, whose coefficients are written as
/// `null`). Version 3 adds to `added_mass` its `method` (`panel` or `strip-theory`; read as
/// strip theory when absent, as all earlier files were) and the panel method's
/// `convergence`. Version 4 adds the optional `manoeuvring` section (derivatives fitted from
/// combined-motion runs, [`manoeuvring::Manoeuvring`]): a reader that ignored it would count
/// the lift twice or not at all, so the version moves. Versions 1 to 3 read unchanged.
/// Within version 4, optional additions a reader may ignore: each point's `precision` and
/// `origin`, each input's `batch`, `provenance.refit` (written by `hydrofit refit`) and
/// `rudder` (the rudder model fitted from the surge runs).
pub const VERSION: u32 = 4;
/// The oldest schema version read.
pub const MIN_VERSION: u32 = 1;
/// Mirror signs of `[X Y Z K M N]` (and of `[u v w p q r]`) in the x-z plane.
pub const MIRROR: [f64; 6] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];

/// One (rudder angle, axis, direction) set of translational damping coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DampingSet {
    /// Rudder angle, degrees.
    pub rudder_deg: f64,
    /// The body-velocity axis j this set is for.
    pub axis: VelocityAxis,
    /// The sign of nu_j this set is for.
    pub direction: Direction,
    /// Linear coefficients `L_ij`, i = X Y Z K M N: N s/m for forces, N s for moments.
    pub linear: [f64; 6],
    /// Quadratic coefficients `Q_ij`: N s^2/m^2 for forces, N s^2/m for moments.
    pub quadratic: [f64; 6],
}

impl DampingSet {
    /// `tau` (N, N m) at the velocity component `nu_j` (m/s).
    pub fn force(&self, nu_j: f64) -> [f64; 6] {
        std::array::from_fn(|i| self.linear[i] * nu_j + self.quadratic[i] * nu_j * nu_j.abs())
    }
}

/// A point a fit dropped, with the reason and the statistic that condemned it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DroppedPoint {
    /// Velocity component nu_j of the point, m/s.
    pub nu: f64,
    /// The measured value, N or N m.
    pub value: f64,
    /// Why it was dropped.
    pub reason: String,
    /// Externally studentised residual of the point.
    pub t: f64,
    /// Its deviation from the prediction of the other points, relative to that prediction.
    pub rel_deviation: f64,
}

/// Statistics of the fit of one component of one set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct TermStats {
    /// Standard errors of `[L, Q]`. A term held at its dissipativity bound (`constrained`)
    /// keeps the standard error of the unconstrained fit, never 0.
    pub std_error: [f64; 2],
    /// Covariance of L and Q (of the unconstrained fit where `constrained`).
    pub cov_lq: f64,
    /// Coefficient of determination (centred), NaN-free: 0 when undefined.
    pub r2: f64,
    /// Root-mean-square residual, N or N m.
    pub rmse: f64,
    /// RMSE divided by the series' largest |tau|.
    pub nrmse: f64,
    /// Largest |residual|, N or N m.
    pub max_residual: f64,
    /// Condition number of the design matrix.
    pub condition: f64,
    /// Points used.
    pub n_points: usize,
    /// Points dropped as outliers.
    pub dropped: Vec<DroppedPoint>,
    /// The series is noise-dominated: the model is not significant (coefficient near 0).
    pub noise_dominated: bool,
    /// The dissipativity constraint (L <= 0, Q <= 0) was active: solved as a QP.
    pub constrained: bool,
    /// Terms fixed at zero: by the configuration, or L for a series of a single speed.
    pub fixed_zero: bool,
    /// Reduced chi-square of a weighted fit, `sum (r / sigma)^2 / (n - p)` under the file's
    /// [`NoiseModel`] and the points' own uncertainties: about 1 when the series scatters as
    /// they say (absent for ordinary least squares or without degrees of freedom).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chi2_dof: Option<f64>,
    /// The series scatters more than the noise model and its points' uncertainties allow
    /// (chi-square test, p below the fit's `consistency_alpha`): its standard errors are
    /// inflated by `sqrt(chi2_dof)`, its own residual scale.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub inconsistent: bool,
    /// No more points than terms: no outlier and no consistency test was possible, so
    /// nothing checks the fitted values.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub unverifiable: bool,
    /// The posterior probability, under a contaminated normal, that another choice of
    /// outliers than the one made is right, and the speeds that choice leaves out; its
    /// spread is in the standard errors. Absent when below 0.001.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outlier_ambiguity: Option<OutlierAmbiguity>,
    /// The fit this term fell back to, and why (absent: the fit the noise model asks for).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fallback: Option<String>,
}

/// Another choice of a series' outliers that the data do not rule out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OutlierAmbiguity {
    /// Posterior probability that a choice other than the one made is right.
    pub probability: f64,
    /// Velocity components nu_j (m/s) of the points the most probable other choice leaves
    /// out.
    pub alternative_drops: Vec<f64>,
}

/// One run a set was fitted from: the provenance of a point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointRecord {
    /// The run's file(s) as the batch manifest names them.
    pub run: String,
    /// Velocity component nu_j, m/s.
    pub nu: f64,
    /// The converged `[X Y Z K M N]`, N and N m, body frame about CO.
    pub tau: [f64; 6],
    /// Standard uncertainty of each value from the run's history, N and N m.
    pub uncertainty: [f64; 6],
    /// How `uncertainty` was obtained (absent: `history`).
    #[serde(default, skip_serializing_if = "UncertaintyBasis::is_history")]
    pub basis: UncertaintyBasis,
    /// Print precision of each value as a standard uncertainty (the last printed digit's
    /// unit / sqrt(12)), N and N m: it bounds the noise model's floors when a refit fits the
    /// point again. Absent (older files): 0.
    #[serde(default, skip_serializing_if = "all_zero")]
    pub precision: [f64; 6],
    /// The point's batch and files (refits only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<PointOrigin>,
}

/// Whether every entry is 0 (serde's test for leaving `precision` out).
fn all_zero(v: &[f64; 6]) -> bool {
    v.iter().all(|x| *x == 0.0)
}

/// The factor by which the batch's scatter about its fits scales the runs' own uncertainties
/// of one basis: a point's standard deviation is `sqrt(sigma(tau)^2 + (factor u)^2)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UncertaintyScale {
    /// Which runs' uncertainties.
    pub basis: UncertaintyBasis,
    /// Factor on forces' uncertainties, dimensionless.
    pub force: f64,
    /// Factor on moments' uncertainties, dimensionless.
    pub moment: f64,
    /// Residuals of this basis behind the estimate.
    pub points: usize,
}

/// The noise model of the converged CFD values that weighted the fits: the standard
/// deviation of a converged component is `floor + relative * |tau|`, estimated from the
/// residuals of all the batch's fits together; a point's variance adds its run's own
/// uncertainty times the factor of its basis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NoiseModel {
    /// Floor of the forces' standard deviation, N.
    pub floor_force_n: f64,
    /// Floor of the moments' standard deviation, N m.
    pub floor_moment_nm: f64,
    /// Relative part, dimensionless.
    pub relative: f64,
    /// Residual degrees of freedom behind the estimate.
    pub dof: usize,
    /// How it was estimated, in words.
    pub method: String,
    /// The factors on the runs' own uncertainties, per basis, estimated with the model
    /// (absent or empty: 1 for every basis).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub uncertainty_scale: Vec<UncertaintyScale>,
}

impl NoiseModel {
    /// The factor on a run's own uncertainty of `basis` for a component of `kind` (1 when
    /// the model has none for it).
    pub fn uncertainty_factor(&self, basis: UncertaintyBasis, kind: LoadKind) -> f64 {
        self.uncertainty_scale
            .iter()
            .find(|s| s.basis == basis)
            .map_or(1.0, |s| match kind {
                LoadKind::Force => s.force,
                LoadKind::Moment => s.moment,
            })
    }

    /// Standard deviation of component `c` (N for forces, N m for moments) at `tau`.
    pub fn sigma(&self, c: ForceComponent, tau: f64) -> f64 {
        let floor = match c.kind() {
            LoadKind::Force => self.floor_force_n,
            LoadKind::Moment => self.floor_moment_nm,
        };
        floor + self.relative * tau.abs()
    }
}

/// Where a set's coefficients come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SetSource {
    /// Fitted from this direction's runs.
    #[serde(rename = "cfd")]
    Cfd,
    /// No runs in this direction: the opposite direction's set is used.
    #[serde(rename = "other-direction")]
    OtherDirection,
}

impl std::fmt::Display for SetSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SetSource::Cfd => "cfd",
            SetSource::OtherDirection => "other-direction",
        })
    }
}

/// A fitted set: the coefficients and how they were obtained.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FittedSet {
    /// The coefficients.
    #[serde(flatten)]
    pub set: DampingSet,
    /// `cfd` (fitted from this direction's runs) or `other-direction` (no data in this
    /// direction: the opposite direction's set is used).
    pub source: SetSource,
    /// Per component X Y Z K M N (empty when `source` is not `cfd`).
    pub stats: Vec<TermStats>,
    /// The runs fitted, dropped ones included (empty when `source` is not `cfd`, and in
    /// version 1 files).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<PointRecord>,
}

/// Rotational damping, as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rotational {
    /// `[K_p, M_q, N_r]`, N m s.
    pub linear: [f64; 3],
    /// `[K_|p|p, M_|q|q, N_|r|r]`, N m s^2.
    pub quadratic: [f64; 3],
    /// Where the values come from.
    pub source: String,
}

/// Where a file came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// Tool name and version.
    pub tool: String,
    /// The batch folder as given.
    pub batch: String,
    /// Every input file with its SHA-256.
    pub inputs: Vec<Input>,
    /// The settings the fit ran with.
    pub settings: serde_json::Value,
    /// What a refit merged (absent: a plain fit of one batch).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refit: Option<RefitRecord>,
}

/// A coefficient file (`coefficients/<batch>.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoefficientFile {
    /// [`SCHEMA`].
    pub schema: String,
    /// [`VERSION`].
    pub version: u32,
    /// Units and frames, in words.
    pub conventions: String,
    /// Fluid density, kg/m^3.
    pub density_kg_m3: f64,
    /// Translational damping sets, sorted by rudder angle, axis, direction.
    pub sets: Vec<FittedSet>,
    /// Rotational damping (analytic: the CFD runs have no rotation).
    pub rotational: Rotational,
    /// Added mass (analytic).
    pub added_mass: AddedMass,
    /// The noise model that weighted the fits (absent: ordinary least squares). An optional
    /// addition to version 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_model: Option<NoiseModel>,
    /// Components the batch did not measure. Their coefficients and point values are written
    /// as `null` and read as 0 (no damping is known for them). Empty: all six measured.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub absent: Vec<ForceComponent>,
    /// Manoeuvring derivatives from combined-motion runs (version 4; absent when the batch
    /// has none: the simulator then uses the analytic lift of `crate::lift`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub manoeuvring: Option<Manoeuvring>,
    /// The rudder's part of the surge runs, fitted in the MMG form per direction
    /// ([`rudder_model::RudderFit`]; an optional addition to version 4: the simulator reads
    /// the damping sets, which hold the rudder already, so a reader may ignore it).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rudder: Vec<rudder_model::RudderFit>,
    /// Provenance.
    pub provenance: Provenance,
}

/// The conventions sentence every coefficient file carries.
pub const CONVENTIONS: &str = "SI units (N, N m, m/s, rad/s; rudder angle in degrees). Body frame SNAME/Fossen: origin CO at the hull's geometric centre, x forward, y starboard, z down. tau_i = sum_j (L_ij nu_j + Q_ij nu_j |nu_j|), tau = [X Y Z K M N] about CO, nu = body velocity relative to the water; sets keyed by rudder angle, axis j and the sign of nu_j; dissipative diagonal terms are negative.";

/// Errors of reading or using a coefficient file.
#[derive(Debug, thiserror::Error)]
pub enum CoefficientError {
    /// The file could not be read, or holds what a simulator must not use.
    #[error("{path}{}: {msg}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Read {
        /// The file.
        path: String,
        /// The line of the problem, when known.
        line: Option<usize>,
        /// What went wrong.
        msg: String,
    },
    /// A set needed for an evaluation is missing.
    #[error("no damping set for rudder {rudder_deg} deg, axis {axis}, direction {direction}")]
    Missing {
        /// Rudder angle, degrees.
        rudder_deg: f64,
        /// Axis.
        axis: VelocityAxis,
        /// Direction.
        direction: Direction,
    },
}

/// How far (degrees) outside the measured rudder angles an angle is still taken at the end
/// of the range: a simulated rudder that stops at the end of its travel lands a rounding
/// error beyond it (-10.00000024 degrees was seen), and 1e-6 degrees is far below anything a
/// rudder or a CFD set-up resolves.
pub const RANGE_EDGE_DEG: f64 = 1e-6;

impl CoefficientFile {
    /// Whether component `c` was measured (not listed in `absent`).
    pub fn is_measured(&self, c: ForceComponent) -> bool {
        !self.absent.contains(&c)
    }

    /// The measured rudder angles, ascending, degrees.
    pub fn rudder_angles(&self) -> Vec<f64> {
        let mut v: Vec<f64> = self.sets.iter().map(|s| s.set.rudder_deg).collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    }
}
