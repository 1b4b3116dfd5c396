//! The model a scenario runs: the robot, damping, lift, added mass, restoring and
//! autopilots, and the state derivative.

use crate::added_mass;
use crate::analytic::DragModel;
use crate::coefficients::rudder_index::IndexedFile;
use crate::coefficients::CoefficientFile;
use crate::dynamics::{self, Mat6};
use crate::frame::Vec3;
use crate::hydrostatics::{self, Buoyancy};
use crate::lift::Lift;
use crate::robot::{MassProperties, Robot};
use crate::rudder::CandidateRudder;
use crate::scenario::{Action, DampingChoice, RestoringChoice, Scenario};
use crate::table::{BuoyancyTable, GridAxis};

use super::inertia::InertiaCache;
use super::measured;
use super::types::{initial_state, Commands, Damping, Forces, Restoring, SimError};
use crate::autopilot::Autopilots;
use crate::coefficients::manoeuvring::Planes;
use crate::state::State;
use std::sync::Arc;

/// The unit vector in the body y-z plane along the lateral part of world-down `d_b` (body z
/// when the hull is level in roll and pitch is vertical).
fn lateral_unit(d_b: Vec3) -> Vec3 {
    let lat = (d_b[1] * d_b[1] + d_b[2] * d_b[2]).sqrt();
    if lat > 1e-12 {
        [0.0, d_b[1] / lat, d_b[2] / lat]
    } else {
        [0.0, 0.0, 1.0]
    }
}

/// Everything the derivative needs besides the state, built from a scenario
/// ([`Model::new`], [`Model::with_table`]) and read through its accessors: its parts depend
/// on each other (what the manoeuvring derivatives replace is resolved from the damping and
/// the added mass), so they are not replaced one by one; [`Model::with_lift`] and
/// [`Model::with_candidate_rudder`] are the changes a model allows.
pub struct Model {
    /// Robot parameters.
    pub(crate) robot: Robot,
    /// Damping. Build a new model rather than replace it: what its manoeuvring derivatives
    /// replace is resolved from it (and `added_mass`) in [`Model::with_table`].
    pub(crate) damping: Damping,
    /// Body lift and the rudder at its effective angle (with either damping).
    pub(crate) lift: Lift,
    /// Added mass `M_A`.
    pub(crate) added_mass: Mat6,
    /// Restoring.
    pub(crate) restoring: Restoring,
    /// The autopilots (engaged by `heading`, `depth` and `pitch` events).
    pub(crate) autopilot: Autopilots,
    /// What the coefficient file's measured manoeuvring derivatives replace, resolved from
    /// `damping` and `added_mass` when the model is built.
    measured: measured::Measured,
    /// +1 when a positive rudder angle turns the bow to starboard (this crate's convention),
    /// -1 when the coefficient file's rudder sets turn it to port
    /// ([`CoefficientFile::rudder_sign`]): the zig-zag, the heading autopilot and the rudder
    /// lift take the side from it.
    pub(crate) rudder_sign: f64,
    /// A candidate rudder flown in place of the file's rudder sets
    /// ([`Model::with_candidate_rudder`]).
    candidate: Option<Box<CandidateRudder>>,
    /// +1 when a positive rudder angle pushes the rudder to port (`Y < 0`, this crate's
    /// lift convention), -1 when to starboard: the rudder lift takes its side from it. It is
    /// `rudder_sign` for a rudder aft of CO; a forward rudder turns the bow the other way for
    /// the same push.
    rudder_push_sign: f64,
}

/// How the scenario's buoyancy is evaluated: its table (which must span pitch -90 to 90
/// degrees), a table of the hull computed here, the quadrature at every step, or none.
fn restoring_of(s: &Scenario, table: Option<Arc<BuoyancyTable>>) -> Result<Restoring, SimError> {
    Ok(match (s.restoring, table) {
        (RestoringChoice::Table, Some(t)) => {
            let th = t.theta_deg;
            if th.start > -90.0 + 1e-9 || th.end() < 90.0 - 1e-9 {
                return Err(SimError::BuoyancyTable(format!(
                    "it spans pitch {} to {} deg: expected -90 to 90",
                    th.start,
                    th.end()
                )));
            }
            Restoring::Table(t)
        }
        (RestoringChoice::Table, None) => {
            if let Some(f) = &s.buoyancy_table {
                return Err(SimError::BuoyancyTable(format!(
                    "the scenario names {f}: load it and build the model with Model::with_table"
                )));
            }
            let rb = (s.robot.hull.bounding_radius() * 1000.0).ceil() / 1000.0;
            Restoring::Table(Arc::new(BuoyancyTable::compute(
                &s.robot.hull,
                GridAxis::new(-rb, rb, 0.001),
                GridAxis::new(-90.0, 90.0, 1.0),
            )))
        }
        (RestoringChoice::Quadrature, _) => Restoring::Quadrature,
        (RestoringChoice::None, _) => Restoring::None,
    })
}

impl Model {
    /// Build the model of a scenario; `coefficients` is the loaded file when the scenario
    /// uses CFD damping. A scenario that names a `buoyancy_table` needs [`Model::with_table`].
    pub fn new(s: &Scenario, coefficients: Option<CoefficientFile>) -> Result<Self, SimError> {
        Self::with_table(s, coefficients, None)
    }

    /// Build the model with a loaded buoyancy table (the scenario's `buoyancy_table`) for
    /// `restoring = "table"`; without one the table is made from the robot's hull. The table
    /// must span pitch -90 to 90 degrees: the simulator looks up every attitude. It is shared,
    /// not copied: the models of a Monte Carlo all use one.
    pub fn with_table(
        s: &Scenario,
        coefficients: Option<CoefficientFile>,
        table: Option<Arc<BuoyancyTable>>,
    ) -> Result<Self, SimError> {
        Self::build(s, coefficients, table, None)
    }

    /// The model of `s` flown with a candidate rudder ([`crate::rudder`]): the file's sets at
    /// rudder 0 plus the candidate's scaled normal force at its effective angle and the drag
    /// differences, the analytic rudder lift off, and the autopilot designed with it. The scenario's robot should carry the candidate's stop and rate
    /// (`rudder_limit_deg`, `rudder_rate_deg_s`): the actuators move with it. Needs CFD
    /// damping.
    pub fn with_candidate_rudder(
        s: &Scenario,
        coefficients: CoefficientFile,
        table: Option<Arc<BuoyancyTable>>,
        rudder: CandidateRudder,
    ) -> Result<Self, SimError> {
        if s.damping != DampingChoice::Cfd {
            return Err(SimError::Coefficients(
                "a candidate rudder scales the coefficient file's rudder model: it needs damping = \"cfd\"".into(),
            ));
        }
        if coefficients
            .manoeuvring
            .as_ref()
            .is_some_and(|m| m.replaces(crate::coefficients::manoeuvring::Plane::Horizontal))
        {
            return Err(SimError::Coefficients(
                "the file's measured horizontal-plane derivatives hold the present rudder's lift at drift, which a candidate rudder cannot be separated from yet: fly candidates with a file without them".into(),
            ));
        }
        Self::build(s, Some(coefficients), table, Some(rudder))
    }

    /// [`Model::with_table`] with an optional candidate rudder.
    fn build(
        s: &Scenario,
        coefficients: Option<CoefficientFile>,
        table: Option<Arc<BuoyancyTable>>,
        candidate: Option<CandidateRudder>,
    ) -> Result<Self, SimError> {
        let (damping, added_mass) = match s.damping {
            DampingChoice::Cfd => {
                let c = coefficients.ok_or_else(|| {
                    SimError::Coefficients(
                        "damping = \"cfd\" needs a coefficient file (coefficients = \"...\")"
                            .into(),
                    )
                })?;
                let am = c.added_mass.matrix;
                (Damping::Cfd(Box::new(IndexedFile::new(c))), am)
            }
            DampingChoice::Analytic => {
                let m = DragModel {
                    density: s.robot.density_kg_m3,
                    ..s.analytic.clone()
                };
                let am = added_mass::matrix(&s.robot.hull, s.robot.density_kg_m3, &s.added_mass)?;
                (Damping::Analytic(m), am)
            }
        };
        let restoring = restoring_of(s, table)?;
        let drag = DragModel {
            density: s.robot.density_kg_m3,
            ..s.analytic.clone()
        };
        let mut lift = Lift::new(&s.lift, &s.robot, &drag);
        if candidate.is_some() {
            // The candidate's force holds its lift at drift.
            lift.rudder = None;
        }
        let measured = measured::Measured::of(&damping, &added_mass);
        let file_sign = match &damping {
            Damping::Cfd(c) => c.rudder_sign().sign,
            Damping::Analytic(_) => 1.0,
        };
        let (rudder_sign, rudder_push_sign) = match &candidate {
            Some(c) => (c.turn_sign(), c.push_sign()),
            None => (file_sign, file_sign),
        };
        let model = Model {
            rudder_sign,
            rudder_push_sign,
            candidate: candidate.map(Box::new),
            robot: s.robot.clone(),
            damping,
            lift,
            added_mass,
            measured,
            restoring,
            autopilot: Autopilots {
                settings: s.autopilot.clone(),
                heading: Err("not designed yet".into()),
                depth: crate::autopilot::DepthGains::default(),
            },
        };
        model.with_autopilots(s)
    }

    /// The autopilots designed for `s` on the model as built.
    fn with_autopilots(mut self, s: &Scenario) -> Result<Self, SimError> {
        let model = &mut self;
        let y0 = initial_state(s);
        model.autopilot.depth = model.design_depth(&s.autopilot, &y0);
        model.autopilot.heading = model.design_heading(&s.autopilot, &y0);
        // Only a scenario that steers by heading needs a rudder that turns the robot.
        if let Err(why) = &model.autopilot.heading {
            if s.events
                .iter()
                .any(|e| matches!(e.action, Action::Heading { .. }))
            {
                return Err(SimError::Coefficients(format!("heading autopilot: {why}")));
            }
        }
        Ok(self)
    }

    /// The candidate rudder flown, if any.
    pub fn candidate_rudder(&self) -> Option<&CandidateRudder> {
        self.candidate.as_deref()
    }

    /// Buoyancy and its centre (body frame) with CO at depth `z0` and world-down `d_b`
    /// expressed in the body frame. The hull is axisymmetric, so only the elevation of its
    /// axis matters; the centre is rotated about x into the plane of `d_b`.
    pub fn buoyancy(&self, z0: f64, d_b: Vec3) -> Buoyancy {
        let elev = (-d_b[0]).clamp(-1.0, 1.0).asin();
        match &self.restoring {
            Restoring::Table(t) => t.lookup(z0, elev),
            Restoring::Quadrature => hydrostatics::submerged(&self.robot.hull, z0, elev),
            Restoring::None => Buoyancy::default(),
        }
    }

    /// Gravity and buoyancy about CO (body frame), the buoyancy (N) and its centre, with
    /// world-down `d_b` in body axes and `e = lateral_unit(d_b)`. The zero-roll centre
    /// `(x_B, z_B')` of the table or the quadrature is rotated into the plane of `d_b`.
    pub(super) fn restoring(
        &self,
        y: &State,
        mp: &MassProperties,
        d_b: Vec3,
        e: Vec3,
    ) -> ([f64; 6], f64, Vec3) {
        if matches!(self.restoring, Restoring::None) {
            return ([0.0; 6], 0.0, [0.0; 3]);
        }
        let r = &self.robot;
        let g = r.gravity_m_s2;
        let b = self.buoyancy(y.depth_m(), d_b);
        let cob = [b.xb, b.zb * e[1], b.zb * e[2]];
        let buoy_n = r.density_kg_m3 * g * b.volume;
        let fg = d_b.map(|v| v * mp.mass * g);
        let fb = d_b.map(|v| -v * buoy_n);
        let wg = dynamics::wrench(fg, mp.cog);
        let wb = dynamics::wrench(fb, cob);
        (std::array::from_fn(|i| wg[i] + wb[i]), buoy_n, cob)
    }

    /// Damping about CO (body frame): the coefficient file's, or the analytic model's
    /// translational terms plus its strip-theory rotational terms; and the lift: the file's
    /// manoeuvring derivatives in the planes they hold ([`Model::measured_planes_at`]), the
    /// analytic lift in the others.
    pub(super) fn damping(&self, y: &State) -> Result<[f64; 6], SimError> {
        let nu = y.velocity;
        let measured = self.measured_planes_at(&nu);
        // The rudder stops at its limit: an integrator's stage a rounding error beyond it
        // (10.000003 degrees was seen) is the stop, and stays inside the measured range.
        let limit = self.robot.rudder_limit_deg.to_radians();
        let delta = y.rudder_rad.clamp(-limit, limit);
        // The lift model's rudder is in this crate's sign: the file's angle turned into it.
        let lift = self
            .lift
            .force_in(nu, self.rudder_push_sign * delta, measured.complement());
        let base = match &self.damping {
            Damping::Cfd(f) => {
                // A candidate rudder: the sets at rudder 0 and its own increment.
                let set_delta = if self.candidate.is_some() { 0.0 } else { delta };
                let mut t = f
                    .damping(nu, set_delta)
                    .map_err(|e| SimError::Coefficients(e.to_string()))?;
                if let Some(c) = &self.candidate {
                    let r = c.force(nu, delta);
                    for i in 0..6 {
                        t[i] += r[i];
                    }
                }
                if let Some(m) = &f.manoeuvring {
                    let d = m.force(nu, measured);
                    for i in 0..6 {
                        t[i] += d[i];
                    }
                }
                t
            }
            Damping::Analytic(m) => {
                let t = m.force(delta, [nu[0], nu[1], nu[2]]);
                let rd = m.rotational_damping();
                std::array::from_fn(|i| {
                    if i < 3 {
                        t[i]
                    } else {
                        let w = nu[i];
                        t[i] + rd.linear[i - 3] * w + rd.quadratic[i - 3] * w * w.abs()
                    }
                })
            }
        };
        Ok(std::array::from_fn(|i| base[i] + lift[i]))
    }

    /// Add the floor's penalty contact (body frame about CO) to `control`: at the lowest rim
    /// point of nine hull stations (along `e = lateral_unit(d_b)`), a spring and a damper
    /// push up wherever the point is below the floor.
    pub(super) fn add_floor_contact(
        &self,
        y: &State,
        rot: &dynamics::Mat3,
        e: Vec3,
        control: &mut [f64; 6],
    ) {
        let r = &self.robot;
        let nu = y.velocity;
        let [k, cd] = r.floor_contact;
        let (xa, xf) = r.hull.extent();
        for s in 0..=8 {
            let x = xa + (xf - xa) * s as f64 / 8.0;
            let rad = r.hull.radius(x);
            let pb = [x, rad * e[1], rad * e[2]];
            let pw = dynamics::mul(rot, pb);
            let pen = y.depth_m() + pw[2] - r.floor_depth_m;
            if pen > 0.0 {
                // Velocity of the point in the world frame, vertical component.
                let vb = {
                    let w = [nu[3], nu[4], nu[5]];
                    let wx = crate::frame::cross(w, pb);
                    [nu[0] + wx[0], nu[1] + wx[1], nu[2] + wx[2]]
                };
                let vz = dynamics::mul(rot, vb)[2];
                let fz = (k * pen + cd * vz).max(0.0);
                let fb = dynamics::transpose_mul(rot, [0.0, 0.0, -fz]);
                let w = dynamics::wrench(fb, pb);
                for i in 0..6 {
                    control[i] += w[i];
                }
            }
        }
    }

    /// The force terms at state `y` with actuator commands `c`.
    pub fn forces(&self, y: &State, c: &Commands) -> Result<Forces, SimError> {
        let rot = dynamics::rotation(&y.attitude);
        let mp = self.robot.mass_properties(y.ballast_kg, y.battery_x_m);
        self.forces_at(y, c, &rot, &mp)
    }

    /// [`Model::forces`] with the attitude's rotation matrix and the mass properties given.
    fn forces_at(
        &self,
        y: &State,
        c: &Commands,
        rot: &dynamics::Mat3,
        mp: &MassProperties,
    ) -> Result<Forces, SimError> {
        let r = &self.robot;
        let d_b = dynamics::transpose_mul(rot, [0.0, 0.0, 1.0]);
        // The body y-z direction of world-down, for the centre of buoyancy and the floor.
        let e = lateral_unit(d_b);
        let (restoring, buoyancy_n, cob) = self.restoring(y, mp, d_b, e);
        let mut control = dynamics::wrench([c.thrust_n, 0.0, 0.0], r.thruster_position_m);
        self.add_floor_contact(y, rot, e, &mut control);
        Ok(Forces {
            damping: self.damping(y)?,
            restoring,
            control,
            buoyancy_n,
            cob,
            mass: mp.mass,
        })
    }

    /// The state derivative at time `t` (s; used in errors), as a [`State`] of rates.
    pub fn derivative(&self, t: f64, y: &State, c: &Commands) -> Result<State, SimError> {
        self.derivative_in(t, y, c, &mut InertiaCache::default())
    }

    /// [`Model::derivative`] solving with the run's `inertia` cache (the inertia matrix is
    /// factored again only when it changes; the same bits either way).
    pub(super) fn derivative_in(
        &self,
        t: f64,
        y: &State,
        c: &Commands,
        inertia: &mut InertiaCache,
    ) -> Result<State, SimError> {
        let r = &self.robot;
        let q = y.attitude;
        let rot = dynamics::rotation(&q);
        let nu = y.velocity;
        let mp = r.mass_properties(y.ballast_kg, y.battery_x_m);
        let f = self.forces_at(y, c, &rot, &mp)?;
        let m_rb = dynamics::rigid_body_mass(mp.mass, mp.cog, mp.inertia);
        let cr = dynamics::coriolis_force(&m_rb, &nu);
        let ca = self.added_mass_coriolis(&nu);
        let mut m = m_rb;
        for i in 0..6 {
            for j in 0..6 {
                m[i][j] += self.added_mass[i][j];
            }
        }
        let rhs: [f64; 6] =
            std::array::from_fn(|i| f.damping[i] + f.restoring[i] + f.control[i] - cr[i] - ca[i]);
        let nu_dot = inertia.solve(&m, &rhs).ok_or(SimError::Singular(t))?;
        let p_dot = dynamics::mul(&rot, [nu[0], nu[1], nu[2]]);
        let q_dot = dynamics::quaternion_rate(&q, [nu[3], nu[4], nu[5]], r.quaternion_gain);
        let rates = self.actuator_rates(y, c);
        Ok(State {
            position_m: p_dot,
            attitude: q_dot,
            velocity: nu_dot,
            ballast_kg: rates.pump_kg_s,
            battery_x_m: rates.battery_m_s,
            rudder_rad: rates.rudder_rad_s,
            heading_error_integral: rates.heading_error,
        })
    }
}

impl Model {
    /// The planes whose analytic lift the coefficient file's measured manoeuvring derivatives
    /// replace (none with analytic damping or without such a section).
    pub fn measured_planes(&self) -> Planes {
        self.measured.planes
    }

    /// The planes whose measured derivatives hold at body velocity `nu`: those of
    /// [`Model::measured_planes`] when running ahead (`u > 0`, as the combined runs were
    /// made); astern the analytic lift, whose trailing end is then the bow, and all of C_A
    /// hold. Both vanish with `u`, so the switch at `u = 0` is continuous.
    pub fn measured_planes_at(&self, nu: &[f64; 6]) -> Planes {
        if nu[0] > 0.0 {
            self.measured.planes
        } else {
            Planes::NONE
        }
    }

    /// The added-mass Coriolis and centripetal force `C_A(nu) nu` (N, N m, about CO) the
    /// dynamics subtract: all of it, less the part bilinear in u and a plane's velocities for
    /// every plane whose measured derivatives already hold it (the Munk moment of a measured
    /// `N_uv`; `includes_added_mass_coupling` of the file).
    pub fn added_mass_coriolis(&self, nu: &[f64; 6]) -> [f64; 6] {
        let mut ca = dynamics::coriolis_force(&self.added_mass, nu);
        self.measured
            .remove_from(&mut ca, nu, self.measured_planes_at(nu));
        ca
    }
}
