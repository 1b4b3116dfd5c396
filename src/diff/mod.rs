//! Two coefficient files compared in units of their standard errors: per fitted term the old
//! and new value, the change and its standard error (with the covariance of the two fits
//! where they share points, so that a point both fits used is not counted as independent
//! evidence twice), the change's z and a family-wise verdict (Holm's step-down Bonferroni over
//! every term compared); the sets added or removed, and the changes of the noise model and
//! the added mass.
//!
//! Shared points are the runs both files fitted with identical values (`run`, `nu` and `tau`
//! equal, kept by both series). Their covariance follows from each fit's weighted least
//! squares, `beta = G y` with `G = (X' W X)^-1 X' W`: `Cov(beta_a, beta_b) = sum over shared k
//! of G_a[:, k] G_b[:, k]' var_k` (the first file's variance of the point). It enters as a
//! correlation, so that a series whose standard errors the fit inflated (inconsistent, or
//! held at a bound) keeps its own.

mod markdown;
mod shared;
mod types;

pub use markdown::markdown;
pub use types::{Diff, SetLabel, Term, TermChange};

use hydrosim::coefficients::{CoefficientFile, FittedSet, SetSource};
use hydrosim::frame::ForceComponent;

fn fitted(f: &CoefficientFile) -> Vec<&FittedSet> {
    f.sets
        .iter()
        .filter(|s| s.source == SetSource::Cfd)
        .collect()
}

fn same_set(a: &FittedSet, b: &FittedSet) -> bool {
    a.set.rudder_deg == b.set.rudder_deg
        && a.set.axis == b.set.axis
        && a.set.direction == b.set.direction
}

/// Compare `a` (old) with `b` (new) at the family-wise level `alpha`.
pub fn compare(a: &CoefficientFile, b: &CoefficientFile, alpha: f64) -> Diff {
    let (sa, sb) = (fitted(a), fitted(b));
    let mut terms = Vec::new();
    for x in &sa {
        let Some(y) = sb.iter().find(|y| same_set(x, y)) else {
            continue;
        };
        for c in ForceComponent::ALL {
            let i = c.index();
            let (s1, s2) = (&x.stats[i], &y.stats[i]);
            if s1.fixed_zero || s2.fixed_zero {
                continue;
            }
            let rho = shared::correlation(a, x, b, y, i);
            for (k, term) in [Term::Linear, Term::Quadratic].into_iter().enumerate() {
                let (old, new) = match term {
                    Term::Linear => (x.set.linear[i], y.set.linear[i]),
                    Term::Quadratic => (x.set.quadratic[i], y.set.quadratic[i]),
                };
                let se = [s1.std_error[k], s2.std_error[k]];
                let r = rho.correlation[k];
                let var = (se[0] * se[0] + se[1] * se[1] - 2.0 * r * se[0] * se[1]).max(0.0);
                let se_change = var.sqrt();
                let change = new - old;
                let z = if se_change > 0.0 {
                    change / se_change
                } else if change == 0.0 {
                    0.0
                } else {
                    f64::INFINITY.copysign(change)
                };
                terms.push(TermChange {
                    set: SetLabel::of(&x.set),
                    component: c,
                    term,
                    old,
                    new,
                    change,
                    se,
                    correlation: r,
                    shared_points: rho.shared,
                    se_change,
                    z,
                    p: crate::stats::t_two_sided_p(z.abs(), 1e6),
                    significant: false,
                });
            }
        }
    }
    holm(&mut terms, alpha);
    let labels = |s: &[&FittedSet], other: &[&FittedSet]| -> Vec<SetLabel> {
        s.iter()
            .filter(|x| !other.iter().any(|y| same_set(x, y)))
            .map(|x| SetLabel::of(&x.set))
            .collect()
    };
    let noise_model = match (&a.noise_model, &b.noise_model) {
        (Some(m), Some(n)) => {
            Some([m, n].map(|m| [m.floor_force_n, m.floor_moment_nm, m.relative]))
        }
        _ => None,
    };
    Diff {
        terms,
        added: labels(&sb, &sa),
        removed: labels(&sa, &sb),
        alpha,
        noise_model,
        added_mass: added_mass_change(a, b),
        density_kg_m3: [a.density_kg_m3, b.density_kg_m3],
    }
}

/// Holm's step-down: sorted by p, the k-th smallest (from 0) is significant while
/// `p <= alpha / (m - k)`.
fn holm(terms: &mut [TermChange], alpha: f64) {
    let m = terms.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&i, &j| terms[i].p.total_cmp(&terms[j].p));
    for (k, &i) in order.iter().enumerate() {
        if terms[i].p <= alpha / (m - k) as f64 {
            terms[i].significant = true;
        } else {
            break;
        }
    }
}

fn added_mass_change(a: &CoefficientFile, b: &CoefficientFile) -> (f64, usize, usize) {
    let (ma, mb) = (&a.added_mass.matrix, &b.added_mass.matrix);
    let scale = (0..6).map(|k| ma[k][k].abs()).fold(1e-300, f64::max);
    let mut worst = (0.0, 0, 0);
    for i in 0..6 {
        for j in 0..6 {
            let d = (mb[i][j] - ma[i][j]).abs() / scale;
            if d > worst.0 {
                worst = (d, i, j);
            }
        }
    }
    worst
}
