//! `hydrofit refit`: a new CFD batch fitted together with the points a previous coefficient
//! file carries, so that a refit needs neither the old run files nor a hand-edited
//! `cases.csv`.
//!
//! 1. `previous`: every point of the previous file (its sets' and manoeuvring section's
//!    `points`) becomes a sample again, with its origin (batch and files with SHA-256).
//! 2. `merge`: repeats of a previous case are replaced, kept beside it, or refused.
//! 3. The union is fitted by the same `fit::fit_batch` as any batch (outliers, noise model
//!    re-estimated over the union, direction borrowing, combined-motion runs), with the new
//!    batch's settings; `carry` copies the sets whose points did not change from the previous
//!    file as they were (unless `refit_all`).
//! 4. Provenance: every input tagged with its batch, every point of a later batch with its
//!    origin, and `provenance.refit`: the chain of previous files with their SHA-256, the
//!    replacements, the repeats kept and the sets carried.

mod carry;
pub mod merge;
pub mod previous;

use crate::batch::config::ReplacePolicy;
use crate::batch::{self, Batch};
use crate::error::{Error, Result};
use crate::fit::assemble::{batch_name, fit_batch_then};
use crate::fit::batch::left_out;
use crate::fit::FitSummary;
use hydrosim::coefficients::{CoefficientFile, Input, PointOrigin, PreviousFile, RefitRecord};
use std::path::Path;

/// How a refit runs.
#[derive(Debug, Clone, Default)]
pub struct RefitOptions {
    /// Overrides `[refit] replace` of the new batch's `batch.toml`.
    pub replace: Option<ReplacePolicy>,
    /// Fit every set again, also those whose points did not change.
    pub refit_all: bool,
}

/// What a refit gives: the file, the fit's summary, and the merged batch it was fitted from
/// (the new batch's folder and settings, the union of the points).
pub struct Refit {
    /// The refitted coefficient file.
    pub file: CoefficientFile,
    /// Missing, borrowed, excluded and unconfirmed runs of the fit.
    pub summary: FitSummary,
    /// The merged batch.
    pub batch: Batch,
    /// The previous file as read.
    pub previous: CoefficientFile,
}

/// The previous file and the new batch must describe the same water and components.
fn check_compatible(prev: &CoefficientFile, b: &Batch, path: &Path) -> Result<()> {
    if prev.density_kg_m3 != b.config.density_kg_m3 {
        return Err(Error::invalid(
            path,
            None,
            format!(
                "the previous file's water density is {} kg/m^3 and batch {}'s is {}: points at two densities cannot be fitted together",
                prev.density_kg_m3,
                b.dir.display(),
                b.config.density_kg_m3
            ),
        ));
    }
    let absent: Vec<_> = hydrosim::frame::ForceComponent::ALL
        .into_iter()
        .filter(|c| !b.is_measured(*c))
        .collect();
    if absent != prev.absent {
        return Err(Error::invalid(
            path,
            None,
            format!(
                "the previous file lacks {:?} and batch {} lacks {absent:?}: both must measure the same components",
                prev.absent,
                b.dir.display()
            ),
        ));
    }
    Ok(())
}

/// The refit's inputs: the new batch's own files and every fitted run's, each tagged with
/// its batch (`root` for points without an origin).
fn inputs(b: &Batch, root: &str, name: &str) -> Vec<Input> {
    let tag = |batch: &str, i: &crate::batch::InputFile| Input {
        batch: Some(batch.to_string()),
        file: i.file.clone(),
        sha256: i.sha256.clone(),
    };
    let mut out: Vec<Input> = b.meta_inputs.iter().map(|i| tag(name, i)).collect();
    for s in &b.samples {
        let batch = s.origin.as_ref().map_or(root, |o| o.batch.as_str());
        out.extend(s.inputs.iter().map(|i| tag(batch, i)));
    }
    out.sort();
    out.dedup();
    out
}

/// Refit the batch in `new_dir` together with the points of the coefficient file
/// `previous`.
pub fn refit(new_dir: &Path, previous: &Path, opts: &RefitOptions) -> Result<Refit> {
    let prev = crate::simulate::read_coefficients(previous)?;
    previous::check_has_points(&prev, previous)?;
    let bytes = crate::error::read_bytes(previous)?;
    // A new batch is usually a few cases: the grid is the union's, not the batch's.
    let mut b = batch::load_with(new_dir, true)?;
    check_compatible(&prev, &b, previous)?;
    let frame = b.config.frame_map(&new_dir.join("batch.toml"))?;
    let old = previous::samples(&prev, previous, &b.config, &frame);
    let name = batch_name(&b);
    let mut new = std::mem::take(&mut b.samples);
    for s in &mut new {
        s.origin = Some(PointOrigin {
            batch: name.clone(),
            inputs: s
                .inputs
                .iter()
                .map(|i| Input {
                    batch: None,
                    file: i.file.clone(),
                    sha256: i.sha256.clone(),
                })
                .collect(),
        });
    }
    let root = previous::root_batch(&prev).to_string();
    let policy = merge::Policy {
        replace: opts.replace.unwrap_or(b.config.refit.replace),
        listed: &b.config.refit.replaces,
    };
    let names = merge::Names {
        old_path: previous,
        old_batch: &root,
        manifest: &new_dir.join("cases.csv"),
        new_batch: &name,
    };
    let merged = merge::merge(old, new, &policy, prev.noise_model.as_ref(), &names, |s| {
        !left_out(&b, s)
    })?;
    b.samples = merged.samples;
    let mut carried = Vec::new();
    let (mut file, summary) = fit_batch_then(&b, |f| {
        if !opts.refit_all {
            carried = carry::carry(&prev, f);
        }
    })?;
    file.provenance.inputs = inputs(&b, &root, &name);
    let mut chain = prev
        .provenance
        .refit
        .as_ref()
        .map(|r| r.previous.clone())
        .unwrap_or_default();
    chain.push(PreviousFile {
        file: previous.display().to_string(),
        sha256: batch::sha256_hex(&bytes),
        batch: prev.provenance.batch.clone(),
        tool: prev.provenance.tool.clone(),
    });
    file.provenance.refit = Some(RefitRecord {
        previous: chain,
        replaced: merged.replaced,
        repeats: merged.repeats,
        carried_sets: carried,
    });
    Ok(Refit {
        file,
        summary,
        batch: b,
        previous: prev,
    })
}
