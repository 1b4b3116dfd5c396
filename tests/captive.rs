//! Captive-model series as published: Roddy (1990), the SUBOFF model's drift and angle-of-
//! attack series (DTRC/SHD-1298-08, Appendix B and Table 4; fixtures and their provenance in
//! `tests/fixtures/roddy1990/README.md`), with no single-axis runs beside them. They are
//! fitted as total forces with an offset, and the prime derivatives are compared with an
//! ordinary least squares of the published primes worked out here, and with Table 4.

use crate::root;
use hydrofit::{batch, fit};
use hydrosim::coefficients::manoeuvring::{ModelForm, Plane, Regressor};
use hydrosim::frame::ForceComponent;

/// Solve the normal equations of `rows` (n x p) and `y` by Gaussian elimination: the
/// coefficients and their standard errors from the residual variance.
fn ols(rows: &[Vec<f64>], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let p = rows[0].len();
    let mut a = vec![vec![0.0; 2 * p]; p];
    let mut b = vec![0.0; p];
    for (r, &v) in rows.iter().zip(y) {
        for i in 0..p {
            b[i] += r[i] * v;
            for j in 0..p {
                a[i][j] += r[i] * r[j];
            }
        }
    }
    for (i, row) in a.iter_mut().enumerate() {
        row[p + i] = 1.0; // [A | I] -> [I | A^-1]
    }
    for c in 0..p {
        let piv = (c..p)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, piv);
        let d = a[c][c];
        a[c].iter_mut().for_each(|v| *v /= d);
        for r in 0..p {
            if r != c {
                let f = a[r][c];
                let pivot_row = a[c].clone();
                a[r].iter_mut()
                    .zip(&pivot_row)
                    .for_each(|(v, w)| *v -= f * w);
            }
        }
    }
    let inv: Vec<Vec<f64>> = a.iter().map(|r| r[p..].to_vec()).collect();
    let beta: Vec<f64> = (0..p)
        .map(|i| (0..p).map(|j| inv[i][j] * b[j]).sum())
        .collect();
    let rss: f64 = rows
        .iter()
        .zip(y)
        .map(|(r, v)| v - r.iter().zip(&beta).map(|(x, c)| x * c).sum::<f64>())
        .map(|e| e * e)
        .sum();
    let s2 = rss / (rows.len() - p) as f64;
    (beta, (0..p).map(|i| (s2 * inv[i][i]).sqrt()).collect())
}

/// The published table's rows: (point, angle in degrees, primes by column name).
fn table(file: &str) -> Vec<(u32, f64, std::collections::HashMap<String, f64>)> {
    let text = std::fs::read_to_string(root().join("tests/fixtures/roddy1990").join(file)).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let map = head
                .iter()
                .zip(&f)
                .filter_map(|(h, v)| Some((h.to_string(), v.parse::<f64>().ok()?)))
                .collect::<std::collections::HashMap<_, _>>();
            (f[0].parse().unwrap(), map["attack_or_drift_deg"], map)
        })
        .filter(|(_, angle, _)| *angle != 0.0)
        .collect()
}

/// The nondimensional value of regressor `t` at angle `angle` (deg) of `plane`, per U^2:
/// with hydrofit's drift beta = -Roddy's, v/U = sin(-angle); w/U = sin(alpha).
fn regressor(t: Regressor, plane: Plane, angle: f64) -> f64 {
    let a = angle.to_radians();
    let (u, s) = match plane {
        Plane::Horizontal => (a.cos(), (-a).sin()),
        Plane::Vertical => (a.cos(), a.sin()),
    };
    match t {
        Regressor::Offset => 1.0,
        Regressor::UV | Regressor::UW => u * s,
        Regressor::VAbsV | Regressor::WAbsW => s * s.abs(),
        _ => panic!("{t:?} not in this test"),
    }
}

/// Fit the fixture `dir` and compare each `(component, prime column, lift term, symbol,
/// Table 4 value)` with the least squares of the published primes on the same terms.
fn compare(
    dir: &str,
    file: &str,
    plane: Plane,
    cases: &[(ForceComponent, &str, Regressor, &str, f64)],
) {
    let b = batch::load(&root().join("tests/fixtures/roddy1990").join(dir)).unwrap();
    let (f, summary) = fit::fit_batch(&b).unwrap();
    assert!(f.sets.is_empty(), "no single-axis sets");
    let m = f.manoeuvring.as_ref().expect("the captive runs are fitted");
    assert!(summary.excluded.is_empty(), "{:?}", summary.excluded);
    let pf = m.plane(plane).unwrap();
    assert_eq!(pf.form, ModelForm::Total);
    let prime = m.prime.as_ref().unwrap();
    let rows = table(file);
    let (l, rho, u) = (prime.length_m, prime.density_kg_m3, prime.speed_mps);
    for &(c, column, lift, symbol, table4) in cases {
        let d = pf.fit_of(c).unwrap();
        let dropped: Vec<&str> = d.dropped.iter().map(|r| r.run.as_str()).collect();
        let kept: Vec<_> = rows
            .iter()
            .filter(|(p, _, _)| !dropped.iter().any(|r| r.contains(&format!("p{p:03}-"))))
            .collect();
        let x: Vec<Vec<f64>> = kept
            .iter()
            .map(|(_, a, _)| d.terms.iter().map(|&t| regressor(t, plane, *a)).collect())
            .collect();
        let y: Vec<f64> = kept.iter().map(|(_, _, m)| m[column]).collect();
        let (beta, se) = ols(&x, &y);
        let k = d.terms.iter().position(|&t| t == lift).unwrap();
        let ours = prime
            .derivatives
            .iter()
            .find(|p| p.symbol == symbol)
            .unwrap();
        let rel = (ours.value - beta[k]) / beta[k];
        eprintln!(
            "{dir} {symbol}: fit {:.6} +- {:.6}, independent least squares {:.6} +- {:.6} ({:+.3} %), Table 4 {table4:.6} ({:+.1} %); terms {:?}, {} runs dropped",
            ours.value,
            ours.std_error,
            beta[k],
            se[k],
            100.0 * rel,
            100.0 * (ours.value - table4) / table4,
            d.terms.iter().map(|t| t.name()).collect::<Vec<_>>(),
            dropped.len()
        );
        assert!(rel.abs() < 0.005, "{symbol}: {rel}");
        // Every other term (the offset, the cross-flow term) within its standard error of
        // the independent one, in the file's units: prime x 0.5 rho U^2 L^k.
        let k_len = if c.kind().index() == 0 { 2 } else { 3 };
        let scale = 0.5 * rho * u * u * l.powi(k_len);
        for (j, t) in d.terms.iter().enumerate() {
            let ours_dim = d.values[j] * if *t == Regressor::Offset { 1.0 } else { u * u };
            let theirs = beta[j] * scale;
            assert!(
                (ours_dim - theirs).abs()
                    < d.std_error[j] * if *t == Regressor::Offset { 1.0 } else { u * u },
                "{symbol} {}: {ours_dim} against {theirs}",
                t.name()
            );
        }
        let (off, off_se) = d.get(Regressor::Offset).expect("the offset is fitted");
        eprintln!(
            "{dir} {}: offset {off:.3} +- {off_se:.3} ({}significant at 2 se)",
            c.name(),
            if off.abs() > 2.0 * off_se { "" } else { "not " }
        );
    }
}

#[test]
fn roddy_drift_series_config2_gives_the_least_squares_derivatives_and_its_offset() {
    compare(
        "config2_drift",
        "roddy1990_appB_config2_horizontal_fully_appended.csv",
        Plane::Horizontal,
        &[
            (ForceComponent::N, "Nprime", Regressor::UV, "N'v", -0.013648),
            (ForceComponent::Y, "Yprime", Regressor::UV, "Y'v", -0.027834),
        ],
    );
}

#[test]
fn roddy_angle_of_attack_series_config1_gives_the_least_squares_derivatives() {
    compare(
        "config1_attack",
        "roddy1990_appB_config1_vertical_fully_appended.csv",
        Plane::Vertical,
        &[
            (ForceComponent::M, "Mprime", Regressor::UW, "M'w", 0.010324),
            (ForceComponent::Z, "Zprime", Regressor::UW, "Z'w", -0.013910),
        ],
    );
}

/// Write a rotating-arm-only batch (yaw rates +-0.05 to +-0.3 rad/s at 0.6 and 1.2 m/s, no
/// single-axis runs) in body axes about CO, from the total-force model
/// `Y = Y0 + Y_ur u r`, `N = N0 + N_ur u r`, `K = K0 + K_ur u r`,
/// `X = X_uu u|u| + X_rr r^2`, each value with normal noise of 0.5 % of it plus 4 mN
/// (2 mN m); Z and M are 0 plus noise.
fn rotating_arm_batch(dir: &std::path::Path, truth: &[f64; 8], seed: u64) {
    let [y0, y_ur, n0, n_ur, k0, k_ur, x_uu, x_rr] = *truth;
    let mut rng = hydrofit::random::Rng::stream(seed, 0);
    std::fs::create_dir_all(dir.join("runs")).unwrap();
    let mut manifest = String::from("file,rudder_deg,axis,direction,speed_mps,yaw_rate_rad_s\n");
    for (k, u) in [0.6, 1.2].into_iter().enumerate() {
        for (j, r) in [
            -0.3, -0.25, -0.2, -0.15, -0.1, -0.05, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3,
        ]
        .into_iter()
        .enumerate()
        {
            let tau = [
                x_uu * u * u + x_rr * r * r,
                y0 + y_ur * u * r,
                0.0,
                k0 + k_ur * u * r,
                0.0,
                n0 + n_ur * u * r,
            ];
            let noisy: Vec<f64> = tau
                .iter()
                .enumerate()
                .map(|(c, v)| {
                    let floor = if c < 3 { 0.004 } else { 0.002 };
                    v + (0.005 * v.abs() + floor) * rng.normal()
                })
                .collect();
            let name = format!("runs/arm_{k}_{j}-rfile.out");
            let mut text = String::from(
                "\"arm\"\n\"Iteration\" \"fx etc..\"\n(\"Iteration\" \"fx\" \"fy\" \"fz\" \"mx\" \"my\" \"mz\")\n",
            );
            for it in 1..=60 {
                let row: Vec<String> = noisy.iter().map(|v| format!("{v:.12e}")).collect();
                text.push_str(&format!("{it} {}\n", row.join(" ")));
            }
            std::fs::write(dir.join(&name), text).unwrap();
            manifest.push_str(&format!("{name},0,x,+,{u},{r}\n"));
        }
    }
    std::fs::write(dir.join("cases.csv"), manifest).unwrap();
    std::fs::write(
        dir.join("batch.toml"),
        "density_kg_m3 = 1025.0\nvelocity = \"body\"\n\n[frame]\nbody_x = \"+x\"\nbody_y = \"+y\"\nbody_z = \"+z\"\ncfd_origin_m = [0.0, 0.0, 0.0]\n\n[moments]\ncentre_m = [0.0, 0.0, 0.0]\n\n[convergence]\nwindow_fraction = 1.0\n\n[grid]\nrudder_deg = []\n",
    )
    .unwrap();
}

#[test]
fn a_rotating_arm_only_batch_gives_its_known_derivatives_with_calibrated_errors() {
    // 50 seeds (release) of a rotating-arm series with no single-axis runs: Y_ur, N_ur,
    // K_ur and the offsets recovered within 3 % (the lift terms) on every seed, and the
    // standard errors calibrated over all of them. With 24 runs and 2 terms a term's error
    // over its standard error is Student's t with 22 degrees of freedom: within 1 se
    // 0.672, within 2 se 0.942.
    let truth = [0.05, 12.0, -0.02, -4.5, 0.01, 0.3, -2.0, -6.0];
    let seeds = if cfg!(debug_assertions) { 8 } else { 50 };
    let mut z = Vec::new();
    for seed in 0..seeds {
        let dir = tempfile::tempdir().unwrap();
        rotating_arm_batch(dir.path(), &truth, seed);
        let b = batch::load(dir.path()).unwrap();
        let (f, summary) = fit::fit_batch(&b).unwrap();
        assert!(summary.excluded.is_empty(), "{:?}", summary.excluded);
        let m = f.manoeuvring.as_ref().unwrap();
        let pf = m.plane(Plane::Horizontal).unwrap();
        assert_eq!(pf.form, ModelForm::Total);
        for (c, k) in [
            (ForceComponent::Y, 0),
            (ForceComponent::N, 2),
            (ForceComponent::K, 4),
        ] {
            let d = pf.fit_of(c).unwrap();
            assert!(d.dropped.is_empty(), "seed {seed} {c:?}: {:?}", d.dropped);
            let (off, off_se) = d.get(Regressor::Offset).unwrap();
            let (lift, lift_se) = d.get(Regressor::UR).unwrap();
            assert!(
                (lift - truth[k + 1]).abs() < 0.03 * truth[k + 1].abs(),
                "seed {seed} {c:?}: {lift} against {}",
                truth[k + 1]
            );
            z.push(((off - truth[k]) / off_se).abs());
            z.push(((lift - truth[k + 1]) / lift_se).abs());
        }
    }
    let n = z.len() as f64;
    let within = |c: f64| z.iter().filter(|&&v| v <= c).count() as f64 / n;
    let max = z.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "rotating arm, {seeds} seeds: {} terms, within 1 se {:.3}, within 2 se {:.3}, max {max:.2}",
        z.len(),
        within(1.0),
        within(2.0)
    );
    if seeds >= 50 {
        // 3 binomial standard deviations of n / 2 independent pairs.
        let band = |p: f64| 3.0 * (p * (1.0 - p) / (n / 2.0)).sqrt();
        assert!((within(1.0) - 0.672).abs() < band(0.672), "{}", within(1.0));
        assert!((within(2.0) - 0.942).abs() < band(0.942), "{}", within(2.0));
        assert!(max < 5.0, "{max}");
    }
}
