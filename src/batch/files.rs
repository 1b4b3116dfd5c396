//! The files of a batch folder, listed once: the files a manifest entry names (several per
//! run, separated by `;`, each a path or a file-name pattern with `*` and `?`), and the
//! continuation files Fluent writes after a restart (`x_2.out`, `x_1_1.out`).
//!
//! Every folder is listed at most once per batch, so finding a run's files costs time in
//! proportion to that run's files and not to the batch's (a 10^4-run sweep stays linear).

use crate::error::{Error, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The file names of the folders of a batch, listed on first use.
#[derive(Debug, Default, Clone)]
pub struct DirIndex {
    /// Folder -> its regular files' names, sorted.
    listed: HashMap<PathBuf, Vec<String>>,
}

impl DirIndex {
    /// An empty index.
    pub fn new() -> Self {
        Self::default()
    }

    /// The sorted file names of `dir` (empty when it cannot be listed).
    pub fn files(&mut self, dir: &Path) -> &[String] {
        self.listed.entry(dir.to_path_buf()).or_insert_with(|| {
            let mut names: Vec<String> = std::fs::read_dir(dir)
                .map(|rd| {
                    rd.flatten()
                        .filter(|e| e.file_type().map(|t| t.is_file()).unwrap_or(false))
                        .filter_map(|e| e.file_name().to_str().map(str::to_string))
                        .collect()
                })
                .unwrap_or_default();
            names.sort();
            names
        })
    }

    /// Continuation files of a report file `dir/stem.ext`: `stem_N.ext`, `stem_N_M.ext`,
    /// ..., ordered by their numeric suffixes (the order Fluent writes them in).
    pub fn continuation_files(&mut self, path: &Path) -> Vec<PathBuf> {
        let (Some(parent), Some(stem)) = (path.parent(), path.file_stem().and_then(|s| s.to_str()))
        else {
            return Vec::new();
        };
        let ext = path.extension().and_then(|e| e.to_str());
        let prefix = format!("{stem}_");
        let names = self.files(parent);
        // Names sharing the prefix are contiguous in the sorted list.
        let first = names.partition_point(|n| n.as_str() < prefix.as_str());
        let mut found: Vec<(Vec<u64>, PathBuf)> = Vec::new();
        for name in names[first..].iter().take_while(|n| n.starts_with(&prefix)) {
            let p = Path::new(name);
            if p.extension().and_then(|e| e.to_str()) != ext {
                continue;
            }
            let Some(rest) = p
                .file_stem()
                .and_then(|s| s.to_str())
                .and_then(|s| s.strip_prefix(&prefix))
            else {
                continue;
            };
            let nums: Option<Vec<u64>> = rest.split('_').map(|t| t.parse().ok()).collect();
            if let Some(nums) = nums.filter(|n| !n.is_empty()) {
                found.push((nums, parent.join(name)));
            }
        }
        found.sort();
        found.into_iter().map(|(_, p)| p).collect()
    }

    /// The files of one manifest entry, resolved in `dir`: `;`-separated parts, each a path
    /// relative to `dir` whose file name may hold `*` (any run of characters) and `?` (one
    /// character). A pattern matches its folder's files in name order and must match at
    /// least one. `manifest` and `line` name the place for errors.
    pub fn resolve(
        &mut self,
        dir: &Path,
        entry: &str,
        manifest: &Path,
        line: usize,
    ) -> Result<Vec<PathBuf>> {
        let mut out = Vec::new();
        for part in entry.split(';').map(str::trim).filter(|p| !p.is_empty()) {
            let rel = Path::new(part);
            let name = rel.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if !name.contains(['*', '?']) {
                out.push(dir.join(rel));
                continue;
            }
            let folder = dir.join(rel.parent().unwrap_or(Path::new("")));
            let hits: Vec<PathBuf> = self
                .files(&folder)
                .iter()
                .filter(|n| glob_match(name, n))
                .map(|n| folder.join(n))
                .collect();
            if hits.is_empty() {
                return Err(Error::invalid(
                    manifest,
                    Some(line),
                    format!("the pattern '{part}' matches no file"),
                ));
            }
            out.extend(hits);
        }
        if out.is_empty() {
            return Err(Error::invalid(manifest, Some(line), "file is empty"));
        }
        Ok(out)
    }
}

/// Whether `name` matches `pattern` (`*` any run of characters, `?` one character).
pub fn glob_match(pattern: &str, name: &str) -> bool {
    let (p, n): (Vec<char>, Vec<char>) = (pattern.chars().collect(), name.chars().collect());
    // Iterative matcher with backtracking to the last star.
    let (mut i, mut j) = (0, 0);
    let mut star: Option<(usize, usize)> = None;
    while j < n.len() {
        if i < p.len() && (p[i] == '?' || p[i] == n[j]) {
            i += 1;
            j += 1;
        } else if i < p.len() && p[i] == '*' {
            star = Some((i, j));
            i += 1;
        } else if let Some((si, sj)) = star {
            i = si + 1;
            j = sj + 1;
            star = Some((si, sj + 1));
        } else {
            return false;
        }
    }
    p[i..].iter().all(|&c| c == '*')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_match_as_shells_do() {
        assert!(glob_match("*-rfile.out", "drag-rfile.out"));
        assert!(glob_match("r0_x?_0.3*", "r0_xp_0.3-fx.out"));
        assert!(!glob_match("*-rfile.out", "drag-rfile.out.bak"));
        assert!(glob_match("a*b*c", "aXXbYYc"));
        assert!(!glob_match("a*b*c", "aXXbYY"));
        assert!(glob_match("*", ""));
    }
}
