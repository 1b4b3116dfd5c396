//! Cholesky factorisation `A = L L'` of a symmetric matrix from its lower triangle, and what
//! it gives: solves, the log-determinant, the pivots; and a 3 x 3 inverse.

/// A pivot of the factorisation was not above its bound: the matrix is not positive definite
/// to working precision.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("not positive definite: pivot {column} is {pivot:e}")]
pub struct NotPositive {
    /// Column (0-based) where the factorisation stopped.
    pub column: usize,
    /// The pivot `d_j = a_jj - sum_k l_jk^2` found there.
    pub pivot: f64,
}

/// The lower Cholesky factor `L` (row-major, `n x n`) of a symmetric matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct Cholesky {
    n: usize,
    l: Vec<f64>,
    /// `1 / l_jj` (0 for a zero column): the solves multiply by it, which the simulator's
    /// derivative, solving once per evaluation, notices.
    inv_diag: Vec<f64>,
}

/// The pivot `d_j = a_jj - sum_{k<j} l_jk^2` of column `j`.
fn pivot(a: &[f64], l: &[f64], n: usize, j: usize) -> f64 {
    a[j * n + j] - (0..j).map(|k| l[j * n + k] * l[j * n + k]).sum::<f64>()
}

/// Column `j` of `L` below the diagonal, with `l_jj` set.
fn fill_column(a: &[f64], l: &mut [f64], n: usize, j: usize, ljj: f64) {
    l[j * n + j] = ljj;
    for i in j + 1..n {
        let s = a[i * n + j] - (0..j).map(|k| l[i * n + k] * l[j * n + k]).sum::<f64>();
        l[i * n + j] = s / ljj;
    }
}

impl Cholesky {
    /// Factorise the row-major `n x n` matrix `a` (its lower triangle is read), refusing a
    /// pivot that is not above `min_relative` times its diagonal entry (0: any positive pivot;
    /// a NaN is never one).
    pub fn new(a: &[f64], n: usize, min_relative: f64) -> Result<Self, NotPositive> {
        assert_eq!(a.len(), n * n, "matrix size");
        let mut l = vec![0.0; n * n];
        for j in 0..n {
            let d = pivot(a, &l, n, j);
            let above = d > min_relative * a[j * n + j].abs();
            if !above || !d.is_finite() {
                return Err(NotPositive {
                    column: j,
                    pivot: d,
                });
            }
            fill_column(a, &mut l, n, j, d.sqrt());
        }
        Ok(Cholesky::with_reciprocals(n, l))
    }

    /// The factor of a symmetric positive semi-definite matrix (a covariance with terms held
    /// at 0): a pivot that is not positive (to 1e-300 of its diagonal entry) gives a zero
    /// column, so that `L L'` still reproduces the matrix on the directions that vary.
    pub fn semidefinite(a: &[f64], n: usize) -> Self {
        assert_eq!(a.len(), n * n, "matrix size");
        let mut l = vec![0.0; n * n];
        for j in 0..n {
            let d = pivot(a, &l, n, j);
            let floor = 1e-300 * a[j * n + j].abs().max(1e-300);
            if !d.is_finite() || d <= floor {
                continue;
            }
            fill_column(a, &mut l, n, j, d.sqrt());
        }
        Cholesky::with_reciprocals(n, l)
    }

    fn with_reciprocals(n: usize, l: Vec<f64>) -> Self {
        let inv_diag = (0..n)
            .map(|j| {
                let d = l[j * n + j];
                if d == 0.0 {
                    0.0
                } else {
                    1.0 / d
                }
            })
            .collect();
        Cholesky { n, l, inv_diag }
    }

    /// The order `n`.
    pub fn order(&self) -> usize {
        self.n
    }

    /// `L[i][j]`.
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.l[i * self.n + j]
    }

    /// Column `j` of `L`.
    pub fn column(&self, j: usize) -> Vec<f64> {
        (0..self.n).map(|i| self.at(i, j)).collect()
    }

    /// `log det A = 2 sum_j ln l_jj`.
    pub fn log_det(&self) -> f64 {
        let mut s = 0.0;
        for j in 0..self.n {
            s += 2.0 * self.at(j, j).ln();
        }
        s
    }

    /// Solve `A x = b` in place (`b` becomes `x`): forward with `L`, back with `L'` (a
    /// positive-definite factor: a zero column of [`Cholesky::semidefinite`] gives 0 there).
    pub fn solve(&self, b: &mut [f64]) {
        self.solve_n(b, self.n);
    }

    /// [`Cholesky::solve`] for an order known when compiling (the simulator's 6 x 6 inertia
    /// matrix, solved at every derivative): the same arithmetic, its loops unrolled.
    pub fn solve_fixed<const N: usize>(&self, b: &mut [f64; N]) {
        assert_eq!(self.n, N, "right-hand side size");
        self.solve_n(b, N);
    }

    #[inline(always)]
    fn solve_n(&self, b: &mut [f64], n: usize) {
        assert_eq!(b.len(), n, "right-hand side size");
        let (l, inv) = (&self.l[..n * n], &self.inv_diag[..n]);
        for (i, row) in l.chunks_exact(n).enumerate() {
            let s: f64 = row[..i].iter().zip(&b[..i]).map(|(l, x)| l * x).sum();
            b[i] = (b[i] - s) * inv[i];
        }
        for i in (0..n).rev() {
            let mut s = 0.0;
            for k in i + 1..n {
                s += l[k * n + i] * b[k];
            }
            b[i] = (b[i] - s) * inv[i];
        }
    }
}

/// The pivots `d_j` of the Cholesky factorisation of the row-major `n x n` matrix `a` (the
/// pivots of Gaussian elimination without exchanges), up to and including the first that is
/// not positive: all positive exactly when `a` is positive definite, and the smallest says
/// how far it is from losing that.
pub fn cholesky_pivots(a: &[f64], n: usize) -> Vec<f64> {
    assert_eq!(a.len(), n * n, "matrix size");
    let mut l = vec![0.0; n * n];
    let mut out = Vec::with_capacity(n);
    for j in 0..n {
        let d = pivot(a, &l, n, j);
        out.push(d);
        let positive = d > 0.0;
        if !positive {
            break;
        }
        fill_column(a, &mut l, n, j, d.sqrt());
    }
    out
}

/// The inverse of a symmetric 3 x 3 matrix by cofactors; `None` when it is singular (the
/// determinant within 1e-12 of the diagonal's product, or NaN).
pub fn invert_symmetric3(a: [[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let cof = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        a[r0][c0] * a[r1][c1] - a[r0][c1] * a[r1][c0]
    };
    let det: f64 = (0..3).map(|j| a[0][j] * cof(0, j)).sum();
    let scale = a[0][0].abs() * a[1][1].abs() * a[2][2].abs();
    if det.is_nan() || det.abs() <= 1e-12 * scale {
        return None;
    }
    Some(std::array::from_fn(|i| {
        std::array::from_fn(|j| cof(j, i) / det)
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A = [[4, 2, 2], [2, 5, 3], [2, 3, 6]] = L L' with L = [[2, 0, 0], [1, 2, 0],
    /// [1, 1, 2]] (worked by hand), det A = 64.
    const A: [f64; 9] = [4.0, 2.0, 2.0, 2.0, 5.0, 3.0, 2.0, 3.0, 6.0];

    #[test]
    fn factors_solves_and_takes_the_log_determinant_of_a_matrix_worked_by_hand() {
        let c = Cholesky::new(&A, 3, 0.0).unwrap();
        let l = [[2.0, 0.0, 0.0], [1.0, 2.0, 0.0], [1.0, 1.0, 2.0]];
        for i in 0..3 {
            for j in 0..3 {
                assert!((c.at(i, j) - l[i][j]).abs() < 1e-15, "{i} {j}");
            }
        }
        assert!((c.log_det() - 64f64.ln()).abs() < 1e-14);
        // A x = b with x = [1, -1, 2]: b = [6, 3, 11].
        let mut b = [6.0, 3.0, 11.0];
        c.solve(&mut b);
        for (x, want) in b.iter().zip([1.0, -1.0, 2.0]) {
            assert!((x - want).abs() < 1e-14, "{b:?}");
        }
        assert_eq!(cholesky_pivots(&A, 3), vec![4.0, 4.0, 4.0]);
        let inv = invert_symmetric3([[4.0, 2.0, 2.0], [2.0, 5.0, 3.0], [2.0, 3.0, 6.0]]).unwrap();
        // (A^-1 A)[0][0] = 1 and [0][1] = 0.
        let r0: Vec<f64> = (0..3)
            .map(|j| (0..3).map(|k| inv[0][k] * A[k * 3 + j]).sum())
            .collect();
        assert!((r0[0] - 1.0).abs() < 1e-14 && r0[1].abs() < 1e-14 && r0[2].abs() < 1e-14);
    }

    #[test]
    fn refuses_an_indefinite_matrix_and_a_semidefinite_one_gets_a_zero_column() {
        // [[1, 2], [2, 1]]: the second pivot is 1 - 4 = -3.
        let e = Cholesky::new(&[1.0, 2.0, 2.0, 1.0], 2, 0.0).unwrap_err();
        assert_eq!((e.column, e.pivot), (1, -3.0));
        assert_eq!(cholesky_pivots(&[1.0, 2.0, 2.0, 1.0], 2), vec![1.0, -3.0]);
        assert!(Cholesky::new(&[f64::NAN, 0.0, 0.0, 1.0], 2, 0.0).is_err());
        // A term held at 0 (its row and column zero): the factor has a zero column there and
        // still reproduces the matrix.
        let a = [4.0, 0.0, 2.0, 0.0, 0.0, 0.0, 2.0, 0.0, 5.0];
        let c = Cholesky::semidefinite(&a, 3);
        assert_eq!(c.column(1), vec![0.0, 0.0, 0.0]);
        for i in 0..3 {
            for j in 0..3 {
                let llt: f64 = (0..3).map(|k| c.at(i, k) * c.at(j, k)).sum();
                assert!((llt - a[i * 3 + j]).abs() < 1e-14, "{i} {j}");
            }
        }
        assert!(invert_symmetric3([[1.0, 2.0, 0.0], [2.0, 4.0, 0.0], [0.0, 0.0, 1.0]]).is_none());
    }
}
