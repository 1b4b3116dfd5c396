//! The inertia matrix `M = M_RB + M_A` the derivative solves against, factored once for as
//! long as it stays the same: the ballast and the battery move only while an actuator runs,
//! so a turning circle or a float solves with one factorisation from start to end.
//!
//! A cached and a fresh factorisation are the same arithmetic, so a run gives the same bits
//! with or without the cache.

use crate::dynamics::Mat6;
use crate::numerics::{Cholesky, Lu};

/// How `M` is solved: Cholesky when `M` is symmetric positive definite (every physical
/// inertia matrix), else LU with partial pivoting on `M` itself.
#[derive(Debug, Clone)]
enum Factor {
    Cholesky(Cholesky),
    General(Lu),
    Singular,
}

impl Factor {
    fn of(m: &Mat6) -> Factor {
        // A pivot relative to its diagonal: rounding leaves a singular matrix a tiny pivot.
        if symmetric(m) {
            if let Ok(c) = Cholesky::new(m.as_flattened(), 6, 1e-14) {
                return Factor::Cholesky(c);
            }
        }
        match Lu::new(m.as_flattened().to_vec(), 6) {
            Ok(lu) => Factor::General(lu),
            Err(_) => Factor::Singular,
        }
    }

    fn solve(&self, b: &[f64; 6]) -> Option<[f64; 6]> {
        let mut y = *b;
        match self {
            Factor::Cholesky(c) => c.solve_fixed(&mut y),
            Factor::General(lu) => lu.solve(&mut y),
            Factor::Singular => return None,
        }
        Some(y)
    }
}

/// Whether `m` is symmetric to rounding: each pair within 1e-12 of its own size (two exact
/// zeros pass), so that Cholesky may read only the lower triangle.
fn symmetric(m: &Mat6) -> bool {
    (0..6).all(|i| {
        (0..i).all(|j| (m[i][j] - m[j][i]).abs() <= 1e-12 * (m[i][j].abs() + m[j][i].abs()))
    })
}

/// The last inertia matrix solved against and its factorisation (one per run: not shared
/// between threads).
#[derive(Debug, Clone, Default)]
pub struct InertiaCache {
    last: Option<(Mat6, Factor)>,
}

impl InertiaCache {
    /// Solve `m x = b`, factoring `m` only when it differs from the last one; `None` if `m`
    /// is singular.
    pub fn solve(&mut self, m: &Mat6, b: &[f64; 6]) -> Option<[f64; 6]> {
        match &self.last {
            Some((key, f)) if key == m => f.solve(b),
            _ => {
                let f = Factor::of(m);
                let x = f.solve(b);
                self.last = Some((*m, f));
                x
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics;

    fn inertia() -> Mat6 {
        // A rigid body with its centre of gravity off CO plus a full symmetric added mass.
        let i_o = [
            [0.05, 0.001, -0.002],
            [0.001, 2.1, 0.003],
            [-0.002, 0.003, 2.0],
        ];
        let mut m = dynamics::rigid_body_mass(17.5, [0.01, -0.002, 0.02], i_o);
        for (i, row) in m.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v += 0.1 * ((i + 1) * (j + 1)) as f64 / 36.0;
            }
            row[i] += 0.5;
        }
        m
    }

    #[test]
    fn cholesky_inverts_an_inertia_matrix_as_the_pivoted_elimination_does_and_the_cache_changes_no_bit(
    ) {
        let m = inertia();
        assert!(matches!(Factor::of(&m), Factor::Cholesky { .. }));
        let b = [1.0, -2.0, 3.0, 0.4, -0.5, 0.6];
        let mut cache = InertiaCache::default();
        let x = cache.solve(&m, &b).unwrap();
        let back = dynamics::mat_vec(&m, &x);
        assert!((0..6).all(|i| (back[i] - b[i]).abs() < 1e-12), "{back:?}");
        let mut y = b;
        Lu::new(m.as_flattened().to_vec(), 6).unwrap().solve(&mut y);
        assert!((0..6).all(|i| (x[i] - y[i]).abs() < 1e-12 * y[i].abs().max(1.0)));
        // From the cache: the same bits as a fresh factorisation.
        let again = cache.solve(&m, &b).unwrap();
        let fresh = InertiaCache::default().solve(&m, &b).unwrap();
        assert_eq!(again.map(f64::to_bits), fresh.map(f64::to_bits));
    }

    #[test]
    fn an_indefinite_or_asymmetric_matrix_is_solved_by_pivoting_and_a_singular_one_is_none() {
        let b = [1.0, -2.0, 3.0, 0.4, -0.5, 0.6];
        let mut m = inertia();
        m[5][5] = -1.0;
        assert!(matches!(Factor::of(&m), Factor::General(_)));
        let x = InertiaCache::default().solve(&m, &b).unwrap();
        let back = dynamics::mat_vec(&m, &x);
        assert!((0..6).all(|i| (back[i] - b[i]).abs() < 1e-10), "{back:?}");
        let mut a = inertia();
        a[0][1] += 1.0;
        assert!(!symmetric(&a));
        let x = InertiaCache::default().solve(&a, &b).unwrap();
        let back = dynamics::mat_vec(&a, &x);
        assert!((0..6).all(|i| (back[i] - b[i]).abs() < 1e-10), "{back:?}");
        let mut cache = InertiaCache::default();
        assert!(cache.solve(&[[0.0; 6]; 6], &b).is_none());
        // The cache follows a change of the matrix.
        let m = inertia();
        let x = cache.solve(&m, &b).unwrap();
        assert_eq!(
            x.map(f64::to_bits),
            InertiaCache::default()
                .solve(&m, &b)
                .unwrap()
                .map(f64::to_bits)
        );
    }
}
