//! The comparison as Markdown.

use super::types::{Diff, SetLabel, TermChange};
use std::fmt::Write;

fn set(s: &SetLabel) -> String {
    format!(
        "rudder {} deg, {}{}",
        s.rudder_deg,
        s.axis,
        s.direction.symbol()
    )
}

fn row(t: &TermChange) -> String {
    format!(
        "| {} | {} | {} | {:.6} | {:.6} | {:+.6} | {:.6} | {} | {:+.2} | {} |",
        set(&t.set),
        t.component,
        t.term.symbol(),
        t.old,
        t.new,
        t.change,
        t.se_change,
        t.shared_points,
        t.z,
        if t.significant { "**changed**" } else { "" }
    )
}

const HEADER: &str = "| set | component | term | old | new | change | se of change | shared points | z | verdict |\n|---|---|---|---|---|---|---|---|---|---|\n";

/// The comparison of `old` and `new` (the files' names) as Markdown.
pub fn markdown(d: &Diff, old: &str, new: &str) -> String {
    let mut s = String::new();
    let flagged: Vec<&TermChange> = d.flagged().collect();
    let _ = writeln!(s, "# Coefficients: {new} against {old}\n");
    let _ = writeln!(
        s,
        "{} terms fitted in both files compared; **{} changed** beyond their uncertainty at the family-wise level {} (Holm's step-down Bonferroni over the {} tests; z = change / its standard error, with the correlation of the two fits through the points they share).\n",
        d.terms.len(),
        flagged.len(),
        d.alpha,
        d.terms.len()
    );
    let [ra, rb] = d.density_kg_m3;
    if ra != rb {
        let _ = writeln!(
            s,
            "**Density differs**: {ra} kg/m^3 in {old}, {rb} kg/m^3 in {new}. Terms are compared as written, not rescaled: the density alone changes every force and moment by {:+.2} %.\n",
            100.0 * (rb / ra - 1.0)
        );
    }
    if !flagged.is_empty() {
        s.push_str("## Changed\n\n");
        s.push_str(HEADER);
        for t in &flagged {
            let _ = writeln!(s, "{}", row(t));
        }
        s.push('\n');
    }
    let mut largest: Vec<&TermChange> = d.terms.iter().filter(|t| !t.significant).collect();
    largest.sort_by(|a, b| b.z.abs().total_cmp(&a.z.abs()));
    if !largest.is_empty() {
        s.push_str("## Largest changes not flagged\n\n");
        s.push_str(HEADER);
        for t in largest.iter().take(10) {
            let _ = writeln!(s, "{}", row(t));
        }
        s.push('\n');
    }
    for (what, list) in [("added", &d.added), ("removed", &d.removed)] {
        if !list.is_empty() {
            let _ = writeln!(
                s,
                "Sets {what}: {}.\n",
                list.iter().map(set).collect::<Vec<_>>().join("; ")
            );
        }
    }
    if let Some([m, n]) = d.noise_model {
        let _ = writeln!(
            s,
            "Noise model: force floor {:.3e} -> {:.3e} N, moment floor {:.3e} -> {:.3e} N m, relative {:.3e} -> {:.3e}.\n",
            m[0], n[0], m[1], n[1], m[2], n[2]
        );
    }
    let (am, i, j) = d.added_mass;
    let names = ["u", "v", "w", "p", "q", "r"];
    let _ = writeln!(
        s,
        "Added mass: largest change {:.3} % of the largest diagonal entry ({}, {}).",
        100.0 * am,
        names[i],
        names[j]
    );
    s
}
