//! The numbers of a row as solvers print them (`-3.10002456`, `2.9000000000000001e-01`):
//! each field parsed by fast-float2 (Eisel-Lemire with an exact fast path, correctly
//! rounded, so the same bits as [`str::parse`]) in the same pass that finds where the field
//! ends. Measured against a separate split and `str::parse`, 3.8 times faster on 17-digit
//! prints and 1.5 times on 9-digit ones (`benches/ingest.rs` for the whole command).
//! Whatever it does not read as one whole field (`1.2.3`, `nan`, text) is left to the caller,
//! whose `str::parse` then gives the error.

/// Whether `c` separates fields, as `str::split_ascii_whitespace` takes it.
#[inline(always)]
pub fn is_separator(c: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\n' | b'\x0c' | b'\r')
}

/// Where the field that starts at `b[i]` ends: the next byte `ends` takes, or the end of `b`.
fn field_end(b: &[u8], i: usize, ends: impl Fn(u8) -> bool) -> usize {
    b[i..]
        .iter()
        .position(|&c| ends(c))
        .map_or(b.len(), |k| i + k)
}

/// The number of the field that starts at `b[i]` (not a separator) when the whole field is
/// one, and where the field ends; `None` and the field's end for anything else (the caller
/// then asks [`str::parse`], which gives the error or, for `inf` and `nan`, the value).
#[inline]
pub fn field_f64(b: &[u8], i: usize) -> (Option<f64>, usize) {
    // Fluent's hot path, kept as it was measured (`benches/ingest.rs`).
    match fast_float2::parse_partial::<f64, _>(&b[i..]) {
        Ok((v, n)) if b.get(i + n).is_none_or(|&c| is_separator(c)) => (Some(v), i + n),
        _ => (None, field_end(b, i, is_separator)),
    }
}

/// [`field_f64`] with fields ended by the bytes `ends` takes (OpenFOAM's rows end them at
/// parentheses too).
#[inline(always)]
pub fn field_f64_until(b: &[u8], i: usize, ends: impl Fn(u8) -> bool) -> (Option<f64>, usize) {
    match fast_float2::parse_partial::<f64, _>(&b[i..]) {
        Ok((v, n)) if b.get(i + n).is_none_or(|&c| ends(c)) => (Some(v), i + n),
        _ => (None, field_end(b, i, ends)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fields of a line, as [`field_f64`] walks them.
    fn fields(line: &str) -> Vec<(&str, Option<f64>)> {
        let b = line.as_bytes();
        let mut i = 0;
        let mut got = Vec::new();
        while i < b.len() {
            if is_separator(b[i]) {
                i += 1;
                continue;
            }
            let (v, end) = field_f64(b, i);
            got.push((&line[i..end], v));
            i = end;
        }
        got
    }

    /// The same bits as `str::parse` for every field it reads, over prints of every shape
    /// a solver writes and random values at 1 to 17 digits; fields end where
    /// `split_ascii_whitespace` ends them.
    #[test]
    fn fields_give_the_bits_of_the_standard_parse_and_end_where_the_split_does() {
        let mut line = String::from(
            "0 -0 0.0 -0.0 1 -1 3.1 -3.10002456 2.5e-3 1E5 1e+05 7.221022e-06 .5 5. +2.75 \
             1e22 1e-22 9007199254740993 4.9e-324 1.2.3 nan inf 1e 1e+ x 12abc - 1e99999\t\r 7",
        );
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        for k in 0..100_000 {
            let m = (next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let v = m * 10f64.powi((next() % 40) as i32 - 20);
            let digits = 1 + (k % 17);
            line.push_str(&format!(" {v:.*e} {:.*}", digits - 1, digits, v));
        }
        let got = fields(&line);
        let want: Vec<&str> = line.split_ascii_whitespace().collect();
        assert_eq!(got.iter().map(|g| g.0).collect::<Vec<_>>(), want);
        let mut read = 0;
        for (f, v) in got {
            match (v, f.parse::<f64>()) {
                (Some(v), Ok(w)) if v.is_finite() => {
                    assert_eq!(v.to_bits(), w.to_bits(), "{f}");
                    read += 1;
                }
                // Not finite or not a number: the caller's `str::parse` decides.
                (Some(v), _) => assert!(!v.is_finite(), "{f}"),
                (None, r) => assert!(r.is_err() || r.is_ok_and(|w: f64| !w.is_finite()), "{f}"),
            }
        }
        assert!(read > 199_000, "{read}");
    }
}
