//! The event loop: actuators move at constant rates between events and stop exactly where
//! they end, the integration runs from breakpoint to breakpoint (outputs, events, actuator
//! ends), and a row is recorded at every output time.

use super::inertia::InertiaCache;
use super::model::Model;
use super::types::{initial_state, Commands, Row, SimError, Trajectory};
use crate::dynamics;
use crate::integrate::{self, Tolerances};
use crate::robot::Robot;
use crate::scenario::{Action, Event, IntegratorChoice, Scenario};
use crate::state::{State, NSTATE};

/// Pending ends of actuator motions: (time s, exact end value).
#[derive(Debug, Clone, Copy, Default)]
struct Stops {
    pump: Option<(f64, f64)>,
    battery: Option<(f64, f64)>,
    rudder: Option<(f64, f64)>,
}

/// The rate toward `to` from `from` at `rate`, and when and where it stops.
fn schedule(t: f64, from: f64, to: f64, rate: f64) -> (f64, Option<(f64, f64)>) {
    if (to - from).abs() < 1e-15 || rate <= 0.0 {
        return (0.0, None);
    }
    let dir = (to - from).signum();
    (dir * rate, Some((t + (to - from).abs() / rate, to)))
}

/// A zig-zag in progress: the rudder angle (rad, signed: the side it pushes now), the
/// heading change that reverses it (rad) and the heading at its start (rad).
#[derive(Debug, Clone, Copy)]
struct Zigzag {
    rudder: f64,
    switch: f64,
    start_heading: f64,
}

/// The actuators between events: the commands, the pending ends of their motions and a
/// zig-zag in progress.
#[derive(Debug, Clone, Copy)]
struct Actuators {
    cmd: Commands,
    stops: Stops,
    zigzag: Option<Zigzag>,
}

impl Actuators {
    /// Put every actuator whose motion ends at `t` exactly at its end, and stop it.
    fn finish_due(&mut self, t: f64, y: &mut State) {
        let now = |p: &(f64, f64)| (p.0 - t).abs() <= 1e-9;
        if let Some((_, v)) = self.stops.pump.filter(now) {
            y.ballast_kg = v;
            self.cmd.pump_kg_s = 0.0;
            self.stops.pump = None;
        }
        if let Some((_, v)) = self.stops.battery.filter(now) {
            y.battery_x_m = v;
            self.cmd.battery_m_s = 0.0;
            self.stops.battery = None;
        }
        if let Some((_, v)) = self.stops.rudder.filter(now) {
            y.rudder_rad = v;
            self.cmd.rudder_rad_s = 0.0;
            self.stops.rudder = None;
        }
    }

    /// What event `e` at time `t` does to the commands.
    fn apply(&mut self, e: &Event, t: f64, y: &State, r: &Robot) {
        let (cmd, stops) = (&mut self.cmd, &mut self.stops);
        // A manual command hands its actuator back from its autopilot.
        if matches!(
            e.action,
            Action::Rudder { .. } | Action::Heading { .. } | Action::Zigzag { .. }
        ) {
            self.zigzag = None;
        }
        match e.action {
            Action::Rudder { .. } | Action::Zigzag { .. } => cmd.heading_rad = None,
            Action::WaterIn | Action::WaterOut => cmd.depth_m = None,
            Action::ActuatorIn | Action::ActuatorOut => cmd.pitch_rad = None,
            Action::Hold => {
                cmd.depth_m = None;
                cmd.pitch_rad = None;
            }
            _ => {}
        }
        match e.action {
            Action::WaterIn | Action::WaterOut => {
                let to = if e.action == Action::WaterIn {
                    r.ballast_capacity_kg()
                } else {
                    0.0
                };
                let (rate, st) = schedule(t, y.ballast_kg, to, r.pump_rate_kg_s());
                cmd.pump_kg_s = rate;
                stops.pump = st;
            }
            Action::ActuatorOut | Action::ActuatorIn => {
                let to = r.battery_x_range_m[usize::from(e.action == Action::ActuatorOut)];
                let (rate, st) = schedule(t, y.battery_x_m, to, r.battery_speed_m_s);
                cmd.battery_m_s = rate;
                stops.battery = st;
            }
            Action::Hold => {
                cmd.pump_kg_s = 0.0;
                cmd.battery_m_s = 0.0;
                stops.pump = None;
                stops.battery = None;
            }
            Action::Rudder { angle_rad: to } => {
                let (rate, st) = schedule(t, y.rudder_rad, to, r.rudder_rate_deg_s.to_radians());
                cmd.rudder_rad_s = rate;
                stops.rudder = st;
            }
            Action::Thrust { thrust_n } => cmd.thrust_n = thrust_n.unwrap_or(r.thrust_n),
            // The autopilots drive their actuator's rate; no scheduled end.
            Action::Heading { heading_rad } => {
                cmd.heading_rad = Some(heading_rad);
                cmd.rudder_rad_s = 0.0;
                stops.rudder = None;
            }
            Action::Depth { depth_m } => {
                cmd.depth_m = Some(depth_m);
                cmd.pump_kg_s = 0.0;
                stops.pump = None;
            }
            Action::Pitch { pitch_rad } => {
                cmd.pitch_rad = Some(pitch_rad);
                cmd.battery_m_s = 0.0;
                stops.battery = None;
            }
            Action::Zigzag {
                rudder_rad,
                switch_rad,
            } => {
                let z = Zigzag {
                    rudder: rudder_rad,
                    switch: switch_rad,
                    start_heading: dynamics::euler(&dynamics::rotation(&y.attitude))[2],
                };
                self.steer(t, y, r, z);
            }
        }
    }

    /// Put the rudder on its way to the zig-zag's side and keep the zig-zag.
    fn steer(&mut self, t: f64, y: &State, r: &Robot, z: Zigzag) {
        let (rate, st) = schedule(t, y.rudder_rad, z.rudder, r.rudder_rate_deg_s.to_radians());
        self.cmd.rudder_rad_s = rate;
        self.stops.rudder = st;
        self.zigzag = Some(z);
    }

    /// Reverse the zig-zag's rudder once the heading has turned its switch angle to the side
    /// the rudder pushes: `rudder_sign` +1 when a positive rudder turns the bow to starboard
    /// (heading increasing), -1 when the coefficient file's rudder turns it to port.
    fn check_zigzag(&mut self, t: f64, y: &State, r: &Robot, rudder_sign: f64) {
        let Some(z) = self.zigzag else { return };
        let psi = dynamics::euler(&dynamics::rotation(&y.attitude))[2];
        let turned = crate::autopilot::angle_error(psi, z.start_heading);
        if turned * z.rudder.signum() * rudder_sign >= z.switch {
            self.steer(
                t,
                y,
                r,
                Zigzag {
                    rudder: -z.rudder,
                    ..z
                },
            );
        }
    }

    /// How long the heading can be left unwatched in a zig-zag (s): half the time the
    /// heading rate would take to turn the rest of the switch angle, between `fine` (the
    /// scenario's watch step, near the switch) and `coarse` (the largest step).
    fn zigzag_watch(&self, y: &State, rudder_sign: f64, fine: f64, coarse: f64) -> f64 {
        let Some(z) = self.zigzag else {
            return coarse;
        };
        let [phi, theta, psi] = dynamics::euler(&dynamics::rotation(&y.attitude));
        let turned = crate::autopilot::angle_error(psi, z.start_heading);
        let remaining = z.switch - turned * z.rudder.signum() * rudder_sign;
        let (q, r) = (y.velocity[4], y.velocity[5]);
        let rate = ((q * phi.sin() + r * phi.cos()) / theta.cos().max(1e-6)).abs();
        if remaining <= 0.0 || !remaining.is_finite() {
            return fine;
        }
        (0.5 * remaining / rate.max(1e-12)).clamp(fine, coarse.max(fine))
    }

    /// The earliest pending actuator end, s.
    fn next_stop(&self) -> Option<f64> {
        [self.stops.pump, self.stops.battery, self.stops.rudder]
            .into_iter()
            .flatten()
            .map(|st| st.0)
            .reduce(f64::min)
    }
}

/// Integrate from `t` to `next` with the commands `cmd`: the state there and the steps
/// taken. `h_dp` carries the adaptive integrator's step from one interval to the next, and
/// `inertia` the factored inertia matrix.
fn integrate_interval(
    s: &Scenario,
    model: &Model,
    cmd: Commands,
    (t, next): (f64, f64),
    y: &State,
    (h_dp, inertia): (&mut f64, &mut InertiaCache),
    budget: usize,
) -> Result<(State, usize), SimError> {
    let mut failure: Option<SimError> = None;
    let mut f = |tt: f64, yy: &[f64; NSTATE]| -> [f64; NSTATE] {
        match model.derivative_in(tt, &State::from_array(yy), &cmd, inertia) {
            Ok(d) => d.to_array(),
            Err(e) => {
                failure.get_or_insert(e);
                [0.0; NSTATE]
            }
        }
    };
    let y0 = y.to_array();
    let (y1, steps) = match s.integrator {
        IntegratorChoice::Rk4 => {
            let n = ((next - t) / s.step_s).ceil().max(1.0) as usize;
            (integrate::rk4(&mut f, t, next, y0, s.step_s), n)
        }
        IntegratorChoice::Dp45 => {
            let tol = Tolerances {
                rtol: s.tolerance[0],
                atol: s.tolerance[1],
                h_max: s.max_step_s,
                h_min: 1e-9,
                max_steps: budget,
            };
            integrate::dp45(&mut f, t, next, y0, h_dp, &tol)?
        }
    };
    if let Some(e) = failure {
        return Err(e);
    }
    let y1 = State::from_array(&y1);
    if !y1.is_finite() {
        return Err(SimError::NotFinite(next));
    }
    Ok((y1, steps))
}

/// A run's budget error with the steps of its earlier intervals counted in.
fn with_steps_before(e: SimError, before: usize) -> SimError {
    match e {
        SimError::Step(integrate::StepFailure::Budget { t, steps }) => {
            SimError::Step(integrate::StepFailure::Budget {
                t,
                steps: before + steps,
            })
        }
        e => e,
    }
}

/// Run a scenario on a model.
pub fn run(s: &Scenario, model: &Model) -> Result<Trajectory, SimError> {
    let mut y = initial_state(s);
    let mut act = Actuators {
        cmd: Commands {
            thrust_n: s.initial.thrust_n,
            ..Commands::default()
        },
        stops: Stops::default(),
        zigzag: None,
    };
    let mut events = s.events.clone();
    events.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    let n_out = (s.duration_s * s.output_rate_hz).round() as usize;
    let out_t = |k: usize| k as f64 / s.output_rate_hz;
    let mut rows = Vec::with_capacity(n_out + 1);
    let (mut ev, mut k_out, mut t, mut steps) = (0, 0, 0.0, 0);
    let mut h_dp = s.max_step_s.min(0.01);
    let mut inertia = InertiaCache::default();
    loop {
        // Actuator ends, a zig-zag's reversal and events due now.
        act.finish_due(t, &mut y);
        act.check_zigzag(t, &y, &s.robot, model.rudder_sign);
        while ev < events.len() && events[ev].t_s <= t + 1e-9 {
            act.apply(&events[ev], t, &y, &s.robot);
            ev += 1;
        }
        if k_out <= n_out && (out_t(k_out) - t).abs() <= 1e-9 {
            rows.push(Row {
                t,
                state: y,
                euler: dynamics::euler(&dynamics::rotation(&y.attitude)),
                thrust_n: act.cmd.thrust_n,
                forces: model.forces(&y, &act.cmd)?,
            });
            k_out += 1;
        }
        if k_out > n_out {
            break;
        }
        // The next breakpoint: an output, an event or an actuator's end.
        let mut next = out_t(k_out);
        if ev < events.len() {
            next = next.min(events[ev].t_s);
        }
        if let Some(stop) = act.next_stop() {
            next = next.min(stop);
        }
        // A zig-zag watches the heading at every integration step.
        if act.zigzag.is_some() {
            // Fixed steps watch at every step; the adaptive integrator watches as often as the
            // heading's approach to the switch needs, at `step_s` near it.
            let fine = s.step_s.min(s.max_step_s);
            let watch = match s.integrator {
                IntegratorChoice::Dp45 => {
                    act.zigzag_watch(&y, model.rudder_sign, fine, s.max_step_s)
                }
                _ => fine,
            };
            next = next.min(t + watch);
        }
        // What is left of the run's step budget (Dormand-Prince only).
        let budget = (s.max_steps as usize).saturating_sub(steps);
        let (y1, n) = integrate_interval(
            s,
            model,
            act.cmd,
            (t, next),
            &y,
            (&mut h_dp, &mut inertia),
            budget,
        )
        .map_err(|e| with_steps_before(e, steps))?;
        y = y1;
        steps += n;
        t = next;
    }
    Ok(Trajectory { rows, steps })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_singular_mass_matrix_is_an_error_not_a_panic() {
        // Added mass that cancels the rigid-body mass makes M = M_RB + M_A zero: singular at
        // the first derivative, t = 0.
        let mut s =
            Scenario::from_toml("name = \"t\"\nduration_s = 60.0\ndamping = \"analytic\"\n")
                .unwrap();
        s.restoring = crate::scenario::RestoringChoice::None;
        let mut m = Model::new(&s, None).unwrap();
        let y = initial_state(&s);
        let mp = s.robot.mass_properties(y.ballast_kg, y.battery_x_m);
        let m_rb = dynamics::rigid_body_mass(mp.mass, mp.cog, mp.inertia);
        m.added_mass = std::array::from_fn(|i| std::array::from_fn(|j| -m_rb[i][j]));
        match run(&s, &m) {
            Err(SimError::Singular(t)) => assert_eq!(t, 0.0),
            other => panic!(
                "expected a singular mass matrix, got {:?}",
                other.map(|t| t.steps)
            ),
        }
    }
}
