//! Bad input at every door, table-driven: each case edits one input of a folder of real
//! inputs (a batch of the example's runs with a force report and an XY file among them, a
//! scenario and its coefficient file, a hull, an offsets table, STL meshes), runs one
//! command, and expects exit code 2, an error that names the file (and the line or key
//! where the case says `line`) and what was expected, and every file of the folder as it
//! was (hashed before and after: nothing created, nothing changed).
//!
//! Each case carries the class of the bad-input review it belongs to: 1 outputs that would
//! destroy inputs, 3 absurd values, 4 unbounded work (and inputs that would block: FIFOs),
//! 5 readers that would guess (and settings that would be ignored: a `batch.toml` or a
//! cache folder that is something else), 6 meshes, 8 unclear errors. Each command is
//! killed after 30 s, so an input that blocks fails its case instead of hanging the suite. Classes 2 (names as paths), 7 (partial output) and 9 (signs and edges
//! in the simulator) have their own tests (`outputs.rs`, `manoeuvring.rs`).

use crate::outputs::snapshot;
use std::path::Path;

/// One edit of the folder before the command runs.
enum Edit {
    /// Replace the first occurrence of `.1` by `.2` in file `.0` (which must change it).
    Sub(&'static str, &'static str, &'static str),
    /// Append text to a file.
    Append(&'static str, &'static str),
    /// Write a file with this text.
    Put(&'static str, &'static str),
    /// Write a file with these bytes.
    Bytes(&'static str, &'static [u8]),
    /// Copy `tests/fixtures/bad-input/<.1>` to `.0`.
    Fixture(&'static str, &'static str),
    /// Remove a file.
    Remove(&'static str),
    /// Cut the last `.1` bytes of a file.
    Cut(&'static str, usize),
    /// Keep only the first `.1` bytes of a file.
    Keep(&'static str, usize),
    /// Put a FIFO (named pipe, no writer) at this path, in place of any file there.
    Fifo(&'static str),
    /// Put an empty folder at this path, in place of any file there.
    Folder(&'static str),
    /// Put a symbolic link to nothing at this path, in place of any file there.
    Dangling(&'static str),
    /// Replace every occurrence of `.1` by `.2` in file `.0` (which must change it).
    All(&'static str, &'static str, &'static str),
    /// Edit a JSON file as a value and write it back pretty (a hand edit of a coefficient
    /// file: a duplicated set, a point of the wrong sign).
    Json(&'static str, fn(&mut serde_json::Value)),
    /// Write at this path the text a function makes (an input too large to spell out).
    Made(&'static str, fn() -> String),
}

/// An offsets table of 20,000 stations of the report's hull (a spheroid of 1.2 m by
/// 0.1375 m): a digitised profile far denser than any buoyancy table needs.
fn dense_offsets() -> String {
    let n = 20_000;
    let mut t = String::from("x_m,r_m\n");
    for i in 0..n {
        let x = -0.6 + 1.2 * i as f64 / (n - 1) as f64;
        let r = 0.06875 * (1.0 - (x / 0.6).powi(2)).max(0.0).sqrt();
        t.push_str(&format!("{x},{r}\n"));
    }
    t
}
use Edit::*;

/// A run added to the batch for the OpenFOAM and STAR-CCM+ cases.
const ROW: &str = "runs/of.dat,-10,y,+,0.3\n";
const ROW_CASE: &str = "runs/ofcase,-10,y,+,0.3\n";
const ROW_STAR: &str = "runs/star.csv,-10,y,+,0.3\n";
/// The Foundation's `forces.dat`, three rows.
const OF_ORG: &str = "# Forces\n# CofR        : (0 0 0)\n# Time        forces(pressure viscous)\tmoments(pressure viscous)\n\
0.1\t((1 2 3) (0.1 0.2 0.3)) ((4 5 6) (0.4 0.5 0.6))\n\
0.2\t((1 2 3) (0.1 0.2 0.3)) ((4 5 6) (0.4 0.5 0.6))\n\
0.3\t((1 2 3) (0.1 0.2 0.3)) ((4 5 6) (0.4 0.5 0.6))\n";
/// ESI's `force.dat`, three rows.
const OF_ESI: &str = "# Force\n# CofR        : (0 0 0)\n#\n# Time        \ttotal_x total_y total_z\tpressure_x pressure_y pressure_z\tviscous_x viscous_y viscous_z\n\
0.1 1.1 2.2 3.3 1 2 3 0.1 0.2 0.3\n0.2 1.1 2.2 3.3 1 2 3 0.1 0.2 0.3\n0.3 1.1 2.2 3.3 1 2 3 0.1 0.2 0.3\n";
/// A `coefficient.dat` (v2006 order), three rows.
const OF_COEF: &str = "# Force coefficients\n# dragDir     : (1 0 0)\n# sideDir     : (0 1 0)\n# liftDir     : (0 0 1)\n\
# rollAxis    : (1 0 0)\n# pitchAxis   : (0 1 0)\n# yawAxis     : (0 0 1)\n# magUInf     : 1.5\n# lRef        : 1.2\n\
# Aref        : 0.0148\n# CofR        : (0 0 0)\n#\n# Time Cd Cs Cl CmRoll CmPitch CmYaw\n\
1 0.3 0 0.1 0 0.01 0\n2 0.3 0 0.1 0 0.01 0\n3 0.3 0 0.1 0 0.01 0\n";
/// A STAR-CCM+ monitor export, three rows.
const STAR: &str = "\"Iteration\",\"Fx Monitor: Force (N)\",\"Fy Monitor: Force (N)\",\"Fz Monitor: Force (N)\",\"Mx Monitor: Moment (N-m)\",\"My Monitor: Moment (N-m)\",\"Mz Monitor: Moment (N-m)\"\n\
1,1,2,3,4,5,6\n2,1,2,3,4,5,6\n3,1,2,3,4,5,6\n";
/// A STAR-CCM+ report summary.
const STAR_SUM: &str = "Report Name, Value, Unit, \nFx, 1.0, N, \nFy, 2.0, N, \nFz, 3.0, N, \nMx, 4.0, N-m, \nMy, 5.0, N-m, \nMz, 6.0, N-m, \n";

/// A bad input: its class, a label, the edits, the command line and the fragments its error
/// must hold (`line`: a `file:N` or `line N` place).
struct Case {
    class: u8,
    label: &'static str,
    edits: &'static [Edit],
    args: &'static [&'static str],
    expected: &'static [&'static str],
}

const fn case(
    class: u8,
    label: &'static str,
    edits: &'static [Edit],
    args: &'static [&'static str],
    expected: &'static [&'static str],
) -> Case {
    Case {
        class,
        label,
        edits,
        args,
        expected,
    }
}

#[rustfmt::skip]
const CASES: &[Case] = &[
    case(3, "manifest axis", &[Sub("b/cases.csv", "0,x,+,0.3", "0,q,+,0.3")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "line"]),
    case(3, "manifest direction", &[Sub("b/cases.csv", "0,x,+,0.3", "0,x,*,0.3")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "line"]),
    case(3, "manifest negative speed", &[Sub("b/cases.csv", "0,x,+,0.3", "0,x,+,-0.3")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "line"]),
    case(3, "manifest nan speed", &[Sub("b/cases.csv", "0,x,+,0.3", "0,x,+,nan")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "line"]),
    case(3, "manifest zero speed", &[Sub("b/cases.csv", "0,x,+,0.3", "0,x,+,0")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "line"]),
    case(3, "manifest missing column", &[Sub("b/cases.csv", "file,rudder_deg,axis,direction,speed_mps", "file,rudder_deg,axis,direction")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "speed_mps"]),
    case(3, "manifest missing file", &[Sub("b/cases.csv", "r0_xpos_0.3-rfile.out", "nothere.out")], &["ingest", "b", "-o", "s.csv"], &["nothere.out"]),
    case(3, "manifest duplicate row", &[Append("b/cases.csv", "runs/r0_xpos_0.3-rfile.out,0,x,+,0.3\n")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "line"]),
    case(5, "manifest short row", &[Append("b/cases.csv", "runs/r0_xpos_0.3-rfile.out,0,x\n")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "line"]),
    case(3, "manifest header only", &[Put("b/cases.csv", "file,rudder_deg,axis,direction,speed_mps\n")], &["ingest", "b", "-o", "s.csv"], &["cases.csv"]),
    case(3, "manifest rudder text", &[Sub("b/cases.csv", "0,x,+,0.3", "abc,x,+,0.3")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "line"]),
    case(3, "manifest yaw rate 1e300", &[Sub("b/cases.csv", "file,rudder_deg,axis,direction,speed_mps", "file,rudder_deg,axis,direction,speed_mps,yaw_rate_rad_s"), Sub("b/cases.csv", "0,x,+,0.3", "0,x,+,0.3,1e300")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "yaw_rate"]),
    case(3, "manifest drift 200", &[Sub("b/cases.csv", "file,rudder_deg,axis,direction,speed_mps", "file,rudder_deg,axis,direction,speed_mps,drift_deg"), Sub("b/cases.csv", "0,x,+,0.3", "0,x,+,0.3,200")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "drift"]),
    case(5, "manifest unknown column", &[Sub("b/cases.csv", "file,rudder_deg,axis,direction,speed_mps", "file,rudder_deg,axis,direction,speed_mps,colour")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "colour"]),
    case(3, "manifest not utf8", &[Bytes("b/cases.csv", &[255, 254, 0, 103, 97, 114, 98, 97, 103, 101, 10])], &["ingest", "b", "-o", "s.csv"], &["cases.csv"]),
    case(3, "manifest absent", &[Remove("b/cases.csv")], &["ingest", "b", "-o", "s.csv"], &["cases.csv"]),
    case(3, "batch unknown key", &[Sub("b/batch.toml", "density_kg_m3 = 1025.0", "density_kg_m3 = 1025.0\ndensty = 1000")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "densty"]),
    case(3, "batch velocity", &[Sub("b/batch.toml", "velocity = \"inflow\"", "velocity = \"sideways\"")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "line"]),
    case(8, "batch frame axis", &[Sub("b/batch.toml", "body_x = \"+x\"", "body_x = \"+q\"")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "line"]),
    case(3, "batch frame not right-handed", &[Sub("b/batch.toml", "body_y = \"+z\"", "body_y = \"+x\"")], &["ingest", "b", "-o", "s.csv"], &["batch.toml"]),
    case(5, "batch origin two numbers", &[Sub("b/batch.toml", "cfd_origin_m = [0.6, 0.0, 0.0]", "cfd_origin_m = [0.6, 0.0]")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "line"]),
    case(5, "batch moment centre two", &[Sub("b/batch.toml", "centre_m = [0.0, 0.0, 0.0]", "centre_m = [-0.6, 0.0]")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "line"]),
    case(3, "batch tolerance zero", &[Sub("b/batch.toml", "tolerance = 0.005", "tolerance = 0.0")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "tolerance"]),
    case(3, "batch tolerance nan", &[Sub("b/batch.toml", "tolerance = 0.005", "tolerance = nan")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "tolerance"]),
    case(3, "batch window 1.5", &[Sub("b/batch.toml", "window_fraction = 0.1", "window_fraction = 1.5")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "window_fraction"]),
    case(3, "batch min samples 0", &[Sub("b/batch.toml", "min_samples = 50", "min_samples = 0")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "min_samples"]),
    case(3, "batch prime length", &[Append("b/batch.toml", "[fit]\nprime_length_m = -1.0\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "prime_length_m"]),
    case(3, "batch syntax", &[Append("b/batch.toml", "[convergence\n")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "line"]),
    case(3, "batch density negative", &[Sub("b/batch.toml", "density_kg_m3 = 1025.0", "density_kg_m3 = -1025.0")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "density"]),
    case(3, "batch max uncertainty nan", &[Sub("b/batch.toml", "tolerance = 0.005", "tolerance = 0.005\nmax_uncertainty = nan")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "max_uncertainty"]),
    case(3, "batch measured unknown", &[Sub("b/batch.toml", "density_kg_m3 = 1025.0", "density_kg_m3 = 1025.0\nmeasured = [\"X\", \"Q\"]")], &["ingest", "b", "-o", "s.csv"], &["batch.toml"]),
    case(3, "batch rudder chord negative", &[Append("b/batch.toml", "[rudder]\nchord_m = -0.07\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "rudder.chord_m"]),
    case(3, "batch rudder aspect ratio nan", &[Append("b/batch.toml", "[rudder]\naspect_ratio = nan\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "rudder.aspect_ratio"]),
    case(3, "batch rudder unknown key", &[Append("b/batch.toml", "[rudder]\nstall_deg = 20\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "stall_deg"]),
    case(3, "batch added mass hull missing", &[Append("b/batch.toml", "[added_mass]\nhull = \"nohull.toml\"\n")], &["fit", "b", "-o", "c.json"], &["nohull.toml"]),
    case(3, "report header only", &[Put("b/runs/r0_xpos_0.3-rfile.out", "\"force-mom-rfile\"\n\"Iteration\" \"force-x etc..\"\n(\"Iteration\" \"force-x\" \"force-y\" \"force-z\" \"moment-x\" \"moment-y\" \"moment-z\")\n")], &["ingest", "b", "-o", "s.csv"], &["r0_xpos_0.3-rfile.out"]),
    case(3, "report nan in middle", &[Sub("b/runs/r0_xpos_0.3-rfile.out", "\n5 ", "\n5 nan ")], &["ingest", "b", "-o", "s.csv"], &["r0_xpos_0.3-rfile.out", "line"]),
    case(5, "report binary", &[Bytes("b/runs/r0_xpos_0.3-rfile.out", &[0, 1, 2, 3, 0, 1, 2, 3])], &["ingest", "b", "-o", "s.csv"], &["r0_xpos_0.3-rfile.out"]),
    case(3, "report empty", &[Put("b/runs/r0_xpos_0.3-rfile.out", "")], &["ingest", "b", "-o", "s.csv"], &["r0_xpos_0.3-rfile.out"]),
    case(8, "report missing moment column", &[Sub("b/runs/r0_xpos_0.3-rfile.out", "\"moment-z\")", "\"other-z\")")], &["ingest", "b", "-o", "s.csv"], &["r0_xpos_0.3-rfile.out", "mz"]),
    case(9, "report flow time 1e300", &[Put("b/runs/r0_xpos_0.3-rfile.out", "\"force-mom-rfile\"\n\"Iteration\" \"force-x etc..\"\n(\"Iteration\" \"force-x\" \"force-y\" \"force-z\" \"moment-x\" \"moment-y\" \"moment-z\" \"flow-time\")\n1 1 2 3 4 5 6 0.01\n2 1 2 3 4 5 6 1e300\n")], &["ingest", "b", "-o", "s.csv"], &["r0_xpos_0.3-rfile.out", "line", "flow-time"]),
    case(5, "report text value", &[Sub("b/runs/r0_xpos_0.3-rfile.out", "\n7 ", "\n7 abc")], &["ingest", "b", "-o", "s.csv"], &["r0_xpos_0.3-rfile.out", "line"]),
    case(8, "report bad continuation", &[Put("b/runs/r0_xpos_0.3-rfile_1.out", "garbage\n1 2 3\n")], &["ingest", "b", "-o", "s.csv"], &["r0_xpos_0.3-rfile_1.out"]),
    case(5, "frp two-number vector", &[Sub("b/runs/r-7.5_zneg_0.6.frp", "Net                       (-0.066780109 0.00048095064 -25.173108)", "Net                       (-0.066780109 0.00048095064)")], &["ingest", "b", "-o", "s.csv"], &["r-7.5_zneg_0.6.frp", "line"]),
    case(5, "frp centre two numbers", &[Sub("b/runs/r-7.5_zneg_0.6.frp", "Moment Center (-0.6 0 0)", "Moment Center (-0.6 0)")], &["ingest", "b", "-o", "s.csv"], &["r-7.5_zneg_0.6.frp", "line"]),
    case(5, "frp lbf", &[Sub("b/runs/r-7.5_zneg_0.6.frp", "Forces [N]", "Forces [lbf]")], &["ingest", "b", "-o", "s.csv"], &["r-7.5_zneg_0.6.frp", "lbf"]),
    case(3, "frp no net", &[Sub("b/runs/r-7.5_zneg_0.6.frp", "Net                       (-0.066780109 0.00048095064 -25.173108)       (-0.011784725 8.4873642e-05 -4.4423132)       (-0.078564835 0.00056582428 -29.615421)\n", "")], &["ingest", "b", "-o", "s.csv"], &["r-7.5_zneg_0.6.frp"]),
    case(3, "frp nan", &[Sub("b/runs/r-7.5_zneg_0.6.frp", "(-0.078564835 0.00056582428 -29.615421)", "(nan 0.00056582428 -29.615421)")], &["ingest", "b", "-o", "s.csv"], &["r-7.5_zneg_0.6.frp", "line"]),
    case(3, "xy nan", &[Sub("b/runs/r-5_zpos_0.3.xy", "2\t0.488347", "2\tnan")], &["ingest", "b", "-o", "s.csv"], &["r-5_zpos_0.3.xy", "line"]),
    case(3, "xy no data", &[Put("b/runs/r-5_zpos_0.3.xy", "(title \"Force and moment history\")\n(labels \"Iteration\" \"force\")\n")], &["ingest", "b", "-o", "s.csv"], &["r-5_zpos_0.3.xy"]),
    case(3, "buoyancy depth reversed", &[], &["buoyancy", "--depth-m", "0.5", "-0.5", "0.01", "-o", "t.json"], &["--depth-m", "END > START"]),
    case(3, "buoyancy depth nan step", &[], &["buoyancy", "--depth-m", "-0.5", "0.5", "nan", "-o", "t.json"], &["--depth-m", "STEP > 0"]),
    case(3, "buoyancy pitch beyond a half turn", &[], &["buoyancy", "--pitch-deg", "-400", "0", "1", "-o", "t.json"], &["--pitch-deg", "180"]),
    case(3, "buoyancy depth past the cap", &[], &["buoyancy", "--depth-m", "-1", "1", "1e-7", "-o", "t.json"], &["--depth-m", "cap"]),
    case(3, "hydrostatics curves reversed", &[], &["hydrostatics", "--curves", "0.1:0.05:5", "-o", "c.csv"], &["--curves", "T1:T2:N"]),
    case(3, "hydrostatics curves too many", &[], &["hydrostatics", "--curves", "0.01:0.1:100000000", "-o", "c.csv"], &["--curves", "10000"]),
    case(3, "hydrostatics trim beyond", &[], &["hydrostatics", "--draught", "0.05", "--trim-deg", "80"], &["--trim-deg", "45"]),
    case(3, "hydrostatics displacement beyond the body", &[], &["hydrostatics", "--displacement", "1e9"], &["--displacement", "displaces less"]),
    case(3, "stability heels reversed", &[], &["stability", "--draught", "0.1", "--kg", "0.05", "--heel-deg", "90", "0", "1", "-o", "gz.csv"], &["--heel-deg", "END >= START"]),
    case(3, "stability too many heels", &[], &["stability", "--draught", "0.1", "--kg", "0.05", "--heel-deg", "0", "90", "0.001", "-o", "gz.csv"], &["--heel-deg", "3601"]),
    case(3, "hydrostatics draught beyond the hull", &[], &["hydrostatics", "--draught", "0.5"], &["draught 0.5", "0.1375"]),
    case(3, "stability draught beyond the hull", &[], &["stability", "--draught", "0.2", "--kg", "0.05", "-o", "gz.csv"], &["draught 0.2", "extent"]),
    case(3, "hull zero radius", &[Put("h.toml", "name = \"h\"\n[[piece]]\nkind = \"cylinder\"\nx0 = -0.6\nx1 = 0.6\nr = 0.0\n")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml", "r"]),
    case(3, "hull negative radius", &[Put("h.toml", "name = \"h\"\n[[piece]]\nkind = \"cylinder\"\nx0 = -0.6\nx1 = 0.6\nr = -0.06875\n")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml"]),
    case(3, "hull reversed", &[Put("h.toml", "name = \"h\"\n[[piece]]\nkind = \"cylinder\"\nx0 = 0.6\nx1 = -0.6\nr = 0.06875\n")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml"]),
    case(3, "hull unknown kind", &[Put("h.toml", "name = \"h\"\n[[piece]]\nkind = \"sphere\"\nx0 = -0.6\nx1 = 0.6\nr = 0.06875\n")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml", "line"]),
    case(4, "hull mm", &[Put("h.toml", "name = \"h\"\n[[piece]]\nkind = \"cylinder\"\nx0 = -600.0\nx1 = 600.0\nr = 68.75\n")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml", "millimetres?"]),
    case(3, "hull gap", &[Put("h.toml", "name = \"h\"\n[[piece]]\nkind = \"cylinder\"\nx0 = -0.6\nx1 = 0.6\nr = 0.06875\n[[piece]]\nkind = \"cylinder\"\nx0 = 0.7\nx1 = 0.9\nr = 0.06875\n")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml"]),
    case(3, "hull nan", &[Put("h.toml", "name = \"h\"\n[[piece]]\nkind = \"cylinder\"\nx0 = -0.6\nx1 = 0.6\nr = nan\n")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml"]),
    case(3, "hull unknown key", &[Put("h.toml", "name = \"h\"\n[[piece]]\nkind = \"cylinder\"\nx0 = -0.6\nx1 = 0.6\nr = 0.06875\ncolour = \"red\"\n")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml", "colour"]),
    case(3, "hull no pieces", &[Put("h.toml", "name = \"h\"\n")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml"]),
    case(8, "offsets missing csv", &[Put("o.toml", "name = \"o\"\n[[piece]]\nkind = \"offsets\"\nfile = \"o.csv\"\n")], &["buoyancy", "--hull", "o.toml", "-o", "t.json"], &["o.csv"]),
    case(8, "offsets nan", &[Put("o.toml", "name = \"o\"\n[[piece]]\nkind = \"offsets\"\nfile = \"o.csv\"\n"), Put("o.csv", "x_m,r_m\n-0.6,0\n-0.5,0.05\n0,nan\n0.5,0.05\n0.6,0\n")], &["buoyancy", "--hull", "o.toml", "-o", "t.json"], &["o.csv", "line"]),
    case(8, "offsets non-increasing", &[Put("o.toml", "name = \"o\"\n[[piece]]\nkind = \"offsets\"\nfile = \"o.csv\"\n"), Put("o.csv", "x_m,r_m\n-0.6,0\n-0.7,0.05\n0,0.06875\n0.5,0.05\n0.6,0\n")], &["buoyancy", "--hull", "o.toml", "-o", "t.json"], &["o.csv", "line"]),
    case(8, "offsets negative r", &[Put("o.toml", "name = \"o\"\n[[piece]]\nkind = \"offsets\"\nfile = \"o.csv\"\n"), Put("o.csv", "x_m,r_m\n-0.6,0\n-0.5,-0.05\n0,0.06875\n0.5,0.05\n0.6,0\n")], &["buoyancy", "--hull", "o.toml", "-o", "t.json"], &["o.csv", "line"]),
    case(8, "offsets text", &[Put("o.toml", "name = \"o\"\n[[piece]]\nkind = \"offsets\"\nfile = \"o.csv\"\n"), Put("o.csv", "x_m,r_m\n-0.6,0\n-0.5,abc\n0,0.06875\n0.5,0.05\n0.6,0\n")], &["buoyancy", "--hull", "o.toml", "-o", "t.json"], &["o.csv", "line"]),
    case(5, "offsets one column", &[Put("o.toml", "name = \"o\"\n[[piece]]\nkind = \"offsets\"\nfile = \"o.csv\"\n"), Put("o.csv", "x_m,r_m\n-0.6,0\n-0.5\n0,0.06875\n0.5,0.05\n0.6,0\n")], &["buoyancy", "--hull", "o.toml", "-o", "t.json"], &["o.csv", "line"]),
    case(8, "offsets 20000 stations", &[Put("o.toml", "name = \"o\"\n[[piece]]\nkind = \"offsets\"\nfile = \"o.csv\"\n"), Made("o.csv", dense_offsets)], &["buoyancy", "--hull", "o.toml", "-o", "t.json"], &["o.toml", "20000 offsets stations", "at most 5000"]),
    case(8, "offsets one station", &[Put("o.toml", "name = \"o\"\n[[piece]]\nkind = \"offsets\"\nfile = \"o.csv\"\n"), Put("o.csv", "x_m,r_m\n0,0.05\n")], &["buoyancy", "--hull", "o.toml", "-o", "t.json"], &["o.csv"]),
    case(5, "stl truncated", &[Cut("m.stl", 50)], &["buoyancy", "--stl", "m.stl", "-o", "t.json"], &["m.stl", "header says"]),
    case(6, "stl ascii syntax", &[Fixture("x.stl", "ascii-syntax.stl")], &["buoyancy", "--stl", "x.stl", "-o", "t.json"], &["x.stl", "line"]),
    case(6, "stl open", &[Fixture("x.stl", "open.stl")], &["buoyancy", "--stl", "x.stl", "-o", "t.json"], &["x.stl"]),
    case(6, "stl two shells coplanar", &[Fixture("x.stl", "two-shells-coplanar.stl")], &["buoyancy", "--stl", "x.stl", "-o", "t.json"], &["x.stl"]),
    case(4, "stl scaled 1e36", &[Fixture("x.stl", "scaled-1e36.stl")], &["buoyancy", "--stl", "x.stl", "-o", "t.json"], &["x.stl"]),
    case(6, "stl empty solid", &[Fixture("x.stl", "empty-solid.stl")], &["buoyancy", "--stl", "x.stl", "-o", "t.json"], &["x.stl"]),
    case(6, "stl nan vertex", &[Fixture("x.stl", "nan-vertex.stl")], &["buoyancy", "--stl", "x.stl", "-o", "t.json"], &["x.stl", "line"]),
    case(6, "stl inverted", &[Fixture("x.stl", "inverted.stl")], &["buoyancy", "--stl", "x.stl", "-o", "t.json"], &["x.stl"]),
    case(8, "scenario nan position", &[Sub("s.toml", "position_m = [0.0, 0.0, 1.0]", "position_m = [nan, 0.0, 1.0]")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "position_m"]),
    case(3, "scenario negative duration", &[Sub("s.toml", "duration_s = 2.0", "duration_s = -2.0")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "duration_s"]),
    case(3, "scenario zero step", &[Sub("s.toml", "step_s = 0.005", "step_s = 0.0")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "step_s"]),
    case(3, "scenario integrator", &[Sub("s.toml", "integrator = \"rk4\"", "integrator = \"euler\"")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "line"]),
    case(3, "scenario coefficients missing", &[Sub("s.toml", "coefficients = \"example.json\"", "coefficients = \"none.json\"")], &["simulate", "s.toml", "-o", "t.csv"], &["none.json"]),
    case(3, "scenario damping", &[Sub("s.toml", "damping = \"cfd\"", "damping = \"foo\"")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "line"]),
    case(8, "scenario unknown key", &[Append("s.toml", "colour = 1\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml"]),
    case(5, "scenario euler two", &[Sub("s.toml", "euler_deg = [0.0, 0.0, 0.0]", "euler_deg = [0.0, 0.0]")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "line"]),
    case(3, "scenario zero rate", &[Sub("s.toml", "output_rate_hz = 10.0", "output_rate_hz = 0.0")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "output_rate_hz"]),
    case(3, "scenario event nan", &[Append("s.toml", "\n[[event]]\nt_s = 1.0\naction = \"rudder\"\nvalue = nan\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "value"]),
    case(3, "scenario event action", &[Append("s.toml", "\n[[event]]\nt_s = 1.0\naction = \"jump\"\nvalue = 1\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "line"]),
    case(3, "scenario rudder 1e300", &[Append("s.toml", "\n[[event]]\nt_s = 1.0\naction = \"rudder\"\nvalue = 1e300\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "value"]),
    case(4, "scenario depth 1e6", &[Sub("s.toml", "position_m = [0.0, 0.0, 1.0]", "position_m = [0.0, 0.0, 1e6]")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "position_m"]),
    case(3, "scenario event time negative", &[Append("s.toml", "\n[[event]]\nt_s = -1.0\naction = \"rudder\"\nvalue = 5\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "t_s"]),
    case(8, "coef not json", &[Put("example.json", "not json")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "line"]),
    case(8, "coef missing key", &[Sub("example.json", "\"density_kg_m3\": 1025.0,", "")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "density_kg_m3"]),
    case(8, "coef wrong type", &[Sub("example.json", "\"rudder_deg\": 0.0,", "\"rudder_deg\": \"zero\",")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "rudder_deg", "line"]),
    case(3, "coef negative added mass", &[Sub("example.json", "1.3474349068150244", "-1.3474349068150244")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "added_mass"]),
    case(3, "coef rudder negative se", &[Sub("example.json", "\"std_error\": 6.997559467557581e-6", "\"std_error\": -6.997559467557581e-6")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "rudder", "standard error"]),
    case(8, "coef version", &[Sub("example.json", "\"version\": 4", "\"version\": 99")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "version"]),
    case(8, "coef schema", &[Sub("example.json", "\"schema\": \"hydrofit.coefficients\"", "\"schema\": \"other\"")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "schema"]),
    case(3, "coef density nan-ish", &[Sub("example.json", "\"density_kg_m3\": 1025.0", "\"density_kg_m3\": 1e300")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "density"]),
    case(8, "coef null", &[Sub("example.json", "1.3474349068150244", "null")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "line"]),
    case(5, "coef truncated", &[Keep("example.json", 5000)], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "line"]),
    case(4, "cli threads 0", &[], &["buoyancy", "--stl", "m.stl", "--threads", "0", "-o", "t.json"], &["threads"]),
    case(3, "cli cog one value", &[], &["equilibrium", "--cog", "0.1"], &["cog"]),
    case(4, "cli panels huge", &[], &["added-mass", "--panels", "1000000000", "-o", "a.json"], &["panels"]),
    case(3, "cli fit missing folder", &[], &["fit", "nofolder", "-o", "c.json"], &["nofolder"]),
    case(3, "cli simulate missing", &[], &["simulate", "none.toml", "-o", "t.csv"], &["none.toml"]),
    case(3, "cli unknown option", &[], &["fit", "b", "--colour"], &["colour"]),
    case(1, "cli synth non-empty", &[], &["synth", "b"], &["b"]),
    case(1, "cli output is dir", &[], &["ingest", "b", "-o", "b"], &["b"]),
    case(1, "cli output is input", &[], &["ingest", "b", "-o", "b/cases.csv"], &["cases.csv"]),
    case(1, "export over its input", &[], &["export", "--to", "gz", "example.json", "-o", "example.json"], &["example.json"]),
    case(3, "export rudder outside", &[], &["export", "--to", "uuv", "--rudder", "-30", "example.json", "-o", "r.urdf"], &["example.json", "rudder"]),
    case(3, "export negative added mass", &[Sub("example.json", "1.3474349068150244", "-1.3474349068150244")], &["export", "--to", "gz", "example.json", "-o", "r.sdf"], &["example.json", "added_mass"]),
    case(8, "export truncated file", &[Keep("example.json", 5000)], &["export", "--to", "uuv", "example.json", "-o", "r.urdf"], &["example.json", "line"]),
    case(3, "cli manoeuvres missing coef", &[Sub("s.toml", "coefficients = \"example.json\"", "coefficients = \"none.json\"")], &["manoeuvres", "s.toml", "-o", "man"], &["none.json"]),
    case(3, "cli mass nan", &[], &["equilibrium", "--mass", "nan"], &["finite"]),
    case(3, "cli buoyancy step 0", &[], &["buoyancy", "--hull", "h.toml", "--z-step", "0", "-o", "t.json"], &["step"]),
    case(3, "robot mass nan", &[Append("s.toml", "\n[robot]\nstructure_mass_kg = nan\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "structure_mass_kg"]),
    case(3, "robot mass negative", &[Append("s.toml", "\n[robot]\nstructure_mass_kg = -14.5\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "structure_mass_kg"]),
    case(3, "robot density huge", &[Append("s.toml", "\n[robot]\ndensity_kg_m3 = 1e300\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "density"]),
    case(3, "thrust event 1e300", &[Append("s.toml", "\n[[event]]\nt_s = 1.0\naction = \"thrust\"\nvalue = 1e300\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "thrust within"]),
    case(3, "initial thrust nan", &[Sub("s.toml", "euler_deg = [0.0, 0.0, 0.0]", "euler_deg = [0.0, 0.0, 0.0]\nthrust_n = nan")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "thrust"]),
    case(3, "initial velocity huge", &[Sub("s.toml", "euler_deg = [0.0, 0.0, 0.0]", "euler_deg = [0.0, 0.0, 0.0]\nvelocity = [1e9, 0, 0, 0, 0, 0]")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "velocity"]),
    case(3, "initial battery 2", &[Sub("s.toml", "euler_deg = [0.0, 0.0, 0.0]", "euler_deg = [0.0, 0.0, 0.0]\nbattery = 2.0")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "battery"]),
    case(3, "moment centre text", &[Sub("b/batch.toml", "centre_m = [0.0, 0.0, 0.0]", "centre_m = [0.0, 0.0, \"a\"]")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "line"]),
    case(3, "moment centre nan", &[Sub("b/batch.toml", "centre_m = [0.0, 0.0, 0.0]", "centre_m = [nan, 0.0, 0.0]")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "centre_m"]),
    case(3, "origin huge", &[Sub("b/batch.toml", "cfd_origin_m = [0.6, 0.0, 0.0]", "cfd_origin_m = [1e300, 0.0, 0.0]")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "cfd_origin_m"]),
    case(4, "max_step tiny dp45", &[Sub("s.toml", "integrator = \"rk4\"", "integrator = \"dp45\"\nmax_step_s = 1e-9")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "max_step_s"]),
    case(3, "robot rudder limit 1e300", &[Append("s.toml", "\n[robot]\nrudder_limit_deg = 1e300\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "rudder_limit_deg"]),
    case(3, "ballast capacity negative", &[Append("s.toml", "\n[robot]\nballast_capacity_l = -1\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "ballast"]),
    // An input that is not a regular file: refused by what it is, at once, never read or
    // waited on (a FIFO with no writer would block its reader forever).
    case(4, "cases.csv a FIFO", &[Fifo("b/cases.csv")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "a FIFO, expected a regular file"]),
    case(4, "batch.toml a FIFO", &[Fifo("b/batch.toml")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "a FIFO, expected a regular file"]),
    case(4, "run file a FIFO", &[Fifo("b/runs/r0_xpos_0.3-rfile.out")], &["ingest", "b", "-o", "s.csv"], &["r0_xpos_0.3-rfile.out"]),
    case(4, "scenario a FIFO", &[Fifo("s.toml")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "a FIFO, expected a regular file"]),
    case(4, "scenario's coefficient file a FIFO", &[Fifo("example.json")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "a FIFO, expected a regular file"]),
    case(4, "hull a FIFO", &[Fifo("h.toml")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml", "a FIFO, expected a regular file"]),
    case(4, "mesh a FIFO", &[Fifo("m.stl")], &["mesh-check", "m.stl"], &["m.stl", "a FIFO, expected a regular file"]),
    case(4, "CAD table a FIFO", &[Fifo("c.csv")], &["crosscheck", "--cad", "c.csv", "-o", "x.csv"], &["c.csv", "a FIFO, expected a regular file"]),
    case(4, "diff of a FIFO", &[Fifo("f.json")], &["diff", "example.json", "f.json"], &["f.json", "a FIFO, expected a regular file"]),
    case(4, "export of a FIFO", &[Fifo("f.json")], &["export", "--to", "gz", "f.json", "-o", "g.sdf"], &["f.json", "a FIFO, expected a regular file"]),
    case(4, "validate a FIFO", &[Fifo("f.json")], &["validate", "--coefficients", "f.json", "-o", "v"], &["f.json", "a FIFO, expected a regular file"]),
    case(4, "refit onto a FIFO", &[Fifo("f.json")], &["refit", "b", "--previous", "f.json", "-o", "r.json"], &["f.json", "a FIFO, expected a regular file"]),
    case(4, "offsets table a FIFO", &[Put("o.toml", "name = \"o\"\n[[piece]]\nkind = \"offsets\"\nfile = \"o.csv\"\n"), Fifo("o.csv")], &["buoyancy", "--hull", "o.toml", "-o", "t.json"], &["o.csv", "a FIFO, expected a regular file"]),
    case(5, "cases.csv a folder", &[Folder("b/cases.csv")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "a folder, expected a regular file"]),
    case(5, "batch.toml a folder", &[Folder("b/batch.toml")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "a folder, expected a regular file"]),
    case(5, "batch.toml a dangling link", &[Dangling("b/batch.toml")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "a symbolic link to nothing"]),
    case(5, "scenario a dangling link", &[Dangling("s.toml")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "a symbolic link to nothing"]),
    case(5, "hull a folder", &[Folder("h.toml")], &["buoyancy", "--hull", "h.toml", "-o", "t.json"], &["h.toml", "a folder, expected a regular file"]),
    case(5, "cache folder a file", &[], &["--cache-dir", "example.json", "ingest", "b", "-o", "s.csv"], &["example.json", "--cache-dir", "expected a folder"]),
    case(5, "cache folder /dev/null", &[], &["--cache-dir", "/dev/null", "ingest", "b", "-o", "s.csv"], &["/dev/null", "--cache-dir"]),
    case(5, "cache folder a FIFO", &[Fifo("cf")], &["--cache-dir", "cf", "ingest", "b", "-o", "s.csv"], &["cf", "--cache-dir"]),
    // Two outputs of one command at one path: refused, and nothing put in place.
    case(1, "simulate's plot is its trajectory", &[], &["simulate", "s.toml", "-o", "t.png"], &["t.png", "two outputs of this command"]),
    case(1, "crosscheck's plot is its table", &[], &["crosscheck", "--cad", "c.csv", "-o", "cc.png"], &["cc.png", "two outputs of this command"]),
    case(1, "buoyancy's mesh is its table", &[], &["buoyancy", "-o", "k.json", "--write-stl", "k.json"], &["k.json", "two outputs of this command"]),
    case(1, "buoyancy's mesh is its CSV", &[], &["buoyancy", "-o", "k.json", "--write-stl", "k.csv"], &["k.csv", "two outputs of this command"]),
    case(5, "cache folder a dangling link", &[Dangling("cf")], &["--cache-dir", "cf", "ingest", "b", "-o", "s.csv"], &["cf", "symbolic link to nothing"]),
    // Second pass (every setting that scales work has a domain and a cap wherever it is
    // read; ranges; messages that name the key; coefficient files checked on every read).
    case(4, "scenario panels 100000", &[Append("s.toml", PANELS_100000)], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "added_mass.panels", "line"]),
    case(4, "scenario panels 12000 manoeuvres", &[Append("s.toml", "\n[added_mass]\npanels = 12000\n")], &["manoeuvres", "s.toml", "-o", "man"], &["s.toml", "added_mass.panels", "line"]),
    case(3, "scenario panels 8", &[Append("s.toml", "\n[added_mass]\npanels = 8\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "added_mass.panels"]),
    case(3, "heading event 1e300", &[Append("s.toml", "\n[[event]]\nt_s = 1.0\naction = \"heading\"\nvalue = 1e300\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "heading within"]),
    case(3, "heading event -1e9", &[Append("s.toml", "\n[[event]]\nt_s = 1.0\naction = \"heading\"\nvalue = -1e9\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "heading within"]),
    case(3, "depth event 1e6", &[Append("s.toml", "\n[[event]]\nt_s = 1.0\naction = \"depth\"\nvalue = 1e6\n")], &["simulate", "s.toml", "-o", "t.csv"], &["s.toml", "depth value from 0 to"]),
    case(4, "validate draws 1e9", &[], &["validate", "--draws", "1000000000", "-o", "v"], &["--draws", "from 2 to 5000"]),
    case(4, "validate max draws 1e12", &[], &["validate", "--max-draws", "1000000000000", "-o", "v"], &["--max-draws", "from 2 to 5000"]),
    case(3, "validate draws 0", &[], &["validate", "--draws", "0", "-o", "v"], &["--draws", "from 2 to 5000"]),
    case(3, "validate max draws below draws", &[], &["validate", "--draws", "300", "--max-draws", "200", "-o", "v"], &["--max-draws", "below --draws"]),
    case(3, "validate threads 0", &[], &["validate", "--threads", "0", "-o", "v"], &["--threads", "from 1 to 1024"]),
    case(4, "export speed 1e-300", &[], &["export", "--to", "stonefish", "example.json", "--speed", "1e-300", "-o", "s.xml"], &["--speed", "0.01 to 50 m/s"]),
    case(3, "export speed 100", &[], &["export", "--to", "stonefish", "example.json", "--speed", "100", "-o", "s.xml"], &["--speed", "0.01 to 50 m/s"]),
    case(3, "equilibrium cog z 1e300", &[], &["equilibrium", "--cog-z", "1e300"], &["--cog-z", "within 500 m"]),
    case(3, "equilibrium cog x 1e6", &[], &["equilibrium", "--cog-x", "1e6"], &["--cog-x", "within 500 m"]),
    case(3, "synth noise scale 1e300", &[], &["synth", "syn", "--noise-scale", "1e300"], &["--noise-scale", "0 to 1000"]),
    case(3, "synth noise scale negative", &[], &["synth", "syn", "--noise-scale=-1"], &["--noise-scale"]),
    case(3, "force report centre 1e300", &[Sub("b/runs/r-7.5_zneg_0.6.frp", "Moment Center (-0.6 0 0)", "Moment Center (1e300 0 0)")], &["ingest", "b", "-o", "s.csv"], &["r-7.5_zneg_0.6.frp", "Moment Center", "within 500 m", "line"]),
    case(3, "force report centre in mm", &[Sub("b/runs/r-7.5_zneg_0.6.frp", "Moment Center (-0.6 0 0)", "Moment Center (-600 0 0)")], &["ingest", "b", "-o", "s.csv"], &["r-7.5_zneg_0.6.frp", "millimetres", "line"]),
    case(5, "force report without centre, batch.toml none", &[All("b/runs/r-7.5_zneg_0.6.frp", "Moments - Moment Center (-0.6 0 0)", "Moments"), Sub("b/batch.toml", "centre_m = [0.0, 0.0, 0.0]", "")], &["ingest", "b", "-o", "s.csv"], &["r-7.5_zneg_0.6.frp", "no 'Moment Center", "centre_m"]),
    case(8, "force report without moments", &[Put("b/runs/r-7.5_zneg_0.6.frp", FORCES_ONLY)], &["ingest", "b", "-o", "s.csv"], &["r-7.5_zneg_0.6.frp", "no value for mx", "Moments - Moment Center"]),
    case(3, "batch centre 600 m", &[Sub("b/batch.toml", "centre_m = [0.0, 0.0, 0.0]", "centre_m = [600.0, 0.0, 0.0]")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "centre_m", "within 500 m", "line"]),
    case(4, "fit min_points 1e6", &[Append("b/batch.toml", "[fit]\nmin_points = 1000000\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "fit.min_points", "1000000", "line"]),
    case(3, "fit min_points 2", &[Append("b/batch.toml", "[fit]\nmin_points = 2\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "fit.min_points", "line"]),
    case(3, "fit zero on the diagonal", &[Append("b/batch.toml", "[fit]\nzero = [\"X:u\"]\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "fit.zero", "diagonal damping", "line"]),
    case(8, "fit outlier_alpha 2", &[Append("b/batch.toml", "[fit]\noutlier_alpha = 2.0\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "fit.outlier_alpha", "found 2", "line"]),
    case(8, "fit noise_alpha 0", &[Append("b/batch.toml", "[fit]\nnoise_alpha = 0.0\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "fit.noise_alpha", "line"]),
    case(8, "fit consistency_alpha 1", &[Append("b/batch.toml", "[fit]\nconsistency_alpha = 1.0\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "fit.consistency_alpha", "line"]),
    case(8, "fit outlier_min_deviation -1", &[Append("b/batch.toml", "[fit]\noutlier_min_deviation = -1.0\n")], &["fit", "b", "-o", "c.json"], &["batch.toml", "fit.outlier_min_deviation", "line"]),
    case(8, "manifest column twice", &[Sub("b/cases.csv", "file,rudder_deg,axis,direction,speed_mps", "file,rudder_deg,axis,direction,speed_mps,drift_deg,drift_deg")], &["ingest", "b", "-o", "s.csv"], &["cases.csv", "'drift_deg' appears twice", "line"]),
    case(3, "coef negative std_error", &[Sub("example.json", "0.004412303424138858", "-0.004412303424138858")], &["simulate", "s.toml", "-o", "t.csv"], &["example.json", "std_error", "at least 0", "line"]),
    case(3, "coef 1e300 coefficient diff", &[Sub("example.json", "-1.4935562356276506", "1e300")], &["diff", "example.json", "example.json"], &["example.json", "linear[0]", "within 1e20", "line"]),
    case(3, "coef flipped quadratic export", &[Sub("example.json", "-11.256643547157708", "11.256643547157708")], &["export", "--to", "uuv", "example.json", "-o", "u.urdf"], &["example.json", "opposes the motion", "line"]),
    case(3, "coef flipped quadratic manoeuvres", &[Sub("example.json", "-11.256643547157708", "11.256643547157708")], &["manoeuvres", "s.toml", "-o", "man"], &["example.json", "opposes the motion"]),
    case(3, "rudder candidate stop zero", &[Put("cand.toml", "[[candidate]]\nchord_m = 0.07\nspan_m = 0.04\nstop_deg = 0\n")], &["rudder", "study", "--scenario", "s.toml", "--candidates", "cand.toml", "--draws", "2", "-o", "rs"], &["cand.toml", "stop_deg", "line"]),
    case(8, "rudder candidate unknown key", &[Put("cand.toml", "[[candidate]]\nchord_m = 0.07\nspan_m = 0.04\ncolour = 1\n")], &["rudder", "study", "--scenario", "s.toml", "--candidates", "cand.toml", "--draws", "2", "-o", "rs"], &["cand.toml", "colour", "line"]),
    case(3, "rudder candidates empty", &[Put("cand.toml", "")], &["rudder", "study", "--scenario", "s.toml", "--candidates", "cand.toml", "--draws", "2", "-o", "rs"], &["cand.toml", "[[candidate]]"]),
    case(3, "rudder criteria probability 2", &[Put("cand.toml", "[criteria]\nrequired_probability = 2\n[[candidate]]\nchord_m = 0.07\nspan_m = 0.04\n")], &["rudder", "study", "--scenario", "s.toml", "--candidates", "cand.toml", "--draws", "2", "-o", "rs"], &["cand.toml", "required_probability", "line"]),
    case(3, "rudder criteria heel nan", &[Put("cand.toml", "[criteria]\nmax_heel_deg = nan\n[[candidate]]\nchord_m = 0.07\nspan_m = 0.04\n")], &["rudder", "study", "--scenario", "s.toml", "--candidates", "cand.toml", "--draws", "2", "-o", "rs"], &["cand.toml", "max_heel_deg", "line"]),
    case(3, "rudder candidates missing", &[], &["rudder", "study", "--scenario", "s.toml", "--candidates", "none.toml", "--draws", "2", "-o", "rs"], &["none.toml"]),
    case(3, "rudder file without a rudder model", &[Json("example.json", strip_rudder)], &["rudder", "study", "--scenario", "s.toml", "--area", "0.0028", "--draws", "2", "-o", "rs"], &["example.json", "rudder model"]),
    case(3, "rudder scenario analytic damping", &[Sub("s.toml", "damping = \"cfd\"", "damping = \"analytic\"")], &["rudder", "study", "--scenario", "s.toml", "--draws", "2", "-o", "rs"], &["s.toml", "cfd"]),
    case(3, "rudder grid stop zero", &[], &["rudder", "study", "--scenario", "s.toml", "--stop-deg", "0", "--draws", "2", "-o", "rs"], &["stop_deg"]),
    case(3, "rudder grid area text", &[], &["rudder", "study", "--scenario", "s.toml", "--area", "big", "--draws", "2", "-o", "rs"], &["--area"]),
    case(3, "rudder draws one", &[], &["rudder", "study", "--scenario", "s.toml", "--draws", "1", "-o", "rs"], &["--draws"]),
    case(3, "coef duplicated set", &[Json("example.json", duplicate_set)], &["export", "--to", "gz", "example.json", "-o", "g.sdf"], &["example.json", "a second", "line"]),
    case(3, "coef duplicated point", &[Json("example.json", duplicate_point)], &["refit", "b", "--previous", "example.json", "-o", "r.json"], &["example.json", "counted twice", "line"]),
    case(3, "coef point of the wrong sign", &[Json("example.json", |v| v["sets"][0]["points"][0]["nu"] = (-0.3).into())], &["refit", "b", "--previous", "example.json", "-o", "r.json"], &["example.json", "points[0].nu", "line"]),
    case(3, "coef point tau 1e300", &[Json("example.json", |v| v["sets"][0]["points"][1]["tau"][0] = 1e300.into())], &["refit", "b", "--previous", "example.json", "--refit-all", "-o", "r.json"], &["example.json", "points[1].tau[0]", "line"]),
    case(3, "coef point negative uncertainty", &[Json("example.json", |v| v["sets"][0]["points"][0]["uncertainty"][2] = (-1e-5).into())], &["validate", "--coefficients", "example.json", "-o", "v"], &["example.json", "uncertainty[2]", "line"]),
    case(3, "coef point nu 1e6", &[Json("example.json", |v| v["sets"][0]["points"][0]["nu"] = 1e6.into())], &["diff", "example.json", "example.json"], &["example.json", "within 50 m/s", "line"]),
    case(3, "coef std_error 1e300", &[Json("example.json", |v| v["sets"][0]["stats"][0]["std_error"][1] = 1e300.into())], &["diff", "example.json", "example.json"], &["example.json", "std_error[1]", "line"]),
    case(8, "manoeuvres output folder a file", &[Put("man", "a file")], &["manoeuvres", "s.toml", "-o", "man"], &["man", "not a folder"]),
    case(8, "diff plots folder a file", &[Put("pf", "a file")], &["diff", "example.json", "example.json", "--plots", "pf"], &["pf", "not a folder"]),
    case(8, "buoyancy plots folder under a file", &[Put("pf", "a file")], &["buoyancy", "--hull", "h.toml", "-o", "t.json", "--plots", "pf/sub"], &["pf", "not a folder"]),
    case(1, "buoyancy's CSV is its offsets table, refused before any work", &[Put("m2.toml", "name = \"m2\"\n[[piece]]\nkind = \"offsets\"\nfile = \"m2.csv\"\n"), Put("m2.csv", "x_m,r_m\n-0.6,0.06875\n0.6,0.06875\n")], &["buoyancy", "--hull", "m2.toml", "-o", "m2.json"], &["m2.csv", "overwrite an input"]),
    case(5, "refit onto a file whose sets record no points", &[Json("example.json", strip_points)], &["refit", "b", "--previous", "example.json", "-o", "r.json"], &["example.json", "record no points"]),
    case(1, "buoyancy --stl outputs collide", &[], &["buoyancy", "--stl", "m.stl", "-o", "k.csv"], &["k.csv", "two outputs of this command"]),
    case(8, "openfoam row short mid-file", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_ORG), Sub("b/runs/of.dat", "0.2\t((1 2 3) (0.1 0.2 0.3))", "0.2\t((1 2 3))")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "expected 13 numbers", "line"]),
    case(5, "openfoam groups of unequal parts", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_ORG), Sub("b/runs/of.dat", "forces(pressure viscous)", "forces(pressure viscous porous)")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "same parts", "line"]),
    case(5, "openfoam a third vector in a row", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_ORG), Sub("b/runs/of.dat", "0.1\t((1 2 3) (0.1 0.2 0.3))", "0.1\t((1 2 3) (0.1 0.2 0.3) (0 0 0))")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "found 16", "line"]),
    case(3, "openfoam nan mid-file", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_ORG), Sub("b/runs/of.dat", "0.2\t((1 2 3)", "0.2\t((nan 2 3)")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "nan", "line"]),
    case(8, "openfoam no time header", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_ORG), Sub("b/runs/of.dat", "# Time        forces(pressure viscous)\tmoments(pressure viscous)\n", "")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "'# Time ...' header line"]),
    case(8, "openfoam no data rows", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", "# Forces\n# CofR : (0 0 0)\n# Time forces(pressure viscous) moment(pressure viscous)\n")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "no data rows"]),
    case(5, "openfoam unknown layout", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", "# Probe 0 (0.1 0 0)\n# Time p\n0.1 1.0\n")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "# Time p", "no known layout", "line"]),
    case(5, "esi vectors out of order", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_ESI), Sub("b/runs/of.dat", "total_x total_y total_z", "total_x total_z total_y")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "expected vectors 'total_x total_y total_z'", "line"]),
    case(5, "esi without its title", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_ESI), Sub("b/runs/of.dat", "# Force\n", "")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "'# Force' or '# Moment'", "line"]),
    case(3, "openfoam CofR two numbers", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_ORG), Sub("b/runs/of.dat", "(0 0 0)", "(0 0)")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "centre of rotation", "line"]),
    case(3, "openfoam CofR in millimetres", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_ORG), Sub("b/runs/of.dat", "(0 0 0)", "(600 0 0)")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "CofR", "millimetres"]),
    case(5, "coefficients without magUInf", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_COEF), Sub("b/runs/of.dat", "# magUInf     : 1.5\n", "")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "magUInf", "mag_u_inf_mps"]),
    case(5, "coefficients without Aref", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_COEF), Sub("b/runs/of.dat", "# Aref        : 0.0148\n", "")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "Aref", "a_ref_m2"]),
    case(5, "coefficients without dragDir", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_COEF), Sub("b/runs/of.dat", "# dragDir     : (1 0 0)\n", "")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "dragDir"]),
    case(3, "coefficients magUInf 0", &[Append("b/cases.csv", ROW), Put("b/runs/of.dat", OF_COEF), Sub("b/runs/of.dat", "magUInf     : 1.5", "magUInf     : 0")], &["ingest", "b", "-o", "s.csv"], &["of.dat", "magUInf", "positive"]),
    case(3, "openfoam reference area negative in batch.toml", &[Append("b/batch.toml", "\n[openfoam]\na_ref_m2 = -1.0\n")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "openfoam.a_ref_m2", "positive"]),
    case(5, "openfoam object a path", &[Append("b/batch.toml", "\n[openfoam]\nobject = \"../forces\"\n")], &["ingest", "b", "-o", "s.csv"], &["batch.toml", "openfoam.object", "no path"]),
    case(5, "openfoam case with two force objects", &[Append("b/cases.csv", ROW_CASE), Put("b/runs/ofcase/postProcessing/forces_hull/0/forces.dat", OF_ORG), Put("b/runs/ofcase/postProcessing/forces_fin/0/forces.dat", OF_ORG)], &["ingest", "b", "-o", "s.csv"], &["ofcase", "'forces_fin', 'forces_hull'", "[openfoam] object"]),
    case(5, "openfoam object not in the case", &[Append("b/batch.toml", "\n[openfoam]\nobject = \"forces_keel\"\n"), Append("b/cases.csv", ROW_CASE), Put("b/runs/ofcase/postProcessing/forces_hull/0/forces.dat", OF_ORG)], &["ingest", "b", "-o", "s.csv"], &["ofcase", "forces_keel", "'forces_hull'"]),
    case(5, "openfoam restart about another centre", &[Append("b/cases.csv", ROW_CASE), Put("b/runs/ofcase/postProcessing/forces/0/forces.dat", OF_ORG), Put("b/runs/ofcase/postProcessing/forces/0.2/forces.dat", "# Forces\n# CofR : (0.5 0 0)\n# Time forces(pressure viscous) moment(pressure viscous)\n0.2 ((1 2 3) (0 0 0)) ((4 5 6) (0 0 0))\n")], &["ingest", "b", "-o", "s.csv"], &["0.2/forces.dat", "CofR", "not the same history"]),
    case(5, "openfoam restart with other columns", &[Append("b/cases.csv", ROW_CASE), Put("b/runs/ofcase/postProcessing/forces/0/forces.dat", OF_ORG), Put("b/runs/ofcase/postProcessing/forces/0.2/forces.dat", "# Forces\n# CofR : (0 0 0)\n# Time forces(pressure viscous porous) moment(pressure viscous porous)\n0.2 ((1 2 3) (0 0 0) (0 0 0)) ((4 5 6) (0 0 0) (0 0 0))\n")], &["ingest", "b", "-o", "s.csv"], &["0.2/forces.dat", "columns differ", "line"]),
    case(8, "openfoam case with no force output", &[Append("b/cases.csv", ROW_CASE), Put("b/runs/ofcase/postProcessing/yPlus/0/yPlus.dat", "# y+ ()\n# Time patch min max average\n")], &["ingest", "b", "-o", "s.csv"], &["ofcase", "no OpenFOAM force output"]),
    case(4, "openfoam force file a FIFO", &[Append("b/cases.csv", ROW_CASE), Put("b/runs/ofcase/postProcessing/forces/0/x", ""), Fifo("b/runs/ofcase/postProcessing/forces/0/forces.dat")], &["ingest", "b", "-o", "s.csv"], &["ofcase", "no OpenFOAM force output"]),
    case(5, "two OpenFOAM layouts in one case", &[Append("b/cases.csv", ROW_CASE), Put("b/runs/ofcase/postProcessing/forces/0/forces.dat", OF_ORG), Put("b/runs/ofcase/postProcessing/forces/0/force.dat", OF_ESI)], &["ingest", "b", "-o", "s.csv"], &["ofcase", "both the OpenFOAM.org forces.dat layout and ESI"]),
    case(5, "star unit not a force unit", &[Append("b/cases.csv", ROW_STAR), Put("b/runs/star.csv", STAR), Sub("b/runs/star.csv", "Force (N)", "Force (psi)")], &["ingest", "b", "-o", "s.csv"], &["star.csv", "unit 'psi'", "line"]),
    case(8, "star row short mid-file", &[Append("b/cases.csv", ROW_STAR), Put("b/runs/star.csv", STAR), Sub("b/runs/star.csv", "2,1,2,3,4,5,6", "2,1,2,3")], &["ingest", "b", "-o", "s.csv"], &["star.csv", "expected 7 fields", "line"]),
    case(5, "star iteration going back", &[Append("b/cases.csv", ROW_STAR), Put("b/runs/star.csv", STAR), Sub("b/runs/star.csv", "3,1,2,3,4,5,6", "1,1,2,3,4,5,6")], &["ingest", "b", "-o", "s.csv"], &["star.csv", "does not follow", "line"]),
    case(3, "star time in milliseconds", &[Append("b/cases.csv", ROW_STAR), Put("b/runs/star.csv", STAR), Sub("b/runs/star.csv", "\"Iteration\"", "\"Physical Time: Physical Time (ms)\"")], &["ingest", "b", "-o", "s.csv"], &["star.csv", "expected s", "line"]),
    case(8, "star summary value not a number", &[Append("b/cases.csv", ROW_STAR), Put("b/runs/star.csv", STAR_SUM), Sub("b/runs/star.csv", "Fy, 2.0", "Fy, two")], &["ingest", "b", "-o", "s.csv"], &["star.csv", "two", "line"]),
    case(5, "star summary unit not a force unit", &[Append("b/cases.csv", ROW_STAR), Put("b/runs/star.csv", STAR_SUM), Sub("b/runs/star.csv", "Fx, 1.0, N,", "Fx, 1.0, Pa,")], &["ingest", "b", "-o", "s.csv"], &["star.csv", "unit 'Pa'", "line"]),
    case(8, "star summary with no reports", &[Append("b/cases.csv", ROW_STAR), Put("b/runs/star.csv", "Report Name, Value, Unit, \n")], &["ingest", "b", "-o", "s.csv"], &["star.csv", "no report rows"]),
];

const PANELS_100000: &str = "\n[added_mass]\npanels = 100000\n";

/// A force report of one Forces block and no Moments block.
const FORCES_ONLY: &str = "Forces\n                          Forces [N]\nZone                      Pressure                                      Viscous                                       Total\nhull                      (-0.060102098 0.00043285557 -22.655797)       (-0.010606253 7.6384557e-05 -0.00014545214)   (-0.070708351 0.00050923994 -22.655942)\n------------------------- --------------------------------------------- --------------------------------------------- ---------------------------------------------\nNet                       (-0.060102098 0.00043285557 -22.655797)       (-0.010606253 7.6384557e-05 -0.00014545214)   (-0.070708351 0.00050923994 -22.655942)\n";

/// The first set written again after itself.
fn duplicate_set(v: &mut serde_json::Value) {
    let first = v["sets"][0].clone();
    v["sets"].as_array_mut().unwrap().insert(1, first);
}

/// Every set's points removed, as files before version 2 were written.
fn strip_rudder(v: &mut serde_json::Value) {
    v.as_object_mut().unwrap().remove("rudder");
}

fn strip_points(v: &mut serde_json::Value) {
    for s in v["sets"].as_array_mut().unwrap() {
        s.as_object_mut().unwrap().remove("points");
    }
}

/// The first set's first point written twice.
fn duplicate_point(v: &mut serde_json::Value) {
    let p = v["sets"][0]["points"][0].clone();
    v["sets"][0]["points"].as_array_mut().unwrap().push(p);
}

/// The folder every case starts from: the one of `outputs.rs` (the example's rudder 0 surge
/// runs in `b/`, a scenario and its coefficient file, a hull, an STL mesh, a CAD table), with
/// a force report and an XY file among the batch's runs.
fn inputs() -> tempfile::TempDir {
    let dir = crate::outputs::inputs();
    let b = dir.path().join("b");
    let mut cases = std::fs::read_to_string(b.join("cases.csv")).unwrap();
    for (file, row) in [
        ("runs/r-7.5_zneg_0.6.frp", "-7.5,z,-,0.6"),
        ("runs/r-5_zpos_0.3.xy", "-5,z,+,0.3"),
    ] {
        let from = crate::root().join("cfd_results/example").join(file);
        std::fs::copy(from, b.join(file)).unwrap();
        cases.push_str(&format!("{file},{row}\n"));
    }
    std::fs::write(b.join("cases.csv"), cases).unwrap();
    dir
}

fn apply(dir: &Path, e: &Edit) {
    let path = |p: &str| dir.join(p);
    match *e {
        Sub(p, from, to) => {
            let text = std::fs::read_to_string(path(p)).unwrap();
            let new = text.replacen(from, to, 1);
            assert_ne!(new, text, "the edit of {p} did not apply: '{from}'");
            std::fs::write(path(p), new).unwrap();
        }
        Append(p, t) => {
            let text = std::fs::read_to_string(path(p)).unwrap();
            std::fs::write(path(p), format!("{text}{t}")).unwrap();
        }
        Put(p, t) => {
            crate::write(dir, p, t);
        }
        Bytes(p, b) => std::fs::write(path(p), b).unwrap(),
        Fixture(p, name) => {
            let from = crate::root().join("tests/fixtures/bad-input").join(name);
            std::fs::copy(from, path(p)).unwrap();
        }
        Remove(p) => std::fs::remove_file(path(p)).unwrap(),
        Cut(p, n) => {
            let b = std::fs::read(path(p)).unwrap();
            std::fs::write(path(p), &b[..b.len() - n]).unwrap();
        }
        Keep(p, n) => {
            let b = std::fs::read(path(p)).unwrap();
            std::fs::write(path(p), &b[..n]).unwrap();
        }
        Fifo(p) => {
            let _ = std::fs::remove_file(path(p));
            let ok = std::process::Command::new("mkfifo")
                .arg(path(p))
                .status()
                .unwrap();
            assert!(ok.success(), "mkfifo {p}");
        }
        Folder(p) => {
            let _ = std::fs::remove_file(path(p));
            std::fs::create_dir_all(path(p)).unwrap();
        }
        Dangling(p) => {
            let _ = std::fs::remove_file(path(p));
            std::os::unix::fs::symlink(dir.join("nothing-here"), path(p)).unwrap();
        }
        All(p, from, to) => {
            let text = std::fs::read_to_string(path(p)).unwrap();
            let new = text.replace(from, to);
            assert_ne!(new, text, "the edit of {p} did not apply: '{from}'");
            std::fs::write(path(p), new).unwrap();
        }
        Made(p, make) => {
            crate::write(dir, p, &make());
        }
        Json(p, edit) => {
            let mut v: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(path(p)).unwrap()).unwrap();
            edit(&mut v);
            std::fs::write(path(p), serde_json::to_string_pretty(&v).unwrap()).unwrap();
        }
    }
}

/// Run `hydrofit args` in `dir`, killed after 30 s (an input that blocks, a FIFO read with
/// no writer, must not hang the suite): exit code (`None` when killed) and stderr.
fn run_bounded(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    use std::io::Read;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_hydrofit"))
        .current_dir(dir)
        .args(args)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    let code = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st.code();
        }
        if start.elapsed() > std::time::Duration::from_secs(30) {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_string(&mut err);
    }
    (code, err)
}

/// Whether `err` names a line: `file:N:` or `line N`.
fn names_a_line(err: &str) -> bool {
    let b = err.as_bytes();
    (1..b.len()).any(|i| b[i - 1] == b':' && b[i].is_ascii_digit()) || err.contains("line ")
}

#[test]
fn every_bad_input_exits_2_names_the_place_and_leaves_the_folder_as_it_was() {
    assert!(CASES.len() >= 100, "{} cases", CASES.len());
    for class in [1, 3, 4, 5, 6, 8] {
        assert!(CASES.iter().any(|c| c.class == class), "class {class}");
    }
    let template = inputs();
    let mut failures = Vec::new();
    for c in CASES {
        let dir = tempfile::tempdir().unwrap();
        for rel in snapshot(template.path()).keys() {
            let to = dir.path().join(rel);
            std::fs::create_dir_all(to.parent().unwrap()).unwrap();
            std::fs::copy(template.path().join(rel), to).unwrap();
        }
        for e in c.edits {
            apply(dir.path(), e);
        }
        let before = snapshot(dir.path());
        let (code, err) = run_bounded(dir.path(), c.args);
        let named = c.expected.iter().all(|x| match *x {
            "line" => names_a_line(&err),
            x => err.contains(x),
        });
        let same = before == snapshot(dir.path());
        if code != Some(2) || !named || !same {
            failures.push(format!(
                "class {} '{}' ({:?}): exit {:?} (None: killed after 30 s), folder {}, error: {}",
                c.class,
                c.label,
                c.args,
                code,
                if same { "unchanged" } else { "CHANGED" },
                err.trim()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
