//! Manoeuvring derivatives fitted from combined-motion runs (oblique tows, rotating-frame
//! runs): the coefficient file's optional `manoeuvring` section (schema version 4).
//!
//! The standard form (Fossen 2021, ch. 8; Prestero 2001 for REMUS), as *increments over the
//! single-axis superposition*: a combined run's measured `tau` minus what the file's damping
//! sets and rotational terms predict at its velocity ([`super::CoefficientFile::damping`]) is
//! fitted as
//!
//! - horizontal plane (drift angle, yaw rate): `Y, K, N = a_uv u v + a_ur u r [+ a_vv v|v| +
//!   a_rr r|r|]`, `X = X_vv v^2 + X_rr r^2`;
//! - vertical plane (angle of attack, pitch rate): `Z, M = a_uw u w + a_uq u q [+ a_ww w|w| +
//!   a_qq q|q|]`, `X = X_ww w^2 + X_qq q^2`.
//!
//! The bracketed terms are tested (a likelihood-ratio test, its p-value in `tested`) and
//! fitted as `[fit] manoeuvring_quadratic` says: by default never (`report`), when
//! significant at `noise_alpha` over the batch's tests (`select`), or always (`always`). The rudder's force at zero drift, `u^2 delta` and `delta^2`, is in
//! the rudder angle's own single-axis sets, so it is not repeated here; the derivatives are
//! pooled over the rudder angles of the runs (to first order the rudder's lift at drift does
//! not depend on its angle).
//!
//! **What the measured terms include.** A steady CFD run measures the hydrodynamic force at a
//! steady body velocity: besides the lift, that is the part of `-C_A(nu) nu` that is bilinear
//! in `u` and the plane's velocities (the Munk moment `(m_A11 - m_A22) u v` in `N_uv`, the
//! `m_A11 u r` in `Y_ur`). The simulator therefore, for every plane a file measures
//! ([`Manoeuvring::replaces`]), leaves out that part of `C_A(nu) nu`
//! ([`added_mass_coupling`]) and the plane's analytic lift (`crate::lift`), so that nothing is
//! counted twice. `includes_added_mass_coupling` records this in the file. The runs are made
//! ahead (u > 0); astern the simulator keeps the analytic lift and all of `C_A`.

use crate::dynamics::{coriolis_force, Mat6};
use crate::frame::ForceComponent;
use serde::{Deserialize, Serialize};

pub use super::terms::{Plane, Planes, Regressor};

/// A point a manoeuvring fit dropped as an outlier.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DroppedRun {
    /// The run, as the manifest names it.
    pub run: String,
    /// Its measured value, N or N m.
    pub value: f64,
    /// The other points' prediction of the value (single-axis part plus derivatives), N or
    /// N m.
    pub prediction: f64,
    /// Standardised deviation.
    pub t: f64,
    /// Why, in words.
    pub reason: String,
}

/// The test of an optional term.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TermTest {
    /// The term.
    pub term: Regressor,
    /// p-value of adding it (likelihood ratio, or F without a noise model); `None` when the
    /// runs cannot identify it beside the base terms.
    pub p_value: Option<f64>,
    /// Whether it is in the fit.
    pub kept: bool,
}

/// The fit of one component in one plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DerivativeFit {
    /// The component (X .. N).
    pub component: ForceComponent,
    /// The terms fitted, in order.
    pub terms: Vec<Regressor>,
    /// Their values (see [`Regressor::unit`]).
    pub values: Vec<f64>,
    /// Their standard errors.
    pub std_error: Vec<f64>,
    /// Their covariance, row major.
    pub covariance: Vec<Vec<f64>>,
    /// Runs used.
    pub n_points: usize,
    /// Residual degrees of freedom.
    pub dof: usize,
    /// `chi^2 / dof` of the generalised least squares (absent without a noise model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chi2_dof: Option<f64>,
    /// The points scatter more than their covariance allows (p below `consistency_alpha`):
    /// the standard errors are inflated by `sqrt(chi2_dof)`.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub inconsistent: bool,
    /// The terms together are not significant (at `noise_alpha`): values near 0.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub noise_dominated: bool,
    /// No more runs than terms: no outlier and no consistency test was possible.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub unverifiable: bool,
    /// Root-mean-square residual, N or N m.
    pub rmse: f64,
    /// Points dropped as outliers.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dropped: Vec<DroppedRun>,
    /// The optional terms tested.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tested: Vec<TermTest>,
    /// The posterior probability, under a contaminated normal, that another choice of
    /// outliers than the one made is right, and the runs that choice leaves out; its spread
    /// is in the base terms' covariance. Absent when below 0.001.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outlier_ambiguity: Option<RunAmbiguity>,
}

/// Another choice of a component's outlying runs that the data do not rule out.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunAmbiguity {
    /// Posterior probability that a choice other than the one made is right.
    pub probability: f64,
    /// The runs (manifest names) the most probable other choice leaves out.
    pub alternative_runs: Vec<String>,
}

impl DerivativeFit {
    /// The value and standard error of `term`, if fitted.
    pub fn get(&self, term: Regressor) -> Option<(f64, f64)> {
        let k = self.terms.iter().position(|&t| t == term)?;
        Some((self.values[k], self.std_error[k]))
    }

    /// The fitted increment (or total) of the component at body velocity `nu`, N or N m,
    /// without the offset.
    pub fn force(&self, nu: [f64; 6]) -> f64 {
        self.terms
            .iter()
            .zip(&self.values)
            .filter(|(t, _)| **t != Regressor::Offset)
            .map(|(t, v)| v * t.value(nu))
            .sum()
    }
}

/// What a plane's fits model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelForm {
    /// Increments over the single-axis sets' superposition (the default).
    #[default]
    Increment,
    /// Total forces of captive-model runs (drift, angle of attack, rotating arm) without
    /// single-axis sets at their rudder angles, with an offset per lateral component. The
    /// simulator does not use such a plane yet: the file has no single-axis damping to add
    /// it to, and its `u |u|` and offset are not the robot's (the analytic lift holds).
    Total,
}

impl ModelForm {
    /// Whether this is the default increment form (left out of files).
    pub fn is_increment(&self) -> bool {
        *self == ModelForm::Increment
    }
}

/// The fits of one plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlaneFit {
    /// The plane.
    pub plane: Plane,
    /// Increments over the sets, or total forces of captive-model runs.
    #[serde(default, skip_serializing_if = "ModelForm::is_increment")]
    pub form: ModelForm,
    /// One per fitted component.
    pub fits: Vec<DerivativeFit>,
}

impl PlaneFit {
    /// The fit of component `c`.
    pub fn fit_of(&self, c: ForceComponent) -> Option<&DerivativeFit> {
        self.fits.iter().find(|f| f.component == c)
    }

    /// Whether the plane's force and moment both have both lift terms (a translation and a
    /// rotation run kind) as increments over the sets: only then do the derivatives replace
    /// the analytic lift.
    pub fn is_complete(&self) -> bool {
        if self.form == ModelForm::Total {
            return false;
        }
        let [t, r] = match self.plane {
            Plane::Horizontal => [Regressor::UV, Regressor::UR],
            Plane::Vertical => [Regressor::UW, Regressor::UQ],
        };
        self.plane.lift_components().iter().all(|&c| {
            self.fit_of(c)
                .is_some_and(|f| f.get(t).is_some() && f.get(r).is_some())
        })
    }
}

/// One combined-motion run of the fit: the provenance of a point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManoeuvringPoint {
    /// The run's file(s), as the manifest names them.
    pub run: String,
    /// Rudder angle, degrees.
    pub rudder_deg: f64,
    /// Body velocity `[u v w p q r]`, m/s and rad/s.
    pub nu: [f64; 6],
    /// The converged `[X Y Z K M N]`, N and N m, body frame about CO.
    pub tau: [f64; 6],
    /// Standard uncertainty of each value from the run's history, N and N m.
    pub uncertainty: [f64; 6],
    /// How `uncertainty` was obtained (absent: `history`).
    #[serde(
        default,
        skip_serializing_if = "super::basis::UncertaintyBasis::is_history"
    )]
    pub basis: super::basis::UncertaintyBasis,
    /// What the single-axis sets and rotational terms predict at `nu`; the derivatives fit
    /// `tau - single_axis`.
    pub single_axis: [f64; 6],
    /// The plane of the run.
    pub plane: Plane,
    /// The point's batch and files (refits only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<super::origin::PointOrigin>,
}

/// The `manoeuvring` section of a coefficient file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manoeuvring {
    /// The fitted planes.
    pub planes: Vec<PlaneFit>,
    /// Every combined-motion run the fits saw (dropped ones included).
    pub points: Vec<ManoeuvringPoint>,
    /// The derivatives include the part of `-C_A(nu) nu` bilinear in u and the plane's
    /// velocities (the Munk moment): always true for steady CFD, so that a reader leaves it
    /// out of its added-mass Coriolis terms. False (derivatives from a source without the
    /// potential flow): the simulator keeps all of `C_A`.
    pub includes_added_mass_coupling: bool,
    /// How the derivatives were fitted, in words.
    pub method: String,
    /// The nondimensional (prime-system) derivatives at the runs' speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prime: Option<super::prime::PrimeSystem>,
}

impl Manoeuvring {
    /// The fit of `plane`.
    pub fn plane(&self, plane: Plane) -> Option<&PlaneFit> {
        self.planes.iter().find(|p| p.plane == plane)
    }

    /// Whether the file's derivatives replace the analytic lift and the added-mass coupling
    /// in `plane` (the plane is fitted and complete).
    pub fn replaces(&self, plane: Plane) -> bool {
        self.plane(plane).is_some_and(PlaneFit::is_complete)
    }

    /// The planes the derivatives replace.
    pub fn replaced(&self) -> Planes {
        Planes::from_fn(|p| self.replaces(p))
    }

    /// The derivative of component `c` on `term`: value and standard error.
    pub fn derivative(&self, c: ForceComponent, term: Regressor) -> Option<(f64, f64)> {
        self.plane(term.plane())?.fit_of(c)?.get(term)
    }

    /// The derivatives' force `[X Y Z K M N]` (N, N m) at body velocity `nu`, over the
    /// fitted planes in `planes` (the caller says which hold: see [`Manoeuvring::replaced`]).
    pub fn force(&self, nu: [f64; 6], planes: Planes) -> [f64; 6] {
        let mut tau = [0.0; 6];
        for p in self.planes.iter().filter(|p| planes.contains(p.plane)) {
            for f in &p.fits {
                tau[f.component.index()] += f.force(nu);
            }
        }
        tau
    }
}

/// The part of `C_A(nu) nu` (N, N m; `M_A` about CO) bilinear in the surge speed `u` and
/// `plane`'s velocities: `Q(nu_u + nu_p) - Q(nu_u) - Q(nu_p)` for the quadratic form
/// `Q(nu) = C_A(nu) nu`, where `nu_u` holds only `u` and `nu_p` only the plane's `v, r` (or
/// `w, q`). Its negative is what a steady combined run measures of the added mass.
pub fn added_mass_coupling(m_a: &Mat6, nu: [f64; 6], plane: Plane) -> [f64; 6] {
    let mut nu_u = [0.0; 6];
    nu_u[0] = nu[0];
    let mut nu_p = [0.0; 6];
    for i in plane.velocity_indices() {
        nu_p[i] = nu[i];
    }
    let both: [f64; 6] = std::array::from_fn(|i| nu_u[i] + nu_p[i]);
    let (q, qu, qp) = (
        coriolis_force(m_a, &both),
        coriolis_force(m_a, &nu_u),
        coriolis_force(m_a, &nu_p),
    );
    std::array::from_fn(|i| q[i] - qu[i] - qp[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_coupling_of_a_slender_body_is_the_munk_moment() {
        // Diagonal M_A of a slender body: m11 < m22 = m33.
        let mut m = [[0.0; 6]; 6];
        for (i, v) in [1.0, 18.0, 18.0, 0.0, 2.0, 2.0].into_iter().enumerate() {
            m[i][i] = v;
        }
        let (u, v, r) = (1.2, 0.1, 0.3);
        let c = added_mass_coupling(&m, [u, v, 0.0, 0.0, 0.0, r], Plane::Horizontal);
        // C_A nu: N = (m22 - m11) u v (the Munk moment is its negative), Y = m11 u r.
        assert!((c[5] - (18.0 - 1.0) * u * v).abs() < 1e-12, "{c:?}");
        assert!((c[1] - 1.0 * u * r).abs() < 1e-12, "{c:?}");
        // The v r term (m22 v r in X) is not bilinear in u: left in C_A.
        assert!(c[0].abs() < 1e-12, "{c:?}");
        let w = added_mass_coupling(&m, [u, v, 0.0, 0.0, 0.0, r], Plane::Vertical);
        assert!(w.iter().all(|x| x.abs() < 1e-12), "{w:?}");
    }

    #[test]
    fn planes_and_units() {
        assert_eq!(
            Plane::of([1.0, 0.1, 0.0, 0.0, 0.0, 0.0]),
            Some(Plane::Horizontal)
        );
        assert_eq!(
            Plane::of([1.0, 0.0, 0.0, 0.0, 0.2, 0.0]),
            Some(Plane::Vertical)
        );
        assert_eq!(Plane::of([1.0, 0.1, 0.1, 0.0, 0.0, 0.0]), None);
        assert_eq!(Regressor::UV.unit(ForceComponent::Y), "kg/m");
        assert_eq!(Regressor::UV.unit(ForceComponent::N), "kg");
        assert_eq!(Regressor::UR.unit(ForceComponent::Y), "kg");
        assert_eq!(Regressor::UR.unit(ForceComponent::N), "kg m");
        assert_eq!(Regressor::RR.unit(ForceComponent::X), "kg m");
        assert_eq!(Regressor::RAbsR.unit(ForceComponent::N), "kg m^2");
        for r in Regressor::ALL {
            let json = serde_json::to_string(&r).unwrap();
            assert_eq!(json, format!("\"{}\"", r.name()));
        }
    }
}
