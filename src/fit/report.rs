//! The Markdown fit report: every fit with its statistics and flags, worst first, and the
//! poor fits counted by kind (diagonal or cross term, noise-dominated or outlier).

use hydrosim::coefficients::{AddedMass, CoefficientFile, SetSource};
use hydrosim::frame::FORCE_NAMES;
use std::fmt::Write as _;

/// A fit is poor when its normalised RMSE exceeds this (before or after outlier removal it
/// is counted by what made it poor).
pub const POOR_NRMSE: f64 = 0.05;

/// Counts of poor fits by kind.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PoorCounts {
    /// Diagonal terms that are noise-dominated.
    pub diagonal_noise: usize,
    /// Diagonal terms with a dropped outlier.
    pub diagonal_outlier: usize,
    /// Cross terms that are noise-dominated.
    pub cross_noise: usize,
    /// Cross terms with a dropped outlier.
    pub cross_outlier: usize,
    /// Other fits with NRMSE above [`POOR_NRMSE`].
    pub other: usize,
}

/// Count the poor fits of a file.
pub fn poor_counts(f: &CoefficientFile) -> PoorCounts {
    let mut c = PoorCounts::default();
    for s in &f.sets {
        for (i, st) in s.stats.iter().enumerate() {
            let diag = i == s.set.axis.index();
            match (diag, st.noise_dominated, !st.dropped.is_empty()) {
                (true, true, _) => c.diagonal_noise += 1,
                (false, true, _) => c.cross_noise += 1,
                (true, false, true) => c.diagonal_outlier += 1,
                (false, false, true) => c.cross_outlier += 1,
                _ if st.nrmse > POOR_NRMSE => c.other += 1,
                _ => {}
            }
        }
    }
    c
}

/// A flag a series can carry that the summary and the report list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesFlag {
    /// Scatter improbable under the noise model (standard errors scaled).
    Inconsistent,
    /// No more points than terms: nothing checks the values.
    Unverifiable,
    /// Another choice of outliers has a posterior probability of at least 5 %.
    AmbiguousOutliers,
}

/// The posterior probability of another choice of outliers from which a series is listed as
/// ambiguous (the coefficient file records it from 0.001).
pub const AMBIGUITY_LISTED: f64 = 0.05;

/// The series carrying `flag`, described with their chi2/dof and points.
pub fn flagged(f: &CoefficientFile, flag: SeriesFlag) -> Vec<String> {
    let mut out = Vec::new();
    for set in &f.sets {
        for (i, st) in set.stats.iter().enumerate() {
            let on = match flag {
                SeriesFlag::Inconsistent => st.inconsistent,
                SeriesFlag::Unverifiable => st.unverifiable,
                SeriesFlag::AmbiguousOutliers => st
                    .outlier_ambiguity
                    .as_ref()
                    .is_some_and(|a| a.probability >= AMBIGUITY_LISTED),
            };
            if on {
                let mut line = format!(
                    "rudder {} deg, axis {}, direction {}, {}: chi2/dof {:.2} over {} points",
                    set.set.rudder_deg,
                    set.set.axis,
                    set.set.direction,
                    FORCE_NAMES[i],
                    st.chi2_dof.unwrap_or(f64::NAN),
                    st.n_points
                );
                if let (SeriesFlag::AmbiguousOutliers, Some(a)) = (flag, &st.outlier_ambiguity) {
                    line.push_str(&format!(
                        "; another choice of outliers has posterior {:.2} (most probable: leaving out nu = {:?} m/s)",
                        a.probability, a.alternative_drops
                    ));
                }
                out.push(line);
            }
        }
    }
    out
}

/// The added-mass entries a body of revolution has, with their units:
/// `(row, column, name, unit)`.
const ADDED_MASS_TERMS: [(usize, usize, &str, &str); 6] = [
    (0, 0, "m_A11 (surge)", "kg"),
    (1, 1, "m_A22 (sway)", "kg"),
    (2, 2, "m_A33 (heave)", "kg"),
    (4, 4, "m_A55 (pitch)", "kg m^2"),
    (5, 5, "m_A66 (yaw)", "kg m^2"),
    (1, 5, "m_A26 (sway-yaw)", "kg m"),
];

/// The added mass as Markdown, with the panel method's convergence when it has one.
pub fn added_mass_section(a: &AddedMass) -> String {
    let mut s = String::from("## Added mass\n\n");
    let _ = writeln!(s, "{}.\n", a.source);
    match &a.convergence {
        Some(c) => {
            let _ = writeln!(
                s,
                "| term | {} panels | {} panels | estimated error | unit |\n|---|---|---|---|---|",
                c.panels, c.coarse_panels
            );
            for (i, j, name, unit) in ADDED_MASS_TERMS {
                let _ = writeln!(
                    s,
                    "| {name} | {:.5} | {:.5} | {:.1e} | {unit} |",
                    a.matrix[i][j], c.coarse_matrix[i][j], c.error[i][j]
                );
            }
        }
        None => {
            let _ = writeln!(s, "| term | value | unit |\n|---|---|---|");
            for (i, j, name, unit) in ADDED_MASS_TERMS {
                let _ = writeln!(s, "| {name} | {:.5} | {unit} |", a.matrix[i][j]);
            }
        }
    }
    s.push('\n');
    s
}

/// The Markdown report: poor fits by kind, inconsistent series, the weighting, the added
/// mass, notes, every fit worst first, and the sets copied from the other direction.
pub fn markdown(f: &CoefficientFile, notes: &[String]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Fit report: {}\n", f.provenance.batch);
    let _ = writeln!(s, "{}\n", f.conventions);
    s.push_str(&poor_section(f));
    s.push_str(&inconsistent_section(f));
    if !f.absent.is_empty() {
        let names: Vec<&str> = f.absent.iter().map(|c| c.name()).collect();
        let _ = writeln!(
            s,
            "Components not measured by the batch (absent, written as null): {}.\n",
            names.join(", ")
        );
    }
    s.push_str(&weighting_section(f));
    s.push_str(&added_mass_section(&f.added_mass));
    if !notes.is_empty() {
        let _ = writeln!(s, "## Notes\n");
        for n in notes {
            let _ = writeln!(s, "- {n}");
        }
        s.push('\n');
    }
    if let Some(m) = &f.manoeuvring {
        s.push_str(&super::manoeuvring::report::markdown_section(m));
    }
    s.push_str(&super::rudder::report::markdown_section(&f.rudder));
    s.push_str(&fits_table(f));
    s.push_str(&borrowed_section(f));
    s
}

/// Counts of poor fits by kind.
fn poor_section(f: &CoefficientFile) -> String {
    let mut s = String::new();
    let c = poor_counts(f);
    let _ = writeln!(s, "## Poor fits by kind\n");
    let _ = writeln!(
        s,
        "| kind | noise-dominated (coefficient near 0) | one bad point (dropped) |"
    );
    let _ = writeln!(s, "|---|---|---|");
    let _ = writeln!(
        s,
        "| diagonal term | {} | {} |",
        c.diagonal_noise, c.diagonal_outlier
    );
    let _ = writeln!(
        s,
        "| cross term | {} | {} |",
        c.cross_noise, c.cross_outlier
    );
    let _ = writeln!(
        s,
        "\nOther fits with NRMSE > {:.0} %: {}.\n",
        POOR_NRMSE * 100.0,
        c.other
    );
    s
}

/// The series flagged inconsistent with the noise model, and those that nothing could
/// check (empty when none).
fn inconsistent_section(f: &CoefficientFile) -> String {
    let mut s = String::new();
    let sections = [
        (SeriesFlag::Inconsistent, "Series inconsistent with the noise model", "Their scatter is improbable under the pooled noise model and their points' own uncertainties; their standard errors are scaled by their own residual scale sqrt(chi2/dof)."),
        (SeriesFlag::AmbiguousOutliers, "Series whose outliers are ambiguous", "Another choice of outliers is not ruled out (posterior probability at least 0.05 under a contaminated normal, `[fit] outlier_rate` and `outlier_width`; each point it leaves out fails the outlier test against the others): the spread of the coefficients those choices give is in the standard errors. Two outliers among a series' five points can outvote the other three; a run at the set's speeds again settles it."),
        (SeriesFlag::Unverifiable, "Unverifiable series", "No more points than terms (runs excluded or missing): neither an outlier test nor a consistency test was possible, so nothing checks these values. Add runs at the set's missing speeds."),
    ];
    for (flag, title, why) in sections {
        let bad = flagged(f, flag);
        if bad.is_empty() {
            continue;
        }
        let _ = writeln!(s, "## {title} ({})\n\n{why}\n", bad.len());
        for b in &bad {
            let _ = writeln!(s, "- {b}");
        }
        s.push('\n');
    }
    s
}

/// How the fits were weighted.
fn weighting_section(f: &CoefficientFile) -> String {
    let mut s = String::from("## Weighting\n\n");
    match &f.noise_model {
        Some(m) => {
            let _ = writeln!(
                s,
                "Weighted least squares. Noise model of the converged values, sigma = floor + relative |tau|: force floor {:.3e} N, moment floor {:.3e} N m, relative {:.3e} ({} degrees of freedom; {}). Standard errors follow from it; chi2/dof of a series is about 1 when it scatters as the model says.\n",
                m.floor_force_n, m.floor_moment_nm, m.relative, m.dof, m.method
            );
        }
        None => {
            let _ = writeln!(
                s,
                "Ordinary least squares per series; standard errors from each series' own residuals.\n"
            );
        }
    }
    s
}

/// The flags of one series, in words.
fn flags(st: &hydrosim::coefficients::TermStats) -> String {
    let mut flags = Vec::new();
    if st.noise_dominated {
        flags.push("noise-dominated".to_string());
    }
    for d in &st.dropped {
        flags.push(format!("dropped nu={} ({})", d.nu, d.reason));
    }
    if st.constrained {
        flags.push("constrained (QP)".into());
    }
    if st.fixed_zero {
        flags.push("fixed 0".into());
    }
    if st.inconsistent {
        flags.push(
            "INCONSISTENT with the noise model: standard errors scaled by sqrt(chi2/dof)".into(),
        );
    }
    if st.unverifiable {
        flags.push("UNVERIFIABLE: no more points than terms".into());
    }
    if let Some(f) = &st.fallback {
        flags.push(format!("FALLBACK: {f}"));
    }
    if let Some(a) = st
        .outlier_ambiguity
        .as_ref()
        .filter(|a| a.probability >= AMBIGUITY_LISTED)
    {
        flags.push(format!(
            "AMBIGUOUS outliers: another choice has posterior {:.2}, in the standard errors",
            a.probability
        ));
    }
    flags.join("; ")
}

/// Every fit, worst first by NRMSE.
fn fits_table(f: &CoefficientFile) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "## Every fit, worst first (by NRMSE)\n");
    let _ = writeln!(s, "| rudder deg | axis | dir | comp | L | se(L) | Q | se(Q) | R^2 | NRMSE | max resid | chi2/dof | cond | n | flags |");
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let mut rows = Vec::new();
    for set in &f.sets {
        for (i, st) in set.stats.iter().enumerate() {
            rows.push((st.nrmse, set, i, st));
        }
    }
    rows.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (_, set, i, st) in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.4e} | {:.2e} | {:.4e} | {:.2e} | {:.5} | {:.2e} | {:.2e} | {} | {:.1} | {} | {} |",
            set.set.rudder_deg,
            set.set.axis,
            set.set.direction,
            FORCE_NAMES[i],
            set.set.linear[i],
            st.std_error[0],
            set.set.quadratic[i],
            st.std_error[1],
            st.r2,
            st.nrmse,
            st.max_residual,
            st.chi2_dof.map_or("-".to_string(), |c| format!("{c:.2}")),
            st.condition,
            st.n_points,
            flags(st)
        );
    }
    s
}

/// The sets copied from the other direction (empty when none).
fn borrowed_section(f: &CoefficientFile) -> String {
    let mut s = String::new();
    let borrowed: Vec<_> = f
        .sets
        .iter()
        .filter(|x| x.source != SetSource::Cfd)
        .collect();
    if !borrowed.is_empty() {
        let _ = writeln!(
            s,
            "\n## Sets without data (copied from the other direction)\n"
        );
        for b in borrowed {
            let _ = writeln!(
                s,
                "- rudder {} deg, axis {}, direction {}",
                b.set.rudder_deg, b.set.axis, b.set.direction
            );
        }
    }
    s
}

/// The fit's word on the rudder's sign: which way the rudder sets turn the bow for a
/// positive angle (the yaw moment of the forward-surge sets against rudder 0), checked
/// against what `batch.toml` declares (`[fit] rudder_turns_bow`), if it does.
pub fn rudder_sign_note(
    f: &CoefficientFile,
    declared: Option<crate::fit_config::BowSide>,
) -> String {
    use crate::fit_config::BowSide;
    let sign = f.rudder_sign();
    let name = |s: BowSide| match s {
        BowSide::Starboard => "starboard",
        BowSide::Port => "port",
    };
    if !sign.from_data {
        return match declared {
            Some(d) => format!("rudder sign: batch.toml declares that a positive rudder turns the bow to {}; the data cannot check it (no rudder set beside rudder 0 ahead), and the simulator assumes starboard", name(d)),
            None => "rudder sign: not determined by the data (no rudder set beside rudder 0 ahead); the simulator assumes a positive rudder turns the bow to starboard".into(),
        };
    }
    let data = if sign.sign > 0.0 {
        BowSide::Starboard
    } else {
        BowSide::Port
    };
    let base = format!(
        "rudder sign: the rudder sets turn the bow to {} for a positive angle",
        name(data)
    );
    match declared {
        None => format!("{base} (batch.toml declares nothing; the simulator follows the data)"),
        Some(d) if d == data => format!("{base}, as batch.toml declares"),
        Some(d) => format!(
            "{base}, AGAINST batch.toml, which declares {}: check the CFD set-up's rudder sign (the simulator follows the data)",
            name(d)
        ),
    }
}
