//! What the XML writers share: numbers written so that they read back exactly, element
//! text escaped, and the change of axes from SNAME/Fossen (x forward, y starboard, z down)
//! to the ROS and Gazebo body axes (REP-103: x forward, y port, z up).

/// A number as the shortest text that reads back to the same `f64`.
pub fn num(v: f64) -> String {
    if v == 0.0 {
        "0".to_string()
    } else {
        format!("{v}")
    }
}

/// Numbers separated by single spaces.
pub fn nums(v: impl IntoIterator<Item = f64>) -> String {
    v.into_iter().map(num).collect::<Vec<_>>().join(" ")
}

/// Text for an XML comment: no `--` inside.
pub fn comment(text: &str) -> String {
    text.replace("--", "- -")
}

/// The sign each body axis takes from SNAME/Fossen (FRD) to REP-103 (FLU), for `[u v w p q
/// r]` and `[X Y Z K M N]` alike: a rotation by pi about x.
pub const FRD_TO_FLU: [f64; 6] = [1.0, -1.0, -1.0, 1.0, -1.0, -1.0];

/// A 3-vector from FRD to FLU.
pub fn flu3(v: [f64; 3]) -> [f64; 3] {
    [v[0], -v[1], -v[2]]
}

/// The XML declaration and the comments every export starts with: what it is, from which
/// file, at which rudder angle, and one comment per approximation.
pub fn header(target: &str, source: &str, rudder_deg: f64, notes: &[String]) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n");
    s.push_str(&format!(
        "<!-- hydrofit export to {target} from {} at rudder {} deg -->\n",
        comment(source),
        num(rudder_deg)
    ));
    for n in notes {
        s.push_str(&format!("<!-- {} -->\n", comment(n)));
    }
    s
}
