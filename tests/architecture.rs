//! ARCHITECTURE.md against the code: the table "Modules of `hydrofit` and what each may
//! import" is read as data and every path each file of `src/` names (`use` lines, and paths
//! written out in the code) is checked against its module's row; the files of `src/` and
//! `hydrosim/src/` import each other without cycles; and no file or function outside the
//! tests is longer than the page allows (500 lines, 80 lines).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Crates whose use the table governs besides the crate's own modules: the simulator and the
/// heavy or layer-defining dependencies (serde, serde_json, toml, thiserror and anyhow are
/// everywhere's).
const EXTERNAL: [&str; 9] = [
    "hydrosim",
    "polars",
    "polars_io",
    "csv",
    "faer",
    "clarabel",
    "clap",
    "plotters",
    "sha2",
];

/// The table's rows: each module (a top-level module of the crate, as the table names it;
/// several separated by commas) and the paths it may import.
fn allowed_imports(page: &str) -> BTreeMap<String, Vec<String>> {
    let start = page
        .find("## Modules of `hydrofit` and what each may import")
        .expect("ARCHITECTURE.md has the module table");
    let mut rows = BTreeMap::new();
    for line in page[start..].lines().skip(1) {
        if line.starts_with("## ") {
            break;
        }
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if cells.len() < 5 || cells[1] == "module" || cells[1].starts_with("---") {
            continue;
        }
        let paths = backticked(cells[3]);
        for m in backticked(cells[1]) {
            rows.insert(m.trim_end_matches('/').to_string(), paths.clone());
        }
    }
    rows
}

/// The `code` spans of a cell.
fn backticked(cell: &str) -> Vec<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .flat_map(|s| s.split(", "))
        .map(|s| s.trim().trim_end_matches('/').to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

/// The module path of a file under `src/` (`src/fit/manoeuvring/series.rs` is
/// `fit::manoeuvring::series`; `mod.rs` is its folder; `lib.rs` the root).
fn module_of(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

/// The code of a file without comments, string literals and its test items: each
/// `#[cfg(test)]` item (a `mod tests;` line or a braced module, function or block) is left
/// out up to its end, and the code after it is read again (production code below a test
/// module is checked like the rest).
fn code_of(text: &str) -> String {
    let mut out = String::new();
    // Inside a test item: `Some(depth)` of its braces (0 before its first `{`).
    let mut skipping: Option<i64> = None;
    let mut opened = false;
    for line in text.lines() {
        let t = line.trim_start();
        let code = without_comments_and_strings(line);
        if skipping.is_none() && t.starts_with("#[cfg(test)]") {
            skipping = Some(0);
            opened = false;
            // The attribute may share its line with the item.
            let rest = code.trim_start().trim_start_matches("#[cfg(test)]");
            if rest.trim().is_empty() {
                continue;
            }
        }
        if let Some(depth) = skipping.as_mut() {
            for ch in code.chars() {
                match ch {
                    '{' => {
                        *depth += 1;
                        opened = true;
                    }
                    '}' => *depth -= 1,
                    _ => {}
                }
            }
            let ends = (opened && *depth <= 0) || (!opened && code.contains(';'));
            if ends {
                skipping = None;
            }
            continue;
        }
        out.push_str(&code);
        out.push('\n');
    }
    out
}

/// A line without its `//` comment and the insides of its string literals.
fn without_comments_and_strings(line: &str) -> String {
    let mut code = String::new();
    let mut in_str = false;
    let mut prev = ' ';
    for (k, ch) in line.char_indices() {
        if !in_str && line[k..].starts_with("//") {
            break;
        }
        if ch == '"' && prev != '\\' {
            in_str = !in_str;
        } else if !in_str {
            code.push(ch);
        }
        prev = ch;
    }
    code
}

/// Every path the code names that starts with `crate`, `super`, `self` or one of
/// [`EXTERNAL`], resolved against `module` to a full path (`crate::...` without the
/// `crate`, or the external crate's name first); `{a, b}` groups are expanded one level.
fn named_paths(code: &str, module: &[String]) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let bytes: Vec<char> = code.chars().collect();
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    let mut k = 0;
    while k < bytes.len() {
        if !ident(bytes[k]) || (k > 0 && (ident(bytes[k - 1]) || bytes[k - 1] == ':')) {
            k += 1;
            continue;
        }
        // Read a path: identifiers joined by ::, possibly ending in a { group }.
        let mut j = k;
        let mut text = String::new();
        while j < bytes.len() && (ident(bytes[j]) || bytes[j] == ':') {
            text.push(bytes[j]);
            j += 1;
        }
        let mut group = Vec::new();
        if text.ends_with("::") && j < bytes.len() && bytes[j] == '{' {
            let mut depth = 0;
            let mut item = String::new();
            for &c in &bytes[j..] {
                match c {
                    '{' => {
                        depth += 1;
                        if depth == 1 {
                            continue;
                        }
                    }
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    ',' if depth == 1 => {
                        group.push(std::mem::take(&mut item));
                        continue;
                    }
                    _ => {}
                }
                if depth == 1 && (ident(c) || c == ':') {
                    item.push(c);
                } else if depth == 1 && c == ' ' {
                } else if depth > 1 {
                    // Deeper groups: the first level names the module already.
                } else {
                    item.push(c);
                }
            }
            group.push(item);
        }
        k = j;
        let text = text.trim_end_matches("::").to_string();
        let first = text.split("::").next().unwrap_or("");
        if !text.contains("::") && group.is_empty() {
            continue;
        }
        if !["crate", "super", "self"].contains(&first) && !EXTERNAL.contains(&first) {
            continue;
        }
        let items: Vec<String> = if group.is_empty() {
            vec![text.clone()]
        } else {
            group
                .iter()
                .map(|g| g.split_whitespace().next().unwrap_or("").to_string())
                .filter(|g| !g.is_empty())
                .map(|g| {
                    if g == "self" {
                        text.clone()
                    } else {
                        format!("{text}::{g}")
                    }
                })
                .collect()
        };
        for item in items {
            if let Some(p) = resolve(&item, module) {
                out.insert(p);
            }
        }
    }
    out
}

/// `crate::a::b` to `a::b`; `super::x` and `self::x` against `module`; an external path as
/// it is.
fn resolve(path: &str, module: &[String]) -> Option<String> {
    let mut parts: Vec<&str> = path.split("::").collect();
    let mut base: Vec<String> = match parts[0] {
        "crate" => {
            parts.remove(0);
            Vec::new()
        }
        "self" => {
            parts.remove(0);
            module.to_vec()
        }
        "super" => {
            let mut b = module.to_vec();
            while parts.first() == Some(&"super") {
                parts.remove(0);
                b.pop()?;
            }
            b
        }
        _ => return Some(path.to_string()),
    };
    base.extend(parts.iter().map(|s| s.to_string()));
    Some(base.join("::"))
}

/// Whether the path `used` is allowed by one of `allowed` (a prefix at a `::` boundary).
fn permitted(used: &str, allowed: &[String]) -> bool {
    allowed
        .iter()
        .any(|a| used == a || used.starts_with(&format!("{a}::")))
}

/// The crate's top-level module names (files and folders of `src/`).
fn top_modules(src: &Path) -> BTreeSet<String> {
    std::fs::read_dir(src)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            p.file_name()
                .unwrap()
                .to_string_lossy()
                .trim_end_matches(".rs")
                .to_string()
        })
        .filter(|m| !["lib", "main"].contains(&m.as_str()))
        .collect()
}

/// The violations of the table by the source `text` of the file at `rel` (under `src/`).
fn violations(rel: &Path, text: &str, table: &BTreeMap<String, Vec<String>>) -> Vec<String> {
    let module = module_of(rel);
    let Some(top) = module.first() else {
        return Vec::new();
    };
    let own = |p: &str| p == top || p.starts_with(&format!("{top}::"));
    let Some(allowed) = table.get(top.as_str()) else {
        return vec![format!(
            "{}: module `{top}` has no row in the table",
            rel.display()
        )];
    };
    let modules = top_modules(&super::root().join("src"));
    named_paths(&code_of(text), &module)
        .into_iter()
        .filter(|p| {
            let head = p.split("::").next().unwrap_or("");
            (modules.contains(head) || EXTERNAL.contains(&head)) && !own(p)
        })
        .filter(|p| !permitted(p, allowed))
        .map(|p| format!("{}: `{top}` may not import `{p}`", rel.display()))
        .collect()
}

fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn table() -> BTreeMap<String, Vec<String>> {
    allowed_imports(&std::fs::read_to_string(super::root().join("ARCHITECTURE.md")).unwrap())
}

#[test]
fn every_file_imports_only_what_the_architecture_page_allows() {
    let table = table();
    let src = super::root().join("src");
    for m in top_modules(&src) {
        assert!(
            table.contains_key(&m),
            "ARCHITECTURE.md has no row for `{m}`"
        );
    }
    let mut bad = Vec::new();
    for f in rust_files(&src) {
        let rel = f.strip_prefix(&src).unwrap().to_path_buf();
        if rel == Path::new("main.rs") || rel == Path::new("lib.rs") {
            continue;
        }
        bad.extend(violations(
            &rel,
            &std::fs::read_to_string(&f).unwrap(),
            &table,
        ));
    }
    assert!(
        bad.is_empty(),
        "imports the page does not allow:\n{}",
        bad.join("\n")
    );
}

/// Why the code `text` of `rel` (under `src/`) runs work outside the command's session, if it
/// does: the crate's pool is `session::map`, and a thread made by hand runs its work in
/// `session::within`, so that a reader there notes its input and a writer defers its output.
fn thread_escape(rel: &Path, text: &str) -> Option<String> {
    if rel == Path::new("session.rs") {
        return None;
    }
    let code = code_of(text);
    if code.contains("hydrosim::threads") {
        return Some(format!(
            "{}: uses hydrosim::threads (use session::map)",
            rel.display()
        ));
    }
    let by_hand = ["thread::scope", "thread::spawn", "thread::Builder"];
    (by_hand.iter().any(|t| code.contains(t)) && !code.contains("session::within"))
        .then(|| format!("{}: starts threads without session::within", rel.display()))
}

#[test]
fn every_thread_of_a_command_runs_within_its_session() {
    let src = super::root().join("src");
    let bad: Vec<String> = rust_files(&src)
        .iter()
        .filter_map(|f| {
            let rel = f.strip_prefix(&src).unwrap();
            thread_escape(rel, &std::fs::read_to_string(f).unwrap())
        })
        .collect();
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    // The check sees both escapes, and not a comment.
    let rel = Path::new("fit/mod.rs");
    let pool = "fn f() { let v = hydrosim::threads::map(&x, 2, |_, y| g(y)); }\n";
    let scoped = "fn f() { std::thread::scope(|s| { s.spawn(|| g()); }); }\n";
    let within =
        "fn f() { std::thread::scope(|s| { s.spawn(|| crate::session::within(h, g)); }); }\n";
    assert!(thread_escape(rel, pool).is_some());
    assert!(thread_escape(rel, scoped).is_some());
    assert!(thread_escape(rel, within).is_none());
    assert!(thread_escape(rel, "// hydrosim::threads::map\nfn f() {}\n").is_none());
}

#[test]
fn the_import_check_catches_a_forbidden_use() {
    // The plots read coefficient files, never a batch: a `use` of one is caught, in either
    // spelling, and so is a path written out in the code and one reached through `super`.
    let table = table();
    let rel = Path::new("report/fit_plots.rs");
    for text in [
        "use crate::batch::Batch;\n",
        "use crate::{batch::Batch, error::Error};\n",
        "fn f() { let _ = crate::fit::report::write; }\n",
        "use super::super::synth::write_batch;\n",
        "use polars::prelude::DataFrame;\n",
    ] {
        assert!(
            !violations(rel, text, &table).is_empty(),
            "not caught: {text}"
        );
    }
    // What the row allows passes, and comments, strings and test modules do not count.
    for text in [
        "use crate::error::Error;\nuse hydrosim::coefficients::CoefficientFile;\n",
        "// use crate::batch::Batch;\nconst S: &str = \"crate::batch::Batch\";\n",
        "#[cfg(test)]\nmod tests { use crate::batch::Batch; }\n",
        "#[cfg(test)]\nmod tests;\n",
        "#[cfg(test)]\nmod tests {\n    fn f() {\n        let _ = crate::batch::Batch::default();\n    }\n}\n",
    ] {
        assert!(violations(rel, text, &table).is_empty(), "{text}");
    }
    // The blind spot of a check that stopped at the first test module: code after it.
    for text in [
        "#[cfg(test)]\nmod tests { }\nuse crate::batch::Batch;\n",
        "#[cfg(test)]\nmod tests;\nfn g() -> crate::batch::Batch { todo!() }\n",
        "#[cfg(test)]\nmod tests {\n    fn f() {}\n}\n\npub fn h(_: &crate::batch::Batch) {}\n",
    ] {
        assert!(!violations(rel, text, &table).is_empty(), "{text}");
    }
}

/// The file of `root` (a crate's `src/`) that holds the module `path` (`a::b::c`): the
/// longest prefix of it that is a file or a folder's `mod.rs`.
fn file_of(root: &Path, path: &str) -> Option<PathBuf> {
    let parts: Vec<&str> = path.split("::").collect();
    for n in (1..=parts.len()).rev() {
        let rel: PathBuf = parts[..n].iter().collect();
        let file = root.join(&rel).with_extension("rs");
        if file.is_file() {
            return Some(file);
        }
        let m = root.join(&rel).join("mod.rs");
        if m.is_file() {
            return Some(m);
        }
    }
    None
}

/// The import graph between the files of one crate (`root` its `src/`, `name` how other
/// crates name it): an edge from a file to every other file of the crate whose module it
/// names. A module's `mod` declarations are not imports.
fn import_graph(root: &Path, name: &str) -> BTreeMap<PathBuf, BTreeSet<PathBuf>> {
    let mut graph = BTreeMap::new();
    for f in rust_files(root) {
        let rel = f.strip_prefix(root).unwrap();
        let module = module_of(rel);
        let code = code_of(&std::fs::read_to_string(&f).unwrap());
        let mut edges = BTreeSet::new();
        for p in named_paths(&code, &module) {
            let p = p
                .strip_prefix(&format!("{name}::"))
                .unwrap_or(&p)
                .to_string();
            // A path relative to the file's own module (`child::Item` in a mod.rs).
            let mut candidates = vec![p.clone()];
            if !module.is_empty() {
                candidates.push(format!("{}::{p}", module.join("::")));
            }
            for c in candidates {
                if let Some(t) = file_of(root, &c) {
                    if t != f && !root.join("lib.rs").eq(&t) {
                        edges.insert(t);
                    }
                }
            }
        }
        // Paths through a declared child module (`mod series;` then `series::Series`).
        let children: Vec<String> = code
            .lines()
            .filter_map(|l| {
                let t = l.trim_start();
                let t = t.strip_prefix("pub ").unwrap_or(t);
                let t = t.strip_prefix("pub(crate) ").unwrap_or(t);
                t.strip_prefix("mod ")?
                    .strip_suffix(';')
                    .map(str::to_string)
            })
            .collect();
        for c in &children {
            let named = code.match_indices(&format!("{c}::")).any(|(k, _)| {
                k == 0 || {
                    let b = code.as_bytes()[k - 1] as char;
                    !(b.is_alphanumeric() || b == '_' || b == ':')
                }
            });
            let mut path = module.clone();
            path.push(c.clone());
            if let (true, Some(t)) = (named, file_of(root, &path.join("::"))) {
                edges.insert(t);
            }
        }
        // Bare `child::Item` paths in a module root (`use series::Series;` in a mod.rs).
        for line in code.lines() {
            let t = line.trim_start();
            let Some(rest) = t
                .strip_prefix("use ")
                .or_else(|| t.strip_prefix("pub use "))
            else {
                continue;
            };
            let head: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let mut path = module.clone();
            path.push(head);
            if let Some(t) = file_of(root, &path.join("::")) {
                if t != f && t.starts_with(f.parent().unwrap()) {
                    edges.insert(t);
                }
            }
        }
        graph.insert(f, edges);
    }
    graph
}

/// The cycles of `graph`, each as the files on it (one per strongly connected component of
/// more than one file).
fn cycles(graph: &BTreeMap<PathBuf, BTreeSet<PathBuf>>) -> Vec<Vec<PathBuf>> {
    let reach = |from: &PathBuf| -> BTreeSet<PathBuf> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![from.clone()];
        while let Some(n) = stack.pop() {
            for m in graph.get(&n).into_iter().flatten() {
                if seen.insert(m.clone()) {
                    stack.push(m.clone());
                }
            }
        }
        seen
    };
    let reachable: BTreeMap<&PathBuf, BTreeSet<PathBuf>> =
        graph.keys().map(|k| (k, reach(k))).collect();
    let mut done = BTreeSet::new();
    let mut out = Vec::new();
    for a in graph.keys() {
        if done.contains(a) {
            continue;
        }
        let comp: Vec<PathBuf> = graph
            .keys()
            .filter(|b| *b == a || (reachable[a].contains(*b) && reachable[*b].contains(a)))
            .cloned()
            .collect();
        for c in &comp {
            done.insert(c.clone());
        }
        if comp.len() > 1 {
            out.push(comp);
        }
    }
    out
}

#[test]
fn the_files_import_each_other_without_cycles() {
    let mut found = Vec::new();
    for (dir, name) in [("src", "hydrofit"), ("hydrosim/src", "hydrosim")] {
        let root = super::root().join(dir);
        for c in cycles(&import_graph(&root, name)) {
            let names: Vec<String> = c
                .iter()
                .map(|p| p.strip_prefix(super::root()).unwrap().display().to_string())
                .collect();
            found.push(names.join(" <-> "));
        }
    }
    assert!(
        found.is_empty(),
        "import cycles between files:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_cycle_check_finds_a_cycle_and_passes_a_chain() {
    let p = |s: &str| PathBuf::from(s);
    let mut g: BTreeMap<PathBuf, BTreeSet<PathBuf>> = BTreeMap::new();
    g.insert(p("a"), [p("b")].into());
    g.insert(p("b"), [p("c")].into());
    g.insert(p("c"), BTreeSet::new());
    assert!(cycles(&g).is_empty());
    g.insert(p("c"), [p("a")].into());
    assert_eq!(cycles(&g), vec![vec![p("a"), p("b"), p("c")]]);
}

/// Lines of each `fn` of `code` (comments and strings stripped): name and count, from the
/// signature to the closing brace.
fn function_lengths(code: &str) -> Vec<(String, usize)> {
    let lines: Vec<&str> = code.lines().collect();
    let mut out = Vec::new();
    for (k, line) in lines.iter().enumerate() {
        let t = line.trim_start();
        let Some(pos) = t.find("fn ") else { continue };
        let before = &t[..pos];
        let plain = before.split_whitespace().all(|w| {
            [
                "pub",
                "pub(crate)",
                "pub(super)",
                "const",
                "unsafe",
                "async",
                "extern",
            ]
            .contains(&w)
        });
        if !plain || t[pos + 3..].starts_with('(') {
            continue;
        }
        let name: String = t[pos + 3..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let mut depth = 0i32;
        let mut opened = false;
        for (j, l) in lines[k..].iter().enumerate() {
            for c in l.chars() {
                match c {
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => depth -= 1,
                    _ => {}
                }
            }
            if !opened && l.trim_end().ends_with(';') {
                break;
            }
            if opened && depth == 0 {
                out.push((name.clone(), j + 1));
                break;
            }
        }
    }
    out
}

#[test]
fn no_file_or_function_outside_the_tests_is_longer_than_the_page_allows() {
    let mut long = Vec::new();
    for dir in ["src", "hydrosim/src", "benches"] {
        for f in rust_files(&super::root().join(dir)) {
            let name = f.file_name().unwrap().to_string_lossy().to_string();
            if name == "tests.rs" || name == "unit_tests.rs" {
                continue;
            }
            let text = std::fs::read_to_string(&f).unwrap();
            let code = code_of(&text);
            let rel = f.strip_prefix(super::root()).unwrap().display().to_string();
            let n = code.lines().count();
            if n > 500 {
                long.push(format!("{rel}: {n} lines outside its tests (at most 500)"));
            }
            for (func, len) in function_lengths(&code) {
                if len > 80 {
                    long.push(format!("{rel}: fn {func} has {len} lines (at most 80)"));
                }
            }
        }
    }
    assert!(long.is_empty(), "too long:\n{}", long.join("\n"));
}

#[test]
fn the_length_check_measures_from_signature_to_closing_brace() {
    let code = "fn a() {\n    let x = {\n        1\n    };\n}\nfn b();\npub fn c(\n    y: u8,\n) -> [u8; 2] {\n    [y; 2]\n}\n";
    assert_eq!(
        function_lengths(code),
        vec![("a".to_string(), 5), ("c".to_string(), 5)]
    );
}
