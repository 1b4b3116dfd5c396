//! The fit's term policy: which regressors of the manoeuvring model a plane's fit of each
//! component takes always, which it tests, and which a total-force (captive-model) fit
//! takes. The vocabulary (planes, regressors) is the coefficient file's, in
//! `hydrosim::coefficients::terms`; the choice of terms is the fit's, here.

use hydrosim::coefficients::manoeuvring::{Plane, Regressor};
use hydrosim::frame::ForceComponent;

/// The terms always fitted for component `c` in `plane` (before checking that the runs
/// identify them): the lift terms, and for the surge force the added resistance.
pub fn base_terms(plane: Plane, c: ForceComponent) -> &'static [Regressor] {
    use Regressor as R;
    match (plane, c) {
        (Plane::Horizontal, ForceComponent::X) => &[R::VV, R::RR],
        (Plane::Horizontal, _) => &[R::UV, R::UR],
        (Plane::Vertical, ForceComponent::X) => &[R::WW, R::QQ],
        (Plane::Vertical, _) => &[R::UW, R::UQ],
    }
}

/// The terms of a total-force fit of component `c` in `plane` (captive-model runs without
/// single-axis sets), the offset first when `offset` is set (not for X: at one speed it
/// cannot be told from the resistance).
pub fn total_terms(plane: Plane, c: ForceComponent, offset: bool) -> Vec<Regressor> {
    use Regressor as R;
    let mut terms = match (plane, c) {
        (Plane::Horizontal, ForceComponent::X) => return vec![R::UAbsU, R::VV, R::RR],
        (Plane::Vertical, ForceComponent::X) => return vec![R::UAbsU, R::WW, R::QQ],
        _ if offset => vec![R::Offset],
        _ => Vec::new(),
    };
    terms.extend_from_slice(base_terms(plane, c));
    terms
}

/// The terms tested for component `c` in `plane`, fitted as `[fit] manoeuvring_quadratic`
/// says: the cross-flow drag beyond the single-axis sets'.
pub fn optional_terms(plane: Plane, c: ForceComponent) -> &'static [Regressor] {
    use Regressor as R;
    match (plane, c) {
        (_, ForceComponent::X) => &[],
        (Plane::Horizontal, _) => &[R::VAbsV, R::RAbsR],
        (Plane::Vertical, _) => &[R::WAbsW, R::QAbsQ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every plane's terms are the plane's own regressors (the offset and the resistance,
    /// which every total-force fit has, aside), and no term is both fitted and tested.
    #[test]
    fn each_plane_fits_and_tests_its_own_regressors_once() {
        for plane in Plane::ALL {
            for &c in plane.components() {
                let total = total_terms(plane, c, true);
                let tested = optional_terms(plane, c);
                for r in total.iter().chain(tested) {
                    let shared = matches!(r, Regressor::Offset | Regressor::UAbsU);
                    assert!(shared || r.plane() == plane, "{plane:?} {c:?} {r:?}");
                }
                assert!(tested.iter().all(|t| !total.contains(t)));
                assert!(base_terms(plane, c).iter().all(|b| total.contains(b)));
            }
        }
    }
}
