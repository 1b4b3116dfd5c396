//! # hydrofit — from CFD exports to trustworthy hydrodynamic coefficients
//!
//! The data pipeline around [`hydrosim`]: it reads a batch of force/moment exports from
//! ANSYS Fluent ([`fluent`]), OpenFOAM ([`openfoam`]) and STAR-CCM+ ([`starccm`]), reduces
//! every run to a converged body-frame force and moment with convergence diagnostics
//! ([`batch`]), fits linear + quadratic damping with outlier rejection and constraints
//! ([`fit`]), tabulates and cross-checks buoyancy ([`tables`]), runs scenarios
//! ([`simulate`]) and draws plots ([`report`]). [`synth`] makes a synthetic batch in real
//! Fluent formats from a documented ground truth.
//!
//! Data flows one way: `fluent | openfoam | starccm -> batch -> fit -> coefficients ->
//! simulate -> report`, and `hull -> hydrostatics -> tables -> simulate`. Conventions
//! (SNAME body frame, SI units, degrees only in files) are those of `hydrosim`'s crate doc.
#![warn(missing_docs)]

pub mod batch;
pub mod cli;
pub mod diff;
pub mod error;
pub mod export;
pub mod fit;
pub mod fit_config;
pub mod fluent;
pub mod io;
pub mod manoeuvres;
pub mod openfoam;
pub mod progress;
pub mod random;
pub mod refit;
pub mod report;
pub mod rudder_study;
pub mod session;
pub mod simulate;
pub mod starccm;
pub mod stats;
pub mod synth;
pub mod tables;
pub mod validate;

pub use error::{Error, ErrorKind, Result};
