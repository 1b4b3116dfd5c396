//! Fitting: agreement with the ground truth of the example batch, outliers, the constrained
//! path against the analytic solution, partial batches, and the mirror / interpolation
//! identities of the coefficient file.

use crate::{root, write};
use hydrofit::batch;
use hydrofit::fit::{self, FitConfig};
use hydrofit::synth::{SynthOptions, Truth};
use hydrosim::coefficients::{AddedMassMethod, CoefficientFile, MIRROR};
use hydrosim::frame::{Direction, VelocityAxis};

fn example() -> (CoefficientFile, Truth) {
    let dir = root().join("cfd_results/example");
    let b = batch::load(&dir).unwrap();
    let (f, _) = fit::fit_batch(&b).unwrap();
    let truth: Truth =
        serde_json::from_str(&std::fs::read_to_string(dir.join("ground_truth.json")).unwrap())
            .unwrap();
    (f, truth)
}

/// The sampling standard deviation of the estimates of one series under the noise the
/// generator injected (`sigma` per point, independent), for the weights `w` the fit used:
/// the sandwich `(X'WX)^-1 X'W diag(sigma^2) W X (X'WX)^-1`, from the ground truth and not
/// from the fit's residuals.
pub fn true_se(nu: &[f64], w: &[f64], sigma: &[f64]) -> [f64; 2] {
    let (mut a, mut m) = ([[0.0; 2]; 2], [[0.0; 2]; 2]);
    for ((&v, &wk), &s) in nu.iter().zip(w).zip(sigma) {
        let x = [v, v * v.abs()];
        for r in 0..2 {
            for c in 0..2 {
                a[r][c] += wk * x[r] * x[c];
                m[r][c] += wk * wk * x[r] * x[c] * s * s;
            }
        }
    }
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let inv = [
        [a[1][1] / det, -a[0][1] / det],
        [-a[1][0] / det, a[0][0] / det],
    ];
    let mul = |p: [[f64; 2]; 2], q: [[f64; 2]; 2]| -> [[f64; 2]; 2] {
        std::array::from_fn(|r| std::array::from_fn(|c| p[r][0] * q[0][c] + p[r][1] * q[1][c]))
    };
    let cov = mul(mul(inv, m), inv);
    [cov[0][0].sqrt(), cov[1][1].sqrt()]
}

/// How a fitted file compares with the ground truth that made its batch.
#[derive(Debug, Default)]
pub struct Agreement {
    /// Worst relative error of the diagonal L and Q.
    pub diag_l: f64,
    /// Worst relative error of the diagonal Q.
    pub diag_q: f64,
    /// Worst relative error of the diagonal force at 0.3, 0.9 and 1.5 m/s.
    pub diag_force: f64,
    /// |error| / the fit's own standard error, every free term.
    pub z_own: Vec<f64>,
    /// |error| / the true sampling standard deviation, every free term.
    pub z_true: Vec<f64>,
    /// The fit's standard error / the true sampling standard deviation.
    pub se_ratio: Vec<f64>,
    /// Diagonal L error / its true sampling standard deviation.
    pub z_diag_l: Vec<f64>,
}

pub fn agreement(f: &CoefficientFile, truth: &Truth) -> Agreement {
    assert_eq!(f.sets.len(), truth.sets.len());
    let o = &truth.options;
    let mut a = Agreement::default();
    for t in &truth.sets {
        let s = f
            .sets
            .iter()
            .find(|s| {
                s.set.rudder_deg == t.rudder_deg
                    && s.set.axis == t.axis
                    && s.set.direction == t.direction
            })
            .expect("set fitted");
        for i in 0..6 {
            let st = &s.stats[i];
            // The runs this series was fitted from: the set's points less the dropped ones.
            let kept: Vec<_> = s
                .points
                .iter()
                .filter(|p| !st.dropped.iter().any(|d| d.nu == p.nu))
                .collect();
            assert_eq!(kept.len(), st.n_points);
            let runs: Vec<_> = kept
                .iter()
                .map(|p| truth.runs.iter().find(|r| r.file == p.run).expect("run"))
                .collect();
            let nu: Vec<f64> = kept.iter().map(|p| p.nu).collect();
            let abs = if i < 3 {
                o.noise_abs_force
            } else {
                o.noise_abs_moment
            };
            // Each point's true scatter: the noise injected into its converged value, and the
            // extraction error its run's uncertainty stands for.
            // A run's uncertainty counts with its basis' factor in the file's noise model (a
            // single print's bound is scaled to the scatter the batch shows).
            let kind = hydrosim::frame::ForceComponent::ALL[i].kind();
            let u = |p: &hydrosim::coefficients::PointRecord| {
                f.noise_model
                    .as_ref()
                    .map_or(1.0, |m| m.uncertainty_factor(p.basis, kind))
                    * p.uncertainty[i]
            };
            let sigma: Vec<f64> = runs
                .iter()
                .zip(&kept)
                .map(|(r, p)| (o.noise_rel * r.tau_model[i].abs() + abs).hypot(u(p)))
                .collect();
            // The weights of the fit: 1 / (sigma^2 + u^2) with the file's noise model at the
            // fitted values and each point's uncertainty (ordinary least squares without one).
            let w: Vec<f64> = kept
                .iter()
                .map(|p| {
                    f.noise_model.as_ref().map_or(1.0, |m| {
                        1.0 / (m
                            .sigma(
                                hydrosim::frame::ForceComponent::ALL[i],
                                s.set.force(p.nu)[i],
                            )
                            .powi(2)
                            + u(p).powi(2))
                    })
                })
                .collect();
            let se = true_se(&nu, &w, &sigma);
            if i == t.axis.index() {
                let rel = |g: f64, w: f64| (g - w).abs() / w.abs();
                a.diag_l = a.diag_l.max(rel(s.set.linear[i], t.linear[i]));
                a.diag_q = a.diag_q.max(rel(s.set.quadratic[i], t.quadratic[i]));
                a.z_diag_l
                    .push((s.set.linear[i] - t.linear[i]).abs() / se[0]);
                for v in [0.3, 0.9, 1.5] {
                    let nu = v * t.direction.sign();
                    a.diag_force = a.diag_force.max(rel(s.set.force(nu)[i], t.force(nu)[i]));
                }
            }
            if st.fixed_zero || st.constrained {
                continue;
            }
            for (k, (got, want)) in [
                (s.set.linear[i], t.linear[i]),
                (s.set.quadratic[i], t.quadratic[i]),
            ]
            .into_iter()
            .enumerate()
            {
                let e = (got - want).abs();
                a.z_own.push(e / st.std_error[k]);
                a.z_true.push(e / se[k]);
                // A series flagged inconsistent has its se scaled by its own residual scale
                // on purpose: it is not compared with the injected noise's.
                if !st.inconsistent {
                    a.se_ratio.push(st.std_error[k] / se[k]);
                }
            }
        }
    }
    a
}

/// The standard errors are calibrated: |error| / se behaves like |N(0, 1)| over the batch.
/// The L and Q of one series are strongly correlated, so terms beyond a bound come in pairs:
/// the bands below allow for that (a count beyond 3 se is printed, not asserted).
pub fn assert_calibrated(z: &[f64], what: &str) {
    let n = z.len() as f64;
    let within = |c: f64| z.iter().filter(|&&v| v <= c).count() as f64 / n;
    let beyond3 = z.iter().filter(|&&v| v > 3.0).count();
    let max = z.iter().copied().fold(0.0, f64::max);
    let mean_sq = z.iter().map(|v| v * v).sum::<f64>() / n;
    eprintln!(
        "{what}: {} terms, within 1 se {:.3}, within 2 se {:.3}, beyond 3 se {beyond3}, max {max:.2}, mean z^2 {mean_sq:.3}",
        z.len(),
        within(1.0),
        within(2.0)
    );
    // 0.683 and 0.954 for a normal; 3 binomial standard deviations of n / 2 pairs.
    let band = |p: f64| 3.0 * (p * (1.0 - p) / (n / 2.0)).sqrt();
    assert!(
        (within(1.0) - 0.683).abs() < band(0.683),
        "{what}: within 1 se {}",
        within(1.0)
    );
    assert!(
        (within(2.0) - 0.954).abs() < band(0.954),
        "{what}: within 2 se {}",
        within(2.0)
    );
    // E z^2 = 1, variance 2 per term, twice that for fully correlated pairs: 3 sd is 0.35.
    assert!((mean_sq - 1.0).abs() < 0.35, "{what}: mean z^2 {mean_sq}");
    // The largest of n normals stays under the family-wise (Sidak) 0.1 % critical value.
    assert!(max < 4.3, "{what}: largest {max}");
}

#[test]
fn fitted_coefficients_agree_with_the_ground_truth() {
    let (f, truth) = example();
    let a = agreement(&f, &truth);
    eprintln!(
        "example: diagonal L {:.4}, Q {:.4}, force {:.4}; se ratio {:.3}..{:.3}",
        a.diag_l,
        a.diag_q,
        a.diag_force,
        a.se_ratio.iter().copied().fold(f64::INFINITY, f64::min),
        a.se_ratio.iter().copied().fold(0.0, f64::max)
    );
    assert!(a.diag_l < 0.02, "worst diagonal L error {}", a.diag_l);
    assert!(a.diag_q < 0.02, "worst diagonal Q error {}", a.diag_q);
    assert!(
        a.diag_force < 0.02,
        "worst diagonal force error {}",
        a.diag_force
    );
    // Every term but the few the batch forces to zero has a free estimate and a se.
    assert!(a.z_own.len() >= 250, "{}", a.z_own.len());
    // The standard errors are honest: within 20 % of the true sampling standard deviation.
    for r in &a.se_ratio {
        assert!((0.8..1.25).contains(r), "se / true se {r}");
    }
    assert_calibrated(&a.z_true, "example, true se");
    assert_calibrated(&a.z_own, "example, own se");
}

/// A second realisation at four times the example's noise (0.2 % + 2 mN / 1 mN m) and another
/// seed: the fit degrades as the standard errors say, and the standard errors stay honest.
#[test]
fn at_four_times_the_noise_the_errors_follow_the_standard_errors() {
    let dir = tempfile::tempdir().unwrap();
    let opts = SynthOptions {
        seed: 7,
        noise_rel: 0.002,
        noise_abs_force: 0.002,
        noise_abs_moment: 0.001,
        ..SynthOptions::default()
    };
    let truth = hydrofit::synth::write_batch(dir.path(), &opts).unwrap();
    let b = batch::load(dir.path()).unwrap();
    let (f, _) = fit::fit_batch(&b).unwrap();
    let m = f.noise_model.as_ref().expect("pooled noise model");
    for (got, want) in [
        (m.floor_force_n, 0.002),
        (m.floor_moment_nm, 0.001),
        (m.relative, 0.002),
    ] {
        assert!(
            (got - want).abs() < 0.25 * want,
            "noise model {got} vs {want}"
        );
    }
    // The weighted test finds the injected outliers here too (ordinary least squares misses
    // the Z x 0.8 one at this noise) and drops no clean point.
    let (dropped, injected) = dropped_and_injected(&f, &truth);
    assert_eq!(dropped, injected);
    let a = agreement(&f, &truth);
    eprintln!(
        "4x noise: diagonal L {:.4}, Q {:.4}, force {:.4}",
        a.diag_l, a.diag_q, a.diag_force
    );
    assert!(a.diag_q < 0.02, "worst diagonal Q error {}", a.diag_q);
    assert!(
        a.diag_force < 0.02,
        "worst diagonal force error {}",
        a.diag_force
    );
    // L is only identified to a few per cent here, and its errors are what the se predict.
    assert!(a.z_diag_l.iter().all(|z| *z < 4.0), "{:?}", a.z_diag_l);
    for r in &a.se_ratio {
        assert!((0.75..1.33).contains(r), "se / true se {r}");
    }
    assert_calibrated(&a.z_true, "4x noise, true se");
    assert_calibrated(&a.z_own, "4x noise, own se");
}

/// The points a fit dropped and the outliers the generator injected, as (rudder, axis,
/// nu, component), sorted.
pub type Point = (f64, usize, f64, usize);
pub fn dropped_and_injected(f: &CoefficientFile, truth: &Truth) -> (Vec<Point>, Vec<Point>) {
    let mut dropped = Vec::new();
    for s in &f.sets {
        for (i, st) in s.stats.iter().enumerate() {
            for d in &st.dropped {
                dropped.push((s.set.rudder_deg, s.set.axis.index(), d.nu, i));
            }
        }
    }
    let comp = |o: &str| {
        ["X", "Y", "Z", "K", "M", "N"]
            .iter()
            .position(|c| o.starts_with(c))
            .unwrap()
    };
    let mut injected: Vec<_> = truth
        .runs
        .iter()
        .filter_map(|r| {
            let o = r.outlier.as_ref()?;
            let j = (0..3).find(|&k| r.velocity[k] != 0.0).unwrap();
            Some((r.rudder_deg, j, r.velocity[j], comp(o)))
        })
        .collect();
    injected.sort_by(|a, b| a.partial_cmp(b).unwrap());
    dropped.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (dropped, injected)
}

#[test]
fn every_injected_outlier_is_found_and_no_clean_point_is_dropped() {
    let (f, truth) = example();
    let (dropped, injected) = dropped_and_injected(&f, &truth);
    assert_eq!(injected.len(), 3);
    assert_eq!(dropped, injected);
}

#[test]
fn dissipativity_qp_matches_the_analytic_solution() {
    // y = +2 nu - 10 nu|nu| exactly: the unconstrained fit has L = +2 > 0. With L <= 0 the
    // KKT solution is L = 0 and Q = (x2'y)/(x2'x2), provided d/dL >= 0 there.
    let nu = [0.3, 0.6, 0.9, 1.2, 1.5];
    let y: Vec<f64> = nu.iter().map(|v| 2.0 * v - 10.0 * v * v).collect();
    let (x1y, x2y, x2x2, x1x2) = nu.iter().zip(&y).fold((0.0, 0.0, 0.0, 0.0), |a, (v, t)| {
        (
            a.0 + v * t,
            a.1 + v * v * t,
            a.2 + v.powi(4),
            a.3 + v.powi(3),
        )
    });
    let q = x2y / x2x2;
    // Multiplier of the active bound: -(d/dL) of 1/2||X b - y||^2 at (0, q) must be >= 0.
    assert!(x1y - x1x2 * q >= 0.0);
    let rows: Vec<Vec<f64>> = nu.iter().map(|v| vec![*v, v * v.abs()]).collect();
    let b = fit::estimate::constraints::nonpositive_qp(&rows, &y, None, &[true, true]).unwrap();
    assert!(
        b[0].abs() < 1e-6 && (b[1] - q).abs() < 1e-6 * q.abs(),
        "{b:?} vs (0, {q})"
    );
    let (beta, st) = fit::fit_series(&nu, &y, fit::Term::Diagonal, &FitConfig::default());
    assert!(st.constrained);
    assert_eq!(beta[0], 0.0);
    assert!((beta[1] - q).abs() < 1e-12 * q.abs());
    // A cross term is not constrained.
    let (beta, st) = fit::fit_series(&nu, &y, fit::Term::Cross, &FitConfig::default());
    assert!(!st.constrained && (beta[0] - 2.0).abs() < 1e-9);
}

#[test]
fn a_term_held_at_its_bound_keeps_the_unconstrained_standard_error() {
    // A pushing linear part with scatter: the QP pins L at 0. Its standard error is that of
    // the ordinary two-term fit, (X'X)^-1_LL s^2, worked out here by hand, never 0.
    let nu = [0.3, 0.6, 0.9, 1.2, 1.5];
    let wiggle = [0.02, -0.03, 0.01, 0.025, -0.015];
    let y: Vec<f64> = nu
        .iter()
        .zip(wiggle)
        .map(|(v, e)| 2.0 * v - 10.0 * v * v + e)
        .collect();
    let (beta, st) = fit::fit_series(&nu, &y, fit::Term::Diagonal, &FitConfig::default());
    assert!(st.constrained && beta[0] == 0.0);
    let ([l, _], [se_l, _]) = crate::ols_by_hand(&nu, &y);
    assert!(l > 0.0, "the unconstrained L must break the bound: {l}");
    assert!(se_l > 0.0);
    assert!(
        (st.std_error[0] - se_l).abs() < 1e-9 * se_l,
        "{} against {se_l}",
        st.std_error[0]
    );
}

#[test]
fn a_partial_batch_fits_and_says_what_is_missing() {
    let dir = crate::example_subset("-5", "x", "[grid]\nallow_partial = true\n");
    let cases = std::fs::read_to_string(dir.path().join("cases.csv")).unwrap();
    let b = batch::load(dir.path()).unwrap();
    assert_eq!(b.grid.missing.len(), 110);
    let (f, sum) = fit::fit_batch(&b).unwrap();
    assert_eq!(f.sets.len(), 2, "rudder -5, axis u, both directions");
    // Axes v and w have no runs.
    assert_eq!(sum.missing.len(), 2, "{:?}", sum.missing);
    // One direction only: the other is borrowed and flagged.
    let mut cases1 = String::from("file,rudder_deg,axis,direction,speed_mps\n");
    for l in cases.lines().skip(1).filter(|l| l.contains(",+,")) {
        cases1.push_str(l);
        cases1.push('\n');
    }
    write(dir.path(), "cases.csv", &cases1);
    let b = batch::load(dir.path()).unwrap();
    let (f, sum) = fit::fit_batch(&b).unwrap();
    assert_eq!(sum.borrowed.len(), 1);
    let other = f
        .sets
        .iter()
        .find(|s| s.source == hydrosim::coefficients::SetSource::OtherDirection)
        .unwrap();
    assert_eq!(
        other.set.direction,
        Direction::Positive,
        "inflow +x is body u < 0, so u > 0 is borrowed"
    );
}

#[test]
fn a_rudder_a_rounding_error_past_the_measured_range_takes_the_end_set() {
    // A simulated rudder stopping at -10 degrees was seen at -10.00000024256405: that is the
    // -10 degree set (and by the mirror, +10.00000024 is the mirror of it), while an angle
    // a thousandth of a degree beyond the range on both sides is still refused.
    let (f, _) = example();
    let end = f
        .set_at(-10.0, VelocityAxis::U, Direction::Positive)
        .unwrap();
    let edge = f
        .set_at(-10.00000024256405, VelocityAxis::U, Direction::Positive)
        .unwrap();
    assert_eq!((edge.linear, edge.quadratic), (end.linear, end.quadratic));
    let mirrored = f
        .set_at(10.00000024256405, VelocityAxis::U, Direction::Positive)
        .unwrap();
    let plus10 = f
        .set_at(10.0, VelocityAxis::U, Direction::Positive)
        .unwrap();
    assert_eq!(
        (mirrored.linear, mirrored.quadratic),
        (plus10.linear, plus10.quadratic)
    );
    assert!(f
        .set_at(-10.001, VelocityAxis::U, Direction::Positive)
        .is_err());
    let nu = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert!(f.damping(nu, (-10.00000024256405f64).to_radians()).is_ok());
}

#[test]
fn mirror_and_interpolation_identities_hold() {
    let (f, _) = example();
    // Interpolation reproduces measured sets and is linear between them.
    let a = f
        .set_at(-5.0, VelocityAxis::U, Direction::Positive)
        .unwrap();
    let b = f
        .set_at(-7.5, VelocityAxis::U, Direction::Positive)
        .unwrap();
    let m = f
        .set_at(-6.25, VelocityAxis::U, Direction::Positive)
        .unwrap();
    for i in 0..6 {
        assert!((m.quadratic[i] - 0.5 * (a.quadratic[i] + b.quadratic[i])).abs() < 1e-12);
    }
    // The x-z mirror, written out here rather than taken from the crate: v, p, r and
    // Y, K, N change sign.
    const S: [f64; 6] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
    assert_eq!(MIRROR, S);
    // One number by hand: at +5 deg (outside the measured -10..0), surge at 0.7 m/s gives
    // the rudder-0 surge set's forces plus the -5 deg set's increment over it with Y, K, N
    // negated (the hull's own asymmetry at rudder 0, as measured, is kept).
    let (s0, s5) = (
        f.set_at(0.0, VelocityAxis::U, Direction::Positive).unwrap(),
        f.set_at(-5.0, VelocityAxis::U, Direction::Positive)
            .unwrap(),
    );
    let t = f
        .damping([0.7, 0.0, 0.0, 0.0, 0.0, 0.0], 5.0_f64.to_radians())
        .unwrap();
    for i in 0..6 {
        let at = |s: &hydrosim::coefficients::DampingSet| s.linear[i] * 0.7 + s.quadratic[i] * 0.49;
        let by_hand = at(&s0) + S[i] * (at(&s5) - at(&s0));
        assert!(
            (t[i] - by_hand).abs() < 1e-12,
            "comp {i}: {} vs {by_hand}",
            t[i]
        );
    }
    // The rudder's increment mirrors: tau(delta, nu) - tau(0, nu) = S (tau(-delta, S nu) -
    // tau(0, S nu)) for velocities in every direction; and the force is continuous where
    // the rudder crosses 0.
    for nu in [
        [0.7, 0.0, 0.0, 0.0, 0.0, 0.0],
        [-0.4, 0.3, -0.2, 0.1, -0.05, 0.2],
        [0.2, -0.6, 0.5, -0.1, 0.1, -0.3],
    ] {
        let snu: [f64; 6] = std::array::from_fn(|i| S[i] * nu[i]);
        let (z, zs) = (f.damping(nu, 0.0).unwrap(), f.damping(snu, 0.0).unwrap());
        for delta in [5.0_f64, 7.5, 8.0, 10.0].map(f64::to_radians) {
            let t = f.damping(nu, delta).unwrap();
            let t2 = f.damping(snu, -delta).unwrap();
            for i in 0..6 {
                assert!(
                    ((t[i] - z[i]) - S[i] * (t2[i] - zs[i])).abs() < 1e-12,
                    "delta {delta} comp {i}"
                );
            }
        }
        let (a, b) = (
            f.damping(nu, 1e-9_f64.to_radians()).unwrap(),
            f.damping(nu, -1e-9_f64.to_radians()).unwrap(),
        );
        for i in 0..6 {
            assert!((a[i] - b[i]).abs() < 1e-9, "comp {i}: {} vs {}", a[i], b[i]);
        }
    }
    assert!(f
        .damping([0.5, 0.0, 0.0, 0.0, 0.0, 0.0], 12.0_f64.to_radians())
        .is_err());
}

#[test]
fn the_coefficient_file_round_trips_and_reruns_are_byte_identical() {
    let b = batch::load(&root().join("cfd_results/example")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (p1, p2) = (dir.path().join("a.json"), dir.path().join("b.json"));
    let (f, _) = fit::fit_batch(&b).unwrap();
    fit::write_coefficients(&f, &p1).unwrap();
    let (f2, _) =
        fit::fit_batch(&batch::load(&root().join("cfd_results/example")).unwrap()).unwrap();
    fit::write_coefficients(&f2, &p2).unwrap();
    assert!(
        std::fs::read(&p1).unwrap() == std::fs::read(&p2).unwrap(),
        "reruns differ"
    );
    let back = CoefficientFile::read(&p1).unwrap();
    assert_eq!(back, f);
    // Regression (golden-file) check, not a correctness check: the committed coefficient
    // file is what `hydrofit run` writes, so a change of any number shows up here.
    assert!(
        std::fs::read(&p1).unwrap()
            == std::fs::read(root().join("coefficients/example.json")).unwrap(),
        "coefficients/example.json differs from a fresh fit: rerun `hydrofit run`"
    );
    assert!(back.added_mass.matrix[1][1] > 0.0 && back.rotational.quadratic[2] < 0.0);
    // The independent expectation: the committed file's diagonal drag terms agree with the
    // documented ground truth the example batch was made from (its ground_truth.json, the
    // truth model's closed forms), within 4 standard errors each.
    let truth: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("cfd_results/example/ground_truth.json")).unwrap(),
    )
    .unwrap();
    let committed = CoefficientFile::read(&root().join("coefficients/example.json")).unwrap();
    let mut checked = 0;
    for t in truth["sets"].as_array().unwrap() {
        let axis = t["axis"].as_str().unwrap();
        let i = ["u", "v", "w"].iter().position(|a| *a == axis).unwrap();
        let set = committed.sets.iter().find(|s| {
            s.set.rudder_deg == t["rudder_deg"].as_f64().unwrap()
                && s.set.axis.name() == axis
                && s.set.direction.symbol() == t["direction"].as_str().unwrap()
                && s.source == hydrosim::coefficients::SetSource::Cfd
        });
        let Some(set) = set else { continue };
        let st = &set.stats[i];
        for (k, (got, want)) in [
            (set.set.linear[i], t["linear"][i].as_f64().unwrap()),
            (set.set.quadratic[i], t["quadratic"][i].as_f64().unwrap()),
        ]
        .into_iter()
        .enumerate()
        {
            let z = (got - want) / st.std_error[k];
            assert!(
                z.abs() < 4.0,
                "{:?} term {k}: {got} against {want}, z = {z:.2}",
                set.set
            );
            checked += 1;
        }
    }
    assert!(checked >= 40, "{checked} terms checked");
}

#[test]
fn fit_plots_are_written_as_png_files_of_the_stated_size() {
    let b = batch::load(&root().join("cfd_results/example")).unwrap();
    let (f, _) = fit::fit_batch(&b).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let files = hydrofit::report::fit_plots::write_all(&f, dir.path()).unwrap();
    assert_eq!(files.len(), 24 + 4 + 3);
    for p in &files {
        let bytes = std::fs::read(p).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", p.display());
        let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
        assert!(w >= 1800, "{} is {w} px wide", p.display());
    }
    // Only the finished files are left: no temporary files.
    let n = std::fs::read_dir(dir.path()).unwrap().count();
    assert_eq!(n, files.len());
}

#[test]
fn a_single_speed_gives_the_quadratic_term_alone() {
    let (b, st) = fit::fit_series(&[0.9], &[-9.0], fit::Term::Diagonal, &FitConfig::default());
    assert_eq!(b[0], 0.0);
    assert!((b[1] + 9.0 / 0.81).abs() < 1e-12);
    assert!(st.fixed_zero && st.n_points == 1);
}

#[test]
fn terms_forced_to_zero_by_the_batch_config_stay_zero() {
    let dir = crate::example_subset(
        "-10",
        "x",
        "[grid]\nallow_partial = true\n\n[fit]\nzero = [\"K:u\", \"N:u\"]\n",
    );
    let (f, _) = fit::fit_batch(&batch::load(dir.path()).unwrap()).unwrap();
    for s in &f.sets {
        for i in [3, 5] {
            assert_eq!((s.set.linear[i], s.set.quadratic[i]), (0.0, 0.0));
            assert!(s.stats[i].fixed_zero);
        }
        // The rudder's side force is not forced: it is fitted and clearly non-zero.
        assert!(s.set.quadratic[1].abs() > 0.05 && !s.stats[1].fixed_zero);
    }
    write(
        dir.path(),
        "batch.toml",
        "[grid]\nallow_partial = true\n[fit]\nzero = [\"K-u\"]\n",
    );
    let e = batch::load(dir.path()).unwrap_err().to_string();
    assert!(e.contains("fit.zero") && e.contains("'K-u'"), "{e}");
}

#[test]
fn weighting_none_is_the_reports_ordinary_least_squares() {
    let dir = crate::example_subset(
        "0",
        "x",
        "[grid]\nallow_partial = true\n\n[fit]\nweighting = \"none\"\n",
    );
    let b = batch::load(dir.path()).unwrap();
    let (f, _) = fit::fit_batch(&b).unwrap();
    assert!(f.noise_model.is_none());
    // Surge, positive direction: L and Q from the normal equations by hand.
    let s = f
        .sets
        .iter()
        .find(|s| s.set.axis == VelocityAxis::U && s.set.direction == Direction::Positive)
        .unwrap();
    let (nu, y): (Vec<f64>, Vec<f64>) = b
        .samples
        .iter()
        .filter(|x| x.velocity[0] > 0.0)
        .map(|x| (x.velocity[0], x.tau[0]))
        .unzip();
    assert_eq!(nu.len(), 5);
    let ([l, qq], se) = crate::ols_by_hand(&nu, &y);
    assert!((s.set.linear[0] - l).abs() < 1e-9 * l.abs());
    assert!((s.set.quadratic[0] - qq).abs() < 1e-9 * qq.abs());
    for (got, want) in s.stats[0].std_error.iter().zip(se) {
        assert!((got - want).abs() < 1e-6 * want, "se {got} vs {want}");
    }
    assert!(s.stats.iter().all(|st| st.chi2_dof.is_none()));
    // The default weights the same points and reports chi2 / dof.
    let pooled = crate::example_subset("0", "x", "[grid]\nallow_partial = true\n");
    let (g, _) = fit::fit_batch(&batch::load(pooled.path()).unwrap()).unwrap();
    assert!(g.noise_model.is_some());
    assert!(g
        .sets
        .iter()
        .all(|s| s.stats.iter().all(|st| st.chi2_dof.is_some())));
    // An unknown weighting is refused with the key named.
    write(
        dir.path(),
        "batch.toml",
        "[grid]\nallow_partial = true\n[fit]\nweighting = \"huber\"\n",
    );
    let e = batch::load(dir.path()).unwrap_err().to_string();
    assert!(e.contains("batch.toml") && e.contains("huber"), "{e}");
}

#[test]
fn rotational_damping_follows_the_batch_toml_hull() {
    // A flat-ended cylinder twice the report's length named in [added_mass] hull: the strip
    // theory's M_|q|q = N_|r|r = -rho Cd d L^4 / 64 (closed form, Cd 0.8745 of the file's
    // source) is that of L = 2.4 m, 16 times the report's, and the source says whose.
    let dir = crate::example_subset(
        "0",
        "x",
        "[grid]\nallow_partial = true\n[added_mass]\nhull = \"long.toml\"\nmethod = \"strip-theory\"\n",
    );
    write(
        dir.path(),
        "long.toml",
        "name = \"long\"\n[[piece]]\nkind = \"cylinder\"\nx0 = -1.2\nx1 = 1.2\nr = 0.06875\n",
    );
    let (f, _) = fit::fit_batch(&batch::load(dir.path()).unwrap()).unwrap();
    let want = -1025.0 * 0.8745 * 0.1375 * 2.4_f64.powi(4) / 64.0;
    for k in [1, 2] {
        let got = f.rotational.quadratic[k];
        assert!(
            (got - want).abs() < 1e-12 * want.abs(),
            "{got} against {want}"
        );
    }
    assert!(
        f.rotational.source.contains("'long'"),
        "{}",
        f.rotational.source
    );
}

#[test]
fn added_mass_follows_the_batch_toml_hull_and_method() {
    // A sphere of radius 0.1 m named in [added_mass] hull: every translational added mass is
    // half the displaced mass, 1/2 rho 4/3 pi a^3 (closed form), and the file lists the hull
    // file among its inputs.
    let sphere =
        "name = \"ball\"\n[[piece]]\nkind = \"dome\"\nx0 = -0.1\nx1 = 0.0\nr = 0.1\nfore = false\n\
                  [[piece]]\nkind = \"dome\"\nx0 = 0.0\nx1 = 0.1\nr = 0.1\nfore = true\n";
    let dir = crate::example_subset(
        "0",
        "x",
        "[grid]\nallow_partial = true\n[added_mass]\nhull = \"ball.toml\"\npanels = 200\n",
    );
    write(dir.path(), "ball.toml", sphere);
    let (f, _) = fit::fit_batch(&batch::load(dir.path()).unwrap()).unwrap();
    let half = 0.5 * 1025.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.1_f64.powi(3);
    for k in 0..3 {
        let m = f.added_mass.matrix[k][k];
        assert!(
            (m - half).abs() < 5e-3 * half,
            "m_A{k}{k} = {m} against {half}"
        );
    }
    let c = f.added_mass.convergence.as_ref().unwrap();
    assert_eq!(c.panels, 200);
    assert!(f.provenance.inputs.iter().any(|i| i.file == "ball.toml"));
    // Strip theory by name: the hull's 2-D strips, rho pi r^2 integrated by hand over the
    // sphere, 4/3 pi a^3 rho (twice the panel method's value: strips ignore the ends).
    write(
        dir.path(),
        "batch.toml",
        "[grid]\nallow_partial = true\n[added_mass]\nhull = \"ball.toml\"\nmethod = \"strip-theory\"\n",
    );
    let (g, _) = fit::fit_batch(&batch::load(dir.path()).unwrap()).unwrap();
    assert_eq!(g.added_mass.method, AddedMassMethod::StripTheory);
    assert!(g.added_mass.convergence.is_none());
    assert!((g.added_mass.matrix[1][1] - 2.0 * half).abs() < 1e-5 * half);
    // Offsets from a CSV: the CSV is among the inputs, beside the hull file.
    write(
        dir.path(),
        "batch.toml",
        "[grid]\nallow_partial = true\n[added_mass]\nhull = \"ball.toml\"\npanels = 100\n",
    );
    write(
        dir.path(),
        "ball.toml",
        "name = \"rod\"\n[[piece]]\nkind = \"offsets\"\nfile = \"rod.csv\"\n",
    );
    write(dir.path(), "rod.csv", "x_m,r_m\n-0.5,0.05\n0.5,0.05\n");
    let (h, _) = fit::fit_batch(&batch::load(dir.path()).unwrap()).unwrap();
    assert!(h.provenance.inputs.iter().any(|i| i.file == "rod.csv"));
    // A hull file that is not a hull is refused with its name.
    write(dir.path(), "ball.toml", "name = \"ball\"\n");
    let e = batch::load(dir.path()).unwrap_err().to_string();
    assert!(e.contains("ball.toml") && e.contains("piece"), "{e}");
}

#[test]
fn pure_scatter_is_noise_dominated_and_a_clear_trend_is_not() {
    // Six speeds; values that alternate in sign with no trend in nu or nu|nu|.
    let nu = [0.2, 0.4, 0.6, 0.8, 1.0, 1.2];
    let scatter = [0.003, -0.002, 0.001, -0.004, 0.002, -0.001];
    let cfg = FitConfig::default();
    let (_, st) = fit::fit_series(&nu, &scatter, fit::Term::Cross, &cfg);
    assert!(
        st.noise_dominated,
        "p-value gate let scatter through: {st:?}"
    );
    // The same scatter on Q = -3 N s^2/m^2: clearly significant.
    let trend: Vec<f64> = nu
        .iter()
        .zip(scatter)
        .map(|(v, e)| -3.0 * v * v + e)
        .collect();
    let (beta, st) = fit::fit_series(&nu, &trend, fit::Term::Cross, &cfg);
    assert!(!st.noise_dominated);
    assert!((beta[1] + 3.0).abs() < 0.05, "Q = {}", beta[1]);
}

#[test]
fn the_dissipativity_qp_reports_no_solution_on_data_it_cannot_use() {
    use hydrofit::fit::estimate::constraints::nonpositive_qp;
    let rows = |nu: &[f64]| -> Vec<Vec<f64>> { nu.iter().map(|v| vec![*v, v * v.abs()]).collect() };
    let qp = |nu: &[f64], y: &[f64]| nonpositive_qp(&rows(nu), y, None, &[true, true]);
    // A solvable case first: y = +1 nu^2 (pushing, not dissipative) gives the bound Q = 0.
    let nu = [0.5, 1.0, 1.5];
    let pushing: Vec<f64> = nu.iter().map(|v| v * v).collect();
    let b = qp(&nu, &pushing).unwrap();
    assert!(b[0] <= 0.0 && b[1] <= 0.0 && b[1] > -1e-6, "{b:?}");
    // Non-finite data: no solution, and no panic.
    assert_eq!(qp(&nu, &[f64::NAN, 1.0, 2.0]), None);
    assert_eq!(qp(&[f64::INFINITY, 1.0, 2.0], &pushing), None);
}
