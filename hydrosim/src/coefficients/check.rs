//! The physical sense of a coefficient file read from disk (written by hand or by another
//! tool), checked by [`CoefficientFile::check`] on every read: a water density, finite
//! numbers within [`MAX_MAGNITUDE`], standard errors and uncertainties >= 0, an added-mass
//! matrix that is symmetric and positive semi-definite, one set per rudder angle, axis and
//! direction, points of their set's direction with no run counted twice, and diagonal
//! damping that opposes the motion over the set's speeds (unless the file was fitted
//! without that constraint) and each term <= 0 where a set says it was held there. Each
//! problem names the key path.

use super::CoefficientFile;

/// Largest relative asymmetry of the added-mass matrix accepted (rounding of a written file).
const ASYMMETRY: f64 = 1e-6;

/// Whether the symmetric `m` (rows and columns scaled by the root of their diagonal, so
/// that kg and kg m^2 compare) is positive semi-definite to 1e-9: a zero diagonal entry's
/// row must be zero too. `Err` names the first index at which it is not.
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
    // Semi-definite to `tol` exactly when `A + tol I` is positive definite (its smallest
    // eigenvalue above -tol): Cholesky of the shifted matrix says, and where it stops.
    let a: Vec<f64> = (0..36)
        .map(|k| {
            let (i, j) = (k / 6, k % 6);
            m[i][j] * s[i] * s[j] + if i == j { tol } else { 0.0 }
        })
        .collect();
    crate::numerics::Cholesky::new(&a, 6, 0.0)
        .map(|_| ())
        .map_err(|e| e.column)
}

impl CoefficientFile {
    /// The problems a simulator must not fly with, as `(key path, what was expected)`.
    pub fn check(&self) -> Result<(), (String, String)> {
        let rho = self.density_kg_m3;
        if !(500.0..=2000.0).contains(&rho) {
            return Err((
                "$.density_kg_m3".into(),
                format!("a water density from 500 to 2000 kg/m^3, found {rho:?}"),
            ));
        }
        let m = &self.added_mass.matrix;
        let max = m.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        for i in 0..6 {
            for j in 0..6 {
                if !m[i][j].is_finite() {
                    return Err((
                        format!("$.added_mass.matrix[{i}][{j}]"),
                        format!("a finite added mass, found {:?}", m[i][j]),
                    ));
                }
                if (m[i][j] - m[j][i]).abs() > ASYMMETRY * max {
                    return Err((
                        format!("$.added_mass.matrix[{i}][{j}]"),
                        format!(
                            "a symmetric added-mass matrix (potential flow gives one), found {:?} against {:?} at [{j}][{i}]",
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
                    "a positive semi-definite added-mass matrix (a fluid's kinetic energy is never negative; a negative added mass makes thrust push the robot backwards), found {:?} on the diagonal and not positive semi-definite from row {k}",
                    m[k][k]
                ),
            ));
        }
        // A fit run with `[fit] dissipative = false` may leave a diagonal that adds energy
        // at some speed: the file says so, and only then is it not refused.
        let dissipative = self
            .provenance
            .settings
            .pointer("/fit/dissipative")
            .and_then(serde_json::Value::as_bool)
            .unwrap_or(true);
        for (s, set) in self.sets.iter().enumerate() {
            check_set(s, set, dissipative)?;
            let d = &set.set;
            let same = self.sets[..s].iter().position(|o| {
                o.set.axis == d.axis
                    && o.set.direction == d.direction
                    && o.set.rudder_deg == d.rudder_deg
            });
            if let Some(o) = same {
                return Err((
                    format!("$.sets[{s}]"),
                    format!(
                        "one set per rudder angle, axis and direction, found a second {:?} {:?} set at rudder {} degrees (the first is $.sets[{o}])",
                        d.axis, d.direction, d.rudder_deg
                    ),
                ));
            }
        }
        for (i, r) in self.rudder.iter().enumerate() {
            check_rudder(i, r)?;
        }
        check_manoeuvring_shapes(self)
    }
}

/// Each manoeuvring fit has as many terms, values and standard errors as its covariance has
/// rows and columns (a draw takes its Cholesky columns).
fn check_manoeuvring_shapes(file: &CoefficientFile) -> Result<(), Problem> {
    for (p, plane) in file
        .manoeuvring
        .iter()
        .flat_map(|m| m.planes.iter().enumerate())
    {
        for (f, fit) in plane.fits.iter().enumerate() {
            let n = fit.values.len();
            let square = fit.covariance.len() == n && fit.covariance.iter().all(|r| r.len() == n);
            if fit.terms.len() != n || fit.std_error.len() != n || !square {
                return Err((
                    format!("$.manoeuvring.planes[{p}].fits[{f}]"),
                    format!(
                        "as many terms, values and standard errors and an n x n covariance, found {} terms, {n} values, {} standard errors and a covariance of {} rows",
                        fit.terms.len(),
                        fit.std_error.len(),
                        fit.covariance.len()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// One direction's rudder model: a usable planform, bounded coefficients and standard
/// errors of at least 0.
fn check_rudder(i: usize, r: &super::rudder_model::RudderFit) -> Result<(), Problem> {
    r.geometry
        .check()
        .map_err(|m| (format!("$.rudder[{i}].geometry"), m))?;
    for (k, t) in r.terms.iter().enumerate() {
        let key = |f: &str| format!("$.rudder[{i}].terms[{k}].{f}");
        bounded(key("coefficient"), t.coefficient, "coefficient", false)?;
        bounded(key("std_error"), t.std_error, "standard error", true)?;
    }
    let products = [
        ("c_y_m2", r.c_y_m2),
        ("c_x_m2", r.c_x_m2),
        ("lever_m", r.lever_m),
        ("height_m", r.height_m),
        ("one_plus_a_h", r.one_plus_a_h),
        ("one_minus_t_r", r.one_minus_t_r),
    ];
    for (name, e) in products {
        if let Some(e) = e {
            let key = format!("$.rudder[{i}].{name}");
            bounded(format!("{key}.value"), e.value, "value", false)?;
            bounded(
                format!("{key}.std_error"),
                e.std_error,
                "standard error",
                true,
            )?;
        }
    }
    Ok(())
}

/// The largest magnitude of any coefficient, standard error or point value a file may hold:
/// the quadratic yaw damping of a 500 m hull (`0.5 rho L^5`) is about 1e16, so a larger
/// number is a corrupted or hand-typed one (1e300 would print as 300 digits downstream).
pub const MAX_MAGNITUDE: f64 = 1e20;

type Problem = (String, String);

/// A finite number within [`MAX_MAGNITUDE`] (and at least 0 where `non_negative`).
fn bounded(key: String, v: f64, what: &str, non_negative: bool) -> Result<(), Problem> {
    if v.is_finite() && v.abs() <= MAX_MAGNITUDE && !(non_negative && v < 0.0) {
        return Ok(());
    }
    let sign = if non_negative { " of at least 0" } else { "" };
    Err((
        key,
        format!("a finite {what}{sign} within {MAX_MAGNITUDE:e}, found {v:?}"),
    ))
}

/// One set: finite bounded coefficients, a rudder angle within +-90 degrees, standard
/// errors of at least 0, points of the set's direction with non-negative uncertainties and no run twice,
/// and a diagonal that dissipates over the set's speeds (see [`check_diagonal`]).
fn check_set(s: usize, set: &super::FittedSet, dissipative: bool) -> Result<(), Problem> {
    let d = &set.set;
    for (key, v) in [("linear", &d.linear), ("quadratic", &d.quadratic)] {
        for (i, x) in v.iter().enumerate() {
            bounded(format!("$.sets[{s}].{key}[{i}]"), *x, "coefficient", false)?;
        }
    }
    if !d.rudder_deg.is_finite() || d.rudder_deg.abs() > 90.0 {
        return Err((
            format!("$.sets[{s}].rudder_deg"),
            format!(
                "a rudder angle within +-90 degrees, found {:?}",
                d.rudder_deg
            ),
        ));
    }
    for (c, st) in set.stats.iter().enumerate() {
        for (k, e) in st.std_error.iter().enumerate() {
            bounded(
                format!("$.sets[{s}].stats[{c}].std_error[{k}]"),
                *e,
                "standard error",
                true,
            )?;
        }
    }
    check_points(s, set)?;
    check_diagonal(s, set, dissipative)
}

/// The points of set `s`: each of the set's direction, with finite bounded values and
/// uncertainties >= 0, no run of one batch twice.
fn check_points(s: usize, set: &super::FittedSet) -> Result<(), Problem> {
    let sign = set.set.direction.sign();
    for (k, p) in set.points.iter().enumerate() {
        let at = |key: &str| format!("$.sets[{s}].points[{k}].{key}");
        if !(p.nu.is_finite() && p.nu * sign > 0.0 && p.nu.abs() <= 50.0) {
            return Err((
                at("nu"),
                format!(
                    "a velocity of the set's direction ({:?}), nonzero and within 50 m/s, found {:?}",
                    set.set.direction, p.nu
                ),
            ));
        }
        for c in 0..6 {
            bounded(at(&format!("tau[{c}]")), p.tau[c], "force or moment", false)?;
            bounded(
                at(&format!("uncertainty[{c}]")),
                p.uncertainty[c],
                "uncertainty",
                true,
            )?;
            bounded(
                at(&format!("precision[{c}]")),
                p.precision[c],
                "precision",
                true,
            )?;
        }
        // A repeat fitted beside its original has the same run name from another batch.
        let batch = |q: &super::PointRecord| q.origin.as_ref().map(|o| o.batch.clone());
        let twice = |q: &super::PointRecord| q.run == p.run && batch(q) == batch(p);
        if let Some(o) = set.points[..k].iter().position(twice) {
            return Err((
                at("run"),
                format!(
                    "each run once in a set, found '{}' again (first at points[{o}]): it would be counted twice",
                    p.run
                ),
            ));
        }
    }
    Ok(())
}

/// The diagonal term of set `s` (X of a u set, Y of a v set, Z of a w set) must oppose the
/// motion: `L + Q |nu| <= 0` at the smallest and largest speed of its points (0.1 and 2 m/s
/// when it records none) unless the file was fitted without the dissipativity constraint
/// (`dissipative` false) or from one speed, or the set is borrowed from the other
/// direction, and each term <= 0 where the fit held it at that bound.
fn check_diagonal(s: usize, set: &super::FittedSet, dissipative: bool) -> Result<(), Problem> {
    let d = &set.set;
    let i = d.axis.index();
    let (l, q) = (d.linear[i], d.quadratic[i]);
    if set.stats.get(i).is_some_and(|st| st.constrained) {
        for (key, v) in [("linear", l), ("quadratic", q)] {
            if v > 0.0 {
                return Err((
                    format!("$.sets[{s}].{key}[{i}]"),
                    format!(
                        "a dissipative diagonal term (<= 0: the set was fitted with that constraint), found {v:?}"
                    ),
                ));
            }
        }
    }
    // A series of one speed is fitted by its quadratic term alone, without the constraint
    // (the fit has nothing to trade it against), so the file may hold what its point says.
    // A set borrowed from the other direction is its source set mirrored, checked there.
    let one_speed = set.stats.get(i).is_some_and(|st| st.n_points < 2);
    let borrowed = set.source != super::SetSource::Cfd;
    if !dissipative || one_speed || borrowed {
        return Ok(());
    }
    let speeds = set.points.iter().map(|p| p.nu.abs());
    let (lo, hi) = speeds.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let (lo, hi) = if set.points.is_empty() {
        (0.1, 2.0)
    } else {
        (lo, hi)
    };
    if let Some(v) = [lo, hi].into_iter().find(|v| l + q * v > 0.0) {
        return Err((
            format!("$.sets[{s}].linear[{i}]"),
            format!(
                "a diagonal damping that opposes the motion (L + Q |nu| <= 0 over the set's speeds), found L = {l}, Q = {q}: at {v} m/s it pushes the robot along (a sign flipped by hand?)"
            ),
        ));
    }
    Ok(())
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
