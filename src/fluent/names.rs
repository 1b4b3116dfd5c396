//! Quoted names in the header lines of Fluent's text exports.

/// The double-quoted strings of a line, in order (`"a b" "c(d)"` gives `a b`, `c(d)`).
/// Returns `None` when a quote is left open.
pub(crate) fn quoted_names(line: &str) -> Option<Vec<String>> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(start) = rest.find('"') {
        let after = &rest[start + 1..];
        let end = after.find('"')?;
        out.push(after[..end].to_string());
        rest = &after[end + 1..];
    }
    Some(out)
}
