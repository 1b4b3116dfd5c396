//! The coefficient columns of OpenFOAM's force-coefficient files, by name.

/// A coefficient column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coefficient {
    /// Drag, along `dragDir`.
    Drag,
    /// Side force, along `sideDir`.
    Side,
    /// Lift, along `liftDir`.
    Lift,
    /// Roll moment, about `rollAxis`.
    Roll,
    /// Pitch moment, about `pitchAxis` (`CmPitch`, or `Cm` in the older files).
    Pitch,
    /// Yaw moment, about `yawAxis`.
    Yaw,
}

impl Coefficient {
    /// All six, forces first.
    pub const ALL: [Coefficient; 6] = [
        Coefficient::Drag,
        Coefficient::Side,
        Coefficient::Lift,
        Coefficient::Roll,
        Coefficient::Pitch,
        Coefficient::Yaw,
    ];

    /// The coefficient a column name denotes (`Cd(f)` and the like are not totals: `None`).
    pub fn parse(name: &str) -> Option<Coefficient> {
        Some(match name {
            "Cd" => Coefficient::Drag,
            "Cs" => Coefficient::Side,
            "Cl" => Coefficient::Lift,
            "CmRoll" => Coefficient::Roll,
            "CmPitch" | "Cm" => Coefficient::Pitch,
            "CmYaw" => Coefficient::Yaw,
            _ => return None,
        })
    }

    /// The header entry of its direction.
    pub fn direction_key(self) -> &'static str {
        match self {
            Coefficient::Drag => "dragDir",
            Coefficient::Side => "sideDir",
            Coefficient::Lift => "liftDir",
            Coefficient::Roll => "rollAxis",
            Coefficient::Pitch => "pitchAxis",
            Coefficient::Yaw => "yawAxis",
        }
    }

    /// Whether it is a moment coefficient.
    pub fn is_moment(self) -> bool {
        matches!(
            self,
            Coefficient::Roll | Coefficient::Pitch | Coefficient::Yaw
        )
    }
}
