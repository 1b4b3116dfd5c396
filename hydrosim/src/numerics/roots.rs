//! Roots of a function of one variable: bisection on a monotone predicate, and regula falsi
//! on a sign change.

/// When [`bisect`] stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Until {
    /// After this many halvings.
    Steps(usize),
    /// Once the bracket is no wider than this (same unit as the variable).
    Width(f64),
}

/// The point in `[lo, hi]` where the monotone predicate `below` (true below the point, false
/// above it) changes, by halving the bracket until `until`, or until its ends are neighbouring
/// floats (a width below their spacing is never reached): the middle of the last bracket.
pub fn bisect(lo: f64, hi: f64, until: Until, mut below: impl FnMut(f64) -> bool) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    let mut steps = 0usize;
    loop {
        let more = match until {
            Until::Steps(n) => steps < n,
            Until::Width(w) => hi - lo > w,
        };
        let mid = 0.5 * (lo + hi);
        if !more || mid <= lo || mid >= hi {
            break;
        }
        if below(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
        steps += 1;
    }
    0.5 * (lo + hi)
}

/// The crossing of `f` between `(lo, hi)` where it changes sign (`flo = f(lo)`), to the
/// last bits: regula falsi with the Illinois correction (the stale end's value halved), so
/// that the bracket always holds the root and shrinks superlinearly on a smooth `f`, with a
/// bisection step whenever an interpolation step would not halve the bracket twice in a row.
pub fn regula_falsi(f: impl Fn(f64) -> f64, (mut lo, mut hi): (f64, f64), flo: f64) -> f64 {
    let (mut fa, mut fb) = (flo, f(hi));
    if fb == 0.0 {
        return hi;
    }
    let mut side = 0i8;
    let mut width = hi - lo;
    for k in 0..200 {
        let w = hi - lo;
        if w.abs() <= 4.0 * f64::EPSILON * lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE) {
            break;
        }
        // Interpolate, or bisect every third step when the bracket did not halve.
        let interpolated = lo - fa * w / (fb - fa);
        let m = if k % 3 == 2 && w.abs() > 0.5 * width.abs()
            || !(interpolated > lo.min(hi) && interpolated < lo.max(hi))
        {
            0.5 * (lo + hi)
        } else {
            interpolated
        };
        if k % 3 == 2 {
            width = w;
        }
        let fm = f(m);
        if fm == 0.0 {
            return m;
        }
        if (fm < 0.0) == (fa < 0.0) {
            lo = m;
            fa = fm;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            hi = m;
            fb = fm;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_find_the_square_root_of_two() {
        let r = bisect(0.0, 2.0, Until::Steps(60), |x| x * x < 2.0);
        assert!((r - std::f64::consts::SQRT_2).abs() < 1e-15, "{r}");
        let r = bisect(0.0, 2.0, Until::Width(1e-9), |x| x * x < 2.0);
        assert!((r - std::f64::consts::SQRT_2).abs() < 1e-9, "{r}");
        // A width finer than the floats' spacing ends at neighbouring floats, not in a loop.
        let r = bisect(1e6, 2e6, Until::Width(0.0), |x| x < 1.5e6 + 0.25);
        assert!(
            (r - (1.5e6 + 0.25)).abs() <= 2.0 * f64::EPSILON * 2e6,
            "{r}"
        );
    }

    /// A function, its bracket and its root.
    type Case<'a> = (&'a dyn Fn(f64) -> f64, (f64, f64), f64);

    #[test]
    fn the_crossing_is_found_to_the_last_bits_inside_its_bracket() {
        // Smooth, steep at one end, and with a square-root kink: the cube root of 2, a
        // crossing of x^8 - 1e-8, and sqrt(x - 0.3) - 0.1 (root 0.31).
        let cases: [Case; 3] = [
            (&|x: f64| x * x * x - 2.0, (0.0, 2.0), 2f64.cbrt()),
            (&|x: f64| x.powi(8) - 1e-8, (0.0, 1.0), 1e-1),
            (&|x: f64| (x - 0.3).max(0.0).sqrt() - 0.1, (0.0, 1.0), 0.31),
        ];
        for (f, (a, b), root) in cases {
            let x = regula_falsi(f, (a, b), f(a));
            assert!(
                (x - root).abs() <= 8.0 * f64::EPSILON * root,
                "{x} against {root}"
            );
        }
    }
}
