//! The engine against closed forms and against explicit refits.

use super::constraints::{constrained_refit, nonpositive_qp};
use super::{fit, reweighted, FitError, PointCovariance};

/// `r' V^-1 r` with `V` dense, by Gauss-Jordan elimination: an independent reference.
fn dense_chi2(v: &[Vec<f64>], r: &[f64]) -> f64 {
    let n = r.len();
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let mut row = v[i].clone();
            row.push(r[i]);
            row
        })
        .collect();
    for c in 0..n {
        let piv = a[c][c];
        a[c].iter_mut().for_each(|v| *v /= piv);
        let pivot_row = a[c].clone();
        for (i, row) in a.iter_mut().enumerate() {
            if i != c {
                let f = row[c];
                row.iter_mut()
                    .zip(&pivot_row)
                    .for_each(|(v, p)| *v -= f * p);
            }
        }
    }
    (0..n).map(|i| r[i] * a[i][n]).sum()
}

/// A covariance `D + U U'` of five points with two shared columns, and its dense form.
fn shared_example() -> (PointCovariance, Vec<Vec<f64>>) {
    let d = [0.5, 0.8, 1.1, 0.6, 0.9];
    let u: Vec<Vec<f64>> = (0..5)
        .map(|k| vec![0.3 * k as f64 - 0.4, 0.2 + 0.1 * (k * k) as f64])
        .collect();
    let dense = (0..5)
        .map(|i| {
            (0..5)
                .map(|j| {
                    let s: f64 = (0..2).map(|c| u[i][c] * u[j][c]).sum();
                    s + if i == j { d[i] } else { 0.0 }
                })
                .collect()
        })
        .collect();
    (PointCovariance::shared(&d, u, true).unwrap(), dense)
}

#[test]
fn a_correlated_pair_is_weighted_as_the_closed_form_says() {
    // One column of ones: the GLS mean of two points with variances 1, 4 and covariance
    // c is (y1 (4 - c) + y2 (1 - c)) / (5 - 2c), variance (4 - c^2) / (5 - 2c).
    // V = D + U U' with U = [0.8, 1.875]: c = 1.5, D = diag(1 - 0.64, 4 - 3.515625).
    let c = 1.5;
    let v = PointCovariance::shared(&[0.36, 0.484375], vec![vec![0.8], vec![1.875]], true).unwrap();
    let g = fit(&[vec![1.0], vec![1.0]], &[2.0, 7.0], &v, 1e8).unwrap();
    let mean = (2.0 * (4.0 - c) + 7.0 * (1.0 - c)) / (5.0 - 2.0 * c);
    assert!((g.beta[0] - mean).abs() < 1e-12, "{}", g.beta[0]);
    let var = (4.0 - c * c) / (5.0 - 2.0 * c);
    assert!((g.xtvx_inv[0][0] - var).abs() < 1e-12);
}

#[test]
fn the_shared_error_enters_chi2_as_the_dense_inverse_does() {
    let (cov, dense) = shared_example();
    let r = [0.3, -1.2, 0.7, 2.0, -0.4];
    let want = dense_chi2(&dense, &r);
    assert!(
        (cov.chi2(&r) - want).abs() < 1e-10 * want,
        "{} {want}",
        cov.chi2(&r)
    );
    // And the fit's chi-square is that of its residuals.
    let x: Vec<Vec<f64>> = (0..5).map(|k| vec![1.0, k as f64]).collect();
    let y = [1.0, 2.5, 2.9, 4.2, 5.1];
    let g = fit(&x, &y, &cov, 1e8).unwrap();
    assert!((g.chi2 - dense_chi2(&dense, &g.resid)).abs() < 1e-10);
}

#[test]
fn the_engine_says_why_it_gives_no_fit() {
    let x: Vec<Vec<f64>> = (0..3).map(|i| vec![1.0, i as f64]).collect();
    let y = [1.0, 2.0, 3.0];
    // Lengths that do not match.
    let e = fit(&x, &y[..2], &PointCovariance::unit(2), 1e8).unwrap_err();
    assert_eq!(
        e,
        FitError::Shape {
            rows: 3,
            values: 2,
            covariance: 2
        }
    );
    let e = fit(&x, &y, &PointCovariance::unit(2), 1e8).unwrap_err();
    assert!(matches!(e, FitError::Shape { covariance: 2, .. }), "{e:?}");
    // Fewer points than columns.
    let wide = vec![vec![1.0, 2.0, 3.0]; 2];
    let e = fit(&wide, &y[..2], &PointCovariance::unit(2), 1e8).unwrap_err();
    assert_eq!(
        e,
        FitError::TooFewPoints {
            points: 2,
            columns: 3
        }
    );
    // A design whose condition number passes the limit: columns 1 and 1 + 1e-6 i.
    let near: Vec<Vec<f64>> = (0..3).map(|i| vec![1.0, 1.0 + 1e-6 * i as f64]).collect();
    let e = fit(&near, &y, &PointCovariance::unit(3), 1e4).unwrap_err();
    assert!(
        matches!(e, FitError::IllConditioned { condition, limit } if condition > 1e4 && limit == 1e4),
        "{e:?}"
    );
    assert!(e.to_string().contains("condition number"), "{e}");
    // A reweighting whose covariance cannot be formed.
    let e = reweighted(&x, &y, y.to_vec(), 2, 1e8, |_| None).unwrap_err();
    assert_eq!(e, FitError::NoCovariance);
}

#[test]
fn ordinary_least_squares_recovers_an_exact_plane_and_refuses_collinear_columns() {
    let x: Vec<Vec<f64>> = (0..6)
        .map(|i| vec![i as f64, (i * i) as f64 - 3.0])
        .collect();
    let y: Vec<f64> = x.iter().map(|r| 2.0 * r[0] - 0.5 * r[1]).collect();
    let g = fit(&x, &y, &PointCovariance::unit(6), 1e8).unwrap();
    assert!((g.beta[0] - 2.0).abs() < 1e-12 && (g.beta[1] + 0.5).abs() < 1e-12);
    assert!(g.chi2 < 1e-20 && g.dof == 4);
    let twice: Vec<Vec<f64>> = (0..6).map(|i| vec![i as f64, 2.0 * i as f64]).collect();
    // Collinear columns: singular, or a condition number beyond any limit; either way the
    // engine says which.
    let e = fit(&twice, &y, &PointCovariance::unit(6), 1e8).unwrap_err();
    assert!(
        matches!(e, FitError::Singular | FitError::IllConditioned { .. }),
        "{e:?}"
    );
    assert!(PointCovariance::weights(vec![1.0, 0.0]).is_none());
    assert!(PointCovariance::shared(&[1.0, -1.0], vec![vec![0.0], vec![0.0]], true).is_none());
}

#[test]
fn a_weighted_fit_solves_the_weighted_normal_equations() {
    let nu: [f64; 5] = [-0.3, -0.6, -0.9, -1.2, -1.5];
    let y = [0.71, 2.95, 6.2, 11.4, 17.0];
    let w = [400.0, 100.0, 25.0, 9.0, 4.0];
    let x: Vec<Vec<f64>> = nu.iter().map(|v| vec![*v, v * v.abs()]).collect();
    let f = fit(&x, &y, &PointCovariance::weights(w.to_vec()).unwrap(), 1e8).unwrap();
    // X'WX beta = X'Wy by hand (Cramer's rule).
    let (mut a, mut b, mut c, mut p, mut q) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for k in 0..5 {
        let (x1, x2) = (nu[k], nu[k] * nu[k].abs());
        a += w[k] * x1 * x1;
        b += w[k] * x1 * x2;
        c += w[k] * x2 * x2;
        p += w[k] * x1 * y[k];
        q += w[k] * x2 * y[k];
    }
    let det = a * c - b * b;
    let (l, qq) = ((c * p - b * q) / det, (a * q - b * p) / det);
    assert!((f.beta[0] - l).abs() < 1e-10 * l.abs().max(1.0));
    assert!((f.beta[1] - qq).abs() < 1e-10 * qq.abs().max(1.0));
    let cov = f.covariance();
    assert!((cov[0][0] - c / det).abs() < 1e-9 * (c / det));
    assert!((cov[1][1] - a / det).abs() < 1e-9 * (a / det));
    // The weighted leverages sum to the number of parameters.
    let h: f64 = (0..5).map(|k| f.leverage(k)).sum();
    assert!((h - 2.0).abs() < 1e-12);
}

#[test]
fn leaving_a_point_out_equals_refitting_without_it() {
    for shared in [false, true] {
        let (mut cov, _) = shared_example();
        if !shared {
            cov = PointCovariance::weights(vec![2.0, 1.25, 0.9, 1.7, 1.1]).unwrap();
        }
        let x: Vec<Vec<f64>> = (0..5)
            .map(|k| vec![1.0, k as f64, (k * k) as f64])
            .collect();
        let y = [1.0, 2.5, 2.9, 4.8, 9.1];
        let all = fit(&x, &y, &cov, 1e8).unwrap();
        for k in 0..5 {
            let keep: Vec<usize> = (0..5).filter(|&j| j != k).collect();
            let sub = PointCovariance {
                weights: keep.iter().map(|&j| cov.weights[j]).collect(),
                shared: keep.iter().map(|&j| cov.shared[j].clone()).collect(),
                m: cov.m,
                known: true,
            };
            let xs: Vec<Vec<f64>> = keep.iter().map(|&j| x[j].clone()).collect();
            let ys: Vec<f64> = keep.iter().map(|&j| y[j]).collect();
            let refit = fit(&xs, &ys, &sub, 1e8).unwrap();
            let left = all.leave_out(k).unwrap();
            for a in 0..3 {
                assert!(
                    (left.beta[a] - refit.beta[a]).abs() < 1e-9,
                    "{shared} {k} {a}"
                );
                for b in 0..3 {
                    let (l, r) = (left.xtvx_inv[a][b], refit.xtvx_inv[a][b]);
                    assert!((l - r).abs() < 1e-9 * r.abs().max(1.0), "{shared} {k}");
                }
            }
            assert!((left.chi2 - refit.chi2).abs() < 1e-9 * refit.chi2.max(1.0));
            assert_eq!(left.dof, refit.dof);
        }
    }
}

#[test]
fn sign_constraints_bind_only_the_bounded_terms() {
    // y = 1 + 0.5 x - 0.2 x^2 exactly, with the x term bounded at <= 0: the QP puts it at 0
    // and the free terms take up the rest; the intercept, unbounded, stays positive.
    let x: Vec<Vec<f64>> = (0..8)
        .map(|k| {
            let t = k as f64 * 0.5;
            vec![1.0, t, t * t]
        })
        .collect();
    let y: Vec<f64> = x.iter().map(|r| 1.0 + 0.5 * r[1] - 0.2 * r[2]).collect();
    let b = nonpositive_qp(&x, &y, None, &[false, true, true]).unwrap();
    assert!(b[1] <= 0.0 && b[1] > -1e-6 && b[0] > 1.0, "{b:?}");
    let (est, free) =
        constrained_refit(&x, &y, &PointCovariance::unit(8), &[false, true, true], 1e8).unwrap();
    assert_eq!(free, vec![true, false, true]);
    // The refit is the ordinary fit of the free columns: check against their normal
    // equations (two unknowns, Cramer's rule).
    let (mut a, mut bb, mut c, mut p, mut q) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (r, v) in x.iter().zip(&y) {
        a += r[0] * r[0];
        bb += r[0] * r[2];
        c += r[2] * r[2];
        p += r[0] * v;
        q += r[2] * v;
    }
    let det = a * c - bb * bb;
    assert!((est.beta[0] - (c * p - bb * q) / det).abs() < 1e-10);
    assert!((est.beta[1] - (a * q - bb * p) / det).abs() < 1e-10);
}
