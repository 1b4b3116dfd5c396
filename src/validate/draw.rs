//! The uncertain inputs of a simulation and one Monte Carlo draw of them.
//!
//! Every input is a scalar `xi_k` of known distribution acting along one direction:
//! - **fitted** (from the data): each set's series `[L, Q]` along the two columns of the
//!   Cholesky factor of its covariance (the file's standard errors, already inflated where the
//!   series is inconsistent and widened by the outlier ambiguity), `xi ~ N(0, 1)`; a set
//!   borrowed from the other direction moves with its source. Each manoeuvring derivative
//!   fit along the columns of its covariance's factor. The derivatives were fitted against the
//!   sets, so they are slightly correlated with them; that correlation is left out and said so
//!   on the page;
//! - **numerical**: the panel method's added mass `M + xi (M - M_coarse)`, `xi ~ U(-1, 1)`
//!   (the file's error estimate is `|M - M_coarse|`, a bound rather than a standard deviation);
//! - **model form** (no data): the body lift between Jorgensen's (blunt base) and Hoerner's
//!   (faired body) models, share of Hoerner's `(1 + xi) / 2`; the rudder's lifting-line slope
//!   times `1 + 0.2 xi` (the lifting line's own error at this aspect ratio, Prestero 2001, and
//!   the hull's shadow on the rudder); the analytic rotational damping times `1 + 0.25 xi`
//!   (cross-flow drag coefficients of a cylinder in the literature span about +-25 %,
//!   Hoerner 1965, ch. 3), `xi ~ U(-1, 1)`.
//!
//! A draw is the nominal file with every `xi` applied; `xi = 0` is the nominal file and the
//! scenario's own model (Jorgensen's or Hoerner's lift as the hull's shape selects).

use crate::random::Rng;
use hydrosim::coefficients::manoeuvring::Plane;
use hydrosim::coefficients::{CoefficientFile, SetSource};
use hydrosim::frame::ForceComponent;
use hydrosim::lift::{BodyLift, Lift, LiftSettings};
use hydrosim::numerics::Cholesky;
use hydrosim::robot::Robot;

/// Where an input's uncertainty comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Source {
    /// Fitted from the CFD runs (statistics).
    Fitted,
    /// The added mass's discretisation error.
    Numerical,
    /// A model with no data behind it.
    ModelForm,
}

impl Source {
    /// All sources, in the page's order.
    pub const ALL: [Source; 3] = [Source::Fitted, Source::Numerical, Source::ModelForm];

    /// A name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Source::Fitted => "fitted coefficients",
            Source::Numerical => "added mass (panel error)",
            Source::ModelForm => "model form",
        }
    }
}

/// What an input moves: the coefficient it is reported under.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Coefficient {
    /// `[L, Q]` of one component of one set (index into the file's `sets`).
    Series {
        /// Index of the set in the file.
        set: usize,
        /// The component.
        component: ForceComponent,
    },
    /// The derivatives of one component's fit in one plane.
    Derivatives {
        /// The plane.
        plane: Plane,
        /// The component.
        component: ForceComponent,
    },
    /// The added-mass matrix.
    AddedMass,
    /// The share of Hoerner's against Jorgensen's body lift.
    BodyLift,
    /// The rudder's lift slope.
    RudderSlope,
    /// The analytic rotational damping.
    RotationalDamping,
}

impl Coefficient {
    /// Its source.
    pub fn source(self) -> Source {
        match self {
            Coefficient::Series { .. } | Coefficient::Derivatives { .. } => Source::Fitted,
            Coefficient::AddedMass => Source::Numerical,
            _ => Source::ModelForm,
        }
    }

    /// A name for tables, with the set's key read from `file`.
    pub fn label(self, file: &CoefficientFile) -> String {
        match self {
            Coefficient::Series { set, component } => {
                let s = &file.sets[set].set;
                format!(
                    "{component:?} of the set at rudder {} deg, {}{} (L, Q)",
                    s.rudder_deg,
                    s.axis.name(),
                    s.direction
                )
            }
            Coefficient::Derivatives { plane, component } => {
                format!("{component:?} derivatives, {} plane", plane.name())
            }
            Coefficient::AddedMass => "added mass (panel error)".into(),
            Coefficient::BodyLift => "body lift: Jorgensen to Hoerner".into(),
            Coefficient::RudderSlope => {
                format!("rudder lift slope +-{:.0} %", 100.0 * RUDDER_SLOPE_RANGE)
            }
            Coefficient::RotationalDamping => {
                format!(
                    "rotational damping +-{:.0} %",
                    100.0 * ROTATIONAL_DAMPING_RANGE
                )
            }
        }
    }
}

/// The distribution of an input's `xi`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Distribution {
    /// Standard normal.
    Normal,
    /// Uniform on (-1, 1).
    Uniform,
}

impl Distribution {
    /// Its variance.
    pub fn variance(self) -> f64 {
        match self {
            Distribution::Normal => 1.0,
            Distribution::Uniform => 1.0 / 3.0,
        }
    }

    fn sample(self, rng: &mut Rng) -> f64 {
        match self {
            Distribution::Normal => rng.normal(),
            Distribution::Uniform => 2.0 * rng.uniform() - 1.0,
        }
    }
}

/// How one input acts.
#[derive(Debug, Clone, PartialEq)]
enum Action {
    /// Add `xi * step` to `[L, Q]` of component `i` of the listed sets (the fitted set and
    /// the sets borrowed from it).
    Series {
        sets: Vec<usize>,
        component: usize,
        step: [f64; 2],
    },
    /// Add `xi * step` to the values of fit `fit` of plane `plane` (indices in the file).
    Derivatives {
        plane: usize,
        fit: usize,
        step: Vec<f64>,
    },
    /// Add `xi * step` to the added-mass matrix.
    AddedMass(Box<[[f64; 6]; 6]>),
    /// Set the body lift's Hoerner share.
    BodyLift,
    /// Scale the rudder's slope by `1 + 0.2 xi`.
    RudderSlope,
    /// Scale the rotational damping by `1 + 0.25 xi`.
    RotationalDamping,
}

/// One uncertain scalar input.
#[derive(Debug, Clone, PartialEq)]
pub struct Input {
    /// What it moves.
    pub coefficient: Coefficient,
    /// Its distribution.
    pub distribution: Distribution,
    action: Action,
}

impl Input {
    /// The change of `[L, Q]` per unit `xi` of a series input (one column of the Cholesky
    /// factor of its covariance, before [`Perturbation::scale`]); None for other inputs.
    pub fn series_step(&self) -> Option<[f64; 2]> {
        match &self.action {
            Action::Series { step, .. } => Some(*step),
            _ => None,
        }
    }
}

/// A draw: the inputs' `xi`, one per [`Perturbation::inputs`].
pub type Xi = Vec<f64>;

/// The simulation inputs of one draw.
#[derive(Debug, Clone)]
pub struct Draw {
    /// The coefficient file.
    pub coefficients: CoefficientFile,
    /// Share of Hoerner's body lift (None: the scenario's own choice).
    pub hoerner_share: Option<f64>,
    /// Factor on the rudder's lift slope.
    pub rudder_slope_factor: f64,
}

impl Draw {
    /// The lift of a scenario's model under this draw: the scenario's own `settings` when the
    /// share is None, else Jorgensen's and Hoerner's lifts blended by the share.
    pub fn lift(
        &self,
        settings: &LiftSettings,
        robot: &Robot,
        drag: &hydrosim::analytic::DragModel,
    ) -> Lift {
        let of = |b: BodyLift| {
            Lift::new(
                &LiftSettings {
                    body_lift: b,
                    ..settings.clone()
                },
                robot,
                drag,
            )
        };
        let mut lift = match self.hoerner_share {
            None => of(settings.body_lift),
            Some(s) => {
                let (j, h) = (of(BodyLift::Jorgensen), of(BodyLift::Hoerner));
                Lift {
                    body_y_uv: (1.0 - s) * j.body_y_uv + s * h.body_y_uv,
                    body_x_cp: h.body_x_cp,
                    base_y_uv: std::array::from_fn(|k| {
                        (1.0 - s) * j.base_y_uv[k] + s * h.base_y_uv[k]
                    }),
                    ..j
                }
            }
        };
        if let Some(r) = lift.rudder.as_mut() {
            r.cl_alpha *= self.rudder_slope_factor;
        }
        lift
    }
}

/// The uncertain inputs of a coefficient file and the scenarios' analytic models.
#[derive(Debug, Clone)]
pub struct Perturbation {
    nominal: CoefficientFile,
    inputs: Vec<Input>,
    /// Factor on every fitted standard error (1: the file's own).
    pub scale: f64,
}

/// The rudder's lifting-line slope is drawn as `1 + RUDDER_SLOPE_RANGE xi`, `xi` uniform on
/// -1..1 (the lifting line's own error at this aspect ratio and the hull's shadow).
pub const RUDDER_SLOPE_RANGE: f64 = 0.2;
/// The analytic rotational damping is drawn as `1 + ROTATIONAL_DAMPING_RANGE xi`.
pub const ROTATIONAL_DAMPING_RANGE: f64 = 0.25;

/// The lower Cholesky factor of the square covariance `a` (positive semi-definite: a term
/// held at 0 gives a zero column).
fn factor(a: &[Vec<f64>]) -> Cholesky {
    let flat: Vec<f64> = a.iter().flatten().copied().collect();
    Cholesky::semidefinite(&flat, a.len())
}

impl Perturbation {
    /// The inputs of `file` with its fitted standard errors times `scale`.
    pub fn new(file: &CoefficientFile, scale: f64) -> Self {
        let mut inputs = Vec::new();
        series_inputs(file, &mut inputs);
        if let Some(m) = &file.manoeuvring {
            for (pi, pf) in m.planes.iter().enumerate() {
                for (fi, f) in pf.fits.iter().enumerate() {
                    let l = factor(&f.covariance);
                    let columns = (0..l.order()).map(|k| l.column(k));
                    for step in columns {
                        if step.iter().any(|v| *v != 0.0) {
                            inputs.push(Input {
                                coefficient: Coefficient::Derivatives {
                                    plane: pf.plane,
                                    component: f.component,
                                },
                                distribution: Distribution::Normal,
                                action: Action::Derivatives {
                                    plane: pi,
                                    fit: fi,
                                    step,
                                },
                            });
                        }
                    }
                }
            }
        }
        if let Some(c) = &file.added_mass.convergence {
            let m = &file.added_mass.matrix;
            let d: [[f64; 6]; 6] =
                std::array::from_fn(|i| std::array::from_fn(|j| m[i][j] - c.coarse_matrix[i][j]));
            inputs.push(Input {
                coefficient: Coefficient::AddedMass,
                distribution: Distribution::Uniform,
                action: Action::AddedMass(Box::new(d)),
            });
        }
        for (coefficient, action) in [
            (Coefficient::BodyLift, Action::BodyLift),
            (Coefficient::RudderSlope, Action::RudderSlope),
            (Coefficient::RotationalDamping, Action::RotationalDamping),
        ] {
            inputs.push(Input {
                coefficient,
                distribution: Distribution::Uniform,
                action,
            });
        }
        Perturbation {
            nominal: file.clone(),
            inputs,
            scale,
        }
    }

    /// The nominal coefficient file.
    pub fn nominal_file(&self) -> &CoefficientFile {
        &self.nominal
    }

    /// The inputs, in the order of a draw's `xi`.
    pub fn inputs(&self) -> &[Input] {
        &self.inputs
    }

    /// Random `xi` for the inputs whose source is in `sources` (the others 0).
    pub fn sample(&self, rng: &mut Rng, sources: &[Source]) -> Xi {
        self.inputs
            .iter()
            .map(|i| {
                // Draw every input so that a stream's numbers do not depend on `sources`.
                let x = i.distribution.sample(rng);
                if sources.contains(&i.coefficient.source()) {
                    x
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// The simulation inputs at `xi`.
    pub fn apply(&self, xi: &[f64]) -> Draw {
        let mut file = self.nominal.clone();
        let (mut hoerner_share, mut rudder_slope_factor) = (None, 1.0);
        for (input, &x) in self.inputs.iter().zip(xi) {
            if x == 0.0 {
                continue;
            }
            let t = x * self.scale;
            match &input.action {
                Action::Series {
                    sets,
                    component,
                    step,
                } => {
                    for &s in sets {
                        file.sets[s].set.linear[*component] += t * step[0];
                        file.sets[s].set.quadratic[*component] += t * step[1];
                    }
                }
                Action::Derivatives { plane, fit, step } => {
                    if let Some(m) = file.manoeuvring.as_mut() {
                        let f = &mut m.planes[*plane].fits[*fit];
                        for (v, d) in f.values.iter_mut().zip(step) {
                            *v += t * d;
                        }
                    }
                }
                Action::AddedMass(d) => {
                    for i in 0..6 {
                        for j in 0..6 {
                            file.added_mass.matrix[i][j] += x * d[i][j];
                        }
                    }
                }
                Action::BodyLift => hoerner_share = Some(0.5 * (1.0 + x)),
                Action::RudderSlope => rudder_slope_factor = 1.0 + RUDDER_SLOPE_RANGE * x,
                Action::RotationalDamping => {
                    let f = 1.0 + ROTATIONAL_DAMPING_RANGE * x;
                    for k in 0..3 {
                        file.rotational.linear[k] *= f;
                        file.rotational.quadratic[k] *= f;
                    }
                }
            }
        }
        dissipative(&mut file, &self.nominal);
        Draw {
            coefficients: file,
            hoerner_share,
            rudder_slope_factor,
        }
    }
}

/// Each fitted set's series along its two Cholesky columns, with the sets borrowed from it.
fn series_inputs(file: &CoefficientFile, inputs: &mut Vec<Input>) {
    for (k, fs) in file.sets.iter().enumerate() {
        if fs.source != SetSource::Cfd {
            continue;
        }
        let s = &fs.set;
        // Sets of the other direction that copy this one.
        let mut sets = vec![k];
        sets.extend(file.sets.iter().enumerate().filter_map(|(b, o)| {
            (o.source == SetSource::OtherDirection
                && o.set.rudder_deg == s.rudder_deg
                && o.set.axis == s.axis
                && o.set.direction != s.direction)
                .then_some(b)
        }));
        for (i, st) in fs.stats.iter().enumerate().take(6) {
            let c = ForceComponent::ALL[i];
            if !file.is_measured(c) {
                continue;
            }
            let [a, b] = st.std_error;
            let l = Cholesky::semidefinite(&[a * a, st.cov_lq, st.cov_lq, b * b], 2);
            for step in [[l.at(0, 0), l.at(1, 0)], [l.at(0, 1), l.at(1, 1)]] {
                if step.iter().all(|v| *v == 0.0 || !v.is_finite()) {
                    continue;
                }
                inputs.push(Input {
                    coefficient: Coefficient::Series {
                        set: k,
                        component: c,
                    },
                    distribution: Distribution::Normal,
                    action: Action::Series {
                        sets: sets.clone(),
                        component: i,
                        step,
                    },
                });
            }
        }
    }
}

/// A diagonal term (the force along the set's own axis) that is dissipative in the nominal
/// file stays so: a draw beyond the bound is put on it, as the fit's constraint would.
fn dissipative(file: &mut CoefficientFile, nominal: &CoefficientFile) {
    for (fs, n) in file.sets.iter_mut().zip(&nominal.sets) {
        let i = fs.set.axis.index();
        if n.set.linear[i] <= 0.0 {
            fs.set.linear[i] = fs.set.linear[i].min(0.0);
        }
        if n.set.quadratic[i] <= 0.0 {
            fs.set.quadratic[i] = fs.set.quadratic[i].min(0.0);
        }
    }
}
