//! The planes of the manoeuvring model and its regressors (products of body velocities):
//! the vocabulary of the `manoeuvring` section ([`super::manoeuvring`] re-exports them).

use crate::frame::ForceComponent;
use serde::{Deserialize, Serialize};

/// A plane of motion of the manoeuvring model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Plane {
    /// Sway and yaw (drift angle, yaw rate): `v`, `r`.
    Horizontal,
    /// Heave and pitch (angle of attack, pitch rate): `w`, `q`.
    Vertical,
}

impl Plane {
    /// Both planes.
    pub const ALL: [Plane; 2] = [Plane::Horizontal, Plane::Vertical];

    /// The plane's name.
    pub fn name(self) -> &'static str {
        match self {
            Plane::Horizontal => "horizontal",
            Plane::Vertical => "vertical",
        }
    }

    /// Indices into `nu = [u v w p q r]` of the plane's translation and rotation.
    pub fn velocity_indices(self) -> [usize; 2] {
        match self {
            Plane::Horizontal => [1, 5],
            Plane::Vertical => [2, 4],
        }
    }

    /// The plane of a combined motion at body velocity `nu`: the plane whose velocities are
    /// not all zero, `None` when neither's or both's are (roll rate p belongs to neither).
    pub fn of(nu: [f64; 6]) -> Option<Plane> {
        let moves = |p: Plane| p.velocity_indices().iter().any(|&i| nu[i] != 0.0);
        match (moves(Plane::Horizontal), moves(Plane::Vertical)) {
            (true, false) => Some(Plane::Horizontal),
            (false, true) => Some(Plane::Vertical),
            _ => None,
        }
    }

    /// The components fitted in this plane.
    pub fn components(self) -> &'static [ForceComponent] {
        use ForceComponent as C;
        match self {
            Plane::Horizontal => &[C::X, C::Y, C::K, C::N],
            Plane::Vertical => &[C::X, C::Z, C::M],
        }
    }

    /// The force and the moment whose lift terms decide whether a file's plane is complete.
    pub fn lift_components(self) -> [ForceComponent; 2] {
        match self {
            Plane::Horizontal => [ForceComponent::Y, ForceComponent::N],
            Plane::Vertical => [ForceComponent::Z, ForceComponent::M],
        }
    }
}

/// A set of planes: where something holds (the measured derivatives, the analytic lift).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Planes {
    /// The horizontal plane (sway and yaw).
    pub horizontal: bool,
    /// The vertical plane (heave and pitch).
    pub vertical: bool,
}

impl Planes {
    /// Neither plane.
    pub const NONE: Planes = Planes {
        horizontal: false,
        vertical: false,
    };
    /// Both planes.
    pub const BOTH: Planes = Planes {
        horizontal: true,
        vertical: true,
    };

    /// The planes for which `f` holds.
    pub fn from_fn(f: impl Fn(Plane) -> bool) -> Self {
        Planes {
            horizontal: f(Plane::Horizontal),
            vertical: f(Plane::Vertical),
        }
    }

    /// Whether `plane` is in the set.
    pub fn contains(self, plane: Plane) -> bool {
        match plane {
            Plane::Horizontal => self.horizontal,
            Plane::Vertical => self.vertical,
        }
    }

    /// The other planes.
    pub fn complement(self) -> Self {
        Planes {
            horizontal: !self.horizontal,
            vertical: !self.vertical,
        }
    }
}

/// A regressor of the manoeuvring model: a product of body velocities (m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Regressor {
    /// `u v`, m^2/s^2: the lift of a drift angle.
    #[serde(rename = "u v")]
    UV,
    /// `u r`, m/s times rad/s: the lift of a yaw rate.
    #[serde(rename = "u r")]
    UR,
    /// `v |v|`, m^2/s^2: cross-flow drag beyond the single-axis sway runs'.
    #[serde(rename = "v |v|")]
    VAbsV,
    /// `r |r|`, rad^2/s^2: yaw damping beyond the strip theory's.
    #[serde(rename = "r |r|")]
    RAbsR,
    /// `v^2`, m^2/s^2: added resistance at a drift angle.
    #[serde(rename = "v^2")]
    VV,
    /// `r^2`, rad^2/s^2: added resistance in a turn.
    #[serde(rename = "r^2")]
    RR,
    /// `u w`, m^2/s^2: the lift of an angle of attack.
    #[serde(rename = "u w")]
    UW,
    /// `u q`, m/s times rad/s: the lift of a pitch rate.
    #[serde(rename = "u q")]
    UQ,
    /// `w |w|`, m^2/s^2: cross-flow drag beyond the single-axis heave runs'.
    #[serde(rename = "w |w|")]
    WAbsW,
    /// `q |q|`, rad^2/s^2: pitch damping beyond the strip theory's.
    #[serde(rename = "q |q|")]
    QAbsQ,
    /// `w^2`, m^2/s^2: added resistance at an angle of attack.
    #[serde(rename = "w^2")]
    WW,
    /// `q^2`, rad^2/s^2: added resistance in a pitching turn.
    #[serde(rename = "q^2")]
    QQ,
    /// `u |u|`, m^2/s^2: the resistance, in a total-force (captive-model) fit.
    #[serde(rename = "u |u|")]
    UAbsU,
    /// `1`: a constant offset of a total-force fit (model asymmetry and mounting of a
    /// captive model), N or N m; never applied by the simulator.
    #[serde(rename = "1")]
    Offset,
}

impl Regressor {
    /// Every regressor.
    pub const ALL: [Regressor; 14] = [
        Regressor::UV,
        Regressor::UR,
        Regressor::VAbsV,
        Regressor::RAbsR,
        Regressor::VV,
        Regressor::RR,
        Regressor::UW,
        Regressor::UQ,
        Regressor::WAbsW,
        Regressor::QAbsQ,
        Regressor::WW,
        Regressor::QQ,
        Regressor::UAbsU,
        Regressor::Offset,
    ];

    /// The regressor's value at body velocity `nu = [u v w p q r]` (m/s, rad/s).
    pub fn value(self, nu: [f64; 6]) -> f64 {
        let [u, v, w, _, q, r] = nu;
        match self {
            Regressor::UV => u * v,
            Regressor::UR => u * r,
            Regressor::VAbsV => v * v.abs(),
            Regressor::RAbsR => r * r.abs(),
            Regressor::VV => v * v,
            Regressor::RR => r * r,
            Regressor::UW => u * w,
            Regressor::UQ => u * q,
            Regressor::WAbsW => w * w.abs(),
            Regressor::QAbsQ => q * q.abs(),
            Regressor::WW => w * w,
            Regressor::QQ => q * q,
            Regressor::UAbsU => u * u.abs(),
            Regressor::Offset => 1.0,
        }
    }

    /// As written in files and tables (`u v`, `r |r|`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Regressor::UV => "u v",
            Regressor::UR => "u r",
            Regressor::VAbsV => "v |v|",
            Regressor::RAbsR => "r |r|",
            Regressor::VV => "v^2",
            Regressor::RR => "r^2",
            Regressor::UW => "u w",
            Regressor::UQ => "u q",
            Regressor::WAbsW => "w |w|",
            Regressor::QAbsQ => "q |q|",
            Regressor::WW => "w^2",
            Regressor::QQ => "q^2",
            Regressor::UAbsU => "u |u|",
            Regressor::Offset => "1",
        }
    }

    /// A lift term (bilinear in `u` and the plane's velocity or rate), the terms that decide
    /// directional stability.
    pub fn is_lift(self) -> bool {
        matches!(
            self,
            Regressor::UV | Regressor::UR | Regressor::UW | Regressor::UQ
        )
    }

    /// The plane the regressor belongs to; the surge resistance `u |u|` and the offset,
    /// which every total-force plane has, are given the horizontal plane.
    pub fn plane(self) -> Plane {
        use Regressor as R;
        match self {
            R::UV | R::UR | R::VAbsV | R::RAbsR | R::VV | R::RR | R::UAbsU | R::Offset => {
                Plane::Horizontal
            }
            _ => Plane::Vertical,
        }
    }

    /// SI unit of the derivative of component `c` on this regressor.
    pub fn unit(self, c: ForceComponent) -> &'static str {
        let force = c.index() < 3;
        if self == Regressor::Offset {
            return if force { "N" } else { "N m" };
        }
        let rotation = matches!(
            self,
            Regressor::UR | Regressor::UQ | Regressor::RAbsR | Regressor::QAbsQ
        );
        let squared_rate = matches!(
            self,
            Regressor::RAbsR | Regressor::QAbsQ | Regressor::RR | Regressor::QQ
        );
        match (force, rotation || squared_rate, squared_rate) {
            (true, false, _) => "kg/m",
            (true, true, false) | (false, false, _) => "kg",
            (true, true, true) | (false, true, false) => "kg m",
            (false, true, true) => "kg m^2",
        }
    }
}
