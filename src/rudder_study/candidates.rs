//! The rudders a study flies and what they must achieve: a candidates file (TOML) or a grid
//! from the command line, and the criteria with their cited defaults.
//!
//! ```toml
//! [criteria]                  # optional; these are the defaults (IMO MSC.137(76))
//! tactical_diameter_l = 5.0   # turning circle at the stop angle, hull lengths
//! advance_l = 4.5
//! initial_turning_l = 2.5     # 10 degrees of heading with 10 degrees of rudder
//! # first_overshoot_deg, second_overshoot_deg: absent = IMO's rule in L/V (10/10 zig-zag)
//! straight_line_stable = true
//! # min_straight_speed_mps = 0.9   # at the scenario's thrust, rudder 0
//! max_heel_deg = 10.0         # in the turning circle (IS Code 2008, Part A 3.1)
//! required_probability = 0.9  # of meeting every criterion, over the Monte Carlo draws
//!
//! [[candidate]]
//! name = "twice the area, aft"
//! chord_m = 0.1
//! span_m = 0.056
//! # aspect_ratio = 1.1          # effective; absent = span / chord
//! # position_m = [-0.6, 0.0, 0.09], stop_deg, rate_deg_s, stall_deg: absent = the present
//! # rudder's (the position: its x and y, and z moved so that the root stays where the
//! # present root is)
//! ```
//!
//! A limit of `inf` switches that criterion off.

use crate::error::{Error, Result};
use hydrosim::rudder::RudderDesign;
use serde::Deserialize;
use std::path::Path;

/// What a rudder must achieve, in the units of each key.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Criteria {
    /// Tactical diameter of the turning circle at the stop angle, hull lengths (IMO
    /// MSC.137(76) 5.3.1: 5 L).
    pub tactical_diameter_l: f64,
    /// Its advance, hull lengths (IMO: 4.5 L).
    pub advance_l: f64,
    /// Distance run before 10 degrees of heading change with 10 degrees of rudder, hull
    /// lengths (IMO 5.3.2: 2.5 L).
    pub initial_turning_l: f64,
    /// First overshoot of the 10/10 zig-zag, degrees (absent: IMO 5.3.3.1, 10 degrees when
    /// L/V < 10 s, 20 when L/V >= 30 s, 5 + (L/V)/2 between).
    pub first_overshoot_deg: Option<f64>,
    /// Second overshoot of the 10/10 zig-zag, degrees (absent: IMO 5.3.3.2, 25 degrees when
    /// L/V < 10 s, 40 when L/V >= 30 s, 17.5 + 0.75 L/V between).
    pub second_overshoot_deg: Option<f64>,
    /// Straight running must be stable (the sway-yaw criterion `C > 0`): the nearest the
    /// IMO criteria come is the pull-out; MSC.137(76) asks for directional stability.
    pub straight_line_stable: bool,
    /// The least speed at the scenario's thrust with the rudder at 0, m/s (absent: none).
    pub min_straight_speed_mps: Option<f64>,
    /// The largest heel in the turning circle, degrees (the IS Code 2008's limit on the heel
    /// of passenger ships from turning, Part A 3.1: 10). A rudder below the hull of a
    /// surface robot heels it as it turns it.
    pub max_heel_deg: f64,
    /// The probability of meeting every criterion the chosen rudder needs (0 to 1).
    pub required_probability: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            tactical_diameter_l: 5.0,
            advance_l: 4.5,
            initial_turning_l: 2.5,
            first_overshoot_deg: None,
            second_overshoot_deg: None,
            straight_line_stable: true,
            min_straight_speed_mps: None,
            max_heel_deg: 10.0,
            required_probability: 0.9,
        }
    }
}

/// IMO MSC.137(76)'s first-overshoot limit of the 10/10 zig-zag at `l_over_v` (s), degrees.
pub fn imo_first_overshoot_deg(l_over_v: f64) -> f64 {
    if l_over_v < 10.0 {
        10.0
    } else if l_over_v >= 30.0 {
        20.0
    } else {
        5.0 + 0.5 * l_over_v
    }
}

/// IMO MSC.137(76)'s second-overshoot limit of the 10/10 zig-zag at `l_over_v` (s), degrees.
pub fn imo_second_overshoot_deg(l_over_v: f64) -> f64 {
    if l_over_v < 10.0 {
        25.0
    } else if l_over_v >= 30.0 {
        40.0
    } else {
        17.5 + 0.75 * l_over_v
    }
}

impl Criteria {
    /// Why the criteria cannot be used: limits above 0 (`inf` for off) and a probability
    /// within 0 to 1.
    pub fn check(&self) -> std::result::Result<(), String> {
        let limits = [
            (
                "criteria.tactical_diameter_l",
                Some(self.tactical_diameter_l),
            ),
            ("criteria.advance_l", Some(self.advance_l)),
            ("criteria.initial_turning_l", Some(self.initial_turning_l)),
            ("criteria.first_overshoot_deg", self.first_overshoot_deg),
            ("criteria.second_overshoot_deg", self.second_overshoot_deg),
            (
                "criteria.min_straight_speed_mps",
                self.min_straight_speed_mps,
            ),
            ("criteria.max_heel_deg", Some(self.max_heel_deg)),
        ];
        for (key, v) in limits {
            if v.is_some_and(|v| v.is_nan() || v <= 0.0) {
                return Err(format!(
                    "{key} must be a limit above 0 (inf switches it off), found {v:?}"
                ));
            }
        }
        let p = self.required_probability;
        if !(p.is_finite() && (0.0..=1.0).contains(&p)) {
            return Err(format!(
                "criteria.required_probability must be from 0 to 1, found {p:?}"
            ));
        }
        Ok(())
    }
}

/// A candidate as written in the file: absent values are the present rudder's.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct Written {
    name: Option<String>,
    chord_m: f64,
    span_m: f64,
    aspect_ratio: Option<f64>,
    position_m: Option<[f64; 3]>,
    stop_deg: Option<f64>,
    rate_deg_s: Option<f64>,
    stall_deg: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct File {
    criteria: Criteria,
    candidate: Vec<Written>,
}

/// A named candidate.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Its name on the page.
    pub name: String,
    /// What is flown.
    pub design: RudderDesign,
}

/// The candidates and criteria of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidates {
    /// What the rudders must achieve.
    pub criteria: Criteria,
    /// The rudders, in the file's or the grid's order.
    pub list: Vec<Candidate>,
}

/// The most candidates a study flies.
pub const MAX_CANDIDATES: usize = 400;

impl Candidates {
    /// The candidates file `text` (at `path`, for errors), absent values from `present`.
    pub fn parse(text: &str, path: &Path, present: &RudderDesign) -> Result<Self> {
        let f: File = toml::from_str(text).map_err(|e| crate::error::toml_error(path, text, &e))?;
        let located = |m: String| {
            let line = hydrosim::keyline::leading_key(&m)
                .and_then(|k| hydrosim::keyline::line_of(text, k));
            Error::invalid(path, line, m)
        };
        f.criteria.check().map_err(located)?;
        if f.candidate.is_empty() || f.candidate.len() > MAX_CANDIDATES {
            return Err(Error::invalid(
                path,
                None,
                format!(
                    "expected 1 to {MAX_CANDIDATES} [[candidate]] tables, found {}",
                    f.candidate.len()
                ),
            ));
        }
        let mut list = Vec::new();
        for (k, w) in f.candidate.into_iter().enumerate() {
            let design = RudderDesign {
                chord_m: w.chord_m,
                span_m: w.span_m,
                aspect_ratio: w.aspect_ratio,
                position_m: w.position_m.unwrap_or_else(|| hung_like(present, w.span_m)),
                stop_deg: w.stop_deg.unwrap_or(present.stop_deg),
                rate_deg_s: w.rate_deg_s.unwrap_or(present.rate_deg_s),
                stall_deg: w.stall_deg.unwrap_or(present.stall_deg),
            };
            design.check().map_err(|m| {
                let key = m.split(' ').next().unwrap_or("").replace("rudder.", "");
                let line = hydrosim::keyline::line_of(text, &format!("candidate[{k}].{key}"));
                Error::invalid(path, line, format!("candidate {}: {m}", k + 1))
            })?;
            let name = w.name.unwrap_or_else(|| name_of(&design));
            list.push(Candidate { name, design });
        }
        Ok(Candidates {
            criteria: f.criteria,
            list,
        })
    }

    /// The candidates file at `path`.
    pub fn read(path: &Path, present: &RudderDesign) -> Result<Self> {
        let text = crate::error::read_text(path)?;
        Self::parse(&text, path, present)
    }
}

/// Where a rudder of span `span_m` hangs when it hangs like the present one: its root where
/// the present rudder's is, so its centre moves outward by half the change of span (a
/// rudder centred on the axis stays there).
pub fn hung_like(present: &RudderDesign, span_m: f64) -> [f64; 3] {
    let [x, y, z] = present.position_m;
    let out = if z == 0.0 {
        0.0
    } else {
        z.signum() * 0.5 * (span_m - present.span_m)
    };
    [x, y, z + out]
}

/// A name from the design: area (cm^2), aspect ratio, x (m) and stop (degrees).
pub fn name_of(d: &RudderDesign) -> String {
    format!(
        "A{:.1}cm2-AR{:.2}-x{:+.2}-{}deg",
        d.area_m2() * 1e4,
        d.lambda(),
        d.position_m[0],
        d.stop_deg
    )
}

/// The command line's grid: every area with every aspect ratio, position and stop.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Planform areas, m^2.
    pub areas_m2: Vec<f64>,
    /// Geometric aspect ratios span / chord (the effective one is the same).
    pub aspects: Vec<f64>,
    /// Body x of the centre of pressure, m (y the present rudder's, z where the span puts
    /// it, [`hung_like`]).
    pub positions_x_m: Vec<f64>,
    /// Stop angles, degrees.
    pub stops_deg: Vec<f64>,
}

impl Grid {
    /// The candidates of the grid, areas slowest, stops fastest; rate and stall the present
    /// rudder's. Errors name the option.
    pub fn candidates(
        &self,
        present: &RudderDesign,
    ) -> std::result::Result<Vec<Candidate>, String> {
        let n = self.areas_m2.len()
            * self.aspects.len()
            * self.positions_x_m.len()
            * self.stops_deg.len();
        if n == 0 || n > MAX_CANDIDATES {
            return Err(format!(
                "--area, --aspect, --position and --stop-deg give {n} candidates: expected 1 to {MAX_CANDIDATES}"
            ));
        }
        let mut out = Vec::with_capacity(n);
        for &a in &self.areas_m2 {
            for &ar in &self.aspects {
                for &x in &self.positions_x_m {
                    for &stop in &self.stops_deg {
                        let chord = (a / ar).sqrt();
                        let mut position_m = hung_like(present, a / chord);
                        position_m[0] = x;
                        let design = RudderDesign {
                            chord_m: chord,
                            span_m: a / chord,
                            aspect_ratio: None,
                            position_m,
                            stop_deg: stop,
                            ..present.clone()
                        };
                        design
                            .check()
                            .map_err(|m| format!("grid candidate {}: {m}", name_of(&design)))?;
                        out.push(Candidate {
                            name: name_of(&design),
                            design,
                        });
                    }
                }
            }
        }
        Ok(out)
    }
}
