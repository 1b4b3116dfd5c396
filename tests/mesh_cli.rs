//! Mesh tables from the command line: a broken mesh refused, a sound one tabulated, its
//! equilibrium and cross-check against CAD, and the simulator on its table.

use crate::mesh::{appended, reversed};
use crate::write;
use hydrofit::tables::mesh::table::MeshTable;
use hydrofit::tables::mesh::{clip, Mesh, Pose};
use hydrofit::tables::stl::{self, Tri};
use hydrosim::hull::Hull;
use hydrosim::table::{BuoyancyTable, GridAxis};
use std::path::Path;
use std::process::Command;

fn ascii_stl(tris: &[Tri]) -> String {
    let mut s = String::from("solid test\n");
    for t in tris {
        s.push_str(" facet normal 0 0 0\n  outer loop\n");
        for v in t {
            s.push_str(&format!("   vertex {:e} {:e} {:e}\n", v[0], v[1], v[2]));
        }
        s.push_str("  endloop\n endfacet\n");
    }
    s.push_str("endsolid test\n");
    s
}

fn hydrofit(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hydrofit"))
        .args(args)
        .output()
        .unwrap()
}

/// `hydrofit buoyancy --stl STL -o OUT` with `extra` arguments.
fn buoyancy_stl(stl: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "buoyancy",
        "--stl",
        stl.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    hydrofit(&args)
}

#[test]
fn the_cli_refuses_a_broken_mesh_with_file_facet_and_line_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let mut flipped = appended();
    flipped[16] = reversed(flipped[16]);
    let bad = write(dir.path(), "bad.stl", &ascii_stl(&flipped));
    let out = dir.path().join("t.json");
    let o = buoyancy_stl(&bad, &out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    // Facet 17 starts on line 2 + 7 * 16 = 114.
    assert!(
        err.contains("bad.stl") && err.contains("facet 17") && err.contains("114"),
        "{err}"
    );
    assert!(!out.exists() && !dir.path().join("t.csv").exists());
}

#[test]
fn the_cli_tabulates_a_mesh_finds_its_equilibrium_and_crosschecks_it_against_cad() {
    let dir = tempfile::tempdir().unwrap();
    let tris = appended();
    let p = dir.path().join("robot.stl");
    stl::write_binary(&tris, &p, "test").unwrap();
    let out = dir.path().join("t.json");
    let o = buoyancy_stl(&p, &out, &["--heel-deg", "-30", "30", "15"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t: MeshTable = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!((t.theta_deg.n, t.heel_deg.n), (181, 5));
    assert_eq!(
        t.mesh.sha256,
        hydrofit::batch::sha256_hex(&std::fs::read(&p).unwrap())
    );
    let up = hydrofit::tables::read_table(&dir.path().join("t-upright.json")).unwrap();
    assert!(up.hull.is_none() && up.mesh.is_some());
    // The binary file holds f32 corners: compare with clipping of the mesh as read back.
    let m = Mesh::from_triangles(&stl::read(&p).unwrap());
    let (i, j, k) = (t.z0.n / 2 + 17, 100, 3);
    let idx = (i * t.theta_deg.n + j) * t.heel_deg.n + k;
    let c = clip::submerged(
        &m,
        Pose {
            z0: t.z0.at(i),
            theta: t.theta_deg.at(j).to_radians(),
            phi: t.heel_deg.at(k).to_radians(),
        },
    );
    assert!((t.volume[idx] - c.volume).abs() < 1e-12 && (t.yb[idx] - c.centre[1]).abs() < 1e-12);

    let o = hydrofit(&["equilibrium", "--stl", p.to_str().unwrap(), "--mass", "8.5"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && text.contains("floats with CO"),
        "{text}"
    );

    // CAD poses written from clipping the mesh (to 9 digits): the mesh passes against them.
    let mut cad = String::from("z0_m,theta_deg,volume_m3,xb_m,zb_m\n");
    for (z0, deg) in [(0.0, 0.0), (0.02, 5.0), (-0.03, -10.0)] {
        let b = clip::submerged(
            &m,
            Pose {
                z0,
                theta: f64::to_radians(deg),
                phi: 0.0,
            },
        );
        cad.push_str(&format!(
            "{z0},{deg},{:.9e},{:.9e},{:.9e}\n",
            b.volume, b.centre[0], b.centre[2]
        ));
    }
    let c = write(dir.path(), "cad.csv", &cad);
    let o = hydrofit(&[
        "crosscheck",
        "--stl",
        p.to_str().unwrap(),
        "--cad",
        c.to_str().unwrap(),
        "-o",
        dir.path().join("x.csv").to_str().unwrap(),
        "--tol-volume",
        "1e-6",
        "--tol-position",
        "1e-6",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success() && text.contains("pass"), "{text}");
}

#[test]
fn the_simulator_floats_the_robot_on_its_mesh_table_as_on_its_hull_table() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("robot.stl");
    stl::write_binary(&stl::mesh_hull(&Hull::default(), 256, 1), &p, "test").unwrap();
    let table = dir.path().join("robot.json");
    let o = buoyancy_stl(&p, &table, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let d = dir.path();
    let run = |name: &str, extra: &str| {
        end_depth(d, name, &simulate(d, name, &float_scenario(extra, "")))
    };
    let on_mesh = run("mesh.toml", "buoyancy_table = \"robot-upright.json\"");
    let on_hull = run("hull.toml", "");
    // The 256-gon displaces 1e-4 less than the circle: the float sits deeper by about
    // 1e-4 V / A_wp = 1.8e-6 m^3 / 0.165 m^2 = 1.1e-5 m.
    println!("float: {on_mesh} m on the mesh table, {on_hull} m on the hull table");
    assert!((on_mesh - on_hull).abs() < 3e-5, "{on_mesh} vs {on_hull}");
    assert!(on_mesh > on_hull, "{on_mesh} vs {on_hull}");
    // A table that does not span the attitudes is refused.
    let t: BuoyancyTable =
        hydrofit::tables::read_table(&dir.path().join("robot-upright.json")).unwrap();
    // Its pitch 0 to 90 half (columns 90 to 180 of 181).
    let half = |v: &[f64]| -> Vec<f64> {
        (0..t.z0.n)
            .flat_map(|i| (90..181).map(move |j| i * 181 + j))
            .map(|k| v[k])
            .collect()
    };
    let cut = BuoyancyTable {
        theta_deg: GridAxis::new(0.0, 90.0, 1.0),
        volume: half(&t.volume),
        xb: half(&t.xb),
        zb: half(&t.zb),
        ..t.clone()
    };
    hydrofit::tables::write_table(&cut, &dir.path().join("half.json"), None).unwrap();
    let o = simulate(
        d,
        "half.toml",
        &float_scenario("buoyancy_table = \"half.json\"", ""),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("expected -90 to 90"),
        "{err}"
    );
}

#[test]
fn a_scenario_hull_reads_its_offsets_file_beside_the_scenario() {
    let dir = tempfile::tempdir().unwrap();
    // The report's cylinder as offsets (flat ends: a step to zero is not an offsets
    // profile, so the ends are the stations' radii and the mesh closes them flat).
    write(
        dir.path(),
        "hull.csv",
        "x_m,r_m\n-0.6,0.06875\n0,0.06875\n0.6,0.06875\n",
    );
    let d = dir.path();
    let offsets = "[robot.hull]\nname = \"cyl-offsets\"\n[[robot.hull.piece]]\nkind = \"offsets\"\nfile = \"hull.csv\"\n";
    let a = end_depth(
        d,
        "offsets.toml",
        &simulate(d, "offsets.toml", &float_scenario("", offsets)),
    );
    let b = end_depth(
        d,
        "plain.toml",
        &simulate(d, "plain.toml", &float_scenario("", "")),
    );
    assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    let missing = offsets.replace("hull.csv", "nope.csv");
    let o = simulate(d, "missing.toml", &float_scenario("", &missing));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("nope.csv"), "{err}");
}

/// A 200 s float of the report's robot from the surface, analytic damping, table restoring;
/// `extra` goes before `[initial]` (scenario keys), `tail` after it (tables).
fn float_scenario(extra: &str, tail: &str) -> String {
    format!(
        "name = \"float\"\nduration_s = 200.0\ndamping = \"analytic\"\nrestoring = \"table\"\n{extra}\n[initial]\nposition_m = [0.0, 0.0, 0.0]\n{tail}"
    )
}

/// Run scenario `text` (written to `dir/name`) and return the output, the trajectory beside.
fn simulate(dir: &std::path::Path, name: &str, text: &str) -> std::process::Output {
    let s = write(dir, name, text);
    let out = dir.join(format!("{name}.csv"));
    hydrofit(&["simulate", s.to_str().unwrap(), "-o", out.to_str().unwrap()])
}

/// The final depth of CO of the trajectory `dir/name.csv`, m.
fn end_depth(dir: &std::path::Path, name: &str, o: &std::process::Output) -> f64 {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.join(format!("{name}.csv"))).unwrap();
    let last = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(3)
        .unwrap()
        .to_string();
    last.parse::<f64>().unwrap()
}

#[test]
fn a_real_cad_export_is_welded_closed_and_refused_for_its_overlapping_parts() {
    // UUV Simulator's RexROV hull (tests/fixtures/rexrov-stl/README.md): closed and
    // oriented once welded, but two of its parts cross (checked outside hydrofit).
    let p = crate::root().join("tests/fixtures/rexrov-stl/RexROV_no_props.stl");
    let tris = stl::read(&p).unwrap();
    assert_eq!(tris.len(), 288);
    let m = Mesh::from_triangles(&tris);
    // Its parts overlap: 65 crossing pairs whose effect may reach 86 % of the volume.
    match hydrofit::tables::mesh::check(&m) {
        Err(hydrofit::tables::mesh::MeshDefect::SelfIntersecting {
            facet: 51,
            other: 141,
            pairs,
            bound_m3,
            volume_m3,
        }) => assert!(
            pairs > 1 && bound_m3 > 0.1 * volume_m3,
            "{pairs} {bound_m3}"
        ),
        other => panic!("{other:?}"),
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t.json");
    let o = buoyancy_stl(&p, &out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("facet 51 crosses facet 141"),
        "{err}"
    );
    assert!(err.contains("bytes 2584 to 2634") && !out.exists(), "{err}");
}

/// The displaced volume and centre of buoyancy (body frame of the file, z up) of a loaded
/// mesh with its still waterline at height `waterline` of the file's z: the file's frame
/// turned 180 degrees about x into hydrofit's body frame (z down), CO at depth `waterline`.
fn displaced(body: &hydrofit::tables::mesh::MeshBody, waterline: f64) -> (f64, [f64; 3]) {
    let turned = Mesh {
        vertices: body
            .mesh
            .vertices
            .iter()
            .map(|p| [p[0], -p[1], -p[2]])
            .collect(),
        facets: body.mesh.facets.clone(),
    };
    let b = hydrofit::tables::mesh::clip::submerged(
        &turned,
        hydrofit::tables::mesh::Pose {
            z0: waterline,
            theta: 0.0,
            phi: 0.0,
        },
    );
    (b.volume, [b.centre[0], -b.centre[1], -b.centre[2]])
}

#[test]
fn real_exports_with_seam_slivers_or_unwelded_corners_are_accepted_with_their_displacement() {
    // DTMB 5415 (tests/fixtures/dtmb5415-stl/README.md): two seam slivers cross their
    // neighbours; RM3's float (tests/fixtures/wecsim-rm3-stl/README.md): corners equal only
    // to their last digits. Expected volumes from an independent clipping script (no
    // hydrofit code), and the published ones for the record.
    let cases = [
        (
            "tests/fixtures/dtmb5415-stl/dtmb5415.stl",
            6.15,
            8386.4651,
            3.6630,
            8424.0,
        ),
        (
            "tests/fixtures/wecsim-rm3-stl/float.stl",
            0.72,
            728.3817,
            -0.5819,
            725.834,
        ),
    ];
    for (file, waterline, independent, zb, published) in cases {
        let path = crate::root().join(file);
        let body = hydrofit::tables::mesh::load(&path).unwrap();
        let warnings = body.warnings();
        assert!(!warnings.is_empty(), "{file}: a repaired export warns");
        let (v, c) = displaced(&body, waterline);
        eprintln!(
            "{file}: {v:.4} m^3 (independent {independent}, published {published}: {:+.2} %), centre z {:.4} m; {warnings:?}",
            100.0 * (v - published) / published,
            c[2]
        );
        assert!((v - independent).abs() < 0.002 * independent, "{file}: {v}");
        assert!((c[2] - zb).abs() < 1e-3, "{file}: centre {c:?}");
    }
    let dtmb = hydrofit::tables::mesh::load(&crate::root().join(cases[0].0)).unwrap();
    let pairs: Vec<[usize; 2]> = dtmb.summary.crossings.iter().map(|c| c.facets).collect();
    assert_eq!(
        pairs,
        [[829, 3427], [829, 3428], [1682, 3408], [1682, 3409]]
    );
    let float = hydrofit::tables::mesh::load(&crate::root().join(cases[1].0)).unwrap();
    assert_eq!(float.repairs.welded_vertices, 6);
    // `mesh-check` prints the report and accepts the export.
    let o = Command::new(env!("CARGO_BIN_EXE_hydrofit"))
        .arg("mesh-check")
        .arg(crate::root().join(cases[0].0))
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}");
    assert!(out.contains("crossing facet pairs accepted: 4"), "{out}");
}

#[test]
fn a_real_hole_is_still_refused() {
    // The RM3 float with the facets around its lowest point removed: welding cannot close
    // that, and holes are refused whatever their size (they are not capped), naming a
    // facet at the rim.
    let path = crate::root().join("tests/fixtures/wecsim-rm3-stl/float.stl");
    let tris = stl::read(&path).unwrap();
    let lowest = tris
        .iter()
        .map(|t| t.iter().map(|p| p[2]).fold(f64::MAX, f64::min))
        .fold(f64::MAX, f64::min);
    let kept: Vec<_> = tris
        .iter()
        .filter(|t| t.iter().map(|p| p[2]).fold(f64::MAX, f64::min) > lowest + 0.05)
        .cloned()
        .collect();
    assert!(kept.len() < tris.len());
    let dir = tempfile::tempdir().unwrap();
    let holed = dir.path().join("holed.stl");
    stl::write_binary(&kept, &holed, "RM3 float with a hole").unwrap();
    let err = hydrofit::tables::mesh::load(&holed)
        .unwrap_err()
        .to_string();
    assert!(err.contains("no other facet shares"), "{err}");
}

/// A ship-size mesh with the defaults: DTMB 5415 (142 m waterline; README of
/// `tests/fixtures/dtmb5415-stl`) gets a depth grid that fits it (0.2 m over its 305.6 m
/// of partly wet depths, where the robot's 1 mm made 2.8e7 poses and was refused), and a
/// grid given by the options reproduces the independent clipping at the design draught
/// (the file is z up: heel 180 degrees turns it into the body frame, z down).
#[test]
fn a_ship_mesh_gets_a_grid_that_fits_it_and_its_design_draught_displacement() {
    let dir = tempfile::tempdir().unwrap();
    let stl = crate::root().join("tests/fixtures/dtmb5415-stl/dtmb5415.stl");
    let out = dir.path().join("dtmb.json");
    let o = buoyancy_stl(&stl, &out, &[]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        text.contains("depth -152.8 to 152.8 m (1529), pitch -90 to 90 deg (181)"),
        "{text}"
    );
    let at = dir.path().join("at.json");
    let grid = [
        "--depth-m",
        "6.15",
        "6.25",
        "0.1",
        "--pitch-deg",
        "0",
        "1",
        "1",
        "--heel-deg",
        "180",
        "180",
        "1",
    ];
    let o = buoyancy_stl(&stl, &at, &grid);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(at.with_extension("csv")).unwrap();
    let row: Vec<f64> = csv
        .lines()
        .find(|l| l.starts_with("6.15,0,180,"))
        .unwrap_or_else(|| panic!("no design-draught row in {csv}"))
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    // The independent clipping script's 8,386.4651 m^3 (fixture README), within 0.05 %.
    assert!((row[3] - 8386.4651).abs() < 5e-4 * 8386.4651, "{row:?}");
    assert_eq!(csv.lines().count(), 1 + 2 * 2, "heel 180 180 is one heel");
    // --z-up turns the file instead: the same row at heel 0.
    let up = dir.path().join("up.json");
    let grid = [
        "--z-up",
        "--depth-m",
        "6.15",
        "6.25",
        "0.1",
        "--pitch-deg",
        "0",
        "1",
        "1",
    ];
    let o = buoyancy_stl(&stl, &up, &grid);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(up.with_extension("csv")).unwrap();
    let v: f64 = csv
        .lines()
        .find(|l| l.starts_with("6.15,0,0,"))
        .and_then(|l| l.split(',').nth(3))
        .unwrap()
        .parse()
        .unwrap();
    assert!((v - row[3]).abs() < 1e-9 * v, "{v} against {}", row[3]);
}

/// A grid past the cap is refused naming the option and a grid that fits under it.
#[test]
fn a_grid_past_the_cap_names_the_option_and_the_grid_that_fits() {
    let dir = tempfile::tempdir().unwrap();
    let o = hydrofit(&[
        "buoyancy",
        "--depth-m",
        "-0.6",
        "0.6",
        "0.00001",
        "-o",
        dir.path().join("t.json").to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("120001 depths x 181 pitches"), "{err}");
    assert!(
        err.contains("--depth-m -0.6 0.6 0.00002 (60001 depths)"),
        "{err}"
    );
    assert!(!dir.path().join("t.json").exists());
}

/// The value of particular `name` in `hydrofit hydrostatics`' output.
fn particular(out: &str, name: &str) -> f64 {
    out.lines()
        .find_map(|l| {
            let mut w = l.split_whitespace();
            (w.next() == Some(name)).then(|| w.next().unwrap().parse().unwrap())
        })
        .unwrap_or_else(|| panic!("no {name} in {out}"))
}

/// DTMB 5415 at the SIMMAN 2008 design draught: the particulars against the published
/// values (the tolerances of NavalToolbox/navaltoolbox-lib's own test of this file,
/// `rust/tests/dtmb_validation.rs` at 49dbab6, with C_M's 0.05 tightened to 0.02) and
/// against the independent clipping of the fixture README; the displacement found back.
#[test]
fn the_dtmb_5415_particulars_match_the_published_ones() {
    let stl = crate::root().join("tests/fixtures/dtmb5415-stl/dtmb5415.stl");
    let stl = stl.to_str().unwrap();
    let common = [
        "hydrostatics",
        "--stl",
        stl,
        "--z-up",
        "--baseline-m",
        "0",
        "--kg",
        "7.555",
    ];
    let o = hydrofit(&[&common[..], &["--draught", "6.15"]].concat());
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // (name, published, tolerance): SIMMAN 2008, bare hull at T = 6.15 m.
    let published = [
        ("L_wl", 142.18, 0.1),
        ("B_wl", 19.06, 0.01),
        ("V", 8424.0, 80.0),
        ("C_B", 0.506, 0.02),
        ("C_M", 0.816, 0.02),
        ("S", 2972.6, 20.0),
        ("GM_T", 1.95, 0.02),
    ];
    for (name, value, tol) in published {
        let got = particular(&out, name);
        eprintln!(
            "DTMB 5415 {name}: {got} (published {value}, {:+.4})",
            got - value
        );
        assert!((got - value).abs() <= tol, "{name}: {got} against {value}");
    }
    // The independent clipping (no hydrofit code): 8,386.4651 m^3, B 3.6630 m above base.
    assert!((particular(&out, "V") - 8386.4651).abs() < 1e-3);
    assert!((particular(&out, "KB") - 3.6630).abs() < 1e-3);
    let delta_kg = 1000.0 * particular(&out, "Delta");
    let o = hydrofit(&[&common[..], &["--displacement", &delta_kg.to_string()]].concat());
    let again = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{again}");
    assert!((particular(&again, "T") - 6.15).abs() < 1e-5, "{again}");
}

/// The report's cylinder floating at a draught: a circular section's metacentre is its
/// centre, so KB + BM_T is the radius whatever the draught, and the volume is the length
/// times the circular segment's area (closed forms).
#[test]
fn the_robots_cylinder_has_its_closed_form_particulars() {
    let (r, l, t, kg) = (0.06875f64, 1.2, 0.1, 0.05);
    let o = hydrofit(&[
        "hydrostatics",
        "--draught",
        "0.1",
        "--kg",
        "0.05",
        "--density",
        "1000",
    ]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let segment = r * r * ((r - t) / r).acos() - (r - t) * (2.0 * r * t - t * t).sqrt();
    let close = |name: &str, expect: f64, rel: f64| {
        let got = particular(&out, name);
        assert!(
            (got - expect).abs() <= rel * expect.abs(),
            "{name}: {got} against {expect}"
        );
    };
    close("V", l * segment, 1e-5);
    close("GM_T", r - kg, 1e-3);
    close("B_wl", 2.0 * (2.0 * r * t - t * t).sqrt(), 1e-5);
    close("L_wl", l, 1e-9);
    close("A_WP", l * 2.0 * (2.0 * r * t - t * t).sqrt(), 1e-5);
    close(
        "C_M",
        segment / (2.0 * (2.0 * r * t - t * t).sqrt() * t),
        1e-5,
    );
    // The curves: six draughts, the fifth the one above, volume rising with draught.
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("curves.csv");
    let args = [
        "hydrostatics",
        "--curves",
        "0.02:0.12:6",
        "--density",
        "1000",
        "-o",
    ];
    let o = hydrofit(&[&args[..], &[csv.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&csv).unwrap();
    let v: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(v.len(), 6);
    assert!(v.windows(2).all(|w| w[1] > w[0]), "{v:?}");
    // Printed to 7 significant digits.
    assert!((v[4] - particular(&out, "V")).abs() < 1e-6 * v[4], "{v:?}");
}

/// The GZ curve's CSV rows `(heel_deg, gz_m, trim_deg)` of `hydrofit stability`.
fn gz_rows(path: &std::path::Path) -> Vec<[f64; 3]> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

/// The robot's cylinder heels about its own axis without changing its wet shape: a circle's
/// metacentre is its centre, so `GZ = (r - KG) sin(phi)` at every heel (closed form).
#[test]
fn the_robots_cylinder_rights_itself_with_gm_sin_phi_at_every_heel() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("gz.csv");
    let o = hydrofit(&[
        "stability",
        "--draught",
        "0.1",
        "--kg",
        "0.05",
        "--heel-deg",
        "0",
        "90",
        "5",
        "-o",
        csv.to_str().unwrap(),
    ]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let rows = gz_rows(&csv);
    assert_eq!(rows.len(), 19);
    for [heel, gz, _] in rows {
        let expect = (0.06875 - 0.05) * heel.to_radians().sin();
        assert!(
            (gz - expect).abs() < 2e-5,
            "heel {heel}: {gz} against {expect}"
        );
    }
    // GM_0 0.01875 m is above 0.15 m nowhere: the criteria are printed and this one fails.
    assert!(
        out.contains("initial metacentric height GM_0 (2.2.4)") && out.contains("FAIL"),
        "{out}"
    );
}

/// DTMB 5415 at its design condition (SIMMAN 2008: T 6.15 m, KG 7.555 m): the curve starts
/// at 0 with the slope GM_0 (the invariant dGZ/dphi = GM_T at the upright), the ship does
/// not trim upright (G is above B), and the criteria are evaluated.
#[test]
fn the_dtmb_5415_gz_curve_starts_with_the_slope_gm() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("gz.csv");
    let stl = crate::root().join("tests/fixtures/dtmb5415-stl/dtmb5415.stl");
    let o = hydrofit(&[
        "stability",
        "--stl",
        stl.to_str().unwrap(),
        "--z-up",
        "--baseline-m",
        "0",
        "--draught",
        "6.15",
        "--kg",
        "7.555",
        "--heel-deg",
        "0",
        "45",
        "0.5",
        "-o",
        csv.to_str().unwrap(),
    ]);
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let gm0: f64 = out
        .split("GM_0 ")
        .nth(1)
        .and_then(|s| s.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!((gm0 - 1.95).abs() < 0.02, "{out}");
    let rows = gz_rows(&csv);
    assert!(
        rows[0][1].abs() < 1e-6 && rows[0][2].abs() < 1e-4,
        "{:?}",
        rows[0]
    );
    let slope = rows[1][1] / rows[1][0].to_radians().sin();
    assert!(
        (slope - gm0).abs() < 0.01 * gm0,
        "slope {slope} against GM_0 {gm0}"
    );
    assert!(
        out.contains("area under GZ from 0 to 30 degrees (2.2.1)"),
        "{out}"
    );
}

/// A KG above the metacentre is not refused: the upright is reported unstable, the curve is
/// negative at small heels and GM_0 fails its criterion.
#[test]
fn a_kg_above_the_metacentre_is_reported_unstable() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("gz.csv");
    let o = hydrofit(&[
        "stability",
        "--draught",
        "0.1",
        "--kg",
        "0.09",
        "-o",
        csv.to_str().unwrap(),
    ]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.contains("unstable upright: GM_0 = -0.0212"), "{out}");
    let rows = gz_rows(&csv);
    assert!(rows[1][1] < 0.0, "{:?}", rows[1]);
}
