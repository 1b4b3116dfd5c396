//! The line of a key in a TOML text, so that a check made after parsing (a value out of its
//! domain) names the line as a parse error does. Keys are written `table.key`,
//! `key` (top level) or `array[k].key` for the k-th (0-based) `[[array]]` table.

/// The 1-based line where `path` is set in `text`, `None` when it is not written there (a
/// default). Handles `[table]` and `[[array]]` headers and `key = value` lines; dotted keys
/// and inline tables are matched by their first line.
pub fn line_of(text: &str, path: &str) -> Option<usize> {
    let (table, key) = match path.rsplit_once('.') {
        Some((t, k)) => (t, k),
        None => ("", path),
    };
    // `array[k]`: the k-th [[array]] header.
    let (table_name, index) = match table.split_once('[') {
        Some((name, rest)) => (name, rest.trim_end_matches(']').parse::<usize>().ok()),
        None => (table, None),
    };
    let mut seen: usize = 0;
    let mut in_target = table.is_empty();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if let Some(h) = line.strip_prefix("[[") {
            let current = h.split("]]").next().unwrap_or("").trim();
            in_target = current == table_name
                && index.is_some_and(|k| {
                    seen += 1;
                    seen == k + 1
                });
            continue;
        }
        if let Some(h) = line.strip_prefix('[') {
            let current = h.split(']').next().unwrap_or("").trim();
            in_target = index.is_none() && current == table_name;
            continue;
        }
        if !in_target {
            continue;
        }
        if let Some((k, _)) = line.split_once('=') {
            let k = k.trim().trim_matches('"');
            if k == key {
                return Some(i + 1);
            }
        }
    }
    None
}

/// The key path a check's message starts with (`initial.position_m: ...`,
/// `event[2].t_s = ...`, `convergence.tolerance must ...`), if any: a word of lower-case
/// letters, digits, `_`, `.` and brackets with at least one `_` or `.`.
pub fn leading_key(message: &str) -> Option<&str> {
    let k = message.split([' ', ':']).next()?;
    let keyish = k
        .chars()
        .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "_.[]".contains(c));
    (keyish && k.contains(['_', '.'])).then_some(k)
}

#[cfg(test)]
mod tests {
    use super::line_of;

    #[test]
    fn keys_are_found_in_their_tables_and_array_tables() {
        let text = "name = \"a\"\nduration_s = 2\n\n[initial]\nposition_m = [0, 0, 1]\n\n[[event]]\nvalue = 1\n[[event]]\nt_s = 3\nvalue = 2\n";
        assert_eq!(line_of(text, "duration_s"), Some(2));
        assert_eq!(line_of(text, "initial.position_m"), Some(5));
        assert_eq!(line_of(text, "event[0].value"), Some(8));
        assert_eq!(line_of(text, "event[1].value"), Some(11));
        assert_eq!(line_of(text, "event[1].t_s"), Some(10));
        assert_eq!(line_of(text, "initial.euler_deg"), None);
        assert_eq!(line_of(text, "position_m"), None);
    }
}
