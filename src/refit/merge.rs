//! Which points a refit fits: the previous file's points and the new batch's runs, with the
//! repeats of a case (same rudder angle, body velocity and rates) resolved: a repeat that
//! the new batch says replaces its case (`[refit] replaces`, `replace = "newer"` or
//! `--replace newer`) removes the previous point; an unexplained repeat that agrees with the
//! previous point is fitted beside it (both weighted by their own standard deviations); one
//! that disagrees is an error naming both files.
//!
//! Agreement: for every measured component, `|tau_new - tau_old| / sqrt(s_new^2 + s_old^2)`
//! against the two-sided normal critical value at 1 % family-wise (Bonferroni over every
//! component of every repeat), with `s^2 = sigma(tau)^2 + (f u)^2 + precision^2` from the
//! previous file's noise model (`u^2 + precision^2` without one).

use crate::batch::config::ReplacePolicy;
use crate::batch::Sample;
use crate::error::{Error, Result};
use hydrosim::coefficients::{NoiseModel, Replacement};
use hydrosim::frame::ForceComponent;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Family-wise level of the repeats' agreement test.
pub const AGREEMENT_ALPHA: f64 = 0.01;

/// What identifies a case across batches: rudder angle (micro-degrees) and the body
/// velocity and rates (micro-units).
pub type CaseId = (i64, [i64; 6]);

/// The case of a sample.
pub fn case_id(s: &Sample) -> CaseId {
    let nu = [
        s.velocity[0],
        s.velocity[1],
        s.velocity[2],
        s.rates[0],
        s.rates[1],
        s.rates[2],
    ];
    (
        (s.case.rudder_deg * 1e6).round() as i64,
        nu.map(|x| (x * 1e6).round() as i64),
    )
}

/// A case in words.
fn describe(s: &Sample) -> String {
    let m = s.case.motion.describe();
    format!(
        "rudder {} deg, body velocity [{} {} {}] m/s{}",
        s.case.rudder_deg,
        s.velocity[0],
        s.velocity[1],
        s.velocity[2],
        if m.is_empty() {
            String::new()
        } else {
            format!(", {m}")
        }
    )
}

/// The previous and new points a refit fits, and what it did with the repeats.
pub struct Merged {
    /// Kept previous points, then every new run (left-out runs included: the fit reports
    /// them as excluded).
    pub samples: Vec<Sample>,
    /// Previous points replaced.
    pub replaced: Vec<Replacement>,
    /// Repeats fitted beside their previous point, in words.
    pub repeats: Vec<String>,
}

/// How the new batch asks its repeats to be treated.
pub struct Policy<'a> {
    /// For repeats not listed.
    pub replace: ReplacePolicy,
    /// New runs (manifest names) that replace their case's previous point.
    pub listed: &'a [String],
}

/// The files and batches a merge names.
pub struct Names<'a> {
    /// The previous coefficient file.
    pub old_path: &'a Path,
    /// The batch of its points without an origin (its chain's first batch).
    pub old_batch: &'a str,
    /// The new batch's `cases.csv`.
    pub manifest: &'a Path,
    /// The new batch's name.
    pub new_batch: &'a str,
}

/// A point's standard deviation for component `c` (see the module's comment).
fn sd(s: &Sample, c: ForceComponent, noise: Option<&NoiseModel>) -> f64 {
    let i = c.index();
    let model = noise.map_or(0.0, |m| m.sigma(c, s.tau[i]));
    let f = noise.map_or(1.0, |m| {
        m.uncertainty_factor(s.uncertainty_basis(), c.kind())
    });
    (model * model + (f * s.uncertainty[i]).powi(2) + s.precision[i].powi(2)).sqrt()
}

/// The worst component of a repeat against its previous point: (component, z).
fn worst(a: &Sample, b: &Sample, noise: Option<&NoiseModel>) -> (ForceComponent, f64) {
    ForceComponent::ALL
        .into_iter()
        .filter(|c| a.measured[c.index()] && b.measured[c.index()])
        .map(|c| {
            let i = c.index();
            let d = (a.tau[i] - b.tau[i]).abs();
            let s = (sd(a, c, noise).powi(2) + sd(b, c, noise).powi(2)).sqrt();
            let z = if d == 0.0 { 0.0 } else { d / s };
            (c, z)
        })
        .fold(
            (ForceComponent::X, 0.0),
            |w, x| if x.1 > w.1 { x } else { w },
        )
}

/// Every run `[refit] replaces` lists must be in the new batch and repeat a previous case.
fn check_listed(
    listed: &BTreeSet<&str>,
    new: &[Sample],
    by_case: &BTreeMap<CaseId, Vec<usize>>,
    names: &Names,
) -> Result<()> {
    let (old_path, manifest) = (names.old_path, names.manifest);
    for name in listed {
        let found = new.iter().find(|s| s.case.file == *name);
        let repeats = found.is_some_and(|s| by_case.contains_key(&case_id(s)));
        if !repeats {
            return Err(Error::invalid(
                manifest.with_file_name("batch.toml"),
                None,
                format!(
                    "[refit] replaces '{name}': {}",
                    if found.is_some() {
                        format!("it repeats no case of {}", old_path.display())
                    } else {
                        "cases.csv has no such run".to_string()
                    }
                ),
            ));
        }
    }
    Ok(())
}

/// The error of the repeats that disagree: the first one's line, every one (up to ten)
/// in the message.
fn conflict_error(conflicts: &[String], new: &[Sample], manifest: &Path) -> Error {
    let first = &conflicts[0];
    let line = new
        .iter()
        .find(|s| first.starts_with(&s.case.file))
        .map(|s| s.case.line);
    let more = conflicts.len().saturating_sub(10);
    Error::invalid(
            manifest,
            line,
            format!(
                "{} run(s) repeat a case of the previous file and disagree with it; list them in [refit] replaces of batch.toml, or pass --replace newer, to replace the previous points:\n  {}{}",
                conflicts.len(),
                conflicts.iter().take(10).cloned().collect::<Vec<_>>().join("\n  "),
                if more > 0 { format!("\n  ... and {more} more") } else { String::new() }
            ),
    )
}

/// What the agreement test of one merge needs.
struct Judge<'a> {
    /// The critical |z| (family-wise).
    crit: f64,
    /// The previous file's noise model.
    noise: Option<&'a NoiseModel>,
    /// The files and batches, for the messages.
    names: &'a Names<'a>,
}

/// What the repeats came to.
#[derive(Default)]
struct Outcome {
    drop_old: BTreeSet<usize>,
    replaced: Vec<Replacement>,
    repeats: Vec<String>,
    conflicts: Vec<String>,
}

impl Outcome {
    /// Judge the new run `s` against the previous point `o` (index `k`) of its case.
    fn judge(&mut self, s: &Sample, o: &Sample, k: usize, reason: Option<&str>, ctx: &Judge) {
        let (crit, noise, names) = (ctx.crit, ctx.noise, ctx.names);
        let old_batch = o
            .origin
            .as_ref()
            .map_or(names.old_batch, |x| &x.batch)
            .to_string();
        if let Some(reason) = reason {
            self.drop_old.insert(k);
            self.replaced.push(Replacement {
                case: describe(s),
                old_batch,
                old_run: o.case.file.clone(),
                new_batch: names.new_batch.to_string(),
                new_run: s.case.file.clone(),
                reason: reason.into(),
            });
            return;
        }
        let (c, z) = worst(s, o, noise);
        if z > crit {
            self.conflicts.push(format!(
                "{} (line {}) repeats {} of {} (run {}) and disagrees: {c} {} against {} ({z:.1} standard deviations, over {crit:.2})",
                s.case.file,
                s.case.line,
                describe(s),
                names.old_path.display(),
                o.case.file,
                s.tau[c.index()],
                o.tau[c.index()],
            ));
        } else {
            self.repeats.push(format!(
                "{}: {} + {} (largest difference {z:.2} standard deviations, {c})",
                describe(s),
                o.case.file,
                s.case.file
            ));
        }
    }
}

/// Refuse new runs that are already points of the previous file: a run whose first file has
/// the SHA-256 of a file the previous file records for one of its points (refitting a
/// batch onto a file that holds it would count every run twice and shrink the standard
/// errors by about sqrt(2)); `new` are the runs that replace nothing. The error names the
/// new `cases.csv` line, the previous file and both runs.
fn check_not_already_in<'a>(
    old: &[Sample],
    new: impl Iterator<Item = &'a Sample>,
    names: &Names,
) -> Result<()> {
    let mut known: BTreeMap<&str, &str> = BTreeMap::new();
    for o in old {
        for i in &o.inputs {
            known
                .entry(i.sha256.as_str())
                .or_insert(o.case.file.as_str());
        }
    }
    let mut line = None;
    let mut same = Vec::new();
    for s in new {
        let Some(run) = s.inputs.first().and_then(|f| known.get(f.sha256.as_str())) else {
            continue;
        };
        line.get_or_insert(s.case.line);
        same.push(format!(
            "line {}: {} is the previous file's run {run} (same SHA-256)",
            s.case.line, s.case.file
        ));
    }
    if same.is_empty() {
        return Ok(());
    }
    let shown = same[..same.len().min(5)].join("; ");
    let more = if same.len() > 5 { "; ..." } else { "" };
    Err(Error::invalid(
        names.manifest,
        line,
        format!(
            "{} run(s) of the new batch are already points of {}: {shown}{more}; fitting them again would count each twice (leave them out of the new batch's cases.csv)",
            same.len(),
            names.old_path.display(),
        ),
    ))
}

/// Merge the previous points `old` with the new batch's runs `new`; `used` says whether the fit will use a run
/// (a run left out for its convergence replaces nothing).
pub fn merge(
    old: Vec<Sample>,
    new: Vec<Sample>,
    policy: &Policy,
    noise: Option<&NoiseModel>,
    names: &Names,
    used: impl Fn(&Sample) -> bool,
) -> Result<Merged> {
    let mut by_case: BTreeMap<CaseId, Vec<usize>> = BTreeMap::new();
    for (i, s) in old.iter().enumerate() {
        by_case.entry(case_id(s)).or_default().push(i);
    }
    let listed: BTreeSet<&str> = policy.listed.iter().map(String::as_str).collect();
    check_listed(&listed, &new, &by_case, names)?;
    // A run that replaces its case's points (listed, or `replace = "newer"`) replaces itself.
    let replaces = |s: &Sample| {
        listed.contains(s.case.file.as_str()) || policy.replace == ReplacePolicy::Newer
    };
    check_not_already_in(&old, new.iter().filter(|s| !replaces(s)), names)?;
    let compared = new
        .iter()
        .filter(|s| used(s))
        .filter_map(|s| by_case.get(&case_id(s)))
        .map(|v| v.len() * 6)
        .sum::<usize>()
        .max(1);
    let crit = crate::stats::t_critical(AGREEMENT_ALPHA / compared as f64, 1e6);
    let ctx = Judge { crit, noise, names };
    let mut outcome = Outcome::default();
    for s in new.iter().filter(|s| used(s)) {
        let Some(olds) = by_case.get(&case_id(s)) else {
            continue;
        };
        let reason = if listed.contains(s.case.file.as_str()) {
            Some("listed")
        } else if policy.replace == ReplacePolicy::Newer {
            Some("newer")
        } else {
            None
        };
        for &k in olds {
            outcome.judge(s, &old[k], k, reason, &ctx);
        }
    }
    if !outcome.conflicts.is_empty() {
        return Err(conflict_error(&outcome.conflicts, &new, names.manifest));
    }
    let mut samples: Vec<Sample> = old
        .into_iter()
        .enumerate()
        .filter(|(k, _)| !outcome.drop_old.contains(k))
        .map(|(_, s)| s)
        .collect();
    samples.extend(new);
    Ok(Merged {
        samples,
        replaced: outcome.replaced,
        repeats: outcome.repeats,
    })
}
