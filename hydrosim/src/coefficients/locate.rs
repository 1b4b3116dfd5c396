//! Where in a JSON text a value lies: the key path (`$.sets[3].linear[1]`) of the value open
//! at a line and column, and the line where the value at a key path starts, so that a
//! message about a coefficient file names the key as well as the line.

/// One open container while walking the text.
enum Open {
    /// An object and its current key (empty before the first).
    Object(String),
    /// An array and the index of its current element.
    Array(usize),
}

fn path_of(stack: &[Open]) -> String {
    let mut path = String::from("$");
    for o in stack {
        match o {
            Open::Object(k) if !k.is_empty() => {
                path.push('.');
                path.push_str(k);
            }
            Open::Object(_) => {}
            Open::Array(i) => path.push_str(&format!("[{i}]")),
        }
    }
    path
}

/// Walk `text`, calling `at_value(stack, line)` where a value starts (the stack holds its
/// key or index) and `stop(line, column)` before each character; returns the stack where
/// either said to stop.
fn walk(
    text: &str,
    mut stop: impl FnMut(usize, usize) -> bool,
    mut at_value: impl FnMut(&[Open], usize) -> bool,
) -> Vec<Open> {
    let mut stack: Vec<Open> = Vec::new();
    let (mut ln, mut col) = (1usize, 0usize);
    let mut chars = text.chars();
    let mut pending: Option<String> = None;
    let mut awaiting = true;
    while let Some(c) = chars.next() {
        if c == '\n' {
            ln += 1;
            col = 0;
        } else {
            col += 1;
        }
        if stop(ln, col) {
            break;
        }
        if awaiting && !c.is_whitespace() && !matches!(c, ']' | '}') {
            awaiting = false;
            if at_value(&stack, ln) {
                break;
            }
        }
        match c {
            '{' => stack.push(Open::Object(String::new())),
            '[' => {
                stack.push(Open::Array(0));
                awaiting = true;
            }
            '}' | ']' => {
                stack.pop();
            }
            ',' => {
                if let Some(Open::Array(i)) = stack.last_mut() {
                    *i += 1;
                    awaiting = true;
                }
            }
            ':' => {
                if let (Some(k), Some(Open::Object(key))) = (pending.take(), stack.last_mut()) {
                    *key = k;
                }
                awaiting = true;
            }
            '"' => {
                let mut s = String::new();
                while let Some(d) = chars.next() {
                    col += 1;
                    match d {
                        '\\' => {
                            if let Some(e) = chars.next() {
                                col += 1;
                                s.push(e);
                            }
                        }
                        '"' => break,
                        '\n' => {
                            ln += 1;
                            col = 0;
                        }
                        _ => s.push(d),
                    }
                }
                pending = Some(s);
            }
            _ => {}
        }
    }
    stack
}

/// The key path of the innermost value open at 1-based `line`, `column` of `text` (`$` for
/// the top level). The text need not be valid JSON past that point.
pub fn key_path_at(text: &str, line: usize, column: usize) -> String {
    path_of(&walk(text, |l, c| (l, c) >= (line, column), |_, _| false))
}

/// The key path of the object open at `line`, `column` (where serde reports a missing field:
/// its closing brace), without the key its last member had.
pub fn object_path_at(text: &str, line: usize, column: usize) -> String {
    let mut stack = walk(text, |l, c| (l, c) >= (line, column), |_, _| false);
    if let Some(Open::Object(k)) = stack.last_mut() {
        k.clear();
    }
    path_of(&stack)
}

/// The line where the value at key path `path` (as [`key_path_at`] writes them) starts.
pub fn line_of(text: &str, path: &str) -> Option<usize> {
    let mut found = None;
    walk(
        text,
        |_, _| false,
        |stack, ln| {
            if path_of(stack) == path {
                found = Some(ln);
            }
            found.is_some()
        },
    );
    found
}

#[cfg(test)]
mod tests {
    use super::{key_path_at, line_of};

    #[test]
    fn the_path_of_a_value_names_its_keys_and_indices_and_back() {
        let text = "{\n  \"a\": 1,\n  \"sets\": [\n    {\"x\": [1, 2]},\n    {\"rudder\": \"zero\"}\n  ]\n}\n";
        // Line 5, on the value "zero".
        assert_eq!(key_path_at(text, 5, 18), "$.sets[1].rudder");
        assert_eq!(key_path_at(text, 4, 15), "$.sets[0].x[1]");
        assert_eq!(key_path_at(text, 2, 8), "$.a");
        assert_eq!(key_path_at(text, 1, 1), "$");
        assert_eq!(line_of(text, "$.sets[1].rudder"), Some(5));
        assert_eq!(line_of(text, "$.sets[0].x[1]"), Some(4));
        assert_eq!(line_of(text, "$.a"), Some(2));
        assert_eq!(line_of(text, "$.b"), None);
    }
}
