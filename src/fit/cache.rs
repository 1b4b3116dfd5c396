//! The cache of whole fits: a batch whose samples, settings and own files are unchanged is
//! not fitted again. The key is the SHA-256 of the build's source hash, every sample as the
//! fit sees it (case, values, uncertainties, status, format, inputs, notes, window
//! statistics), the whole `batch.toml` configuration, the batch's own files (manifest,
//! settings, hull) with their SHA-256 and the batch folder's name; the entry holds the
//! coefficient file and the fit's summary, in `batch::cache`'s trusted-entry format. JSON
//! numbers round-trip exactly (serde_json's `float_roundtrip`), so a cached fit writes the
//! same bytes as a fresh one (a test checks it).

use super::assemble::{batch_name, fit_batch};
use super::batch::FitSummary;
use crate::batch::cache::{self, SOURCE_HASH};
use crate::batch::{sha256_hex, Batch, Sample};
use crate::error::Result;
use hydrosim::coefficients::CoefficientFile;
use serde::{Deserialize, Serialize};

/// Bumped when the entry's payload changes shape.
const FORMAT: u32 = 1;

/// What a fit entry holds.
#[derive(Serialize, Deserialize)]
struct Fitted {
    file: CoefficientFile,
    summary: FitSummary,
}

/// A sample as the fit sees it.
fn sample_json(s: &Sample) -> serde_json::Value {
    let c = &s.case;
    let m = &c.motion;
    serde_json::json!({
        "case": [c.line.to_string(), c.file.clone(), c.path.display().to_string()],
        "key": [c.rudder_deg, c.axis.index() as f64, c.direction.sign(), c.speed_mps,
                m.drift_deg, m.attack_deg, m.yaw_rate_rad_s, m.pitch_rate_rad_s],
        "format": s.format,
        "inputs": s.inputs,
        "velocity": s.velocity,
        "rates": s.rates,
        "tau": s.tau,
        "uncertainty": s.uncertainty,
        "precision": s.precision,
        "measured": s.measured,
        "stats": s.stats,
        "rel": [s.rel_half_range, s.rel_drift, s.rel_uncertainty],
        "status": s.status,
        "notes": s.notes,
        "origin": s.origin,
    })
}

/// The key of a batch's fit.
fn key(batch: &Batch) -> String {
    let k = serde_json::json!({
        "source": SOURCE_HASH,
        "format": FORMAT,
        "config": batch.config,
        "own": batch.meta_inputs,
        "name": batch_name(batch),
        "dir": batch.dir.display().to_string(),
        "samples": batch.samples.iter().map(sample_json).collect::<Vec<_>>(),
    });
    sha256_hex(k.to_string().as_bytes())
}

/// [`fit_batch`] through the cache in use (`batch::cache::dir`): the stored fit when a
/// trusted entry has the batch's key, else a fresh fit, stored.
pub fn fit_cached(batch: &Batch) -> Result<(CoefficientFile, FitSummary)> {
    fit_cached_in(batch, cache::dir().as_deref())
}

/// [`fit_cached`] through the cache folder `dir` (`None`: a fresh fit).
pub fn fit_cached_in(
    batch: &Batch,
    dir: Option<&std::path::Path>,
) -> Result<(CoefficientFile, FitSummary)> {
    let Some(dir) = dir else {
        return fit_batch(batch);
    };
    let key = format!("fit-{}", key(batch));
    let hit = cache::read_entry(dir, &key).and_then(|p| serde_json::from_str::<Fitted>(&p).ok());
    if let Some(f) = hit {
        return Ok((f.file, f.summary));
    }
    let (file, summary) = fit_batch(batch)?;
    let entry = Fitted { file, summary };
    if let Ok(text) = serde_json::to_string(&entry) {
        cache::write_entry(dir, &key, text);
    }
    Ok((entry.file, entry.summary))
}
