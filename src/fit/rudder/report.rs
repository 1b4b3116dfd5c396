//! The fit report's section on the rudder model, and its one line for the command line.

use hydrosim::coefficients::rudder_model::{Estimated, RudderFit, RudderForm, RudderTerm};
use hydrosim::frame::Direction;
use std::fmt::Write as _;

fn direction_name(d: Direction) -> &'static str {
    match d {
        Direction::Positive => "ahead",
        Direction::Negative => "astern",
    }
}

fn show(e: Option<Estimated>, unit: &str) -> String {
    e.map_or_else(
        || "not fitted".into(),
        |e| format!("{:.5} +- {:.5} {unit}", e.value, e.std_error),
    )
}

fn p(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |v| format!("{v:.3}"))
}

/// One line per direction: `C_Y`, `1 + a_H` and the lever.
pub fn summary(fits: &[RudderFit]) -> Option<String> {
    if fits.is_empty() {
        return None;
    }
    let parts: Vec<String> = fits
        .iter()
        .map(|f| {
            format!(
                "{}: C_Y {}, 1 + a_H {}",
                direction_name(f.direction),
                show(f.c_y_m2, "m^2"),
                show(f.one_plus_a_h, "")
            )
        })
        .collect();
    Some(format!("rudder model (MMG form): {}", parts.join("; ")))
}

fn term_row(t: &RudderTerm) -> String {
    let form = match t.form {
        RudderForm::SinCos => "q sin d cos d",
        RudderForm::SinSquared => "q sin^2 d",
    };
    let speeds: Vec<String> = t
        .by_speed
        .iter()
        .map(|e| format!("{:.2}: {:.5} +- {:.5}", e.at, e.coefficient, e.std_error))
        .collect();
    let angles: Vec<String> = t
        .by_angle
        .iter()
        .map(|e| format!("{}: {:.5} +- {:.5}", e.at, e.coefficient, e.std_error))
        .collect();
    format!(
        "| {} | {form} | {:.6} | {:.6} | {} | {} | {:.2} | {}{} | {} | {} | {} |",
        t.component.name(),
        t.coefficient,
        t.std_error,
        t.n_points,
        t.dof,
        t.chi2,
        p(t.speed_law_p),
        if t.inconsistent {
            " (inconsistent)"
        } else {
            ""
        },
        speeds.join("; "),
        p(t.angle_law_p),
        angles.join("; ")
    )
}

/// The Markdown section: per direction the products the data determine, the factors that
/// follow from the formula, every term with its speed and angle laws, and the notes.
pub fn markdown_section(fits: &[RudderFit]) -> String {
    let mut s = String::new();
    if fits.is_empty() {
        return s;
    }
    let _ = writeln!(
        s,
        "## Rudder model\n\nThe surge runs' increments over rudder 0 in the MMG form (Yasukawa & Yoshimura 2015): `tau_c = h_c(u) + beta_c q g(delta)`, `q = rho u|u| / 2`, one free `h_c` per speed.\n"
    );
    for f in fits {
        let _ = writeln!(
            s,
            "### {} (angles {:?} degrees, speeds {:?} m/s)\n",
            direction_name(f.direction),
            f.rudder_deg,
            f.speeds_mps
        );
        let _ = writeln!(
            s,
            "- C_Y = (1 + a_H) A_R f_alpha: {}",
            show(f.c_y_m2, "m^2")
        );
        let _ = writeln!(
            s,
            "- C_X = (1 - t_R) A_R f_alpha: {}",
            show(f.c_x_m2, "m^2")
        );
        let _ = writeln!(s, "- effective lever C_N / C_Y: {}", show(f.lever_m, "m"));
        let _ = writeln!(s, "- effective height C_K / C_Y: {}", show(f.height_m, "m"));
        let _ = writeln!(
            s,
            "- f_alpha (Fujii, formula): {:.4}; 1 + a_H: {}; 1 - t_R: {}\n",
            f.f_alpha,
            show(f.one_plus_a_h, ""),
            show(f.one_minus_t_r, "")
        );
        let _ = writeln!(
            s,
            "| component | form | beta | se | runs | dof | chi2 | p (one beta over speeds) | beta by speed | p (one beta over angles) | beta by angle |\n|---|---|---|---|---|---|---|---|---|---|---|"
        );
        for t in &f.terms {
            let _ = writeln!(s, "{}", term_row(t));
        }
        s.push('\n');
        for n in &f.notes {
            let _ = writeln!(s, "- {n}");
        }
        s.push('\n');
    }
    s
}
