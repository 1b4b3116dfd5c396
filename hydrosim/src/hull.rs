//! Hull geometry: an axisymmetric body about the body x axis, given as a piecewise profile
//! `r(x)` from aft to fore (body frame, CO at x = 0). The report's hull is the default: a
//! cylinder 1.2 m long and 0.1375 m in diameter with flat ends (chapter 4.a).

use serde::{Deserialize, Serialize};

/// One piece of the profile, over `[x0, x1]` (m, body x, x0 < x1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Piece {
    /// Constant radius `r`.
    Cylinder {
        /// Aft end, m.
        x0: f64,
        /// Fore end, m.
        x1: f64,
        /// Radius, m.
        r: f64,
    },
    /// Radius varying linearly from `r0` at `x0` to `r1` at `x1`.
    Cone {
        /// Aft end, m.
        x0: f64,
        /// Fore end, m.
        x1: f64,
        /// Radius at x0, m.
        r0: f64,
        /// Radius at x1, m.
        r1: f64,
    },
    /// Half an ellipsoid of revolution: radius `r` at its base, closing to 0 at its tip.
    /// `fore = true`: base at x0, tip at x1 (a nose dome); false: tip at x0 (a tail dome).
    /// A hemisphere when `x1 - x0 = r`.
    Dome {
        /// Aft end, m.
        x0: f64,
        /// Fore end, m.
        x1: f64,
        /// Base radius, m.
        r: f64,
        /// Whether the dome closes toward +x.
        fore: bool,
    },
}

impl Piece {
    /// `(x0, x1)`.
    pub fn span(&self) -> (f64, f64) {
        match *self {
            Piece::Cylinder { x0, x1, .. }
            | Piece::Cone { x0, x1, .. }
            | Piece::Dome { x0, x1, .. } => (x0, x1),
        }
    }

    /// Radius at `x` (clamped to the piece).
    pub fn radius(&self, x: f64) -> f64 {
        match *self {
            Piece::Cylinder { r, .. } => r,
            Piece::Cone { x0, x1, r0, r1 } => {
                let t = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
                r0 + (r1 - r0) * t
            }
            Piece::Dome { x0, x1, r, fore } => {
                let t = if fore {
                    (x - x0) / (x1 - x0)
                } else {
                    (x1 - x) / (x1 - x0)
                };
                let t = t.clamp(0.0, 1.0);
                r * (1.0 - t * t).max(0.0).sqrt()
            }
        }
    }

    /// Whether the radius is affine in x (cylinder, cone): crossings have closed forms.
    pub fn is_affine(&self) -> bool {
        !matches!(self, Piece::Dome { .. })
    }
}

/// An axisymmetric hull.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hull {
    /// Name, used in file names (`buoyancy-<name>.csv`).
    pub name: String,
    /// Pieces from aft to fore, contiguous.
    #[serde(rename = "piece")]
    pub pieces: Vec<Piece>,
}

impl Default for Hull {
    fn default() -> Self {
        Hull::cylinder("report-cylinder", 1.2, 0.1375)
    }
}

/// Why a hull description is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct HullError(pub String);

impl Hull {
    /// A flat-ended cylinder of `length` and `diameter`, centred on CO.
    pub fn cylinder(name: &str, length: f64, diameter: f64) -> Self {
        Hull {
            name: name.into(),
            pieces: vec![Piece::Cylinder {
                x0: -0.5 * length,
                x1: 0.5 * length,
                r: 0.5 * diameter,
            }],
        }
    }

    /// Parse a hull TOML (`name = ...` and `[[piece]]` tables) and validate it.
    pub fn from_toml(text: &str) -> Result<Self, HullError> {
        let h: Hull = toml::from_str(text).map_err(|e| HullError(e.to_string()))?;
        h.validate()?;
        Ok(h)
    }

    /// Check spans, radii and contiguity.
    pub fn validate(&self) -> Result<(), HullError> {
        if self.pieces.is_empty() {
            return Err(HullError("a hull needs at least one [[piece]]".into()));
        }
        for (k, p) in self.pieces.iter().enumerate() {
            let (x0, x1) = p.span();
            if !(x0.is_finite() && x1.is_finite() && x1 > x0) {
                return Err(HullError(format!(
                    "piece {}: expected x0 < x1, found {x0} and {x1}",
                    k + 1
                )));
            }
            let radii = match *p {
                Piece::Cylinder { r, .. } | Piece::Dome { r, .. } => vec![r],
                Piece::Cone { r0, r1, .. } => vec![r0, r1],
            };
            if radii.iter().any(|r| !(r.is_finite() && *r >= 0.0)) {
                return Err(HullError(format!(
                    "piece {}: radii must be finite and >= 0",
                    k + 1
                )));
            }
            if k > 0 {
                let prev = self.pieces[k - 1].span().1;
                if (prev - x0).abs() > 1e-12 {
                    return Err(HullError(format!(
                        "piece {} starts at x = {x0} but piece {} ends at x = {prev}: the profile must be contiguous",
                        k + 1,
                        k
                    )));
                }
            }
        }
        Ok(())
    }

    /// Aft and fore ends, m.
    pub fn extent(&self) -> (f64, f64) {
        (
            self.pieces[0].span().0,
            self.pieces[self.pieces.len() - 1].span().1,
        )
    }

    /// Largest radius, m.
    pub fn max_radius(&self) -> f64 {
        self.pieces
            .iter()
            .map(|p| {
                let (x0, x1) = p.span();
                (0..=64)
                    .map(|k| p.radius(x0 + (x1 - x0) * k as f64 / 64.0))
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    }

    /// Largest distance of a hull point from CO, m: beyond this depth the hull is fully
    /// submerged (or emerged) at every attitude.
    pub fn bounding_radius(&self) -> f64 {
        let (a, f) = self.extent();
        let mut best: f64 = 0.0;
        for p in &self.pieces {
            let (x0, x1) = p.span();
            for k in 0..=256 {
                let x = x0 + (x1 - x0) * k as f64 / 256.0;
                best = best.max((x * x + p.radius(x).powi(2)).sqrt());
            }
        }
        best.max(a.abs()).max(f.abs())
    }

    /// Whether the profile is symmetric about x = 0 (then V(Z0, -theta) = V(Z0, theta),
    /// x_B(Z0, -theta) = -x_B(Z0, theta) and z_B(Z0, -theta) = z_B(Z0, theta)).
    pub fn is_fore_aft_symmetric(&self) -> bool {
        let (a, f) = self.extent();
        if (a + f).abs() > 1e-12 {
            return false;
        }
        (0..=200).all(|k| {
            let x = a + (f - a) * k as f64 / 200.0;
            (self.radius(x) - self.radius(-x)).abs() < 1e-12
        })
    }

    /// Radius at body x (0 outside the hull).
    pub fn radius(&self, x: f64) -> f64 {
        self.pieces
            .iter()
            .find(|p| {
                let (x0, x1) = p.span();
                x >= x0 && x <= x1
            })
            .map_or(0.0, |p| p.radius(x))
    }
}
