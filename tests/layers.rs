//! The house's import direction (ARCHITECTURE.md): read every source file
//! of `src/` as text, collect which top-level module names which
//! (`crate::x` paths), and check that no module names one above it in the
//! layering, that the modules form no circle, and that the files of
//! `src/cli/` import each other as a tree. Test files (`*_tests.rs`,
//! `tests.rs`, the `testkit` fixture and inline `mod tests`) are left out:
//! a test may reach across.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Modules from the top down; a module may name modules of its own rank
/// (if that makes no circle) or below.
const LAYERS: &[&[&str]] = &[
    &["main", "lib"],
    &["cli"],
    &["farm"],
    &["bundle"],
    &["render"],
    &["material", "source", "ambient", "pict"],
    &["object", "accel", "view", "image", "cal", "text"],
    &["raytrace"],
    &["scene"],
    &["color", "random"],
];

fn rank(module: &str) -> usize {
    LAYERS
        .iter()
        .position(|l| l.contains(&module))
        .unwrap_or_else(|| panic!("module {module} is in no layer of tests/layers.rs"))
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn is_test_file(rel: &Path) -> bool {
    let name = rel.file_name().unwrap().to_string_lossy();
    name == "tests.rs" || name.ends_with("_tests.rs") || rel.starts_with("testkit")
}

/// The text before a file's inline test module.
fn code(text: &str) -> &str {
    let cut = ["#[cfg(test)]\nmod tests", "#[cfg(test)]\npub mod tests"]
        .iter()
        .filter_map(|m| text.find(m))
        .min();
    &text[..cut.unwrap_or(text.len())]
}

/// Every `crate::name` in a text, with the rest of its line.
fn crate_refs(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
        let mut rest = line;
        while let Some(i) = rest.find("crate::") {
            let name: String = rest[i + 7..]
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            out.push((name, line.trim().to_string()));
            rest = &rest[i + 7..];
        }
    }
    out
}

/// A circle in `graph`, if there is one.
fn circle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| p == n) {
            let mut c = path[i..].to_vec();
            c.push(n.to_string());
            return Some(c);
        }
        if done.contains(n) {
            return None;
        }
        path.push(n.to_string());
        for m in g.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, g, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(n.to_string());
        None
    }
    let mut done = BTreeSet::new();
    g_keys(graph).find_map(|n| visit(&n, graph, &mut Vec::new(), &mut done))
}

fn g_keys(g: &BTreeMap<String, BTreeSet<String>>) -> impl Iterator<Item = String> + '_ {
    g.keys().cloned()
}

#[test]
fn modules_import_downwards_only() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut upward = Vec::new();
    for f in &all {
        let rel = f.strip_prefix(&src).unwrap();
        if is_test_file(rel) {
            continue;
        }
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let module = first.trim_end_matches(".rs").to_string();
        let text = std::fs::read_to_string(f).unwrap();
        for (to, line) in crate_refs(code(&text)) {
            if to == module || to.is_empty() || to == "testkit" {
                continue;
            }
            if rank(&to) < rank(&module) {
                upward.push(format!("{}: {line}", rel.display()));
            }
            graph.entry(module.clone()).or_default().insert(to);
        }
    }
    assert!(
        upward.is_empty(),
        "imports of a higher module:\n{}",
        upward.join("\n")
    );
    assert_eq!(circle(&graph), None, "a circle among src's modules");
}

#[test]
fn cli_files_import_as_a_tree() {
    let cli = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/cli");
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut all = Vec::new();
    files(&cli, &mut all);
    for f in &all {
        let name = f.file_stem().unwrap().to_string_lossy().to_string();
        if name == "mod" || is_test_file(f.strip_prefix(&cli).unwrap()) {
            continue;
        }
        let text = std::fs::read_to_string(f).unwrap();
        for line in code(&text).lines() {
            for prefix in ["super::", "crate::cli::"] {
                let mut rest = line;
                while let Some(i) = rest.find(prefix) {
                    let to: String = rest[i + prefix.len()..]
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    if cli.join(format!("{to}.rs")).exists() && to != name {
                        graph.entry(name.clone()).or_default().insert(to);
                    }
                    rest = &rest[i + prefix.len()..];
                }
            }
        }
    }
    assert_eq!(
        circle(&graph),
        None,
        "a circle among src/cli's files: {graph:?}"
    );
}
