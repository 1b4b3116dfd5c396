//! OpenFOAM and STAR-CCM+ runs in a batch: a real OpenFOAM sphere series fitted and checked
//! against an independent least squares and a published drag correlation, and every layout
//! (the Foundation's and ESI's forces, coefficients, restarts, case folders, STAR-CCM+
//! exports) read into the same judgement and fits as Fluent's. The headers are those of
//! the real files `tests/fixtures/openfoam/README.md` lists.

use crate::write;
use hydrofit::batch::{self, RunFormat, Status};
use hydrosim::frame::{Direction, VelocityAxis};
use std::path::Path;

/// White's sphere drag correlation (White, Viscous Fluid Flow, 2nd ed. 1991, eq. 3-225),
/// `Cd = 24 / Re + 6 / (1 + sqrt(Re)) + 0.4`, within about 10 % for 0 < Re < 2e5.
fn white_cd(re: f64) -> f64 {
    24.0 / re + 6.0 / (1.0 + re.sqrt()) + 0.4
}

/// Haberman & Sayre (1958)'s wall factor of a sphere of diameter ratio `lambda` in a
/// cylinder, creeping flow: the drag over Stokes's `3 pi mu d U`.
fn haberman_sayre(lambda: f64) -> f64 {
    (1.0 - 0.75857 * lambda.powi(5))
        / (1.0 - 2.1050 * lambda + 2.0865 * lambda.powi(3) - 1.7068 * lambda.powi(5)
            + 0.72603 * lambda.powi(6))
}

/// Weighted least squares `y = L u + Q u |u|`, weights `w`, by the normal equations.
fn wls(u: &[f64], y: &[f64], w: &[f64]) -> [f64; 2] {
    let (mut a, mut b, mut c, mut p, mut q) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for ((&v, &t), &wi) in u.iter().zip(y).zip(w) {
        let (x1, x2) = (v, v * v.abs());
        a += wi * x1 * x1;
        b += wi * x1 * x2;
        c += wi * x2 * x2;
        p += wi * x1 * t;
        q += wi * x2 * t;
    }
    let det = a * c - b * b;
    [(c * p - b * q) / det, (a * q - b * p) / det]
}

/// HyDaMaCa's 0.1 m sphere in water at 10 speeds from 1e-4 to 8e-4 m/s (Re 10 to 80),
/// OpenFOAM 10 `forces.dat` files as the repository keeps them: the fitted surge damping is
/// the weighted least squares of the converged means, and lies where the physics puts it.
#[test]
fn a_real_openfoam_sphere_series_fits_its_least_squares_and_the_physics_bounds() {
    let dir = crate::root().join("tests/fixtures/openfoam/hydamaca-sphere-10cm");
    let b = batch::load(&dir).unwrap();
    assert_eq!(b.samples.len(), 10);
    assert!(b
        .samples
        .iter()
        .all(|s| s.format == RunFormat::OpenFoamForces));
    assert!(b.samples.iter().all(|s| s.status != Status::NotConverged));
    // An independent reading of each file: the window's mean of pressure + viscous x (the
    // row at t = 0, the initial field, left out), and of the pressure part alone.
    for (k, s) in b.samples.iter().enumerate() {
        let text =
            std::fs::read_to_string(dir.join(format!("runs/forces_x_linear_{k}.dat"))).unwrap();
        let rows: Vec<Vec<f64>> = text
            .lines()
            .filter(|l| !l.starts_with('#'))
            .skip(1)
            .map(|l| {
                l.replace(['(', ')'], " ")
                    .split_whitespace()
                    .map(|x| x.parse().unwrap())
                    .collect()
            })
            .collect();
        let w = &rows[s.stats[0].start..s.stats[0].start + s.stats[0].n];
        let mean = |f: fn(&Vec<f64>) -> f64| w.iter().map(f).sum::<f64>() / w.len() as f64;
        let total = mean(|r| r[1] + r[4]);
        let pressure = mean(|r| r[1]);
        assert!(
            (s.tau[0] - total).abs() < 1e-12 * total.abs(),
            "{k}: {} {total}",
            s.tau[0]
        );
        assert_eq!(s.parts[0].part, hydrofit::openfoam::LoadPart::Pressure);
        assert!(
            (s.parts[0].tau[0] - pressure).abs() < 1e-12 * pressure.abs(),
            "{k}"
        );
    }
    let (file, _) = hydrofit::fit::assemble::fit_batch(&b).unwrap();
    let set = file
        .sets
        .iter()
        .find(|s| s.set.axis == VelocityAxis::U && s.set.direction == Direction::Positive)
        .unwrap();
    let (l, q) = (set.set.linear[0], set.set.quadratic[0]);
    let se = set.stats[0].std_error;
    // An independent weighted least squares of the same converged means.
    let u: Vec<f64> = b.samples.iter().map(|s| s.velocity[0]).collect();
    let x: Vec<f64> = b.samples.iter().map(|s| s.tau[0]).collect();
    let w: Vec<f64> = b
        .samples
        .iter()
        .map(|s| s.uncertainty[0].powi(-2))
        .collect();
    let [lw, qw] = wls(&u, &x, &w);
    println!(
        "fit L {l:.4e} +- {:.1e}, Q {q:.4} +- {:.3}; WLS L {lw:.4e}, Q {qw:.4}",
        se[0], se[1]
    );
    assert!((l - lw).abs() < 0.5 * se[0] && (q - qw).abs() < 0.5 * se[1]);
    // Physics: the linear term lies between Stokes's drag in an unbounded fluid, 3 pi mu d,
    // and the same in the case's 0.3 m square duct (Haberman & Sayre's creeping-flow wall
    // factor at the equal-area diameter ratio 0.295: 2.33, for no-slip walls; the case's
    // slip walls confine less, so it bounds from above); the runs' Reynolds numbers (10 to
    // 80) take the wall effect down from that bound.
    let (rho, nu, d) = (1000.0, 1e-6, 0.1);
    let stokes = 3.0 * std::f64::consts::PI * rho * nu * d;
    let lambda = d / (0.3 * 2.0 / std::f64::consts::PI.sqrt());
    let confined = stokes * haberman_sayre(lambda);
    println!(
        "Stokes {stokes:.4e}, confined {confined:.4e} (factor {:.3})",
        confined / stokes
    );
    assert!(-l > stokes && -l < 1.05 * confined, "L {l}");
    // White's correlation over the same speeds: the fitted force is above it by the
    // blockage, most at the lowest Reynolds number, and within the confined bound.
    let area = std::f64::consts::PI * d * d / 4.0;
    for &v in &u {
        let f_white = 0.5 * rho * area * v * v * white_cd(v * d / nu);
        let f_fit = -(l * v + q * v * v);
        let ratio = f_fit / f_white;
        println!("U {v:.3e} Re {:.0}: fit / White {ratio:.3}", v * d / nu);
        assert!(
            ratio > 1.0 && ratio < haberman_sayre(lambda),
            "{v}: {ratio}"
        );
    }
}

const ORG_HEAD: &str = "# Forces\n# CofR        : (CENTRE)\n# Time        forces(pressure viscous)\tmoments(pressure viscous)\n";
const ESI_FORCE_HEAD: &str = "# Force       \n# CofR        : (CENTRE)\n#\n# Time        \ttotal_x total_y total_z\tpressure_x pressure_y pressure_z\tviscous_x viscous_y viscous_z\n";

/// A steady history of `n` rows from time `t0` (step `dt`): a start-up spike of 10^4 times
/// the force in the first row, then `f` with a decaying transient and a small wiggle.
fn rows(t0: f64, dt: f64, n: usize, f: [f64; 6], spike: bool) -> Vec<(f64, [f64; 6])> {
    (0..n)
        .map(|k| {
            let t = t0 + dt * k as f64;
            let e = (-(k as f64) / 15.0).exp();
            let wig = 1e-4 * ((k * 7919 % 101) as f64 / 50.0 - 1.0);
            let mut v = f.map(|x| x * (1.0 + 0.2 * e + wig));
            if spike && k == 0 {
                v = f.map(|x| x * 1e4);
            }
            (t, v)
        })
        .collect()
}

/// The Foundation's grouped layout: pressure 90 % and viscous 10 % of each value.
fn org_file(centre: &str, rows: &[(f64, [f64; 6])]) -> String {
    let mut s = ORG_HEAD.replace("CENTRE", centre);
    for (t, v) in rows {
        let p = v.map(|x| 0.9 * x);
        let vis = v.map(|x| 0.1 * x);
        s.push_str(&format!(
            "{t}\t(({:e} {:e} {:e}) ({:e} {:e} {:e})) (({:e} {:e} {:e}) ({:e} {:e} {:e}))\n",
            p[0], p[1], p[2], vis[0], vis[1], vis[2], p[3], p[4], p[5], vis[3], vis[4], vis[5]
        ));
    }
    s
}

/// ESI's column layout of one kind (`base` 0 forces, 3 moments): total, pressure, viscous.
fn esi_file(title: &str, centre: &str, base: usize, rows: &[(f64, [f64; 6])]) -> String {
    let mut s = ESI_FORCE_HEAD
        .replace("# Force", &format!("# {title}"))
        .replace("CENTRE", centre);
    for (t, v) in rows {
        let tot = &v[base..base + 3];
        s.push_str(&format!("{t}"));
        for k in [1.0, 0.9, 0.1] {
            for x in tot {
                s.push_str(&format!(" {:e}", k * x));
            }
        }
        s.push('\n');
    }
    s
}

fn batch_dir(cases: &str, toml: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "cases.csv",
        &format!("file,rudder_deg,axis,direction,speed_mps\n{cases}"),
    );
    write(
        dir.path(),
        "batch.toml",
        &format!("density_kg_m3 = 1000.0\n{toml}\n[grid]\nallow_partial = true\n"),
    );
    dir
}

const F: [f64; 6] = [-12.5, 0.4, 3.0, 0.05, -0.8, 0.02];

fn load_err(dir: &Path) -> String {
    batch::load(dir)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default()
}

#[test]
fn a_case_folder_with_a_restart_gives_one_history_later_rows_winning() {
    let dir = batch_dir("caseA,0,x,-,1.0\n", "");
    let a = dir.path().join("caseA/postProcessing/forces");
    // The first run wrote to t = 6; the restart from t = 4 wrote again from there.
    write(
        &a,
        "0/forces.dat",
        &org_file("0 0 0", &rows(0.0, 0.01, 601, F, true)),
    );
    let later: Vec<_> = rows(4.0, 0.01, 801, F, false)
        .into_iter()
        .map(|(t, v)| (t, v.map(|x| x * 1.001)))
        .collect();
    write(&a, "4/forces.dat", &org_file("0 0 0", &later));
    // Other function objects of the case are not force output.
    write(
        dir.path(),
        "caseA/postProcessing/residuals/0/solverInfo.dat",
        "# Solver information\n# Time Ux_initial\n1 0.1\n",
    );
    // The merged history: the first run to t < 4, the restart from t = 4, no time twice.
    let files: Vec<_> = hydrofit::openfoam::case::run_files(&dir.path().join("caseA"), None)
        .unwrap()
        .into_iter()
        .map(|p| {
            let f = hydrofit::openfoam::read(&p).unwrap();
            (p, f)
        })
        .collect();
    let h = hydrofit::openfoam::case::history(files, &Default::default(), dir.path()).unwrap();
    assert_eq!(h.time.len(), 400 + 801, "{}", h.time.len());
    assert!(h.time.windows(2).all(|w| w[0] < w[1]));
    let first_later = h.totals[0].as_ref().unwrap()[400];
    assert!((first_later - later[0].1[0]).abs() < 1e-12 * later[0].1[0].abs());
    let b = batch::load(dir.path()).unwrap();
    let s = &b.samples[0];
    assert_eq!(s.format, RunFormat::OpenFoamForces);
    assert_eq!(s.inputs.len(), 2, "{:?}", s.inputs);
    let notes = s.notes.join("; ");
    assert!(
        notes.contains("rows from t = 4 on replaced by the later file"),
        "{notes}"
    );
    // The later run's level (x 1.001) is what the window sees.
    assert!(
        (s.tau[0] / (F[0] * 1.001) - 1.0).abs() < 2e-4,
        "{}",
        s.tau[0]
    );
    assert_eq!(s.status, Status::Converged, "{notes}");
    // Moments about CofR (0 0 0), the CFD origin = CO: unchanged.
    assert!((s.tau[4] / (F[4] * 1.001) - 1.0).abs() < 2e-4);
    // Pressure 90 %, viscous 10 % of the total.
    assert_eq!(s.parts.len(), 2);
    assert!((s.parts[0].tau[0] / s.tau[0] - 0.9).abs() < 1e-9);
}

#[test]
fn a_restart_about_another_centre_is_refused_as_one_history() {
    let dir = batch_dir("caseA,0,x,-,1.0\n", "");
    let a = dir.path().join("caseA/postProcessing/forces");
    write(
        &a,
        "0/forces.dat",
        &org_file("0 0 0", &rows(0.0, 0.01, 300, F, true)),
    );
    write(
        &a,
        "3/forces.dat",
        &org_file("0.5 0 0", &rows(3.0, 0.01, 300, F, false)),
    );
    let e = load_err(dir.path());
    assert!(
        e.contains("3/forces.dat") && e.contains("CofR") && e.contains("not the same history"),
        "{e}"
    );
}

#[test]
fn esi_force_and_moment_files_with_a_suffixed_restart_and_a_centre_away_from_co() {
    let dir = batch_dir("caseB,0,x,-,1.0\n", "");
    let d = dir.path().join("caseB/postProcessing/forces/0");
    let first = rows(0.0, 1.0, 500, F, true);
    // `force_0.dat` beside `force.dat`: the run started again at 0 and wrote 900 rows.
    let again: Vec<_> = rows(0.0, 1.0, 900, F, true)
        .into_iter()
        .map(|(t, v)| (t, v.map(|x| x * 0.999)))
        .collect();
    write(&d, "force.dat", &esi_file("Force", "0.5 0 0", 0, &first));
    write(&d, "moment.dat", &esi_file("Moment", "0.5 0 0", 3, &first));
    write(&d, "force_0.dat", &esi_file("Force", "0.5 0 0", 0, &again));
    write(
        &d,
        "moment_0.dat",
        &esi_file("Moment", "0.5 0 0", 3, &again),
    );
    let b = batch::load(dir.path()).unwrap();
    let s = &b.samples[0];
    assert_eq!(s.inputs.len(), 4);
    // Not doubled: the total column is the force.
    assert!(
        (s.tau[0] / (0.999 * F[0]) - 1.0).abs() < 2e-4,
        "{}",
        s.tau[0]
    );
    // Moments moved from CofR (0.5 0 0) to CO: M_CO = M_C + r x F, r = (0.5, 0, 0).
    let k = 0.999;
    let m_y = k * F[4] + 0.5 * 0.0 - 0.0 * 0.0 - 0.5 * k * F[2];
    let m_z = k * F[5] + 0.5 * k * F[1];
    assert!(
        (s.tau[4] - m_y).abs() < 3e-4 * m_y.abs(),
        "{} {m_y}",
        s.tau[4]
    );
    assert!(
        (s.tau[5] - m_z).abs() < 3e-4 * m_z.abs(),
        "{} {m_z}",
        s.tau[5]
    );
    assert!(
        s.notes.join("; ").contains("replaced by the later file"),
        "{:?}",
        s.notes
    );
}

#[test]
fn several_force_objects_need_the_batch_to_name_one() {
    let dir = batch_dir("caseC,0,x,-,1.0\n", "");
    let pp = dir.path().join("caseC/postProcessing");
    write(
        &pp,
        "forces_hull/0/forces.dat",
        &org_file("0 0 0", &rows(0.0, 0.01, 300, F, true)),
    );
    let rudder = F.map(|x| x * 0.1);
    write(
        &pp,
        "forces_rudder/0/forces.dat",
        &org_file("0 0 0", &rows(0.0, 0.01, 300, rudder, true)),
    );
    let e = load_err(dir.path());
    assert!(
        e.contains("'forces_hull', 'forces_rudder'") && e.contains("[openfoam] object"),
        "{e}"
    );
    let toml = std::fs::read_to_string(dir.path().join("batch.toml")).unwrap();
    write(
        dir.path(),
        "batch.toml",
        &toml.replace(
            "density_kg_m3 = 1000.0\n",
            "density_kg_m3 = 1000.0\n[openfoam]\nobject = \"forces_rudder\"\n",
        ),
    );
    let b = batch::load(dir.path()).unwrap();
    assert!((b.samples[0].tau[0] / rudder[0] - 1.0).abs() < 2e-4);
    write(
        dir.path(),
        "batch.toml",
        &toml.replace(
            "density_kg_m3 = 1000.0\n",
            "density_kg_m3 = 1000.0\n[openfoam]\nobject = \"forces_keel\"\n",
        ),
    );
    let e = load_err(dir.path());
    assert!(
        e.contains("forces_keel") && e.contains("'forces_hull', 'forces_rudder'"),
        "{e}"
    );
}

/// A `coefficient.dat` of either column order times `q A` gives the force file of the same
/// run.
#[test]
fn coefficients_of_either_order_give_the_forces_of_the_same_run() {
    let (u, a_ref, l_ref, rho) = (2.0, 0.05, 1.2, 1000.0);
    let qa = 0.5 * rho * u * u * a_ref;
    let hist = rows(0.0, 1.0, 400, F, true);
    let head = |order: &str| {
        format!(
            "# Force coefficients\n# dragDir : (1 0 0)\n# sideDir : (0 1 0)\n# liftDir : (0 0 1)\n\
             # rollAxis : (1 0 0)\n# pitchAxis : (0 1 0)\n# yawAxis : (0 0 1)\n# magUInf : {u}\n\
             # lRef : {l_ref}\n# Aref : {a_ref}\n# CofR : (0 0 0)\n#\n# Time {order}\n"
        )
    };
    // The coefficients of a row: forces over q A, moments over q A lRef.
    let coeffs = |v: &[f64; 6]| -> [f64; 6] {
        std::array::from_fn(|k| v[k] / if k < 3 { qa } else { qa * l_ref })
    };
    let v2006 = hist.iter().fold(
        head("Cd Cs Cl CmRoll CmPitch CmYaw Cd(f) Cd(r) Cs(f) Cs(r) Cl(f) Cl(r)"),
        |mut s, (t, v)| {
            let c = coeffs(v);
            s.push_str(&format!(
                "{t} {:e} {:e} {:e} {:e} {:e} {:e} 0 0 0 0 0 0\n",
                c[0], c[1], c[2], c[3], c[4], c[5]
            ));
            s
        },
    );
    let v2312 = hist.iter().fold(
        head("Cd Cd(f) Cd(r) Cl Cl(f) Cl(r) CmPitch CmRoll CmYaw Cs Cs(f) Cs(r)"),
        |mut s, (t, v)| {
            let c = coeffs(v);
            s.push_str(&format!(
                "{t} {:e} 0 0 {:e} 0 0 {:e} {:e} {:e} {:e} 0 0\n",
                c[0], c[2], c[4], c[3], c[5], c[1]
            ));
            s
        },
    );
    let dir = batch_dir(
        "c2006.dat,0,x,-,1.0\nc2312.dat,0,x,-,1.5\nforces.dat,0,x,-,2.0\n",
        "",
    );
    write(dir.path(), "c2006.dat", &v2006);
    write(dir.path(), "c2312.dat", &v2312);
    write(dir.path(), "forces.dat", &org_file("0 0 0", &hist));
    let b = batch::load(dir.path()).unwrap();
    assert_eq!(b.samples[0].format, RunFormat::OpenFoamCoefficients);
    assert_eq!(b.samples[1].format, RunFormat::OpenFoamCoefficients);
    for s in &b.samples[..2] {
        for c in 0..6 {
            let want = b.samples[2].tau[c];
            assert!(
                (s.tau[c] - want).abs() < 1e-5 * want.abs(),
                "{c}: {} {want}",
                s.tau[c]
            );
        }
    }
    // Without magUInf in the header nor in batch.toml: refused, saying where to put it.
    write(
        dir.path(),
        "c2006.dat",
        &v2006.replace(&format!("# magUInf : {u}\n"), ""),
    );
    let e = load_err(dir.path());
    assert!(
        e.contains("c2006.dat") && e.contains("magUInf") && e.contains("mag_u_inf_mps"),
        "{e}"
    );
    let toml = format!(
        "density_kg_m3 = 1000.0\n[openfoam]\nmag_u_inf_mps = {u}\n[grid]\nallow_partial = true\n"
    );
    write(dir.path(), "batch.toml", &toml);
    let b = batch::load(dir.path()).unwrap();
    assert!((b.samples[0].tau[0] - b.samples[2].tau[0]).abs() < 1e-5 * b.samples[2].tau[0].abs());
}

/// STAR-CCM+ monitor exports (iterations, or physical time with unequal steps) and a report
/// summary, in one batch with an OpenFOAM run and a Fluent report file.
#[test]
fn star_ccm_exports_and_three_solvers_in_one_batch() {
    let hist = rows(0.0, 1.0, 600, F, true);
    let mut mon = String::from("\"Iteration\",\"Fx Monitor: Force (N)\",\"Fy Monitor: Force (N)\",\"Fz Monitor: Force (N)\",\"Mx Monitor: Moment (N-m)\",\"My Monitor: Moment (N-m)\",\"Mz Monitor: Moment (N-m)\"\n");
    for (t, v) in &hist {
        mon.push_str(&format!(
            "{},{:e},{:e},{:e},{:e},{:e},{:e}\n",
            *t as u64 + 1,
            v[0],
            v[1],
            v[2],
            v[3],
            v[4],
            v[5]
        ));
    }
    // Physical time in growing steps, forces in kN.
    let mut timed = String::from("\"Physical Time: Physical Time (s)\",\"Fx Monitor: Force (kN)\",\"Fy Monitor: Force (kN)\",\"Fz Monitor: Force (kN)\",\"Mx Monitor: Moment (kN-m)\",\"My Monitor: Moment (kN-m)\",\"Mz Monitor: Moment (kN-m)\"\n");
    let mut t = 0.0;
    for (k, (_, v)) in hist.iter().enumerate() {
        t += 0.01 * (1.0 + (k % 3) as f64);
        timed.push_str(&format!(
            "{t},{:e},{:e},{:e},{:e},{:e},{:e}\n",
            v[0] / 1e3,
            v[1] / 1e3,
            v[2] / 1e3,
            v[3] / 1e3,
            v[4] / 1e3,
            v[5] / 1e3
        ));
    }
    let last = hist.last().unwrap().1;
    let summary = format!(
        "Report Name, Value, Unit, \nFx, {:e}, N, \nFy, {:e}, N, \nFz, {:e}, N, \nMx, {:e}, N-m, \nMy, {:e}, N-m, \nMz, {:e}, N-m, \n",
        last[0], last[1], last[2], last[3], last[4], last[5]
    );
    let src = crate::root().join("cfd_results/example");
    let fluent = std::fs::read_to_string(src.join("cases.csv")).unwrap();
    let row = fluent
        .lines()
        .find(|l| l.ends_with(".out,0,x,-,0.9") || l.contains(".out,0,x,-,"))
        .unwrap()
        .to_string();
    let fluent_file = row.split(',').next().unwrap().to_string();
    let dir = batch_dir(
        &format!("star.csv,0,x,-,1.0\nstar-time.csv,0,x,-,1.2\nstar-summary.csv,0,x,-,1.4\nfoam.dat,0,x,-,1.6\n{row}\n"),
        "",
    );
    write(dir.path(), "star.csv", &mon);
    write(dir.path(), "star-time.csv", &timed);
    write(dir.path(), "star-summary.csv", &summary);
    write(dir.path(), "foam.dat", &org_file("0 0 0", &hist));
    std::fs::create_dir_all(dir.path().join("runs")).unwrap();
    std::fs::copy(src.join(&fluent_file), dir.path().join(&fluent_file)).unwrap();
    let b = batch::load(dir.path()).unwrap();
    let formats: Vec<RunFormat> = b.samples.iter().map(|s| s.format).collect();
    assert_eq!(
        formats,
        [
            RunFormat::StarMonitors,
            RunFormat::StarMonitors,
            RunFormat::StarSummary,
            RunFormat::OpenFoamForces,
            RunFormat::ReportFile
        ]
    );
    for s in &b.samples[..4] {
        for (c, f) in F.iter().enumerate() {
            assert!(
                (s.tau[c] / f - 1.0).abs() < 2e-3,
                "{}: {c} {}",
                s.case.file,
                s.tau[c]
            );
        }
    }
    assert!(b.samples[1].segment.flow_time && !b.samples[0].segment.flow_time);
    assert_eq!(b.samples[2].status, Status::Unchecked);
    let summary = hydrofit::cli::summary(&b);
    assert!(
        summary.contains(
            "1 OpenFOAM force histories, 2 STAR-CCM+ monitor exports, 1 STAR-CCM+ report summaries"
        ),
        "{summary}"
    );
    // The samples table has the parts' columns for the OpenFOAM run only.
    let df = batch::table::samples_frame(&b.samples).unwrap();
    let xp = df.column("X_pressure").unwrap().f64().unwrap();
    assert!(xp.get(0).is_none() && (xp.get(3).unwrap() / b.samples[3].tau[0] - 0.9).abs() < 1e-9);
}

#[test]
fn an_unknown_layout_is_refused_naming_its_header_line() {
    let dir = batch_dir("probes.dat,0,x,-,1.0\n", "");
    write(
        dir.path(),
        "probes.dat",
        "# Probe 0 (0.1 0 0)\n# Time        0\n0.1 1.0\n",
    );
    let e = load_err(dir.path());
    assert!(e.contains("probes.dat:2") && e.contains("# Time 0"), "{e}");
    let dir = batch_dir("empty,0,x,-,1.0\n", "");
    std::fs::create_dir_all(dir.path().join("empty/postProcessing")).unwrap();
    let e = load_err(dir.path());
    assert!(e.contains("no OpenFOAM force output"), "{e}");
}
