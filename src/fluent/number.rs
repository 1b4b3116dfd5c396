//! Decimal numbers as solvers print them (`-3.10002456`, `2.9000000000000001e-01`), read
//! with Clinger's fast path where it is exact, so that the rows of a long history parse at
//! the speed of the disk: a mantissa of at most 15 significant digits (below 2^53) times a
//! power of ten of at most 22 in either direction is one correctly rounded IEEE operation on
//! two exact numbers, the same bits as [`str::parse`] gives (whose first path this is).
//! Everything else (17-digit prints, `inf`, `nan`, malformed fields) goes to
//! [`str::parse`].

/// The powers of ten that are exact in `f64`.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The largest mantissa the fast path takes: 2^53, below which every integer is exact.
const MAX_MANTISSA: u64 = 1 << 53;

/// The decimal digits of `b` from `i` (the integer part, a point, the fraction): the
/// mantissa `w`, its significant digits, the digits after the point and where they end;
/// `None` without a digit or with more than 15 significant digits (`w` may not be exact).
fn mantissa(b: &[u8], mut i: usize) -> Option<(u64, i32, usize)> {
    let (mut w, mut digits, mut frac, mut any, mut point) = (0u64, 0usize, 0i32, false, false);
    while let Some(&c) = b.get(i) {
        if c == b'.' && !point {
            point = true;
            i += 1;
            continue;
        }
        let d = c.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        any = true;
        if w != 0 || d != 0 {
            digits += 1;
        }
        w = w.wrapping_mul(10).wrapping_add(u64::from(d));
        frac += i32::from(point);
        i += 1;
    }
    (any && digits <= 15).then_some((w, frac, i))
}

/// The exponent `e[+-]digits` at `b[i..]` (0 at the end of the field), at most four digits;
/// `None` for anything else.
fn exponent(b: &[u8], mut i: usize) -> Option<i32> {
    let Some(&c) = b.get(i) else {
        return Some(0);
    };
    if c != b'e' && c != b'E' {
        return None;
    }
    i += 1;
    let negative = match b.get(i) {
        Some(b'-') => {
            i += 1;
            true
        }
        Some(b'+') => {
            i += 1;
            false
        }
        _ => false,
    };
    let digits = &b[i.min(b.len())..];
    if digits.is_empty() || digits.len() > 4 || !digits.iter().all(u8::is_ascii_digit) {
        return None;
    }
    let e = digits
        .iter()
        .fold(0i32, |e, d| e * 10 + i32::from(d - b'0'));
    Some(if negative { -e } else { e })
}

/// `field` as `f64` when Clinger's fast path gives it exactly; `None` for anything else
/// (the caller then asks [`str::parse`]).
#[inline]
pub fn fast_f64(field: &str) -> Option<f64> {
    let b = field.as_bytes();
    let (negative, i) = match b.first()? {
        b'-' => (true, 1),
        b'+' => (false, 1),
        _ => (false, 0),
    };
    let (w, frac, i) = mantissa(b, i)?;
    let e = exponent(b, i)? - frac;
    if w > MAX_MANTISSA {
        return None;
    }
    let v = if w == 0 {
        0.0
    } else if (0..=22).contains(&e) {
        w as f64 * POW10[e as usize]
    } else if (-22..0).contains(&e) {
        w as f64 / POW10[(-e) as usize]
    } else {
        return None;
    };
    Some(if negative { -v } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same bits as `str::parse` wherever the fast path answers, over prints of every
    /// shape a solver writes and random values at 1 to 17 digits.
    #[test]
    fn the_fast_path_gives_the_bits_of_the_standard_parse() {
        let fixed = [
            "0",
            "-0",
            "0.0",
            "-0.0",
            "1",
            "-1",
            "3.1",
            "-3.10002456",
            "2.5e-3",
            "1E5",
            "1e+05",
            "7.221022e-06",
            "-7.221022e-06",
            ".5",
            "5.",
            "+2.75",
            "123456789012345",
            "0.000123456789012345",
            "1e22",
            "1e-22",
            "9007199254740992",
            "4.9e-324",
        ];
        for f in fixed {
            if let Some(v) = fast_f64(f) {
                assert_eq!(v.to_bits(), f.parse::<f64>().unwrap().to_bits(), "{f}");
            }
        }
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let mut hits = 0;
        for k in 0..200_000 {
            let m = (next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let v = m * 10f64.powi((next() % 40) as i32 - 20);
            let digits = 1 + (k % 17);
            for f in [format!("{v:.*e}", digits - 1), format!("{:.*}", digits, v)] {
                if let Some(x) = fast_f64(&f) {
                    hits += 1;
                    assert_eq!(x.to_bits(), f.parse::<f64>().unwrap().to_bits(), "{f}");
                }
            }
        }
        assert!(hits > 100_000, "{hits}");
    }

    #[test]
    fn anything_else_is_left_to_the_standard_parse() {
        for f in [
            "",
            "-",
            "+",
            ".",
            "e5",
            "1e",
            "1e+",
            "1.2.3",
            "nan",
            "inf",
            "-inf",
            "1x",
            "0x10",
            "1e99999",
            "12345678901234567",
            "1e23",
            "1e-23",
            " 1",
            "1 ",
        ] {
            assert_eq!(fast_f64(f), None, "{f}");
        }
    }
}
