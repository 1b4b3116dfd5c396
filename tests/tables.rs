//! Buoyancy tables, STL meshes and the cross-checks.

use crate::{root, write};
use hydrofit::tables::mesh::{clip, Mesh, Pose};
use hydrofit::tables::{self, crosscheck, stl};
use hydrosim::hull::Hull;
use hydrosim::hydrostatics::submerged;
use std::f64::consts::PI;
use std::process::Command;

const L: f64 = 1.2;
const R: f64 = 0.06875;

/// Volume and centre of buoyancy of a triangle soup by direct clipping, heel 0.
fn mesh_submerged(tris: &[stl::Tri], z0: f64, theta: f64) -> hydrosim::hydrostatics::Buoyancy {
    let pose = Pose {
        z0,
        theta,
        phi: 0.0,
    };
    clip::submerged(&Mesh::from_triangles(tris), pose).buoyancy()
}

#[test]
fn a_closed_mesh_fully_submerged_has_the_prism_volume_exactly() {
    // The mesh is the inscribed 256-gon prism: V = N/2 r^2 sin(2 pi / N) L.
    let n = 256;
    let mesh = stl::mesh_hull(&Hull::default(), n, 1);
    assert_eq!(mesh.len(), 4 * n);
    let prism = 0.5 * n as f64 * R * R * (2.0 * PI / n as f64).sin() * L;
    for th in [0.0, 0.3, -1.0, PI / 2.0] {
        let b = mesh_submerged(&mesh, 1.0, th);
        assert!(
            (b.volume - prism).abs() < 1e-12 * prism,
            "{} vs {prism}",
            b.volume
        );
        assert!(b.xb.abs() < 1e-12 && b.zb.abs() < 1e-12);
    }
    assert_eq!(mesh_submerged(&mesh, -1.0, 0.2).volume, 0.0);
}

#[test]
fn mesh_and_quadrature_agree_to_the_faceting_error_and_converge_at_second_order() {
    let h = Hull::default();
    let total = PI * R * R * L;
    let worst = |n: usize| {
        let mesh = stl::mesh_hull(&h, n, 1);
        let mut w: f64 = 0.0;
        for i in 0..13 {
            let z0 = -0.6 + 0.1 * i as f64;
            for k in -6..=6 {
                let th = f64::to_radians(15.0 * k as f64 + 0.5);
                let (m, q) = (mesh_submerged(&mesh, z0, th), submerged(&h, z0, th));
                w = w.max((m.volume - q.volume).abs() / total);
            }
        }
        w
    };
    let (e256, e1024) = (worst(256), worst(1024));
    // The inscribed polygon loses 1 - sin(a)/a ~ a^2/6 of the area, a = 2 pi / N.
    let bound = (2.0 * PI / 256.0f64).powi(2) / 6.0;
    assert!(e256 <= 1.05 * bound, "{e256} vs {bound}");
    let ratio = e256 / e1024;
    assert!((ratio - 16.0).abs() < 1.0, "error ratio {ratio}");
}

#[test]
fn binary_stl_round_trips_and_ascii_stl_parses() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = stl::mesh_hull(&Hull::default(), 64, 1);
    let p = dir.path().join("hull.stl");
    stl::write_binary(&mesh, &p, "test").unwrap();
    let back = stl::read(&p).unwrap();
    assert_eq!(back.len(), mesh.len());
    for (a, b) in back.iter().zip(&mesh) {
        for v in 0..3 {
            for c in 0..3 {
                assert_eq!(a[v][c], b[v][c] as f32 as f64);
            }
        }
    }
    // A unit right tetrahedron, outward normals, fully submerged: V = 1/6, centroid (1/4 ...).
    let ascii = "solid t\n facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n  endloop\n endfacet\n\
        facet normal 0 -1 0\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 0 1\n endloop\n endfacet\n\
        facet normal -1 0 0\n outer loop\n vertex 0 0 0\n vertex 0 0 1\n vertex 0 1 0\n endloop\n endfacet\n\
        facet normal 1 1 1\n outer loop\n vertex 1 0 0\n vertex 0 1 0\n vertex 0 0 1\n endloop\n endfacet\nendsolid t\n";
    let p = write(dir.path(), "t.stl", ascii);
    let t = stl::read(&p).unwrap();
    let b = mesh_submerged(&t, 5.0, 0.0);
    assert!((b.volume - 1.0 / 6.0).abs() < 1e-14, "{}", b.volume);
    assert!((b.xb - 0.25).abs() < 1e-14 && (b.zb - 0.25).abs() < 1e-14);
    // CO 0.5 m above the surface, level: wet where body z > 0.5, the corner tetrahedron of
    // edge 1/2 at (0, 0, 1): V = (1/2)^3 / 6, centroid (1/8, 1/8, 5/8).
    let b = mesh_submerged(&t, -0.5, 0.0);
    assert!((b.volume - 0.125 / 6.0).abs() < 1e-14, "{}", b.volume);
    assert!(
        (b.xb - 0.125).abs() < 1e-14 && (b.zb - 0.625).abs() < 1e-14,
        "{b:?}"
    );
}

#[test]
fn stl_errors_name_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let e = stl::read(&write(dir.path(), "e.stl", "")).unwrap_err();
    assert_eq!(e.kind, hydrofit::ErrorKind::Empty);
    let e = stl::read(&write(dir.path(), "g.stl", "hello\n"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("expected an ASCII STL keyword"), "{e}");
    let e = stl::read(&write(
        dir.path(),
        "v.stl",
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n",
    ))
    .unwrap_err();
    assert_eq!(e.line, Some(4));
    let e = stl::read(&write(
        dir.path(),
        "n.stl",
        "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1\nvertex 1 0 0\nendloop\n",
    ))
    .unwrap_err();
    assert!(e.to_string().contains("expected 3 vertices"), "{e}");
}

#[test]
fn cad_crosscheck_passes_on_closed_forms_and_fails_with_exit_1_on_a_wrong_value() {
    let fixture = root().join("tests/fixtures/cad-closed-form.csv");
    let r = crosscheck::against_cad(
        crosscheck::Computed::Quadrature(&Hull::default()),
        &fixture,
        crosscheck::Tolerance {
            volume_rel: 1e-12,
            position_m: 1e-12,
        },
    )
    .unwrap();
    assert_eq!(r.poses.len(), 11);
    assert!(r.failures().is_empty(), "{}", r.summary());
    let dir = tempfile::tempdir().unwrap();
    let bad = std::fs::read_to_string(&fixture)
        .unwrap()
        .replace("0.01708273622334551", "0.0172");
    let p = write(dir.path(), "bad.csv", &bad);
    let out = dir.path().join("out.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_hydrofit"))
        .arg("crosscheck")
        .arg("--cad")
        .arg(&p)
        .arg("-o")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("1 poses beyond tolerance") && stdout.contains("(line 8)"),
        "{stdout}"
    );
    assert!(out.exists() && out.with_extension("png").exists());
    let bad = write(
        dir.path(),
        "bad2.csv",
        "z0_m,theta_deg,volume_m3,xb_m\n0,0,1,0\n",
    );
    let e = crosscheck::against_cad(
        crosscheck::Computed::Quadrature(&Hull::default()),
        &bad,
        crosscheck::Tolerance {
            volume_rel: 1e-3,
            position_m: 1e-3,
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("expected the columns"), "{e}");
}

#[test]
fn the_shipped_mesh_is_what_the_tool_writes_and_passes_the_crosscheck() {
    let shipped = root().join("coefficients/hull-report-cylinder.stl");
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.stl");
    stl::write_binary(
        &stl::mesh_hull(&Hull::default(), 256, 32),
        &p,
        "hydrofit mesh of hull report-cylinder",
    )
    .unwrap();
    // Regression (golden-file) check: the shipped mesh is what the tool writes.
    assert!(
        std::fs::read(&p).unwrap() == std::fs::read(&shipped).unwrap(),
        "the shipped mesh is not what `hydrofit buoyancy --write-stl` writes: run `hydrofit run`"
    );
    // The independent expectation: the shipped file, read here as binary STL by hand (80-byte
    // header, facet count, 50 bytes a facet), encloses by the divergence theorem the volume
    // of a 256-sided prism inscribed in the report's cylinder, L (n / 2) r^2 sin(2 pi / n).
    let bytes = std::fs::read(&shipped).unwrap();
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!(bytes.len(), 84 + 50 * n);
    let f = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap()) as f64;
    let mut volume = 0.0;
    for k in 0..n {
        let o = 84 + 50 * k + 12;
        let v: Vec<[f64; 3]> = (0..3)
            .map(|j| [f(o + 12 * j), f(o + 12 * j + 4), f(o + 12 * j + 8)])
            .collect();
        let c = [
            v[1][1] * v[2][2] - v[1][2] * v[2][1],
            v[1][2] * v[2][0] - v[1][0] * v[2][2],
            v[1][0] * v[2][1] - v[1][1] * v[2][0],
        ];
        volume += (v[0][0] * c[0] + v[0][1] * c[1] + v[0][2] * c[2]) / 6.0;
    }
    let r: f64 = 0.06875;
    let prism = 1.2 * 128.0 * r * r * (2.0 * std::f64::consts::PI / 256.0).sin();
    assert!(
        (volume - prism).abs() < 1e-6 * prism,
        "{volume} against {prism}"
    );
    let body = hydrofit::tables::mesh::load(&shipped).unwrap();
    let r = crosscheck::against_mesh(
        &Hull::default(),
        &body,
        crosscheck::Tolerance {
            volume_rel: 2e-4,
            position_m: 1e-4,
        },
    );
    assert!(r.failures().is_empty(), "{}", r.summary());
}

#[test]
fn tables_round_trip_through_files_and_the_report_grid_has_its_size() {
    let h = Hull::default();
    let (z, t) = tables::report_axes();
    assert_eq!((z.n, t.n), (6001, 91));
    let (z, t) = tables::default_axes(&h);
    assert_eq!((z.start, z.end(), z.n, t.n), (-0.604, 0.604, 1209, 181));
    let small = hydrosim::table::BuoyancyTable::compute(
        &h,
        hydrosim::table::GridAxis::new(-0.1, 0.1, 0.01),
        t,
    );
    let dir = tempfile::tempdir().unwrap();
    let (j, c) = (dir.path().join("t.json"), dir.path().join("t.csv"));
    tables::write_table(&small, &j, Some(&c)).unwrap();
    assert_eq!(tables::read_table(&j).unwrap(), small);
    let csv = std::fs::read_to_string(&c).unwrap();
    assert_eq!(csv.lines().count(), 1 + 21 * 181);
    assert!(csv.starts_with("z0_m,theta_deg,volume_m3,xb_m,zb_m\n-0.1,-90,"));
    let hull_toml =
        "name = \"bad\"\n[[piece]]\nkind = \"cylinder\"\nx0 = 0.5\nx1 = 0.1\nr = 0.05\n";
    let e = tables::read_hull(Some(&write(dir.path(), "h.toml", hull_toml)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("expected x0 < x1"), "{e}");
}

#[test]
fn an_offsets_hull_from_csv_floats_as_the_cylinder_and_bad_rows_name_their_line() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "hull.toml",
        "name = \"csv-cylinder\"\n[[piece]]\nkind = \"offsets\"\nfile = \"offsets.csv\"\n",
    );
    write(
        dir.path(),
        "offsets.csv",
        "x_m,r_m\n-0.6,0.06875\n-0.2,0.06875\n# midbody\n0.2,0.06875\n0.6,0.06875\n",
    );
    let h = tables::read_hull(Some(&dir.path().join("hull.toml"))).unwrap();
    for (z0, deg) in [(0.03, 0.0), (0.1, 20.0), (-0.3, 75.0)] {
        let (a, b) = (
            submerged(&h, z0, f64::to_radians(deg)),
            submerged(&Hull::default(), z0, f64::to_radians(deg)),
        );
        assert!((a.volume - b.volume).abs() < 1e-12 * b.volume.max(1e-9));
        assert!((a.xb - b.xb).abs() < 1e-12 && (a.zb - b.zb).abs() < 1e-12);
    }
    // The command line floats it where the cylinder floats (the report's 57 mm).
    let o = Command::new(env!("CARGO_BIN_EXE_hydrofit"))
        .args(["equilibrium", "--hull"])
        .arg(dir.path().join("hull.toml"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("floats with CO 0.0569 m below"));
    write(
        dir.path(),
        "offsets.csv",
        "x_m,r_m\n-0.6,0.06875\n0.6,wide\n",
    );
    let e = tables::read_hull(Some(&dir.path().join("hull.toml")))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("offsets.csv:3: expected two numbers x_m,r_m, found '0.6,wide'"),
        "{e}"
    );
}
