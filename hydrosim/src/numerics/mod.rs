//! The numerical kernels both crates use, in one place and without dependencies (hydrosim
//! depends on no linear-algebra crate, so that simulators can embed it; see ARCHITECTURE.md).
//!
//! Matrices are row-major `&[f64]` slices with their order `n`; a `[[f64; 6]; 6]` passes as
//! `m.as_flattened()`.
//!
//! - [`Lu`]: LU with partial pivoting (the panel method, a non-symmetric inertia matrix);
//! - [`Cholesky`]: the factor of a symmetric positive-definite matrix (the inertia matrix,
//!   log-determinants), [`Cholesky::semidefinite`] for a covariance with terms held at 0, and
//!   [`cholesky_pivots`] for how far a matrix is from losing definiteness;
//! - [`invert_symmetric3`]: a 3 x 3 inverse by cofactors;
//! - [`nelder_mead`] and [`golden_section`]: minimisers, the first with its status;
//! - [`bisect`] (a monotone predicate) and [`regula_falsi`] (a sign change): roots.

mod cholesky;
mod lu;
mod minimise;
mod roots;

pub use cholesky::{cholesky_pivots, invert_symmetric3, Cholesky, NotPositive};
pub use lu::{Lu, Singular};
pub use minimise::{golden_section, nelder_mead, Minimum};
pub use roots::{bisect, regula_falsi, Until};
