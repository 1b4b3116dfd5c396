//! The fit report's section on the manoeuvring derivatives.

use hydrosim::coefficients::manoeuvring::{DerivativeFit, Manoeuvring, ModelForm, Regressor};
use std::fmt::Write as _;

/// Flags of one component's fit, for the table.
fn flags(d: &DerivativeFit) -> String {
    let mut f = Vec::new();
    if d.noise_dominated {
        f.push("noise-dominated".to_string());
    }
    if d.inconsistent {
        f.push("inconsistent".to_string());
    }
    if d.unverifiable {
        f.push("unverifiable".to_string());
    }
    if !d.dropped.is_empty() {
        f.push(format!("{} dropped", d.dropped.len()));
    }
    f.join(", ")
}

/// One line for the command line: the runs, and per plane its lift terms and whether the
/// simulator uses them.
pub fn summary(m: &Manoeuvring) -> String {
    let planes: Vec<String> = m
        .planes
        .iter()
        .map(|p| {
            let terms: Vec<String> =
                p.fits
                    .iter()
                    .filter(|d| p.plane.lift_components().contains(&d.component))
                    .flat_map(|d| {
                        d.terms.iter().zip(d.values.iter().zip(&d.std_error)).map(
                            move |(t, (v, e))| {
                                format!(
                                    "{}_{} {v:.4} +- {e:.4}",
                                    d.component.name(),
                                    t.name().replace(' ', "")
                                )
                            },
                        )
                    })
                    .collect();
            let used = if p.is_complete() {
                "used"
            } else if p.form == ModelForm::Total {
                "total forces of captive-model runs, not used by the simulator"
            } else {
                "incomplete, not used"
            };
            format!("{} ({used}): {}", p.plane.name(), terms.join(", "))
        })
        .collect();
    let mut out = format!(
        "manoeuvring: {} combined-motion runs; {}",
        m.points.len(),
        planes.join("; ")
    );
    if let Some(p) = &m.prime {
        let d: Vec<String> = p
            .derivatives
            .iter()
            .map(|d| format!("{} {:.6} +- {:.6}", d.symbol, d.value, d.std_error))
            .collect();
        out.push_str(&format!(
            "\nprime derivatives (L {} m, U {:.4} m/s, rho {} kg/m^3): {}",
            p.length_m,
            p.speed_mps,
            p.density_kg_m3,
            d.join(", ")
        ));
    }
    out
}

/// The prime-system table of the section (empty without one).
fn prime_section(m: &Manoeuvring) -> String {
    let Some(p) = &m.prime else {
        return String::new();
    };
    let mut s = format!(
        "### Nondimensional derivatives (prime system)\n\nAt U = {:.4} m/s (the runs' median speed), L = {} m, rho = {} kg/m^3; Y' = Y / (0.5 rho U^2 L^2), N' = N / (0.5 rho U^2 L^3); moments about {}. The file keeps the dimensional values.\n\n| derivative | value | std error |\n|---|---:|---:|\n",
        p.speed_mps, p.length_m, p.density_kg_m3, p.moment_reference
    );
    for d in &p.derivatives {
        let _ = writeln!(s, "| {} | {:.6} | {:.6} |", d.symbol, d.value, d.std_error);
    }
    s.push('\n');
    s
}

/// `## Manoeuvring derivatives`: every fitted term with its standard error, whether the
/// simulator uses the plane, the quadratic terms tested, and the dropped runs.
pub fn markdown_section(m: &Manoeuvring) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## Manoeuvring derivatives\n\nFrom {} combined-motion runs, as increments over the single-axis prediction; they include the added-mass coupling (the Munk moment), which the simulator then leaves out of C_A. Method: {}.\n",
        m.points.len(),
        m.method
    );
    for p in &m.planes {
        let used = if p.is_complete() {
            "the simulator uses them in place of the analytic lift"
        } else if p.form == ModelForm::Total {
            "total forces of captive-model runs (no single-axis sets at their rudder angles), with an offset per lateral component; the simulator keeps the analytic lift and damping in this plane"
        } else {
            "incomplete (a translation and a rotation run kind are both needed for the force and the moment): the simulator keeps the analytic lift in this plane"
        };
        let _ = writeln!(s, "### {} plane: {used}\n", p.plane.name());
        s.push_str(&term_table(p));
        s.push('\n');
        let tests: Vec<String> = p
            .fits
            .iter()
            .flat_map(|d| {
                d.tested.iter().map(move |t| {
                    let p = t
                        .p_value
                        .map_or("not identified".into(), |p| format!("p = {p:.3}"));
                    let kept = if t.kept { ", fitted" } else { "" };
                    format!("{} on {} ({p}{kept})", d.component.name(), t.term.name())
                })
            })
            .collect();
        if !tests.is_empty() {
            let _ = writeln!(s, "Quadratic increments tested: {}.\n", tests.join("; "));
        }
        for d in &p.fits {
            for r in &d.dropped {
                let _ = writeln!(
                    s,
                    "- {} of {} dropped: {:.5} against {:.5}; {}",
                    d.component.name(),
                    r.run,
                    r.value,
                    r.prediction,
                    r.reason
                );
            }
        }
        if p.fits.iter().any(|d| !d.dropped.is_empty()) {
            s.push('\n');
        }
    }
    s.push_str(&prime_section(m));
    s
}

/// The table of a plane's fitted terms with their standard errors, units and flags.
fn term_table(p: &hydrosim::coefficients::manoeuvring::PlaneFit) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| component | term | value | std error | unit | runs | chi2/dof | flags |\n|---|---|---:|---:|---|---:|---:|---|"
    );
    for d in &p.fits {
        for (k, t) in d.terms.iter().enumerate() {
            let chi2 = d.chi2_dof.map_or("-".into(), |c| format!("{c:.2}"));
            // The offset's own test: t = value / standard error, two-sided 5 %.
            let offset = (*t == Regressor::Offset).then(|| {
                let z = d.values[k] / d.std_error[k];
                let verdict = if z.abs() > 1.96 {
                    "significant"
                } else {
                    "not significant"
                };
                format!("offset t = {z:.1}, {verdict} at 5 %")
            });
            let _ = writeln!(
                s,
                "| {} | {} | {:.5} | {:.5} | {} | {} | {chi2} | {} |",
                d.component.name(),
                t.name(),
                d.values[k],
                d.std_error[k],
                t.unit(d.component),
                d.n_points,
                offset
                    .into_iter()
                    .chain(Some(flags(d)).filter(|f| !f.is_empty()))
                    .collect::<Vec<_>>()
                    .join("; ")
            );
        }
    }
    s
}
