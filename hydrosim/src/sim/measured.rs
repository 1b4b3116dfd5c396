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
        Measured::new(planes, included, m_a)
    }

    /// For derivatives measured in `planes` that include the added-mass coupling or not, with
    /// added mass `m_a`: the coupling kept per unit of each bilinear velocity product.
    pub(super) fn new(planes: Planes, included: bool, m_a: &Mat6) -> Self {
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

    /// Take from `ca`, the added-mass Coriolis force `C_A(nu) nu` (N, N m), the part that the
    /// derivatives of the planes `holding` (those measured, where they hold at `nu`) already
    /// contain: the coupling bilinear in `u` and the plane's velocities.
    pub(super) fn remove_from(&self, ca: &mut [f64; 6], nu: &[f64; 6], holding: Planes) {
        for (p, plane) in Plane::ALL.into_iter().enumerate() {
            if !holding.contains(plane) {
                continue;
            }
            for (k, i) in plane.velocity_indices().into_iter().enumerate() {
                let scale = nu[0] * nu[i];
                for (c, b) in ca.iter_mut().zip(&self.coupling[p][k]) {
                    *c -= scale * b;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Measured;
    use crate::coefficients::manoeuvring::{added_mass_coupling, Plane, Planes};

    #[test]
    fn the_kept_coupling_is_the_direct_coupling_of_the_holding_planes() {
        // A full symmetric M_A with off-diagonal terms, at an arbitrary velocity: what the
        // model subtracts (`Measured::new` and `remove_from`, the simulator's own path) is
        // the direct `added_mass_coupling` of each holding plane, and nothing where the
        // planes do not hold or the file leaves the coupling out.
        let m: [[f64; 6]; 6] = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                if i == j {
                    5.0 + i as f64
                } else {
                    0.3 / (1.0 + (i + j) as f64)
                }
            })
        });
        let nu = [1.3, -0.2, 0.15, 0.05, 0.4, -0.25];
        let measured = Measured::new(Planes::BOTH, true, &m);
        let kept = |measured: &Measured, holding: Planes| {
            let mut ca = [0.0; 6];
            measured.remove_from(&mut ca, &nu, holding);
            ca.map(|c| -c)
        };
        for holding in Plane::ALL.map(|p| Planes::from_fn(|q| q == p)) {
            let kept = kept(&measured, holding);
            let mut direct = [0.0; 6];
            for plane in Plane::ALL.into_iter().filter(|p| holding.contains(*p)) {
                for (d, c) in direct.iter_mut().zip(added_mass_coupling(&m, nu, plane)) {
                    *d += c;
                }
            }
            for c in 0..6 {
                assert!(
                    (direct[c] - kept[c]).abs() < 1e-12,
                    "{c}: {direct:?} {kept:?}"
                );
            }
        }
        assert_eq!(kept(&measured, Planes::NONE), [0.0; 6]);
        let left_out = Measured::new(Planes::BOTH, false, &m);
        assert_eq!(kept(&left_out, Planes::BOTH), [0.0; 6]);
    }
}
