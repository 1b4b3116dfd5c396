//! `[openfoam]` of `batch.toml`: which force object of a case folder is read, and the
//! reference values of coefficient files whose headers lack them (`crate::openfoam`).

use serde::{Deserialize, Serialize};

/// `[openfoam]`: how OpenFOAM runs are read (`crate::openfoam`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OpenFoamConfig {
    /// The function object (`postProcessing/<object>/`) to read where a case folder holds
    /// several that write forces, e.g. `"forces_hull"`.
    pub object: Option<String>,
    /// Free-stream speed `magUInf` of coefficient files whose header lacks it, m/s.
    pub mag_u_inf_mps: Option<f64>,
    /// Reference length `lRef` of coefficient files whose header lacks it, m.
    pub l_ref_m: Option<f64>,
    /// Reference area `Aref` of coefficient files whose header lacks it, m^2.
    pub a_ref_m2: Option<f64>,
}

impl OpenFoamConfig {
    /// Positive reference values and an object that names a folder (no path).
    pub fn check(&self) -> Result<(), String> {
        for (key, v) in [
            ("openfoam.mag_u_inf_mps", self.mag_u_inf_mps),
            ("openfoam.l_ref_m", self.l_ref_m),
            ("openfoam.a_ref_m2", self.a_ref_m2),
        ] {
            if v.is_some_and(|v| !(v.is_finite() && v > 0.0)) {
                return Err(format!("{key} must be a positive number, found {v:?}"));
            }
        }
        if self
            .object
            .as_deref()
            .is_some_and(|o| o.is_empty() || o.contains(['/', '\\']) || o == ".." || o == ".")
        {
            return Err(format!(
                "openfoam.object must name a folder of postProcessing/ (no path), found {:?}",
                self.object
            ));
        }
        Ok(())
    }
}
