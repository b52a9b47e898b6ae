//! `docs/reproducing.md` lists exactly the files of `run_dir::files` (and
//! `tests/kill_resume.rs` checks that every file a run writes is one of them).

use std::collections::BTreeSet;

use erl_racing::laptimes::{self, LapResult};
use erl_racing::run_dir::files;

/// The file names of the run-directory listing: the first word of each line of the
/// code block under `## The run directory` indented by two spaces.
fn listed_in_docs() -> BTreeSet<String> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/reproducing.md");
    let text = std::fs::read_to_string(path).unwrap();
    let section = text
        .split("\n## The run directory\n")
        .nth(1)
        .expect("docs/reproducing.md has a section `## The run directory`");
    let block = section
        .split("```text\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("the section opens with a text block");
    block
        .lines()
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .map(|l| l.split_whitespace().next().unwrap().to_owned())
        .collect()
}

#[test]
fn the_docs_list_every_file_of_a_run_directory_and_no_other() {
    let docs = listed_in_docs();
    let code: BTreeSet<String> = files::ALL.iter().map(|s| s.to_string()).collect();
    assert_eq!(
        files::ALL.len(),
        code.len(),
        "a name listed twice in files::ALL"
    );
    let missing: Vec<_> = code.difference(&docs).collect();
    let extra: Vec<_> = docs.difference(&code).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "docs/reproducing.md lacks {missing:?} and lists {extra:?}, which no run writes"
    );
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
    };
    laptimes::write(tmp.path(), &[lap]).unwrap();
    let mut written: Vec<String> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    written.sort();
    assert_eq!(written, [files::LAPTIMES_CSV, files::LAPTIMES_MD]);
}
