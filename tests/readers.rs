//! Reader edge cases, on fixtures shaped like the real files of
//! shared/reference/fluent-formats.md.

use hydrofit::fluent::{self, force_report::Total, BlockKind, FluentFile, Kind};
use hydrofit::ErrorKind;
use std::path::Path;

fn p() -> &'static Path {
    Path::new("fixture.out")
}

fn report(text: &str) -> fluent::ReportFile {
    match fluent::parse(text, p()).unwrap() {
        FluentFile::Report(r) => r,
        other => panic!("expected a report file, got {other:?}"),
    }
}

#[test]
fn report_file_columns_come_from_line_three_with_spaces_and_parentheses() {
    let r = report(
        "\"sqvelx\"\n\"Time Step\" \"sqvelx etc..\"\n(\"Time Step\" \"sqvelx(circle_0)\" \"sqvelx(circle_1)\" \"flow-time\")\n20260 -0.1196056231856346 -0.2724964618682861 20.26000076293945\n20261 -0.12 -0.27 20.27\n",
    );
    assert_eq!(r.index_name, "Time Step");
    assert_eq!(
        r.columns,
        ["sqvelx(circle_0)", "sqvelx(circle_1)", "flow-time"]
    );
    assert_eq!(r.index, [20260, 20261]);
    assert_eq!(r.column("flow-time").unwrap(), [20.26000076293945, 20.27]);
    assert_eq!(r.title, "sqvelx");
}

#[test]
fn flow_time_in_any_position_is_addressed_by_name() {
    let r = report("\"f\"\n\"Time Step\" \"flow-time etc..\"\n(\"Time Step\" \"flow-time\" \"fx\" \"fy\")\n0 0 0 0\n1 0.1 2.5 -1\n");
    assert_eq!(r.column("fx").unwrap(), [0.0, 2.5]);
    assert_eq!(r.column("flow-time").unwrap(), [0.0, 0.1]);
    // The step-0 row is kept by the reader (the batch drops it).
    assert_eq!(r.index[0], 0);
}

#[test]
fn both_number_styles_and_exponent_forms_parse_exactly() {
    let r = report("\"r\"\n\"Iteration\" \"a etc..\"\n(\"Iteration\" \"a\" \"b\" \"c\" \"d\")\n1 0.1576155897492945 -7.221022e-06 2.766960540211561e-28 1.5E+02\n2 6.100000000000001 0.3308057 291.1300048828125 0\n");
    assert_eq!(r.values[0], [0.1576155897492945, 6.100000000000001]);
    assert_eq!(r.values[1], [-7.221022e-06, 0.3308057]);
    assert_eq!(r.values[2], [2.766960540211561e-28, 291.1300048828125]);
    assert_eq!(r.values[3], [150.0, 0.0]);
}

#[test]
fn restart_rows_with_repeated_indices_keep_the_later_row() {
    let r = report(
        "\"r\"\n\"Iteration\" \"fx\"\n(\"Iteration\" \"fx\")\n1 10\n2 20\n3 30\n2 21\n3 31\n4 41\n",
    );
    assert_eq!(r.index, [1, 2, 3, 4]);
    assert_eq!(r.values[0], [10.0, 21.0, 31.0, 41.0]);
    assert_eq!(r.duplicates_replaced, 2);
}

#[test]
fn truncated_last_row_is_dropped_and_reported() {
    let r = report(
        "\"r\"\n\"Iteration\" \"fx etc..\"\n(\"Iteration\" \"fx\" \"fy\")\n1 1 2\n2 1 2\n3 1",
    );
    assert_eq!(r.index, [1, 2]);
    assert_eq!(r.truncated_line, Some(6));
    // A number cut in the middle on an unterminated last line.
    let r = report(
        "\"r\"\n\"Iteration\" \"fx etc..\"\n(\"Iteration\" \"fx\" \"fy\")\n1 1 2\n2 1 2.5e-",
    );
    assert_eq!(r.index, [1]);
}

#[test]
fn a_short_row_in_the_middle_is_an_error_with_its_line() {
    let e = fluent::parse(
        "\"r\"\n\"Iteration\" \"fx etc..\"\n(\"Iteration\" \"fx\" \"fy\")\n1 1 2\n2 1\n3 1 2\n",
        p(),
    )
    .unwrap_err();
    assert_eq!(e.line, Some(5));
    assert!(
        e.to_string()
            .starts_with("fixture.out:5: expected 3 fields"),
        "{e}"
    );
}

#[test]
fn crlf_line_ends_are_accepted() {
    let r = report("\"r\"\r\n\"Iteration\" \"fx\"\r\n(\"Iteration\" \"fx\")\r\n1 1.5\r\n2 2.5\r\n");
    assert_eq!(r.values[0], [1.5, 2.5]);
    assert_eq!(r.truncated_line, None);
}

#[test]
fn legacy_monitor_history_without_line_three() {
    let r =
        report("\"Convergence history of Drag on hull\"\n\"Iteration\" \"drag\"\n1 0.5\n2 0.4\n");
    assert_eq!(r.columns, ["drag"]);
    assert_eq!(r.values[0], [0.5, 0.4]);
}

#[test]
fn continuation_files_merge_in_order_later_rows_win() {
    let a = report("\"r\"\n\"Iteration\" \"fx\"\n(\"Iteration\" \"fx\")\n1 1\n2 2\n3 3\n");
    let b = report("\"r\"\n\"Iteration\" \"fx\"\n(\"Iteration\" \"fx\")\n3 30\n4 40\n");
    let m = fluent::ReportFile::merge(vec![a.clone(), b], p()).unwrap();
    assert_eq!(m.index, [1, 2, 3, 4]);
    assert_eq!(m.values[0], [1.0, 2.0, 30.0, 40.0]);
    let c = report("\"r\"\n\"Iteration\" \"fy\"\n(\"Iteration\" \"fy\")\n5 1\n");
    assert!(fluent::ReportFile::merge(vec![a, c], p()).is_err());
}

#[test]
fn non_numeric_and_non_finite_values_are_errors() {
    let e = fluent::parse(
        "\"r\"\n\"Iteration\" \"fx\"\n(\"Iteration\" \"fx\")\n1 abc\n2 1\n",
        p(),
    )
    .unwrap_err();
    assert_eq!(
        e.kind,
        ErrorKind::NotANumber {
            found: "abc".into()
        }
    );
    assert_eq!(e.line, Some(4));
    for bad in ["nan", "NaN", "inf", "-Infinity"] {
        let e = fluent::parse(
            &format!("\"r\"\n\"Iteration\" \"fx\"\n(\"Iteration\" \"fx\")\n1 {bad}\n2 1\n"),
            p(),
        )
        .unwrap_err();
        assert!(matches!(e.kind, ErrorKind::NotFinite { .. }), "{bad}: {e}");
    }
}

#[test]
fn empty_binary_and_unknown_files_are_refused() {
    assert_eq!(fluent::parse("", p()).unwrap_err().kind, ErrorKind::Empty);
    assert_eq!(
        fluent::parse(" \n\n", p()).unwrap_err().kind,
        ErrorKind::Empty
    );
    assert_eq!(
        fluent::parse_bytes(b"\"r\"\0\x01\x02", p())
            .unwrap_err()
            .kind,
        ErrorKind::Binary
    );
    assert_eq!(
        fluent::parse_bytes(&[0xff, 0xfe, 0x41], p())
            .unwrap_err()
            .kind,
        ErrorKind::Binary
    );
    let e = fluent::parse(
        "cellnumber,    x-coordinate,    y-coordinate\n         1,-3.9E-05, 7.9E-03\n",
        p(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("ASCII solution export"), "{e}");
    let e = fluent::parse("hello world\n1 2 3\n", p()).unwrap_err();
    assert!(e.to_string().contains("not a Fluent report file"), "{e}");
    let e = fluent::parse("\"r\"\n\"Iteration\" \"fx\"\n(\"Iteration\" \"fx\"\n", p()).unwrap_err();
    assert_eq!(e.line, Some(3));
    let e = fluent::parse("\"r\"\n\"Step\" \"fx\"\n(\"Step\" \"fx\")\n1 2\n", p()).unwrap_err();
    assert!(
        e.to_string()
            .contains("'Iteration', 'Time Step' or 'Flow Time'"),
        "{e}"
    );
}

const SCALAR_FORCES: &str = "\
Forces - Direction Vector (0.997564 0.0697564 0)                                     \n\
                          Forces [N]                                      Coefficients\n\
Zone                      Pressure        Viscous         Total           Pressure        Viscous         Total\n\
airfoil_bottom            -87.456299      2.3666472       -85.089651      -0.044263858    0.0011978204    -0.043066037\n\
slat_bottom               72.244922       0.16883149      72.413753       0.036564993     8.5449913e-05   0.036650443\n\
hub:008                   1               2               3               0               0               0\n\
------------------------- --------------- --------------- --------------- --------------- --------------- ---------------\n\
Net                       67.335094       19.742291       87.077385       0.034080004     0.0099920757    0.04407208      \n";

const VECTOR_FORCES: &str = "\
Forces\n\
                          Forces [N]                                                                                  \n\
Zone                      Pressure                                      Viscous                                       \n\
airfoil_bottom            (-147.30389 852.80731 0)                      (2.302856 0.99490303 0)                       \n\
------------------------- --------------------------------------------- --------------------------------------------- \n\
Net                       (-213.36933 4016.6157 0)                      (19.597699 2.757181 0)                        (-193.771631 4019.372881 0)\n";

fn forces(text: &str) -> fluent::ForceReport {
    match fluent::parse(text, Path::new("r.frp")).unwrap() {
        FluentFile::Forces(f) => f,
        other => panic!("expected a force report, got {other:?}"),
    }
}

#[test]
fn scalar_force_block_with_direction_vector_and_zone_rows() {
    let f = forces(SCALAR_FORCES);
    assert_eq!(f.blocks.len(), 1);
    let b = &f.blocks[0];
    assert_eq!(b.kind, BlockKind::Forces);
    assert_eq!(b.direction, Some([0.997564, 0.0697564, 0.0]));
    assert_eq!(b.zones.len(), 3);
    assert_eq!(b.zones[2].0, "hub:008");
    assert_eq!(b.net.total(), Total::Scalar(87.077385));
}

#[test]
fn vector_force_block_uses_the_total_triplet_or_pressure_plus_viscous() {
    let f = forces(VECTOR_FORCES);
    assert_eq!(
        f.blocks[0].net.total(),
        Total::Vector([-193.771631, 4019.372881, 0.0])
    );
    // Zone rows with only pressure and viscous: the total is their sum.
    let Total::Vector(z) = f.blocks[0].zones[0].1.total() else {
        panic!()
    };
    assert!((z[0] - (-147.30389 + 2.302856)).abs() < 1e-12);
}

#[test]
fn moment_blocks_with_and_without_axis_and_old_units() {
    let text = "\
Moments - Moment Center (-1.1323 0 0)\n\
                          Moments (n-m)\n\
Zone                      Pressure               Viscous               Total\n\
hull                      (1 2 3)                (0.1 0.2 0.3)         (1.1 2.2 3.3)\n\
------------------------- ---------\n\
Net                       (1 2 3)                (0.1 0.2 0.3)         (1.1 2.2 3.3)\n\
\n\
Moments - Moment Center (0 0 0) Moment Axis (0 0 1)\n\
                          Moments [N-m]                                   Coefficients\n\
Zone                      Pressure        Viscous         Total\n\
hull                      4               1               5\n\
-------------------------\n\
Net                       4               1               5\n\
Forces - Direction Vector (1 0 0)\n\
                          Forces (n)\n\
Zone                      Pressure        Viscous         Total\n\
korpus                    -10.571669      -1              -11.571669\n\
---\n\
Net                       -10.571669      -1              -11.571669\n";
    let f = forces(text);
    assert_eq!(f.blocks.len(), 3);
    assert_eq!(f.blocks[0].centre, Some([-1.1323, 0.0, 0.0]));
    assert_eq!(f.blocks[0].axis, None);
    assert_eq!(f.blocks[1].axis, Some([0.0, 0.0, 1.0]));
    assert_eq!(f.blocks[1].net.total(), Total::Scalar(5.0));
    assert_eq!(f.blocks[2].group, "Forces (n)");
}

#[test]
fn several_prints_and_unrelated_lines_between_blocks() {
    let text = format!(
        "Welcome to ANSYS Fluent\n  iter  continuity\n   100  1.0e-03\n(cx-gui-do cx-activate-item \"Force Reports*PanelButtons*PushButton1(OK)\")\n{VECTOR_FORCES}\n   200  1.0e-04 0:00:01 10\n{}",
        VECTOR_FORCES.replace("(-193.771631 4019.372881 0)", "(-190 4000 0)")
    );
    let f = forces(&text);
    assert_eq!(f.blocks.len(), 2);
    assert_eq!(
        f.blocks[1].net.total(),
        Total::Vector([-190.0, 4000.0, 0.0])
    );
    assert!(f.blocks[1].line > f.blocks[0].line);
}

#[test]
fn a_block_without_net_row_is_an_error() {
    let cut = &VECTOR_FORCES[..VECTOR_FORCES.find("Net").unwrap()];
    let e = fluent::parse(cut, Path::new("r.frp")).unwrap_err();
    assert!(e.to_string().contains("ends before its 'Net' row"), "{e}");
    // A flux report's Net row alone is not a force block.
    let flux = "                  Mass Flow Rate               [kg/s]\n-------------------------------- --------------------\n                             inlet        9.4362709e-05\n                               Net        4.1472958e-10\n";
    assert!(fluent::detect(flux, Path::new("f.trn")).is_err());
}

#[test]
fn xy_file_with_several_blocks_tabs_spaces_and_non_monotonic_x() {
    let text = "(title \"X-Coordinate\")\n(labels \"Position\" \"X-Coordinate\")\n\n((xy/key/label \"lf-05\")\n0\t0.00140781\n0.0022\t0.00159509\n0.00239404\t0.0016\n0.0024\t0.00160015\n)\n\n((xy/key/label \"z1-80\")\n-0.00732   328.41\n)\n";
    assert_eq!(fluent::detect(text, p()).unwrap(), Kind::Xy);
    let FluentFile::Xy(xy) = fluent::parse(text, p()).unwrap() else {
        panic!()
    };
    assert_eq!(xy.title.as_deref(), Some("X-Coordinate"));
    assert_eq!(xy.labels, ["Position", "X-Coordinate"]);
    assert_eq!(xy.curves.len(), 2);
    assert_eq!(xy.curves[0].x, [0.0, 0.0022, 0.00239404, 0.0024]);
    assert_eq!(xy.curves[1].y, [328.41]);
    let e = fluent::parse("((xy/key/label \"a\")\n1 2\n", p()).unwrap_err();
    assert!(e.to_string().contains("not closed"), "{e}");
    let e = fluent::parse("((xy/key/label \"a\")\n1 2 3\n)\n", p()).unwrap_err();
    assert_eq!(e.line, Some(2));
}

#[test]
fn a_monitor_history_written_against_flow_time_is_read_in_time_order() {
    // The shape of a surface or force monitor written to file in a transient run: a quoted
    // title, `"Flow Time"` and the monitor's name on one tab-separated line, no
    // parenthesised list, CRLF line ends; the time steps change (0.01 s, then 0.005 s) and
    // a restart from an earlier time repeats 0.03 s.
    let text = "\"Drag Convergence\"\r\n\"Flow Time\"\t\"cd\"\r\n0.01\t1.25\r\n0.02\t1.2\r\n0.03\t1.19\r\n0.03\t1.18\r\n0.035\t1.17\r\n0.04\t1.165\r\n";
    let r = report(text);
    assert_eq!(r.title, "Drag Convergence");
    assert_eq!(r.index_name, "Flow Time");
    assert_eq!(r.columns, ["flow-time", "cd"]);
    assert_eq!(
        r.column("flow-time").unwrap(),
        [0.01, 0.02, 0.03, 0.035, 0.04]
    );
    // The later row at 0.03 s wins, as a repeated step does.
    assert_eq!(r.column("cd").unwrap(), [1.25, 1.2, 1.18, 1.17, 1.165]);
    assert_eq!(r.duplicates_replaced, 1);
    assert!(r.index.windows(2).all(|w| w[0] < w[1]));
    // A negative time names its line.
    let bad = fluent::parse("\"m\"\n\"Flow Time\" \"cd\"\n0.01 1\n-0.02 1\n", p()).unwrap_err();
    assert_eq!(bad.line, Some(4), "{bad}");
    assert!(
        bad.to_string().contains("Flow Time from 0 to 1e9 s"),
        "{bad}"
    );
    // So does a time beyond any run's (a corrupt print whose square would overflow the
    // trend's sums), as an index and as a `flow-time` column of an iteration history.
    let bad = fluent::parse("\"m\"\n\"Flow Time\" \"cd\"\n0.01 1\n1e300 1\n", p()).unwrap_err();
    assert_eq!(bad.line, Some(4), "{bad}");
    assert!(bad.to_string().contains("found 1e300"), "{bad}");
    let text = "\"r\"\n\"Iteration\" \"cd etc..\"\n(\"Iteration\" \"cd\" \"flow-time\")\n1 1 0.01\n2 1 1e300\n3 1 0.03\n";
    let bad = fluent::parse(text, p()).unwrap_err();
    assert_eq!(bad.line, Some(5), "{bad}");
    assert!(
        bad.to_string().contains("flow-time from 0 to 1e9 s"),
        "{bad}"
    );
}

/// Every report file of the fixtures (real Fluent 2022R2 exports, the Roddy series) reads the
/// same in chunks, as batches read them, as from its whole text.
#[test]
fn report_files_read_in_chunks_are_the_files_parsed_whole() {
    let mut seen = 0;
    let mut stack = vec![crate::root().join("tests/fixtures")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            if !fluent::report_file::starts_as_report_file(&p) {
                continue;
            }
            let Ok(text) = std::fs::read_to_string(&p) else {
                continue;
            };
            let whole = fluent::report_file::parse(&text, &p);
            let mut bytes = 0;
            let chunked = fluent::report_file::read_chunked(&p, |b| bytes += b.len());
            assert_eq!(bytes, text.len(), "{}", p.display());
            match (whole, chunked) {
                (Ok(a), Ok(b)) => assert_eq!(a, b, "{}", p.display()),
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                (a, b) => panic!("{}: {:?} against {:?}", p.display(), a.err(), b.err()),
            }
            seen += 1;
        }
    }
    assert!(seen >= 5, "{seen} report files");
}
