//! The CFD frame of a batch and its map to the body frame: the CFD axes, vectors in CFD axes
//! ([`CfdVec`]) and the signed permutation plus origin that takes them to the body frame
//! (built from `batch.toml [frame]` by `BatchConfig::frame_map`).

use hydrosim::frame::Vec3;
use serde::{Deserialize, Serialize};

/// An axis of the CFD frame: the inflow axes of a batch's grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CfdAxis {
    /// CFD x.
    X,
    /// CFD y.
    Y,
    /// CFD z.
    Z,
}

impl CfdAxis {
    /// The three, in order.
    pub const ALL: [CfdAxis; 3] = [CfdAxis::X, CfdAxis::Y, CfdAxis::Z];

    /// Index 0, 1, 2.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The axis named `x`, `y` or `z`.
    pub fn from_name(s: &str) -> Option<Self> {
        axis_index(s).map(|i| Self::ALL[i])
    }

    /// `x`, `y` or `z`.
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self.index()]
    }
}

impl std::fmt::Display for CfdAxis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A vector in the CFD frame's axes (the batch's own frame): a point (m), a force (N), a
/// moment (N m) or a velocity (m/s) as Fluent reports it. Only [`FrameMap`] turns it into
/// body axes, so that a CFD vector cannot be used as a body one by mistake.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CfdVec(pub Vec3);

/// A signed permutation from CFD to body coordinates: `body[i] = sign[i] * cfd[index[i]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameMap {
    /// CFD axis index of each body axis.
    pub index: [usize; 3],
    /// Sign of each body axis.
    pub sign: [f64; 3],
    /// CFD origin in the body frame, m.
    pub origin: Vec3,
}

impl FrameMap {
    /// A CFD-frame vector in body axes.
    pub fn to_body(&self, v: CfdVec) -> Vec3 {
        std::array::from_fn(|i| self.sign[i] * v.0[self.index[i]])
    }

    /// A body-frame vector in CFD axes (the inverse map).
    pub fn to_cfd(&self, b: Vec3) -> CfdVec {
        let mut c = [0.0; 3];
        for i in 0..3 {
            c[self.index[i]] = self.sign[i] * b[i];
        }
        CfdVec(c)
    }

    /// A CFD-frame point in body coordinates (relative to CO).
    pub fn point_to_body(&self, p: CfdVec) -> Vec3 {
        let b = self.to_body(p);
        std::array::from_fn(|i| b[i] + self.origin[i])
    }
}

pub(crate) fn axis_index(s: &str) -> Option<usize> {
    match s {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        _ => None,
    }
}

/// Index 0, 1, 2 of an axis name `x`, `y`, `z`.
pub fn parse_axis(s: &str) -> Option<usize> {
    axis_index(s.trim())
}
