//! Parsers of the command line's numbers: each takes only values in its domain and says
//! which (clap prints the message with the option's name).

/// A finite number.
pub fn finite(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|e| format!("{e}: expected a number, found '{s}'"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("expected a finite number, found '{s}'"))
    }
}

/// A finite number above 0 (a mass in kg, a tolerance).
pub fn positive(s: &str) -> Result<f64, String> {
    match finite(s)? {
        v if v > 0.0 => Ok(v),
        v => Err(format!("expected a finite number above 0, found {v:?}")),
    }
}

/// A finite number of at least 0 (a volume of water in litres).
pub fn non_negative(s: &str) -> Result<f64, String> {
    match finite(s)? {
        v if v >= 0.0 => Ok(v),
        v => Err(format!(
            "expected a finite number of at least 0, found {v:?}"
        )),
    }
}

/// A probability strictly between 0 and 1 (a significance level).
pub fn probability(s: &str) -> Result<f64, String> {
    match finite(s)? {
        v if v > 0.0 && v < 1.0 => Ok(v),
        v => Err(format!("expected a number between 0 and 1, found {v:?}")),
    }
}

/// A water density, 500 to 2000 kg/m^3 (fresh water 1000, sea water 1025).
pub fn density(s: &str) -> Result<f64, String> {
    match finite(s)? {
        v if (500.0..=2000.0).contains(&v) => Ok(v),
        v => Err(format!(
            "expected a water density from 500 to 2000 kg/m^3 (fresh 1000, sea 1025), found {v:?}"
        )),
    }
}

/// A thread count: a whole number from 1 to 1024.
pub fn threads(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=1024).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a whole number of threads from 1 to 1024, found '{s}'"
        )),
    }
}

/// A whole number from `lo` to `hi`, the message saying what it counts and why the cap.
fn whole_in(s: &str, lo: usize, hi: usize, what: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a whole number of {what} from {lo} to {hi}, found '{s}'"
        )),
    }
}

/// The most Monte Carlo draws a command takes: a draw of `validate` flies its five runs in
/// about 0.04 s of one core and at most 0.8 s under the step budget
/// (`validate::results::DRAW_MAX_STEPS`), so even at the budget two Monte Carlos of the cap
/// take about an hour on 2 cores.
pub const MAX_DRAWS: usize = 5_000;

/// A Monte Carlo draw count: 2 (a spread needs two) to [`MAX_DRAWS`].
pub fn draws(s: &str) -> Result<usize, String> {
    whole_in(s, 2, MAX_DRAWS, "Monte Carlo draws")
}

/// A speed at which a drag law is matched, m/s: 0.01 to 50 (below, a quadratic term matched
/// to a cubic one grows without bound; above, no robot of this kind moves).
pub fn matching_speed(s: &str) -> Result<f64, String> {
    match finite(s)? {
        v if (0.01..=50.0).contains(&v) => Ok(v),
        v => Err(format!(
            "expected a speed from 0.01 to 50 m/s (the drag laws are matched at it), found {v:?}"
        )),
    }
}

/// A position on the body, m from CO: within 500 m, the reach of any hull hydrofit takes.
pub fn body_offset(s: &str) -> Result<f64, String> {
    match finite(s)? {
        v if v.abs() <= 500.0 => Ok(v),
        v => Err(format!(
            "expected a position within 500 m of CO (hulls reach no further), found {v:?}"
        )),
    }
}

/// Several numbers given as one option value.
#[derive(Debug, Clone, PartialEq)]
pub struct Numbers(pub Vec<f64>);

/// A comma-separated list of finite numbers (`-0.6,0.6`).
pub fn number_list(s: &str) -> Result<Numbers, String> {
    let v: Vec<f64> = s.split(',').map(finite).collect::<Result<_, _>>()?;
    if v.is_empty() || v.len() > 50 {
        return Err(format!(
            "expected 1 to 50 numbers separated by commas, found '{s}'"
        ));
    }
    Ok(Numbers(v))
}

/// Numbers as `first:last:count` (evenly spaced, count 1 to 50; `first` alone when count is
/// 1) or as a comma-separated list.
pub fn number_range(s: &str) -> Result<Numbers, String> {
    let parts: Vec<&str> = s.split(':').collect();
    match parts.as_slice() {
        [a, b, n] => {
            let (a, b) = (finite(a)?, finite(b)?);
            let n = whole_in(n, 1, 50, "values in the range")?;
            Ok(Numbers(
                (0..n)
                    .map(|k| {
                        if n == 1 {
                            a
                        } else {
                            a + (b - a) * k as f64 / (n - 1) as f64
                        }
                    })
                    .collect(),
            ))
        }
        [_] => number_list(s),
        _ => Err(format!(
            "expected first:last:count or a comma-separated list, found '{s}'"
        )),
    }
}
