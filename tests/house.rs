//! The shape of the house (issue 26): no import circle between the files of `src/`, and no file
//! over 1000 lines of non-test code. Reads the sources as text; runs nothing.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Longest file, lines of non-test code (before its `#[cfg(test)]` module).
const MAX_LINES: usize = 1000;

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every `.rs` file below `dir`, as paths relative to `src/`.
fn rust_files(dir: &Path, out: &mut Vec<String>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("src/ is readable")
        .map(|e| e.expect("a directory entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            let rel = p.strip_prefix(src()).expect("below src/");
            out.push(rel.to_string_lossy().replace('\\', "/"));
        }
    }
}

/// The module path of a file: `ship/mod.rs` -> [ship], `ship/hull.rs` -> [ship, hull].
fn module_of(file: &str) -> Vec<String> {
    let stem = file.trim_end_matches(".rs");
    let mut parts: Vec<String> = stem.split('/').map(str::to_string).collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    if parts == ["lib"] {
        parts.clear();
    }
    parts
}

/// The non-test lines of a file: those before its `#[cfg(test)]` module.
fn code(text: &str) -> Vec<&str> {
    text.lines()
        .take_while(|l| !l.starts_with("#[cfg(test)]"))
        .collect()
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Every path named after `crate::`, `super::` or `self::` in `line`, with the items of a
/// `{...}` group (one level): as (root, segments).
fn paths_in(line: &str) -> Vec<(String, Vec<String>)> {
    let line = line.split("//").next().unwrap_or("");
    let chars: Vec<char> = line.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let at_word = i == 0 || !is_ident(chars[i - 1]);
        let rest: String = chars[i..].iter().collect();
        let root = ["crate::", "super::", "self::"]
            .into_iter()
            .find(|r| at_word && rest.starts_with(r));
        let Some(root) = root else {
            i += 1;
            continue;
        };
        let mut j = i + root.len();
        let mut segs = Vec::new();
        loop {
            let start = j;
            while j < chars.len() && is_ident(chars[j]) {
                j += 1;
            }
            if j > start {
                segs.push(chars[start..j].iter().collect::<String>());
            }
            if j + 1 < chars.len() && chars[j] == ':' && chars[j + 1] == ':' {
                j += 2;
                if j < chars.len() && chars[j] == '{' {
                    let end = chars[j..]
                        .iter()
                        .position(|&c| c == '}')
                        .map_or(chars.len(), |k| j + k);
                    let group: String = chars[j + 1..end].iter().collect();
                    for item in group.split(',') {
                        let name: String =
                            item.trim().chars().take_while(|&c| is_ident(c)).collect();
                        if !name.is_empty() {
                            let mut p = segs.clone();
                            p.push(name);
                            out.push((root.trim_end_matches("::").to_string(), p));
                        }
                    }
                    j = end;
                    break;
                }
                continue;
            }
            break;
        }
        out.push((root.trim_end_matches("::").to_string(), segs));
        i = j.max(i + 1);
    }
    out
}

/// The file-level import graph of `src/`: an edge from each file to every other file whose
/// module it names. A folder's `mod.rs` naming its own files is containment, not an edge.
fn graph() -> (Vec<String>, BTreeMap<String, BTreeSet<String>>) {
    let mut files = Vec::new();
    rust_files(&src(), &mut files);
    let by_module: BTreeMap<Vec<String>, String> = files
        .iter()
        .filter(|f| f.as_str() != "main.rs")
        .map(|f| (module_of(f), f.clone()))
        .collect();
    let mut edges = BTreeMap::new();
    for f in &files {
        if f.ends_with("tests.rs") || f == "main.rs" {
            continue;
        }
        let text = std::fs::read_to_string(src().join(f)).expect("a source file");
        let module = module_of(f);
        let folder = f.ends_with("mod.rs") || f == "lib.rs";
        // What `super` and `self` name from this file.
        let parent: Vec<String> = module[..module.len().saturating_sub(1)].to_vec();
        let mut to = BTreeSet::new();
        for line in code(&text) {
            for (root, segs) in paths_in(line) {
                let mut base = match root.as_str() {
                    "crate" => Vec::new(),
                    "super" => parent.clone(),
                    _ => module.clone(),
                };
                let mut segs = segs.as_slice();
                while segs.first().is_some_and(|s| s == "super") {
                    base.pop();
                    segs = &segs[1..];
                }
                base.extend(segs.iter().cloned());
                let target = (0..=base.len())
                    .rev()
                    .find_map(|n| by_module.get(&base[..n]).map(|t| (n, t)));
                let Some((_, t)) = target else { continue };
                let tm = module_of(t);
                if *t == *f || (folder && tm.starts_with(&module)) {
                    continue;
                }
                to.insert(t.clone());
            }
        }
        edges.insert(f.clone(), to);
    }
    (files, edges)
}

/// The strongly connected components of more than one file (Tarjan).
fn circles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct State<'a> {
        edges: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a str) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        s.on.insert(v);
        let edges = s.edges;
        for w in edges.get(v).into_iter().flatten() {
            let w = w.as_str();
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low[v];
                s.low.insert(v, lv.min(lw));
            } else if s.on.contains(w) {
                let iw = s.index[w];
                let lv = s.low[v];
                s.low.insert(v, lv.min(iw));
            }
        }
        if s.low[v] == s.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = s.stack.pop().expect("v is on the stack");
                s.on.remove(w);
                comp.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                s.out.push(comp);
            }
        }
    }
    let mut s = State {
        edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in edges.keys() {
        if !s.index.contains_key(v.as_str()) {
            visit(&mut s, v);
        }
    }
    s.out
}

#[test]
fn no_import_circle_between_files() {
    let (_, edges) = graph();
    let bad: Vec<String> = circles(&edges)
        .into_iter()
        .map(|c| {
            let inside: Vec<String> = c
                .iter()
                .flat_map(|a| {
                    edges[a]
                        .iter()
                        .filter(|b| c.contains(b))
                        .map(move |b| format!("{a} -> {b}"))
                })
                .collect();
            format!("{} ({})", c.join(" <-> "), inside.join(", "))
        })
        .collect();
    assert!(
        bad.is_empty(),
        "import circles in src/ (a type lives in the wrong file: move it one floor lower):\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_circle_finder_sees_a_circle() {
    let mut edges = BTreeMap::new();
    edges.insert("a.rs".to_string(), BTreeSet::from(["b.rs".to_string()]));
    edges.insert("b.rs".to_string(), BTreeSet::from(["a.rs".to_string()]));
    edges.insert("c.rs".to_string(), BTreeSet::from(["a.rs".to_string()]));
    assert_eq!(
        circles(&edges),
        vec![vec!["a.rs".to_string(), "b.rs".to_string()]]
    );
    assert_eq!(
        paths_in("use crate::study::{assess, shard::Shard}; super::load::to_json(x)"),
        vec![
            ("crate".to_string(), vec!["study".into(), "assess".into()]),
            ("crate".to_string(), vec!["study".into(), "shard".into()]),
            ("crate".to_string(), vec!["study".into()]),
            ("super".to_string(), vec!["load".into(), "to_json".into()]),
        ]
    );
}

#[test]
fn no_file_over_1000_lines_of_code() {
    let (files, _) = graph();
    let mut bad = Vec::new();
    for f in &files {
        if f.ends_with("tests.rs") {
            continue;
        }
        let text = std::fs::read_to_string(src().join(f)).expect("a source file");
        let n = code(&text).len();
        if n > MAX_LINES {
            bad.push(format!("src/{f}: {n} lines before its tests"));
        }
    }
    assert!(
        bad.is_empty(),
        "files over {MAX_LINES} lines of non-test code (split them by subject):\n{}",
        bad.join("\n")
    );
}

#[test]
fn every_file_opens_with_a_comment() {
    let (files, _) = graph();
    let bare: Vec<&String> = files
        .iter()
        .filter(|f| {
            let text = std::fs::read_to_string(src().join(f)).expect("a source file");
            !text.starts_with("//!")
        })
        .collect();
    assert!(
        bare.is_empty(),
        "files without an opening `//!` comment: {bare:?}"
    );
}
