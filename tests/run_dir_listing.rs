//! `docs/reproducing.md` lists exactly the files of `run_dir::files` (and
//! `tests/kill_resume.rs` checks that every file a run writes is one of them).

use std::collections::BTreeSet;

use erl_racing::laptimes::{self, LapResult};
use erl_racing::run_dir::files;

/// The file names of a directory listing: the first word of each line of the code block
/// under `## {heading}` indented by two spaces, folders (ending in `/`) left out.
fn listed_in_docs(heading: &str) -> BTreeSet<String> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/reproducing.md");
    let text = std::fs::read_to_string(path).unwrap();
    let section = text
        .split(&format!("\n## {heading}\n"))
        .nth(1)
        .unwrap_or_else(|| panic!("docs/reproducing.md has a section `## {heading}`"));
    let block = section
        .split("```text\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("the section opens with a text block");
    block
        .lines()
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .map(|l| l.split_whitespace().next().unwrap().to_owned())
        .filter(|name| !name.ends_with('/'))
        .collect()
}

/// Fails naming the files that `## {heading}` lacks and those it lists beyond `code`.
fn assert_lists(heading: &str, code: &[&str]) {
    let docs = listed_in_docs(heading);
    let code_set: BTreeSet<String> = code.iter().map(|s| s.to_string()).collect();
    assert_eq!(
        code.len(),
        code_set.len(),
        "a name listed twice in {code:?}"
    );
    let missing: Vec<_> = code_set.difference(&docs).collect();
    let extra: Vec<_> = docs.difference(&code_set).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "docs/reproducing.md's `{heading}` lacks {missing:?} and lists {extra:?}, which no run writes"
    );
}

#[test]
fn the_docs_list_every_file_of_a_run_directory_and_no_other() {
    assert_lists("The run directory", &files::ALL);
}

#[test]
fn the_docs_list_every_file_of_a_study_directory_and_no_other() {
    assert_lists("The study directory", &files::STUDY);
}

#[test]
fn the_lap_tables_are_written_under_their_listed_names() {
    let tmp = tempfile::tempdir().unwrap();
    let lap = LapResult {
        agent: "NEAT".into(),
        track: "forza".into(),
        lap_time_s: Some(150.0),
        wall_contacts: 0,
        off_track_s: 0.0,
        dnf_reason: None,
        driver: None,
    };
    laptimes::write(tmp.path(), &[lap]).unwrap();
    let mut written: Vec<String> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    written.sort();
    assert_eq!(written, [files::LAPTIMES_CSV, files::LAPTIMES_MD]);
}
