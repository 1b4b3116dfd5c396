//! `[added_mass]` of `batch.toml`: how the coefficient file's added mass is computed.

use hydrosim::added_mass::{AddedMassMethod, AddedMassSettings};
use serde::{Deserialize, Serialize};

/// `[added_mass]`: the method, its panel count and the hull.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AddedMassConfig {
    /// `"panel"` (default: the potential-flow panel method) or `"strip-theory"`.
    pub method: AddedMassMethod,
    /// Meridian panels of the panel method (default 400); the file also records the
    /// solution at half as many.
    pub panels: usize,
    /// A hull TOML (`name` and `[[piece]]` tables), relative to the batch folder; absent: the
    /// report's cylinder, 1.2 m x 0.1375 m with flat ends.
    pub hull: Option<String>,
}

impl Default for AddedMassConfig {
    fn default() -> Self {
        let s = AddedMassSettings::default();
        AddedMassConfig {
            method: s.method,
            panels: s.panels,
            hull: None,
        }
    }
}

impl AddedMassConfig {
    /// The method and panel count.
    pub fn settings(&self) -> AddedMassSettings {
        AddedMassSettings {
            method: self.method,
            panels: self.panels,
        }
    }
}
