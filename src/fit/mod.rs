//! Fits of linear + quadratic damping, per rudder angle, velocity axis, direction and
//! component: `tau_i = L_ij nu_j + Q_ij nu_j |nu_j|` (no intercept), as in the report
//! (chapter 4.a, 4.c), with outlier rejection, dissipativity constraints and direction
//! switching. The result is a [`hydrosim::coefficients::CoefficientFile`]. See
//! ARCHITECTURE.md for where this sits in the pipeline.
//!
//! One room per step:
//! - [`config`]: the `[fit]` settings of `batch.toml`;
//! - [`estimate`]: the one estimation engine every fit calls: weighted or generalised least
//!   squares on any columns (faer's QR), leave-one-out outliers by the hat matrix, sign
//!   constraints by a clarabel QP, significance and consistency tests;
//! - [`series`]: one series (one component of one set) as a caller of the engine;
//! - [`noise`]: the pooled noise model `sigma = floor + relative |tau|` of the batch,
//!   estimated by maximum likelihood and alternated with the weighted fits;
//! - [`batch`]: grouping by set, every series of every set, direction borrowing;
//! - [`manoeuvring`]: the combined-motion runs into manoeuvring derivatives, the engine's
//!   generalised least squares against the single-axis prediction;
//! - [`rudder`]: the rudder model (MMG form) fitted from the surge sets' points;
//! - [`assemble`]: the coefficient file with its analytic parts and provenance;
//! - [`report`]: the Markdown fit report. The t, F and chi-square distributions are in
//!   [`crate::stats`].

pub mod assemble;
pub mod batch;
pub mod cache;
pub mod estimate;
pub mod manoeuvring;
pub mod noise;
pub mod report;
pub mod rudder;
pub mod series;

pub use crate::fit_config::{FitConfig, QuadraticTerms, Weighting};
pub use assemble::{fit_batch, write_coefficients};
pub use batch::FitSummary;
pub use noise::{alternate, estimate_noise, KnownNoise, Residual};
pub use series::{fit_series, fit_series_weighted, SeriesFit, Term};
