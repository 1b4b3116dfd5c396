//! What a coefficient file's measured manoeuvring derivatives change in the model, resolved
//! once when it is built: the planes they replace, and the part of `C_A(nu) nu` they already
//! hold, as per-unit vectors (it is bilinear in `u` and the plane's velocities), so that an
//! evaluation of the right-hand side costs a few multiplications instead of extra
//! Coriolis products.

use super::types::Damping;
use crate::coefficients::manoeuvring::{added_mass_coupling, Plane, Planes};
use crate::dynamics::Mat6;

/// The measured derivatives' effect on the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Measured {
    /// The planes whose analytic lift the derivatives replace.
    pub(super) planes: Planes,
    /// Per plane (`Plane::ALL` order) and per velocity of the plane (`velocity_indices`
    /// order), the coupling `added_mass_coupling` at `u = 1` and that velocity 1, N and N m
    /// per (m/s)^2: zeros where the derivatives do not hold it.
    pub(super) coupling: [[[f64; 6]; 2]; 2],
}

impl Measured {
    /// From the model's damping and its added mass `M_A`.
    pub(super) fn of(damping: &Damping, m_a: &Mat6) -> Self {
        let file = match damping {
            Damping::Cfd(f) => f.manoeuvring.as_ref(),
            Damping::Analytic(_) => None,
        };
        let planes = file.map_or(Planes::NONE, |m| m.replaced());
        // A file whose derivatives leave the coupling out (derived without potential flow,
        // say) says so, and then C_A keeps all of it.
        let included = file.is_some_and(|m| m.includes_added_mass_coupling);
        let coupling = Plane::ALL.map(|plane| {
            plane.velocity_indices().map(|i| {
                if !(included && planes.contains(plane)) {
                    return [0.0; 6];
                }
                let mut nu = [0.0; 6];
                nu[0] = 1.0;
                nu[i] = 1.0;
                added_mass_coupling(m_a, nu, plane)
            })
        });
        Measured { planes, coupling }
    }
}
