//! What a study runs on (`Options`) and its Monte Carlo inputs: draw `k` of the seed for
//! the hull (`crate::validate::draw`) and the rudder (its fitted coefficients and the
//! scaling's model form).

use super::fly::StudyDraw;
use crate::random::Rng;
use crate::validate::draw::{Perturbation, Source};
use hydrosim::rudder::{Interaction, Scaling, SlopeFormula};
use std::path::PathBuf;

/// Which rudders the study flies.
#[derive(Debug, Clone, PartialEq)]
pub enum CandidateSource {
    /// A candidates file (TOML) with its criteria.
    File(PathBuf),
    /// The command line's grid with the default criteria.
    Grid(super::candidates::Grid),
}

/// What a study runs on and how.
#[derive(Debug, Clone)]
pub struct Options {
    /// The coefficient file (None: the one the scenario names).
    pub coefficients: Option<PathBuf>,
    /// The surface scenario the manoeuvres start from.
    pub scenario: PathBuf,
    /// The candidates.
    pub candidates: CandidateSource,
    /// Output folder.
    pub output: PathBuf,
    /// Monte Carlo draws per candidate (every candidate sees the same ones).
    pub draws: usize,
    /// Master seed.
    pub seed: u64,
    /// Threads.
    pub threads: usize,
    /// The uncertain inputs drawn (the others held at nominal; default [`Input::ALL`]).
    pub drawn: Vec<Input>,
}

/// A group of the study's uncertain inputs, and the CFD runs that would narrow it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Input {
    /// The hull's fitted damping and manoeuvring coefficients (their covariance).
    HullFitted,
    /// The panel method's added mass within its error.
    HullAddedMass,
    /// The hull's model forms: body lift (Jorgensen's to Hoerner's) and the rotational
    /// damping (`crate::validate::draw`).
    HullModelForm,
    /// The fitted rudder coefficients (their standard errors).
    RudderFit,
    /// Fujii's `f_alpha` or the lifting line's.
    SlopeFormula,
    /// The interaction factors kept, or the rudder's own force alone changed.
    Interaction,
    /// The factor `gamma_R` on the drift the rudder sees.
    DriftFactor,
}

impl Input {
    /// Every input, in the page's order.
    pub const ALL: [Input; 7] = [
        Input::HullFitted,
        Input::HullAddedMass,
        Input::HullModelForm,
        Input::RudderFit,
        Input::SlopeFormula,
        Input::Interaction,
        Input::DriftFactor,
    ];

    /// Words for the page.
    pub fn label(self) -> &'static str {
        match self {
            Input::HullFitted => "the hull's fitted coefficients",
            Input::HullAddedMass => "the added mass (panel error)",
            Input::HullModelForm => "the hull's model forms (body lift, rotational damping)",
            Input::RudderFit => "the fitted rudder coefficients",
            Input::SlopeFormula => "the aspect-ratio formula of f_alpha",
            Input::Interaction => "the interaction's carry-over",
            Input::DriftFactor => "gamma_R, the drift the rudder sees",
        }
    }

    /// The CFD runs (or the work) that would narrow it.
    pub fn runs(self) -> &'static str {
        match self {
            Input::HullFitted => "more single-axis runs where the fit's standard errors are largest (`hydrofit validate --target`)",
            Input::HullAddedMass => "a finer panel mesh (`hydrofit added-mass --panels`)",
            Input::HullModelForm => "oblique-tow (drift) and yaw-rate runs of the hull at rudder 0 (`hydrofit synth --manoeuvring` shows the set)",
            Input::RudderFit => "repeats of the surge runs at the rudder angles",
            Input::SlopeFormula => "surge runs with the candidate's planform, or a second aspect ratio",
            Input::Interaction => "surge runs with the candidate's area at rudder angles (the hull's share then shows)",
            Input::DriftFactor => "rudder-at-drift runs: drift +-6 and +-12 degrees at the rudder angles",
        }
    }

    /// The hull's sources of `inputs` (`crate::validate::draw::Source`).
    fn hull_sources(inputs: &[Input]) -> Vec<Source> {
        [
            (Input::HullFitted, Source::Fitted),
            (Input::HullAddedMass, Source::Numerical),
            (Input::HullModelForm, Source::ModelForm),
        ]
        .into_iter()
        .filter(|(i, _)| inputs.contains(i))
        .map(|(_, s)| s)
        .collect()
    }
}

/// The range of the factor `gamma_R` on the drift the rudder sees that the draws take,
/// uniform about the nominal 1 (the fitted slope): 0.5, MMG's flow straightening by the hull
/// ahead of ships' aft rudders (0.4 to 0.6, Yasukawa & Yoshimura 2015), to 1.5, the bare
/// rudder's lifting line over the example's fitted `C_Y / A_R` (1.36 against 0.89 per
/// radian), which is what the simulator's lift at drift gives the present rudder. No
/// rudder-at-drift runs measure it here.
pub const DRIFT_FACTOR: [f64; 2] = [0.5, 1.5];

/// The stream offset of the rudder draws, so that they do not repeat the hull's numbers.
const RUDDER_STREAM: u64 = 0x5275_6464_6572;

/// Draw `k` of `seed` with the inputs `drawn` (the others at nominal): the hull's, each
/// fitted rudder coefficient `N(0, 1)` in its standard errors, each model-form choice of the
/// scaling with probability 1/2 and `gamma_R` uniform in [`DRIFT_FACTOR`]. The numbers of a
/// draw do not depend on `drawn`. Draw `None` is the nominal one.
pub fn draw(p: &Perturbation, seed: u64, k: Option<usize>, drawn: &[Input]) -> StudyDraw {
    let Some(k) = k else {
        return StudyDraw {
            hull: p.apply(&vec![0.0; p.inputs().len()]),
            z: [[0.0; 6]; 2],
            scaling: Scaling::default(),
        };
    };
    let xi = p.sample(
        &mut Rng::stream(seed, k as u64),
        &Input::hull_sources(drawn),
    );
    let (z, s) = rudder_draw(seed, k);
    let nominal = Scaling::default();
    let pick = |i: Input| drawn.contains(&i);
    StudyDraw {
        hull: p.apply(&xi),
        z: if pick(Input::RudderFit) {
            z
        } else {
            [[0.0; 6]; 2]
        },
        scaling: Scaling {
            formula: if pick(Input::SlopeFormula) {
                s.formula
            } else {
                nominal.formula
            },
            interaction: if pick(Input::Interaction) {
                s.interaction
            } else {
                nominal.interaction
            },
            drift_factor: if pick(Input::DriftFactor) {
                s.drift_factor
            } else {
                nominal.drift_factor
            },
        },
    }
}

/// The rudder's part of draw `k` of `seed`: the fitted coefficients' moves in standard
/// errors and the scaling's model form.
pub fn rudder_draw(seed: u64, k: usize) -> ([[f64; 6]; 2], Scaling) {
    let mut rng = Rng::stream(seed ^ RUDDER_STREAM, k as u64);
    let z = std::array::from_fn(|_| std::array::from_fn(|_| rng.normal()));
    let scaling = Scaling {
        formula: SlopeFormula::ALL[usize::from(rng.uniform() >= 0.5)],
        interaction: Interaction::ALL[usize::from(rng.uniform() >= 0.5)],
        drift_factor: DRIFT_FACTOR[0] + (DRIFT_FACTOR[1] - DRIFT_FACTOR[0]) * rng.uniform(),
    };
    (z, scaling)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_draw_moves_only_the_inputs_drawn_and_its_numbers_do_not_depend_on_them() {
        let file = crate::simulate::read_coefficients(std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/coefficients/example.json"
        )))
        .unwrap();
        let p = Perturbation::new(&file, 1.0);
        let all = draw(&p, 7, Some(3), &Input::ALL);
        let none = draw(&p, 7, Some(3), &[]);
        let nominal = draw(&p, 7, None, &[]);
        assert_eq!(none.z, nominal.z);
        assert_eq!(none.scaling, nominal.scaling);
        assert_eq!(none.hull.coefficients.sets, nominal.hull.coefficients.sets);
        let drift = draw(&p, 7, Some(3), &[Input::DriftFactor]);
        assert_eq!(drift.scaling.drift_factor, all.scaling.drift_factor);
        assert_eq!(
            (drift.scaling.formula, drift.scaling.interaction),
            (SlopeFormula::Fujii, Interaction::Kept)
        );
        assert_eq!(drift.z, [[0.0; 6]; 2]);
        assert_eq!(draw(&p, 7, Some(3), &[Input::RudderFit]).z, all.z);
        assert!((DRIFT_FACTOR[0]..=DRIFT_FACTOR[1]).contains(&all.scaling.drift_factor));
        // Over many draws each model-form choice comes up about half the time, and gamma_R
        // covers its range about the nominal 1.
        let (mut fujii, mut kept, mut below) = (0, 0, 0);
        for k in 0..2000 {
            let (_, s) = rudder_draw(11, k);
            fujii += usize::from(s.formula == SlopeFormula::Fujii);
            kept += usize::from(s.interaction == Interaction::Kept);
            below += usize::from(s.drift_factor < 1.0);
        }
        for n in [fujii, kept, below] {
            assert!((900..1100).contains(&n), "{n} of 2000");
        }
    }
}
