//! One step assembles the [`CoefficientFile`] from a batch's fit: the fitted sets and the
//! noise model, the analytic rotational damping and added mass, the manoeuvring derivatives
//! of the combined-motion runs (fitted against the rest), and the provenance (every
//! input file with its SHA-256, and the settings the fit ran with).

use super::batch::{fit_groups, FitSummary};
use super::manoeuvring::fit_manoeuvring;
use crate::batch::Batch;
use crate::error::{Error, Result};
use hydrosim::analytic::DragModel;
use hydrosim::coefficients::{
    AddedMass, CoefficientFile, Input, Provenance, Rotational, CONVENTIONS, SCHEMA, VERSION,
};
use hydrosim::frame::ForceComponent;

/// Rotational damping of the batch's hull (analytic, strip theory on the cylinder of its
/// length and largest diameter) and the added mass of the batch's hull by the method of
/// `[added_mass]`, for the file.
fn analytic_parts(batch: &Batch) -> Result<(Rotational, AddedMass)> {
    let density = batch.config.density_kg_m3;
    let (aft, fore) = batch.hull.extent();
    let (length, diameter) = (fore - aft, 2.0 * batch.hull.max_radius());
    let m = DragModel {
        density,
        length,
        diameter,
        ..DragModel::default()
    };
    let r = m.rotational_damping();
    let settings = batch.config.added_mass.settings();
    let added_mass =
        hydrosim::added_mass::compute(&batch.hull, density, &settings).map_err(|e| {
            Error::invalid(
                batch.dir.join("batch.toml"),
                None,
                format!("[added_mass]: {e}"),
            )
        })?;
    let hull = if batch.hull == hydrosim::hull::Hull::default() {
        "the report's cylinder".to_string()
    } else {
        format!(
            "the cylinder of hull '{}'s length and largest diameter",
            batch.hull.name
        )
    };
    Ok((
        Rotational {
            linear: r.linear,
            quadratic: r.quadratic,
            source: format!("analytic: strip theory on {hull} ({length} m x {diameter} m, cross-flow Cd {}); roll from skin friction Cf 0.004; see hydrosim::analytic", m.cd_cross),
        },
        added_mass,
    ))
}

/// The batch folder's name.
pub fn batch_name(batch: &Batch) -> String {
    batch
        .dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Fit every set of a batch and assemble its coefficient file.
pub fn fit_batch(batch: &Batch) -> Result<(CoefficientFile, FitSummary)> {
    fit_batch_then(batch, |_| ())
}

/// [`fit_batch`], with `adjust` applied to the file once its sets are fitted and before the
/// combined-motion runs are fitted against them (a refit copies its unchanged sets there).
pub fn fit_batch_then(
    batch: &Batch,
    adjust: impl FnOnce(&mut CoefficientFile),
) -> Result<(CoefficientFile, FitSummary)> {
    let fit = fit_groups(batch)?;
    let cfg = &batch.config.fit;
    let mut summary = fit.summary;
    let (rotational, added_mass) = analytic_parts(batch)?;
    let mut inputs: Vec<Input> = batch
        .meta_inputs
        .iter()
        .chain(batch.samples.iter().flat_map(|s| s.inputs.iter()))
        .map(|i| Input {
            batch: None,
            file: i.file.clone(),
            sha256: i.sha256.clone(),
        })
        .collect();
    inputs.sort();
    inputs.dedup();
    let settings = serde_json::json!({
        "fit": serde_json::to_value(cfg).unwrap_or_default(),
        "convergence": serde_json::to_value(&batch.config.convergence).unwrap_or_default(),
        "frame": serde_json::to_value(&batch.config.frame).unwrap_or_default(),
        "added_mass": serde_json::to_value(&batch.config.added_mass).unwrap_or_default(),
    });
    let mut file = CoefficientFile {
        schema: SCHEMA.into(),
        version: VERSION,
        conventions: CONVENTIONS.into(),
        density_kg_m3: batch.config.density_kg_m3,
        sets: fit.sets,
        rotational,
        added_mass,
        noise_model: fit.noise_model,
        absent: ForceComponent::ALL
            .into_iter()
            .filter(|c| !batch.is_measured(*c))
            .collect(),
        manoeuvring: None,
        rudder: Vec::new(),
        provenance: Provenance {
            tool: format!("hydrofit {}", env!("CARGO_PKG_VERSION")),
            batch: batch_name(batch),
            inputs,
            settings,
            refit: None,
        },
    };
    adjust(&mut file);
    file.manoeuvring = fit_manoeuvring(batch, &file, &mut summary.excluded);
    file.rudder = super::rudder::fit_rudder(&file, &batch.config.rudder);
    Ok((file, summary))
}

/// Serialise a coefficient file (pretty JSON, trailing newline) and write it atomically.
pub fn write_coefficients(file: &CoefficientFile, path: &std::path::Path) -> Result<()> {
    let json = file.to_json().map_err(|e| Error::format(path, None, e))?;
    crate::io::write_atomic(path, json.as_bytes())
}
