//! One writer per Fluent format the example batch uses, and the run layouts real campaigns
//! leave behind (continuation files, restarts, a truncated last row, a per-zone report).
//! Every writer prints numbers as Fluent does (`%g` with the format's digits).

use super::history::{cfd_components, history};
use super::options::{Rng, SynthOptions};
use super::quirks::{Format, Layout, Quirks, RunName};
use crate::batch::frame::FrameMap;
use hydrosim::frame::Vec3;
use std::fmt::Write as _;

/// The report-file column names of the six CFD components.
const STANDARD_NAMES: [&str; 6] = [
    "force-x", "force-y", "force-z", "moment-x", "moment-y", "moment-z",
];

/// Where the force reports' moments are taken: the CFD point (-0.6, 0, 0), which is CO.
const FORCE_REPORT_CENTRE: Vec3 = [-0.6, 0.0, 0.0];

/// The files of one run: the manifest's file first, then any continuation files; paths
/// relative to the batch folder. `order` is the column order of a report file.
pub(super) fn write_run(
    rng: &mut Rng,
    name: &RunName,
    quirks: &Quirks,
    tau: [f64; 6],
    opts: &SynthOptions,
    frame: &FrameMap,
    order: [usize; 6],
) -> Vec<(String, String)> {
    let file = format!("runs/{}{}", name.stem, quirks.format.suffix());
    let n = opts.iterations;
    let centre = match quirks.format {
        Format::ForceReport | Format::Transcript => FORCE_REPORT_CENTRE,
        _ => [0.0; 3],
    };
    let target = cfd_components(frame, tau, centre);
    // A force report's prints (the last 200 iterations) come after its step.
    let prints_from = match quirks.format {
        Format::ForceReport | Format::Transcript => n.saturating_sub(250),
        _ => n,
    };
    let step = quirks
        .step
        .map(|s| {
            ((s.at_fraction * n as f64) as usize)
                .min(prints_from)
                .max(1)
        })
        .zip(quirks.step);
    let h = history(
        rng,
        target,
        n,
        quirks.history,
        step,
        opts.iteration_noise_rel,
    );
    let mut files = match quirks.format {
        Format::Full | Format::Seven => report_files(&name.stem, quirks, &h, order, file),
        Format::Xy => vec![(file, xy_file(&h))],
        Format::ForceReport | Format::Transcript => {
            let prints = if quirks.single_print {
                vec![n]
            } else {
                vec![n - 200, n - 100, n]
            };
            let ref_force = 0.5 * 1025.0 * name.speed_mps * name.speed_mps * 0.01485;
            let text = if quirks.format == Format::Transcript {
                transcript(&h, &prints, ref_force)
            } else {
                force_report(&h, &prints)
            };
            vec![(file, text)]
        }
    };
    if quirks.crlf {
        files[0].1 = files[0].1.replace('\n', "\r\n");
    }
    files
}

/// A report file (and its continuation files, as the layout says) of the history `h`.
fn report_files(
    stem: &str,
    quirks: &Quirks,
    h: &[[f64; 6]],
    order: [usize; 6],
    file: String,
) -> Vec<(String, String)> {
    let n = h.len();
    let per_zone = quirks.per_zone;
    let order = if per_zone { [0, 1, 2, 3, 4, 5] } else { order };
    let names: Vec<String> = if per_zone {
        ["fx", "fy", "fz", "mx", "my", "mz"]
            .iter()
            .flat_map(|b| ["hull", "rudder"].map(|z| format!("{b}({z})")))
            .collect()
    } else {
        order
            .iter()
            .map(|&c| STANDARD_NAMES[c].to_string())
            .collect()
    };
    let rows: Vec<(usize, [f64; 6])> = h
        .iter()
        .enumerate()
        .map(|(k, v)| (k + 1, order.map(|c| v[c])))
        .collect();
    let write_rows = |rows: &[(usize, [f64; 6])]| -> String {
        if per_zone {
            per_zone_file(rows, &names)
        } else {
            report_file(rows, &names, quirks.format, "force-mom-rfile")
        }
    };
    let mut all: Vec<(usize, [f64; 6])> = Vec::new();
    if quirks.step_zero {
        all.push((0, [0.0; 6]));
    }
    let mut files = Vec::new();
    match quirks.layout {
        Some(Layout::Continued) => {
            // Continuation file `_2` written after the run was resumed.
            let cut = n / 2;
            files.push((format!("runs/{stem}-rfile_2.out"), write_rows(&rows[cut..])));
            all.extend_from_slice(&rows[..cut]);
        }
        Some(Layout::ContinuedTwice) => {
            let (a, b) = (n / 3, 2 * n / 3);
            files.push((format!("runs/{stem}-rfile_1.out"), write_rows(&rows[a..b])));
            files.push((format!("runs/{stem}-rfile_1_1.out"), write_rows(&rows[b..])));
            all.extend_from_slice(&rows[..a]);
        }
        Some(Layout::Restarted) => {
            // Resumed from an older data file: iterations repeat; the later rows win.
            let stale: Vec<(usize, [f64; 6])> = rows[..n * 2 / 3]
                .iter()
                .map(|(k, v)| (*k, v.map(|x| x * 1.3)))
                .collect();
            all.extend_from_slice(&stale);
            all.extend_from_slice(&rows[n / 2..]);
        }
        Some(Layout::Truncated) | None => all.extend_from_slice(&rows),
    }
    let mut text = write_rows(&all);
    if quirks.layout == Some(Layout::Truncated) {
        // A crash mid-write leaves a truncated last row.
        let _ = write!(text, "{} {}", n + 1, fmt7(h[n - 1][0]));
    }
    files.insert(0, (file, text));
    files
}

/// A per-zone report file: hull and rudder columns of every component (0.9 and 0.1 of the
/// total), which the reader sums.
fn per_zone_file(rows: &[(usize, [f64; 6])], names: &[String]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "\"fm-per-zone-rfile\"");
    let _ = writeln!(s, "\"Iteration\" \"fx(hull) etc..\"");
    let q: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    let _ = writeln!(s, "(\"Iteration\" {})", q.join(" "));
    for (k, row) in rows {
        let _ = write!(s, "{k}");
        for v in row {
            let _ = write!(s, " {} {}", v * 0.9, v - v * 0.9);
        }
        s.push('\n');
    }
    s
}

/// An XY plot file: one curve per component, six digits.
fn xy_file(h: &[[f64; 6]]) -> String {
    let mut s =
        String::from("(title \"Force and moment history\")\n(labels \"Iteration\" \"force\")\n");
    for (c, name) in STANDARD_NAMES.iter().enumerate() {
        let _ = writeln!(s, "\n((xy/key/label \"{name}\")");
        for (k, row) in h.iter().enumerate() {
            let _ = writeln!(s, "{}\t{}", k + 1, fmt6(row[c]));
        }
        s.push_str(")\n");
    }
    s
}

/// A force-report file: vector blocks of forces and of moments at each print.
fn force_report(h: &[[f64; 6]], prints: &[usize]) -> String {
    let mut s = String::new();
    for &it in prints {
        let v = h[it - 1];
        s.push_str(&vector_block("Forces", "Forces [N]", [v[0], v[1], v[2]]));
        s.push('\n');
        s.push_str(&vector_block(
            "Moments - Moment Center (-0.6 0 0)",
            "Moments [N-m]",
            [v[3], v[4], v[5]],
        ));
        s.push('\n');
    }
    s
}

/// A transcript: residual lines, the GUI journal line, and a scalar block per direction of
/// the forces and of the moments at each print.
fn transcript(h: &[[f64; 6]], prints: &[usize], ref_force: f64) -> String {
    let n = h.len();
    let mut s = String::from("Welcome to ANSYS Fluent 2022 R2\n\n  iter  continuity  x-velocity  y-velocity  z-velocity           k     epsilon     time/iter\n");
    for &it in prints {
        let v = h[it - 1];
        let _ = writeln!(s, "{:>6}  1.0162e-05  2.3364e-07  1.9915e-07  2.0432e-07  4.1217e-06  7.5318e-06  0:00:02  {}", it, n - it);
        s.push_str("(cx-gui-do cx-activate-item \"Force Reports*PanelButtons*PushButton1(OK)\")\n");
        for (d, dir) in ["(1 0 0)", "(0 1 0)", "(0 0 1)"].iter().enumerate() {
            s.push_str(&scalar_block(
                &format!("Forces - Direction Vector {dir}"),
                "Forces [N]",
                v[d],
                ref_force,
            ));
            s.push('\n');
        }
        for (d, dir) in ["(1 0 0)", "(0 1 0)", "(0 0 1)"].iter().enumerate() {
            s.push_str(&scalar_block(
                &format!("Moments - Moment Center (-0.6 0 0) Moment Axis {dir}"),
                "Moments [N-m]",
                v[3 + d],
                ref_force,
            ));
            s.push('\n');
        }
    }
    s
}

/// `digits` significant digits as C's `%g` prints them: fixed notation with trailing zeros
/// trimmed for `1e-4 <= |v| < 10^digits`, otherwise scientific with a signed two-digit
/// exponent (`-7.221022e-06`).
fn fmt_sig(v: f64, digits: usize) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if a >= 1e-4 && a < 10f64.powi(digits as i32) {
        let decimals = (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.*e}", digits - 1);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let e: i32 = e.parse().unwrap_or(0);
        format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
    }
}

/// Seven significant digits, as Fluent's default report output (`0.3308057`).
fn fmt7(v: f64) -> String {
    fmt_sig(v, 7)
}

/// Eight significant digits, as Fluent's force reports.
fn fmt8(v: f64) -> String {
    fmt_sig(v, 8)
}

/// Six significant digits (`%g`), as XY files.
fn fmt6(v: f64) -> String {
    fmt_sig(v, 6)
}

fn report_file(rows: &[(usize, [f64; 6])], names: &[String], fmt: Format, title: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "\"{title}\"");
    let _ = writeln!(s, "\"Iteration\" \"{} etc..\"", names[0]);
    let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    let _ = writeln!(s, "(\"Iteration\" {})", quoted.join(" "));
    for (k, row) in rows {
        let _ = write!(s, "{k}");
        for v in row.iter() {
            let t = if fmt == Format::Seven {
                fmt7(*v)
            } else {
                format!("{v}")
            };
            let _ = write!(s, " {t}");
        }
        s.push('\n');
    }
    s
}

/// Zone split of a total: (zone, share) and the pressure share.
const ZONES: [(&str, f64); 3] = [("hull", 0.9), ("rudder", 0.04), ("thruster", 0.06)];
const PRESSURE_SHARE: f64 = 0.85;

fn pad(s: &str, w: usize) -> String {
    format!("{s:<w$}")
}

fn vector_block(title: &str, group: &str, v: Vec3) -> String {
    let trip = |x: Vec3| format!("({} {} {})", fmt8(x[0]), fmt8(x[1]), fmt8(x[2]));
    let mut s = String::new();
    let _ = writeln!(s, "{}", pad(title, 118));
    let _ = writeln!(s, "{}{}", pad("", 26), pad(group, 92));
    let _ = writeln!(
        s,
        "{}{}{}Total",
        pad("Zone", 26),
        pad("Pressure", 46),
        pad("Viscous", 46)
    );
    let row = |name: &str, share: f64| {
        let p = v.map(|x| x * share * PRESSURE_SHARE);
        let vv = v.map(|x| x * share * (1.0 - PRESSURE_SHARE));
        let t = v.map(|x| x * share);
        format!(
            "{}{}{}{}\n",
            pad(name, 26),
            pad(&trip(p), 46),
            pad(&trip(vv), 46),
            trip(t)
        )
    };
    zone_rows(&mut s, &[25, 45, 45, 45], row);
    s
}

/// The zones' rows, a dashed rule of the columns' `widths`, and the net row (the exact
/// total, printed like the zones).
fn zone_rows(s: &mut String, widths: &[usize], row: impl Fn(&str, f64) -> String) {
    for (z, share) in ZONES {
        s.push_str(&row(z, share));
    }
    let rule: Vec<String> = widths.iter().map(|&w| "-".repeat(w)).collect();
    let _ = writeln!(s, "{}", rule.join(" "));
    s.push_str(&row("Net", 1.0));
}

fn scalar_block(title: &str, group: &str, t: f64, ref_force: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{title}");
    let _ = writeln!(s, "{}{}Coefficients", pad("", 26), pad(group, 48));
    let _ = writeln!(
        s,
        "{}{}{}{}{}{}Total",
        pad("Zone", 26),
        pad("Pressure", 16),
        pad("Viscous", 16),
        pad("Total", 16),
        pad("Pressure", 16),
        pad("Viscous", 16)
    );
    let row = |name: &str, share: f64| {
        let p = t * share * PRESSURE_SHARE;
        let v = t * share * (1.0 - PRESSURE_SHARE);
        let tt = t * share;
        format!(
            "{}{}{}{}{}{}{}\n",
            pad(name, 26),
            pad(&fmt8(p), 16),
            pad(&fmt8(v), 16),
            pad(&fmt8(tt), 16),
            pad(&fmt8(p / ref_force), 16),
            pad(&fmt8(v / ref_force), 16),
            fmt8(tt / ref_force)
        )
    };
    zone_rows(&mut s, &[25, 15, 15, 15, 15, 15, 15], row);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seven_digit_format_matches_fluent_examples() {
        assert_eq!(fmt7(0.33080571), "0.3308057");
        assert_eq!(fmt7(-7.2210224e-06), "-7.221022e-06");
        assert_eq!(fmt7(250.0), "250");
        assert_eq!(fmt8(-147.303891), "-147.30389");
    }
}
