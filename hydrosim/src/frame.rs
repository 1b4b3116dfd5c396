//! Body-frame axes, flow directions and small vector helpers.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A 3-vector in some frame (the frame is stated where it is used).
pub type Vec3 = [f64; 3];

/// Names of the six generalised force components, in order: `X Y Z K M N`.
pub const FORCE_NAMES: [&str; 6] = ["X", "Y", "Z", "K", "M", "N"];

/// Cross product `a x b`.
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A generalised force component in the body frame: the forces `X Y Z` (N) along x, y, z
/// and the moments `K M N` (N m) about them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum ForceComponent {
    /// Surge force X along body x, N.
    X,
    /// Sway force Y along body y, N.
    Y,
    /// Heave force Z along body z, N.
    Z,
    /// Roll moment K about body x, N m.
    K,
    /// Pitch moment M about body y, N m.
    M,
    /// Yaw moment N about body z, N m.
    N,
}

/// A force (N) or a moment (N m): what a component's value is, and its unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LoadKind {
    /// X, Y, Z, N.
    Force,
    /// K, M, N, N m.
    Moment,
}

impl LoadKind {
    /// Both, forces first.
    pub const ALL: [LoadKind; 2] = [LoadKind::Force, LoadKind::Moment];

    /// Index 0 (forces) or 1 (moments) into a per-kind pair.
    pub fn index(self) -> usize {
        self as usize
    }

    /// `N` or `N m`.
    pub fn unit(self) -> &'static str {
        match self {
            LoadKind::Force => "N",
            LoadKind::Moment => "N m",
        }
    }
}

impl ForceComponent {
    /// All six, in order X Y Z K M N.
    pub const ALL: [ForceComponent; 6] = [
        ForceComponent::X,
        ForceComponent::Y,
        ForceComponent::Z,
        ForceComponent::K,
        ForceComponent::M,
        ForceComponent::N,
    ];

    /// Index 0..6 into `tau = [X Y Z K M N]`.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The component of index 0..6.
    pub fn from_index(i: usize) -> Option<Self> {
        Self::ALL.get(i).copied()
    }

    /// The component named `X` .. `N`.
    pub fn from_name(s: &str) -> Option<Self> {
        FORCE_NAMES
            .iter()
            .position(|n| *n == s)
            .and_then(Self::from_index)
    }

    /// Whether it is a force (X, Y, Z; N) or a moment (K, M, N; N m).
    pub fn kind(self) -> LoadKind {
        if self.index() < 3 {
            LoadKind::Force
        } else {
            LoadKind::Moment
        }
    }

    /// `X` .. `N`.
    pub fn name(self) -> &'static str {
        FORCE_NAMES[self.index()]
    }
}

impl fmt::Display for ForceComponent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A translational body-velocity axis: surge `u`, sway `v` or heave `w`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum VelocityAxis {
    /// Surge velocity u along body x.
    #[serde(rename = "u")]
    U,
    /// Sway velocity v along body y (starboard).
    #[serde(rename = "v")]
    V,
    /// Heave velocity w along body z (down).
    #[serde(rename = "w")]
    W,
}

impl VelocityAxis {
    /// All three, in order u, v, w.
    pub const ALL: [VelocityAxis; 3] = [VelocityAxis::U, VelocityAxis::V, VelocityAxis::W];

    /// Index 0, 1, 2 into `nu` and into the body axes x, y, z.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The axis of index 0, 1 or 2.
    pub fn from_index(i: usize) -> Option<Self> {
        Self::ALL.get(i).copied()
    }

    /// `u`, `v` or `w`.
    pub fn name(self) -> &'static str {
        ["u", "v", "w"][self.index()]
    }
}

impl fmt::Display for VelocityAxis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The sign of a velocity component: the key of direction switching.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Direction {
    /// Positive velocity component.
    #[serde(rename = "+")]
    Positive,
    /// Negative velocity component.
    #[serde(rename = "-")]
    Negative,
}

impl Direction {
    /// The direction of the sign of `x` (zero counts as positive).
    pub fn of(x: f64) -> Self {
        if x < 0.0 {
            Direction::Negative
        } else {
            Direction::Positive
        }
    }

    /// +1 or -1.
    pub fn sign(self) -> f64 {
        match self {
            Direction::Positive => 1.0,
            Direction::Negative => -1.0,
        }
    }

    /// The other direction.
    pub fn opposite(self) -> Self {
        match self {
            Direction::Positive => Direction::Negative,
            Direction::Negative => Direction::Positive,
        }
    }

    /// `+` or `-`.
    pub fn symbol(self) -> &'static str {
        match self {
            Direction::Positive => "+",
            Direction::Negative => "-",
        }
    }
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}
