//! Exports to gz-sim and UUV Simulator: every number written reads back exactly, the forces
//! the targets compute from the file (by their own laws, in their own axes) are hydrosim's
//! for single-axis motion to within the one stated approximation, bad requests are refused,
//! and the targets' own parsers (urdfdom's `check_urdf`, sdformat) load the files where they
//! are installed.

use crate::root;
use hydrofit::export::{self, Body, Fossen, Target};
use hydrosim::coefficients::CoefficientFile;
use hydrosim::frame::{Direction, VelocityAxis};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

const OPTIONS: export::Options = export::Options {
    thruster_m: [-0.66, 0.0, 0.0],
    speed_mps: 1.0,
};

fn example() -> CoefficientFile {
    hydrofit::simulate::read_coefficients(&root().join("coefficients/example.json")).unwrap()
}

fn reduce(rudder: f64) -> (CoefficientFile, Fossen) {
    let file = example();
    let f = export::reduce(
        &file,
        rudder,
        Body::of(&hydrosim::robot::Robot::default(), 0.0),
        Path::new("example.json"),
    )
    .unwrap();
    (file, f)
}

/// The numbers of an element's text.
fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect()
}

/// The gz plugin's damping tags, parsed.
fn gz_tags(sdf: &str) -> BTreeMap<String, f64> {
    let doc = roxmltree::Document::parse(sdf).unwrap();
    let plugin = doc
        .descendants()
        .find(|n| n.has_tag_name("plugin"))
        .unwrap();
    assert_eq!(
        plugin.attribute("name"),
        Some("gz::sim::systems::Hydrodynamics")
    );
    plugin
        .children()
        .filter(|n| n.is_element() && n.tag_name().name() != "link_name")
        .map(|n| {
            (
                n.tag_name().name().to_string(),
                n.text().unwrap().parse().unwrap(),
            )
        })
        .collect()
}

/// gz-sim's damping force (Hydrodynamics.cc, buildDampingMatrix and the applied wrench
/// `-(Dmat v)`): `tau_i = sum_j (lin_ij + sum_k quadAbs_ijk |v_k| + quad_ijk v_k) v_j`, in
/// the link's axes.
fn gz_force(tags: &BTreeMap<String, f64>, v: [f64; 6]) -> [f64; 6] {
    let (f, s) = (
        ['x', 'y', 'z', 'k', 'm', 'n'],
        ['U', 'V', 'W', 'P', 'Q', 'R'],
    );
    let get = |name: String| tags.get(&name).copied().unwrap_or(0.0);
    std::array::from_fn(|i| {
        (0..6)
            .map(|j| {
                let mut c = get(format!("{}{}", f[i], s[j]));
                for k in 0..6 {
                    c += get(format!("{}{}abs{}", f[i], s[j], s[k])) * v[k].abs();
                    c += get(format!("{}{}{}", f[i], s[j], s[k])) * v[k];
                }
                c * v[j]
            })
            .sum()
    })
}

/// FRD to FLU and back (a rotation by pi about x).
const T: [f64; 6] = [1.0, -1.0, -1.0, 1.0, -1.0, -1.0];

/// The allowance of the one approximation of the sets: half the difference of the two
/// directions' linear terms times the speed.
fn allowance(file: &CoefficientFile, rudder: f64, axis: VelocityAxis, i: usize, v: f64) -> f64 {
    let p = file.set_at(rudder, axis, Direction::Positive).unwrap();
    let n = file.set_at(rudder, axis, Direction::Negative).unwrap();
    0.5 * (p.linear[i] - n.linear[i]).abs() * v.abs() + 1e-12 * (1.0 + v * v)
}

#[test]
fn the_gz_export_reads_back_exactly_and_gz_sims_law_gives_hydrosims_forces() {
    for rudder in [0.0, -7.5, -3.0] {
        let (file, f) = reduce(rudder);
        let out = export::export(Target::Gz, &f, "example.json", OPTIONS);
        let tags = gz_tags(&out.text);
        // Every tag is a term of the reduction, exactly.
        for (name, v) in &tags {
            let want = hydrofit::export::gz::damping_tags(&f)
                .into_iter()
                .find(|(n, _)| n == name)
                .map(|(_, v)| v);
            assert_eq!(Some(*v), want, "{name}");
        }
        assert_eq!(tags.len(), hydrofit::export::gz::damping_tags(&f).len());
        // The forces gz-sim computes from the file, in FLU, turned back to FRD, against
        // hydrosim's at single-axis motions ahead and astern (rotational terms included).
        for axis in VelocityAxis::ALL {
            for v in [-1.3, -0.4, 0.25, 1.1] {
                let mut nu = [0.0; 6];
                nu[axis.index()] = v;
                let flu: [f64; 6] = std::array::from_fn(|k| T[k] * nu[k]);
                let g = gz_force(&tags, flu);
                let want = file.damping(nu, rudder.to_radians()).unwrap();
                for i in 0..6 {
                    let got = T[i] * g[i];
                    let tol = allowance(&file, rudder, axis, i, v) + 1e-9 * want[i].abs();
                    assert!(
                        (got - want[i]).abs() <= tol,
                        "rudder {rudder}, {axis} = {v}, component {i}: gz {got} hydrosim {}",
                        want[i]
                    );
                }
            }
        }
        for w in [-0.7, 0.5] {
            for k in 3..6 {
                let mut nu = [0.0; 6];
                nu[k] = w;
                let flu: [f64; 6] = std::array::from_fn(|m| T[m] * nu[m]);
                let g = gz_force(&tags, flu);
                let want = file.damping(nu, rudder.to_radians()).unwrap();
                assert!((T[k] * g[k] - want[k]).abs() <= 1e-12 * (1.0 + want[k].abs()));
            }
        }
        // The added mass, in FLU, positive on the diagonal.
        let doc = roxmltree::Document::parse(&out.text).unwrap();
        let am = doc
            .descendants()
            .find(|n| n.has_tag_name("fluid_added_mass"))
            .unwrap();
        let names = ['x', 'y', 'z', 'p', 'q', 'r'];
        for i in 0..6 {
            for j in i..6 {
                let tag = format!("{}{}", names[i], names[j]);
                let v: f64 = am
                    .children()
                    .find(|n| n.has_tag_name(tag.as_str()))
                    .unwrap()
                    .text()
                    .unwrap()
                    .parse()
                    .unwrap();
                assert_eq!(v, T[i] * T[j] * file.added_mass.matrix[i][j], "{tag}");
            }
        }
        let mass: f64 = doc
            .descendants()
            .find(|n| n.has_tag_name("mass"))
            .unwrap()
            .text()
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(mass, 17.5);
    }
}

/// UUV Simulator's matrices, parsed: `(added_mass, linear, forward_speed, quadratic)`.
fn uuv_matrices(urdf: &str) -> [[[f64; 6]; 6]; 4] {
    let doc = roxmltree::Document::parse(urdf).unwrap();
    let model = doc
        .descendants()
        .find(|n| n.has_tag_name("hydrodynamic_model"))
        .unwrap();
    let get = |tag: &str| -> [[f64; 6]; 6] {
        let v = numbers(
            model
                .children()
                .find(|n| n.has_tag_name(tag))
                .unwrap()
                .text()
                .unwrap(),
        );
        assert_eq!(v.len(), 36, "{tag}");
        std::array::from_fn(|i| std::array::from_fn(|j| v[6 * i + j]))
    };
    [
        get("added_mass"),
        get("linear_damping"),
        get("linear_damping_forward_speed"),
        get("quadratic_damping"),
    ]
}

#[test]
fn the_uuv_export_reads_back_exactly_and_the_plugins_law_gives_hydrosims_diagonal_forces() {
    for rudder in [0.0, -10.0] {
        let (file, f) = reduce(rudder);
        let out = export::export(Target::Uuv, &f, "example.json", OPTIONS);
        let [am, lin, fwd, quad] = uuv_matrices(&out.text);
        let (l, fw, q) = hydrofit::export::uuv::matrices(&f);
        assert_eq!(am, file.added_mass.matrix);
        assert_eq!((lin, fwd, quad), (l, fw, q));
        // HMFossen (HydrodynamicModel.cc): damping force -D v with D = -L - u F - diag(Q |v|),
        // in SNAME axes. For a single-axis motion the diagonal component is hydrosim's to
        // within the mean of the linear terms, ahead and astern.
        for axis in VelocityAxis::ALL {
            let j = axis.index();
            for v in [-1.2, -0.3, 0.6, 1.5] {
                let mut nu = [0.0; 6];
                nu[j] = v;
                let tau: f64 = (0..6)
                    .map(|k| (lin[j][k] + nu[0] * fwd[j][k]) * nu[k])
                    .sum::<f64>()
                    + quad[j][j] * nu[j].abs() * nu[j];
                let want = file.damping(nu, rudder.to_radians()).unwrap()[j];
                // The plugin has no v^2 term for a sway or heave set's two directions: the
                // export drops half their difference, and says so.
                let dropped = if j == 0 {
                    0.0
                } else {
                    let p = file.set_at(rudder, axis, Direction::Positive).unwrap();
                    let n = file.set_at(rudder, axis, Direction::Negative).unwrap();
                    0.5 * (p.quadratic[j] - n.quadratic[j]).abs() * v * v
                };
                let tol = allowance(&file, rudder, axis, j, v) + dropped + 1e-9 * want.abs();
                assert!(
                    (tau - want).abs() <= tol,
                    "rudder {rudder}, {axis} = {v}: uuv {tau} hydrosim {want}"
                );
            }
        }
        // Ahead, a cross component of surge (the rudder's side force) is exact too.
        let nu = [1.4, 0.0, 0.0, 0.0, 0.0, 0.0];
        let want = file.damping(nu, rudder.to_radians()).unwrap();
        for i in 1..6 {
            let tau = (lin[i][0] + nu[0] * fwd[i][0]) * nu[0];
            let tol = allowance(&file, rudder, VelocityAxis::U, i, nu[0]) + 1e-9 * want[i].abs();
            assert!(
                (tau - want[i]).abs() <= tol,
                "component {i}: {tau} vs {}",
                want[i]
            );
        }
        assert!(out.notes.iter().any(|n| n.starts_with("dropped")));
    }
}

#[test]
fn export_refuses_a_rudder_angle_outside_the_fitted_ones() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("robot.sdf");
    let o = Command::new(env!("CARGO_BIN_EXE_hydrofit"))
        .args(["export", "--to", "gz", "--rudder", "25"])
        .arg(root().join("coefficients/example.json"))
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("example.json") && err.contains("outside the fitted rudder angles"),
        "{err}"
    );
    assert!(!out.exists());
}

/// Write both exports of the example with the command line.
fn exported(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let sdf = dir.join("robot.sdf");
    let urdf = dir.join("robot.urdf");
    for (to, p) in [("gz", &sdf), ("uuv", &urdf)] {
        let o = Command::new(env!("CARGO_BIN_EXE_hydrofit"))
            .args(["export", "--to", to])
            .arg(root().join("coefficients/example.json"))
            .arg("-o")
            .arg(p)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stderr).contains("approximations"));
    }
    (sdf, urdf)
}

#[test]
fn urdfdoms_check_urdf_loads_the_uuv_export_where_it_is_installed() {
    let dir = tempfile::tempdir().unwrap();
    let (_, urdf) = exported(dir.path());
    match Command::new("check_urdf").arg(&urdf).output() {
        Err(_) => eprintln!("SKIPPED: check_urdf (Debian liburdfdom-tools) is not installed"),
        Ok(o) => {
            let text = String::from_utf8_lossy(&o.stdout);
            assert!(
                o.status.success(),
                "{text}{}",
                String::from_utf8_lossy(&o.stderr)
            );
            assert!(text.contains("Successfully Parsed XML"), "{text}");
            assert!(text.contains("root Link: base_link"), "{text}");
        }
    }
}

#[test]
fn sdformat_loads_the_gz_export_and_reads_every_damping_tag_where_it_is_installed() {
    let dir = tempfile::tempdir().unwrap();
    let (sdf, _) = exported(dir.path());
    let flags = Command::new("pkg-config")
        .args(["--cflags", "--libs", "sdformat12"])
        .output();
    let Some(flags) = flags.ok().filter(|o| o.status.success()) else {
        eprintln!(
            "SKIPPED: sdformat (Debian libsdformat-dev, pkg-config sdformat12) is not installed"
        );
        return;
    };
    let exe = dir.path().join("sdf_check");
    let mut cc = Command::new("g++");
    cc.args(["-std=c++17", "-O0"])
        .arg(root().join("tests/fixtures/export/sdf_check.cc"))
        .arg("-o")
        .arg(&exe)
        .args(String::from_utf8_lossy(&flags.stdout).split_whitespace());
    let built = cc.output().unwrap();
    assert!(
        built.status.success(),
        "{}",
        String::from_utf8_lossy(&built.stderr)
    );
    let o = Command::new(&exe).arg(&sdf).output().unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(text.contains("mass 17.5"), "{text}");
    // Every damping tag as sdformat reads it, against the file's.
    let tags = gz_tags(&std::fs::read_to_string(&sdf).unwrap());
    let read: BTreeMap<String, f64> = text
        .lines()
        .filter_map(|l| {
            let (k, v) = l.split_once(' ')?;
            Some((k.to_string(), v.parse().ok()?))
        })
        .filter(|(k, _)| tags.contains_key(k))
        .collect();
    assert_eq!(read, tags);
}

/// The module-level constants of a PVS export: `NAME = number`, `NAME = [..]` or a matrix
/// whose rows follow on their own lines until `]`.
fn pvs_constants(py: &str) -> BTreeMap<String, Vec<f64>> {
    let mut out = BTreeMap::new();
    let mut lines = py.lines();
    while let Some(line) = lines.next() {
        let Some((name, value)) = line.split_once(" = ") else {
            continue;
        };
        if !name.chars().all(|c| c.is_ascii_uppercase() || c == '_') || name.is_empty() {
            continue;
        }
        let mut text = value.to_string();
        if value == "[" {
            for l in lines.by_ref() {
                text.push_str(l);
                if l == "]" {
                    break;
                }
            }
        }
        let nums: Vec<f64> = text
            .split(|c: char| c == '[' || c == ']' || c == ',' || c.is_whitespace())
            .filter(|s| !s.is_empty())
            .map(|s| s.parse().unwrap())
            .collect();
        out.insert(name.to_string(), nums);
    }
    out
}

#[test]
fn the_pvs_export_reads_back_exactly() {
    let (_file, f) = reduce(-5.0);
    let out = export::export(Target::Pvs, &f, "example.json", OPTIONS);
    let c = pvs_constants(&out.text);
    let flat = |m: &[[f64; 6]; 6]| m.iter().flatten().copied().collect::<Vec<f64>>();
    assert_eq!(c["RUDDER_DEG"], vec![-5.0]);
    assert_eq!(c["MASS"], vec![f.body.mass_kg]);
    assert_eq!(c["VOLUME"], vec![f.body.volume_m3]);
    assert_eq!(c["R_G"], f.body.cog_m.to_vec());
    assert_eq!(c["R_THRUSTER"], vec![-0.66, 0.0, 0.0]);
    assert_eq!(c["M_A"], flat(&f.added_mass));
    assert_eq!(c["M_RB"], flat(&f.body.rigid_body_mass()));
    assert_eq!(c["LINEAR"], flat(&f.linear));
    assert_eq!(c["QUADRATIC_ABS"], flat(&f.quadratic_abs));
    assert_eq!(c["QUADRATIC_SIGN"], flat(&f.quadratic_sign));
    assert_eq!(c["FORWARD_SPEED"], flat(&f.forward_speed));
    assert_eq!(c["DRIFT_SQUARED"], flat(&f.drift_squared));
    assert!(out.text.contains("class HydrofitRobot"));
}

/// A realistic campaign with combined-motion runs, fitted: a file with manoeuvring
/// derivatives in both planes.
fn manoeuvring_file(dir: &Path) -> std::path::PathBuf {
    let mut opts = hydrofit::synth::SynthOptions::realistic(13);
    opts.manoeuvring = true;
    hydrofit::synth::write_batch(&dir.join("batch"), &opts).unwrap();
    let b = hydrofit::batch::load(&dir.join("batch")).unwrap();
    let (f, _) = hydrofit::fit::fit_batch(&b).unwrap();
    let p = dir.join("m.json");
    std::fs::write(&p, serde_json::to_string_pretty(&f).unwrap()).unwrap();
    p
}

#[test]
fn with_manoeuvring_derivatives_the_exported_law_gives_hydrosims_forces() {
    // hydrosim takes the Munk part out of its C_A where the file's derivatives hold it; a
    // target applies all of C_A(nu) nu, so the export puts that part back into the
    // derivatives once. The export's law plus the full -C_A(nu) nu must be hydrosim's
    // force at combined motions (drift, angle of attack, yaw and pitch rates) to within the
    // linear terms' mean (the first version of the export counted the Munk moment twice).
    let dir = tempfile::tempdir().unwrap();
    let coeffs = manoeuvring_file(dir.path());
    let scenario = dir.path().join("s.toml");
    std::fs::write(
        &scenario,
        format!(
            "name = \"s\"\ndescription = \"x\"\nduration_s = 1.0\noutput_rate_hz = 10.0\ndamping = \"cfd\"\ncoefficients = \"{}\"\nrestoring = \"none\"\nintegrator = \"rk4\"\nstep_s = 0.005\n\n[lift]\nbody_lift = \"off\"\nrudder_effective_angle = false\n\n[initial]\nposition_m = [0.0, 0.0, 5.0]\n",
            coeffs.display()
        ),
    )
    .unwrap();
    let (_s, model) = hydrofit::simulate::load(&scenario).unwrap();
    let file = hydrofit::simulate::read_coefficients(&coeffs).unwrap();
    assert!(file.manoeuvring.is_some());
    let f = export::reduce(
        &file,
        0.0,
        Body::of(&hydrosim::robot::Robot::default(), 0.0),
        &coeffs,
    )
    .unwrap();
    let tags = gz_tags(&export::export(Target::Gz, &f, "m.json", OPTIONS).text);
    let mut y = hydrosim::state::State::default();
    for nu in [
        [1.0, 0.1, 0.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.2],
        [1.0, 0.0, 0.1, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0, 0.2, 0.0],
        [0.8, -0.06, 0.0, 0.0, 0.0, 0.15],
    ] {
        y.velocity = nu;
        let forces = model.forces(&y, &Default::default()).unwrap();
        let ca_sim = model.added_mass_coriolis(&nu);
        let ca_full = hydrosim::dynamics::coriolis_force(&file.added_mass.matrix, &nu);
        let flu: [f64; 6] = std::array::from_fn(|k| T[k] * nu[k]);
        let g = gz_force(&tags, flu);
        for i in 0..6 {
            let want = forces.damping[i] - ca_sim[i];
            let got = T[i] * g[i] - ca_full[i];
            // The linear terms' mean, over the axes that move.
            let tol: f64 = VelocityAxis::ALL
                .iter()
                .map(|a| allowance(&file, 0.0, *a, i, nu[a.index()]))
                .sum::<f64>()
                + 1e-9 * want.abs();
            assert!(
                (got - want).abs() <= tol,
                "nu {nu:?}, component {i}: export {got}, hydrosim {want} (tolerance {tol})"
            );
        }
    }
}

#[test]
fn stonefishs_face_sums_over_the_hull_mesh_are_the_cylinders_closed_forms() {
    // The sums Stonefish forms per face, at unit speed, over the report's cylinder: ahead, the
    // end cap's area (quadratic) and the lateral area (skin); in sway, the projected area
    // L d (quadratic) and half the lateral area plus both caps (skin).
    let hull = hydrosim::hull::Hull::default();
    let mesh = hydrofit::tables::stl::mesh_hull(&hull, 96, 64);
    let (r, l) = (0.06875, 1.2);
    let pi = std::f64::consts::PI;
    let (sq_x, sf_x) = hydrofit::export::stonefish::face_sums(&mesh, 0);
    let (sq_y, sf_y) = hydrofit::export::stonefish::face_sums(&mesh, 1);
    let close = |got: f64, want: f64| (got - want).abs() < 1e-3 * want;
    assert!(close(sq_x, pi * r * r), "{sq_x}");
    assert!(close(sf_x, 2.0 * pi * r * l), "{sf_x}");
    assert!(close(sq_y, l * 2.0 * r), "{sq_y}");
    assert!(close(sf_y, pi * r * l + 2.0 * pi * r * r), "{sf_y}");
}

#[test]
fn the_stonefish_export_reads_back_and_stonefishs_law_gives_the_fitted_drag_at_the_speed() {
    let (file, f) = reduce(0.0);
    for speed in [0.6, 1.5] {
        let options = export::Options {
            speed_mps: speed,
            ..OPTIONS
        };
        let out = export::export(Target::Stonefish, &f, "example.json", options);
        let doc = roxmltree::Document::parse(&out.text).unwrap();
        let h = doc
            .descendants()
            .find(|n| n.has_tag_name("hydrodynamics"))
            .unwrap();
        let cf = numbers(h.attribute("viscous_drag").unwrap());
        let cd = numbers(h.attribute("quadratic_drag").unwrap());
        let (want_cd, want_cf, _) = hydrofit::export::stonefish::coefficients(&f, speed);
        assert_eq!((cd.as_slice(), cf.as_slice()), (&want_cd[..], &want_cf[..]));
        // Stonefish's force on a translation along each axis at `speed`, against the fitted
        // law's mean of the two directions there; at twice the speed its quadratic part is
        // twice the fitted one's share (cubic), as the note says.
        let mesh = hydrofit::tables::stl::mesh_hull(&hydrosim::hull::Hull::default(), 96, 64);
        for (j, axis) in [VelocityAxis::U, VelocityAxis::V, VelocityAxis::W]
            .iter()
            .enumerate()
        {
            let (sq, sf) = hydrofit::export::stonefish::face_sums(&mesh, j);
            let rho = file.density_kg_m3;
            let stonefish = |u: f64| 0.5 * rho * cd[j] * sq * u.powi(3) + rho * cf[j] * sf * u;
            let p = file.set_at(0.0, *axis, Direction::Positive).unwrap();
            let n = file.set_at(0.0, *axis, Direction::Negative).unwrap();
            let fitted = |u: f64| {
                -(0.5 * (p.linear[j] + n.linear[j]) * u
                    + 0.5 * (p.quadratic[j] + n.quadratic[j]) * u * u)
            };
            assert!(
                (stonefish(speed) - fitted(speed)).abs() < 1e-9 * fitted(speed),
                "{axis} at {speed}: {} vs {}",
                stonefish(speed),
                fitted(speed)
            );
            assert!(stonefish(2.0 * speed) > fitted(2.0 * speed));
        }
        assert!(out.notes.iter().any(|n| n.contains("cubic")));
    }
}

#[test]
fn export_refuses_a_captive_model_fit_it_cannot_represent() {
    // Roddy (1990)'s drift series (tests/fixtures/roddy1990) fits as total forces, without
    // single-axis sets: no constant Fossen model follows from the file alone.
    let dir = tempfile::tempdir().unwrap();
    let coeffs = dir.path().join("roddy.json");
    let fit = Command::new(env!("CARGO_BIN_EXE_hydrofit"))
        .arg("fit")
        .arg(root().join("tests/fixtures/roddy1990/config2_drift"))
        .arg("-o")
        .arg(&coeffs)
        .output()
        .unwrap();
    assert!(
        fit.status.success(),
        "{}",
        String::from_utf8_lossy(&fit.stderr)
    );
    for to in ["gz", "uuv", "pvs", "stonefish"] {
        let out = dir.path().join(format!("robot.{to}"));
        let o = Command::new(env!("CARGO_BIN_EXE_hydrofit"))
            .args(["export", "--to", to])
            .arg(&coeffs)
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{to}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("roddy.json") && err.contains("total forces"),
            "{err}"
        );
        assert!(!out.exists());
    }
}
