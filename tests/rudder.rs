//! The rudder model fitted from a batch's surge runs: a campaign made with the MMG rudder
//! gives its products back (closed forms of Yasukawa & Yoshimura 2015 written out here), the
//! example (made with the report's linear law) gives that law's values at each angle, and
//! fifty realistic campaigns stay calibrated.

use crate::root;
use hydrofit::batch;
use hydrofit::fit;
use hydrofit::synth::{self, SynthOptions};
use hydrosim::analytic::{DragModel, RudderLaw};
use hydrosim::coefficients::rudder_model::RudderFit;
use hydrosim::coefficients::CoefficientFile;
use hydrosim::frame::{Direction, ForceComponent};

/// The interaction of the documented rudder truth: thrust deduction `t_R`, the hull's share
/// of the side force `a_H` and where it acts `x_H` (m), values of the order the MMG standard
/// method gives for a rudder behind a slender hull (Yasukawa & Yoshimura 2015, table 2:
/// t_R 0.387, a_H 0.312, x_H' -0.464 for the KVLCC2).
const T_R: f64 = 0.3;
const A_H: f64 = 0.25;
const X_H_M: f64 = -0.45;

pub(crate) fn mmg_truth() -> DragModel {
    DragModel {
        rudder_law: RudderLaw::Mmg {
            t_r: T_R,
            a_h: A_H,
            x_h_m: X_H_M,
        },
        ..synth::truth_model()
    }
}

/// `beta_c` of the MMG law by hand: the coefficient of `rho u|u| g(delta) / 2` in
/// component `c` (`g` = sin cos for Y, K, N; sin^2 for X, M), per direction.
fn true_beta(m: &DragModel, d: Direction, c: ForceComponent) -> Option<f64> {
    let astern = if d == Direction::Negative {
        m.rudder_astern_factor
    } else {
        1.0
    };
    let ac = m.rudder_chord * m.rudder_span * m.rudder_cl_delta * astern;
    let [x_r, _, z_r] = m.rudder_position;
    match c {
        ForceComponent::X => Some(-(1.0 - T_R) * ac),
        ForceComponent::Y => Some(-(1.0 + A_H) * ac),
        ForceComponent::K => Some(z_r * (1.0 + A_H) * ac),
        ForceComponent::M => Some(-z_r * (1.0 - T_R) * ac),
        ForceComponent::N => Some(-(x_r + A_H * X_H_M) * ac),
        ForceComponent::Z => None,
    }
}

fn fit_campaign(opts: &SynthOptions) -> CoefficientFile {
    let dir = tempfile::tempdir().unwrap();
    synth::write_batch(dir.path(), opts).unwrap();
    let b = batch::load(dir.path()).unwrap();
    fit::fit_batch(&b).unwrap().0
}

fn direction_fit(f: &CoefficientFile, d: Direction) -> &RudderFit {
    f.rudder
        .iter()
        .find(|r| r.direction == d)
        .unwrap_or_else(|| panic!("no rudder fit for {d:?}"))
}

#[test]
fn a_campaign_made_with_the_mmg_rudder_gives_its_products_back() {
    let m = mmg_truth();
    let f = fit_campaign(&SynthOptions {
        model: Some(m.clone()),
        ..SynthOptions::default()
    });
    let ac = m.rudder_chord * m.rudder_span * m.rudder_cl_delta;
    for d in [Direction::Positive, Direction::Negative] {
        let r = direction_fit(&f, d);
        assert_eq!(r.rudder_deg, vec![-10.0, -7.5, -5.0, 0.0]);
        assert_eq!(r.speeds_mps.len(), 5, "{d:?}: {:?}", r.speeds_mps);
        for t in &r.terms {
            let truth = true_beta(&m, d, t.component).unwrap();
            let z = (t.coefficient - truth) / t.std_error;
            // Y and N are measured to a few per cent; X and M (sin^2 delta, 3 % of the
            // side force at 10 degrees) only to their standard errors.
            let lateral = matches!(t.component, ForceComponent::Y | ForceComponent::N);
            assert!(
                z.abs() < 4.0 && (!lateral || (t.coefficient - truth).abs() < 0.03 * truth.abs()),
                "{d:?} {}: {} +- {} against {truth}",
                t.component.name(),
                t.coefficient,
                t.std_error
            );
        }
        let astern = if d == Direction::Negative { 0.5 } else { 1.0 };
        let c_y = r.c_y_m2.unwrap();
        assert!((c_y.value - (1.0 + A_H) * ac * astern).abs() < 4.0 * c_y.std_error);
        let lever = r.lever_m.unwrap();
        let lever_truth = (m.rudder_position[0] + A_H * X_H_M) / (1.0 + A_H);
        assert!(
            (lever.value - lever_truth).abs() < 4.0 * lever.std_error,
            "{d:?}: lever {lever:?} against {lever_truth}"
        );
        let height = r.height_m.unwrap();
        assert!(
            (height.value - m.rudder_position[2]).abs() < 4.0 * height.std_error,
            "{d:?}: height {height:?}"
        );
        // The data give the products; the factors follow from the report's planform and
        // Fujii's slope, not from the generator's slope: (1 + a_H) is off by their ratio.
        let fujii = 6.13 * (0.04 / 0.07) / (0.04 / 0.07 + 2.25);
        let implied = (1.0 + A_H) * m.rudder_cl_delta * astern / fujii;
        let a_h = r.one_plus_a_h.unwrap();
        assert!(
            (a_h.value - implied).abs() < 4.0 * a_h.std_error,
            "{d:?}: 1 + a_H {a_h:?} against {implied}"
        );
        // The angle law holds (sin cos is the truth's own form).
        let y = r.term(ForceComponent::Y).unwrap();
        assert!(y.angle_law_p.unwrap() > 1e-3, "{d:?}: {:?}", y.angle_law_p);
    }
}

/// The example was made with the report's linear law (`Y_R = -l delta`): fitted in the MMG
/// form, each angle's own `beta_Y` is `-A_R C_Ldelta delta / (sin delta cos delta)`, 0.5 %
/// above the small-angle value at 5 degrees and 2.0 % at 10.
#[test]
fn the_example_rudder_fit_gives_the_linear_law_at_each_angle() {
    let text = std::fs::read_to_string(root().join("coefficients/example.json")).unwrap();
    let f: CoefficientFile = serde_json::from_str(&text).unwrap();
    let m = synth::truth_model();
    let r = direction_fit(&f, Direction::Positive);
    let y = r.term(ForceComponent::Y).unwrap();
    assert_eq!(y.by_angle.len(), 3);
    let l = m.rudder_chord * m.rudder_span * m.rudder_cl_delta;
    for e in &y.by_angle {
        let delta = e.at.to_radians();
        let truth = -l * delta / (delta.sin() * delta.cos());
        assert!(
            (e.coefficient - truth).abs() < 3.0 * e.std_error,
            "{} degrees: {} +- {} against {truth}",
            e.at,
            e.coefficient,
            e.std_error
        );
    }
    assert!(r.notes.iter().any(|n| n.contains("cannot separate")));
}

/// Fifty realistic campaigns (outliers, unsettled and drifting runs, level changes) made
/// with the MMG rudder: every fitted rudder coefficient against its closed form, within 2
/// standard errors for at least 93 %, the largest |z| under 5.5.
#[test]
#[ignore = "statistical suite: cargo test --release --workspace -- --ignored"]
fn fifty_realistic_campaigns_with_an_mmg_rudder_stay_calibrated() {
    let m = mmg_truth();
    let seeds: Vec<u64> = (3000..3050).collect();
    let z: Vec<(u64, String, f64)> = std::thread::scope(|scope| {
        let handles: Vec<_> = seeds
            .chunks(25)
            .map(|chunk| {
                let m = m.clone();
                scope.spawn(move || {
                    let mut out = Vec::new();
                    for &seed in chunk {
                        let f = fit_campaign(&SynthOptions {
                            model: Some(m.clone()),
                            ..SynthOptions::realistic(seed)
                        });
                        for r in &f.rudder {
                            for t in &r.terms {
                                let truth = true_beta(&m, r.direction, t.component).unwrap();
                                assert!(t.std_error > 0.0, "seed {seed}: se 0");
                                let what = format!("{:?} {}", r.direction, t.component.name());
                                out.push((seed, what, (t.coefficient - truth) / t.std_error));
                            }
                        }
                    }
                    out
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    let n = z.len() as f64;
    let within2 = z.iter().filter(|(_, _, v)| v.abs() <= 2.0).count() as f64 / n;
    let worst = z
        .iter()
        .max_by(|a, b| a.2.abs().total_cmp(&b.2.abs()))
        .unwrap();
    eprintln!(
        "rudder terms of 50 campaigns: {} terms, within 2 se {within2:.4}, largest |z| {:.2} ({} seed {})",
        z.len(),
        worst.2.abs(),
        worst.1,
        worst.0
    );
    // Two directions, five components (X, Y, K, M, N) per campaign.
    assert_eq!(z.len(), 50 * 10);
    assert!(within2 >= 0.93, "within 2 se {within2}");
    assert!(worst.2.abs() < 5.5, "largest |z| {worst:?}");
}

/// `batch.toml`'s `[rudder]` planform changes only the factors taken from the formula:
/// the measured products stay, `1 + a_H` becomes `C_Y / (A_R f_alpha)` at the new area and
/// aspect ratio (Fujii's slope written out here).
#[test]
fn the_batch_rudder_planform_gives_the_formula_factors() {
    let dir = tempfile::tempdir().unwrap();
    let opts = SynthOptions {
        model: Some(mmg_truth()),
        ..SynthOptions::default()
    };
    synth::write_batch(dir.path(), &opts).unwrap();
    let default = fit::fit_batch(&batch::load(dir.path()).unwrap()).unwrap().0;
    let toml = dir.path().join("batch.toml");
    let mut text = std::fs::read_to_string(&toml).unwrap();
    text.push_str("\n[rudder]\nchord_m = 0.1\nspan_m = 0.05\naspect_ratio = 1.0\n");
    std::fs::write(&toml, text).unwrap();
    let changed = fit::fit_batch(&batch::load(dir.path()).unwrap()).unwrap().0;
    let (a, b) = (
        direction_fit(&default, Direction::Positive),
        direction_fit(&changed, Direction::Positive),
    );
    assert_eq!(a.c_y_m2, b.c_y_m2);
    let c_y = b.c_y_m2.unwrap().value;
    let formula = 0.1 * 0.05 * 6.13 * 1.0 / (1.0 + 2.25);
    let got = b.one_plus_a_h.unwrap().value;
    assert!(
        (got - c_y / formula).abs() < 1e-12 * got,
        "{got} against {}",
        c_y / formula
    );
    assert_eq!(b.geometry.aspect_ratio, Some(1.0));
}
