//! LU factorisation with partial pivoting of a square row-major matrix, and solves with it:
//! the panel method's dense system and the simulator's inertia matrix when it is not
//! symmetric.

/// The matrix is singular to working precision: a pivot was zero or not finite.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("singular matrix: pivot {column} is {pivot:e}")]
pub struct Singular {
    /// Column (0-based) where elimination failed.
    pub column: usize,
    /// The pivot found there.
    pub pivot: f64,
}

/// An LU factorisation `P A = L U` of an `n x n` matrix, stored in place.
#[derive(Debug, Clone)]
pub struct Lu {
    n: usize,
    lu: Vec<f64>,
    pivots: Vec<usize>,
}

impl Lu {
    /// Factorise the row-major `n x n` matrix `a` (consumed).
    pub fn new(mut a: Vec<f64>, n: usize) -> Result<Self, Singular> {
        assert_eq!(a.len(), n * n, "matrix size");
        let scale = a.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
        let mut pivots = Vec::with_capacity(n);
        for k in 0..n {
            let (p, pivot) =
                (k..n)
                    .map(|i| (i, a[i * n + k]))
                    .fold((k, 0.0_f64), |best, (i, v)| {
                        if v.abs() > best.1.abs() {
                            (i, v)
                        } else {
                            best
                        }
                    });
            if !(pivot.is_finite() && pivot.abs() > scale * 1e-14) {
                return Err(Singular { column: k, pivot });
            }
            pivots.push(p);
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
            }
            let (upper, lower) = a.split_at_mut((k + 1) * n);
            let row_k = &upper[k * n..];
            for row in lower.chunks_exact_mut(n) {
                let f = row[k] / pivot;
                row[k] = f;
                if f != 0.0 {
                    for j in k + 1..n {
                        row[j] -= f * row_k[j];
                    }
                }
            }
        }
        Ok(Lu { n, lu: a, pivots })
    }

    /// Solve `A x = b` in place (`b` becomes `x`).
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        assert_eq!(b.len(), n, "right-hand side size");
        for (k, &p) in self.pivots.iter().enumerate() {
            b.swap(k, p);
        }
        for i in 0..n {
            let row = &self.lu[i * n..i * n + i];
            let s: f64 = row.iter().zip(&b[..i]).map(|(l, x)| l * x).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let row = &self.lu[i * n..(i + 1) * n];
            let s: f64 = row[i + 1..]
                .iter()
                .zip(&b[i + 1..])
                .map(|(u, x)| u * x)
                .sum();
            b[i] = (b[i] - s) / row[i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_worked_by_hand() {
        // 2x + y = 3, x + 3y = 5  =>  x = 4/5, y = 7/5; the first pivot needs no swap, the
        // permuted copy below needs one.
        let lu = Lu::new(vec![2.0, 1.0, 1.0, 3.0], 2).unwrap();
        let mut b = vec![3.0, 5.0];
        lu.solve(&mut b);
        assert!((b[0] - 0.8).abs() < 1e-15 && (b[1] - 1.4).abs() < 1e-15);
        let lu = Lu::new(vec![0.0, 1.0, 1.0, 0.0], 2).unwrap();
        let mut b = vec![2.0, 7.0];
        lu.solve(&mut b);
        assert_eq!(b, vec![7.0, 2.0]);
    }

    #[test]
    fn refuses_a_singular_matrix() {
        let e = Lu::new(vec![1.0, 2.0, 2.0, 4.0], 2).unwrap_err();
        assert_eq!(e.column, 1);
        assert!(Lu::new(vec![f64::NAN, 0.0, 0.0, 1.0], 2).is_err());
    }
}
