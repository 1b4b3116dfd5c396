use super::*;
use crate::coefficients::rudder_model::{RudderFit, RudderTerm};

/// A fitted rudder model made from an MMG truth: `beta_Y = -(1 + a_H) A f`,
/// `beta_X = -(1 - t_R) A f`, `beta_N = -(x_R + a_H x_H) A f`, `beta_K = z_R (1 + a_H) A f`,
/// `beta_M = -z_R (1 - t_R) A f`, with `f` Fujii's at the planform's aspect ratio.
fn mmg_fit(g: RudderGeometry, a_h: f64, t_r: f64, x_r: f64, x_h: f64, z_r: f64) -> RudderFit {
    let af = g.area_m2() * fujii_lift_slope(g.lambda());
    let term = |component: ForceComponent, coefficient: f64| RudderTerm {
        component,
        form: RudderForm::of(component).unwrap(),
        coefficient,
        std_error: 0.01 * coefficient.abs(),
        n_points: 20,
        dof: 14,
        chi2: 14.0,
        inconsistent: false,
        by_speed: vec![],
        speed_law_p: None,
        by_angle: vec![],
        angle_law_p: None,
    };
    RudderFit {
        direction: Direction::Positive,
        rudder_deg: vec![-10.0, 0.0],
        speeds_mps: vec![1.0],
        terms: vec![
            term(ForceComponent::X, -(1.0 - t_r) * af),
            term(ForceComponent::Y, -(1.0 + a_h) * af),
            term(ForceComponent::K, z_r * (1.0 + a_h) * af),
            term(ForceComponent::M, -z_r * (1.0 - t_r) * af),
            term(ForceComponent::N, -(x_r + a_h * x_h) * af),
        ],
        c_y_m2: None,
        c_x_m2: None,
        lever_m: None,
        height_m: None,
        geometry: g,
        f_alpha: fujii_lift_slope(g.lambda()),
        one_plus_a_h: None,
        one_minus_t_r: None,
        notes: vec![],
    }
}

fn design(chord_m: f64, span_m: f64, position_m: [f64; 3]) -> RudderDesign {
    RudderDesign {
        chord_m,
        span_m,
        aspect_ratio: None,
        position_m,
        stop_deg: 35.0,
        rate_deg_s: 20.0,
        stall_deg: 30.0,
    }
}

const PRESENT: RudderGeometry = RudderGeometry {
    chord_m: 0.07,
    span_m: 0.04,
    aspect_ratio: None,
};

fn present() -> PresentRudder {
    PresentRudder {
        geometry: PRESENT,
        position_m: [-0.6, 0.0, 0.09],
    }
}

fn candidate(fit: &RudderFit, d: &RudderDesign, s: Scaling) -> CandidateRudder {
    CandidateRudder::new(
        std::slice::from_ref(fit),
        present(),
        d,
        s,
        PlanformDrag::default(),
        1025.0,
        &[[0.0; 6]; 2],
    )
    .unwrap()
}

fn every_scaling() -> Vec<Scaling> {
    SlopeFormula::ALL
        .into_iter()
        .flat_map(|formula| {
            Interaction::ALL.map(|interaction| Scaling {
                formula,
                interaction,
                ..Scaling::default()
            })
        })
        .collect()
}

#[test]
fn the_present_rudder_flown_as_a_candidate_is_the_fit_under_every_scaling() {
    let fit = mmg_fit(PRESENT, -0.28, 0.35, -0.6, -0.45, 0.09);
    let d = design(0.07, 0.04, [-0.6, 0.0, 0.09]);
    for s in every_scaling() {
        let c = candidate(&fit, &d, s);
        for t in &fit.terms {
            let got = c.beta_ahead(t.component);
            assert!(
                (got - t.coefficient).abs() <= 1e-12 * t.coefficient.abs(),
                "{s:?} {}: {got} against {}",
                t.component,
                t.coefficient
            );
        }
        // No planform change, no drag difference: in pure sway and yaw at rest the rudder
        // adds nothing.
        let f = c.force([0.0, 0.2, 0.0, 0.1, 0.0, 0.3], 0.0);
        assert!(f.iter().all(|v| v.abs() < 1e-12), "{f:?}");
    }
}

#[test]
fn kept_interaction_scales_to_the_mmg_values_of_the_new_rudder_at_its_new_place() {
    // The MMG truth of the candidate, worked out from the formula here: a rudder 1.5 times
    // the area at aspect ratio 1.2, moved to x = -0.5 m and z = 0.1 m, with the same a_H,
    // t_R and x_H.
    let (a_h, t_r, x_h) = (-0.28, 0.35, -0.45);
    let fit = mmg_fit(PRESENT, a_h, t_r, -0.6, x_h, 0.09);
    let area = 1.5 * 0.0028;
    let chord = (area / 1.2f64).sqrt();
    let d = design(chord, area / chord, [-0.5, 0.0, 0.1]);
    let c = candidate(&fit, &d, Scaling::default());
    let af = area * 6.13 * 1.2 / (1.2 + 2.25);
    let want = [
        (ForceComponent::Y, -(1.0 + a_h) * af),
        (ForceComponent::X, -(1.0 - t_r) * af),
        (ForceComponent::N, -(-0.5 + a_h * x_h) * af),
        (ForceComponent::K, 0.1 * (1.0 + a_h) * af),
        (ForceComponent::M, -0.1 * (1.0 - t_r) * af),
    ];
    for (comp, w) in want {
        let got = c.beta_ahead(comp);
        assert!(
            (got - w).abs() < 1e-12 + 1e-9 * w.abs(),
            "{comp}: {got} against {w}"
        );
    }
}

#[test]
fn a_forward_rudder_turns_the_bow_the_other_way_and_rudder_only_keeps_the_hull_share() {
    let fit = mmg_fit(PRESENT, 0.0, 0.0, -0.6, 0.0, 0.0);
    let fore = design(0.07, 0.04, [0.6, 0.0, 0.0]);
    // The truth's f_alpha is Fujii's: under that formula a_H = 0 is what the fit implies.
    for interaction in Interaction::ALL {
        let s = Scaling {
            formula: SlopeFormula::Fujii,
            interaction,
            ..Scaling::default()
        };
        let c = candidate(&fit, &fore, s);
        // With no interaction and the same planform, only the lever changes sign.
        let (n_aft, n_fore) = (
            fit.term(ForceComponent::N).unwrap().coefficient,
            c.beta_ahead(ForceComponent::N),
        );
        assert!(
            (n_fore + n_aft).abs() < 1e-12,
            "{s:?}: {n_fore} against {n_aft}"
        );
    }
    // With a_H = 0.4 at x_H = -0.5, doubling the area at the same aspect ratio: kept doubles
    // the hull's share, rudder-only leaves it.
    let fit = mmg_fit(PRESENT, 0.4, 0.0, -0.6, -0.5, 0.0);
    let twice = design(0.07 * 2f64.sqrt(), 0.04 * 2f64.sqrt(), [-0.6, 0.0, 0.0]);
    let af0 = 0.0028 * fujii_lift_slope(0.04 / 0.07);
    let kept = candidate(&fit, &twice, Scaling::default());
    let only = candidate(
        &fit,
        &twice,
        Scaling {
            interaction: Interaction::RudderOnly,
            ..Scaling::default()
        },
    );
    assert!((kept.beta_ahead(ForceComponent::Y) + 2.0 * 1.4 * af0).abs() < 1e-12);
    assert!((only.beta_ahead(ForceComponent::Y) + (2.0 + 0.4) * af0).abs() < 1e-12);
}

#[test]
fn the_increment_follows_the_fitted_form_and_stalls_at_the_candidates_stall_angle() {
    let fit = mmg_fit(PRESENT, -0.28, 0.35, -0.6, -0.45, 0.09);
    let d = design(0.07, 0.04, [-0.6, 0.0, 0.09]);
    let c = candidate(&fit, &d, Scaling::default());
    let beta_y = fit.term(ForceComponent::Y).unwrap().coefficient;
    let q = 0.5 * 1025.0 * 1.2 * 1.2;
    for deg in [-20.0f64, -5.0, 10.0, 29.0] {
        let a = deg.to_radians();
        let f = c.force([1.2, 0.0, 0.0, 0.0, 0.0, 0.0], a);
        let want = beta_y * q * a.sin() * a.cos();
        assert!(
            (f[1] - want).abs() < 1e-12 * want.abs().max(1.0),
            "{deg}: {} {want}",
            f[1]
        );
    }
    // Beyond 30 degrees the normal force falls: at 60 it is sin(30) (90 - 60) / (90 - 30).
    let a = 60f64.to_radians();
    let f = c.force([1.2, 0.0, 0.0, 0.0, 0.0, 0.0], a);
    let want = beta_y * q * 0.5 * 0.5 * a.cos();
    assert!((f[1] - want).abs() < 1e-12, "{} {want}", f[1]);
    // The present rudder's increment is odd in the angle, X even.
    let (p, m) = (c.force([1.0; 6].map(|_| 0.0), 0.1), c.force([0.0; 6], -0.1));
    assert!(p.iter().zip(&m).all(|(a, b)| (a + b).abs() < 1e-15));
}

#[test]
fn a_larger_plate_adds_its_cross_flow_drag_where_it_sits() {
    let fit = mmg_fit(PRESENT, 0.0, 0.0, -0.6, 0.0, 0.09);
    let big = design(0.14, 0.04, [-0.6, 0.0, 0.09]);
    let c = candidate(&fit, &big, Scaling::default());
    // Pure sway at 0.5 m/s: the extra 0.0028 m^2 at C_D 1.1; yaw moment at x = -0.6.
    let f = c.force([0.0, 0.5, 0.0, 0.0, 0.0, 0.0], 0.0);
    let want = -0.5 * 1025.0 * 1.1 * 0.0028 * 0.25;
    assert!(
        (f[1] - want).abs() < 1e-12 && (f[5] + 0.6 * want).abs() < 1e-12,
        "{f:?}"
    );
    // Section drag ahead: -1/2 rho 0.016 0.0028 u^2.
    let f = c.force([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.0);
    assert!(
        (f[0] + 0.5 * 1025.0 * 0.016 * 0.0028).abs() < 1e-12,
        "{f:?}"
    );
}

#[test]
fn designs_out_of_range_are_refused_by_name() {
    let mut d = design(0.07, 0.04, [-0.6, 0.0, 0.09]);
    d.stop_deg = 0.0;
    assert!(d.check().unwrap_err().contains("stop_deg"));
    d.stop_deg = 35.0;
    d.stall_deg = f64::NAN;
    assert!(d.check().unwrap_err().contains("stall_deg"));
    d.stall_deg = 30.0;
    d.position_m[0] = f64::INFINITY;
    assert!(d.check().unwrap_err().contains("position_m"));
    d.position_m[0] = 0.0;
    d.chord_m = 0.0;
    assert!(d.check().unwrap_err().contains("chord_m"));
    let fit = mmg_fit(PRESENT, 0.0, 0.0, -0.6, 0.0, 0.09);
    let astern_only = RudderFit {
        direction: Direction::Negative,
        ..fit
    };
    let err = CandidateRudder::new(
        &[astern_only],
        present(),
        &design(0.07, 0.04, [-0.6, 0.0, 0.09]),
        Scaling::default(),
        PlanformDrag::default(),
        1025.0,
        &[[0.0; 6]; 2],
    )
    .unwrap_err();
    assert!(err.contains("no rudder model ahead"), "{err}");
}

#[test]
fn at_drift_the_rudder_sees_its_effective_angle_and_a_forward_one_turns_the_bow_out() {
    let fit = mmg_fit(PRESENT, -0.28, 0.35, -0.6, -0.45, 0.0);
    let beta_y = fit.term(ForceComponent::Y).unwrap().coefficient;
    for gamma in [1.0, 0.5] {
        let s = Scaling {
            drift_factor: gamma,
            ..Scaling::default()
        };
        let aft = candidate(&fit, &design(0.07, 0.04, [-0.6, 0.0, 0.0]), s);
        // Drift to starboard at 1 m/s: the angle atan(gamma v / u), the speed squared
        // u^2 + (gamma v)^2, the rudder at 0.
        let (u, v) = (1.0f64, 0.1f64);
        let f = aft.force([u, v, 0.0, 0.0, 0.0, 0.0], 0.0);
        let vr = gamma * v;
        let want = beta_y * 0.5 * 1025.0 * (u * u + vr * vr) * vr.atan2(u).sin();
        // The cross-flow drag difference is 0: the same plate.
        assert!(
            (f[1] - want).abs() < 1e-12,
            "gamma {gamma}: {} against {want}",
            f[1]
        );
        // It opposes the drift and, aft, turns the bow into it (N > 0): stabilising.
        assert!(f[1] < 0.0 && f[5] > 0.0, "{f:?}");
        let fore = candidate(&fit, &design(0.07, 0.04, [0.6, 0.0, 0.0]), s);
        let g = fore.force([u, v, 0.0, 0.0, 0.0, 0.0], 0.0);
        assert!(g[1] < 0.0 && g[5] < 0.0, "forward: {g:?}");
        assert_eq!((aft.turn_sign(), fore.turn_sign()), (1.0, -1.0));
        assert_eq!((aft.push_sign(), fore.push_sign()), (1.0, 1.0));
    }
    // Yawing to starboard: the tail moves to port, the aft rudder sees v_R = x_R r < 0.
    let aft = candidate(
        &fit,
        &design(0.07, 0.04, [-0.6, 0.0, 0.0]),
        Scaling::default(),
    );
    let f = aft.force([1.0, 0.0, 0.0, 0.0, 0.0, 0.2], 0.0);
    assert!(f[1] > 0.0 && f[5] < 0.0, "yaw damping: {f:?}");
}
