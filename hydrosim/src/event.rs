//! A scenario's timed events: what each does, with its value in the code's units (radians, N,
//! m), and how a scenario file writes it (`[[event]]` tables with `t_s`, `action`, `value`
//! and, for a zig-zag, `switch_deg`), checked when it is read.

use serde::{Deserialize, Serialize};

/// The largest thrust an event may command, N.
pub const MAX_THRUST_N: f64 = 10_000.0;

/// The deepest a scenario may start or a depth hold may aim, m: the deepest ocean.
pub const MAX_DEPTH_M: f64 = 11_000.0;

/// The largest heading a heading event may command, degrees either way: one full turn.
pub const MAX_HEADING_DEG: f64 = 360.0;

/// What an event does, with its value in the code's units (radians, N, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// Move the battery forward to its extended end (nose down).
    ActuatorOut,
    /// Move the battery back to its retracted end.
    ActuatorIn,
    /// Pump water in until the tank is full.
    WaterIn,
    /// Pump water out until the tank is empty.
    WaterOut,
    /// Stop the pump and the actuator where they are.
    Hold,
    /// Command the rudder angle (reached at the rate limit), rad.
    Rudder {
        /// Rudder angle, rad (the report's sign).
        angle_rad: f64,
    },
    /// Set the thrust.
    Thrust {
        /// Thrust, N (`None`: the robot's default thrust).
        thrust_n: Option<f64>,
    },
    /// Engage the heading autopilot; a `rudder` event hands the rudder back.
    Heading {
        /// Heading, rad (0 north, pi/2 east).
        heading_rad: f64,
    },
    /// Engage the depth hold on the pump; a `water_in`, `water_out` or `hold` event hands
    /// the pump back.
    Depth {
        /// Depth of CO, m (positive down).
        depth_m: f64,
    },
    /// Engage the pitch hold on the battery; an `actuator_in`, `actuator_out` or `hold`
    /// event hands the battery back.
    Pitch {
        /// Pitch, rad (nose up positive).
        pitch_rad: f64,
    },
    /// Start a zig-zag (ITTC 7.5-04-02-01): the rudder at `rudder_rad` (positive: bow to
    /// starboard first), reversed each time the heading has turned `switch_rad` from the
    /// heading at the start, to the side the rudder pushes; a `rudder` or `heading` event
    /// ends it.
    Zigzag {
        /// Rudder angle of the first leg, rad.
        rudder_rad: f64,
        /// Heading change that reverses the rudder, rad.
        switch_rad: f64,
    },
}

/// An action's name in a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActionName {
    /// [`Action::ActuatorOut`].
    ActuatorOut,
    /// [`Action::ActuatorIn`].
    ActuatorIn,
    /// [`Action::WaterIn`].
    WaterIn,
    /// [`Action::WaterOut`].
    WaterOut,
    /// [`Action::Hold`].
    Hold,
    /// [`Action::Rudder`]: `value` degrees.
    Rudder,
    /// [`Action::Thrust`]: `value` N (the robot's default thrust when absent).
    Thrust,
    /// [`Action::Heading`]: `value` degrees, 0 north, 90 east.
    Heading,
    /// [`Action::Depth`]: `value` m of CO, positive down.
    Depth,
    /// [`Action::Pitch`]: `value` degrees, nose up positive, within +-90.
    Pitch,
    /// [`Action::Zigzag`]: rudder `value` degrees (not 0), `switch_deg` in (0, 180) (default
    /// `|value|`).
    Zigzag,
}

/// A timed event as a scenario file writes it: `t_s`, `action`, `value` (degrees for
/// `rudder`, `heading`, `pitch` and `zigzag`, N for `thrust`, m for `depth`) and, for a
/// zig-zag, `switch_deg`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventRecord {
    /// Time, s.
    pub t_s: f64,
    /// What happens.
    pub action: ActionName,
    /// The action's value in the file's units.
    pub value: Option<f64>,
    /// For `zigzag`: the heading change that reverses the rudder, degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub switch_deg: Option<f64>,
}

/// A timed event: the action with its value, checked when the scenario is read (a missing,
/// non-finite or out-of-range value is refused with the file's line).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "EventRecord", into = "EventRecord")]
pub struct Event {
    /// Time, s.
    pub t_s: f64,
    /// What happens.
    pub action: Action,
}

impl TryFrom<EventRecord> for Event {
    type Error = String;

    fn try_from(r: EventRecord) -> Result<Self, String> {
        let at = format!("{:?} event at t_s = {}", r.action, r.t_s);
        if !r.t_s.is_finite() {
            return Err(format!("{at}: t_s must be a finite time in s"));
        }
        if let Some(v) = r.value.filter(|v| !v.is_finite()) {
            return Err(format!("{at}: value must be finite, found {v:?}"));
        }
        let need = |what: &str| {
            r.value
                .ok_or_else(|| format!("{at} needs a value in {what}"))
        };
        let action = match r.action {
            ActionName::ActuatorOut => Action::ActuatorOut,
            ActionName::ActuatorIn => Action::ActuatorIn,
            ActionName::WaterIn => Action::WaterIn,
            ActionName::WaterOut => Action::WaterOut,
            ActionName::Hold => Action::Hold,
            ActionName::Rudder => Action::Rudder {
                angle_rad: need("degrees")?.to_radians(),
            },
            ActionName::Thrust => match r.value {
                Some(t) if t.abs() > MAX_THRUST_N => {
                    return Err(format!(
                        "{at} needs a thrust within +-{MAX_THRUST_N} N (a thruster of a robot this size gives tens of newtons), found {t:?}"
                    ))
                }
                v => Action::Thrust { thrust_n: v },
            },
            ActionName::Heading => match need("degrees")? {
                h if h.abs() <= MAX_HEADING_DEG => Action::Heading {
                    heading_rad: h.to_radians(),
                },
                h => {
                    return Err(format!(
                        "{at} needs a heading within +-{MAX_HEADING_DEG} degrees (0 north, 90 east), found {h:?}"
                    ))
                }
            },
            ActionName::Depth => match need("m")? {
                d if (0.0..=MAX_DEPTH_M).contains(&d) => Action::Depth { depth_m: d },
                d => {
                    return Err(format!(
                        "{at} needs a depth value from 0 to {MAX_DEPTH_M} m (the deepest ocean), found {d:?}"
                    ))
                }
            },
            ActionName::Pitch => match need("degrees")? {
                p if p.abs() < 90.0 => Action::Pitch {
                    pitch_rad: p.to_radians(),
                },
                p => return Err(format!("{at} needs a value within +-90 degrees, found {p:?}")),
            },
            ActionName::Zigzag => {
                let v = need("degrees")?;
                let switch = r.switch_deg.unwrap_or(v.to_radians().to_degrees().abs());
                if v == 0.0 || !(switch > 0.0 && switch < 180.0) {
                    return Err(format!(
                        "{at} needs a rudder value (not 0) and a switch_deg in (0, 180)"
                    ));
                }
                Action::Zigzag {
                    rudder_rad: v.to_radians(),
                    switch_rad: switch.to_radians(),
                }
            }
        };
        Ok(Event { t_s: r.t_s, action })
    }
}

impl From<Event> for EventRecord {
    fn from(e: Event) -> Self {
        let (action, value, switch_deg) = match e.action {
            Action::ActuatorOut => (ActionName::ActuatorOut, None, None),
            Action::ActuatorIn => (ActionName::ActuatorIn, None, None),
            Action::WaterIn => (ActionName::WaterIn, None, None),
            Action::WaterOut => (ActionName::WaterOut, None, None),
            Action::Hold => (ActionName::Hold, None, None),
            Action::Rudder { angle_rad } => {
                (ActionName::Rudder, Some(angle_rad.to_degrees()), None)
            }
            Action::Thrust { thrust_n } => (ActionName::Thrust, thrust_n, None),
            Action::Heading { heading_rad } => {
                (ActionName::Heading, Some(heading_rad.to_degrees()), None)
            }
            Action::Depth { depth_m } => (ActionName::Depth, Some(depth_m), None),
            Action::Pitch { pitch_rad } => (ActionName::Pitch, Some(pitch_rad.to_degrees()), None),
            Action::Zigzag {
                rudder_rad,
                switch_rad,
            } => (
                ActionName::Zigzag,
                Some(rudder_rad.to_degrees()),
                Some(switch_rad.to_degrees()),
            ),
        };
        EventRecord {
            t_s: e.t_s,
            action,
            value,
            switch_deg,
        }
    }
}
