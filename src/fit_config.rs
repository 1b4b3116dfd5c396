//! `[fit]` of `batch.toml`: the settings of the coefficient fits. A leaf: `batch` parses it with
//! the rest of `batch.toml` and `fit` reads it, so `batch` does not import `fit`.

use hydrosim::frame::{ForceComponent, VelocityAxis};
use serde::{Deserialize, Serialize};

/// `[fit]`: outlier rejection and constraints of the coefficient fits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FitConfig {
    /// Significance of the outlier test: a point is dropped when its deviation from the other
    /// points' prediction, standardised, exceeds the two-sided Bonferroni critical value at
    /// `outlier_alpha / n` (default 0.01; n the series' points, or the batch's points with
    /// the pooled noise model) ...
    pub outlier_alpha: f64,
    /// ... and it deviates from the prediction of the other points by more than this fraction
    /// of that prediction (default 0.05): statistical and practical significance.
    pub outlier_min_deviation: f64,
    /// A series whose model is not significant at this level (test of L = Q = 0) is
    /// noise-dominated: its coefficients are near 0 (default 0.01). Without the pooled noise
    /// model no point of such a series is dropped; with it, the outlier test applies to
    /// every series.
    pub noise_alpha: f64,
    /// Never fewer points than this in a fit (default 3).
    pub min_points: usize,
    /// Require diagonal terms to be dissipative, L <= 0 and Q <= 0 (default true).
    pub dissipative: bool,
    /// Terms forced to zero, written `"component:axis"`, e.g. `"K:u"` (roll moment from
    /// surge), and parsed when `batch.toml` is read.
    pub zero: Vec<ZeroTerm>,
    /// How the points of a series are weighted (default `pooled`).
    pub weighting: Weighting,
    /// A weighted series whose chi-square is this improbable under the noise model and its
    /// points' uncertainties is flagged `inconsistent`, and its standard errors are scaled
    /// by its own residual scale `sqrt(chi2 / dof)` (default 0.001).
    pub consistency_alpha: f64,
    /// What the manoeuvring fit does with the quadratic increments `v|v|`, `r|r|`, `w|w|`,
    /// `q|q|` of combined-motion runs (default `report`).
    pub manoeuvring_quadratic: QuadraticTerms,
    /// Prior probability that a point is an outlier, for the posterior over the choices of
    /// outliers whose spread the sets' standard errors carry (see `fit::estimate::mixture`;
    /// default 0.01: realistic campaigns hold about one component value in 80 off) ...
    pub outlier_rate: f64,
    /// ... and an outlier's standard deviation in units of the point's own (default 30: the
    /// outliers dropped in realistic campaigns are 20 to 50 standard deviations off).
    pub outlier_width: f64,
    /// Whether a total-force (captive-model) fit has a constant offset per lateral
    /// component (Y, K, N; Z, M), as towing-tank data carry from model asymmetry and
    /// mounting (default true). It is reported with its standard error; the simulator never
    /// applies it.
    pub captive_offset: bool,
    /// Reference length of the nondimensional (prime) derivatives, m (default: the batch's
    /// hull length).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prime_length_m: Option<f64>,
    /// Which way a positive rudder angle turns the bow in the batch's CFD set-up, when the
    /// batch declares it (`"starboard"`, this crate's convention, or `"port"`): the fit
    /// checks the rudder sets' yaw moments against it and says so. The simulator follows the
    /// data either way.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rudder_turns_bow: Option<BowSide>,
}

/// A side of the vessel, looking forward.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BowSide {
    /// Right (+y of the body frame).
    Starboard,
    /// Left.
    Port,
}

/// The manoeuvring fit's quadratic increments over the single-axis cross-flow drag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum QuadraticTerms {
    /// Test each one (likelihood ratio) and report its p-value, but fit the lift terms alone.
    /// At drift angles of a typical campaign (to 12 degrees) the increments are second order
    /// and nearly collinear with the lift terms: a term selected because its estimate came
    /// out large drags the lift term it is correlated with by as much (post-selection bias;
    /// 1 batch in about 30 of the realistic synthetic campaign, by 3 to 4.5 standard errors).
    #[default]
    Report,
    /// Keep a term when its test is significant at `noise_alpha`, Bonferroni over the
    /// batch's tests (stepwise, as Abkowitz's practice).
    Select,
    /// Always fit them where the runs identify them (campaigns to large drift angles).
    Always,
}

/// Weighting of the least-squares fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Weighting {
    /// Weighted least squares with a noise model `sigma = floor + relative |tau|` (a floor for
    /// forces, one for moments, one relative part) estimated from the residuals of all the
    /// batch's series together; standard errors from that model. Falls back to `none` when
    /// the batch has fewer than 20 residual degrees of freedom.
    #[default]
    Pooled,
    /// Ordinary least squares per series, standard errors from the series' own residuals
    /// (n - 2 degrees of freedom), as the report did.
    None,
}

impl Default for FitConfig {
    fn default() -> Self {
        FitConfig {
            outlier_alpha: 0.01,
            outlier_min_deviation: 0.05,
            noise_alpha: 0.01,
            min_points: 3,
            dissipative: true,
            zero: Vec::new(),
            weighting: Weighting::Pooled,
            consistency_alpha: 0.001,
            manoeuvring_quadratic: QuadraticTerms::Report,
            outlier_rate: 0.01,
            outlier_width: 30.0,
            captive_offset: true,
            prime_length_m: None,
            rudder_turns_bow: None,
        }
    }
}

/// A term a batch forces to zero: component `component` of every set of velocity axis
/// `axis`; written `"K:u"` in `batch.toml`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct ZeroTerm {
    /// The force or moment component.
    pub component: ForceComponent,
    /// The velocity axis of the sets.
    pub axis: VelocityAxis,
}

impl TryFrom<String> for ZeroTerm {
    type Error = String;

    fn try_from(t: String) -> std::result::Result<Self, String> {
        let (c, a) = t.split_once(':').unwrap_or((&t, ""));
        let component = ForceComponent::from_name(c.trim());
        let axis = VelocityAxis::ALL.into_iter().find(|x| x.name() == a.trim());
        match (component, axis) {
            (Some(component), Some(axis)) => Ok(ZeroTerm { component, axis }),
            _ => Err(format!(
                "fit.zero: expected \"COMPONENT:AXIS\" such as \"K:u\" (X Y Z K M N : u v w), found '{t}'"
            )),
        }
    }
}

impl From<ZeroTerm> for String {
    fn from(z: ZeroTerm) -> String {
        format!("{}:{}", z.component.name(), z.axis.name())
    }
}
