//! The root package's modules import one another one way only: no module reaches (through
//! `crate::…` or `super::…` paths, tests aside) a module that reaches it back.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Module paths (`train::neat`) of the library's source files, with their text up to the
/// unit tests.
fn modules() -> BTreeMap<String, String> {
    fn walk(dir: &Path, prefix: &[String], out: &mut BTreeMap<String, String>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
            if path.is_dir() {
                let mut inner = prefix.to_vec();
                inner.push(stem);
                walk(&path, &inner, out);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") || stem == "main" {
                continue;
            }
            let mut name = prefix.to_vec();
            if stem != "mod" && stem != "lib" {
                name.push(stem);
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let text = text.split("#[cfg(test)]").next().unwrap().to_owned();
            out.insert(name.join("::"), text);
        }
    }
    let mut out = BTreeMap::new();
    walk(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &[],
        &mut out,
    );
    out
}

/// The modules `text` (of module `from`) names: the longest known module of each
/// `crate::a::b…` or `super::…` path, itself and its ancestors left out.
fn imports(from: &str, text: &str, known: &BTreeSet<String>) -> BTreeSet<String> {
    let parent = from.rsplit_once("::").map_or("", |(p, _)| p);
    let mut found = BTreeSet::new();
    let mut paths = Vec::new();
    for (marker, base) in [("crate::", ""), ("super::", parent)] {
        for (i, _) in text.match_indices(marker) {
            let before = text[..i].chars().last();
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                continue;
            }
            let rest = &text[i + marker.len()..];
            paths.push((base.to_owned(), rest));
        }
    }
    for (base, rest) in paths {
        let mut segments: Vec<String> = if base.is_empty() {
            vec![]
        } else {
            base.split("::").map(str::to_owned).collect()
        };
        let mut best = None;
        let mut rest = rest;
        loop {
            let end = rest
                .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            if end == 0 {
                break;
            }
            segments.push(rest[..end].to_owned());
            let name = segments.join("::");
            if known.contains(&name) {
                best = Some(name);
            }
            rest = &rest[end..];
            match rest.strip_prefix("::") {
                Some(r) if !r.starts_with('{') => rest = r,
                _ => break,
            }
        }
        if let Some(name) = best
            && name != from
            && !from.starts_with(&format!("{name}::"))
        {
            found.insert(name);
        }
    }
    // `use crate::a::{b, c::d}` groups: each name inside the braces after a module.
    for (i, _) in text.match_indices("::{") {
        let head_start = text[..i]
            .rfind(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
            .map_or(0, |p| p + 1);
        let head = &text[head_start..i];
        let base = if let Some(h) = head.strip_prefix("crate::") {
            h.to_owned()
        } else if head == "crate" {
            String::new()
        } else if let Some(h) = head.strip_prefix("super::") {
            [parent, h]
                .iter()
                .filter(|s| !s.is_empty())
                .cloned()
                .collect::<Vec<_>>()
                .join("::")
        } else if head == "super" {
            parent.to_owned()
        } else {
            continue;
        };
        let close = text[i..].find('}').map_or(text.len(), |c| i + c);
        for item in text[i + 3..close].split(',') {
            let first = item.trim().split("::").next().unwrap_or("").trim();
            let name = [base.as_str(), first]
                .iter()
                .filter(|s| !s.is_empty())
                .cloned()
                .collect::<Vec<_>>()
                .join("::");
            if known.contains(&name) && name != from && !from.starts_with(&format!("{name}::")) {
                found.insert(name);
            }
        }
    }
    found
}

#[test]
fn no_module_of_the_root_package_imports_one_that_imports_it() {
    let modules = modules();
    let known: BTreeSet<String> = modules.keys().cloned().collect();
    assert!(
        known.contains("train::neat") && known.contains("run"),
        "{known:?}"
    );
    let graph: BTreeMap<&str, BTreeSet<String>> = modules
        .iter()
        .map(|(name, text)| (name.as_str(), imports(name, text, &known)))
        .collect();
    assert!(
        graph["train::neat"].contains("selection"),
        "the scan sees imports: {:?}",
        graph["train::neat"]
    );
    // A loop: a module reached again from itself along the imports.
    let mut loops = Vec::new();
    for start in graph.keys() {
        let mut stack: Vec<(String, Vec<String>)> = vec![(start.to_string(), vec![])];
        let mut seen = BTreeSet::new();
        while let Some((at, path)) = stack.pop() {
            for next in &graph[at.as_str()] {
                let mut path = path.clone();
                path.push(next.clone());
                if next == start {
                    loops.push(format!("{start} -> {}", path.join(" -> ")));
                } else if seen.insert(next.clone()) {
                    stack.push((next.clone(), path));
                }
            }
        }
    }
    assert!(loops.is_empty(), "import loops:\n{}", loops.join("\n"));
}
