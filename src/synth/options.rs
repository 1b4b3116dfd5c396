//! The generator's options (the example's noise, a realistic campaign's quirks) and its
//! seeded random numbers.

use serde::{Deserialize, Serialize};

/// Options of the generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SynthOptions {
    /// PRNG seed.
    pub seed: u64,
    /// Iterations per report-file history.
    pub iterations: usize,
    /// Relative standard deviation of the measurement noise on each converged component.
    pub noise_rel: f64,
    /// Absolute standard deviation of the measurement noise on forces, N.
    pub noise_abs_force: f64,
    /// Absolute standard deviation of the measurement noise on moments, N m.
    pub noise_abs_moment: f64,
    /// Standard deviation of the iteration-to-iteration noise, relative to the run's scale.
    pub iteration_noise_rel: f64,
    /// What real campaigns show, beyond the example's fixed quirks (absent: the example).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub realism: Option<Realism>,
    /// Add the combined-motion runs of [`manoeuvring::plan`] (oblique tows and
    /// rotating-frame runs) from the true derivatives of [`manoeuvring::true_derivatives`].
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub manoeuvring: bool,
    /// The drag model the batch is made from (absent: [`super::truth_model`], the
    /// documented ground truth); a test changes a few of its parameters to make a second
    /// campaign whose truth differs in known terms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<hydrosim::analytic::DragModel>,
}

/// Settings of a realistic batch: runs stopped while their start-up oscillation is still
/// visible, drifting runs, and outliers placed at random, several on cross terms whose true
/// value is 0. With these the example's fixed outliers and its oscillating and drifting
/// runs are replaced by randomly placed ones (from a second stream seeded by `seed`), and
/// report files list their columns in a random order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Realism {
    /// Fraction of the runs stopped while the oscillation is still present.
    pub unsettled_fraction: f64,
    /// Amplitude of that oscillation at the end of the history, relative to each component's
    /// value (plus 1 % of the run's force or moment scale, for components near 0); it is 5
    /// times larger at the start.
    pub unsettled_amplitude: f64,
    /// Runs that drift (10 % of the scale across the history).
    pub drifting: usize,
    /// Runs whose oscillation does not decay: `persistent_amplitude` of each component's
    /// value (plus 1 % of the run's scale), period 100 to 250 iterations.
    #[serde(default)]
    pub persistent: usize,
    /// Amplitude of the persistent oscillations, relative.
    #[serde(default)]
    pub persistent_amplitude: f64,
    /// Every this many runs (manifest order; 0: none) the run is written as a force report
    /// printed once at the end (`report forces`), the most common export.
    #[serde(default)]
    pub single_print_every: usize,
    /// Outliers on cross terms whose true value is 0: `zero_outlier_size` added with a
    /// random sign.
    pub zero_term_outliers: usize,
    /// Size of an outlier on a true-zero term, N for forces (half of it in N m for moments),
    /// plus 0.3 % of the run's force (moment) scale, as a misalignment of a few tenths of a
    /// degree would give.
    pub zero_outlier_size: f64,
    /// Outliers on non-zero terms: the value scaled by 1 +- 15..30 %.
    pub other_outliers: usize,
    /// Fraction of the runs whose history changes level once (a scheme switch or a restart
    /// from another solution) at 30 to 85 % of the run (a force report's before its prints),
    /// by 1 to 50 % of each component's value, then stays at the run's level (half of them
    /// after a transient of 30 % of the step decaying in 5 to 20 iterations).
    #[serde(default)]
    pub step_fraction: f64,
}

impl Realism {
    /// A realistic campaign: a third of the runs unsettled at 1 %, 2 drifting runs, 9
    /// outliers of which 5 on true-zero terms (0.1 N / 0.05 N m, about 25 times the noise
    /// floor, plus 0.3 % of the run's scale), one run in ten with a level change. Persistent oscillations are off (`persistent`
    /// 0; 2 % when set): the batch-means uncertainty of a window holding only a few slow
    /// periods is too small for them (see ARCHITECTURE.md, known limits).
    pub fn campaign() -> Self {
        Realism {
            unsettled_fraction: 1.0 / 3.0,
            unsettled_amplitude: 0.01,
            drifting: 2,
            persistent: 0,
            persistent_amplitude: 0.02,
            single_print_every: 0,
            zero_term_outliers: 5,
            zero_outlier_size: 0.1,
            other_outliers: 4,
            step_fraction: 0.1,
        }
    }
}

impl SynthOptions {
    /// A realistic campaign: noise 0.3 % + 4 mN (2 mN m) on the converged values,
    /// iteration noise 1e-4 of the scale, and [`Realism::campaign`].
    pub fn realistic(seed: u64) -> Self {
        SynthOptions {
            seed,
            noise_rel: 0.003,
            noise_abs_force: 0.004,
            noise_abs_moment: 0.002,
            iteration_noise_rel: 1e-4,
            realism: Some(Realism::campaign()),
            ..SynthOptions::default()
        }
    }
}

/// The example batch's noise: 0.05 % of each converged component plus 0.5 mN (0.25 mN m), a
/// run converged to about four significant figures (the report converged its scaled
/// residuals to 1e-3..1e-5). Five speeds then identify a diagonal L to about 0.6 % (one
/// standard error, weighted fit); at 0.2 % + 2 mN it would be only about 2.2 %.
impl Default for SynthOptions {
    fn default() -> Self {
        SynthOptions {
            seed: 20240601,
            iterations: 800,
            noise_rel: 0.0005,
            noise_abs_force: 0.0005,
            noise_abs_moment: 0.00025,
            iteration_noise_rel: 5e-6,
            realism: None,
            manoeuvring: false,
            model: None,
        }
    }
}

/// The seeded generator the synthetic batches draw from.
pub(crate) use crate::random::Rng;
