//! The physical sense of a coefficient file read from disk (written by hand or by another
//! tool): a water density, finite numbers, an added-mass matrix that is symmetric and
//! positive semi-definite, and dissipative diagonal damping where a set says it was
//! constrained so. Each problem names the key path.

use super::CoefficientFile;

/// Largest relative asymmetry of the added-mass matrix accepted (rounding of a written file).
const ASYMMETRY: f64 = 1e-6;

/// Whether the symmetric `m` (rows and columns scaled by the root of their diagonal, so
/// that kg and kg m^2 compare) is positive semi-definite: an LDL^T factorisation whose
/// pivots are >= -`tol`, a zero pivot's column being zero too. `Err` names the first index
/// at which it is not.
fn positive_semidefinite(m: &[[f64; 6]; 6]) -> Result<(), usize> {
    let tol = 1e-9;
    let s: Vec<f64> = (0..6)
        .map(|i| {
            if m[i][i] > 0.0 {
                1.0 / m[i][i].sqrt()
            } else {
                0.0
            }
        })
        .collect();
    for i in 0..6 {
        if m[i][i] < 0.0 {
            return Err(i);
        }
        if m[i][i] == 0.0 && (0..6).any(|j| m[i][j] != 0.0) {
            return Err(i);
        }
    }
    let a: Vec<[f64; 6]> = (0..6)
        .map(|i| std::array::from_fn(|j| m[i][j] * s[i] * s[j]))
        .collect();
    let mut l = [[0.0f64; 6]; 6];
    let mut d = [0.0f64; 6];
    for k in 0..6 {
        d[k] = a[k][k] - (0..k).map(|j| l[k][j] * l[k][j] * d[j]).sum::<f64>();
        if d[k] < -tol {
            return Err(k);
        }
        for i in k + 1..6 {
            let v = a[i][k] - (0..k).map(|j| l[i][j] * l[k][j] * d[j]).sum::<f64>();
            if d[k] <= tol {
                if v.abs() > 1e-6 {
                    return Err(k);
                }
                l[i][k] = 0.0;
            } else {
                l[i][k] = v / d[k];
            }
        }
    }
    Ok(())
}

impl CoefficientFile {
    /// The problems a simulator must not fly with, as `(key path, what was expected)`.
    pub fn check(&self) -> Result<(), (String, String)> {
        let rho = self.density_kg_m3;
        if !(500.0..=2000.0).contains(&rho) {
            return Err((
                "$.density_kg_m3".into(),
                format!("a water density from 500 to 2000 kg/m^3, found {rho}"),
            ));
        }
        let m = &self.added_mass.matrix;
        let max = m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        for i in 0..6 {
            for j in 0..6 {
                if !m[i][j].is_finite() {
                    return Err((
                        format!("$.added_mass.matrix[{i}][{j}]"),
                        format!("a finite added mass, found {}", m[i][j]),
                    ));
                }
                if (m[i][j] - m[j][i]).abs() > ASYMMETRY * max {
                    return Err((
                        format!("$.added_mass.matrix[{i}][{j}]"),
                        format!(
                            "a symmetric added-mass matrix (potential flow gives one), found {} against {} at [{j}][{i}]",
                            m[i][j], m[j][i]
                        ),
                    ));
                }
            }
        }
        if let Err(k) = positive_semidefinite(m) {
            return Err((
                format!("$.added_mass.matrix[{k}][{k}]"),
                format!(
                    "a positive semi-definite added-mass matrix (a fluid's kinetic energy is never negative; a negative added mass makes thrust push the robot backwards), found {} on the diagonal and not positive semi-definite from row {k}",
                    m[k][k]
                ),
            ));
        }
        for (s, set) in self.sets.iter().enumerate() {
            let d = &set.set;
            for (key, v) in [("linear", &d.linear), ("quadratic", &d.quadratic)] {
                if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                    return Err((
                        format!("$.sets[{s}].{key}[{i}]"),
                        format!("a finite coefficient, found {}", v[i]),
                    ));
                }
            }
            if !d.rudder_deg.is_finite() || d.rudder_deg.abs() > 90.0 {
                return Err((
                    format!("$.sets[{s}].rudder_deg"),
                    format!("a rudder angle within +-90 degrees, found {}", d.rudder_deg),
                ));
            }
            // A set whose fit held its diagonal at the dissipativity bound says it is
            // dissipative: its diagonal terms must then be <= 0.
            let i = d.axis.index();
            if set.stats.get(i).is_some_and(|st| st.constrained) {
                for (key, v) in [("linear", d.linear[i]), ("quadratic", d.quadratic[i])] {
                    if v > 0.0 {
                        return Err((
                            format!("$.sets[{s}].{key}[{i}]"),
                            format!(
                                "a dissipative diagonal term (<= 0: the set was fitted with that constraint), found {v}"
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::positive_semidefinite;

    #[test]
    fn semi_definite_matrices_with_zero_rows_pass_and_indefinite_ones_fail() {
        let mut m = [[0.0; 6]; 6];
        for (i, v) in [1.3, 16.0, 16.0, 0.0, 1.9, 1.9].into_iter().enumerate() {
            m[i][i] = v;
        }
        m[1][5] = 2.0;
        m[5][1] = 2.0;
        assert_eq!(positive_semidefinite(&m), Ok(()));
        // A coupling larger than the diagonal allows: sqrt(16 * 1.9) = 5.5 < 6.
        m[1][5] = 6.0;
        m[5][1] = 6.0;
        assert_eq!(positive_semidefinite(&m), Err(5));
        m[1][5] = 2.0;
        m[5][1] = 2.0;
        m[0][0] = -1.3;
        assert_eq!(positive_semidefinite(&m), Err(0));
    }
}
