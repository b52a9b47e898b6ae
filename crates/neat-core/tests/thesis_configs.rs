//! The shipped thesis configs match the thesis's Appendix A and C key by key (read from
//! `../shared/seed/thesis.md`; skipped when that file is absent, as in a user's clone).

use std::collections::BTreeMap;

use neat_core::config::{THESIS_ERL_INI, THESIS_NEAT_INI};
use neat_core::ini::Ini;

const THESIS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/seed/thesis.md"
);

/// `key = value` pairs of an appendix, several of which may share a printed line.
fn appendix_pairs(text: &str, start: &str, end: Option<&str>) -> BTreeMap<String, String> {
    let from = text.find(start).expect("appendix heading");
    let body = &text[from..];
    let body = match end.and_then(|e| body.find(e)) {
        Some(to) => &body[..to],
        None => body,
    };
    let clean = body.replace("\\_", "_").replace('$', "");
    let tokens: Vec<&str> = clean.split_whitespace().collect();
    let mut pairs = BTreeMap::new();
    for w in tokens.windows(3) {
        if w[1] == "=" && w[0].chars().all(|c| c.is_ascii_lowercase() || c == '_') {
            pairs.insert(w[0].to_string(), w[2].to_string());
        }
    }
    pairs
}

fn shipped_pairs(ini: &str) -> BTreeMap<String, String> {
    let ini = Ini::parse(ini).unwrap();
    let mut out = BTreeMap::new();
    for section in ini.section_names().map(str::to_string).collect::<Vec<_>>() {
        out.extend(ini.items(&section).unwrap().unwrap());
    }
    out
}

fn check(start: &str, end: Option<&str>, shipped: &str, not_in_thesis: &[&str]) {
    let Ok(text) = std::fs::read_to_string(THESIS) else {
        println!("skipping: {THESIS} not found");
        return;
    };
    let thesis = appendix_pairs(&text, start, end);
    let ours = shipped_pairs(shipped);
    assert!(
        thesis.len() >= 40,
        "parsed only {} pairs from {start}",
        thesis.len()
    );
    for (k, v) in &thesis {
        assert_eq!(ours.get(k), Some(v), "{start}: key {k}");
    }
    for k in ours.keys() {
        assert!(
            thesis.contains_key(k) || not_in_thesis.contains(&k.as_str()),
            "{start}: extra key {k}"
        );
    }
}

#[test]
fn appendix_a_matches_thesis_neat_ini() {
    check("## Appendix A", Some("## Appendix B"), THESIS_NEAT_INI, &[]);
}

#[test]
fn appendix_c_matches_thesis_erl_ini() {
    // Appendix C as printed has no [DefaultReproduction]; see the file's header.
    check(
        "## Appendix C",
        None,
        THESIS_ERL_INI,
        &["elitism", "survival_threshold"],
    );
}
