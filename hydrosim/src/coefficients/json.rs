//! Reading and writing a coefficient file's JSON: versions, and the `null`s of components
//! a batch did not measure.

use super::{CoefficientError, CoefficientFile, MIN_VERSION, SCHEMA, VERSION};
use crate::frame::ForceComponent;
use std::path::Path;

/// Apply `f` to the entries of the absent components (indices into `[X Y Z K M N]`) of
/// every set's `linear` and `quadratic` and every point's `tau` and `uncertainty`.
fn map_absent(v: &mut serde_json::Value, absent: &[usize], f: impl Fn(&mut serde_json::Value)) {
    if absent.is_empty() {
        return;
    }
    let Some(sets) = v.get_mut("sets").and_then(|s| s.as_array_mut()) else {
        return;
    };
    let six = |obj: &mut serde_json::Value, key: &str| {
        if let Some(a) = obj.get_mut(key).and_then(|a| a.as_array_mut()) {
            for &i in absent {
                if let Some(x) = a.get_mut(i) {
                    f(x);
                }
            }
        }
    };
    for set in sets {
        six(set, "linear");
        six(set, "quadratic");
        if let Some(points) = set.get_mut("points").and_then(|p| p.as_array_mut()) {
            for p in points {
                six(p, "tau");
                six(p, "uncertainty");
            }
        }
    }
}

/// A check of one key of a JSON object.
type KeyCheck = fn(&serde_json::Value, &str) -> Result<(), String>;

/// Check the keys of every set that serde reads flattened (`rudder_deg`, `axis`,
/// `direction`, `linear`, `quadratic`) one by one: an error inside a flattened struct has no
/// position of its own.
fn flattened_keys(v: &serde_json::Value) -> Result<(), (String, String)> {
    use crate::frame::{Direction, VelocityAxis};
    use serde::de::DeserializeOwned;
    fn one<T: DeserializeOwned>(set: &serde_json::Value, key: &str) -> Result<(), String> {
        match set.get(key) {
            Some(x) => T::deserialize(x).map(|_| ()).map_err(|e| e.to_string()),
            None => Err(format!("missing field `{key}`")),
        }
    }
    let Some(sets) = v.get("sets").and_then(|s| s.as_array()) else {
        return Ok(());
    };
    for (s, set) in sets.iter().enumerate() {
        let checks: [(&str, KeyCheck); 5] = [
            ("rudder_deg", one::<f64>),
            ("axis", one::<VelocityAxis>),
            ("direction", one::<Direction>),
            ("linear", one::<[f64; 6]>),
            ("quadratic", one::<[f64; 6]>),
        ];
        for (key, check) in checks {
            check(set, key).map_err(|m| {
                let path = if m.starts_with("missing") {
                    format!("$.sets[{s}]")
                } else {
                    format!("$.sets[{s}].{key}")
                };
                (path, m)
            })?;
        }
    }
    Ok(())
}

fn line_of_path(text: &str, key: &str) -> Option<usize> {
    super::locate::line_of(text, key)
}

impl CoefficientFile {
    /// Read and check a coefficient file (written by the pipeline or by hand).
    pub fn read(path: &Path) -> Result<Self, CoefficientError> {
        let err = |line: Option<usize>, msg: String| CoefficientError::Read {
            path: path.display().to_string(),
            line,
            msg,
        };
        let text = crate::input::read_to_string(path).map_err(|e| err(None, e.to_string()))?;
        Self::from_json_located(&text).map_err(|(line, msg)| err(line, msg))
    }

    /// Parse and check a coefficient file's JSON text (versions [`MIN_VERSION`] to
    /// [`VERSION`]); `null` coefficients of absent components read as 0.
    pub fn from_json(text: &str) -> Result<Self, String> {
        Self::from_json_located(text).map_err(|(line, msg)| match line {
            Some(l) => format!("line {l}: {msg}"),
            None => msg,
        })
    }

    /// [`CoefficientFile::from_json`] with the line of the problem apart, and the key path
    /// in the message: a value of the wrong type, a missing key, or one of the checks of
    /// [`CoefficientFile::check`] (a water density, a positive semi-definite added mass,
    /// finite coefficients, dissipative constrained diagonals).
    pub fn from_json_located(text: &str) -> Result<Self, (Option<usize>, String)> {
        let f = Self::parse(text)?;
        f.check().map_err(|(key, expected)| {
            (
                line_of_path(text, &key),
                format!("{key}: expected {expected}"),
            )
        })?;
        Ok(f)
    }

    fn parse(text: &str) -> Result<Self, (Option<usize>, String)> {
        let located = |e: serde_json::Error| {
            let msg = e.to_string();
            let msg = msg
                .rsplit_once(" at line ")
                .map_or(msg.as_str(), |(m, _)| m)
                .to_string();
            if e.line() == 0 {
                (None, msg)
            } else {
                let key = if msg.starts_with("missing field") {
                    super::locate::object_path_at(text, e.line(), e.column())
                } else {
                    super::locate::key_path_at(text, e.line(), e.column())
                };
                (Some(e.line()), format!("{key}: {msg}"))
            }
        };
        let mut v: serde_json::Value = serde_json::from_str(text).map_err(located)?;
        let absent: Vec<usize> = v
            .get("absent")
            .and_then(|a| a.as_array())
            .map(|a| {
                a.iter()
                    .filter_map(|c| c.as_str().and_then(ForceComponent::from_name))
                    .map(ForceComponent::index)
                    .collect()
            })
            .unwrap_or_default();
        map_absent(&mut v, &absent, |x| {
            if x.is_null() {
                *x = serde_json::json!(0.0);
            }
        });
        flattened_keys(&v)
            .map_err(|(key, msg)| (line_of_path(text, &key), format!("{key}: {msg}")))?;
        let f: CoefficientFile = match serde_json::from_value(v) {
            Ok(f) => f,
            // The value has no positions: the text, read directly, says where (a `null`
            // of an absent component may then be named first, which the value accepted).
            Err(e) => {
                return Err(match serde_json::from_str::<CoefficientFile>(text) {
                    Err(direct) if direct.line() > 0 => located(direct),
                    _ => (None, e.to_string()),
                })
            }
        };
        if f.schema != SCHEMA || !(MIN_VERSION..=VERSION).contains(&f.version) {
            return Err((
                line_of_path(text, "$.version"),
                format!(
                "expected schema {SCHEMA} version {MIN_VERSION} to {VERSION}, found {} version {}",
                f.schema, f.version
            ),
            ));
        }
        Ok(f)
    }

    /// The file as pretty JSON with a trailing newline; coefficients and point values of
    /// absent components are written as `null`.
    pub fn to_json(&self) -> Result<String, String> {
        if self.absent.is_empty() {
            let mut s = serde_json::to_string_pretty(self).map_err(|e| e.to_string())?;
            s.push('\n');
            return Ok(s);
        }
        // Through a JSON value to write the nulls (its object keys come out sorted).
        let mut v = serde_json::to_value(self).map_err(|e| e.to_string())?;
        let absent: Vec<usize> = self.absent.iter().map(|c| c.index()).collect();
        map_absent(&mut v, &absent, |x| *x = serde_json::Value::Null);
        let mut s = serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?;
        s.push('\n');
        Ok(s)
    }
}
