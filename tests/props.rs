//! Property tests: the readers return errors on any input, never panic.

use hydrofit::fluent;
use proptest::prelude::*;
use std::path::Path;

const VALID: [&str; 3] = [
    "\"r\"\n\"Iteration\" \"fx etc..\"\n(\"Iteration\" \"fx\" \"fy(hull)\" \"flow-time\")\n0 0 0 0\n1 1.5 -2e-3 0.1\n2 1.25 -2.5e-3 0.2\n",
    "Forces\n   Forces [N]\nZone  Pressure Viscous Total\nhull (1 2 3) (0.1 0.2 0.3) (1.1 2.2 3.3)\n-----\nNet (1 2 3) (0.1 0.2 0.3) (1.1 2.2 3.3)\nMoments - Moment Center (0 0 0) Moment Axis (0 0 1)\n Moments [N-m]\nZone P V T\nhull 1 2 3\n---\nNet 1 2 3\n",
    "(title \"t\")\n(labels \"x\" \"y\")\n((xy/key/label \"fx\")\n1\t2\n2 3\n)\n",
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn random_stl_bytes_and_meshes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        if let Ok(f) = hydrofit::tables::stl::parse(&bytes, Path::new("x.stl")) {
            let _ = hydrofit::tables::mesh::check(&hydrofit::tables::mesh::Mesh::from_triangles(&f.tris));
        }
    }

    #[test]
    fn arbitrary_triangle_soups_are_checked_without_panic(
        tris in proptest::collection::vec(
            proptest::array::uniform3(proptest::array::uniform3(
                prop_oneof![-1e300f64..1e300, -2.0f64..2.0, Just(0.0), Just(1.0)])),
            0..24),
    ) {
        let m = hydrofit::tables::mesh::Mesh::from_triangles(&tris);
        let _ = hydrofit::tables::mesh::check(&m);
    }

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = fluent::parse_bytes(&bytes, Path::new("x"));
    }

    #[test]
    fn random_text_never_panics(s in "[\"()a-zA-Z0-9 .eE+\\-\t\r\n]{0,300}") {
        let _ = fluent::parse(&s, Path::new("x"));
    }

    #[test]
    fn mutated_valid_files_never_panic(
        which in 0usize..3,
        edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>(), 0u8..3), 1..8),
    ) {
        let mut bytes = VALID[which].as_bytes().to_vec();
        for (at, b, op) in edits {
            if bytes.is_empty() { break; }
            let i = at.index(bytes.len());
            match op {
                0 => bytes[i] = b,
                1 => { bytes.remove(i); }
                _ => bytes.insert(i, b),
            }
        }
        let _ = fluent::parse_bytes(&bytes, Path::new("x"));
    }

    #[test]
    fn truncating_a_valid_file_anywhere_never_panics(which in 0usize..3, cut in any::<prop::sample::Index>()) {
        let v = VALID[which].as_bytes();
        let _ = fluent::parse_bytes(&v[..cut.index(v.len() + 1).min(v.len())], Path::new("x"));
    }

    #[test]
    fn random_manifests_never_panic(s in "[a-z0-9/.,+\\- \n\";*?#]{0,200}") {
        // The separators of several files per run (`;`) and the pattern characters (`*`, `?`)
        // included, over a folder that holds files for them to match.
        let dir = tempfile::tempdir().unwrap();
        for f in ["a", "b.out", "runs/c.out"] {
            crate::write(dir.path(), f, VALID[0]);
        }
        let _ = hydrofit::batch::manifest::parse(
            &format!("file,rudder_deg,axis,direction,speed_mps\n{s}"),
            Path::new("cases.csv"),
            dir.path(),
        );
    }

    #[test]
    fn random_batches_load_to_an_error_or_a_batch_never_a_panic(
        rows in proptest::collection::vec(
            (
                "[a-z*?;/.]{0,12}",
                prop_oneof![Just("0".to_string()), Just("-5".to_string()), "[-0-9.e]{0,6}"],
                "[xyzq]{0,2}",
                "[+\\-a]{0,2}",
                prop_oneof![Just("0.6".to_string()), "[-0-9.e]{0,6}"],
                prop_oneof![Just(String::new()), Just("4".to_string()), "[-0-9.ena]{0,5}"],
            ),
            0..6,
        ),
        toml in prop_oneof![
            Just(String::new()),
            Just("[grid]\nallow_partial = true\n".to_string()),
            "[a-z_\\[\\]=\" .0-9\n]{0,60}",
        ],
        which in proptest::collection::vec(0usize..3, 0..6),
    ) {
        // batch::load end to end: manifest (with drift columns), batch.toml, and run files of
        // every format, including broken ones.
        let dir = tempfile::tempdir().unwrap();
        let mut cases = String::from("file,rudder_deg,axis,direction,speed_mps,drift_deg\n");
        for (k, (file, rudder, axis, dir_s, speed, drift)) in rows.iter().enumerate() {
            let name = format!("r{k}.out");
            let text = VALID[which.get(k).copied().unwrap_or(0)];
            crate::write(dir.path(), &name, &text[..text.len() * (k + 1) / 6]);
            let file = if file.is_empty() { name } else { file.clone() };
            cases.push_str(&format!("{file},{rudder},{axis},{dir_s},{speed},{drift}\n"));
        }
        crate::write(dir.path(), "cases.csv", &cases);
        crate::write(dir.path(), "batch.toml", &toml);
        let _ = hydrofit::batch::load(dir.path());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_stl_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let _ = hydrofit::tables::stl::parse(&bytes, Path::new("x.stl"));
    }

    #[test]
    fn a_binary_stl_header_with_any_count_never_panics(n in any::<u32>(), extra in 0usize..200) {
        let mut b = vec![0u8; 80];
        b.extend_from_slice(&n.to_le_bytes());
        b.extend(std::iter::repeat_n(7u8, extra));
        let _ = hydrofit::tables::stl::parse(&b, Path::new("x.stl"));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn config_hull_and_scenario_parsers_never_panic(s in "[a-z_\\[\\]=\" .0-9\\-+\n]{0,200}") {
        let _ = hydrofit::batch::config::BatchConfig::parse(&s, Path::new("batch.toml"));
        let _ = hydrosim::hull::Hull::from_toml(&s);
        let _ = hydrosim::scenario::Scenario::from_toml(&s);
    }

    #[test]
    fn mutated_scenarios_never_panic(edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6)) {
        let base = "name = \"x\"\nduration_s = 1.0\ndamping = \"analytic\"\nrestoring = \"quadrature\"\n[initial]\nposition_m = [0.0, 0.0, 0.5]\n[[event]]\nt_s = 0.5\naction = \"rudder\"\nvalue = 5.0\n";
        let mut b = base.as_bytes().to_vec();
        for (at, v) in edits {
            let i = at.index(b.len());
            b[i] = v;
        }
        if let Ok(text) = std::str::from_utf8(&b) {
            if let Ok(s) = hydrosim::scenario::Scenario::from_toml(text) {
                if let Ok(m) = hydrosim::sim::Model::new(&s, None) {
                    // Short runs only: a mutated duration is capped.
                    if s.duration_s <= 2.0 {
                        let _ = hydrosim::sim::run(&s, &m);
                    }
                }
            }
        }
    }
}
