//! Reference bodies for tests and benchmarks: the DARPA SUBOFF bare hull.

use crate::hull::{Hull, Piece};

/// The SUBOFF bare hull ([`suboff_radius_ft`]) as an offsets piece at stations `stations_ft`
/// (ft from the nose, increasing, from 0 to 14.291667), in metres, nose forward in body x
/// and CO at mid-length.
pub fn suboff_hull(name: &str, stations_ft: &[f64]) -> Hull {
    const FT: f64 = 0.3048;
    let mid = 0.5 * 14.291667 * FT;
    Hull {
        name: name.into(),
        pieces: vec![Piece::Offsets {
            x: stations_ft.iter().rev().map(|s| mid - s * FT).collect(),
            r: stations_ft
                .iter()
                .rev()
                .map(|&s| suboff_radius_ft(s) * FT)
                .collect(),
            file: None,
        }],
    }
}

/// The DARPA SUBOFF bare hull (DTRC model 5470), radius in ft at station `x` ft from the
/// nose: the bow, parallel middle body, afterbody and afterbody-cap equations of Groves,
/// Huang and Chang, "Geometric characteristics of DARPA SUBOFF models", DTRC/SHD-1298-01
/// (1989), Table 1 (transcribed from the report's own offsets program). Length 14.291667 ft
/// (4.356 m), largest radius 5/6 ft; a reference body for tests and benchmarks.
pub fn suboff_radius_ft(x: f64) -> f64 {
    const RMAX: f64 = 5.0 / 6.0;
    if x <= 3.333333 {
        let a = 0.3 * x - 1.0;
        let p = 1.126395101 * x * a.powi(4) + 0.442874707 * x * x * a.powi(3) + 1.0
            - a.powi(4) * (1.2 * x + 1.0);
        RMAX * p.max(0.0).powf(1.0 / 2.1)
    } else if x <= 10.645833 {
        RMAX
    } else if x <= 13.979167 {
        let (rh, k0, k1) = (0.1175, 10.0, 44.6244);
        let xi: f64 = (13.979167 - x) / 3.333333;
        let p = rh * rh
            + rh * k0 * xi.powi(2)
            + (20.0 - 20.0 * rh * rh - 4.0 * rh * k0 - k1 / 3.0) * xi.powi(3)
            + (-45.0 + 45.0 * rh * rh + 6.0 * rh * k0 + k1) * xi.powi(4)
            + (36.0 - 36.0 * rh * rh - 4.0 * rh * k0 - k1) * xi.powi(5)
            + (-10.0 + 10.0 * rh * rh + rh * k0 + k1 / 3.0) * xi.powi(6);
        RMAX * p.max(0.0).sqrt()
    } else {
        let u = 3.2 * x - 44.733333;
        0.1175 * RMAX * (1.0 - u * u).max(0.0).sqrt()
    }
}
