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
    /// The hull's uncertain inputs drawn (the others held at nominal; default every
    /// source).
    pub hull_sources: Vec<Source>,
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

/// Draw `k` of `seed`: the hull's inputs of `sources`, each fitted rudder coefficient
/// `N(0, 1)` in its standard errors, and each model-form choice of the scaling with
/// probability 1/2. Draw `None` is the nominal one.
pub fn draw(p: &Perturbation, seed: u64, k: Option<usize>, sources: &[Source]) -> StudyDraw {
    let Some(k) = k else {
        return StudyDraw {
            hull: p.apply(&vec![0.0; p.inputs().len()]),
            z: [[0.0; 6]; 2],
            scaling: Scaling::default(),
        };
    };
    let xi = p.sample(&mut Rng::stream(seed, k as u64), sources);
    let (z, scaling) = rudder_draw(seed, k);
    StudyDraw {
        hull: p.apply(&xi),
        z,
        scaling,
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
